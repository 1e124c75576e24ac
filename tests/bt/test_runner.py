"""The runner: an Episode ticks a tree, advances the world between ticks and ends with an outcome."""

from __future__ import annotations

import time
from typing import ClassVar

import py_trees
import pytest

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.registry import Registry
from godhs_bt.bt.runner import Episode, EpisodeResult, Outcome, reset_blackboard
from godhs_bt.bt.spec import loads_spec
from godhs_bt.errors import WorldError
from godhs_bt.events import Recorder
from godhs_bt.services import Services
from godhs_bt.testing import fake_registry
from godhs_bt.testing.fake_world import FakeWorld, Place


class Boom(Behaviour):
    """Raises a RuntimeError (a bug) when ticked."""

    type_id = "Boom"

    def update(self) -> Status:
        raise RuntimeError("boom in update")


class Refuse(Behaviour):
    """Raises a WorldError (a refused request, not a bug) when ticked."""

    type_id = "Refuse"

    def update(self) -> Status:
        raise WorldError("the door is locked")


class Tidy(Behaviour):
    """RUNNING forever; records how it was terminated (a motion behaviour stops the robot there)."""

    type_id = "Tidy"
    terminated: ClassVar[list[str]] = []

    def update(self) -> Status:
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        Tidy.terminated.append(new_status.name.lower())


class BadStop(Behaviour):
    """RUNNING forever; raises when terminated."""

    type_id = "BadStop"

    def update(self) -> Status:
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID:
            raise RuntimeError("cannot stop")


class Nap(Behaviour):
    """Sleeps a little every tick and stays RUNNING (for the wall-clock budget)."""

    type_id = "Nap"

    def update(self) -> Status:
        time.sleep(0.002)
        return Status.RUNNING


def registry() -> Registry:
    registry = Registry()
    for btype in fake_registry():
        registry.add(btype)
    for klass in (Boom, Refuse, Nap, Tidy, BadStop):
        registry.add(klass)
    return registry


def build(root_yaml: str, **trees: str) -> py_trees.behaviour.Behaviour:
    """The main tree of a spec whose root is `root_yaml` (flow-style YAML)."""
    text = "trees:\n  main:\n    root: " + root_yaml + "\n"
    return loads_spec(text, registry=registry()).build()


def episode(root: py_trees.behaviour.Behaviour, **kwargs: object) -> tuple[Episode, Recorder]:
    ep = Episode(root, **kwargs)  # type: ignore[arg-type]
    recorder = Recorder()
    ep.events.listen(recorder)
    return ep, recorder


# -- outcomes ---------------------------------------------------------------------------------


def test_a_tree_that_succeeds_is_found() -> None:
    ep, _ = episode(build("{TickCounter: {duration: 2}}"), world=FakeWorld())
    result = ep.run(max_ticks=100)
    assert isinstance(result, EpisodeResult)
    assert result.outcome is Outcome.SUCCEEDED
    assert result.ticks == 3
    assert result.reason == "TickCounter succeeded"
    assert (result.error, result.traceback) == (None, None)


def test_a_tree_that_fails_is_exhausted_and_the_reason_has_its_feedback() -> None:
    root = build('{CheckBlackboard: {key: "{door}", value: open}}')
    ep, _ = episode(root, blackboard={"/door": "shut"})
    result = ep.run(max_ticks=100)
    assert result.outcome is Outcome.EXHAUSTED
    assert result.ticks == 1
    assert result.reason == "CheckBlackboard failed: /door = 'shut'"


def test_the_tick_budget_ends_a_run_that_never_finishes_and_stops_the_tree() -> None:
    root = build("{sequence: {name: Seq, memory: true, children: [Success, Running]}}")
    ep, _ = episode(root, world=FakeWorld())
    result = ep.run(max_ticks=5)
    assert result.outcome is Outcome.BUDGET
    assert result.ticks == 5
    assert result.reason == "tick budget of 5 ticks used up"
    assert root.status == Status.INVALID  # interrupted, not left RUNNING
    assert [child.status for child in root.children] == [Status.INVALID, Status.INVALID]


