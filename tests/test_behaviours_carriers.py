"""OpenCarrier and CloseCarrier against a real pybullet world, with the harness."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from godhs_bt.behaviours.motion.carriers import OpenCarrier
from godhs_bt.errors import SpecError
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness

# As in test_sim_carriers: a cabinet facing the base, whose door clears a base at x = 0.7.
CABINET = {"name": "cabinet", "center": (2.0, 0.0), "size_m": (0.5, 0.6, 1.0), "yaw": math.pi}


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld(start=(0.7, 0.0, 0.0)) as w:
        w.add_hinged_box(**CABINET)
        yield w


def test_open_carrier_runs_while_the_door_moves_then_succeeds(world: DarkoWorld) -> None:
    result = Harness.behaviour("OpenCarrier", {"carrier": "cabinet"}, world=world).run(max_ticks=100)
    assert result.final == "success"
    assert set(result.statuses[:-1]) == {"running"} and len(result.statuses) > 10
    assert result.feedback[0] == "cabinet door at 0.00 of 1.60 rad"
    assert result.feedback[-1] == "cabinet door is open"
    assert result.writes == [("/carrier_state", {"carrier": "cabinet", "open": True})]
    assert [(e["key"], e["value"]) for e in result.of_kind("write")] == [
        ("/carrier_state", {"carrier": "cabinet", "open": True})
    ]
    assert world.carrier_state("cabinet").position == pytest.approx(1.6, abs=0.01)


def test_close_carrier_closes_an_open_drawer_named_on_the_blackboard(world: DarkoWorld) -> None:
    # Beside the cabinet, 1.58 m from the base.
    world.add_drawer_box("drawers", (2.0, 1.2), (0.5, 0.6, 0.8), yaw=math.pi, reach_m=2.0)
    motion = world.open_carrier("drawers")
    while not motion.done:
        world.advance()
    assert motion.state == "succeeded", motion.reason
    harness = Harness.behaviour(
        "CloseCarrier",
        {"carrier": "{which}", "state": "{drawer_state}"},
        world=world,
        blackboard={"which": "drawers"},
    )
    result = harness.run(max_ticks=100)
    assert result.final == "success" and len(result.statuses) > 10
    assert result.writes == [("/drawer_state", {"carrier": "drawers", "open": False})]
    assert harness.get("drawer_state") == {"carrier": "drawers", "open": False}
    assert world.carrier_state("drawers").position == pytest.approx(0.0, abs=0.005)


def test_a_carrier_already_open_succeeds_at_once(world: DarkoWorld) -> None:
    result = Harness.behaviour("CloseCarrier", {"carrier": "cabinet"}, world=world).run()
    assert result.statuses == ["success"]
    assert result.writes == [("/carrier_state", {"carrier": "cabinet", "open": False})]


def test_out_of_reach_fails_at_once_with_the_distance_and_the_reach() -> None:
    with DarkoWorld() as world:
        world.add_hinged_box(**CABINET)
        result = Harness.behaviour("OpenCarrier", {"carrier": "cabinet"}, world=world).run()
    assert result.statuses == ["failure"]
    reason = "the cabinet door is 1.75 m from the base; reach is 1.2 m"
    assert result.feedback[-1] == reason
    # The try is kept for OpeningFailed: where the base stood (not given here) and why.
    assert result.writes == [("/door_tries", [{"carrier": "cabinet", "at": None, "reason": reason}])]


def test_a_blocked_door_fails_with_the_reason(world: DarkoWorld) -> None:
    world.add_box("a box", (1.4, 0.0, 0.3), (0.05, 0.05, 0.3))
    result = Harness.behaviour("OpenCarrier", {"carrier": "cabinet"}, world=world).run(max_ticks=100)
    assert result.final == "failure"
    assert result.statuses.count("running") >= 3
    assert result.feedback[-1].startswith("the cabinet door stopped at ")
    assert result.feedback[-1].endswith("short of open at 1.60 rad: blocked by a box")
    assert [key for key, _ in result.writes] == ["/door_tries"]


def test_a_door_stopped_late_is_open_enough_to_look_inside(world: DarkoWorld) -> None:
    # A post near the end of the door's swing (hinged at the cabinet's +y front corner): the door
    # stops past `enough` of the way, which counts as open, saying so.
    world.add_box("a post", (1.2, 0.25, 0.3), (0.01, 0.01, 0.3))
    result = Harness.behaviour("OpenCarrier", {"carrier": "cabinet"}, world=world).run(max_ticks=100)
    assert result.final == "success"
    assert "enough to look inside" in result.feedback[-1] and "blocked by a post" in result.feedback[-1]
    assert 0.75 * 1.6 <= world.carrier_state("cabinet").position < 1.6
    assert result.writes == [("/carrier_state", {"carrier": "cabinet", "open": True})]
    (recovery,) = result.of_kind("recovery")
    assert "enough to look inside" in recovery["message"]
    # Asked for the whole way, it fails as before.
    world.close_carrier("cabinet")
    for _ in range(60):
        world.advance()
    strict = Harness.behaviour("OpenCarrier", {"carrier": "cabinet", "enough": 1.0}, world=world)
    assert strict.run(max_ticks=100).final == "failure"


def test_an_unknown_carrier_fails_listing_the_known_ones(world: DarkoWorld) -> None:
    result = Harness.behaviour("OpenCarrier", {"carrier": "fridge"}, world=world).run()
    assert result.statuses == ["failure"]
    assert result.feedback[-1] == "the world has no carrier 'fridge'; valid choices: cabinet"
    assert [e["message"] for e in result.of_kind("error")] == [result.feedback[-1]]


def test_a_world_without_carriers_fails_at_load() -> None:
    with pytest.raises(SpecError) as info:
        Harness.behaviour("OpenCarrier", {"carrier": "cabinet"})
    assert "OpenCarrier needs a world with Articulation, which this run's world (FakeWorld)" in str(
        info.value
    )


def test_a_node_built_by_hand_in_a_world_without_carriers_fails_naming_it() -> None:
    result = Harness(OpenCarrier(carrier="cabinet")).run()
    assert result.statuses == ["failure"]
    assert "needs a world with Articulation; FakeWorld has none" in result.feedback[-1]


def test_an_interrupted_open_carrier_stops_the_door_where_it_is(world: DarkoWorld) -> None:
    harness = Harness.behaviour("OpenCarrier", {"carrier": "cabinet"}, world=world)
    assert harness.tick(5).final == "running"
    harness.root.stop(harness.root.status.INVALID)
    motion = world.carriers["cabinet"].motion
    assert motion is not None and motion.state == "stopped"
    world.advance()
    stopped_at = world.carrier_state("cabinet").position
    for _ in range(10):
        world.advance()
    assert 0.1 < stopped_at < 1.0
    assert world.carrier_state("cabinet").position == pytest.approx(stopped_at, abs=0.01)
    assert harness.result.writes == []


def test_opening_failed_names_each_pose_and_what_stopped_the_door_there() -> None:
    poses = [{"id": "ch0", "ch": [1.2, 3.4, 1.5708]}, {"id": "ch1", "ch": [0.9, 3.1, 0.0]}]
    tries = [{"carrier": "fridge", "at": [1.2, 3.4, 1.5708], "reason": "the fridge door stopped at "
              "0.08 rad, short of open at 1.60 rad: blocked by counter_1"}]  # fmt: skip
    node = Harness.behaviour(
        "OpeningFailed", {"carrier": "fridge_1", "poses": poses}, blackboard={"door_tries": tries}
    )
    result = node.run()
    assert result.statuses == ["failure"]
    (error,) = result.of_kind("error")
    assert error["cause"] == "door_not_opened"
    assert error["message"] == (
        "fridge_1 did not open from any of the 2 poses tried: from (1.20, 3.40, 90 deg): the fridge door "
        "stopped at 0.08 rad, short of open at 1.60 rad: blocked by counter_1; from (0.90, 3.10, 0 deg): "
        "the base did not get there"
    )


def test_a_failed_try_is_kept_with_the_pose_it_was_made_from(world: DarkoWorld) -> None:
    world.add_box("a box", (1.4, 0.0, 0.3), (0.05, 0.05, 0.3))
    at = [0.7, 0.0, 0.0]
    earlier = {"carrier": "cabinet", "at": [0.5, 0.0, 0.0], "reason": "an earlier try"}
    node = Harness.behaviour(
        "OpenCarrier", {"carrier": "cabinet", "at": at}, world=world, blackboard={"door_tries": [earlier]}
    )
    result = node.run(max_ticks=100)
    assert result.final == "failure"
    ((key, tries),) = result.writes
    assert key == "/door_tries" and tries[0] == earlier
    assert tries[1]["at"] == at and tries[1]["reason"].endswith("blocked by a box")
