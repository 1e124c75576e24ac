"""The pose planner's stages in the tree: a carrier's cloud, its feature map, EE and CH poses, their order.

Each stage is one library call (paper Sec. III-B; see :mod:`.stage` for what they share):

* ``GetCarrierCloud``: M_C and M_C* of a carrier, and the floor map, from the world's
  :class:`~godhs_bt.capabilities.SceneGeometry` (:func:`godhs_bt.planning.clouds.carrier_cloud`),
  the stand-in for the mapping's GetCarrierPCL and the explored map (GetMappedCarrier);
* ``PredictFeatureMap`` (:func:`~godhs_bt.planning.features.predict_feature_map`);
* ``DetermineEEPoses`` (:func:`~godhs_bt.planning.inspection.ee_stage`) and ``DetermineCHPoses``
  (:func:`~godhs_bt.planning.inspection.ch_stage`, with the IK of each pair), both kept to where
  a route from the robot can end (:func:`~godhs_bt.navigation.reach.reachable_grid`) and
  remembered as a pair by the session's plan memo (:class:`~godhs_bt.planning.plan_memo.PlanMemo`);
* ``SortPoses`` (:func:`~godhs_bt.planning.inspection.sort_plan`: the paper's four
  configurations of Table II and ``optimal``), which writes the ordered CH -> EE plan as a list
  of views (:func:`~godhs_bt.planning.views.plan_views`), one per EE pose in visiting order.

Heavy libraries (numpy, pinocchio, open3d, scikit-image) are imported when a stage first runs,
never when the registry or the CLI imports this module.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from godhs_bt.bt.behaviour import Behaviour
from godhs_bt.capabilities import Base, SceneGeometry
from godhs_bt.params import Key, Param
from godhs_bt.vocabulary import FEATURES, POSE_ORDERS

from .stage import CAMERA_PARAMS, CLOUD, FLOOR, REASON, PlanningStage

if TYPE_CHECKING:
    import numpy as np

    from godhs_bt.capabilities import FloorMap
    from godhs_bt.navigation.space import Pose
    from godhs_bt.planning.chassis import CHPlan
    from godhs_bt.planning.features import FeatureMap
    from godhs_bt.planning.inspection import CarrierCloud, InspectionOptions
    from godhs_bt.planning.viewpoints import EEPlan

    Occupants = dict[str, np.ndarray]
    EEInputs = tuple[CarrierCloud, FeatureMap, FloorMap, InspectionOptions, Pose | None, Occupants]
    CHInputs = tuple[CarrierCloud, EEPlan, FloorMap, Pose | None, Occupants]
    SortInputs = tuple[CarrierCloud, EEPlan, CHPlan, FloorMap, Pose]

# The ordered plan as plain data, as the blackboard, the log and a spec's paths read it
# (godhs_bt.planning.views): JSON values, whose type is their own.
PlanViews = dict[str, Any]


class GetCarrierCloud(PlanningStage["SceneGeometry", "tuple[CarrierCloud, FloorMap]"]):
    """M_C and M_C* of a carrier and the floor map, from the world's model of the scene: SUCCESS at once.

    Stands in for the mapping's GetCarrierPCL (see the module docstring). FAILURE with the
    reason for a carrier the world does not know.
    """

    type_id = "GetCarrierCloud"
    background = False
    params = (
        Param("carrier", str, "the carrier (its name in the world)"),
        Param("spacing_m", float, "the spacing of the cloud's points (m), at most half the occluder's voxel",
              default=0.01, minimum=0.002),
        Param("swept", bool, "add the door's or drawer's sweep from closed to open to the footprint, "
              "so that CH poses leave it room to open", default=True),
    )  # fmt: skip
    keys = (
        Key("cloud", "write", "the carrier's cloud (CarrierCloud)", default="{carrier_cloud}"),
        Key("floor", "write", "the floor map (FloorMap)", default="{floor_map}"),
        Key("opening", "write", "what opens the carrier: door, double_door, drawer, or '' (a shelf)",
            default="{carrier_opening}"),
        REASON,
    )  # fmt: skip
    requires = (SceneGeometry,)

    def gather(self) -> SceneGeometry:
        return self.capability(SceneGeometry)

    def work(self, inputs: SceneGeometry) -> tuple[CarrierCloud, FloorMap]:
        from godhs_bt.mapping.floor import MAP_RESOLUTION_M
        from godhs_bt.planning.clouds import carrier_cloud

        cloud = carrier_cloud(inputs, self.p.carrier, self.p.spacing_m, self.p.swept)
        return cloud, inputs.floor_map(MAP_RESOLUTION_M)

    def done(self, result: tuple[CarrierCloud, FloorMap]) -> str:
        cloud, floor = result
        assert cloud.box is not None
        self.write("cloud", cloud)
        self.write("floor", floor)
        self.write("opening", cloud.box.opening)
        return f"{len(cloud.points)} points, {int(cloud.footprint.cells.sum())} footprint cells"


class PredictFeatureMap(PlanningStage["tuple[CarrierCloud, FloorMap]", "FeatureMap"]):
    """M_F of one feature of the carrier (top, bottom, sides, inside): SUCCESS at once.

    FAILURE with the reason for a degenerate cloud or a feature the carrier has not (an inside
    without an opening or shelves, sides with no free floor beside it).
    """

    type_id = "PredictFeatureMap"
    background = False
    params = (Param("feature", str, "the feature", choices=FEATURES),)
    keys = (
        CLOUD,
        FLOOR,
        Key("feature_map", "write", "the feature's points (FeatureMap)", default="{feature_map}"),
        REASON,
    )

    def gather(self) -> tuple[CarrierCloud, FloorMap]:
        return self.read("cloud"), self.read("floor")

    def work(self, inputs: tuple[CarrierCloud, FloorMap]) -> FeatureMap:
        from godhs_bt.mapping.floor import floor_grid
        from godhs_bt.planning.features import predict_feature_map

        cloud, floor = inputs
        return predict_feature_map(
            self.p.feature, cloud.points, cloud.footprint, cloud.box, floor=floor_grid(floor)
        )

    def done(self, result: FeatureMap) -> str:
        self.write("feature_map", result)
        return f"{len(result)} points of {self.p.feature}"


# The carriers a feature's failure may name as taking its floor: those the robot mapped within
# this of the carrier's cloud [m], beyond the arm's reach from any CH pose round it.
NEIGHBOURS_M = 3.0

# The robot's carrier list, read by both pose stages for the names of what stands round a carrier.
CARRIERS = Key("carriers", "read", "the robot's carrier list (CarrierMap), for the names of its neighbours",
               default="{carrier_map}")  # fmt: skip


def _occupants(behaviour: Behaviour, cloud: CarrierCloud) -> Occupants:
    """The footprints of the robot's other mapped carriers near ``cloud``'s, by name: a feature
    with no free CH pose names what takes its floor (a bed, not "occupied floor at x, y")."""
    import numpy as np

    carriers = behaviour.read("carriers", None)
    instances = getattr(carriers, "instances", None) or {}
    centre = np.asarray(cloud.centroid_xy, dtype=float)
    near: dict[str, np.ndarray] = {}
    for name, instance in instances.items():
        if name == cloud.carrier:
            continue
        outline = np.asarray(instance.footprint(), dtype=float)
        if len(outline) and float(np.min(np.linalg.norm(outline - centre, axis=1))) <= NEIGHBOURS_M:
            near[name] = outline
    return near


def _start(behaviour: Behaviour) -> Pose | None:
    """Where the robot stands, the start of the routes a CH pose must be reachable by (None in a
    world without a base: every free cell is)."""
    return behaviour.world.base_pose() if isinstance(behaviour.world, Base) else None


class DetermineEEPoses(PlanningStage["EEInputs", "EEPlan"]):
    """EE (camera) poses that together see the feature, among those the arm can reach: RUNNING, then SUCCESS.

    FAILURE with the reason when no candidate is within reach or none sees the feature.
    """

    type_id = "DetermineEEPoses"
    params = (
        *CAMERA_PARAMS,
        Param("occlusion", bool, "test sight lines against the carrier; false plans where to stand before "
              "a door is opened (the inside is hidden behind it)", default=True),
    )  # fmt: skip
    keys = (
        CLOUD,
        FLOOR,
        Key(
            "feature_map",
            "read",
            "the feature's points",
            default="{feature_map}",
            written_by="PredictFeatureMap",
        ),
        Key("ee_plan", "write", "the EE poses and what each sees (EEPlan)", default="{ee_plan}"),
        CARRIERS,
        REASON,
    )

    def gather(self) -> EEInputs:
        start = _start(self)
        cloud = self.read("cloud")
        return (
            cloud,
            self.read("feature_map"),
            self.read("floor"),
            self.options(),
            start,
            _occupants(self, cloud),
        )

    def options(self) -> InspectionOptions:
        """The camera to plan for: the field of view asked for, or darko.yaml's."""
        from godhs_bt.planning.inspection import InspectionOptions
        from godhs_bt.planning.viewpoints import CameraModel

        config = self.services.caches.robot_model().kinematics.config
        fov = tuple(self.p.fov_deg) if self.p.fov_deg else config.camera.fov_deg
        return InspectionOptions(CameraModel(fov[0], fov[1], config.camera.near_m, self.p.max_depth_m))

    def work(self, inputs: EEInputs) -> EEPlan:
        from godhs_bt.mapping.floor import floor_grid
        from godhs_bt.navigation.reach import reachable_grid
        from godhs_bt.planning.chassis import FreeSpace
        from godhs_bt.planning.inspection import ee_stage
        from godhs_bt.planning.occluders import sight_columns

        caches = self.services.caches
        cloud, feature, floor, options, start, occupants = inputs
        kinematics, reach = caches.robot_model()
        occlusion = self.p.occlusion
        # The EE poses kept are those a CH candidate reaches, and DetermineCHPoses keeps to the
        # candidates a route from here can end at: so does this stage.
        reachable = reachable_grid(floor, cloud, start, caches=caches) if start is not None else None

        def make() -> EEPlan:
            free = FreeSpace(grid=floor_grid(floor), reachable=reachable, occupants=occupants)
            depth = options.camera.max_depth_m
            columns = sight_columns(floor, cloud, feature.points, depth) if occlusion else None
            plan = ee_stage(
                cloud, feature, free, kinematics, reach, options, occlusion=occlusion, columns=columns
            )
            return plan[0]

        key = caches.plans.key("ee", cloud, feature, floor, reachable, options, occlusion)
        plan: EEPlan = caches.plans.ee_plan(key, make)
        return plan

    def done(self, result: EEPlan) -> str:
        self.write("ee_plan", result)
        note = f" ({result.reason})" if result.reason else ""
        return f"{len(result.poses)} EE poses cover {result.share:.0%}{note}"


