"""The ranked expansion: one child per element of a ranked blackboard list, reordered live.

Every tree here is built from a YAML spec through the harness. Most templates log the element
when its child starts (a ``Log`` leaf, so the ``message`` events give the order in which the
children started) and then keep the child RUNNING for a few ticks with a ``TickCounter``, so
that the ranking can be changed on the blackboard between ticks while a child runs.
"""

from __future__ import annotations

from typing import Any

import py_trees
import pytest

from godhs_bt.bt.ranked_expansion import RankedExpansion, Reorder, element_id
from godhs_bt.testing import Harness, HarnessResult
from godhs_bt.testing.fake_world import FakeWorld, Place

Status = py_trees.common.Status
Blackboard = py_trees.blackboard.Blackboard

# Logs the element, then RUNNING for `duration` ticks, then FAILURE.
VISIT = (
    "{sequence: {name: Visit, memory: true, children: ["
    '{Log: {message: "{room}"}}, {TickCounter: {duration: %d, completion_status: failure}}]}}'
)
# Logs the element, RUNNING for one tick, then SUCCESS only for the element equal to /goal.
GOAL = (
    "{sequence: {name: Visit, memory: true, children: ["
    '{Log: {message: "{room}"}}, {TickCounter: {duration: 1, completion_status: success}}, '
    '{CheckBlackboard: {key: "{/goal}", value: "{room}"}}]}}'
)


def ranked_spec(
    child: str,
    rooms: str = "[a, b, c]",
    preempt: bool = False,
    reason: str | None = None,
    blackboard: str = "",
    over: str = "{rooms}",
) -> str:
    """A spec whose main tree is one ranked expansion 'Rooms' over `rooms` with `child` as template."""
    lines = ["blackboard:"]
    if rooms:
        lines.append(f"  rooms: {rooms}")
    lines += [f"  {line}" for line in blackboard.splitlines() if line.strip()]
    if len(lines) == 1:
        lines = []
    lines += [
        "trees:",
        "  main:",
        "    root:",
        "      ranked:",
        "        name: Rooms",
        f'        over: "{over}"',
        "        as: room",
        f"        preempt: {'true' if preempt else 'false'}",
    ]
    if reason is not None:
        lines.append(f'        reason: "{reason}"')
    lines.append(f"        child: {child}")
    return "\n".join(lines) + "\n"


def expansion(harness: Harness) -> RankedExpansion:
    assert isinstance(harness.root, RankedExpansion)
    return harness.root


def started(result: HarnessResult) -> list[str]:
    """The elements in the order their children started (the template's Log messages)."""
    return [e["message"] for e in result.of_kind("message")]


def started_at(result: HarnessResult) -> list[tuple[int, str]]:
    return [(e["tick"], e["message"]) for e in result.of_kind("message")]


def child_names(harness: Harness) -> list[str]:
    return [child.name for child in harness.root.children]


# -- rank order, success, failure --------------------------------------------------------------


def test_children_run_one_after_the_other_in_rank_order_and_it_fails_when_all_have_failed() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]"))
    result = harness.run(max_ticks=50)

    assert started_at(result) == [(1, "a"), (3, "b"), (5, "c")]
    # Each child runs two ticks and fails on the third; the next one starts in that same tick.
    assert result.statuses == ["running"] * 6 + ["failure"]
    assert result.feedback[-1] == "all 3 failed"
    assert child_names(harness) == ["Visit[a]", "Visit[b]", "Visit[c]"]
    assert [c.status for c in harness.root.children] == [Status.FAILURE] * 3
    assert expansion(harness).reorders == []


def test_it_succeeds_with_the_first_child_that_succeeds_and_never_starts_the_later_ones() -> None:
    harness = Harness.from_yaml(ranked_spec(GOAL, rooms="[a, b, c, d]", blackboard="goal: b"))
    result = harness.run(max_ticks=50)

    assert result.statuses == ["running", "running", "success"]
    assert started(result) == ["a", "b"]
    assert result.feedback[-1] == "succeeded with b"
    statuses = {child.name: child.status for child in harness.root.children}
    assert statuses == {
        "Visit[a]": Status.FAILURE,
        "Visit[b]": Status.SUCCESS,
        "Visit[c]": Status.INVALID,
        "Visit[d]": Status.INVALID,
    }


