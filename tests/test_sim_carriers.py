"""Articulated carriers in the pybullet world, in both fidelities: doors and drawers driven tick by tick,
reach, blocking."""

from __future__ import annotations

import math
from itertools import pairwise

import pytest

from godhs_bt.errors import WorldError
from godhs_bt.sim.carriers import CarrierMotion
from godhs_bt.sim.world import DarkoWorld

# A cabinet at x = 2 facing -x (towards the base): its door is at x = 1.73..1.75 when closed and
# swings out at most 0.62 m, to x = 1.13. A base at x = 0.7 (front edge at 1.08) is clear of the
# sweep and 1.06 m from the handle, within the default reach of 1.2 m.
CABINET = {"name": "cabinet", "center": (2.0, 0.0), "size_m": (0.5, 0.6, 1.0), "yaw": math.pi}
IN_REACH = (0.7, 0.0, 0.0)


def run(world: DarkoWorld, motion: CarrierMotion, name: str, max_ticks: int = 100) -> list[float]:
    """Advance until the motion ends; the joint position after each tick."""
    positions = []
    while not motion.done and len(positions) < max_ticks:
        world.advance()
        positions.append(world.carrier_state(name).position)
    return positions


def test_a_door_opens_tick_by_tick_at_its_speed_and_closes_again(fidelity: str) -> None:
    with DarkoWorld(start=IN_REACH, fidelity=fidelity) as world:
        carrier = world.add_hinged_box(**CABINET)
        assert world.carrier_state("cabinet").position == pytest.approx(0.0, abs=1e-6)
        motion = world.open_carrier("cabinet")
        assert motion.state == "running"
        angles = run(world, motion, "cabinet")
        assert motion.state == "succeeded", motion.reason
        assert len(angles) >= 10  # 1.6 rad at 0.8 rad/s is 20 ticks of 0.1 s
        steps = [b - a for a, b in pairwise([0.0, *angles])]
        assert all(step >= -1e-6 for step in steps)
        assert max(steps) <= carrier.speed * world.tick_period_s * 1.01
        assert world.carrier_state("cabinet").position == pytest.approx(1.6, abs=carrier.tolerance)
        # It stays open.
        for _ in range(5):
            world.advance()
        assert world.carrier_state("cabinet").position == pytest.approx(1.6, abs=carrier.tolerance)
        motion = world.close_carrier("cabinet")
        angles = run(world, motion, "cabinet")
        assert motion.state == "succeeded", motion.reason
        assert len(angles) >= 10
        assert all(b <= a + 1e-6 for a, b in pairwise(angles))
        assert world.carrier_state("cabinet").position == pytest.approx(0.0, abs=carrier.tolerance)


# A wide cabinet at x = 2 facing -x with a double door: two 0.6 m leaves, hinged at y = -0.6 and
# y = 0.6, each sweeping 0.6 m out (to x = 1.15), where a single 1.2 m door would sweep to 0.55
# and meet the base at x = 0.7 (front edge 1.08). Its handles, near the middle, are 1.03 m away.
WIDE = {"name": "counter", "center": (2.0, 0.0), "size_m": (0.5, 1.2, 0.9), "yaw": math.pi}


def test_a_double_door_opens_both_leaves_from_where_a_single_one_would_hit_the_base(fidelity: str) -> None:
    with DarkoWorld(start=IN_REACH, fidelity=fidelity) as world:
        carrier = world.add_double_door_box(**WIDE)
        assert carrier.part == "double_door" and carrier.unit == "rad" and list(carrier.joints) == [0, 1]
        motion = world.open_carrier("counter")
        angles = run(world, motion, "counter")
        assert motion.state == "succeeded", motion.reason
        assert len(angles) >= 10 and all(b >= a - 1e-6 for a, b in pairwise(angles))
        assert world.carrier_state("counter").position == pytest.approx(1.6, abs=carrier.tolerance)
        # Each leaf stands out square from its own corner, half the width deep: the left one (seen
        # facing the door, from -x) at y = 0.6, the right one at y = -0.6.
        p, client = world.physics.p, world.physics.client
        for joint, side in ((0, 1.0), (1, -1.0)):
            (x0, y0, _), (x1, y1, _) = p.getAABB(carrier.body, joint, physicsClientId=client)
            assert (x0, x1) == pytest.approx((1.75 - 0.6, 1.75), abs=0.01)
            assert sorted((side * y0, side * y1)) == pytest.approx([0.6, 0.6 + 0.04], abs=0.01)
        motion = world.close_carrier("counter")
        run(world, motion, "counter")
        assert motion.state == "succeeded", motion.reason
        assert max(world.carriers.positions(carrier)) == pytest.approx(0.0, abs=carrier.tolerance)


