"""The kinematic fidelity agrees with the dynamic one: the same route and arm motions, tick by tick, the
same blocked motions, the same clock; its physics handle integrates nothing."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from godhs_bt.robots.config import load_robot_config
from godhs_bt.sim.route import route
from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld

POSITION_TOLERANCE_M = 0.02
ANGLE_TOLERANCE_DEG = 1.0
SIM_TIME_TOLERANCE = 0.05
# The flat's start, in its corridor.
START = (3.0, -1.5, 0.0)
# A box beside the hand's path when panda_joint1 turns from home to 1.5 rad, the base at the origin.
SHELF = ("the shelf", (-0.5, -0.21, 1.12), (0.05, 0.05, 0.05))
LOOK_AHEAD = [0.0, -0.3, 0.0, -1.9, 0.0, 1.6, 0.785]
HAND = "panda_hand"


def _pair(**options: Any) -> dict[str, DarkoWorld]:
    return {fidelity: DarkoWorld(fidelity=fidelity, **options) for fidelity in ("dynamic", "kinematic")}


@pytest.fixture
def flats() -> Iterator[dict[str, DarkoWorld]]:
    worlds = _pair(scene=load_scene(resolve_scene_path("flat")))
    yield worlds
    for world in worlds.values():
        world.close()


@pytest.fixture
def shelves() -> Iterator[dict[str, DarkoWorld]]:
    worlds = _pair()
    for world in worlds.values():
        world.add_box(*SHELF)
    yield worlds
    for world in worlds.values():
        world.close()


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1) / 2
    return math.degrees(math.acos(max(-1.0, min(1.0, cos))))


def _disagreement(worlds: dict[str, DarkoWorld]) -> tuple[float, float]:
    """The largest position [m] and angle [deg] between the two worlds' base poses and hand poses."""
    dynamic, kinematic = worlds["dynamic"], worlds["kinematic"]
    (xd, yd, yawd), (xk, yk, yawk) = dynamic.base_pose(), kinematic.base_pose()
    hand_d, hand_k = dynamic.robot.link_pose(HAND), kinematic.robot.link_pose(HAND)
    position = max(math.hypot(xd - xk, yd - yk), float(np.linalg.norm(hand_d[:3, 3] - hand_k[:3, 3])))
    yaw = abs(math.degrees(math.remainder(yawd - yawk, math.tau)))
    return position, max(yaw, _angle_deg(hand_d, hand_k))


def _run(worlds: dict[str, DarkoWorld], start: Any, max_ticks: int = 600) -> dict[str, Any]:
    """Start the same motion in both worlds, advance them in lockstep to the end, checking every tick."""
    motions = {fidelity: start(world) for fidelity, world in worlds.items()}
    for _ in range(max_ticks):
        if all(m.done for m in motions.values()):
            break
        for fidelity, world in worlds.items():
            if not motions[fidelity].done:
                world.advance()
        position_m, angle_deg = _disagreement(worlds)
        assert position_m <= POSITION_TOLERANCE_M, (position_m, motions)
        assert angle_deg <= ANGLE_TOLERANCE_DEG, (angle_deg, motions)
    assert all(m.done for m in motions.values()), motions
    return motions


def _play(worlds: dict[str, DarkoWorld], script: list[tuple[Any, str, str]]) -> None:
    for start, state, reason in script:
        motions = _run(worlds, start)
        for fidelity, motion in motions.items():
            assert motion.state == state, (fidelity, motion.reason)
            assert motion.reason.startswith(reason), (fidelity, motion.reason)
    dynamic_s, kinematic_s = worlds["dynamic"].sim_time_s, worlds["kinematic"].sim_time_s
    assert kinematic_s == pytest.approx(dynamic_s, rel=SIM_TIME_TOLERANCE)


