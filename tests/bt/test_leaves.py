"""The built-in leaves: py_trees' basic behaviours, blackboard utilities, Wait and Log."""

from __future__ import annotations

from typing import Any

import pytest

from godhs_bt.bt.runner import Episode, Outcome
from godhs_bt.bt.spec import loads_spec
from godhs_bt.errors import SpecError
from godhs_bt.events import Recorder
from godhs_bt.testing import Harness
from godhs_bt.testing.fake_world import FakeWorld


def leaf_spec(body: str) -> str:
    return f"trees:\n  main:\n    root: {body}\n"


# -- py_trees' own leaves ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("type_id", "status"), [("Success", "success"), ("Failure", "failure"), ("Running", "running")]
)
def test_constant_leaves(type_id: str, status: str) -> None:
    harness = Harness.from_yaml(leaf_spec(type_id))
    assert harness.tick(3).statuses == [status] * 3


def test_tick_counter_runs_for_its_duration_then_completes() -> None:
    harness = Harness.from_yaml(leaf_spec("{TickCounter: {duration: 2, completion_status: failure}}"))
    assert harness.run(max_ticks=10).statuses == ["running", "running", "failure"]


def test_tick_counter_defaults_to_five_ticks_then_success() -> None:
    harness = Harness.behaviour("TickCounter")
    assert harness.run(max_ticks=10).statuses == ["running"] * 5 + ["success"]


def test_tick_counter_starts_counting_again_when_restarted() -> None:
    harness = Harness.behaviour("TickCounter", {"duration": 1})
    assert harness.tick(4).statuses == ["running", "success", "running", "success"]


def test_success_every_n() -> None:
    harness = Harness.behaviour("SuccessEveryN", {"n": 3})
    assert harness.tick(6).statuses == ["failure", "failure", "success"] * 2


def test_periodic_cycles_running_success_failure() -> None:
    harness = Harness.behaviour("Periodic", {"n": 2})
    # py_trees' Periodic: n ticks of RUNNING at first, then n + 1 ticks of each status.
    assert harness.tick(12).statuses == (
        ["running"] * 2 + ["success"] * 3 + ["failure"] * 3 + ["running"] * 3 + ["success"]
    )


@pytest.mark.parametrize(
    ("body", "problem"),
    [
        ('{TickCounter: {duration: "{n}"}}', "TickCounter parameter 'duration' takes a literal value"),
        ("{TickCounter: {duration: -1}}", "TickCounter parameter 'duration' must be >= 0"),
        (
            "{TickCounter: {completion_status: done}}",
            "TickCounter parameter 'completion_status' must be one of",
        ),
        ("{SuccessEveryN: {n: 0}}", "SuccessEveryN parameter 'n' must be >= 1"),
        ("{Periodic: {n: two}}", "Periodic parameter 'n' must be an integer"),
        ("{Success: {when: now}}", "has no parameter 'when'"),
    ],
)
def test_bad_parameters_of_py_trees_leaves_are_refused_at_load(body: str, problem: str) -> None:
    with pytest.raises(SpecError) as info:
        loads_spec(leaf_spec(body))
    assert problem in str(info.value)


# -- Wait --------------------------------------------------------------------------------------


def test_wait_runs_until_enough_simulated_time_has_passed() -> None:
    harness = Harness.behaviour("Wait", {"seconds": 1.0}, world=FakeWorld(tick_period_s=0.5))
    result = harness.run(max_ticks=10)
    assert result.statuses == ["running", "running", "success"]
    assert result.feedback[:2] == ["1.0 s to go", "0.5 s to go"]


def test_wait_takes_its_time_from_the_blackboard() -> None:
    harness = Harness.behaviour(
        "Wait", {"seconds": "{pause}"}, world=FakeWorld(tick_period_s=0.5), blackboard={"pause": 0.5}
    )
    assert harness.run(max_ticks=10).statuses == ["running", "success"]


def test_wait_of_zero_seconds_succeeds_at_once() -> None:
    harness = Harness.behaviour("Wait", {"seconds": 0})
    assert harness.run(max_ticks=10).statuses == ["success"]


def test_wait_counts_from_when_it_starts() -> None:
    text = leaf_spec(
        "{sequence: {name: Seq, memory: true, children: [{TickCounter: {duration: 3}}, {Wait: {seconds: 1.0}}]}}"
    )
    harness = Harness.from_yaml(text, world=FakeWorld(tick_period_s=0.5))
    # Three ticks of counting; the wait starts in the fourth (at 1.5 s) and ends in the sixth (2.5 s).
    assert harness.run(max_ticks=20).statuses == ["running"] * 5 + ["success"]


def test_wait_without_a_world_fails_with_a_message_saying_so() -> None:
    root = loads_spec(leaf_spec("{Wait: {name: Pause, seconds: 1.0}}")).build()
    episode = Episode(root, world=None)
    recorder = Recorder()
    episode.events.listen(recorder)
    result = episode.run(max_ticks=10)

    message = "Pause (Wait) needs a world with Clock, and this tree was set up without one"
    assert result.outcome is Outcome.EXHAUSTED
    assert result.ticks == 1
    assert root.feedback_message == message
    assert [(e["node"], e["message"]) for e in recorder.of_kind("error")] == [("Pause", message)]