def test_the_running_feedback_names_the_running_child_and_the_pending_ones_in_order() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]"))
    result = harness.tick(3)
    assert result.feedback[0] == "0 done, running a, next: b > c"
    assert result.feedback[2] == "1 done, running b, next: c"


def test_an_empty_ranking_fails_at_once_without_an_error() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[]"))
    result = harness.tick()
    assert result.statuses == ["failure"]
    assert result.feedback == ["the ranking is empty"]
    assert harness.root.children == []
    assert result.of_kind("error") == []


def test_a_missing_ranking_fails_with_a_message_and_an_error_event() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms=""))
    result = harness.tick()
    assert result.statuses == ["failure"]
    message = "Rooms: the ranking {/rooms} is not on the blackboard"
    assert result.feedback == [message]
    errors = result.of_kind("error")
    assert [(e["node"], e["message"], e["tick"]) for e in errors] == [("Rooms", message, 1)]
    assert harness.root.children == []  # not even the preview


@pytest.mark.parametrize(
    ("rooms", "type_name"), [("kitchen", "str"), ("3", "int"), ("{a: 1}", "dict"), ("null", "NoneType")]
)
def test_a_ranking_that_is_not_a_list_fails_with_a_message_naming_the_type(
    rooms: str, type_name: str
) -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms=rooms))
    result = harness.tick()
    assert result.statuses == ["failure"]
    message = f"Rooms: the ranking {{/rooms}} must be a list, got {type_name}"
    assert result.feedback == [message]
    assert [e["message"] for e in result.of_kind("error")] == [message]


def test_a_tuple_is_a_ranking_too() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 0, rooms=""), blackboard={"rooms": ("a", "b")})
    result = harness.run(max_ticks=10)
    assert started(result) == ["a", "b"]
    assert result.final == "failure"


def test_the_ranking_may_be_a_field_of_a_blackboard_entry() -> None:
    harness = Harness.from_yaml(
        ranked_spec(VISIT % 0, rooms="", blackboard="scene: {rooms: [b, a]}", over="{scene.rooms}")
    )
    result = harness.run(max_ticks=10)
    assert started(result) == ["b", "a"]


def test_the_ranking_may_be_an_item_of_a_list_on_the_blackboard() -> None:
    harness = Harness.from_yaml(
        ranked_spec(VISIT % 0, rooms="", blackboard="levels: [[x], [b, a]]", over="{levels.1}")
    )
    result = harness.run(max_ticks=10)
    assert started(result) == ["b", "a"]


def test_a_ranking_field_that_is_missing_fails_naming_the_field() -> None:
    harness = Harness.from_yaml(
        ranked_spec(VISIT % 0, rooms="", blackboard="scene: {places: [a]}", over="{scene.rooms}")
    )
    result = harness.tick()
    assert result.statuses == ["failure"]
    assert result.feedback[0].startswith("Rooms: the ranking {/scene.rooms}: no entry 'rooms'")
    assert "places" in result.feedback[0]  # the valid choices
    assert [e["message"] for e in result.of_kind("error")] == result.feedback


def test_a_ranking_that_disappears_while_running_keeps_the_last_order_and_reports_it_once() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]"))
    harness.tick()
    Blackboard.unset("/rooms")
    result = harness.tick(4)

    errors = result.of_kind("error")
    assert len(errors) == 1
    assert errors[0]["tick"] == 2
    assert errors[0]["message"] == (
        "Rooms: the ranking {/rooms} is not on the blackboard; keeping the last order"
    )
    assert result.statuses == ["running"] * 5
    assert started_at(result) == [(1, "a"), (3, "b"), (5, "c")]

    # Back again (and changed): it is followed again.
    Blackboard.set("/rooms", ["c", "b", "a", "z"])
    result = harness.run(max_ticks=20)
    assert started(result) == ["a", "b", "c", "z"]
    assert len(result.of_kind("error")) == 1


# -- reordering --------------------------------------------------------------------------------