def test_behaviours_still_running_when_the_budget_runs_out_are_terminated() -> None:
    Tidy.terminated.clear()
    ep, _ = episode(build("{sequence: {name: Seq, memory: true, children: [Tidy]}}"))
    ep.run(max_ticks=3)
    assert Tidy.terminated == ["invalid"]


def test_an_error_while_stopping_the_tree_is_an_error_outcome_not_an_exception() -> None:
    ep, recorder = episode(build("BadStop"))
    result = ep.run(max_ticks=2)
    assert result.outcome is Outcome.ERROR
    assert result.reason == "RuntimeError while stopping the tree"
    assert result.error == "RuntimeError: cannot stop"
    assert result.traceback is not None and "cannot stop" in result.traceback
    (error,) = recorder.of_kind("error")
    assert error["message"] == "while stopping the tree: RuntimeError: cannot stop"
    assert recorder.events[-1]["outcome"] == "error"


def test_the_wall_clock_budget_ends_a_run_between_ticks() -> None:
    ep, _ = episode(build("Nap"))
    result = ep.run(max_ticks=1_000_000, max_wall_s=0.02)
    assert result.outcome is Outcome.BUDGET
    assert result.reason == "wall-clock budget of 0.02 s used up"
    assert 1 <= result.ticks < 1_000_000
    assert ep.root.status == Status.INVALID


def test_a_behaviour_raising_a_bug_ends_the_run_with_error_and_the_traceback() -> None:
    root = build("{sequence: {name: Seq, memory: true, children: [{TickCounter: {duration: 1}}, Boom]}}")
    ep, recorder = episode(root, world=FakeWorld())
    result = ep.run(max_ticks=100)  # does not raise

    assert result.outcome is Outcome.ERROR
    assert result.ticks == 2
    assert result.reason == "RuntimeError during tick 2"
    assert result.error == "RuntimeError: boom in update"
    assert result.traceback is not None
    assert "in update" in result.traceback
    assert result.traceback.rstrip().endswith("RuntimeError: boom in update")
    (error,) = recorder.of_kind("error")
    assert (error["tick"], error["node"], error["message"]) == (2, None, "RuntimeError: boom in update")
    assert error["traceback"] == result.traceback
    assert root.status == Status.INVALID  # the running tree was interrupted
    assert recorder.events[-1]["event"] == "episode_end"
    assert recorder.events[-1]["outcome"] == "error"


def test_a_godhs_error_in_a_behaviour_fails_that_node_and_is_not_an_internal_error() -> None:
    ep, recorder = episode(build("{selector: {name: Sel, memory: false, children: [Refuse, Success]}}"))
    result = ep.run(max_ticks=10)
    assert result.outcome is Outcome.SUCCEEDED
    (error,) = recorder.of_kind("error")
    assert (error["node"], error["message"]) == ("Refuse", "the door is locked")


@pytest.mark.parametrize(
    ("outcome", "code"),
    [
        (Outcome.FOUND, 0),
        (Outcome.SUCCEEDED, 0),
        (Outcome.EXHAUSTED, 1),
        (Outcome.BUDGET, 1),
        (Outcome.ERROR, 3),
        (Outcome.INTERRUPTED, 130),
    ],
)
def test_exit_codes(outcome: Outcome, code: int) -> None:
    assert outcome.exit_code == code


def test_outcomes_are_their_names_in_text() -> None:
    assert [o.value for o in Outcome] == ["found", "succeeded", "exhausted", "budget", "interrupted", "error"]
    assert Outcome("budget") is Outcome.BUDGET


