"""The pybullet DARKO world: stepping, determinism, clean shutdown, and base motion."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pybullet
import pytest

from godhs_bt.errors import WorldError
from godhs_bt.sim.world import DarkoWorld, wrap_angle
from godhs_bt.world import World, create_world


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld() as w:
        yield w


def drive(world: DarkoWorld, target: tuple[float, float, float], path=(), max_ticks: int = 600):
    motion = world.move_base(target, path)
    ticks = 0
    while not motion.done and ticks < max_ticks:
        world.advance()
        ticks += 1
    return motion, ticks


def test_it_is_a_world_with_the_rates_of_darko_yaml(world: DarkoWorld) -> None:
    assert isinstance(world, World)
    assert world.tick_period_s == pytest.approx(0.1)
    world.advance()
    world.advance()
    assert world.sim_time_s == pytest.approx(0.2)
    assert world.base_pose() == pytest.approx((0.0, 0.0, 0.0), abs=1e-6)
    assert world.arm_joints()["panda_joint4"] == pytest.approx(-2.356, abs=1e-3)


def test_the_base_arrives_within_tolerance_through_waypoints(world: DarkoWorld) -> None:
    motion, ticks = drive(world, (3.0, 2.0, 1.2), path=[(2.0, 0.0)])
    assert motion.state == "arrived", motion.reason
    x, y, yaw = world.base_pose()
    assert math.hypot(x - 3.0, y - 2.0) <= world.config.base.position_tolerance_m
    assert abs(wrap_angle(yaw - 1.2)) <= world.config.base.yaw_tolerance_rad
    # 2 m then about 2.24 m at no more than 1 m/s takes at least 4.2 s.
    assert ticks * world.tick_period_s >= 4.2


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
    assert motion.state == "arrived"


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
    assert motion.state == "arrived"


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


def test_same_seed_same_run() -> None:
    poses = []
    for _ in range(2):
        with DarkoWorld(seed=3) as w:
            w.add_box("a box", (2.0, 1.0, 0.3), (0.2, 0.2, 0.3))
            drive(w, (3.0, 2.0, 0.5), path=[(1.0, 2.0)])
            poses.append((w.base_pose(), w.sim_time_s))
    assert poses[0] == poses[1]


def test_closing_releases_the_physics_client() -> None:
    clients = []
    for _ in range(20):
        w = DarkoWorld(walls=False)
        clients.append(w.client)
        w.close()
        w.close()
    assert all(not pybullet.getConnectionInfo(c)["isConnected"] for c in clients)
    with pytest.raises(WorldError, match="closed"):
        w.advance()


def test_from_config_checks_the_settings() -> None:
    world = create_world({"type": "darko", "start": [1.0, -1.0, 0.5], "walls": False})
    try:
        assert world.base_pose() == pytest.approx((1.0, -1.0, 0.5), abs=1e-6)  # type: ignore[attr-defined]
    finally:
        world.close()
    for settings, words in [
        ({"gravity": 1}, "no setting 'gravity'"),
        ({"gui": "yes"}, "'gui' must be true or false"),
        ({"start": [0, 0]}, "'start' must be [x, y, yaw]"),
        ({"floor_m": [[0, -1], [0, 1]]}, "'floor_m' must be"),
        ({"robot": "/no/such/darko.yaml"}, "cannot read robot parameters"),
    ]:
        with pytest.raises(Exception, match=words.replace("[", r"\[")):
            DarkoWorld.from_config(settings)


def test_joints_and_links_are_looked_up_by_name(world: DarkoWorld) -> None:
    assert world.joint_index("panda_joint1") != world.joint_index("base_yaw")
    with pytest.raises(WorldError) as info:
        world.joint_index("elbow")
    assert "panda_joint4" in (info.value.choices or [])
    assert world.link_index("camera_optical_frame") >= 0


def test_gui_without_a_display_is_refused_with_a_message(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(WorldError, match="needs a display"):
        DarkoWorld(gui=True)