def test_pending_children_follow_a_new_ranking_and_the_running_child_goes_on() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c, d]"))
    harness.tick()
    Blackboard.set("/rooms", ["a", "d", "b", "c"])
    result = harness.tick()

    node = expansion(harness)
    assert node.order == ["a", "d", "b", "c"]
    assert node.pending == ["d", "b", "c"]
    assert child_names(harness) == ["Visit[a]", "Visit[d]", "Visit[b]", "Visit[c]"]
    assert [r.as_dict() for r in node.reorders] == [
        {
            "tick": 2,
            "node": "Rooms",
            "old": ["a", "b", "c", "d"],
            "new": ["a", "d", "b", "c"],
            "added": [],
            "removed": [],
            "preempted": None,
            "reason": "{/rooms} changed: d moved up from 3 to 1 of the pending",
        }
    ]
    assert result.feedback[-1].endswith(
        "| reordered: {/rooms} changed: d moved up from 3 to 1 of the pending"
    )

    result = harness.run(max_ticks=50)
    # a was not restarted: it logged once and failed on tick 3 as it would have without the change.
    assert started_at(result) == [(1, "a"), (3, "d"), (5, "b"), (7, "c")]
    assert result.final == "failure"


def test_without_preempt_a_child_ranked_above_the_running_one_waits_for_it() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]"))
    harness.tick()
    Blackboard.set("/rooms", ["c", "b", "a"])
    result = harness.tick()

    node = expansion(harness)
    running = harness.root.children[0]
    assert running.name == "Visit[a]"
    assert running.status == Status.RUNNING
    assert node.order == ["a", "c", "b"]
    assert [(r.preempted, r.new) for r in node.reorders] == [(None, ["a", "c", "b"])]

    result = harness.run(max_ticks=50)
    assert started_at(result) == [(1, "a"), (3, "c"), (5, "b")]


def test_with_preempt_an_overtaking_child_stops_the_running_one_which_goes_back_among_the_pending() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]", preempt=True))
    harness.tick()
    a_child = harness.root.children[0]
    Blackboard.set("/rooms", ["b", "a", "c"])
    result = harness.tick()

    node = expansion(harness)
    assert a_child.status == Status.INVALID  # stopped
    assert started_at(result) == [(1, "a"), (2, "b")]  # b started in the tick of the change
    assert result.statuses == ["running", "running"]
    assert node.order == ["b", "a", "c"]
    assert node.pending == ["a", "c"]
    assert [r.as_dict() for r in node.reorders] == [
        {
            "tick": 2,
            "node": "Rooms",
            "old": ["a", "b", "c"],
            "new": ["b", "a", "c"],
            "added": [],
            "removed": [],
            "preempted": "a",
            "reason": "{/rooms} changed: preempted a",
        }
    ]

    result = harness.run(max_ticks=50)
    # a starts over (it logs again) once b has failed, then c.
    assert started_at(result) == [(1, "a"), (2, "b"), (4, "a"), (6, "c")]
    assert result.final == "failure"


def test_with_preempt_the_running_child_goes_on_while_it_still_ranks_first() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]", preempt=True))
    harness.tick()
    Blackboard.set("/rooms", ["a", "c", "b"])
    harness.tick()

    node = expansion(harness)
    assert harness.root.children[0].status == Status.RUNNING
    assert [(r.preempted, r.new) for r in node.reorders] == [(None, ["a", "c", "b"])]
    result = harness.run(max_ticks=50)
    assert started_at(result) == [(1, "a"), (3, "c"), (5, "b")]


def test_with_preempt_a_running_child_dropped_from_the_ranking_is_stopped_and_removed() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]", preempt=True))
    harness.tick()
    a_child = harness.root.children[0]
    Blackboard.set("/rooms", ["b", "c"])
    result = harness.run(max_ticks=50)

    assert a_child.status == Status.INVALID
    assert started_at(result) == [(1, "a"), (2, "b"), (4, "c")]
    assert child_names(harness) == ["Visit[b]", "Visit[c]"]
    (reorder,) = expansion(harness).reorders
    assert (reorder.old, reorder.new, reorder.preempted) == (["a", "b", "c"], ["b", "c"], "a")


