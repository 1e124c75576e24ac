"""Time that nobody watches: the ticks a runner may skip while the tree waits for the world.

Most of a search's ticks find the tree waiting: the base drives a planned route, the arm follows
its trajectory, a door swings, and every tick walks the tree from its root to the behaviour that
follows the motion, which sees it still running and returns RUNNING. When every node a tick
reached is RUNNING and each leaf among them waits for something with a known end, the next
ticks would do the same until that end; the runner then advances the world tick by tick without
ticking the tree (:meth:`godhs_bt.bt.runner.Episode.run`), sampling the robot's path at every
tick as a ticked run does, and ticks the tree again at the tick where a wait ends. The records
equal a ticked run's: the same outcome, the same path, the same ticks.

A behaviour says what it waits for with ``awaits()``: a test of the world that is true once its
next ``update`` may do more than return RUNNING unchanged (a motion ended; a timer ran out), or
None while it must be ticked (it reads a sensor or the blackboard every tick, as the exploration
does with its scans). A node with children qualifies when its type is one of :data:`INERT`
(ticked while its running child stays RUNNING, it does nothing else), its class says
``inert_while_running = True``, or it has ``awaits()`` of its own (a timeout on the world's
clock). Anything else, a py_trees behaviour of a user's or a
wall-clock timeout, is ticked every tick.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import py_trees

# A test of the world: true once the waiting node must be ticked again.
Awaits = Callable[[], bool]


def _never() -> bool:
    return False


# What a behaviour that reads only the blackboard waits for (a watch for new carriers): nothing
# in the world ends its wait, and nothing writes the blackboard while the tree is not ticked. A
# tick whose waits are all this is not skipped: no wait would end.
UNTIL_WRITTEN: Awaits = _never

_decorators = py_trees.decorators
# Ticked while their running children stay RUNNING, these do nothing but return RUNNING (a
# decorator whose status differs from its child's is not RUNNING, which the test asks anyway).
# The types themselves, not their subclasses: a subclass's own tick may do more each tick, so it
# says so itself with a class attribute ``inert_while_running = True`` (the ranked expansion,
# the recovery node).
INERT: tuple[type, ...] = (
    py_trees.composites.Sequence,
    py_trees.composites.Selector,
    py_trees.composites.Parallel,
    _decorators.Retry,
    _decorators.Repeat,
    _decorators.OneShot,
    _decorators.Condition,
    _decorators.StatusToBlackboard,
    _decorators.Inverter,
    _decorators.PassThrough,
    _decorators.RunningIsFailure,
    _decorators.RunningIsSuccess,
    _decorators.FailureIsSuccess,
    _decorators.FailureIsRunning,
    _decorators.SuccessIsFailure,
    _decorators.SuccessIsRunning,
)


def waits_of(ticked: Iterable[py_trees.behaviour.Behaviour]) -> list[Awaits] | None:
    """What the nodes a tick reached wait for, or None when the next tick must be ticked.

    Args:
        ticked: the nodes the tick reached (what the root's ``tick()`` yielded).
    """
    waits: list[Awaits] = []
    for node in ticked:
        if node.status != py_trees.common.Status.RUNNING:
            return None
        awaits = getattr(node, "awaits", None)
        wait = awaits() if callable(awaits) else None
        if wait is not None:
            waits.append(wait)
        elif not node.children or not (type(node) in INERT or getattr(node, "inert_while_running", False)):
            return None
    if all(wait is UNTIL_WRITTEN for wait in waits):
        return None
    return waits


__all__ = ["INERT", "UNTIL_WRITTEN", "Awaits", "waits_of"]
