"""Built-in leaves: py_trees' basic behaviours and a few blackboard and timing utilities.

py_trees' own leaves are registered through small factories so that a spec
builds exactly the py_trees class; they take literal parameters only.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from typing import Any

import py_trees

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.registry import BehaviourType
from godhs_bt.capabilities import Clock
from godhs_bt.events import Message
from godhs_bt.params import Key, Param, bind

_STATUS_NAMES = ("success", "failure", "running")


def _status(name: str) -> py_trees.common.Status:
    return py_trees.common.Status[name.upper()]


def _native(
    type_id: str,
    klass: type[py_trees.behaviour.Behaviour],
    doc: str,
    params: tuple[Param, ...] = (),
    convert: Callable[[dict[str, Any]], dict[str, Any]] = dict,
) -> BehaviourType:
    def factory(name: str, **values: Any) -> py_trees.behaviour.Behaviour:
        bound = bind(type_id, params, (), values)
        return klass(name=name, **convert(bound.literals))

    return BehaviourType(type_id, factory, params, (), doc, origin=klass.__module__)


Success = _native("Success", py_trees.behaviours.Success, "Always SUCCESS.")
Failure = _native("Failure", py_trees.behaviours.Failure, "Always FAILURE.")
Running = _native("Running", py_trees.behaviours.Running, "Always RUNNING.")
TickCounter = _native(
    "TickCounter",
    py_trees.behaviours.TickCounter,
    "RUNNING for `duration` ticks, then the completion status.",
    (
        Param("duration", int, "ticks spent RUNNING", default=5, minimum=0, ref_ok=False),
        Param(
            "completion_status",
            str,
            "status after the count",
            default="success",
            choices=_STATUS_NAMES,
            ref_ok=False,
        ),
    ),
    lambda v: {"duration": v["duration"], "completion_status": _status(v["completion_status"])},
)
SuccessEveryN = _native(
    "SuccessEveryN",
    py_trees.behaviours.SuccessEveryN,
    "SUCCESS every n-th tick, FAILURE otherwise.",
    (Param("n", int, "period in ticks", default=2, minimum=1, ref_ok=False),),
)
Periodic = _native(
    "Periodic",
    py_trees.behaviours.Periodic,
    "Cycles RUNNING, SUCCESS, FAILURE: n ticks of RUNNING at first, then n + 1 ticks of each.",
    (Param("n", int, "ticks per status", default=2, minimum=1, ref_ok=False),),
)


class SetBlackboard(Behaviour):
    """Write a value to a blackboard key, then SUCCESS."""

    type_id = "SetBlackboard"
    params = (Param("value", None, "the value to write (literal or {key})"),)
    keys = (Key("key", "write", "the entry to write", log=True),)

    def update(self) -> Status:
        self.write("key", self.p.value)
        return Status.SUCCESS


class AppendBlackboard(Behaviour):
    """Append a value to the list at a blackboard key (a new list when unset), then SUCCESS.

    The list is replaced, not changed in place, so that a reader holding the old one (a ranked
    expansion comparing rankings) sees the change. FAILURE when the key holds something else.
    """

    type_id = "AppendBlackboard"
    params = (Param("value", None, "the value to append (literal or {key})"),)
    keys = (Key("key", "readwrite", "the list to append to", log=True),)

    def update(self) -> Status:
        current = self.read("key", [])
        if not isinstance(current, (list, tuple)):
            self.feedback_message = f"{self.key_name('key')} holds {current!r}, not a list to append to"
            return Status.FAILURE
        self.write("key", [*current, self.p.value])
        self.feedback_message = f"{self.key_name('key')}: {len(current) + 1} entries"
        return Status.SUCCESS


_OPS: dict[str, Callable[[Any, Any], bool]] = {
    "eq": operator.eq,
    "ne": operator.ne,
    "lt": operator.lt,
    "le": operator.le,
    "gt": operator.gt,
    "ge": operator.ge,
    "in": lambda a, b: a in b,
    "contains": lambda a, b: b in a,
}


class CheckBlackboard(Behaviour):
    """SUCCESS if the key's value compares true with `value` (or exists, for op exists), else FAILURE."""

    type_id = "CheckBlackboard"
    params = (
        Param("op", str, "the comparison, key OP value", default="eq", choices=(*_OPS, "exists")),
        Param("value", None, "the value compared with (literal or {key})", default=None),
    )
    keys = (Key("key", "read", "the entry to check"),)

    def update(self) -> Status:
        unset = object()
        value = self.read("key", default=unset)
        # An entry nothing wrote and no blackboard section set compares as None, and says so: a
        # spec that forgot an initial entry fails here, not silently.
        note = " (not set: no node wrote it and no blackboard section sets it)" if value is unset else ""
        value = None if value is unset else value
        if self.p.op == "exists":
            ok = value is not None
        else:
            try:
                ok = bool(_OPS[self.p.op](value, self.p.value))
            except TypeError as exc:
                self.feedback_message = f"cannot compare {value!r} {self.p.op} {self.p.value!r}: {exc}"
                return Status.FAILURE
        self.feedback_message = f"{self.key_name('key')} = {value!r}{note}"
        return Status.SUCCESS if ok else Status.FAILURE


class Wait(Behaviour):
    """RUNNING until `seconds` of world (simulated) time have passed, then SUCCESS."""

    type_id = "Wait"
    params = (Param("seconds", float, "simulated time to wait [s]", minimum=0.0),)
    requires = (Clock,)

    def initialise(self) -> None:
        self._start_s = self.capability(Clock).sim_time_s

    def update(self) -> Status:
        elapsed = self.capability(Clock).sim_time_s - self._start_s
        if elapsed >= self.p.seconds:
            return Status.SUCCESS
        self.feedback_message = f"{self.p.seconds - elapsed:.1f} s to go"
        return Status.RUNNING


class Log(Behaviour):
    """Write a message to the episode log, then SUCCESS."""

    type_id = "Log"
    params = (Param("message", str, "the text to log (literal or {key})"),)

    def update(self) -> Status:
        self.events.emit(Message(node=self.name, message=self.p.message))
        self.feedback_message = self.p.message
        return Status.SUCCESS


TYPES = {
    name: f"{__name__}:{name}"
    for name in (
        "Success",
        "Failure",
        "Running",
        "TickCounter",
        "SuccessEveryN",
        "Periodic",
        "SetBlackboard",
        "AppendBlackboard",
        "CheckBlackboard",
        "Wait",
        "Log",
    )
}
