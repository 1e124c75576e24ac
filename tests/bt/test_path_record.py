"""The runner's record of the robot's path: what it keeps, when it logs, and a real drive and arm move."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from godhs_bt.bt.path_record import BATCH, PathRecorder
from godhs_bt.events import Events, Recorder
from godhs_bt.metrics import path_length_m, path_rows
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness


class Poses:
    """A pose source at the unit-test boundary: the base and hand where the test puts them."""

    def __init__(self) -> None:
        self.base = (0.0, 0.0, 0.0)
        self.hand = (0.5, 0.0, 1.0)

    def base_pose(self) -> tuple[float, float, float]:
        return self.base

    def move_base(self, target: object, path: object = ()) -> None: ...

    def stop_base(self) -> None: ...

    def arm_joints(self) -> dict[str, float]:
        return {}

    def ee_position(self) -> tuple[float, float, float]:
        return self.hand

    def move_arm(self, target: object) -> None: ...

    def stop_arm(self) -> None: ...


def recorder() -> tuple[Poses, PathRecorder, Recorder]:
    poses, events, kept = Poses(), Events(), Recorder()
    events.listen(kept)
    return poses, PathRecorder(poses, events), kept


def test_a_drive_is_kept_every_step_and_logged_with_its_end_once_the_robot_stands() -> None:
    poses, path, kept = recorder()
    for tick in range(1, 14):
        # 3 cm a tick along x to 0.27 m (tick 10), then standing; the hand is carried along.
        x = min(tick - 1, 9) * 0.03
        poses.base, poses.hand = (x, 0.0, 0.0), (x + 0.5, 0.0, 1.0)
        path.sample(tick)
    # One event, once it stood: a pose every 5 cm or more, and where it stopped (less than a step
    # from the last), kept at the first tick it stood.
    (event,) = kept.of_kind("path")
    assert [row[:2] for row in event["base"]] == [
        [1, 0.0],
        [3, 0.06],
        [5, 0.12],
        [7, 0.18],
        [9, 0.24],
        [11, 0.27],
    ]
    assert path_length_m(path_rows(kept.events, "base"), 2) == pytest.approx(0.27)
    # Carried by the base, the hand did not move relative to it: its first position only.
    assert event["ee"] == [[1, 0.5, 0.0, 1.0]]


def test_the_hand_is_recorded_relative_to_the_base_so_a_turn_in_place_moves_it_not() -> None:
    poses, path, kept = recorder()
    for tick in range(1, 40):
        yaw = min(tick, 30) * 0.1
        poses.base = (1.0, 2.0, yaw)
        poses.hand = (1.0 + 0.5 * math.cos(yaw), 2.0 + 0.5 * math.sin(yaw), 1.0)
        path.sample(tick)
    base, ee = path_rows(kept.events, "base"), path_rows(kept.events, "ee")
    assert len(base) > 10 and path_length_m(base, 2) == pytest.approx(0.0)
    assert [row[1:] for row in ee] == [pytest.approx([0.5, 0.0, 1.0], abs=1e-4)]


def test_a_long_drive_is_logged_in_batches_before_it_ends() -> None:
    poses, path, kept = recorder()
    for tick in range(1, 2 * BATCH + 10):
        poses.base = (tick * 0.1, 0.0, 0.0)
        path.sample(tick)
    assert len(kept.of_kind("path")) >= 2
    path.flush()
    rows = path_rows(kept.events, "base")
    assert [row[0] for row in rows] == list(range(1, 2 * BATCH + 10))


def test_a_world_without_a_base_records_nothing() -> None:
    events, kept = Events(), Recorder()
    events.listen(kept)
    path = PathRecorder(object(), events)
    path.sample(1)
    path.flush()
    assert kept.events == []


@pytest.fixture(params=("dynamic", "kinematic"))
def world(request: pytest.FixtureRequest) -> Iterator[DarkoWorld]:
    with DarkoWorld(fidelity=request.param) as w:
        yield w


def test_a_real_drive_s_path_is_logged_as_it_went(world: DarkoWorld) -> None:
    # Through (1, 0) to (2, 1): 1 m and then 1.41 m.
    harness = Harness.behaviour("MoveBase", {"target": [2.0, 1.0, 0.5], "path": [[1.0, 0.0]]}, world=world)
    result = harness.run(max_ticks=300)
    assert result.final == "success"
    base, ee = path_rows(result.events, "base"), path_rows(result.events, "ee")
    assert base[0][1:3] == pytest.approx([0.0, 0.0], abs=1e-3)
    assert base[-1][1:] == pytest.approx([2.0, 1.0, 0.5], abs=0.04)
    assert path_length_m(base, 2) == pytest.approx(1 + math.sqrt(2), abs=0.1)
    assert path_length_m(ee, 3) < 0.02


def test_a_real_arm_move_is_the_hand_s_path_with_the_base_standing(world: DarkoWorld) -> None:
    start = world.ee_position()
    target = [0.8, -0.3, -0.5, -1.6, 0.6, 1.2, 0.3]
    result = Harness.behaviour("MoveArm", {"target": target}, world=world).run(max_ticks=200)
    assert result.final == "success"
    base, ee = path_rows(result.events, "base"), path_rows(result.events, "ee")
    assert path_length_m(base, 2) == 0.0
    # The hand's path is at least the straight line from where it started to where it ended.
    assert path_length_m(ee, 3) >= math.dist(start, world.ee_position()) - 0.01 > 0.1
