"""DARKO's base in the pybullet world, in both fidelities: arriving through waypoints, limits, blocking,
refusing, stopping."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from godhs_bt.sim.base import wrap_angle
from godhs_bt.sim.world import DarkoWorld

from .conftest import drive


@pytest.fixture
def world(fidelity: str) -> Iterator[DarkoWorld]:
    with DarkoWorld(fidelity=fidelity) as w:
        yield w


def test_the_base_arrives_within_tolerance_through_waypoints(world: DarkoWorld) -> None:
    motion, ticks = drive(world, (3.0, 2.0, 1.2), path=[(2.0, 0.0)])
    assert motion.state == "succeeded", motion.reason
    x, y, yaw = world.base_pose()
    assert math.hypot(x - 3.0, y - 2.0) <= world.config.base.position_tolerance_m
    assert abs(wrap_angle(yaw - 1.2)) <= world.config.base.yaw_tolerance_rad
    # 2 m then about 2.24 m at no more than 1 m/s takes at least 4.2 s.
    assert ticks * world.tick_period_s >= 4.2


def test_a_corner_of_the_path_is_taken_where_the_path_turns(world: DarkoWorld) -> None:
    # A right angle at (2, 0): a base that took it at full speed would swing out by decimetres
    # (into the jamb of the doorway such a path leads through).
    motion = world.move_base((2.0, 2.0, 0.0), [(2.0, 0.0)])
    farthest = 0.0
    while not motion.done:
        world.advance()
        x, y, _ = world.base_pose()
        # The distance to the path: the segment (0, 0)-(2, 0), or the segment (2, 0)-(2, 2).
        first = math.hypot(x - min(max(x, 0.0), 2.0), y)
        second = math.hypot(x - 2.0, y - min(max(y, 0.0), 2.0))
        off = min(first, second)
        farthest = max(farthest, off)
    assert motion.state == "succeeded", motion.reason
    assert farthest <= 0.03


def test_speed_and_acceleration_stay_within_the_limits(world: DarkoWorld) -> None:
    motion = world.move_base((5.0, 0.0, 0.0))
    base = world.config.base
    previous_x, previous_speed = 0.0, 0.0
    while not motion.done:
        world.advance()
        x = world.base_pose()[0]
        speed = (x - previous_x) / world.tick_period_s
        assert speed <= base.max_speed_mps * 1.05
        assert abs(speed - previous_speed) / world.tick_period_s <= base.max_accel_mps2 * 1.1
        previous_x, previous_speed = x, speed
    assert motion.state == "succeeded"


def test_a_wall_blocks_the_base_and_it_never_passes_through(world: DarkoWorld) -> None:
    world.add_box("a cabinet", (4.0, 0.0, 0.5), (0.3, 0.6, 0.5))
    motion, _ = drive(world, (7.0, 0.0, 0.0))
    assert motion.state == "blocked"
    assert "blocked by a cabinet" in motion.reason
    x = world.base_pose()[0]
    front = x + world.config.base.footprint_m[0] / 2
    assert front <= 3.7 + 0.02  # the cabinet's face
    # It can back away from the obstacle it stopped against.
    motion, _ = drive(world, (1.0, 0.0, 0.0))
    assert motion.state == "succeeded"


def test_turning_on_the_spot_is_blocked_where_a_corner_sweeps_into_an_obstacle(world: DarkoWorld) -> None:
    length, width = world.config.base.footprint_m
    corner_m = math.hypot(length, width) / 2
    # A cabinet clear of the footprint at headings 0 and 90 deg, inside the circle its corners sweep.
    face = length / 2 + (corner_m - length / 2) / 2
    world.add_box("a cabinet", (face + 0.1, 0.0, 0.5), (0.1, 0.3, 0.5))
    motion, _ = drive(world, (0.0, 0.0, math.pi / 2))
    assert motion.state == "blocked"
    assert "blocked by a cabinet" in motion.reason
    assert 0.0 < world.base_pose()[2] < math.pi / 2
    # The footprint never swept through the cabinet: its corner stopped at the face.
    yaw = world.base_pose()[2]
    corners = [
        (sx * length / 2 * math.cos(yaw) - sy * width / 2 * math.sin(yaw),
         sx * length / 2 * math.sin(yaw) + sy * width / 2 * math.cos(yaw))
        for sx in (-1, 1) for sy in (-1, 1)
    ]  # fmt: skip
    assert max(x for x, y in corners if abs(y) < 0.3) <= face + 0.02
    # Turning back, away from it, is free.
    motion, _ = drive(world, (0.0, 0.0, 0.0))
    assert motion.state == "succeeded"


def test_a_target_in_an_obstacle_or_off_the_floor_is_refused(world: DarkoWorld) -> None:
    world.add_box("a cabinet", (4.0, 0.0, 0.5), (0.3, 0.6, 0.5))
    motion = world.move_base((4.0, 0.3, 0.0))
    assert motion.state == "refused" and "lies in a cabinet" in motion.reason
    motion = world.move_base((30.0, 0.0, 0.0))
    assert motion.state == "refused" and "outside the floor" in motion.reason
    world.advance()
    assert world.base_pose() == pytest.approx((0.0, 0.0, 0.0), abs=1e-3)


def test_stop_base_ends_the_motion(world: DarkoWorld) -> None:
    motion = world.move_base((5.0, 0.0, 0.0))
    for _ in range(10):
        world.advance()
    world.stop_base()
    assert motion.state == "stopped"
    for _ in range(10):
        world.advance()
    x_then = world.base_pose()[0]
    world.advance()
    assert world.base_pose()[0] == pytest.approx(x_then, abs=0.01)