# -- the world ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("root", "max_ticks", "outcome", "ticks"),
    [
        ("{TickCounter: {duration: 3}}", 100, Outcome.SUCCEEDED, 4),
        ("{TickCounter: {duration: 3, completion_status: failure}}", 100, Outcome.EXHAUSTED, 4),
        ("Running", 6, Outcome.BUDGET, 6),
        ("Success", 100, Outcome.SUCCEEDED, 1),
    ],
)
def test_the_world_advances_once_between_ticks_and_not_after_the_last(
    root: str, max_ticks: int, outcome: Outcome, ticks: int
) -> None:
    world = FakeWorld(tick_period_s=0.5)
    ep, recorder = episode(build(root), world=world)
    result = ep.run(max_ticks=max_ticks)
    assert (result.outcome, result.ticks) == (outcome, ticks)
    assert world.advances == ticks - 1
    # Each tick saw the world one period further on; the result has the time of the last tick.
    starts = [e for e in recorder.events if e["event"] == "status" and e["node"] == ep.root.name]
    assert starts[0]["sim_time_s"] == 0.0
    assert result.sim_time_s == (ticks - 1) * 0.5
    assert recorder.events[-1]["sim_time_s"] == result.sim_time_s


def test_events_carry_the_tick_and_sim_time_they_happened_in() -> None:
    root = build(
        "{sequence: {name: Seq, memory: true, children: ["
        "{Log: {message: one}}, {TickCounter: {duration: 1}}, {Log: {message: two}}]}}"
    )
    ep, recorder = episode(root, world=FakeWorld(tick_period_s=0.5))
    ep.run(max_ticks=10)
    messages = [(e["tick"], e["sim_time_s"], e["message"]) for e in recorder.of_kind("message")]
    assert messages == [(1, 0.0, "one"), (2, 0.5, "two")]


def test_a_run_continued_after_its_budget_advances_the_world_between_its_ticks() -> None:
    world = FakeWorld(tick_period_s=0.5)
    ep, _ = episode(build("{TickCounter: {duration: 4}}"), world=world)
    assert ep.run(max_ticks=2).outcome is Outcome.BUDGET
    assert world.advances == 1
    # The first run stopped the tree, so the counter starts over: five more ticks.
    result = ep.run(max_ticks=10)
    assert (result.outcome, result.ticks) == (Outcome.SUCCEEDED, 7)
    assert world.advances == 6


def test_step_advances_the_world_after_a_running_tick() -> None:
    world = FakeWorld(tick_period_s=0.5)
    ep, _ = episode(build("{TickCounter: {duration: 1}}"), world=world)
    assert ep.step() == Status.RUNNING
    assert world.advances == 1
    assert ep.step() == Status.SUCCESS
    assert world.advances == 1  # nothing left to wait for


def test_the_robot_moves_between_ticks() -> None:
    world = FakeWorld({"hall": Place("hall", (0, 0)), "den": Place("den", (1, 0))}, tick_period_s=0.25)
    ep, recorder = episode(build("{GoToPlace: {place: den}}"), world=world)
    result = ep.run(max_ticks=100)
    assert (result.outcome, result.ticks) == (Outcome.SUCCEEDED, 5)
    assert world.at == "den"
    writes = recorder.of_kind("write")
    assert [(e["tick"], e["key"], e["value"]) for e in writes] == [(5, "/robot_place", "den")]


# -- events --------------------------------------------------------------------------------------


def test_status_changes_are_events_with_the_node_path_old_new_and_feedback() -> None:
    root = build(
        "{sequence: {name: Seq, memory: true, children: [{TickCounter: {name: Count, duration: 1}}, Success]}}"
    )
    ep, recorder = episode(root)
    ep.run(max_ticks=10)
    changes = [(e["tick"], e["node"], e["old"], e["new"]) for e in recorder.of_kind("status")]
    assert changes == [
        (1, "Seq", "invalid", "running"),
        (1, "Seq/Count", "invalid", "running"),
        (2, "Seq", "running", "success"),
        (2, "Seq/Count", "running", "success"),
        (2, "Seq/Success", "invalid", "success"),
    ]
    assert all("feedback" in e for e in recorder.of_kind("status"))


