"""The ranked expansion reordered live: pending children follow a new ranking, a running one
goes on unless the spec asks to preempt, and every reorder is recorded with its reason.
"""

from __future__ import annotations

from godhs_bt.bt.ranked_expansion import Reorder
from godhs_bt.testing import Harness
from godhs_bt.testing.fake_world import FakeWorld, Place

from .ranked_specs import VISIT, Blackboard, Status, child_names, expansion, ranked_spec, started, started_at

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
