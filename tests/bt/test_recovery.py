"""The recovery node: an action retried after each recovery, in turn, bounded in tries and time."""

from __future__ import annotations

import pytest

from godhs_bt.bt.recovery import RecoveryNode
from godhs_bt.bt.spec import loads_spec
from godhs_bt.errors import SpecError
from godhs_bt.events import Recovery
from godhs_bt.testing import FakeWorld, Harness


def _spec(body: str, blackboard: str = "") -> str:
    return f"blackboard: {{{blackboard}}}\ntrees:\n  main:\n    root:\n      recovery: {body}\n"


def _messages(result) -> list[str]:
    return [e["message"] for e in result.of_kind(Recovery)]


def test_a_failed_action_recovers_with_the_first_recovery_that_applies_and_is_tried_again() -> None:
    body = (
        "{name: Guarded, retries: 2, child: {CheckBlackboard: {name: Ready, key: '{/ok}', value: true}},"
        " recoveries: [{Failure: {name: NotThis}}, {SetBlackboard: {name: MakeReady, key: '{/ok}', value: true}}]}"
    )
    harness = Harness.from_yaml(_spec(body, "ok: false"))
    result = harness.run()
    assert isinstance(harness.root, RecoveryNode)
    assert result.final == "success"
    messages = _messages(result)
    assert messages[0].startswith("Ready failed (") and messages[0].endswith(
        "recovering with NotThis (1 of 2)"
    )
    assert "recovering with MakeReady instead" in messages[1]
    assert messages[2].startswith("MakeReady: ") and messages[2].endswith("trying Ready again")
    assert len(messages) == 3


def test_the_tries_are_bounded_and_the_failure_says_why() -> None:
    body = (
        "{name: Guarded, retries: 2, child: {Failure: {name: Never}}, recoveries: [{Success: {name: Helps}}]}"
    )
    harness = Harness.from_yaml(_spec(body))
    result = harness.run()
    assert result.final == "failure"
    messages = _messages(result)
    assert sum("recovering with Helps" in m for m in messages) == 2
    assert messages[-1].startswith("giving up: Never failed (") and messages[-1].endswith(
        "2 recoveries tried"
    )
    assert "2 recoveries tried" in harness.root.feedback_message


def test_when_no_recovery_applies_the_node_fails_with_what_each_said() -> None:
    body = (
        "{name: Guarded, retries: 5, child: {Failure: {name: Never}},"
        " recoveries: [{Failure: {name: A}}, {Failure: {name: B}}]}"
    )
    harness = Harness.from_yaml(_spec(body))
    result = harness.run()
    assert result.final == "failure"
    feedback = harness.root.feedback_message
    assert "no recovery applied (A: " in feedback and "; B: " in feedback
    # One try: both recoveries failed in a row, the action was not ticked again.
    assert sum("recovering with" in m for m in _messages(result)) == 2


def test_the_recoveries_take_turns_over_the_node_s_runs() -> None:
    # The action fails twice (Periodic-free: a counter on the blackboard), each recovery helps.
    body = (
        "{name: Guarded, retries: 3, child: {CheckBlackboard: {name: Ready, key: '{/n}', value: 2}},"
        " recoveries: [{SetBlackboard: {name: First, key: '{/n}', value: 1}},"
        " {SetBlackboard: {name: Second, key: '{/n}', value: 2}}]}"
    )
    harness = Harness.from_yaml(_spec(body, "n: 0"))
    result = harness.run()
    assert result.final == "success"
    tried = [
        m.split("recovering with ")[1].split(" ")[0] for m in _messages(result) if "recovering with" in m
    ]
    assert tried == ["First", "Second"]


def test_the_time_bound_counts_simulated_seconds() -> None:
    # Each recovery takes 3 ticks of 0.1 s: at 0.5 s the node stops recovering.
    body = (
        "{name: Guarded, retries: 100, seconds: 0.5, child: {Failure: {name: Never}},"
        " recoveries: [{TickCounter: {name: Slow, duration: 3}}]}"
    )
    harness = Harness.from_yaml(_spec(body), world=FakeWorld(tick_period_s=0.1))
    result = harness.run(max_ticks=200)
    assert result.final == "failure"
    assert "out of time (0.5 s)" in harness.root.feedback_message
    assert 1 <= sum("recovering with Slow" in m for m in _messages(result)) <= 2


def test_an_action_that_succeeds_needs_no_recovery() -> None:
    body = "{retries: 1, child: {Success: {name: Fine}}, recoveries: [{Failure: {name: Unused}}]}"
    result = Harness.from_yaml(_spec(body)).run()
    assert result.final == "success" and not _messages(result)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("{child: Success, recoveries: [Success]}", "needs 'retries'"),
        ("{retries: -1, child: Success, recoveries: [Success]}", "'retries' must be a whole number >= 0"),
        ("{retries: 1, child: Success}", "needs 'recoveries'"),
        ("{retries: 1, child: Success, recoveries: []}", "'recoveries' must be a non-empty list"),
        ("{retries: 1, seconds: 0, child: Success, recoveries: [Success]}", "'seconds' must be more than 0"),
        ("{retries: 1, clock: moon, child: Success, recoveries: [Success]}", "clock 'moon' is not valid"),
        ("{retries: 1, tries: 2, child: Success, recoveries: [Success]}", "tries"),
    ],
)
def test_a_bad_recovery_node_is_named_with_what_is_valid(body: str, message: str) -> None:
    with pytest.raises(SpecError, match=message.replace("(", r"\(").replace("[", r"\[")):
        loads_spec(_spec(body)).build()


def test_a_condition_that_fails_leaves_the_failure_unrecovered() -> None:
    body = (
        "{name: Guarded, retries: 3, condition: {CheckBlackboard: {key: '{/stuck}', value: true}},"
        " child: {Failure: {name: Never}}, recoveries: [{Success: {name: Helps}}]}"
    )
    harness = Harness.from_yaml(_spec(body, "stuck: false"))
    result = harness.run()
    assert result.final == "failure" and not _messages(result)
    harness = Harness.from_yaml(_spec(body, "stuck: true"))
    result = harness.run()
    assert result.final == "failure" and sum("recovering with Helps" in m for m in _messages(result)) == 3
