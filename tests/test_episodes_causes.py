"""Each failed search is counted once, by the first thing that stood between it and its target."""

from __future__ import annotations

import pytest

from godhs_bt.episodes.causes import cause_table, causes_markdown, first_cause, infeasible_first
from godhs_bt.errors import DoorError, GodhsError
from godhs_bt.mapping.carrier_cloud import SparseCloudError
from godhs_bt.mapping.paths import NoPathError, StartBlockedError
from godhs_bt.planning.errors import ChassisError, OutOfReachError, ViewpointError
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.vocabulary import FAILURE_CAUSES

# The flat keeps the orange inside its fridge (the robot lists it as fridge_1) and a book inside
# each of three shelves.
FLAT = load_scene(bundled_scenes()["flat"])
FRIDGE = {"id": "fridge_1", "model": "fridge", "xy": [-5.5, -5.6]}
SHELF = {"id": "shelf_3", "model": "shelf", "xy": [8.0, -5.8]}


def mark(carrier: dict[str, object], feature: str = "", tick: int = 0) -> dict[str, object]:
    event = {"event": "search", "tick": tick, "level": "region" if feature else "carrier"}
    event.update(carrier=carrier["id"], model=carrier["model"], xy=carrier["xy"])
    if feature:
        event["feature"] = feature
    return event


def error(message: str, cause: str | None = None, tick: int = 0) -> dict[str, object]:
    event: dict[str, object] = {"event": "error", "tick": tick, "node": "Node", "message": message}
    if cause:
        event["cause"] = cause
    return event


def base_at(tick: int, x: float, y: float) -> dict[str, object]:
    return {"event": "path", "tick": tick, "base": [[tick, x, y, 0.0]], "ee": []}


def cause_of(events: list[dict[str, object]], outcome: str = "exhausted", target: str = "orange") -> str:
    return first_cause(outcome, "Search failed", events, FLAT, target, [FRIDGE, SHELF]).cause


def test_a_carrier_missing_from_the_list_is_the_first_cause() -> None:
    why = first_cause("exhausted", "Search failed", [], FLAT, "orange", [SHELF])
    assert why.cause == "not_in_map"
    assert "fridge" in why.message


def test_the_target_s_feature_inspected_in_vain_is_inspected_not_seen() -> None:
    events = [mark(FRIDGE), error("no route", "no_route"), mark(FRIDGE, "inside")]
    assert cause_of(events) == "inspected_not_seen"
    # The errors met on the carrier (views not taken) are named with it.
    why = first_cause("exhausted", "", events, FLAT, "orange", [FRIDGE, SHELF])
    assert why.message.endswith("no view showed the orange (1 error(s) on it, the first Node: no route)")
    why = first_cause("exhausted", "", [mark(FRIDGE), mark(FRIDGE, "inside")], FLAT, "orange", [FRIDGE])
    assert why.message.endswith("no view showed the orange")


def test_the_first_error_met_on_the_carrier_names_the_cause() -> None:
    events = [
        mark(SHELF),
        error("no EE candidate of shelf_3", "no_chassis_pose"),  # another carrier's
        mark(FRIDGE),
        error("the world opens no door at fridge_1", "door_not_opened"),
        error("no route to the CH pose", "no_route"),
    ]
    why = first_cause("exhausted", "Search failed", events, FLAT, "orange", [FRIDGE, SHELF])
    assert why.cause == "door_not_opened"
    assert "opens no door at fridge_1" in why.message


def test_an_error_of_no_known_kind_is_other_with_its_message() -> None:
    assert cause_of([mark(FRIDGE), error("something else")]) == "other"


def test_a_carrier_never_started_on_is_not_tried_or_the_budget() -> None:
    assert cause_of([mark(SHELF)]) == "not_tried"
    assert cause_of([mark(SHELF)], outcome="budget") == "budget"
    # Started on, no error, but its inside never inspected: the search chose other features.
    assert cause_of([mark(FRIDGE), mark(FRIDGE, "top")]) == "not_tried"


def test_routes_failing_from_one_spot_carrier_after_carrier_are_trapped() -> None:
    other = {"id": "bed_1", "model": "bed", "xy": [0.0, 0.0]}
    events = [
        base_at(10, 1.0, 1.0),
        mark(SHELF, tick=20),
        error("no way on the lattice leads from (1.00, 1.00)", "no_route", tick=21),
        base_at(30, 1.05, 1.0),
        mark(other, tick=40),
        error("no way on the lattice leads from (1.05, 1.00)", "no_route", tick=41),
    ]
    why = first_cause("exhausted", "Search failed", events, FLAT, "orange", [FRIDGE, SHELF, other])
    assert why.cause == "trapped"
    assert "2 carriers" in why.message
    # The base drove away between them: not trapped, the fridge was only never tried.
    events.insert(3, base_at(25, 3.0, 1.0))
    assert first_cause("exhausted", "", events, FLAT, "orange", [FRIDGE, SHELF, other]).cause == "not_tried"


