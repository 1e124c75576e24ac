"""How fast the DARKO world runs, per fidelity and bundled home, and how well its two kinematics agree.

The search runs many episodes, so simulated time must run much faster than real time:
``realtime_factor`` is simulated seconds per wall second while the base drives with a
LiDAR scan every tick (10 Hz) and a camera frame (320x240) every second of simulated time,
headless, in both fidelities (``dynamic``: the physics engine integrates the robot;
``kinematic``: it follows its commands), side by side in one run:

* ``empty``: across the empty 18 m x 12 m floor of the paper's flat (walls around it),
  corner to corner;
* each bundled scene: from its start to the fronts of its first carriers along a route
  derived from the scene (:func:`godhs_bt.sim.route.route`: straight legs clear of every wall
  and carrier), which every motion must complete.

``realtime_factor_lidar`` leaves the camera frames' time out: a TinyRenderer frame costs
about 35 ms on a 2-core machine, so a frame every second alone caps ``realtime_factor`` near
30; the kinematic fidelity's target is for driving with a LiDAR scan every tick.

Per world the drive also gives ``physics_step_ms`` (the dynamic world's wall time per physics
step, controllers and contact checks included), ``lidar_ms`` and ``camera_ms_320x240`` (median
times of the scans and frames taken on the way). A camera render at 640x480 is timed apart,
and ``fk_error_*`` compare pinocchio's and pybullet's camera-frame poses over random
configurations of the one URDF both load. Targets on a 2-core machine: realtime_factor >= 20
in every world and within 1.5x of the empty floor's, kinematic realtime_factor_lidar >= 100,
camera_ms_320x240 <= 40.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

from godhs_bt.bench.report import Row, at_least, at_most, print_table, write_results
from godhs_bt.capabilities import MotionState
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.robots.config import RobotConfig, load_robot_config

TARGET_REALTIME_FACTOR = 20.0
TARGET_SCENE_SLOWDOWN = 1.5
TARGET_KINEMATIC_REALTIME_FACTOR = 100.0
TARGET_CAMERA_MS = 40.0
FIDELITIES = ("dynamic", "kinematic")
EMPTY = "empty"
# Corner to corner of the flat and back, keeping clear of the walls.
DRIVE = [(-5.0, -5.0, 0.0), (11.0, 5.0, 0.8), (-5.0, 5.0, 3.1), (11.0, -5.0, -0.8)]
# A camera frame every this much simulated time [s].
CAMERA_PERIOD_S = 1.0


@dataclasses.dataclass(frozen=True)
class Sizes:
    """How much to measure.

    Attributes:
        legs: legs of the empty floor's drive.
        carriers: carriers whose fronts a scene's route visits.
        renders: renders timed at 640x480.
        fk_configurations: random configurations of the FK comparison.
        scenes: the bundled scenes to drive through (None: all of them).
    """

    legs: int
    carriers: int
    renders: int
    fk_configurations: int
    scenes: tuple[str, ...] | None = None


FULL = Sizes(legs=4, carriers=4, renders=30, fk_configurations=500)
QUICK = Sizes(legs=1, carriers=1, renders=8, fk_configurations=100)


def _world(
    config: RobotConfig | None = None,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
    scene: Any = None,
    fidelity: str = "dynamic",
) -> Any:
    from godhs_bt.sim.world import DarkoWorld

    return DarkoWorld(config, start=start, scene=scene, fidelity=fidelity)


def _drives(sizes: Sizes) -> dict[str, tuple[Any, list[tuple[float, float, float]]]]:
    """World name -> (its scene or None, the stops of its drive, the first being the start)."""
    from godhs_bt.sim.route import route
    from godhs_bt.sim.scene import bundled_scenes, load_scene

    footprint = load_robot_config().base.footprint_m
    drives: dict[str, tuple[Any, list[tuple[float, float, float]]]] = {EMPTY: (None, DRIVE[: sizes.legs + 1])}
    bundled = bundled_scenes()
    for name in sizes.scenes if sizes.scenes is not None else sorted(bundled):
        scene = load_scene(bundled[name])
        # route() raises for a scene without a start, so the start is there below.
        stops = route(scene, sizes.carriers, footprint)
        assert scene.start is not None
        x, y, yaw = (float(v) for v in scene.start)
        drives[name] = (scene, [(x, y, yaw), *stops])
    return drives


def drive(scene: Any, stops: list[tuple[float, float, float]], fidelity: str) -> dict[str, float]:
    """Drive through ``stops`` with a LiDAR scan every tick and a camera frame every CAMERA_PERIOD_S.

    Raises:
        RuntimeError: a leg did not arrive (the route must be clear in both fidelities).
    """
    world = _world(start=stops[0], scene=scene, fidelity=fidelity)
    try:
        camera_every = max(1, round(CAMERA_PERIOD_S / world.tick_period_s))
        ticks, wall_s, advance_s = 0, 0.0, 0.0
        scans_ms: list[float] = []
        frames_ms: list[float] = []
        for target in stops[1:]:
            motion = world.move_base(target)
            start = time.perf_counter()
            while not motion.done:
                before = time.perf_counter()
                world.advance()
                scanned = time.perf_counter()
                world.lidar_scan()
                done = time.perf_counter()
                advance_s += scanned - before
                scans_ms.append((done - scanned) * 1e3)
                ticks += 1
                if ticks % camera_every == 0:
                    world.capture()
                    frames_ms.append((time.perf_counter() - done) * 1e3)
            wall_s += time.perf_counter() - start
            if motion.state is not MotionState.SUCCEEDED:
                raise RuntimeError(f"the benchmark drive ({fidelity}) did not arrive: {motion.reason}")
        sim_s = ticks * world.tick_period_s
        steps = ticks * world.config.sim.steps_per_tick
        return {
            "realtime_factor": sim_s / wall_s,
            "realtime_factor_lidar": sim_s / (wall_s - sum(frames_ms) / 1e3),
            "drive_sim_s": sim_s,
            "drive_wall_s": wall_s,
            "physics_step_ms": advance_s / steps * 1e3,
            "lidar_ms": statistics.median(scans_ms),
            "camera_ms_320x240": statistics.median(frames_ms) if frames_ms else math.nan,
        }
    finally:
        world.close()


def camera_ms(width_px: int, height_px: int, renders: int) -> float:
    """Median time of one capture (RGB, depth, segmentation) at the given size [ms]."""
    base = load_robot_config()
    config = dataclasses.replace(
        base, camera=dataclasses.replace(base.camera, width_px=width_px, height_px=height_px)
    )
    world = _world(config)
    try:
        world.add_box("a box", (1.5, 0.0, 0.4), (0.3, 0.3, 0.4))
        world.capture()  # the first render sets up the renderer
        times = []
        for _ in range(renders):
            start = time.perf_counter()
            world.capture()
            times.append((time.perf_counter() - start) * 1e3)
        return statistics.median(times)
    finally:
        world.close()


def fk_errors(configurations: int, seed: int = 11) -> dict[str, float]:
    """Largest pinocchio-vs-pybullet difference of the camera frame over random configurations."""
    world = _world()
    kinematics = Kinematics(world.config)
    rng = np.random.default_rng(seed)
    frame = world.config.camera.frame
    worst_mm, worst_deg = 0.0, 0.0
    try:
        for _ in range(configurations):
            values = {}
            for name in kinematics.joint_names:
                low, high = kinematics.joint_limits(name)
                values[name] = float(rng.uniform(max(low, -8.0), min(high, 8.0)))
            world.robot.reset_joints(list(values), list(values.values()))
            bullet = world.robot.link_pose(frame)
            pin = kinematics.frame_pose(kinematics.q(values), frame)
            worst_mm = max(worst_mm, float(np.linalg.norm(pin[:3, 3] - bullet[:3, 3])) * 1e3)
            cos = (np.trace(pin[:3, :3].T @ bullet[:3, :3]) - 1) / 2
            worst_deg = max(worst_deg, math.degrees(math.acos(max(-1.0, min(1.0, cos)))))
        return {"fk_error_mm_max": worst_mm, "fk_error_deg_max": worst_deg}
    finally:
        world.close()


def run(sizes: Sizes) -> dict[str, Any]:
    """Every figure of the benchmark."""
    worlds: dict[str, dict[str, dict[str, float]]] = {}
    for name, (scene, stops) in _drives(sizes).items():
        worlds[name] = {fidelity: drive(scene, stops, fidelity) for fidelity in FIDELITIES}
    empty = worlds[EMPTY]["dynamic"]
    results: dict[str, Any] = {
        "realtime_factor": empty["realtime_factor"],
        "realtime_factor_lidar": empty["realtime_factor_lidar"],
        "realtime_factor_kinematic": worlds[EMPTY]["kinematic"]["realtime_factor"],
        "realtime_factor_lidar_kinematic": worlds[EMPTY]["kinematic"]["realtime_factor_lidar"],
        "drive_sim_s": empty["drive_sim_s"],
        "physics_step_ms": empty["physics_step_ms"],
        "camera_ms_320x240": empty["camera_ms_320x240"],
        "camera_ms_640x480": camera_ms(640, 480, sizes.renders),
        "lidar_ms": empty["lidar_ms"],
        "worlds": worlds,
    }
    results["slowest_scene_ratio"] = max(
        empty["realtime_factor"] / figures["dynamic"]["realtime_factor"] for figures in worlds.values()
    )
    results.update(fk_errors(sizes.fk_configurations))
    results["targets"] = {
        "realtime_factor": TARGET_REALTIME_FACTOR,
        "slowest_scene_ratio": TARGET_SCENE_SLOWDOWN,
        "realtime_factor_lidar_kinematic": TARGET_KINEMATIC_REALTIME_FACTOR,
        "camera_ms_320x240": TARGET_CAMERA_MS,
    }
    results["sizes"] = dataclasses.asdict(sizes)
    return results


def table(results: dict[str, Any]) -> str:
    """The figures as Markdown tables: one row per world, then the world-independent figures."""
    lines = [
        "| world | fidelity | realtime_factor | realtime_factor_lidar | physics_step_ms | lidar_ms "
        "| camera_ms_320x240 | drive_sim_s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, by_fidelity in results["worlds"].items():
        for fidelity, f in by_fidelity.items():
            lines.append(
                f"| {name} | {fidelity} | {f['realtime_factor']:.4g} | {f['realtime_factor_lidar']:.4g} "
                f"| {f['physics_step_ms']:.4g} | {f['lidar_ms']:.4g} | {f['camera_ms_320x240']:.4g} "
                f"| {f['drive_sim_s']:.4g} |"
            )
    return "\n".join(lines)


def rows(results: dict[str, Any]) -> list[Row]:
    """The world-independent figures and, for every world, the figures that have targets."""
    rtf_note = f"sim s / wall s, LiDAR every tick, a frame every {CAMERA_PERIOD_S:g} s"
    figures: list[Row] = [
        (
            "realtime_factor",
            results["realtime_factor"],
            f"the empty floor: {rtf_note}",
            at_least(TARGET_REALTIME_FACTOR),
        ),
        (
            "slowest_scene_ratio",
            results["slowest_scene_ratio"],
            "the empty floor's realtime_factor over the slowest world's",
            at_most(TARGET_SCENE_SLOWDOWN),
        ),
        (
            "camera_ms_320x240",
            results["camera_ms_320x240"],
            "the empty floor: RGB + depth + segmentation, TinyRenderer",
            at_most(TARGET_CAMERA_MS),
        ),
        ("camera_ms_640x480", results["camera_ms_640x480"], "same at 640x480"),
        ("lidar_ms", results["lidar_ms"], "the empty floor: one scan, batched ray casting"),
        ("fk_error_mm_max", results["fk_error_mm_max"], "camera frame, pinocchio vs pybullet"),
        ("fk_error_deg_max", results["fk_error_deg_max"], "camera frame, pinocchio vs pybullet"),
    ]
    for name, by_fidelity in results["worlds"].items():
        figures.append(
            (
                f"realtime_factor {name}",
                by_fidelity["dynamic"]["realtime_factor"],
                f"dynamic: {rtf_note}",
                at_least(TARGET_REALTIME_FACTOR),
            )
        )
        figures.append(
            (
                f"realtime_factor_lidar {name} kinematic",
                by_fidelity["kinematic"]["realtime_factor_lidar"],
                "kinematic, LiDAR every tick, without the frames",
                at_least(TARGET_KINEMATIC_REALTIME_FACTOR),
            )
        )
    return figures


def main(quick: bool, out_dir: Path, sizes: Sizes | None = None) -> int:
    """``godhs-bt bench sim``: measure, write ``out_dir/sim.json``, print the tables."""
    results = run(sizes or (QUICK if quick else FULL))
    path = write_results("sim", {"quick": quick, **results}, out_dir)
    print(table(results) + "\n")
    print_table("sim", rows(results), path)
    return 0