class DetermineCHPoses(PlanningStage["CHInputs", "tuple[EEPlan, CHPlan]"]):
    """CH poses from which the arm reaches the EE poses, each pair verified by IK: RUNNING, then SUCCESS.

    FAILURE with the reason when no free CH pose stands round the carrier, none reaches an EE
    pose, or IK fails for every EE pose.
    """

    type_id = "DetermineCHPoses"
    keys = (
        CLOUD,
        FLOOR,
        Key(
            "ee_plan",
            "readwrite",
            "the EE poses; written with the replacements of those IK refused",
            default="{ee_plan}",
            written_by="DetermineEEPoses",
        ),
        Key("ch_plan", "write", "the CH poses and their EE poses with IK (CHPlan)", default="{ch_plan}"),
        CARRIERS,
        REASON,
    )

    def gather(self) -> CHInputs:
        start = _start(self)
        cloud = self.read("cloud")
        return (cloud, self.read("ee_plan"), self.read("floor"), start, _occupants(self, cloud))

    def work(self, inputs: CHInputs) -> tuple[EEPlan, CHPlan]:
        from godhs_bt.mapping.floor import floor_grid
        from godhs_bt.navigation.reach import reachable_grid
        from godhs_bt.planning.chassis import FreeSpace
        from godhs_bt.planning.inspection import InspectionOptions, ch_stage
        from godhs_bt.planning.viewpoints import CameraModel

        caches = self.services.caches
        cloud, ee, floor, start, occupants = inputs
        kinematics, reach = caches.robot_model()
        options = InspectionOptions(CameraModel.from_config(kinematics.config))
        # Only where a route from here can end: a CH pose beyond an opened door that closes the
        # way to it was planned, and no route reached it.
        reachable = reachable_grid(floor, cloud, start, caches=caches) if start is not None else None
        free = FreeSpace(grid=floor_grid(floor), reachable=reachable, occupants=occupants)
        key = caches.plans.key("ch", cloud, floor, reachable, options)
        result: tuple[EEPlan, CHPlan] = caches.plans.ch_plan(
            ee, key, lambda plan: ch_stage(cloud, plan, free, kinematics, reach, options)
        )
        return result

    def done(self, result: tuple[EEPlan, CHPlan]) -> str:
        ee, ch = result
        self.write("ee_plan", ee)
        self.write("ch_plan", ch)
        pairs = sum(len(a) for a in ch.assignments)
        unreached = f", {len(ch.unreached)} EE poses unreached" if ch.unreached else ""
        return f"{len(ch.poses)} CH poses reach {pairs} EE poses{unreached}"