def test_the_carrier_the_search_came_furthest_with_names_the_cause() -> None:
    # Books stand in three shelves: one not listed, one never tried, one inspected in vain.
    events = [mark(SHELF), mark(SHELF, "inside")]
    why = first_cause("exhausted", "", events, FLAT, "book", [SHELF])
    assert why.cause == "inspected_not_seen"


def test_an_episode_that_never_searched_says_why() -> None:
    why = first_cause(
        "explore_failed", "the exploration did not finish: ExploreHome failed", [], FLAT, "orange", None
    )
    assert (why.cause, why.message) == (
        "explore_failed",
        "the exploration did not finish: ExploreHome failed",
    )


def test_without_a_carrier_list_the_marked_carriers_stand_for_it() -> None:
    assert first_cause(
        "exhausted", "", [mark(FRIDGE), mark(FRIDGE, "inside")], FLAT, "orange", None
    ).cause == ("inspected_not_seen")
    assert first_cause("exhausted", "", [mark(SHELF)], FLAT, "orange", None).cause == "not_in_map"


@pytest.mark.parametrize(
    ("error_type", "cause"),
    [
        (NoPathError, "no_route"),
        (StartBlockedError, "no_route"),
        (ChassisError, "no_chassis_pose"),
        (ViewpointError, "no_chassis_pose"),
        (OutOfReachError, "out_of_reach"),
        (SparseCloudError, "no_cloud"),
        (DoorError, "door_not_opened"),
        (GodhsError, None),
    ],
)
def test_errors_carry_the_cause_of_their_kind(error_type: type[GodhsError], cause: str | None) -> None:
    assert error_type.cause == cause
    assert cause is None or cause in FAILURE_CAUSES


def test_the_table_counts_failed_searches_per_tree_by_cause() -> None:
    records = [
        {"key": {"tree": "godhs"}, "found": False, "cause": "no_route"},
        {"key": {"tree": "godhs"}, "found": False, "cause": "no_route"},
        {"key": {"tree": "godhs"}, "found": True},
        {"key": {"tree": "nearest"}, "found": False, "cause": "trapped"},
    ]
    assert cause_table(records) == {"godhs": {"no_route": 2}, "nearest": {"trapped": 1}}


def test_a_target_no_camera_pose_sees_is_infeasible_before_any_other_cause_but_a_crash() -> None:
    reason = "top of shelf_2 at 1.80 m: no camera pose sees it"
    failed = {"found": False, "outcome": "exhausted", "cause": "inspected_not_seen", "feasible": False,
              "infeasible_reason": reason}  # fmt: skip
    found = infeasible_first(failed)
    assert found is not None and (found.cause, found.message) == ("infeasible", reason)
    assert infeasible_first({**failed, "outcome": "explore_failed"}) is not None
    # A crash is a bug whatever the target; a search that found it, or may have, has no such cause.
    assert infeasible_first({**failed, "outcome": "crashed"}) is None
    assert infeasible_first({**failed, "found": True}) is None
    assert infeasible_first({**failed, "feasible": True}) is None
    assert infeasible_first({**failed, "feasible": None}) is None
    assert FAILURE_CAUSES[0] == "infeasible"


def test_the_cause_table_shows_infeasible_searches_first_with_their_reason() -> None:
    reason = "top of shelf_2 at 1.80 m: no camera pose sees it"
    records = [
        {"key": {"tree": "godhs"}, "found": False, "cause": "no_route", "cause_message": "MoveBase: no way"},
        {"key": {"tree": "godhs"}, "found": False, "cause": "infeasible", "cause_message": reason},
        {"key": {"tree": "nearest"}, "found": False, "cause": "infeasible", "cause_message": reason},
    ]
    lines = causes_markdown(records).splitlines()
    assert lines[0] == "| tree | failed | infeasible | no_route |"
    assert lines[2:4] == ["| godhs | 2 | 1 | 1 |", "| nearest | 1 | 1 | 0 |"]
    assert f"- 2 x infeasible: {reason}" in lines


def test_an_exploration_that_fails_says_what_failed_it_not_only_which_node() -> None:
    from godhs_bt.bt.spec import loads_spec
    from godhs_bt.episodes import explored
    from godhs_bt.sim.world import DarkoWorld

    spec = loads_spec(
        """
version: 1
main: explore
world: {type: darko, scene: flat}
blackboard: {goal: [1.0, 1.0]}
trees:
  explore:
    root:
      sequence:
        name: ExploreHome
        memory: true
        children:
          - NavigateTo: {name: Drive, goal: "{goal}"}
"""
    )
    home = explored.explore(spec, DarkoWorld(scene=FLAT, fidelity="kinematic"), {}, "prior", 0, 100, 60)
    assert home.outcome == "exhausted"
    assert home.reason.startswith("ExploreHome failed")
    assert "first error: Drive: no occupancy grid to plan on" in home.reason


def test_a_carrier_the_robot_numbers_its_own_way_is_named_both_ways() -> None:
    why = first_cause("exhausted", "", [mark(FRIDGE), mark(FRIDGE, "inside")], FLAT, "orange", [FRIDGE])
    assert "fridge_1 (the scene's fridge)" in why.message
