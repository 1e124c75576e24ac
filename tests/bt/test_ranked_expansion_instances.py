"""The ranked expansion's children as subtree instances: a private namespace each, rebuilt on
a restart, and the preview child shown before the first tick.
"""

from __future__ import annotations

from typing import Any

from godhs_bt.testing import Harness, HarnessResult

from .ranked_specs import GOAL, VISIT, Blackboard, Status, child_names, expansion, ranked_spec, started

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
