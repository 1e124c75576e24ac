"""The node kinds of a tree spec other than leaves: one table of name, settings and factory.

Every composite and decorator of a spec is one :class:`NodeKind`. The builder
checks a node's settings against the kind's list before calling its factory, so
an unknown setting fails with the valid ones; the factory reads the settings
through a :class:`~godhs_bt.bt.spec.builder.NodeContext`, which knows the file,
line and node path for every message. ``subtree`` and ``ranked`` are kinds too,
built by the builder itself since they instantiate other trees.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import py_trees

from godhs_bt.bt.decorators import Guard, SimTimeout
from godhs_bt.bt.recovery import RecoveryNode
from godhs_bt.params import Ref

if TYPE_CHECKING:
    from godhs_bt.bt.spec.builder import NodeContext

Node = py_trees.behaviour.Behaviour

# A timeout counts wall-clock seconds (py_trees' own, right on a robot) or the world's simulated ones.
CLOCKS = ("wall", "sim")
PARALLEL_POLICIES = ("success_on_all", "success_on_one", "success_on_selected")
ONE_SHOT_POLICIES = {
    "on_completion": py_trees.common.OneShotPolicy.ON_COMPLETION,
    "on_successful_completion": py_trees.common.OneShotPolicy.ON_SUCCESSFUL_COMPLETION,
}
STATUSES = {
    "success": py_trees.common.Status.SUCCESS,
    "failure": py_trees.common.Status.FAILURE,
    "running": py_trees.common.Status.RUNNING,
}
STATUS_CONVERSIONS: dict[str, type[py_trees.decorators.Decorator]] = {
    "running_is_failure": py_trees.decorators.RunningIsFailure,
    "running_is_success": py_trees.decorators.RunningIsSuccess,
    "failure_is_success": py_trees.decorators.FailureIsSuccess,
    "failure_is_running": py_trees.decorators.FailureIsRunning,
    "success_is_failure": py_trees.decorators.SuccessIsFailure,
    "success_is_running": py_trees.decorators.SuccessIsRunning,
    "passthrough": py_trees.decorators.PassThrough,
}


@dataclass(frozen=True)
class NodeKind:
    """One kind of node a spec may write.

    Attributes:
        name: the key that starts the node (``sequence``).
        settings: the settings it takes besides ``name``.
        build: makes the py_trees node from the node's settings.
        group: "composite", "decorator" or "reference", for documentation.
    """

    name: str
    settings: tuple[str, ...]
    build: Callable[[NodeContext], Node]
    group: str


def _sequence(node: NodeContext) -> Node:
    children = node.children()
    return py_trees.composites.Sequence(name=node.name, memory=node.flag("memory"), children=children)


def _selector(node: NodeContext) -> Node:
    children = node.children()
    return py_trees.composites.Selector(name=node.name, memory=node.flag("memory"), children=children)


def _parallel(node: NodeContext) -> Node:
    children = node.children()
    policy_name = node.choice("policy", PARALLEL_POLICIES)
    synchronise = node.flag("synchronise", default=False)
    policy: py_trees.common.ParallelPolicy.Base
    if policy_name == "success_on_one":
        if "synchronise" in node.body:
            raise node.error(f"{node.what}: success_on_one does not synchronise", "synchronise")
        policy = py_trees.common.ParallelPolicy.SuccessOnOne()
    elif policy_name == "success_on_all":
        policy = py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=synchronise)
    else:
        selected = node.require("selected", "the names of the children that must succeed")
        names = [child.name for child in children]
        if not isinstance(selected, list) or not selected:
            raise node.error(f"{node.what}: 'selected' must be a list of child names", "selected")
        picked = []
        for item in selected:
            if item not in names:
                raise node.error(
                    f"{node.what}: selected child {item!r} is not among its children", "selected", names
                )
            picked.append(children[names.index(item)])
        policy = py_trees.common.ParallelPolicy.SuccessOnSelected(children=picked, synchronise=synchronise)
    if "selected" in node.body and policy_name != "success_on_selected":
        raise node.error(f"{node.what}: 'selected' goes with policy success_on_selected", "selected")
    return py_trees.composites.Parallel(name=node.name, policy=policy, children=children)


# Decorators check their own settings before their child, so that errors point at them first.


def _retry(node: NodeContext) -> Node:
    attempts = node.number("attempts", integer=True, minimum=1)
    return py_trees.decorators.Retry(name=node.name, child=node.child(), num_failures=attempts)


def _timeout(node: NodeContext) -> Node:
    seconds = node.number("seconds", integer=False, minimum=0)
    if seconds <= 0:
        raise node.error(f"{node.what}: 'seconds' must be more than 0", "seconds")
    clock = node.choice("clock", CLOCKS) if "clock" in node.body else "wall"
    timeout_class = SimTimeout if clock == "sim" else py_trees.decorators.Timeout
    return timeout_class(name=node.name, child=node.child(), duration=float(seconds))


def _repeat(node: NodeContext) -> Node:
    count = -1 if node.body.get("times") == "forever" else node.number("times", integer=True, minimum=1)
    return py_trees.decorators.Repeat(name=node.name, child=node.child(), num_success=count)


def _one_shot(node: NodeContext) -> Node:
    policy = node.choice("policy", tuple(ONE_SHOT_POLICIES))
    return py_trees.decorators.OneShot(name=node.name, child=node.child(), policy=ONE_SHOT_POLICIES[policy])


def _condition(node: NodeContext) -> Node:
    status = node.choice("status", tuple(STATUSES))
    return py_trees.decorators.Condition(name=node.name, child=node.child(), status=STATUSES[status])


def _status_to_blackboard(node: NodeContext) -> Node:
    ref = node.value(node.require("key", "a blackboard reference such as '{status}'"))
    if not isinstance(ref, Ref) or ref.path:
        raise node.error(f"{node.what}: 'key' must be a blackboard reference such as '{{status}}'")
    return py_trees.decorators.StatusToBlackboard(name=node.name, child=node.child(), variable_name=ref.key)


def _eternal_guard(node: NodeContext) -> Node:
    condition = node.child("condition")
    return Guard(name=node.name, child=node.child(), condition=condition)


def _inverter(node: NodeContext) -> Node:
    return py_trees.decorators.Inverter(name=node.name, child=node.child())


def _conversion(decorator: type[py_trees.decorators.Decorator]) -> Callable[[NodeContext], Node]:
    def build(node: NodeContext) -> Node:
        return decorator(name=node.name, child=node.child())

    return build


def _recovery(node: NodeContext) -> Node:
    retries = node.number("retries", integer=True, minimum=0)
    seconds = None
    if "seconds" in node.body:
        seconds = float(node.number("seconds", integer=False, minimum=0))
        if seconds <= 0:
            raise node.error(f"{node.what}: 'seconds' must be more than 0", "seconds")
    clock = node.choice("clock", CLOCKS) if "clock" in node.body else "sim"
    condition = node.child("condition") if "condition" in node.body else None
    action = node.child()
    recoveries = node.children("recoveries")
    return RecoveryNode(
        node.name, action, recoveries, retries=retries, seconds=seconds, clock=clock, condition=condition
    )


def _subtree(node: NodeContext) -> Node:
    return node.builder.subtree(node)


def _ranked(node: NodeContext) -> Node:
    return node.builder.ranked(node)


KINDS: dict[str, NodeKind] = {
    kind.name: kind
    for kind in (
        NodeKind("sequence", ("memory", "children"), _sequence, "composite"),
        NodeKind("selector", ("memory", "children"), _selector, "composite"),
        NodeKind("parallel", ("policy", "synchronise", "selected", "children"), _parallel, "composite"),
        NodeKind(
            "recovery",
            ("retries", "seconds", "clock", "condition", "child", "recoveries"),
            _recovery,
            "composite",
        ),
        NodeKind("retry", ("attempts", "child"), _retry, "decorator"),
        NodeKind("timeout", ("seconds", "clock", "child"), _timeout, "decorator"),
        NodeKind("repeat", ("times", "child"), _repeat, "decorator"),
        NodeKind("inverter", ("child",), _inverter, "decorator"),
        NodeKind("one_shot", ("policy", "child"), _one_shot, "decorator"),
        NodeKind("eternal_guard", ("condition", "child"), _eternal_guard, "decorator"),
        NodeKind("condition", ("status", "child"), _condition, "decorator"),
        NodeKind("status_to_blackboard", ("key", "child"), _status_to_blackboard, "decorator"),
        *(
            NodeKind(name, ("child",), _conversion(cls), "decorator")
            for name, cls in STATUS_CONVERSIONS.items()
        ),
        NodeKind("subtree", ("ref", "params"), _subtree, "reference"),
        NodeKind("ranked", ("over", "as", "preempt", "reason", "child"), _ranked, "reference"),
    )
}

NODE_KINDS = tuple(KINDS)