class SortPoses(PlanningStage["SortInputs", "PlanViews"]):
    """Order the plan's CH and EE poses and write it as views to visit: RUNNING, then SUCCESS.

    ``order``: ``unsorted`` (the planner's own), ``ee`` (lexicographic EE poses per CH pose),
    ``ch`` (CH poses by polar angle round the carrier, eq. 4), ``both`` (the paper's) or
    ``optimal`` (the shortest tours): CH distances are the routes NavigateToCHPose drives
    (:func:`~godhs_bt.navigation.routes.route_distances`, with its default step out), EE
    distances the camera's path as the arm moves between the IK solutions (``camera_distances``).
    """

    type_id = "SortPoses"
    params = (Param("order", str, "the order", default="both", choices=POSE_ORDERS),)
    keys = (
        CLOUD,
        FLOOR,
        Key("ee_plan", "read", "the EE poses", default="{ee_plan}", written_by="DetermineCHPoses"),
        Key("ch_plan", "read", "the CH poses", default="{ch_plan}", written_by="DetermineCHPoses"),
        Key("plan", "write", "the ordered plan: {carrier, order, views: [{id, ch, ee, joints}]}",
            default="{pose_plan}", log=False),
        REASON,
    )  # fmt: skip
    requires = (Base,)

    def gather(self) -> SortInputs:
        start = self.capability(Base).base_pose()
        return (self.read("cloud"), self.read("ee_plan"), self.read("ch_plan"), self.read("floor"), start)

    def work(self, inputs: SortInputs) -> PlanViews:
        from godhs_bt.navigation.routes import route_distances
        from godhs_bt.planning.inspection import InspectionPlan, camera_distances, sort_plan
        from godhs_bt.planning.views import plan_views

        caches = self.services.caches
        cloud, ee, ch, floor, start = inputs
        kinematics = caches.robot_model().kinematics
        plan = InspectionPlan(cloud.carrier, None, ee, ch, (0, 0), {})  # type: ignore[arg-type]
        arc = camera_distances(kinematics)
        distances = route_distances(floor, cloud, caches=caches)
        steps = sort_plan(plan, self.p.order, start, tuple(cloud.centroid_xy), distances, arc)
        return plan_views(cloud.carrier, self.p.order, steps, kinematics)

    def done(self, result: PlanViews) -> str:
        self.write("plan", result)
        views = result["views"]
        return f"{len({v['ch_index'] for v in views})} CH poses, {len(views)} views, order {self.p.order}"


__all__ = [
    "DetermineCHPoses",
    "DetermineEEPoses",
    "GetCarrierCloud",
    "PredictFeatureMap",
    "SortPoses",
]
