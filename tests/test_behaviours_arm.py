"""MoveArm against a real pybullet world, with the harness."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness

TARGET = [0.8, -0.3, -0.5, -1.6, 0.6, 1.2, 0.3]


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld() as w:
        yield w


def test_move_arm_runs_then_arrives_and_writes_the_joints(world: DarkoWorld) -> None:
    result = Harness.behaviour("MoveArm", {"target": TARGET}, world=world).run(max_ticks=200)
    assert result.final == "success"
    assert set(result.statuses[:-1]) == {"running"} and len(result.statuses) > 10
    assert result.feedback[0].endswith("rad to go (panda_joint1)")
    remaining = [float(text.split()[0]) for text in result.feedback[:-1]]
    assert remaining[0] > remaining[-1]
    ((key, joints),) = result.writes
    assert key == "/arm_joints"
    assert list(joints) == list(world.config.arm.joints)
    assert list(joints.values()) == pytest.approx(TARGET, abs=world.config.arm.joint_tolerance_rad)
    assert [e["key"] for e in result.of_kind("write")] == ["/arm_joints"]


def test_move_arm_home_and_a_partial_target_from_the_blackboard(world: DarkoWorld) -> None:
    harness = Harness.behaviour(
        "MoveArm",
        {"target": "{pose}", "joints": "{reached}"},
        world=world,
        blackboard={"pose": {"panda_joint1": 1.0}},
    )
    assert harness.run(max_ticks=200).final == "success"
    assert harness.get("reached")["panda_joint1"] == pytest.approx(1.0, abs=0.01)
    home = Harness.behaviour("MoveArm", {"target": "home"}, world=world).run(max_ticks=200)
    assert home.final == "success"
    assert list(home.writes[-1][1].values()) == pytest.approx(world.config.arm.home, abs=0.01)


@pytest.mark.parametrize(
    ("target", "words"),
    [
        ({"panda_joint4": 0.5}, "panda_joint4 = 0.5 rad is beyond its limits [-3.1416, 0.0]"),
        ({"wrist": 0.5}, "the arm has no joint 'wrist'; valid choices: panda_joint1,"),
        ([0.0, 1.0], "an arm target lists 7 joint positions"),
        (3.5, "MoveArm target must be a list of the arm's joint positions (rad)"),
    ],
)
def test_move_arm_fails_at_once_for_a_target_the_arm_cannot_take(
    world: DarkoWorld, target: object, words: str
) -> None:
    result = Harness.behaviour("MoveArm", {"target": target}, world=world).run()
    assert result.statuses == ["failure"]
    assert words in result.feedback[-1]
    assert result.writes == []


def test_move_arm_fails_with_the_reason_on_a_collision(world: DarkoWorld) -> None:
    world.add_box("the shelf", (-0.5, -0.21, 1.12), (0.05, 0.05, 0.05))
    result = Harness.behaviour("MoveArm", {"target": {"panda_joint1": 1.5}}, world=world).run(max_ticks=200)
    assert result.final == "failure"
    assert result.statuses[0] == "running"
    assert result.feedback[-1] == "panda_hand touches the shelf"
    assert result.writes == []


def test_move_arm_fails_on_a_self_collision(world: DarkoWorld) -> None:
    result = Harness.behaviour("MoveArm", {"target": {"panda_joint6": -0.08}}, world=world).run(max_ticks=200)
    assert result.final == "failure"
    assert result.feedback[-1] == "self-collision: panda_link5 touches panda_link7"


def test_an_interrupted_move_arm_stops_the_arm(world: DarkoWorld) -> None:
    harness = Harness.behaviour("MoveArm", {"target": {"panda_joint1": 2.5}}, world=world)
    assert harness.tick(8).final == "running"
    harness.root.stop(harness.root.status.INVALID)
    assert world.arm.motion is not None and world.arm.motion.state == "stopped"
    for _ in range(5):
        world.advance()
    then = world.arm_joints()["panda_joint1"]
    for _ in range(5):
        world.advance()
    assert world.arm_joints()["panda_joint1"] == pytest.approx(then, abs=0.01)
    assert then < 2.0