def test_wait_refuses_negative_seconds_at_load() -> None:
    with pytest.raises(SpecError, match="'seconds' must be >= 0"):
        loads_spec(leaf_spec("{Wait: {seconds: -1}}"))


# -- SetBlackboard -----------------------------------------------------------------------------


def test_set_blackboard_writes_a_literal_and_logs_it() -> None:
    harness = Harness.behaviour("SetBlackboard", {"key": "{rooms}", "value": ["kitchen", "hall"]})
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == [("/rooms", ["kitchen", "hall"])]
    assert [(e["node"], e["key"], e["value"]) for e in result.of_kind("write")] == [
        ("SetBlackboard", "/rooms", ["kitchen", "hall"])
    ]
    assert harness.get("rooms") == ["kitchen", "hall"]


def test_set_blackboard_copies_another_entry() -> None:
    harness = Harness.behaviour(
        "SetBlackboard", {"key": "{copy}", "value": "{robot.place}"}, blackboard={"robot": {"place": "den"}}
    )
    result = harness.run(max_ticks=5)
    assert result.writes == [("/copy", "den")]


def test_append_blackboard_starts_a_list_then_appends_to_a_new_copy() -> None:
    harness = Harness.behaviour("AppendBlackboard", {"key": "{searched}", "value": "kitchen_1"})
    assert harness.run(max_ticks=5).final == "success"
    first = harness.get("searched")
    assert first == ["kitchen_1"]
    harness = Harness.behaviour(
        "AppendBlackboard", {"key": "{searched}", "value": "hall_1"}, blackboard={"searched": first}
    )
    assert harness.run(max_ticks=5).final == "success"
    # A new list: a ranked expansion holding the old one sees the change.
    assert harness.get("searched") == ["kitchen_1", "hall_1"] and first == ["kitchen_1"]


def test_append_blackboard_to_something_not_a_list_fails_saying_what_is_there() -> None:
    harness = Harness.behaviour("AppendBlackboard", {"key": "{n}", "value": 2}, blackboard={"n": 1})
    result = harness.run(max_ticks=5)
    assert result.final == "failure" and result.feedback[-1] == "/n holds 1, not a list to append to"


def test_set_blackboard_overwrites() -> None:
    harness = Harness.behaviour("SetBlackboard", {"key": "{n}", "value": 2}, blackboard={"n": 1})
    harness.run(max_ticks=5)
    assert harness.get("n") == 2


def test_set_blackboard_from_a_missing_entry_fails_with_a_message() -> None:
    harness = Harness.behaviour("SetBlackboard", {"key": "{copy}", "value": "{nothing}"})
    result = harness.run(max_ticks=5)
    assert result.statuses == ["failure"]
    assert "{/nothing}" in result.feedback[0]
    assert "not on the blackboard" in result.feedback[0]
    assert result.writes == []
    assert len(result.of_kind("error")) == 1


@pytest.mark.parametrize(
    ("body", "problem"),
    [
        ("{SetBlackboard: {value: 1}}", "SetBlackboard needs the blackboard key 'key'"),
        ("{SetBlackboard: {key: flag, value: 1}}", "SetBlackboard key 'key' must be a blackboard reference"),
        ("{SetBlackboard: {key: '{flag}'}}", "SetBlackboard needs the parameter 'value'"),
    ],
)
def test_set_blackboard_needs_a_key_reference_and_a_value(body: str, problem: str) -> None:
    with pytest.raises(SpecError) as info:
        loads_spec(leaf_spec(body))
    assert problem in str(info.value)


# -- CheckBlackboard ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("op", "stored", "value", "status"),
    [
        ("eq", "open", "open", "success"),
        ("eq", "open", "shut", "failure"),
        ("ne", "open", "shut", "success"),
        ("ne", "open", "open", "failure"),
        ("lt", 2, 3, "success"),
        ("lt", 3, 3, "failure"),
        ("le", 3, 3, "success"),
        ("le", 4, 3, "failure"),
        ("gt", 4, 3, "success"),
        ("gt", 3, 3, "failure"),
        ("ge", 3, 3, "success"),
        ("ge", 2, 3, "failure"),
        ("in", "kitchen", ["hall", "kitchen"], "success"),
        ("in", "attic", ["hall", "kitchen"], "failure"),
        ("contains", ["hall", "kitchen"], "hall", "success"),
        ("contains", ["hall", "kitchen"], "attic", "failure"),
        ("eq", [1, 2], [1, 2], "success"),
        ("eq", {"a": 1}, {"a": 1}, "success"),
    ],
)
def test_check_blackboard_ops(op: str, stored: Any, value: Any, status: str) -> None:
    harness = Harness.behaviour(
        "CheckBlackboard", {"key": "{x}", "op": op, "value": value}, blackboard={"x": stored}
    )
    result = harness.run(max_ticks=5)
    assert result.statuses == [status]
    assert result.feedback == [f"/x = {stored!r}"]
    assert result.writes == []


