"""The pose planner against the paper's Table II: each order executed by the robot, its paths and time.

For carrier features of the bundled scenes (``--quick``: four of the flat's; the full run a
deterministic sample, :data:`FULL_SAMPLE`), each feature is planned once
(:func:`godhs_bt.planning.inspection.plan_feature`, timed on one core) with the GODHS code's
camera (60 x 33.75 deg, 1 m), from the carrier's model surfaces every 1 cm (the world's
SceneGeometry, as the tree's GetCarrierCloud; an inside behind a door or drawer with it
opened first) and the scene's floor plan. Then each configuration (``unsorted``, ``ee``,
``ch``, ``both``, ``optimal``) orders the same poses (SortPoses' :func:`sort_plan`, its CH
metric the routes NavigateToCHPose drives) and the robot executes them, in the kinematic
fidelity by default, from the same start in front of the carrier: trees/inspect.yaml's
``tour`` tree, the views the inspect tree takes (NavigateToCHPose, NavigateToEEPose,
Capture), with the base's pose and the camera's position sampled every tick.

Figures, per configuration (means over the features executed):

* ``ee_ratio``: the camera's path at each CH pose, from its first capture to its last, over
  the shortest path through the same camera positions (straight lines, exact by Held-Karp);
* ``ch_ratio``: the base's path from the start to its last capture, over the shortest tour
  from the start through the same CH poses, measured in routes NavigateToCHPose drives
  (:func:`~godhs_bt.behaviours.planning.route_distances`: its step out, then a path that
  holds a heading and turns where the robot can), exact by Held-Karp;
* ``time_ratio``: the execution's sim time over the ``unsorted`` one's, feature by feature.

Beside them ``plan_ms`` (median and 95th percentile per feature), ``ik_ms_median`` per
(CH, EE) pair, ``coverage_median``: the share of the feature map that the planner's own
visibility test (FoV, depth range, ray casting on the carrier) gives the EE poses the robot
captured at in the executed ``both`` order (the paper's; captures are counted when the
camera stood within 2 cm of the planned pose), and ``scaling_ms``: plan time against the
cloud's size.

Part of a feature map may be seen from no pose the robot can take (the floor deep under a bed
behind its frame, a drawer's back under the carrier's top, a top above the highest camera):
``coverage_of_observable_median`` measures the same captures against the points some reachable
camera pose sees (:func:`observability`); the target stays on ``coverage_median``, over all
the points.

``--all-features`` (:func:`plan_only`) plans every carrier feature without executing: each
gets a plan or the planner's reason.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from godhs_bt.bench.report import at_least, at_most, markdown_table, missed_targets, write_results

PAPER = {
    "unsorted": {"ee_ratio": 2.81, "ch_ratio": 2.37, "time_ratio": 1.00},
    "ee": {"ee_ratio": 1.75, "ch_ratio": 2.41, "time_ratio": 0.87},
    "ch": {"ee_ratio": 2.79, "ch_ratio": 1.60, "time_ratio": 0.83},
    "both": {"ee_ratio": 1.77, "ch_ratio": 1.59, "time_ratio": 0.66},
}
QUICK = [
    ("flat", "kitchen_table", "top"),
    ("flat", "sofa", "top"),
    ("flat", "bed", "top"),
    ("flat", "shoe_shelf", "inside"),
]
# The full run takes every FULL_SAMPLE-th carrier feature of the bundled scenes, in a fixed
# order (scene, then the scene file's carriers, then their features): all of them (419) would
# take over an hour here (about 8 s each: a plan and five executions).
FULL_SAMPLE = 8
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


def every_feature() -> list[tuple[str, str, str]]:
    """Every (scene, carrier, feature) of the bundled scenes, in a fixed order: scene, then the
    scene file's carriers, then their features."""
    from godhs_bt.sim.scene import bundled_scenes, load_scene

    return [
        (name, carrier.id, feature)
        for name, path in sorted(bundled_scenes().items())
        for carrier in load_scene(path).carriers
        for feature in carrier.model.features
    ]


def features(quick: bool) -> list[tuple[str, str, str]]:
    """The (scene, carrier, feature) triples benchmarked (see :data:`QUICK`, :data:`FULL_SAMPLE`)."""
    return list(QUICK) if quick else every_feature()[::FULL_SAMPLE]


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


