"""One feature's inspection plan: the five stages of the paper's Sec. III-B in a row, and its orders.

:func:`plan_feature` runs PredictFeatureMap, DetermineEEPoses, DetermineCHPoses and the IK of
each (CH, EE) pair on a carrier's cloud (:class:`CarrierCloud`) and the free floor, and
:func:`sort_plan` gives the plan an order: the paper's four configurations of Table II
(``unsorted``: the planner's own order, the greedy cover's; ``ee``: EE poses of each CH pose
lexicographically; ``ch``: CH poses by polar angle round the carrier's centroid, eq. 4;
``both``) and ``optimal``, the shortest tours (exact for up to 10 poses). The behaviours of
``godhs_bt.behaviours.planning`` and ``godhs-bt bench planner`` both call these, so the tree
and the benchmark plan alike.

Two choices made here, beyond the paper:

* EE candidates are kept only when some free CH candidate reaches them by the fast reach test
  (:func:`~godhs_bt.planning.chassis_candidates.reach_matrix`), before the greedy cover: the cover then
  picks among poses the robot can take, at any height, instead of among a fixed list of
  heights guessed to be reachable.
* CH distances: a straight line between two chassis poses may cut through the carrier, and
  a base that holds its heading on the way and turns only where it can drives further still,
  so the caller may pass ``ch_distances``, which maps N x 3 poses (x, y, yaw) to an N x N
  matrix of what the base drives from each to each (the tree's: the routes NavigateToCHPose
  drives, :func:`godhs_bt.navigation.routes.route_distances`); without it, distances are
  Euclidean.

How a plan is measured is apart: Table II's ratios of a plan the robot executed in
:mod:`godhs_bt.planning.path_ratios`, what of a feature any reachable camera pose could see in
:mod:`godhs_bt.planning.observability`.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from godhs_bt.planning.chassis import (
    ArmReach,
    ChassisOptions,
    CHPlan,
    CHPose,
    FreeSpace,
    scene_obstacles,
)
from godhs_bt.planning.chassis_blockers import no_pose_reason
from godhs_bt.planning.chassis_candidates import free_ch_candidates, reach_matrix
from godhs_bt.planning.chassis_plan import CHPlanner
from godhs_bt.planning.collision import SceneCollision, SceneObstacles, collision_support
from godhs_bt.planning.errors import ChassisError, OrderingError, ViewpointError
from godhs_bt.planning.features import (
    CarrierBox,
    FeatureMap,
    FootprintGrid,
    checked_cloud,
    predict_feature_map,
    standing_on,
)
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.planning.ordering import lexicographic_order, optimal_order, polar_order
from godhs_bt.planning.viewpoint_cover import ViewpointOptions, candidate_ee_poses, determine_ee_poses
from godhs_bt.planning.viewpoints import CameraModel, EEPlan, EEPose, Occluder, feature_in_view
from godhs_bt.vocabulary import POSE_ORDERS

Distances = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class CarrierCloud:
    """What the planner knows of one carrier: M_C, M_C* and, when known, its box.

    Attributes:
        carrier: the carrier's name.
        points: M_C, N x 3 world points [m].
        footprint: M_C*, its occupied floor cells.
        box: its box (for the inside and the sides features); None when unknown.
        source: where the cloud came from, in words (for logs and the benchmark's report).
        sweep: where its door or drawer passes while it opens, N x 3 [m] (in the footprint
            already; here for the folded arm's test at its height); None when unknown or none.
    """

    carrier: str
    points: np.ndarray
    footprint: FootprintGrid
    box: CarrierBox | None = None
    source: str = ""
    sweep: np.ndarray | None = None

    @classmethod
    def from_points(
        cls, carrier: str, points: np.ndarray, resolution_m: float = 0.05, box: CarrierBox | None = None,
        source: str = "",
    ) -> CarrierCloud:  # fmt: skip
        """M_C* from M_C: the cells its points fall in (see :meth:`FootprintGrid.from_points`)."""
        points = checked_cloud(points)
        return cls(carrier, points, FootprintGrid.from_points(points, resolution_m), box, source)

    @property
    def occupied_points(self) -> np.ndarray:
        """M_C and the sweep of its door or drawer, N x 3 [m]: what stands round the carrier at any height."""
        return self.points if self.sweep is None else np.concatenate([self.points, self.sweep])

    @property
    def centroid_xy(self) -> np.ndarray:
        """(x_bar, y_bar) of eq. 4 [m]."""
        return np.asarray(self.points[:, :2].mean(axis=0))


@dataclass(frozen=True)
class InspectionOptions:
    """The camera and the options of each stage.

    Attributes:
        camera: the field of view and depth range.
        viewpoints: EE candidate rings, heights, pitches, the share to cover.
        chassis: CH candidate rings, margins, IK.
        voxel_m: the occluder's voxel [m]; the cloud must be at most half of it apart.
        floor_sides: drop sides points off the free floor.
        replace_rounds: how many times EE poses that IK refuses from every CH pose tried are
            replaced by the cover's next best candidates (:func:`ch_stage`).
    """

    camera: CameraModel
    viewpoints: ViewpointOptions = field(default_factory=ViewpointOptions)
    chassis: ChassisOptions = field(default_factory=lambda: ChassisOptions(spacing_m=0.1))
    voxel_m: float = 0.02
    floor_sides: bool = True
    replace_rounds: int = 3


@dataclass
class InspectionPlan:
    """P_CH^EE of one feature, unordered, with what each stage found.

    Attributes:
        carrier: the carrier's name.
        feature_map: M_F as the EE stage planned for it (for a top no camera gets above, what
            stands on it: :func:`~godhs_bt.planning.features.standing_on`).
        ee: the EE plan (poses, what each sees, the share covered).
        ch: the CH plan (poses, their EE poses with IK solutions, what stayed unreached).
        ee_candidates: EE candidates generated, and kept after the reach test.
        stage_ms: wall time of each stage [ms].
    """

    carrier: str
    feature_map: FeatureMap
    ee: EEPlan
    ch: CHPlan
    ee_candidates: tuple[int, int]
    stage_ms: dict[str, float]

    @property
    def coverage(self) -> float:
        """The share of M_F seen by the EE poses that some CH pose reaches with IK."""
        reached = [index for pairs in self.ch.assignments for index, _ in pairs]
        covered = np.zeros(len(self.feature_map), dtype=bool)
        for index in reached:
            covered[self.ee.seen[index]] = True
        return float(covered.mean()) if len(covered) else 0.0


@dataclass(frozen=True)
class Step:
    """One CH pose of an ordered plan and its EE poses in the order to visit them.

    Attributes:
        ch: the chassis pose.
        ee: (EE index in the plan, EE pose, arm configuration in the arm-only model's order).
    """

    ch: CHPose
    ee: tuple[tuple[int, EEPose, np.ndarray | None], ...]


def plan_feature(
    cloud: CarrierCloud,
    feature: str,
    free: FreeSpace,
    kinematics: Kinematics,
    reach: ArmReach,
    options: InspectionOptions,
    floor: FootprintGrid | None = None,
) -> InspectionPlan:
    """PredictFeatureMap, DetermineEEPoses, DetermineCHPoses and the IK of each pair.

    Args:
        cloud: the carrier.
        feature: ``top``, ``sides``, ``bottom`` or ``inside``.
        free: where the base may stand.
        kinematics: DARKO's full model.
        reach: the arm's reach (:meth:`ArmReach.from_kinematics`).
        options: the camera and the stages' options.
        floor: the free floor as a grid, for the sides feature.

    Raises:
        PlanningError: the stage that failed, with why (an empty cloud, a feature no pose can
            see or reach, no free CH pose, IK failing everywhere).
    """
    times: dict[str, float] = {}
    clock = time.perf_counter()

    def lap(stage: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        times[stage] = (now - clock) * 1e3
        clock = now

    feature_map = predict_feature_map(
        feature, cloud.points, cloud.footprint, cloud.box, floor=floor if options.floor_sides else None
    )
    lap("feature_map")
    # Both stages test the same free CH candidates: once here.
    candidates = free_ch_candidates(
        cloud.footprint, free, kinematics.config, options.chassis, reach.overhang, cloud.occupied_points
    )
    ee, counts = ee_stage(cloud, feature_map, free, kinematics, reach, options, lap, ch_candidates=candidates)
    ee, ch = ch_stage(cloud, ee, free, kinematics, reach, options, ch_candidates=candidates)
    lap("ch_poses_ik")
    # The map the EE stage planned for: a top's own, or what stands on it.
    planned = ee.feature_map if ee.feature_map is not None else feature_map
    return InspectionPlan(cloud.carrier, planned, ee, ch, counts, times)


def ee_stage(
    cloud: CarrierCloud,
    feature_map: FeatureMap,
    free: FreeSpace,
    kinematics: Kinematics,
    reach: ArmReach,
    options: InspectionOptions,
    lap: Callable[[str], None] = lambda stage: None,
    occlusion: bool = True,
    ch_candidates: tuple[list[CHPose], int] | None = None,
    columns: tuple[np.ndarray, float, np.ndarray] | None = None,
) -> tuple[EEPlan, tuple[int, int]]:
    """DetermineEEPoses on the candidates some free CH candidate reaches; (plan, (candidates, kept)).

    ``ch_candidates``: :func:`~godhs_bt.planning.chassis_candidates.free_ch_candidates` of the
    cloud and options, when the caller has them. ``columns``: the walls and furniture round the carrier
    that hide it too (:class:`~godhs_bt.planning.viewpoints.Occluder`), with ``occlusion``.

    Raises:
        ViewpointError: no candidate within reach, or none sees the feature.
    """
    occluder = feature_occluder(cloud, feature_map.feature, options.voxel_m, columns) if occlusion else None
    lap("occluder")
    free_poses, _ = ch_candidates or free_ch_candidates(
        cloud.footprint, free, kinematics.config, options.chassis, reach.overhang, cloud.occupied_points
    )

    def within_reach(candidates: list[EEPose]) -> tuple[list[EEPose], int]:
        """The candidates a free CH candidate reaches, and of those the ones leaving the hand free."""
        reaches = np.asarray(reach_matrix(candidates, free_poses, reach, options.chassis)[0])
        kept = [pose for index, pose in enumerate(candidates) if reaches[:, index].any()]
        in_reach = len(kept)
        chassis = options.chassis
        if kept and chassis.verify_ik and chassis.scene_collision and collision_support() == "":
            reaching = [free_poses[c] for c in np.flatnonzero(reaches.any(axis=1))]
            free_hand = wrist_free(cloud, kept, kinematics, options, free, reaching, reach)
            kept = [pose for pose, free in zip(kept, free_hand, strict=True) if free]
        return kept, in_reach

    candidates = candidate_ee_poses(feature_map, options.viewpoints)
    kept, in_reach = within_reach(candidates)
    if feature_map.feature == "top" and kept and feature_map.points[:, 2].min() > max(p.z for p in kept):
        # No camera gets above the top, so none sees its surface: what stands on it shows above
        # its edge instead, to a camera below looking up (a plant or a candlestick on a 1.8 m
        # shelf), and those views are planned. The points keep their order, so the plan's
        # indices stay those of the top's map.
        feature_map = standing_on(feature_map)
        candidates = candidate_ee_poses(feature_map, options.viewpoints)
        kept, in_reach = within_reach(candidates)
    if not kept:
        feature = f"feature '{feature_map.feature}' of {cloud.carrier}"
        if in_reach:
            raise ViewpointError(
                f"no EE candidate of {feature} leaves the hand free: each of the {in_reach} the arm "
                f"reaches from a free chassis pose puts it in the carrier, the floor or a wall"
            )
        # Where the base would have to stand for the arm to reach, and what takes that floor.
        why = no_pose_reason(
            candidates, cloud.footprint, free, kinematics.config, reach, options.chassis,
            cloud.occupied_points, cloud.carrier, cloud.box,
        )  # fmt: skip
        raise ViewpointError(
            f"no EE candidate of {feature} is within the arm's reach from a free chassis pose: "
            + (
                why
                or f"none of {len(candidates)} at heights {min(options.viewpoints.heights_m):g}.."
                f"{max(options.viewpoints.heights_m):g} m from the {len(free_poses)} free ones"
            )
        )
    lap("ee_candidates")
    ee = determine_ee_poses(feature_map, options.camera, occluder, options.viewpoints, candidates=kept)
    lap("ee_poses")
    return ee, (len(candidates), len(kept))


def feature_occluder(
    cloud: CarrierCloud,
    feature: str,
    voxel_m: float,
    columns: tuple[np.ndarray, float, np.ndarray] | None = None,
) -> Occluder:
    """What hides ``feature`` of the carrier from the camera: its cloud, and ``columns`` (see
    :class:`~godhs_bt.planning.viewpoints.Occluder`). For the inside of a carrier with a door or a
    drawer, its carcass too (:meth:`~godhs_bt.planning.features.CarrierBox.carcass`): the inside
    is seen through the front only, also where no capture saw the carcass. Every test of what
    a camera sees of a feature (the plan's, the observable points') takes it from here."""
    points = cloud.points
    if feature == "inside" and cloud.box is not None:
        points = np.concatenate([points, cloud.box.carcass(voxel_m / 2)])
    return Occluder(points, voxel_m, columns=columns)


def wrist_free(
    cloud: CarrierCloud,
    poses: Sequence[EEPose],
    kinematics: Kinematics,
    options: InspectionOptions,
    free: FreeSpace | None = None,
    ch_poses: Sequence[CHPose] = (),
    reach: ArmReach | None = None,
) -> np.ndarray:
    """Which EE poses leave the hand (the shapes rigid with the camera) off the carrier and the
    floor, whatever the arm does (:meth:`~godhs_bt.planning.collision.SceneCollision.wrist_free`):
    the greedy cover then picks among poses the arm can take, not ones IK would refuse.

    With ``free``, ``ch_poses`` and ``reach``, off the walls and other carriers within the
    arm's reach of those CH poses too, as IK tests them (:func:`scene_obstacles`): rings round
    a carrier against a wall put candidates in it, which the cover took and IK refused, pose
    after pose at the same place (a shelf's sides two thirds covered).
    """
    if free is not None and ch_poses and reach is not None:
        shoulders = np.array([reach.shoulder_in_world(pose) for pose in ch_poses])
        obstacles = scene_obstacles(cloud.points, cloud.footprint, free, shoulders, reach, options.chassis)
    else:
        obstacles = SceneObstacles.from_points(cloud.points, floor_xy=tuple(cloud.centroid_xy))
    arm = kinematics.with_base_locked((0.0, 0.0, 0.0))
    scene = SceneCollision(
        arm, obstacles, options.chassis.scene_margin_m, reach.shapes if reach is not None else None
    )
    return scene.wrist_free([pose.matrix() for pose in poses])


def ch_stage(
    cloud: CarrierCloud,
    ee: EEPlan,
    free: FreeSpace,
    kinematics: Kinematics,
    reach: ArmReach,
    options: InspectionOptions,
    ch_candidates: tuple[list[CHPose], int] | None = None,
) -> tuple[EEPlan, CHPlan]:
    """DetermineCHPoses and the IK of each pair; refuses a plan in which IK failed everywhere.

    An EE pose IK refuses from every CH pose tried is a candidate the greedy cover took for
    what it sees, not for whether the arm can take it (the fast reach test passed it: the arm's
    links in its own base, a wall beside the carrier). Its points are then covered again from
    the cover's next best candidates (:meth:`~godhs_bt.planning.viewpoints.EEPlan.replace`),
    and those reached in turn, up to ``options.replace_rounds`` times: without it, a plan lost
    the views of every refused pose (the flat's bed sides 41 % covered where its EE poses saw
    them all). Each EE pose is given the points it sees, so that a CH pose whose own base would
    hide them does not take it where another would not (:mod:`~godhs_bt.planning.own_base`).
    Returns the EE plan with its replacements (``ee`` stays as it was) and the CH plan.

    ``ch_candidates``: as for :func:`ee_stage`.

    Raises:
        ChassisError: no free CH pose, none in reach, or IK failing for every EE pose.
    """
    ee = ee.copy()
    planner = CHPlanner(
        cloud.footprint, free, kinematics, reach, options.chassis, cloud.occupied_points, cloud.points,
        ch_candidates, cloud.carrier, cloud.box,
    )  # fmt: skip
    refused = planner.add(ee.poses, ee.sights(range(len(ee.poses))))
    for _ in range(options.replace_rounds):
        if not refused:
            break
        added = ee.replace(refused)
        refused = planner.add([ee.poses[i] for i in added], ee.sights(added)) if added else []
    if refused:
        ee.replace(refused, cover=False)
    ch = planner.plan()
    if not ch.poses:
        raise _ik_everywhere(len(ee.poses), sorted(set(ch.unreached.values())))
    return ee, ch


def _ik_everywhere(count: int, reasons: Sequence[str]) -> ChassisError:
    return ChassisError(
        f"IK failed for all {count} EE poses from every chosen chassis pose: " + "; ".join(reasons[:3])
    )


def sort_plan(
    plan: InspectionPlan,
    order: str,
    start: Sequence[float],
    centroid_xy: Sequence[float],
    ch_distances: Distances | None = None,
    ee_distances: Distances | None = None,
) -> list[Step]:
    """The plan's CH poses, each with its EE poses, in one of :data:`POSE_ORDERS` (see the module docstring).

    Args:
        plan: the unordered plan.
        order: ``unsorted``, ``ee``, ``ch``, ``both`` or ``optimal``.
        start: where the base is, (x, y, yaw) [m, m, rad]: the polar order starts at its
            angle, the optimal CH tour at it.
        centroid_xy: the carrier cloud's centroid (eq. 4) [m].
        ch_distances: N x 3 poses -> N x N lengths driven (see the module docstring).
        ee_distances: N arm configurations (IK solutions) -> N x N lengths of the camera's
            path from each to each (:func:`camera_distances`), the optimal EE tour's metric;
            None: straight lines between the EE positions.

    Raises:
        OrderingError: an unknown order.
    """
    if order not in POSE_ORDERS:
        raise OrderingError(f"unknown pose order '{order}'", choices=POSE_ORDERS)
    ch_poses = plan.ch.poses
    ch_array = np.array([p.as_tuple() for p in ch_poses]).reshape(-1, 3)
    if order in ("ch", "both"):
        ch_order = polar_order(ch_array[:, :2], centroid_xy, start_xy=start[:2])
    elif order == "optimal":
        matrix = ch_matrix(ch_array, start, ch_distances)
        ch_order = optimal_order(distances=matrix, first_fixed=True)
    else:
        ch_order = list(range(len(ch_poses)))
    steps = []
    for index in ch_order:
        pairs = plan.ch.assignments[index]
        poses = [plan.ee.poses[ee] for ee, _ in pairs]
        solutions = [q for _, q in pairs]
        if order in ("ee", "both"):
            ee_order = lexicographic_order(poses)
        elif order == "optimal" and ee_distances is not None and all(q is not None for q in solutions):
            ee_order = optimal_order(distances=np.asarray(ee_distances(np.array(solutions))))
        elif order == "optimal":
            ee_order = optimal_order(points=np.array([p.position for p in poses]).reshape(-1, 3))
        else:
            ee_order = list(range(len(poses)))
        steps.append(Step(ch_poses[index], tuple((pairs[k][0], poses[k], pairs[k][1]) for k in ee_order)))
    return steps


def ch_matrix(poses: np.ndarray, start: Sequence[float], ch_distances: Distances | None) -> np.ndarray:
    """Lengths driven between the start (row 0) and the CH poses (N x 3: x, y, yaw) [m]."""
    start = [float(v) for v in start]
    nodes = np.vstack(
        [[*start[:2], start[2] if len(start) > 2 else 0.0], np.asarray(poses, float).reshape(-1, 3)]
    )
    if ch_distances is None:
        return np.asarray(np.linalg.norm(nodes[:, None, :2] - nodes[None, :, :2], axis=-1))
    matrix = np.asarray(ch_distances(nodes), dtype=float)
    if matrix.shape != (len(nodes), len(nodes)) or not np.all(np.isfinite(matrix)):
        raise OrderingError(
            f"CH distances must be a finite {len(nodes)} x {len(nodes)} matrix, got {matrix.shape}"
        )
    return matrix


def camera_distances(kinematics: Kinematics, step_rad: float = 0.05) -> Distances:
    """N arm configurations (the arm-only model's order) -> N x N lengths of the camera's path [m]
    as the arm moves from each to each in a straight line in joint space, as the world's arm
    trajectories do (forward kinematics every ``step_rad`` on the joint that moves most).

    The arm's shortest way between two EE poses is this arc, not the straight line between the
    camera's positions, which a joint-space move seldom follows: the optimal EE tour and Table
    II's EE yardstick are measured in it.
    """
    arm = kinematics.with_base_locked((0.0, 0.0, 0.0))
    frame = kinematics.config.camera.frame

    def distances(configurations: np.ndarray) -> np.ndarray:
        qs = np.asarray(configurations, dtype=float)
        matrix = np.zeros((len(qs), len(qs)))
        for a, b in itertools.combinations(range(len(qs)), 2):
            steps = max(1, math.ceil(float(np.max(np.abs(qs[b] - qs[a]))) / step_rad))
            fractions = np.linspace(0.0, 1.0, steps + 1)
            points = np.array([arm.frame_pose(qs[a] + f * (qs[b] - qs[a]), frame)[:3, 3] for f in fractions])
            matrix[a, b] = matrix[b, a] = polyline_m(points)
        return matrix

    return distances


def seen_from(
    feature_map: FeatureMap, views: Sequence[np.ndarray], camera: CameraModel, occluder: Occluder | None
) -> np.ndarray:
    """Which points of ``feature_map`` some camera frame of ``views`` (4 x 4 optical frames, world)
    sees by the planner's own test: the FoV, the depth range and, with ``occluder``, sight lines."""
    seen = np.zeros(len(feature_map), dtype=bool)
    if not len(views) or not len(feature_map):
        return seen
    frames = np.asarray(views, dtype=float).reshape(-1, 4, 4)
    in_view = feature_in_view(feature_map, camera, list(frames))
    for frame, mask in zip(frames, in_view, strict=True):
        candidates = np.flatnonzero(mask & ~seen)
        if len(candidates) and occluder is not None:
            origins = np.repeat(frame[None, :3, 3], len(candidates), axis=0)
            visible = occluder.unoccluded(origins, feature_map.points[candidates], feature_map.on_surface)
            candidates = candidates[visible]
        seen[candidates] = True
    return seen


def polyline_m(points: np.ndarray) -> float:
    """The length of the polyline through ``points`` (N x D) in their order [m]."""
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum()) if len(points) > 1 else 0.0


__all__ = [
    "CarrierCloud",
    "InspectionOptions",
    "InspectionPlan",
    "Step",
    "camera_distances",
    "ch_matrix",
    "ch_stage",
    "ee_stage",
    "feature_occluder",
    "plan_feature",
    "polyline_m",
    "seen_from",
    "sort_plan",
]