def test_elements_added_to_the_ranking_get_children_ticked_in_their_rank_position() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, c]"))
    harness.tick()
    Blackboard.set("/rooms", ["a", "b", "c", "z"])
    harness.tick()

    node = expansion(harness)
    assert child_names(harness) == ["Visit[a]", "Visit[b]", "Visit[c]", "Visit[z]"]
    (reorder,) = node.reorders
    assert (reorder.tick, reorder.old, reorder.new) == (2, ["a", "c"], ["a", "b", "c", "z"])
    assert (reorder.added, reorder.removed, reorder.preempted) == (["b", "z"], [], None)
    assert reorder.reason == "{/rooms} changed: added b, z"

    result = harness.run(max_ticks=50)
    # The new children were set up like the others: their Log leaves reach the episode's events.
    assert started_at(result) == [(1, "a"), (3, "b"), (5, "c"), (7, "z")]
    assert result.final == "failure"


def test_an_element_added_above_the_running_one_runs_next_without_preempt() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, c]"))
    harness.tick()
    Blackboard.set("/rooms", ["b", "a", "c"])
    result = harness.run(max_ticks=50)
    assert started_at(result) == [(1, "a"), (3, "b"), (5, "c")]
    (reorder,) = expansion(harness).reorders
    assert (reorder.added, reorder.new) == (["b"], ["a", "b", "c"])


def test_pending_elements_removed_from_the_ranking_lose_their_child() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c, d]"))
    harness.tick()
    Blackboard.set("/rooms", ["a", "c"])
    harness.tick()

    node = expansion(harness)
    assert child_names(harness) == ["Visit[a]", "Visit[c]"]
    (reorder,) = node.reorders
    assert (reorder.old, reorder.new, reorder.added, reorder.removed) == (
        ["a", "b", "c", "d"],
        ["a", "c"],
        [],
        ["b", "d"],
    )
    assert reorder.reason == "{/rooms} changed: removed b, d"

    result = harness.run(max_ticks=50)
    assert started(result) == ["a", "c"]
    assert result.feedback[-1] == "all 2 failed"


def test_a_running_element_removed_from_the_ranking_keeps_running_without_preempt() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]"))
    harness.tick()
    a_child = harness.root.children[0]
    Blackboard.set("/rooms", ["b", "c"])
    result = harness.tick()

    assert a_child.status == Status.RUNNING
    assert a_child in harness.root.children
    assert expansion(harness).pending == ["b", "c"]
    result = harness.run(max_ticks=50)
    assert started_at(result) == [(1, "a"), (3, "b"), (5, "c")]
    assert a_child.status == Status.FAILURE


def test_the_reason_says_which_elements_overtook_others_not_those_moved_by_a_removal() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c, d, e]"))
    harness.tick()
    Blackboard.set("/rooms", ["a", "n", "e", "c", "d"])  # b dropped, n added, e overtakes c and d
    harness.tick()
    (reorder,) = expansion(harness).reorders
    assert reorder.reason == "{/rooms} changed: e moved up from 4 to 2 of the pending; added n; removed b"


def test_children_that_already_ran_keep_their_place_at_the_front() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 1, rooms="[a, b, c, d]"))
    harness.tick(2)  # a ran (failed) and b is running
    Blackboard.set("/rooms", ["d", "c", "b", "a"])
    harness.tick()

    (reorder,) = expansion(harness).reorders
    assert (reorder.tick, reorder.old, reorder.new) == (3, ["a", "b", "c", "d"], ["a", "b", "d", "c"])
    assert reorder.reason == "{/rooms} changed: d moved up from 2 to 1 of the pending"
    result = harness.run(max_ticks=50)
    assert started(result) == ["a", "b", "d", "c"]


def test_an_unchanged_ranking_records_no_reorder() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]"))
    harness.tick()
    Blackboard.set("/rooms", ["a", "b", "c"])  # a new list, the same ranking
    result = harness.run(max_ticks=50)
    assert expansion(harness).reorders == []
    assert result.of_kind("reorder") == []