def test_a_double_door_leaf_blocked_names_the_leaf_and_what_blocks_it(fidelity: str) -> None:
    with DarkoWorld(start=IN_REACH, fidelity=fidelity) as world:
        carrier = world.add_double_door_box(**WIDE)
        world.add_box("a box", (1.45, 0.35, 0.3), (0.05, 0.05, 0.3))
        motion = world.open_carrier("counter")
        run(world, motion, "counter")
        assert motion.state == "blocked"
        (leaf,) = [name for name in ("left leaf", "right leaf") if name in motion.reason]
        assert motion.reason.startswith(f"the counter double door's {leaf} stopped at ")
        assert motion.reason.endswith("short of open at 1.60 rad: blocked by a box")
        # The carrier is as open as its less open leaf: the blocked one.
        left, right = world.carriers.positions(carrier)
        assert world.carrier_state("counter").position == pytest.approx(min(left, right))
        assert min(left, right) < 1.2


def test_a_double_door_is_refused_beyond_reach_of_its_handles(fidelity: str) -> None:
    with DarkoWorld(fidelity=fidelity) as world:
        world.add_double_door_box(**WIDE)
        motion = world.open_carrier("counter")
        assert motion.state == "refused"
        assert motion.reason.startswith("the counter double door is 1.7")
        assert motion.reason.endswith("m from the base; reach is 1.2 m")


def test_a_drawer_slides_out_and_back_in(fidelity: str) -> None:
    with DarkoWorld(start=IN_REACH, fidelity=fidelity) as world:
        carrier = world.add_drawer_box("drawers", (2.0, 0.0), (0.5, 0.6, 0.8), yaw=math.pi)
        assert carrier.part == "drawer" and carrier.unit == "m"
        motion = world.open_carrier("drawers")
        travel = run(world, motion, "drawers")
        assert motion.state == "succeeded", motion.reason
        assert len(travel) >= 10  # 0.35 m at 0.2 m/s
        steps = [b - a for a, b in pairwise([0.0, *travel])]
        assert min(steps) >= -1e-6 and max(steps) <= carrier.speed * world.tick_period_s * 1.01
        assert world.carrier_state("drawers").position == pytest.approx(0.35, abs=carrier.tolerance)
        # The drawer's front has come 0.35 m towards the base.
        front = world.physics.p.getAABB(carrier.body, 0, physicsClientId=world.physics.client)[0][0]
        assert front == pytest.approx(1.73 - 0.35, abs=0.01)
        motion = world.close_carrier("drawers")
        run(world, motion, "drawers")
        assert motion.state == "succeeded", motion.reason
        assert world.carrier_state("drawers").position == pytest.approx(0.0, abs=carrier.tolerance)


def test_already_there_is_done_at_once_even_out_of_reach(fidelity: str) -> None:
    with DarkoWorld(fidelity=fidelity) as world:
        world.add_hinged_box("cabinet", (5.0, 0.0), (0.5, 0.6, 1.0))
        assert world.close_carrier("cabinet").state == "succeeded"


def test_out_of_reach_fails_at_once_naming_the_distance_and_the_reach(fidelity: str) -> None:
    with DarkoWorld(fidelity=fidelity) as world:
        world.add_hinged_box(**CABINET)
        motion = world.open_carrier("cabinet")
        assert motion.state == "refused"
        # The handle is at (1.73, -0.25), 1.75 m from the base at the origin.
        assert motion.reason == "the cabinet door is 1.75 m from the base; reach is 1.2 m"
        for _ in range(5):
            world.advance()
        assert world.carrier_state("cabinet").position == pytest.approx(0.0, abs=1e-3)
        # 3.46 m from the base, within a reach of 4 m.
        world.add_drawer_box("drawers", (2.0, 3.0), (0.5, 0.6, 0.8), yaw=math.pi, reach_m=4.0)
        assert world.open_carrier("drawers").state == "running"


def test_a_box_in_the_sweep_blocks_the_door_with_a_reason(fidelity: str) -> None:
    with DarkoWorld(start=IN_REACH, fidelity=fidelity) as world:
        world.add_hinged_box(**CABINET)
        world.add_box("a box", (1.4, 0.0, 0.3), (0.05, 0.05, 0.3))
        motion = world.open_carrier("cabinet")
        angles = run(world, motion, "cabinet")
        assert motion.state == "blocked"
        assert motion.reason.startswith("the cabinet door stopped at ")
        assert "short of open at 1.60 rad: blocked by a box" in motion.reason
        assert 0.1 < angles[-1] < 1.5
        # Held where it stopped: it neither pushes on nor falls back.
        stopped_at = world.carrier_state("cabinet").position
        for _ in range(10):
            world.advance()
        assert world.carrier_state("cabinet").position == pytest.approx(stopped_at, abs=0.01)


def test_the_base_in_the_sweep_blocks_the_door_and_is_not_pushed(fidelity: str) -> None:
    with DarkoWorld(start=(1.2, 0.0, 0.0), fidelity=fidelity) as world:
        world.add_hinged_box(**CABINET)
        motion = world.open_carrier("cabinet")
        run(world, motion, "cabinet")
        assert motion.state == "blocked" and "blocked by DARKO" in motion.reason
        assert world.base_pose() == pytest.approx((1.2, 0.0, 0.0), abs=0.01)