def free_start(floor: Any, cloud: Any, model: Any, opening: bool = False) -> tuple[float, float, float]:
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

    from godhs_bt.behaviours.planning import drive_space
    from godhs_bt.errors import GodhsError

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
                spaces[yaw] = drive_space(floor, yaw, cloud, sweep=True)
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
    world: Any, tour: Any, views: dict[str, Any], floor: Any, cloud: Any, ee_positions: Any
) -> Execution:
    """Run trees/inspect.yaml's ``tour`` on ``views`` (plan_views) from where the robot is.

    ``ee_positions``: the plan's EE positions by EE index (N x 3), to tell which were captured.
    """
    import numpy as np
    import py_trees

    from godhs_bt.behaviours.planning import robot_model
    from godhs_bt.bt.runner import Episode
    from godhs_bt.planning.inspection import Track
    from godhs_bt.world import provided_by

    camera = world.config.camera.frame
    arm = robot_model()[0].with_base_locked((0.0, 0.0, 0.0))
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
    episode = Episode(root, world, {"/pose_plan": views, "/floor_map": floor, "/carrier_cloud": cloud})
    failed: dict[str, str] = {}

    def keep(event: dict[str, Any]) -> None:
        # NavigateToCHPose reports an error event, NavigateToEEPose only its failure's feedback.
        if event["event"] == "error" and event["node"]:
            failed.setdefault(event["node"], event["message"])
        elif event["event"] == "status" and event["new"] == "failure" and "Navigate" in event["node"]:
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

    Observable: what :func:`~godhs_bt.planning.inspection.observable_points` finds with
    :data:`OBSERVABLE_SAMPLES` poses, and what poses the robot can take see (``reached``,
    bool per point: the plan's IK-reached EE poses, the executed captures). ``seen``: bool per
    point, the coverage measured.
    """
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.inspection import observable_points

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


def _percentile(values: list[float], share: float) -> float | None:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(share * len(ordered)))] if ordered else None


def run(quick: bool, fidelity: str = "kinematic") -> dict[str, Any]:
    """Plan and execute every benchmarked feature in every order; the figures of ``planner.json``."""
    import numpy as np

    from godhs_bt.behaviours.planning import (
        carrier_cloud,
        floor_grid,
        plan_views,
        robot_model,
        route_distances,
    )
    from godhs_bt.bt.spec import load_spec, resolve_spec_path
    from godhs_bt.errors import GodhsError
    from godhs_bt.plan_view import open_to_plan
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.inspection import (
        ORDERS,
        InspectionOptions,
        camera_distances,
        executed_ratios,
        feature_occluder,
        plan_feature,
        seen_from,
        sort_plan,
    )
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.scene import load_scene, resolve_scene_path
    from godhs_bt.sim.world import DarkoWorld

    kinematics, reach = robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    tour = load_spec(resolve_spec_path("inspect"))
    arc = camera_distances(kinematics)
    ratios: dict[str, dict[str, list[float]]] = {o: {"ee": [], "ch": [], "time": []} for o in ORDERS}
    plan_ms: list[float] = []
    ik_ms: list[float] = []
    coverage: list[float] = []
    planned_coverage: list[float] = []
    coverage_observable: list[float] = []
    per_feature: dict[str, dict[str, Any]] = {}
    failures: dict[str, str] = {}
    stages: dict[str, str] = {}
    scaling: dict[str, float] = {}
    worlds: dict[str, Any] = {}
    chosen = features(quick)
    try:
        for scene_name, carrier, feature in chosen:
            name = f"{scene_name}/{carrier}/{feature}"
            if scene_name not in worlds:
                scene = load_scene(resolve_scene_path(scene_name))
                world = DarkoWorld(scene=scene, fidelity=fidelity)
                worlds[scene_name] = (world, scene, world.floor_map(0.05))
            world, scene, floor = worlds[scene_name]
            model = scene.carrier(carrier)
            grid = floor_grid(floor)
            opened = False
            try:
                # With the door's sweep: the robot must not stand where the door swings open.
                opening = feature == "inside" and bool(model.model.opening)
                start = free_start(floor, carrier_cloud(world, carrier, swept=True), model, opening)
                place_robot(world, start)
                if opening:
                    # Closed again afterwards even when it opened only part of the way.
                    opened = True
                    open_to_plan(world, carrier)
                cloud = carrier_cloud(world, carrier)
                occluder = feature_occluder(cloud, feature, options.voxel_m)
                with one_core():
                    began = time.perf_counter()
                    plan = plan_feature(
                        cloud, feature, FreeSpace(grid=grid), kinematics, reach, options, floor=grid
                    )
                    plan_ms.append((time.perf_counter() - began) * 1e3)
                ik_ms += plan.ch.ik_ms
                planned_coverage.append(plan.coverage)
                distances = route_distances(floor, cloud)
                positions = np.array([p.position for p in plan.ee.poses]).reshape(-1, 3)
                row: dict[str, Any] = {"plan_ms": round(plan_ms[-1], 1), "planned_coverage": plan.coverage}
                for order in ORDERS:
                    steps = sort_plan(plan, order, start, cloud.centroid_xy, distances, arc)
                    place_robot(world, start)
                    done = execute(world, tour, plan_views(carrier, order, steps), floor, cloud, positions)
                    r = executed_ratios(done.track, distances, arc)
                    row[order] = {
                        "ee_ratio": r.ee_ratio, "ch_ratio": r.ch_ratio, "ee_m": r.ee_m, "ch_m": r.ch_m,
                        "sim_s": done.sim_s, "captures": len(done.track.captures), "failed": done.failed,
                    }  # fmt: skip
                    if order == "both":
                        # From where the camera was at each capture, not the planned EE pose: the
                        # base stops within its tolerance of a CH pose, which moves the camera by
                        # centimetres.
                        seen = seen_from(plan.feature_map, done.frames, options.camera, occluder)
                        row["coverage"] = float(seen.mean()) if len(seen) else 0.0
                        row["captured_planned"] = len(done.captured)
                covered = seen | plan.ee.covered
                row.update(
                    observability(cloud, plan.feature_map, grid, kinematics, reach, options, covered, seen)
                )
            except GodhsError as exc:
                failures[name] = str(exc)
                stages[name] = failed_stage(exc)
                continue
            finally:
                if opened:
                    close_again(world, carrier, start)
            coverage.append(row["coverage"])
            if row["coverage_of_observable"] is not None:
                coverage_observable.append(row["coverage_of_observable"])
            for order in ORDERS:
                ratios[order]["ee"].append(row[order]["ee_ratio"])
                ratios[order]["ch"].append(row[order]["ch_ratio"])
                unsorted = row["unsorted"]["sim_s"]
                ratios[order]["time"].append(row[order]["sim_s"] / unsorted if unsorted > 0 else 1.0)
            per_feature[name] = row
        world, _, floor = worlds["flat"] if "flat" in worlds else next(iter(worlds.values()))
        grid = floor_grid(floor)
        with one_core():
            for points, spacing in (("1k", 0.048), ("10k", 0.015), ("100k", 0.0048)):
                cloud = carrier_cloud(world, QUICK[0][1], spacing)
                began = time.perf_counter()
                plan_feature(cloud, "top", FreeSpace(grid=grid), kinematics, reach, options, floor=grid)
                scaling[points] = round((time.perf_counter() - began) * 1e3, 1)
                scaling[f"{points}_points"] = len(cloud.points)
    finally:
        for world, *_ in worlds.values():
            world.close()
    configs = {
        order: {
            key: statistics.mean(values) if values else None
            for key, values in (
                ("ee_ratio", ratios[order]["ee"]),
                ("ch_ratio", ratios[order]["ch"]),
                ("time_ratio", ratios[order]["time"]),
            )
        }
        for order in ORDERS
    }
    return {
        "configs": configs,
        "paper": PAPER,
        "features": len(chosen),
        "sampled": None if quick else f"every {FULL_SAMPLE}th carrier feature of the bundled scenes",
        "executed": len(per_feature),
        "failed": failures,
        "failed_stage": stages,
        "planned_share": len(per_feature) / len(chosen) if chosen else None,
        "fidelity": fidelity,
        "plan_ms_median": statistics.median(plan_ms) if plan_ms else None,
        "plan_ms_p95": _percentile(plan_ms, 0.95),
        "ik_ms_median": statistics.median(ik_ms) if ik_ms else None,
        "ik_pairs": len(ik_ms),
        "coverage_median": statistics.median(coverage) if coverage else None,
        "planned_coverage_median": statistics.median(planned_coverage) if planned_coverage else None,
        "coverage_of_observable_median": statistics.median(coverage_observable)
        if coverage_observable
        else None,
        "observable_upper_bound": sum(bool(r.get("observable_upper_bound")) for r in per_feature.values()),
        "scaling_ms": scaling,
        "per_feature": per_feature,
        "clouds": "model surfaces every 1 cm (SceneGeometry), as GetCarrierCloud in the tree",
        "coverage": (
            "the planner's visibility (FoV, depth, occlusion) from the camera's frame at each "
            "capture of 'both'; "
            "coverage_median is over the features with a plan (executed), of all the points of "
            "their maps, and the target is on it; coverage_of_observable_median the same over "
            "the points some reachable camera pose sees (per feature observable_share: "
            f"{OBSERVABLE_SAMPLES} camera poses sampled, aimed at its points from all directions, "
            "kept when the reach test and the hand test pass, with the points the plan's poses "
            f"and the captures see; up to {OBSERVABLE_IK_CHECKS} samples that see what the plan "
            "does not asked of IK, a point only refused ones see counted unobservable, "
            "unobservable_by_ik; observable_upper_bound when the checks ran out, points unchecked "
            "samples see counted observable); planned_share the share of features with a plan; each "
            "feature without a plan is in 'failed' with its reason"
        ),
        "camera": "60 x 33.75 deg, 1 m (the GODHS code's)",
        "plan_cores": 1,
    }


def plan_only(
    chosen: list[tuple[str, str, str]], fidelity: str = "kinematic", observable: bool = True
) -> dict[str, Any]:
    """Plan each of ``chosen`` without executing it, as :func:`run` plans (the same start, door
    opened first, the same options): per feature, planned or not and why, and the counts.

    A feature is ``planned`` when the planner returns a plan (some EE pose seen and reached by
    IK); its ``coverage`` is the share of its map the reached EE poses see by the planner's
    own test, and a plan below the target share says why in ``reason``. One without a plan has
    the planner's reason and the ``stage`` that gave it. With ``observable``, each feature
    whose map could be made has :func:`observability`'s figures too (a top no reachable pose
    sees has ``observable_share`` 0). A carrier with no free start for the executed run is
    planned all the same where nothing must be opened (``no_start`` says why there is none).
    """
    import numpy as np

    from godhs_bt.behaviours.planning import carrier_cloud, floor_grid, robot_model
    from godhs_bt.errors import GodhsError
    from godhs_bt.plan_view import open_to_plan
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.errors import ChassisError, ViewpointError
    from godhs_bt.planning.features import predict_feature_map
    from godhs_bt.planning.inspection import InspectionOptions, plan_feature
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.scene import load_scene, resolve_scene_path
    from godhs_bt.sim.world import DarkoWorld

    kinematics, reach = robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    rows: dict[str, dict[str, Any]] = {}
    began_sweep = time.perf_counter()
    world: Any = None
    current = ""
    try:
        for scene_name, carrier, feature in chosen:
            if scene_name != current:
                if world is not None:
                    world.close()
                scene = load_scene(resolve_scene_path(scene_name))
                world = DarkoWorld(scene=scene, fidelity=fidelity)
                floor, current = world.floor_map(0.05), scene_name
            model = scene.carrier(carrier)
            grid = floor_grid(floor)
            row: dict[str, Any]
            opened = False
            no_start = ""
            try:
                opening = feature == "inside" and bool(model.model.opening)
                try:
                    start = free_start(floor, carrier_cloud(world, carrier, swept=True), model, opening)
                except GodhsError as exc:
                    # The plan does not depend on where the robot is (the floor plan is the
                    # scene's, the cloud the carrier's), only opening a door does; the executed
                    # run has no start there.
                    if opening:
                        raise
                    no_start = str(exc)
                else:
                    place_robot(world, start)
                if opening:
                    # Closed again afterwards even when it opened only part of the way.
                    opened = True
                    open_to_plan(world, carrier)
                cloud = carrier_cloud(world, carrier)
                with one_core():
                    began = time.perf_counter()
                    plan = plan_feature(
                        cloud, feature, FreeSpace(grid=grid), kinematics, reach, options, floor=grid
                    )
                    ms = (time.perf_counter() - began) * 1e3
                row = {
                    "planned": True,
                    "coverage": round(plan.coverage, 4),
                    "plan_ms": round(ms, 1),
                    "points": len(plan.feature_map),
                    "ee_poses": sum(len(a) for a in plan.ch.assignments),
                    "ch_poses": len(plan.ch.poses),
                    "refused_ee_poses": len(plan.ch.unreached),
                }
                if plan.ee.reason:
                    row["reason"] = plan.ee.reason
                if no_start:
                    row["no_start"] = no_start
                if observable:
                    covered = plan.ee.covered
                    row.update(
                        observability(
                            cloud, plan.feature_map, grid, kinematics, reach, options, covered, covered
                        )
                    )
            except GodhsError as exc:
                row = {"planned": False, "stage": failed_stage(exc), "reason": str(exc)}
                if observable and isinstance(exc, (ViewpointError, ChassisError)):
                    # Nothing seen: is there anything a reachable pose could see?
                    feature_map = predict_feature_map(
                        feature, cloud.points, cloud.footprint, cloud.box, floor=grid
                    )
                    none = np.zeros(len(feature_map), dtype=bool)
                    found = observability(cloud, feature_map, grid, kinematics, reach, options, none, none)
                    row.update(found)
            finally:
                if opened:
                    close_again(world, carrier, start)
            rows[f"{scene_name}/{carrier}/{feature}"] = row
    finally:
        if world is not None:
            world.close()
    planned = [row for row in rows.values() if row["planned"]]
    stages: dict[str, int] = {}
    for row in rows.values():
        if not row["planned"]:
            stages[row["stage"]] = stages.get(row["stage"], 0) + 1
    coverage = [row["coverage"] for row in planned]
    of_observable = [row["coverage_of_observable"] for row in planned if row.get("coverage_of_observable")]
    plan_ms = [row["plan_ms"] for row in planned]
    return {
        "features": len(rows),
        "planned": len(planned),
        "without_plan": len(rows) - len(planned),
        "without_plan_by_stage": dict(sorted(stages.items())),
        "planned_without_start": sum(bool(row.get("no_start")) for row in planned),
        "without_plan_none_observable": sum(
            not row["planned"] and row.get("observable_share") == 0.0 for row in rows.values()
        ),
        "coverage_median": statistics.median(coverage) if coverage else None,
        "coverage_at_least_0.9": sum(c >= 0.9 for c in coverage),
        "coverage_of_observable_median": statistics.median(of_observable) if of_observable else None,
        "coverage_of_observable_at_least_0.9": sum(c >= 0.9 for c in of_observable),
        "observable_upper_bound": sum(bool(row.get("observable_upper_bound")) for row in planned),
        "observable_samples": OBSERVABLE_SAMPLES if observable else 0,
        "plan_ms_median": statistics.median(plan_ms) if plan_ms else None,
        "plan_ms_p95": _percentile(plan_ms, 0.95),
        "sweep_s": round(time.perf_counter() - began_sweep, 1),
        "per_feature": rows,
    }


def plan_only_table(results: dict[str, Any]) -> str:
    """The sweep's counts, and each feature without a plan with its reason."""
    rows: list[Any] = [
        ("features", results["features"], "every carrier feature of the bundled scenes"),
        ("planned", results["planned"], "a plan with at least one EE pose seen and reached; "
         f"{results['planned_without_start']} of them round a carrier with no free start for the "
         "executed run (no_start)"),
        ("without a plan", results["without_plan"], "by stage: " + (
            ", ".join(f"{k} {v}" for k, v in results["without_plan_by_stage"].items()) or "none")),
        ("without a plan, nothing observable", results["without_plan_none_observable"],
         "no sampled reachable camera pose sees any point of them"),
        ("coverage_median", results["coverage_median"],
         "of the planned features' points, by the planner's test"),
        ("coverage >= 0.9", results["coverage_at_least_0.9"], f"of {results['planned']} planned"),
        ("coverage_of_observable_median", results["coverage_of_observable_median"],
         "of the points some reachable camera pose sees (sampled)"),
        ("coverage_of_observable >= 0.9", results["coverage_of_observable_at_least_0.9"],
         f"of {results['planned']} planned; for {results['observable_upper_bound']} of them the "
         "IK checks ran out, so their observable share is an upper bound"),
        ("plan_ms_median", results["plan_ms_median"], "one core", at_most(500)),
        ("plan_ms_p95", results["plan_ms_p95"], ""),
        ("sweep_s", results["sweep_s"], "wall time of the sweep"),
    ]  # fmt: skip
    lines = [markdown_table(rows), "", "| feature | stage | reason |", "|---|---|---|"]
    for name, row in results["per_feature"].items():
        if not row["planned"]:
            seen = row.get("observable_share")
            note = f" (observable share {seen:.2f})" if seen is not None else ""
            lines.append(f"| {name} | {row['stage']} | {row['reason']}{note} |")
    return "\n".join(lines)


