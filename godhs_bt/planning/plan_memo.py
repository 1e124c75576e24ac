"""The plans of DetermineEEPoses and DetermineCHPoses, remembered by what they were planned from.

Both stages are pure functions of their inputs (:mod:`godhs_bt.planning.memo`), and a search
benchmark asks for the same plans again and again: a coverage or nearest-carrier search of one
explored home for another target inspects the same features from the same place on the same
map until it finds its target. A plan remembered is handed out again instead of being made
again (ray casting and IK, some hundreds of milliseconds a feature), identical to the one that
would be made.

The two stages are remembered as a pair, under the digest of the EE stage's inputs (the cloud,
the feature map, the floor map, the cells a route from the robot can end in, the camera and the
occlusion setting). The EE plan is kept without its cover pool (the candidates left, their ray
casts, the occluder: megabytes a feature), which only the CH stage reads, to replace poses IK
refuses; so an EE plan is handed out only from a pair whose CH stage is remembered too, and the
CH stage hands out its plan when its own inputs are those of the pair. Where they are not (a
tree that moves the robot between the two), the EE plan is made again, with its pool, before the
CH stage plans. Failures (a feature no pose sees, IK failing everywhere) are remembered too, as
their reasons.

A plan handed out carries what its first making measured (the IK times of
:attr:`~godhs_bt.planning.chassis.CHPlan.ik_ms`). The memo keeps the last :data:`PLANS` pairs;
a session's :class:`~godhs_bt.caches.Caches` holds one, which the episode runner hands to every
search of one explored home.
"""

from __future__ import annotations

import copy
import dataclasses
import logging
import threading
import weakref
from collections.abc import Callable
from typing import Any

from godhs_bt.errors import GodhsError
from godhs_bt.planning.memo import Memo

logger = logging.getLogger(__name__)

# How many features' plan pairs a process keeps: a home's features, several times (some 150
# features with their opened insides in the largest bundled home), each some tens of kilobytes.
PLANS = 600


@dataclasses.dataclass(frozen=True)
class _Failure:
    """Why a stage failed: the error's class, arguments and attributes, not the error itself,
    whose traceback's frames hold the stage's inputs (clouds, maps) for as long as the memo keeps it."""

    kind: type[GodhsError]
    args: tuple[Any, ...]
    state: dict[str, Any]

    @classmethod
    def of(cls, error: GodhsError) -> _Failure:
        return cls(type(error), error.args, dict(vars(error)))

    def error(self) -> GodhsError:
        """The error again, of its class and with its message and attributes, so that its cause
        (out of reach, no chassis pose) reaches the failure tables when the plan is remembered as
        when it was made. Not through the class's constructor, whose arguments are its own (a
        missing module's name, a spec's location), not the message it made of them."""
        again = self.kind.__new__(self.kind, *self.args)
        again.__dict__.update(self.state)
        return again


@dataclasses.dataclass(frozen=True)
class _Pair:
    """One feature's plans: the EE plan without its pool (or why it failed) and, planned from it,
    the CH stage's inputs' digest and its result (or why it failed)."""

    ee: Any = None
    ee_failure: _Failure | None = None
    ch_inputs: str | None = None
    ch: Any = None
    ch_failure: _Failure | None = None


@dataclasses.dataclass(frozen=True)
class _Handed:
    """What an EE plan handed to the blackboard was planned from: the pair's key, whether it came
    from the memo (without its pool), and how to make it again with its pool."""

    key: str
    remembered: bool
    remake: Callable[[], Any]


class PlanMemo:
    """The pairs of plans by key, and what each EE plan handed out came from (module docstring)."""

    def __init__(self, capacity: int = PLANS) -> None:
        self.pairs: Memo[_Pair] = Memo(capacity)
        self._handed: dict[int, tuple[weakref.ref[Any], _Handed]] = {}
        self._lock = threading.Lock()
        # What the digest could not read, logged once each.
        self._unreadable: set[str] = set()

    def key(self, *values: Any) -> str | None:
        """The digest of a stage's inputs (:func:`~godhs_bt.planning.memo.digest`), the key its
        result is remembered under; None, and nothing remembered, for inputs it cannot read."""
        from godhs_bt.planning.memo import DigestError, digest

        try:
            return digest(*values)
        except DigestError as exc:
            if str(exc) not in self._unreadable:
                self._unreadable.add(str(exc))
                logger.info("plans are not remembered for inputs the digest cannot read: %s", exc)
            return None

    def ee_plan(self, key: str | None, make: Callable[[], Any]) -> Any:
        """The EE plan of ``key``: remembered (a copy, without its pool) when its pair is, else
        ``make()``. ``key`` None (inputs the digest cannot read) makes it, remembering nothing.

        Raises:
            GodhsError: the plan failed, now or when it was made.
        """
        if key is None:
            return make()
        pair = self.pairs.get(key)
        if pair is not None and pair.ee_failure is not None:
            raise pair.ee_failure.error()
        if pair is not None:
            plan = pair.ee.copy()
            self._hand(plan, _Handed(key, True, make))
            return plan
        try:
            plan = make()
        except GodhsError as exc:
            self.pairs.put(key, _Pair(ee_failure=_Failure.of(exc)))
            raise
        self._hand(plan, _Handed(key, False, make))
        return plan

    def ch_plan(self, ee: Any, inputs: str | None, plan: Callable[[Any], Any]) -> Any:
        """The CH stage's result, ``plan(ee)``, for the EE plan ``ee`` on inputs of digest
        ``inputs``: remembered when ``ee`` came from a pair whose CH stage had these inputs.

        Raises:
            GodhsError: the plan failed, now or when it was made.
        """
        handed = self._handed_for(ee)
        if handed is None or inputs is None:
            return plan(ee)
        pair = self.pairs.get(handed.key)
        if handed.remembered and pair is not None and pair.ch_inputs == inputs:
            if pair.ch_failure is not None:
                raise pair.ch_failure.error()
            remembered_ee, ch = pair.ch
            return remembered_ee.copy(), copy.deepcopy(ch)
        if handed.remembered:
            # Its pool was not kept: made again, as it would have been without the memo.
            ee = handed.remake()
        kept = dataclasses.replace(ee, pool=None).copy()
        try:
            result = plan(ee)
        except GodhsError as exc:
            self.pairs.put(handed.key, _Pair(ee=kept, ch_inputs=inputs, ch_failure=_Failure.of(exc)))
            raise
        replaced, ch = result
        remembered = (dataclasses.replace(replaced, pool=None).copy(), copy.deepcopy(ch))
        self.pairs.put(handed.key, _Pair(ee=kept, ch_inputs=inputs, ch=remembered))
        return result

    def clear(self) -> None:
        """Forget every pair."""
        self.pairs.clear()

    def _hand(self, plan: Any, handed: _Handed) -> None:
        ident = id(plan)
        with self._lock:
            self._handed[ident] = (weakref.ref(plan), handed)
        weakref.finalize(plan, self._forget, ident)

    def _forget(self, ident: int) -> None:
        with self._lock:
            self._handed.pop(ident, None)

    def _handed_for(self, plan: Any) -> _Handed | None:
        with self._lock:
            entry = self._handed.get(id(plan))
        if entry is None or entry[0]() is not plan:
            return None
        return entry[1]


__all__ = ["PLANS", "PlanMemo"]