def test_a_node_whose_status_stays_the_same_gives_no_further_status_events() -> None:
    ep, recorder = episode(build("Running"))
    ep.run(max_ticks=5)
    # Running from the first tick on, then stopped when the budget ends the run.
    assert [(e["tick"], e["new"]) for e in recorder.of_kind("status")] == [(1, "running"), (5, "invalid")]


def test_the_status_feedback_is_the_nodes_feedback_message() -> None:
    world = FakeWorld({"hall": Place("hall", (0, 0)), "den": Place("den", (2, 0))})
    ep, recorder = episode(build("{GoToPlace: {place: den}}"), world=world)
    ep.run(max_ticks=1)
    first, stopped = recorder.of_kind("status")
    assert first["feedback"] == "2.0 m to den"
    assert stopped["new"] == "invalid"


def test_episode_start_and_end_frame_the_events() -> None:
    ep, recorder = episode(build("{TickCounter: {duration: 1}}"), world=FakeWorld(tick_period_s=0.5))
    result = ep.run(max_ticks=50, max_wall_s=30.0)
    start, end = recorder.events[0], recorder.events[-1]
    assert start == {
        "event": "episode_start",
        "tick": 0,
        "sim_time_s": 0.0,
        "root": "TickCounter",
        "world": "FakeWorld",
        "max_ticks": 50,
        "max_wall_s": 30.0,
        "rate_hz": None,
        "llm_time": "wall",
    }
    assert end["event"] == "episode_end"
    assert (end["outcome"], end["reason"], end["ticks"]) == ("succeeded", "TickCounter succeeded", 2)
    assert end["sim_time_s"] == result.sim_time_s == 0.5
    assert end["wall_time_s"] >= 0
    assert [e["event"] for e in recorder.events].count("episode_start") == 1
    assert [e["event"] for e in recorder.events].count("episode_end") == 1


def test_an_episode_without_world_says_so_at_start() -> None:
    ep, recorder = episode(build("Success"))
    result = ep.run()
    assert recorder.events[0]["world"] is None
    assert result.sim_time_s == 0.0


def test_on_tick_is_called_after_every_step() -> None:
    seen: list[int] = []
    ep, _ = episode(build("{TickCounter: {duration: 3}}"))
    ep.run(max_ticks=10, on_tick=lambda e: seen.append(e.ticks))
    assert seen == [1, 2, 3, 4]


def test_the_result_lists_the_reorders_of_every_ranked_expansion() -> None:
    text = """
blackboard: {rooms: [a, b, c]}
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
              - SetBlackboard: {key: "{/rooms}", value: [a, c, b]}
              - TickCounter: {duration: 1, completion_status: failure}
"""
    spec = loads_spec(text, registry=fake_registry())
    ep, recorder = episode(spec.build(), blackboard=spec.blackboard)
    result = ep.run(max_ticks=50)
    assert result.outcome is Outcome.EXHAUSTED
    assert len(result.reorders) == 1
    assert result.reorders[0]["old"] == ["a", "b", "c"]
    assert result.reorders[0]["new"] == ["a", "c", "b"]
    assert result.reorders[0]["tick"] == recorder.of_kind("reorder")[0]["tick"] == 2