def _cell(value: Any) -> str:
    return f"{value:.2f}" if isinstance(value, float) else "-"


def table(results: dict[str, Any]) -> tuple[str, list[Any]]:
    """Table II (the paper's rows beside ours) and the figures' rows with their targets."""
    header = [
        f"{name} ({who})" for name in ("EE ratio", "CH ratio", "time ratio") for who in ("paper", "ours")
    ]
    lines = ["| configuration | " + " | ".join(header) + " |", "|---" * 7 + "|"]
    for order, ours in results["configs"].items():
        paper = PAPER.get(order, {})
        cells = [f"{_cell(paper.get(k))} | {_cell(ours[k])}" for k in ("ee_ratio", "ch_ratio", "time_ratio")]
        lines.append(f"| {order} | " + " | ".join(cells) + " |")
    configs = results["configs"]
    optimal, both = configs["optimal"], configs["both"]
    faster = (
        optimal["time_ratio"] - both["time_ratio"]
        if isinstance(optimal["time_ratio"], float) and isinstance(both["time_ratio"], float)
        else None
    )
    rows: list[Any] = [
        ("optimal ee_ratio", optimal["ee_ratio"], "executed", at_most(1.10)),
        ("optimal ch_ratio", optimal["ch_ratio"], "executed", at_most(1.10)),
        ("optimal time_ratio - both's", faster, "optimal must be faster than both", at_most(-1e-9)),
        ("plan_ms_median", results["plan_ms_median"], f"over {results['executed']} features, one core",
         at_most(500)),
        ("plan_ms_p95", results["plan_ms_p95"], ""),
        ("ik_ms_median", results["ik_ms_median"], f"per (CH, EE) pair, {results['ik_pairs']} pairs"),
        ("coverage_median", results["coverage_median"],
         f"share of M_F seen from the poses captured, over the {results['executed']} features with a plan",
         at_least(0.9)),
        ("coverage_of_observable_median", results["coverage_of_observable_median"],
         "the same share of the points some reachable camera pose sees (sampled; an upper bound for "
         f"{results['observable_upper_bound']}, the IK checks run out; the target is on coverage_median)"),
        ("planned_share", results["planned_share"], f"features with a plan, of {results['features']}"),
        ("features failed", len(results["failed"]), "with a reason in the JSON: " + _stage_counts(results)),
    ]  # fmt: skip
    return "\n".join(lines), rows