def test_both_fidelities_agree_on_a_route_arm_motions_and_a_base_driven_into_a_wall(
    flats: dict[str, DarkoWorld],
) -> None:
    scene = load_scene(resolve_scene_path("flat"))
    assert scene.start is not None and tuple(scene.start) == START
    footprint = load_robot_config().base.footprint_m
    script: list[tuple[Any, str, str]] = [
        (lambda w: w.move_arm(LOOK_AHEAD), "succeeded", ""),
        (lambda w: w.move_arm("home"), "succeeded", ""),
        (lambda w: w.move_base((4.5, -1.5, 1.0)), "succeeded", ""),
        (lambda w: w.move_base((4.5, -1.5, 0.0)), "succeeded", ""),
        (lambda w: w.move_base((5.0, -3.5, 0.0)), "blocked", "blocked by the wall at y = -3"),
        (lambda w: w.move_base(START), "succeeded", ""),
    ]
    script += [
        (lambda w, stop=stop: w.move_base(stop), "succeeded", "")
        for stop in route(scene, carriers=2, footprint_m=footprint)
    ]
    _play(flats, script)
    assert flats["dynamic"].sim_time_s > 20.0


def test_both_fidelities_stop_the_arm_at_a_shelf_and_move_it_away(shelves: dict[str, DarkoWorld]) -> None:
    _play(
        shelves,
        [
            (lambda w: w.move_arm({"panda_joint1": 1.5}), "collided", "panda_hand touches the shelf"),
            (lambda w: w.move_arm("home"), "succeeded", ""),
            (lambda w: w.move_arm({"panda_joint1": -1.0}), "succeeded", ""),
        ],
    )


def test_the_kinematic_world_integrates_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    with DarkoWorld(fidelity="kinematic") as world:
        steps = []
        monkeypatch.setattr(world.physics, "integrate", lambda: steps.append(1))
        motion = world.move_base((1.0, 0.5, 0.3))
        while not motion.done:
            world.advance()
        assert motion.state == "succeeded" and steps == []
        # The clock runs as in the dynamic world: one tick period per advance.
        ticks = round(world.sim_time_s / world.tick_period_s)
        assert world.sim_time_s == pytest.approx(ticks * world.tick_period_s)


def test_an_unknown_fidelity_is_refused_with_the_choices() -> None:
    from godhs_bt.errors import WorldError

    with pytest.raises(WorldError, match=r"no fidelity 'exact'.*dynamic, kinematic"):
        DarkoWorld(fidelity="exact")


def test_the_fidelity_setting_builds_a_kinematic_world() -> None:
    from godhs_bt.world import create_world

    world = create_world({"type": "darko", "fidelity": "kinematic"})
    try:
        assert isinstance(world, DarkoWorld) and world.fidelity == "kinematic"
    finally:
        world.close()


# A room with a dresser: a cup in its drawer, a candle on its top; the robot before its drawer.
DRESSER_HOME = """
version: 1
name: dresser
start: [2.0, 1.5, 1.5708]
rooms:
  - {id: room, type: bedroom, x: [0, 4], y: [0, 3]}
carriers:
  - {id: dresser, model: dresser, room: room, pose: [2.0, 2.7, -1.5708], size_m: [0.5, 1.0, 0.9]}
items:
  - {type: cup, carrier: dresser, feature: inside}
  - {type: candle, carrier: dresser, feature: top}
"""


@pytest.mark.parametrize("fidelity", ["dynamic", "kinematic"])
def test_what_lies_in_a_drawer_comes_out_with_it_and_goes_back_in(fidelity: str) -> None:
    from godhs_bt.sim.scene import loads_scene

    with DarkoWorld(scene=loads_scene(DRESSER_HOME, "dresser.yaml"), fidelity=fidelity) as world:
        p, c = world.physics.p, world.physics.client
        items = {kind: body for body, kind in world.scene_model.item_types.items()}

        def where(kind: str) -> np.ndarray:
            return np.array(p.getBasePositionAndOrientation(items[kind], physicsClientId=c)[0])

        cup, candle = where("cup"), where("candle")
        for goal, travel in (
            (world.open_carrier, world.carriers.carrier("dresser").open_position),
            (world.close_carrier, 0.0),
        ):
            motion = goal("dresser")
            while not motion.done:
                world.advance()
            assert motion.state == "succeeded", motion.reason
            # The drawer pulls out towards -y, the way the dresser faces.
            assert where("cup") == pytest.approx(cup - [0.0, travel, 0.0], abs=0.02)
            assert where("candle") == pytest.approx(candle, abs=0.005)