def test_stop_holds_the_joint_where_it_is(fidelity: str) -> None:
    with DarkoWorld(start=IN_REACH, fidelity=fidelity) as world:
        world.add_hinged_box(**CABINET)
        motion = world.open_carrier("cabinet")
        for _ in range(5):
            world.advance()
        world.stop_carrier("cabinet")
        assert motion.state == "stopped" and motion.reason == "stopped on request"
        world.advance()
        stopped_at = world.carrier_state("cabinet").position
        for _ in range(10):
            world.advance()
        assert 0.2 < stopped_at < 1.0
        assert world.carrier_state("cabinet").position == pytest.approx(stopped_at, abs=0.01)
        # A new motion takes over from a running one.
        opening = world.open_carrier("cabinet")
        closing = world.close_carrier("cabinet")
        assert opening.state == "stopped" and "superseded" in opening.reason
        run(world, closing, "cabinet")
        assert closing.state == "succeeded"


def test_the_carrier_is_an_obstacle_for_the_base(fidelity: str) -> None:
    with DarkoWorld(fidelity=fidelity) as world:
        carrier = world.add_hinged_box("cabinet", (3.0, 0.0), (0.5, 0.6, 1.0), yaw=math.pi)
        assert world.physics.obstacles[carrier.body] == "cabinet"
        assert world.carriers == {"cabinet": carrier}
        motion = world.move_base((5.0, 0.0, 0.0))
        for _ in range(300):
            if motion.done:
                break
            world.advance()
        assert motion.state == "blocked" and motion.reason.startswith("blocked by cabinet")
        assert world.base_pose()[0] + world.config.base.footprint_m[0] / 2 <= 2.73 + 0.02
        assert "lies in cabinet" in world.move_base((3.0, 0.0, 0.0)).reason


def test_a_door_on_another_face_hinged_on_the_right(fidelity: str) -> None:
    # Beside the free edge of the door, clear of its sweep.
    with DarkoWorld(start=(-1.0, 2.1, 0.0), fidelity=fidelity) as world:
        carrier = world.add_hinged_box("wardrobe", (0.0, 3.0), (1.0, 0.6, 1.8), door="right", hinge="right")
        # The right face (-y) is 1 m wide, at y = 2.7; hinged on its right seen from there (+x).
        (x0, y0, _), (x1, y1, _) = world.physics.p.getAABB(
            carrier.body, 0, physicsClientId=world.physics.client
        )
        assert (x0, x1) == pytest.approx((-0.5, 0.5), abs=1e-3)
        assert (y0, y1) == pytest.approx((2.68, 2.7), abs=1e-3)
        motion = world.open_carrier("wardrobe")
        run(world, motion, "wardrobe")
        assert motion.state == "succeeded", motion.reason
        # Open, the door stands out from its hinge at (0.5, 2.7) away from the box.
        (x0, y0, _), (x1, y1, _) = world.physics.p.getAABB(
            carrier.body, 0, physicsClientId=world.physics.client
        )
        assert x1 == pytest.approx(0.5, abs=0.05) and y0 < 1.8 and y1 <= 2.7 + 1e-3


def test_unknown_carriers_and_bad_settings_are_refused_with_the_choices(fidelity: str) -> None:
    with DarkoWorld(fidelity=fidelity) as world:
        world.add_hinged_box(**CABINET)
        world.add_drawer_box("drawers", (2.0, 2.0), (0.5, 0.6, 0.8))
        for call in (world.open_carrier, world.close_carrier, world.carrier_state, world.stop_carrier):
            with pytest.raises(WorldError, match="no carrier 'fridge'") as info:
                call("fridge")
            assert info.value.choices == ["cabinet", "drawers"]
        for build, words in [
            (lambda: world.add_hinged_box(**CABINET), "already a carrier called 'cabinet'"),
            (lambda: world.add_hinged_box("a", (0, 4), (0.5, 0.6, 1.0), door="top"), "door must be one of"),
            (lambda: world.add_hinged_box("a", (0, 4), (0.5, 0.6, 1.0), hinge="up"), "hinge must be one of"),
            (
                lambda: world.add_hinged_box("a", (0, 4), (0.5, 0.6)),
                r"size_m must be \[length, width, height\]",
            ),
            (lambda: world.add_hinged_box("a", (0, 4, 1), (0.5, 0.6, 1.0)), r"center must be \[x, y\]"),
            (
                lambda: world.add_hinged_box("a", (0, 4), (0.5, 0.6, 1.0), open_angle_rad=4.0),
                "open_angle_rad",
            ),
            (lambda: world.add_drawer_box("a", (0, 4), (0.5, 0.6, 0.8), open_travel_m=0.5), "open_travel_m"),
            (lambda: world.add_drawer_box("a", (0, 4), (0.5, 0.6, 0.8), speed_mps=0), "speed_mps"),
        ]:
            with pytest.raises(WorldError, match=words):
                build()
        assert sorted(world.carriers) == ["cabinet", "drawers"]