def _stage_counts(results: dict[str, Any]) -> str:
    counts: dict[str, int] = {}
    for stage in results["failed_stage"].values():
        counts[stage] = counts.get(stage, 0) + 1
    return ", ".join(f"{stage} {count}" for stage, count in sorted(counts.items())) or "none"


def main(quick: bool, out_dir: Path, fidelity: str | None = None, all_features: bool = False) -> int:
    """``godhs-bt bench planner``: plan and execute, write ``out_dir/planner.json``, print the tables.

    With ``all_features``: plan every carrier feature of the bundled scenes without executing
    (:func:`plan_only`), write ``out_dir/planner_all_features.json`` (``quick``: every
    :data:`FULL_SAMPLE`-th), print the counts and every feature without a plan with its reason.
    """
    if all_features:
        chosen = every_feature()
        sweep = plan_only(chosen[::FULL_SAMPLE] if quick else chosen, fidelity or "kinematic")
        path = write_results("planner_all_features", {"quick": quick, **sweep}, out_dir)
        print(plan_only_table(sweep) + f"\n\nwrote {path}", flush=True)
        return 0
    results = run(quick, fidelity or "kinematic")
    path = write_results("planner", {"quick": quick, **results}, out_dir)
    lines, rows = table(results)
    print(lines + "\n\n" + markdown_table(rows))
    sampled = f"; {results['sampled']}" if results["sampled"] else ""
    print(
        f"\n{results['executed']} of {results['features']} features executed{sampled}; clouds: "
        f"{results['clouds']}; coverage: {results['coverage']}; scaling (ms): {results['scaling_ms']}\n"
        f"wrote {path}",
        flush=True,
    )
    for line in missed_targets(rows):
        print(f"godhs-bt bench planner: {line}", file=sys.stderr)
    return 0
