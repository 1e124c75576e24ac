"""What the planner benchmark does with each feature: where the robot starts in front of the
carrier, how an order is executed and its track recorded, and what of a feature map some
reachable camera pose could see.

Both of its runs, Table II's (:mod:`godhs_bt.bench.planner`, plans executed) and the sweep over
every feature (:mod:`godhs_bt.bench.planner_all_features`, plans only), start each feature from
the same place with the same door opened, so that a plan of the one is the plan of the other.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from godhs_bt.events import Error, StatusChange

if TYPE_CHECKING:
    from godhs_bt.caches import Caches

# How far in front of a face of the carrier the robot may begin, the first free one [m], and how
# far aside of the face's centre line.
START_M = (1.2, 1.6, 2.0, 0.8, 2.5)
START_SIDE_M = (0.0, 0.5, -0.5)
# How far the start keeps the robot off everything, beyond its outline [m].
START_CLEARANCE_M = 0.1
# Before a door or drawer to open: distances from the front and offsets from its centre line
# within the world's reach of its handle (1.2 m from the base's centre) [m].
START_NEAR_M = (0.6, 0.7, 0.8, 0.9, 1.0)
START_NEAR_SIDE_M = (0.0, 0.25, -0.25, 0.5, -0.5)
# A capture counts as taken at a planned EE pose when the camera is this close to it [m].
CAPTURED_M = 0.02
MAX_TOUR_TICKS = 20_000
# Camera poses sampled per feature to tell its observable points, and how many of them IK is
# asked about where they see what the plan does not (:func:`observability`).
OBSERVABLE_SAMPLES = 20_000
OBSERVABLE_IK_CHECKS = 100


@contextmanager
def one_core() -> Iterator[int]:
    """Run on one CPU (the lowest of this process's), so that plan times are one core's."""
    cores = os.sched_getaffinity(0)
    core = min(cores)
    os.sched_setaffinity(0, {core})
    try:
        yield core
    finally:
        os.sched_setaffinity(0, cores)


def free_start(
    floor: Any, cloud: Any, model: Any, opening: bool = False, *, caches: Caches
) -> tuple[float, float, float]:
    """Where each order starts: in front of one of the carrier's faces, on the face's centre
    line or half a metre to either side, its arm towards it; the first place, by face (front,
    left, right, back), offset and then distance of :data:`START_M`, where the robot, so
    turned, is clear of everything (a sofa's coffee table stands at 1.2 m; a chair's front is
    its table's side).

    With ``opening`` (the inside of a carrier with a door or drawer, opened from the start),
    places before the front within the world's reach of its handle come first
    (:data:`START_NEAR_M`, :data:`START_NEAR_SIDE_M`): from a start 2.5 m off, a nightstand
    between a bed and a wall could not be opened.

    Raises:
        GodhsError: no such place, naming the distances tried.
    """
    import math

    from scipy import ndimage

    from godhs_bt.errors import GodhsError
    from godhs_bt.navigation.space import drive_space

    x0, y0, yaw0 = (float(v) for v in model.pose)
    length, width = float(model.size_m[0]), float(model.size_m[1])
    r = floor.resolution_m
    spaces: dict[float, Any] = {}
    faces: list[tuple[float, float, tuple[float, ...], tuple[float, ...]]] = [
        (0.0, length / 2, START_SIDE_M, START_M),
        (math.pi / 2, width / 2, START_SIDE_M, START_M),
        (-math.pi / 2, width / 2, START_SIDE_M, START_M),
        (math.pi, length / 2, START_SIDE_M, START_M),
    ]
    if opening:
        faces.insert(0, (0.0, length / 2, START_NEAR_SIDE_M, START_NEAR_M))
    # START_CLEARANCE_M round the robot's outline first: a start at the very edge of a door's
    # sampled sweep has the opening door's panel hit the base (the family house's wardrobe, 2 cm
    # off it, could not be opened); then none, in a kitchen too tight for it.
    for margin in (max(1, round(START_CLEARANCE_M / r)), 0):
        for turn, half, sides, distances in faces:
            yaw = math.remainder(yaw0 + turn, math.tau)
            if yaw not in spaces:
                # A place to stand while the door opens: off its sweep.
                spaces[yaw] = drive_space(floor, yaw, cloud, sweep=True, caches=caches)
            blocked = ndimage.binary_dilation(spaces[yaw], iterations=margin) if margin else spaces[yaw]
            for side in sides:
                for distance in distances:
                    reach = half + distance
                    x = x0 + reach * math.cos(yaw) - side * math.sin(yaw)
                    y = y0 + reach * math.sin(yaw) + side * math.cos(yaw)
                    i, j = int(x // r) - floor.offset_cells[0], int(y // r) - floor.offset_cells[1]
                    inside = 0 <= i < blocked.shape[0] and 0 <= j < blocked.shape[1]
                    if inside and floor.free[i, j] and not blocked[i, j]:
                        return (x, y, yaw)
    raise GodhsError(
        f"no free start round {model.id}: the robot does not fit at "
        + ", ".join(f"{d:g}" for d in START_M)
        + " m from any of its faces, on their centre lines or "
        + ", ".join(f"{abs(s):g}" for s in START_SIDE_M if s > 0)
        + " m aside"
    )


def close_again(world: Any, carrier: str, start: tuple[float, float, float]) -> None:
    """Close ``carrier`` after its inside was planned, the robot back at ``start`` (clear of the
    door's sweep), advancing the world until the door or drawer is shut: a close only started
    left it open for the carrier's next features (a counter's sides planned round its open
    door, every view of them occluded)."""
    place_robot(world, start)
    motion = world.close_carrier(carrier)
    for _ in range(600):
        if motion.state.done:
            break
        world.advance()


def place_robot(world: Any, pose: tuple[float, float, float]) -> None:
    """Put the base at ``pose`` and the arm at home at once, holding there (each order's start)."""
    config = world.config
    world.robot.reset_joints(config.base.joints, list(pose))
    world.robot.reset_joints(config.arm.joints, list(config.arm.home))
    world.stop_base()
    world.stop_arm()


@dataclass
class Execution:
    """One order executed: the track, its sim time [s], the EE indices captured, the views that
    failed, and the camera's optical frame (4 x 4, world) at each capture."""

    track: Any
    sim_s: float
    captured: set[int]
    failed: dict[str, str]
    frames: list[Any]


def execute(
    world: Any, tour: Any, views: dict[str, Any], floor: Any, cloud: Any, ee_positions: Any, caches: Caches
) -> Execution:
    """Run trees/inspect.yaml's ``tour`` on ``views`` (plan_views) from where the robot is.

    ``ee_positions``: the plan's EE positions by EE index (N x 3), to tell which were captured.
    ``caches``: the run's caches, which the tour's routes are remembered in.
    """
    import numpy as np
    import py_trees

    from godhs_bt.bt.runner import Episode
    from godhs_bt.planning.path_ratios import Track
    from godhs_bt.services import Services
    from godhs_bt.world import provided_by

    camera = world.config.camera.frame
    arm = caches.robot_model().kinematics.with_base_locked((0.0, 0.0, 0.0))
    base = [world.base_pose()]
    cameras = [world.robot.link_pose(camera)[:3, 3].copy()]
    joints = [arm.q(world.arm_joints())]
    captures: list[int] = []
    frames: list[Any] = []
    last: list[Any] = [None]

    def sample(_: Any) -> None:
        base.append(world.base_pose())
        cameras.append(world.robot.link_pose(camera)[:3, 3].copy())
        joints.append(arm.q(world.arm_joints()))
        images = py_trees.blackboard.Blackboard.storage.get("/images")
        if images is not None and images is not last[0]:
            last[0] = images
            captures.append(len(base) - 1)
            frames.append(world.robot.link_pose(camera).copy())

    root = tour.build("tour", provided_by(world), type(world).__name__)
    initial = {"/pose_plan": views, "/floor_map": floor, "/carrier_cloud": cloud}
    episode = Episode(root, world, initial, Services(caches=caches))
    failed: dict[str, str] = {}

    def keep(event: dict[str, Any]) -> None:
        # NavigateToCHPose reports an error event, NavigateToEEPose only its failure's feedback.
        if event["event"] == Error.kind and event["node"]:
            failed.setdefault(event["node"], event["message"])
        elif (
            event["event"] == StatusChange.kind and event["new"] == "failure" and "Navigate" in event["node"]
        ):
            failed.setdefault(event["node"], event["feedback"])

    episode.events.listen(keep)
    began = world.sim_time_s
    episode.run(max_ticks=MAX_TOUR_TICKS, on_tick=sample)
    track = Track(np.array(base), np.array(cameras), tuple(captures), np.array(joints))
    captured = set()
    for row in captures:
        distances = np.linalg.norm(ee_positions - track.camera[row], axis=1)
        if len(distances) and distances.min() <= CAPTURED_M:
            captured.add(int(np.argmin(distances)))
    return Execution(track, world.sim_time_s - began, captured, failed, frames)


def failed_stage(exc: Exception) -> str:
    """Where a feature's plan failed, in words: which planner stage, or the benchmark's set-up."""
    from godhs_bt.planning.errors import ChassisError, FeatureMapError, ViewpointError

    if isinstance(exc, FeatureMapError):
        return "feature map"
    if isinstance(exc, ViewpointError):
        return "EE poses (no pose sees it)"
    if isinstance(exc, ChassisError):
        return "CH poses and IK"
    return "set-up (start, door)"


def observability(
    cloud: Any,
    feature_map: Any,
    grid: Any,
    kinematics: Any,
    reach: Any,
    options: Any,
    reached: Any,
    seen: Any,
) -> dict[str, Any]:
    """What of ``feature_map`` some reachable camera pose sees, and the share of it ``seen``.

    Observable: what :func:`~godhs_bt.planning.observability.observable_points` finds with
    :data:`OBSERVABLE_SAMPLES` poses, and what poses the robot can take see (``reached``,
    bool per point: the plan's IK-reached EE poses, the executed captures). ``seen``: bool per
    point, the coverage measured.
    """
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.observability import observable_points

    found = observable_points(
        cloud, feature_map, FreeSpace(grid=grid), kinematics, reach, options, samples=OBSERVABLE_SAMPLES,
        covered=reached, ik_budget=OBSERVABLE_IK_CHECKS,
    )  # fmt: skip
    observable = found.observable | reached
    return {
        "observable_share": round(float(observable.mean()), 4) if len(observable) else 0.0,
        "coverage_of_observable": round(float(seen[observable].mean()), 4) if observable.any() else None,
        "highest_camera_m": round(found.highest_m, 2) if found.reachable else None,
        "observable_ik_checked": found.ik_checked,
        "unobservable_by_ik": found.ik_refuted,
        # With the checks used up, points some unchecked sample sees stay observable: the share
        # is then an upper bound, and the coverage of it a lower one.
        "observable_upper_bound": found.ik_checked >= OBSERVABLE_IK_CHECKS,
    }


def percentile(values: list[float], share: float) -> float | None:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(share * len(ordered)))] if ordered else None
