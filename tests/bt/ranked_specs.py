"""The specs and probes the ranked expansion's tests share.

Every tree of those tests is built from a YAML spec through the harness. Most templates log the
element when its child starts (a ``Log`` leaf, so the ``message`` events give the order in which
the children started) and then keep the child RUNNING for a few ticks with a ``TickCounter``,
so that the ranking can be changed on the blackboard between ticks while a child runs.
"""

from __future__ import annotations

import py_trees

from godhs_bt.bt.ranked_expansion import RankedExpansion
from godhs_bt.testing import Harness, HarnessResult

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