def test_a_ranking_changed_by_a_child_that_then_fails_in_the_same_tick_picks_the_next_child() -> None:
    # Every child re-ranks (a carrier searched in vain) and fails in the same tick.
    child = (
        "{sequence: {name: Visit, memory: true, children: ["
        '{Log: {message: "{room}"}}, {SetBlackboard: {key: "{/rooms}", value: [a, c, b]}}, Failure]}}'
    )
    harness = Harness.from_yaml(ranked_spec(child, rooms="[a, b, c]"))
    result = harness.tick()

    assert result.statuses == ["failure"]
    assert started(result) == ["a", "c", "b"]
    (reorder,) = expansion(harness).reorders
    assert (reorder.tick, reorder.old, reorder.new) == (1, ["a", "b", "c"], ["a", "c", "b"])


# -- the record of reorders ----------------------------------------------------------------------


def test_a_reorder_made_by_the_tree_itself_carries_the_reason_text_from_the_blackboard() -> None:
    child = (
        "{sequence: {name: Visit, memory: true, children: ["
        '{Log: {message: "{room}"}}, '
        '{SetBlackboard: {key: "{/why}", value: "c is likelier"}}, '
        '{SetBlackboard: {key: "{/rooms}", value: [a, c, b]}}, '
        "{TickCounter: {duration: 1, completion_status: failure}}]}}"
    )
    harness = Harness.from_yaml(ranked_spec(child, rooms="[a, b, c]", reason="{why}"))
    result = harness.run(max_ticks=50)

    assert started_at(result) == [(1, "a"), (2, "c"), (3, "b")]
    (reorder,) = expansion(harness).reorders
    # Written in tick 1, followed from tick 2: the tick in which the change was applied.
    assert reorder == Reorder(
        tick=2,
        node="Rooms",
        old=["a", "b", "c"],
        new=["a", "c", "b"],
        added=[],
        removed=[],
        preempted=None,
        reason="{/rooms} changed: c moved up from 2 to 1 of the pending (c is likelier)",
    )


def test_the_reason_text_may_be_a_field_of_a_blackboard_entry() -> None:
    harness = Harness.from_yaml(
        ranked_spec(VISIT % 2, rooms="[a, b, c]", reason="{ranker.why}", blackboard="ranker: {why: ''}")
    )
    harness.tick()
    Blackboard.set("/ranker", {"why": "the model says c", "model": "x"})
    Blackboard.set("/rooms", ["a", "c", "b"])
    harness.tick()
    (reorder,) = expansion(harness).reorders
    assert reorder.reason == "{/rooms} changed: c moved up from 2 to 1 of the pending (the model says c)"


def test_every_reorder_is_also_a_reorder_event_with_the_same_fields() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c, d]", preempt=True, reason="{why}"))
    harness.tick()
    Blackboard.set("/rooms", ["a", "d", "c", "b"])
    harness.tick()
    Blackboard.set("/why", "saw a clue")
    Blackboard.set("/rooms", ["c", "a", "x"])
    result = harness.run(max_ticks=50)

    reorders = expansion(harness).reorders
    assert len(reorders) == 2
    # No reason text on the blackboard yet: the reason says only what changed.
    assert reorders[0].reason == "{/rooms} changed: d moved up from 3 to 1 of the pending"
    second = reorders[1]
    assert (second.tick, second.old, second.new) == (3, ["a", "d", "c", "b"], ["c", "a", "x"])
    assert (second.added, second.removed, second.preempted) == (["x"], ["d", "b"], "a")
    # c is first only because d was dropped and a preempted: it overtook no pending element.
    assert second.reason == "{/rooms} changed: added x; removed d, b; preempted a (saw a clue)"

    events = result.of_kind("reorder")
    assert [{k: v for k, v in e.items() if k not in ("event", "sim_time_s")} for e in events] == [
        r.as_dict() for r in reorders
    ]
    assert started(result) == ["a", "c", "a", "x"]


