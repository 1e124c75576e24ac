"""The ranked expansion: one child per element of a ranked blackboard list, in rank order.

What it ticks and when it succeeds or fails, where the ranking may come from, and how elements
are told apart; its reordering is test_ranked_expansion_reorder's, its children's namespaces,
restarts and preview test_ranked_expansion_instances'. The specs: ranked_specs.
"""

from __future__ import annotations

import pytest

from godhs_bt.bt.ranked_expansion import element_id
from godhs_bt.testing import Harness
from godhs_bt.testing.fake_world import FakeWorld, Place

from .ranked_specs import (
    GOAL,
    VISIT,
    Blackboard,
    Status,
    child_names,
    expansion,
    ranked_spec,
    started,
    started_at,
)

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
