"""GetCarrierPCL (Algorithm 1, line 12): each carrier's cloud M_C and footprint M_C* for the planner.

The work (fuse each carrier's points, look again from a ring of views at a carrier seen too
little) is :class:`godhs_bt.mapping.carrier_clouds.CarrierClouds`, stepped once per tick through
the world's capabilities. This behaviour starts it, steps it, writes the maps and lists its
drives and captures changed, and, when it is done, the clouds and the carriers skipped.
"""

from __future__ import annotations

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Arm, Base, Camera, Lidar
from godhs_bt.events import Error
from godhs_bt.mapping.carrier_clouds import CarrierClouds, CarrierCloudSettings
from godhs_bt.mapping.looking import LOOK_POSE
from godhs_bt.navigation.following import Progress
from godhs_bt.params import Key, Param

from .common import GRID, ITEMS, RESOLUTION, SCENE_MAP, SEMSEG, STATUS, perception, settings

_DEFAULT = CarrierCloudSettings()


class GetCarrierPCL(Behaviour):
    """GetCarrierPCL (Algorithm 1, line 12): each carrier's cloud M_C and footprint M_C* for the planner.

    For every carrier of the carrier list (or those of ``carrier_ids``), the points its views
    already gave the carrier instance are fused (voxel downsampling and statistical outlier
    removal, open3d). A carrier seen in fewer than ``min_points`` is looked at again from a ring of
    ``ring_views`` poses around its box, ``ring_distance_m`` beyond it: the base drives to each
    (scanning into the grid and M_S every ``scan_every`` ticks and when blocked), the wrist camera
    is turned to the carrier in ``look_pose`` and a capture goes through SemSeg into the carrier
    list; then the fusion is tried again. A carrier still too sparse is reported in ``skipped``
    (with the reason, also as an ``error`` event) and left out of ``clouds``, not a failure: the
    search skips it.

    SUCCESS when every carrier is fused or skipped, with ``clouds`` {carrier ID: {"cloud": M x 3
    array [m], "footprint": FootprintGrid}}; RUNNING while it drives and looks. FAILURE when there
    is no carrier list (before it starts), or a carrier ID asked for is not in it (the message
    names the valid ones).
    """

    type_id = "GetCarrierPCL"
    params = (
        Param("carrier_ids", list, "the carriers to fuse ([]: every carrier of the list)", default=[]),
        Param(
            "min_points",
            int,
            "a carrier cloud needs this many points after fusion",
            default=_DEFAULT.min_points,
            minimum=1,
        ),
        Param(
            "voxel_m",
            float,
            "the voxel side the cloud is thinned to [m]",
            default=_DEFAULT.voxel_m,
            minimum=0.001,
        ),
        Param(
            "ring_views",
            int,
            "views around a sparse carrier (0: none)",
            default=_DEFAULT.ring_views,
            minimum=0,
        ),
        Param(
            "ring_distance_m",
            float,
            "the ring's poses stand this far beyond the carrier's box [m]",
            default=_DEFAULT.ring_distance_m,
            minimum=0.3,
        ),
        Param(
            "look_pose",
            list,
            "the arm's joint positions for a view (panda_joint1 is turned)",
            default=LOOK_POSE,
        ),
        Param(
            "footprint_resolution_m",
            float,
            "the footprint grid's cell [m]",
            default=_DEFAULT.footprint_resolution_m,
            minimum=0.005,
        ),
        Param(
            "scan_every",
            int,
            "ticks between two scans while the base drives",
            default=_DEFAULT.scan_every,
            minimum=1,
        ),
        RESOLUTION,
        *SEMSEG,
    )
    keys = (
        GRID,
        SCENE_MAP,
        Key(
            "carriers",
            "readwrite",
            "the carrier list (CarrierMap)",
            default="{carrier_map}",
            written_by="Explore",
        ),
        ITEMS,
        Key("clouds", "write", "carrier ID -> {cloud, footprint}", default="{carrier_clouds}"),
        Key("skipped", "write", "carrier ID -> why it has no cloud", default="{skipped_carriers}", log=True),
    )
    requires = (Base, Arm, Lidar, Camera)

    # Until the node first runs: the work is made in initialise, each time it starts.
    work: CarrierClouds | None = None

    def initialise(self) -> None:
        from godhs_bt.robots.config import load_robot_config

        camera = self.capability(Camera)
        seen = perception(camera, self.p, self.read("carriers"), self.read("items", None))
        pending = [str(c) for c in self.p.carrier_ids] or list(seen.carriers.instances)
        self.unknown = [c for c in pending if c not in seen.carriers.instances]
        self.work = CarrierClouds(
            settings(CarrierCloudSettings, self.p),
            pending,
            seen,
            self.capability(Base),
            self.capability(Arm),
            self.capability(Lidar),
            camera,
            self.read("grid", None),
            self.read("scene_map", None),
            load_robot_config().base.footprint_m,
        )

    def update(self) -> Status:
        work = self.work
        assert work is not None
        if self.unknown:
            self.feedback_message = (
                f"no carrier {', '.join(self.unknown)} in the carrier list; carriers are: "
                f"{', '.join(work.carriers.instances) or 'none'}"
            )
            return Status.FAILURE
        step = work.step()
        for message in step.errors:
            self.events.emit(Error(node=self.name, message=message))
        if step.mapped:
            self.write("grid", work.grid)
            self.write("scene_map", work.scene_map)
        if step.carriers_changed:
            self.write("carriers", work.carriers)
        if step.items_changed:
            self.write("items", work.perception.items)
        if step.progress is Progress.SUCCEEDED:
            self.write("clouds", work.clouds)
            self.write("skipped", work.skipped)
        self.feedback_message = step.message
        return STATUS[step.progress]

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.work is not None:
            self.work.stop()