def test_a_reorder_driven_by_the_fake_world_behaviours_moves_the_hinted_room_up() -> None:
    text = """
blackboard: {rooms: [living_room, bedroom, kitchen]}
trees:
  main:
    root:
      ranked:
        name: Rooms
        over: "{rooms}"
        as: room
        reason: "{ranking_reason}"
        child:
          sequence:
            name: Room
            memory: true
            children:
              - GoToPlace: {place: "{room}"}
              - ObservePlace
              - PromoteHinted: {ranking: "{rooms}", hints: {fruit_bowl: kitchen}}
              - SearchPlace: {place: "{room}", target: orange, duration_s: 0.5}
"""
    world = FakeWorld(
        {
            "hall": Place("hall", (0, 0)),
            "living_room": Place("living_room", (1, 0), objects=["fruit_bowl"]),
            "bedroom": Place("bedroom", (0, 1)),
            "kitchen": Place("kitchen", (0, -1), items=["orange"]),
        },
        tick_period_s=0.5,
    )
    harness = Harness.from_yaml(text, world=world)
    result = harness.run(max_ticks=100)

    assert result.final == "success"
    entered = [value for key, value in result.writes if key == "/robot_place"]
    assert entered == ["living_room", "kitchen"]
    assert harness.get("found") == {"item": "orange", "place": "kitchen"}
    (reorder,) = expansion(harness).reorders
    assert (reorder.old, reorder.new) == (
        ["living_room", "bedroom", "kitchen"],
        ["living_room", "kitchen", "bedroom"],
    )
    assert reorder.reason.endswith("(saw fruit_bowl -> kitchen)")
    assert harness.root.children[2].status == Status.INVALID  # the bedroom was never started


# -- elements --------------------------------------------------------------------------------


def test_duplicates_in_the_ranking_get_one_child_at_their_first_place() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 0, rooms="[a, b, a, c, b]"))
    result = harness.run(max_ticks=10)
    assert child_names(harness) == ["Visit[a]", "Visit[b]", "Visit[c]"]
    assert started(result) == ["a", "b", "c"]
    assert result.feedback[-1] == "all 3 failed"


def test_duplicates_in_a_new_ranking_count_once() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c]"))
    harness.tick()
    Blackboard.set("/rooms", ["a", "c", "c", "b", "a"])
    result = harness.run(max_ticks=50)
    assert started(result) == ["a", "c", "b"]
    (reorder,) = expansion(harness).reorders
    assert reorder.new == ["a", "c", "b"]


def test_mapping_elements_are_identified_by_id_and_their_fields_reach_the_template() -> None:
    text = """
blackboard:
  rooms:
    - {id: kitchen, label: The kitchen}
    - {id: den, label: The den}
    - {id: attic, label: The attic}
trees:
  main:
    root:
      ranked:
        name: Rooms
        over: "{rooms}"
        as: room
        child:
          sequence:
            name: Visit
            memory: true
            children:
              - Log: {message: "{room.label}"}
              - GoToPlace: {place: "{room.id}"}
              - Failure
"""
    world = FakeWorld(
        {
            "hall": Place("hall", (0, 0)),
            "kitchen": Place("kitchen", (0.5, 0)),
            "den": Place("den", (1, 0)),
            "attic": Place("attic", (1.5, 0)),
        },
        tick_period_s=0.5,
    )
    harness = Harness.from_yaml(text, world=world)
    harness.tick()
    assert child_names(harness) == ["Visit[kitchen]", "Visit[den]", "Visit[attic]"]
    den_child = harness.root.children[1]
    # The same ids in another order, one with another label: reordered by id, children kept.
    Blackboard.set(
        "/rooms",
        [{"id": "attic"}, {"id": "kitchen", "label": "x"}, {"id": "den", "label": "renamed"}],
    )
    result = harness.run(max_ticks=50)

    (reorder,) = expansion(harness).reorders
    assert (reorder.old, reorder.new) == (["kitchen", "den", "attic"], ["kitchen", "attic", "den"])
    assert harness.root.children[2] is den_child
    assert started(result) == ["The kitchen", "The attic", "The den"]
    assert [value for key, value in result.writes if key == "/robot_place"] == ["kitchen", "attic", "den"]


def test_element_ids() -> None:
    assert element_id("kitchen") == "kitchen"
    assert element_id(3) == "3"
    assert element_id({"id": 7, "label": "x"}) == "7"
    assert element_id({"label": "x", "n": 1}) == element_id({"n": 1, "label": "x"})


