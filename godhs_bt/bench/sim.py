"""How fast the DARKO world runs, and how well its two kinematics agree.

The search runs many episodes, so simulated time must run much faster than
real time: ``realtime_factor`` is simulated seconds per wall second while the
base drives across the empty 18 m x 12 m floor of the paper's flat (walls
around it) with a LiDAR scan every tick (10 Hz), headless. Camera renders are
the other cost of an episode (one per EE pose), timed at 320x240 and 640x480
with pybullet's TinyRenderer, and a LiDAR scan alone. ``fk_error_*`` compare
pinocchio's and pybullet's camera-frame poses over random configurations of
the one URDF both load. Targets on a 2-core machine: realtime_factor >= 20,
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

from godhs_bt.bench.report import markdown_table, write_results
from godhs_bt.capabilities import MotionState
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.robots.config import RobotConfig, load_robot_config

TARGET_REALTIME_FACTOR = 20.0
TARGET_CAMERA_MS = 40.0
# Corner to corner of the flat and back, keeping clear of the walls.
DRIVE = [(-5.0, -5.0, 0.0), (11.0, 5.0, 0.8), (-5.0, 5.0, 3.1), (11.0, -5.0, -0.8)]


@dataclasses.dataclass(frozen=True)
class Sizes:
    """How much to measure: legs driven, renders and scans timed, FK configurations."""

    legs: int
    renders: int
    scans: int
    fk_configurations: int


FULL = Sizes(legs=4, renders=30, scans=100, fk_configurations=500)
QUICK = Sizes(legs=1, renders=8, scans=30, fk_configurations=100)


def _world(config: RobotConfig | None = None, start: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Any:
    from godhs_bt.sim.world import DarkoWorld

    return DarkoWorld(config, start=start)


def realtime_factor(legs: int) -> dict[str, float]:
    """Simulated over wall time while the base drives with a LiDAR scan every tick."""
    world = _world(start=DRIVE[0])
    try:
        ticks, wall_s = 0, 0.0
        for target in DRIVE[1 : legs + 1]:
            motion = world.move_base(target)
            start = time.perf_counter()
            while not motion.done:
                world.advance()
                world.lidar_scan()
                ticks += 1
            wall_s += time.perf_counter() - start
            if motion.state is not MotionState.SUCCEEDED:
                raise RuntimeError(f"the benchmark drive did not arrive: {motion.reason}")
        sim_s = ticks * world.tick_period_s
        return {"realtime_factor": sim_s / wall_s, "drive_sim_s": sim_s, "drive_wall_s": wall_s}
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


def lidar_ms(scans: int) -> float:
    """Median time of one LiDAR scan in the walled flat [ms]."""
    world = _world()
    try:
        times = []
        for _ in range(scans):
            start = time.perf_counter()
            world.lidar_scan()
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
    results: dict[str, Any] = {}
    results.update(realtime_factor(sizes.legs))
    results["camera_ms_320x240"] = camera_ms(320, 240, sizes.renders)
    results["camera_ms_640x480"] = camera_ms(640, 480, sizes.renders)
    results["lidar_ms"] = lidar_ms(sizes.scans)
    results.update(fk_errors(sizes.fk_configurations))
    results["targets"] = {"realtime_factor": TARGET_REALTIME_FACTOR, "camera_ms_320x240": TARGET_CAMERA_MS}
    results["sizes"] = dataclasses.asdict(sizes)
    return results


def table(results: dict[str, Any]) -> str:
    """The figures as a Markdown table."""
    rtf_note = f"sim s / wall s, LiDAR every tick (target >= {TARGET_REALTIME_FACTOR:g})"
    camera_note = f"RGB + depth + segmentation, TinyRenderer (target <= {TARGET_CAMERA_MS:g})"
    return markdown_table(
        [
            ("realtime_factor", results["realtime_factor"], rtf_note),
            ("camera_ms_320x240", results["camera_ms_320x240"], camera_note),
            ("camera_ms_640x480", results["camera_ms_640x480"], "same at 640x480"),
            ("lidar_ms", results["lidar_ms"], "one scan, batched ray casting"),
            ("fk_error_mm_max", results["fk_error_mm_max"], "camera frame, pinocchio vs pybullet"),
            ("fk_error_deg_max", results["fk_error_deg_max"], "camera frame, pinocchio vs pybullet"),
        ]
    )


def main(quick: bool, out_dir: Path, sizes: Sizes | None = None) -> int:
    """``godhs-bt bench sim``: measure, write ``out_dir/sim.json``, print the table."""
    results = run(sizes or (QUICK if quick else FULL))
    path = write_results("sim", {"quick": quick, **results}, out_dir)
    print(table(results))
    print(f"\nwrote {path}")
    return 0