def test_the_result_keeps_the_reorders_of_expansions_rebuilt_while_the_tree_ran() -> None:
    # The inner expansion of the first attempt reorders and is then thrown away when the retry
    # restarts the outer one (which rebuilds its children).
    text = """
blackboard: {rooms: [r], spots: [a, b, c]}
trees:
  main:
    root:
      retry:
        attempts: 2
        child:
          ranked:
            name: Rooms
            over: "{rooms}"
            as: room
            child:
              ranked:
                name: Spots
                over: "{spots}"
                as: spot
                child:
                  sequence:
                    name: Spot
                    memory: true
                    children:
                      - SetBlackboard: {key: "{/spots}", value: [c, b, a]}
                      - TickCounter: {duration: 1, completion_status: failure}
"""
    spec = loads_spec(text, registry=fake_registry())
    ep, recorder = episode(spec.build(), blackboard=spec.blackboard)
    result = ep.run(max_ticks=50)
    assert result.outcome is Outcome.EXHAUSTED
    events = recorder.of_kind("reorder")
    assert len(events) == 1
    assert result.reorders == [
        {k: v for k, v in e.items() if k not in ("event", "sim_time_s")} for e in events
    ]
    assert result.reorders[0]["new"] == ["a", "c", "b"]


# -- the blackboard ------------------------------------------------------------------------------


def test_initial_blackboard_entries_replace_whatever_was_there() -> None:
    py_trees.blackboard.Blackboard.set("/stale", "left over")
    root = build('{CheckBlackboard: {key: "{target}", value: orange}}')
    ep, _ = episode(root, blackboard={"/target": "orange", "/rooms": ["a"]})
    result = ep.run(max_ticks=10)
    assert result.outcome is Outcome.SUCCEEDED
    storage = py_trees.blackboard.Blackboard.storage
    assert storage == {"/target": "orange", "/rooms": ["a"]}


def test_reset_blackboard() -> None:
    py_trees.blackboard.Blackboard.set("/old", 1)
    reset_blackboard({"/new": 2})
    assert py_trees.blackboard.Blackboard.storage == {"/new": 2}
    reset_blackboard()
    assert py_trees.blackboard.Blackboard.storage == {}


def test_services_reach_every_behaviour() -> None:
    class Probe(Behaviour):
        type_id = "Probe"

        def update(self) -> Status:
            return Status.SUCCESS if self.services.llm == "the model" else Status.FAILURE

    ep, _ = episode(
        py_trees.composites.Sequence("Seq", memory=True, children=[Probe()]),
        services=Services(llm="the model"),
    )
    assert ep.run(max_ticks=5).outcome is Outcome.SUCCEEDED


def test_status_events_name_every_node_by_its_path() -> None:
    root = build(
        "{sequence: {name: Seq, memory: true, children: [Success, {inverter: {name: Not, child: Failure}}]}}"
    )
    ep, recorder = episode(root)
    ep.run(max_ticks=5)
    paths = sorted({e["node"] for e in recorder.of_kind("status")})
    assert paths == ["Seq", "Seq/Not", "Seq/Not/Failure", "Seq/Success"]


def test_the_status_events_are_those_of_a_walk_of_every_node_at_every_tick(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # After a tick only the subtrees it ticked or stopped are walked for status changes; the
    # events must be those of walking the whole tree: a preempting ranked expansion whose
    # children are reordered, stopped, sent back and started again, inside a retrying selector.
    from godhs_bt.testing import Harness

    from .test_ranked_expansion import VISIT, ranked_spec

    def events(full: bool) -> list[tuple[int, str, str, str]]:
        if full:
            walk = Episode._record_status_changes
            monkeypatch.setattr(Episode, "_record_status_changes", lambda self, ticked=None: walk(self, None))
        harness = Harness.from_yaml(ranked_spec(VISIT % 2, rooms="[a, b, c, d]", preempt=True))
        harness.tick()
        py_trees.blackboard.Blackboard.set("/rooms", ["c", "a", "b", "d"])
        harness.tick(3)
        py_trees.blackboard.Blackboard.set("/rooms", ["d", "b", "c", "a"])
        result = harness.run(max_ticks=60)
        monkeypatch.undo()
        return [(e["tick"], e["node"], e["old"], e["new"]) for e in result.of_kind("status")]

    pruned, full = events(full=False), events(full=True)
    assert len(pruned) > 20
    assert pruned == full
