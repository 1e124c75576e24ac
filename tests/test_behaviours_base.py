"""MoveBase against a real pybullet world, with the harness."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld() as w:
        yield w


def test_move_base_runs_then_arrives_and_writes_the_pose(world: DarkoWorld) -> None:
    harness = Harness.behaviour("MoveBase", {"target": [2.0, 1.0, 0.5], "path": [[1.0, 0.0]]}, world=world)
    result = harness.run(max_ticks=300)
    assert result.final == "success"
    assert set(result.statuses[:-1]) == {"running"} and len(result.statuses) > 20
    assert "m to (2.00, 1.00)" in result.feedback[0]
    ((key, pose),) = result.writes
    assert key == "/base_pose" and pose == pytest.approx([2.0, 1.0, 0.5], abs=0.04)
    assert [e["key"] for e in result.of_kind("write")] == ["/base_pose"]


def test_move_base_fails_with_the_reason_when_blocked(world: DarkoWorld) -> None:
    world.add_box("the fridge", (3.0, 0.0, 0.9), (0.35, 0.35, 0.9))
    result = Harness.behaviour("MoveBase", {"target": [5.0, 0.0, 0.0]}, world=world).run(max_ticks=300)
    assert result.final == "failure"
    assert result.feedback[-1].startswith("blocked by the fridge")
    assert result.writes == []


def test_move_base_fails_at_once_for_a_target_in_an_obstacle(world: DarkoWorld) -> None:
    world.add_box("the fridge", (3.0, 0.0, 0.9), (0.35, 0.35, 0.9))
    result = Harness.behaviour("MoveBase", {"target": [3.0, 0.0, 0.0]}, world=world).run()
    assert result.statuses == ["failure"]
    assert "lies in the fridge" in result.feedback[-1]


def test_move_base_rejects_a_malformed_target_with_a_message(world: DarkoWorld) -> None:
    result = Harness.behaviour("MoveBase", {"target": [1.0, "north"]}, world=world).run()
    assert result.statuses == ["failure"]
    assert "MoveBase target must be [x, y, yaw]" in result.feedback[-1]
    assert result.of_kind("error")


def test_target_from_the_blackboard(world: DarkoWorld) -> None:
    harness = Harness.behaviour(
        "MoveBase", {"target": "{goal}"}, world=world, blackboard={"goal": [1.0, 0.0, 0.0]}
    )
    assert harness.run(max_ticks=200).final == "success"


def test_an_interrupted_move_base_stops_the_base(world: DarkoWorld) -> None:
    harness = Harness.behaviour("MoveBase", {"target": [6.0, 0.0, 0.0]}, world=world)
    assert harness.tick(10).final == "running"
    harness.root.stop(harness.root.status.INVALID)
    assert world.base.motion is not None and world.base.motion.state == "stopped"