def test_an_element_whose_child_cannot_be_built_is_reported_once_and_skipped() -> None:
    child = (
        "{sequence: {name: Visit, memory: true, children: ["
        '{Log: {message: "{room.id}"}}, {TickCounter: {duration: 1, completion_status: failure}}]}}'
    )
    harness = Harness.from_yaml(ranked_spec(child, rooms="[{id: a}, {label: no id}, {id: c}]"))
    result = harness.run(max_ticks=50)

    assert started(result) == ["a", "c"]
    assert result.final == "failure"
    errors = result.of_kind("error")
    assert len(errors) == 1
    assert errors[0]["node"] == "Rooms"
    assert errors[0]["message"].startswith('cannot build the child for {"label": "no id"}')
    assert "no entry 'id'" in errors[0]["message"]
    assert expansion(harness).reorders == []


# -- subtree instances, restarts, the preview ---------------------------------------------------

SUBTREE_SPEC = """
blackboard: {rooms: %s}
trees:
  main:
    root:
      ranked:
        name: Rooms
        over: "{rooms}"
        as: room
        child: {subtree: {ref: one_room, name: Room, params: {room: "{room}"}}}
  one_room:
    params: [room]
    root:
      sequence:
        name: OneRoom
        memory: true
        children:
          - SetBlackboard: {key: "{note}", value: "{room}"}
          - Failure
"""


def _private_notes(result: HarnessResult) -> dict[str, Any]:
    return {key: value for key, value in result.writes if key.endswith("/note")}


def test_each_child_has_its_own_private_blackboard_namespace() -> None:
    harness = Harness.from_yaml(SUBTREE_SPEC % "[a, b]")
    result = harness.run(max_ticks=10)

    notes = _private_notes(result)
    assert sorted(notes.values()) == ["a", "b"]
    assert len(notes) == 2
    assert "/note" not in notes
    for key, value in notes.items():
        assert harness.get(key) == value
    assert child_names(harness) == ["Room[a]", "Room[b]"]


def test_elements_whose_ids_differ_only_in_punctuation_have_distinct_namespaces() -> None:
    harness = Harness.from_yaml(SUBTREE_SPEC % '["a-b", "a_b"]')
    result = harness.run(max_ticks=10)
    assert len(_private_notes(result)) == 2


def test_restarting_after_failure_rebuilds_the_children_from_the_current_ranking() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 1, rooms="[a, b]"))
    result = harness.run(max_ticks=20)
    assert result.final == "failure"
    old_children = list(harness.root.children)

    Blackboard.set("/rooms", ["c", "a"])
    result = harness.tick()
    assert result.statuses[-1] == "running"
    assert child_names(harness) == ["Visit[c]", "Visit[a]"]
    assert not set(harness.root.children) & set(old_children)
    result = harness.run(max_ticks=20)
    assert started(result) == ["a", "b", "c", "a"]
    assert result.final == "failure"
    assert expansion(harness).reorders == []  # a rebuild is not a reorder


def test_restarting_after_success_starts_again_from_the_top() -> None:
    harness = Harness.from_yaml(ranked_spec(GOAL, rooms="[a, b]", blackboard="goal: b"))
    result = harness.run(max_ticks=20)
    assert result.final == "success"
    Blackboard.set("/goal", "a")
    result = harness.run(max_ticks=20)
    assert result.final == "success"
    assert started(result) == ["a", "b", "a"]


def test_before_the_first_tick_a_preview_child_shows_the_template() -> None:
    harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b]"))
    (preview,) = harness.root.children
    assert preview.name == "Visit[<room>]"
    assert [c.name for c in preview.children] == ["Log", "TickCounter"]

    result = harness.tick()
    assert preview not in harness.root.children
    assert preview.status == Status.INVALID  # never ticked
    assert child_names(harness) == ["Visit[a]", "Visit[b]"]
    assert started(result) == ["a"]


def test_the_preview_of_a_subtree_template_is_named_after_the_subtree_node() -> None:
    harness = Harness.from_yaml(SUBTREE_SPEC % "[a]")
    assert child_names(harness) == ["Room[<room>]"]