def test_check_blackboard_compares_with_equality_by_default() -> None:
    harness = Harness.behaviour("CheckBlackboard", {"key": "{x}", "value": 3}, blackboard={"x": 3})
    assert harness.run(max_ticks=5).statuses == ["success"]


def test_check_blackboard_compares_with_another_entry() -> None:
    harness = Harness.behaviour(
        "CheckBlackboard",
        {"key": "{robot_place}", "value": "{goal.place}"},
        blackboard={"robot_place": "den", "goal": {"place": "den"}},
    )
    assert harness.run(max_ticks=5).statuses == ["success"]


@pytest.mark.parametrize(
    ("blackboard", "status"), [({"found": {"item": "orange"}}, "success"), ({}, "failure")]
)
def test_check_blackboard_exists(blackboard: dict[str, Any], status: str) -> None:
    harness = Harness.behaviour("CheckBlackboard", {"key": "{found}", "op": "exists"}, blackboard=blackboard)
    assert harness.run(max_ticks=5).statuses == [status]


def test_check_blackboard_follows_the_value_as_it_changes() -> None:
    text = leaf_spec(
        "{sequence: {name: Seq, memory: true, children: ["
        "{CheckBlackboard: {key: '{door}', value: shut}}, "
        "{SetBlackboard: {key: '{door}', value: open}}, "
        "{CheckBlackboard: {name: Open, key: '{door}', value: open}}]}}"
    )
    harness = Harness.from_yaml(text, blackboard={"door": "shut"})
    assert harness.run(max_ticks=5).statuses == ["success"]


def test_check_blackboard_of_a_missing_key_compares_none() -> None:
    harness = Harness.behaviour("CheckBlackboard", {"key": "{x}", "value": 3})
    result = harness.run(max_ticks=5)
    assert result.statuses == ["failure"]
    assert result.feedback == ["/x = None (not set: no node wrote it and no blackboard section sets it)"]
    harness = Harness.behaviour("CheckBlackboard", {"key": "{x}", "op": "exists"}, blackboard={"x": None})
    assert harness.run(max_ticks=5).feedback == ["/x = None"]  # set, to None


@pytest.mark.parametrize(
    ("op", "stored", "value", "detail"),
    [
        ("lt", "kitchen", 3, "'<' not supported"),
        ("ge", None, 3, "'>=' not supported"),
        ("in", 3, 5, "argument of type 'int' is not"),
        ("contains", 7, "a", "argument of type 'int' is not"),
    ],
)
def test_check_blackboard_type_errors_fail_with_a_message(
    op: str, stored: Any, value: Any, detail: str
) -> None:
    blackboard = {"x": stored} if stored is not None else {}
    harness = Harness.behaviour(
        "CheckBlackboard", {"key": "{x}", "op": op, "value": value}, blackboard=blackboard
    )
    result = harness.run(max_ticks=5)
    assert result.statuses == ["failure"]
    assert result.feedback[0].startswith(f"cannot compare {stored!r} {op} {value!r}: ")
    assert detail in result.feedback[0]


def test_check_blackboard_refuses_an_unknown_op_at_load_listing_the_ops() -> None:
    with pytest.raises(SpecError) as info:
        loads_spec(leaf_spec("{CheckBlackboard: {key: '{x}', op: is, value: 1}}"))
    text = str(info.value)
    assert "'op'" in text
    for op in ("eq", "ne", "lt", "le", "gt", "ge", "in", "contains", "exists"):
        assert op in text


# -- Log ---------------------------------------------------------------------------------------


def test_log_writes_a_message_event_and_succeeds() -> None:
    harness = Harness.behaviour("Log", {"name": "Hello", "message": "searching the rooms"})
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.feedback == ["searching the rooms"]
    assert [(e["tick"], e["node"], e["message"]) for e in result.of_kind("message")] == [
        (1, "Hello", "searching the rooms")
    ]


def test_log_a_message_from_the_blackboard() -> None:
    harness = Harness.behaviour("Log", {"message": "{target}"}, blackboard={"target": "orange"})
    result = harness.run(max_ticks=5)
    assert [e["message"] for e in result.of_kind("message")] == ["orange"]


def test_log_of_an_entry_that_is_not_text_fails_with_a_message() -> None:
    harness = Harness.behaviour("Log", {"message": "{count}"}, blackboard={"count": 3})
    result = harness.run(max_ticks=5)
    assert result.statuses == ["failure"]
    assert "parameter 'message' ({/count}) must be a string, got 3" in result.feedback[0]
    assert result.of_kind("message") == []


def test_log_logs_again_each_time_it_is_ticked() -> None:
    text = leaf_spec("{repeat: {times: 3, child: {Log: {message: again}}}}")
    harness = Harness.from_yaml(text)
    result = harness.run(max_ticks=10)
    assert result.final == "success"
    assert [e["tick"] for e in result.of_kind("message")] == [1, 2, 3]
