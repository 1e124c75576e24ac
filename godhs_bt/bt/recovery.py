"""The recovery node: an action and the recoveries tried, in turn, each time it fails.

Nav2's behaviour trees wrap a navigator in a RecoveryNode whose second child is a round robin of
recoveries (BackUp, Spin, ClearCostmap): when the navigator fails, the next recovery runs and
the navigator is tried again, up to a number of retries. A spec writes the same as one node:

.. code-block:: yaml

    recovery:
      name: ToCarrierOrRecover
      retries: 3
      seconds: 120
      condition: {CheckBlackboard: {key: "{/base_stuck}", value: true}}
      child: {NavigateToCHPose: {pose: "{/carrier_approach}"}}
      recoveries:
        - ClearContacts: {}
        - Retrace: {distance_m: 1.0}
        - MoveSideways: {distance_m: 0.3}

Semantics:

* the action (``child``) is ticked; its SUCCESS and RUNNING are the node's;
* when it fails and a ``condition`` is given, the condition is ticked once: unless it succeeds,
  the failure is not one the recoveries mend (the drive's goal has no room for the base, which
  moving the base does not change) and the node fails at once, as the action did;
* when it fails and tries are left (``retries``, and ``seconds`` since the node started when
  given), the next recovery in turn runs (round robin over the episode: a second failure starts
  where the first left off); when it succeeds, the action is started again;
* a recovery that fails (it did not apply: no contact to clear, no trail to retrace) passes to
  the next one within the same try; when every recovery failed in a row, or no try is left, the
  node fails with the action's reason and what the recoveries said;
* every step is a ``recovery`` event: the failure recovered from and the recovery tried, what it
  did, and the node's end when it gives up.

``seconds`` counts the world's simulated time when the tree has a world (``clock: sim``, the
default then) and wall-clock time otherwise, as ``timeout`` does.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from typing import Any

import py_trees

from godhs_bt.events import Events, Recovery

Status = py_trees.common.Status
Node = py_trees.behaviour.Behaviour


def failure_of(node: Node) -> str:
    """Why ``node`` failed: its own feedback, else that of the last of its descendants that failed
    with one (a subtree's composites say little, its failed leaf says why)."""
    if node.feedback_message and node.status == Status.FAILURE and not node.children:
        return str(node.feedback_message)
    said = [
        str(n.feedback_message)
        for n in node.iterate()
        if n.status == Status.FAILURE and n.feedback_message and not n.children
    ]
    return said[-1] if said else str(node.feedback_message or "failed")


class RecoveryNode(py_trees.composites.Selector):
    """An action (the first child) and the recoveries (the others), tried as the module says.

    A selector with memory in kind (the action, else what may mend it; drawn ``{o}``), with a
    tick of its own.

    Args:
        name: the node's name.
        action: the behaviour or subtree recovered.
        recoveries: the recoveries, in the order they take turns.
        retries: how many recoveries the action gets at most (each followed by a try of it).
        seconds: the time the node may take at most, from its start; None: no bound.
        clock: "sim" (the world's simulated seconds) or "wall".
        condition: a node ticked once after each failure of the action; the node recovers only
            when it succeeds. None: every failure is recovered from.
    """

    # While its action or a recovery runs, its tick only passes it on (its time bound is checked
    # when the action fails): the runner may skip such ticks (godhs_bt.bt.skipping).
    inert_while_running = True

    def __init__(
        self,
        name: str,
        action: Node,
        recoveries: Sequence[Node],
        retries: int,
        seconds: float | None = None,
        clock: str = "sim",
        condition: Node | None = None,
    ) -> None:
        super().__init__(name=name, memory=True, children=[action, *recoveries])
        self.retries, self.seconds, self.clock = retries, seconds, clock
        self.condition = condition
        self.events = Events()
        self.world: Any = None
        self._turn = 0
        self._tries = 0
        self._failed_in_row = 0
        self._started = 0.0
        self._recovering: Node | None = None
        self._reason = ""
        self._said: list[str] = []

    @property
    def action(self) -> Node:
        return self.children[0]

    @property
    def recoveries(self) -> list[Node]:
        return list(self.children[1:])

    def setup(self, **kwargs: Any) -> None:
        """Take the event stream and the world (for the simulated clock)."""
        super().setup(**kwargs)
        if self.condition is not None:
            self.condition.setup(**kwargs)
        events = kwargs.get("events")
        if events is not None:
            self.events = events
        self.world = kwargs.get("world", self.world)

    def _now(self) -> float:
        if self.clock == "sim" and self.world is not None:
            return float(self.world.sim_time_s)
        return time.monotonic()

    def _emit(self, message: str) -> None:
        self.events.emit(Recovery(node=self.name, message=message))

    def tick(self) -> Iterator[Node]:
        if self.status != Status.RUNNING:
            self._tries, self._failed_in_row, self._recovering = 0, 0, None
            self._started = self._now()
            self._said = []
        while True:
            if self._recovering is None:
                self.current_child = self.action
                yield from self.action.tick()
                if self.action.status != Status.FAILURE:
                    self.status = self.action.status
                    self.feedback_message = self.action.feedback_message
                    if self.status == Status.SUCCESS:
                        self.stop(Status.SUCCESS)
                    yield self
                    return
                self._reason = failure_of(self.action)
                if not self._applies():
                    self.feedback_message = self._reason
                    self.stop(Status.FAILURE)
                    yield self
                    return
                give_up = self._give_up()
                if give_up:
                    yield from self._fail(give_up)
                    return
                self._tries += 1
                self._failed_in_row = 0
                self._said = []
                self._recovering = self._next_recovery()
                self._emit(
                    f"{self.action.name} failed ({self._reason}): recovering with "
                    f"{self._recovering.name} ({self._tries} of {self.retries})"
                )
            recovery = self._recovering
            self.current_child = recovery
            yield from recovery.tick()
            if recovery.status == Status.RUNNING:
                self.status = Status.RUNNING
                self.feedback_message = f"recovering with {recovery.name}: {recovery.feedback_message}"
                yield self
                return
            said = str(recovery.feedback_message or recovery.status.value)
            if recovery.status == Status.SUCCESS:
                self._emit(f"{recovery.name}: {said}; trying {self.action.name} again")
                self._recovering = None
                self.action.stop(Status.INVALID)
                continue
            self._said.append(f"{recovery.name}: {said}")
            self._failed_in_row += 1
            if self._failed_in_row >= len(self.recoveries):
                yield from self._fail("no recovery applied (" + "; ".join(self._said) + ")")
                return
            self._recovering = self._next_recovery()
            self._emit(f"{self._said[-1]}; recovering with {self._recovering.name} instead")

    def _next_recovery(self) -> Node:
        recovery = self.recoveries[self._turn % len(self.recoveries)]
        self._turn += 1
        return recovery

    def _applies(self) -> bool:
        """Whether the condition, ticked once now, lets the recoveries try (no condition: yes)."""
        if self.condition is None:
            return True
        self.condition.tick_once()
        status = self.condition.status
        if status == Status.RUNNING:
            # A condition is a check of one tick; one still running has answered nothing.
            self.condition.stop(Status.INVALID)
        return status == Status.SUCCESS

    def _give_up(self) -> str:
        """Why no further recovery is tried now, or ""."""
        if self._tries >= self.retries:
            return f"{self._tries} recoveries tried" if self._tries else "no recovery allowed (retries: 0)"
        if self.seconds is not None and self._now() - self._started > self.seconds:
            return f"out of time ({self.seconds:g} s)"
        return ""

    def _fail(self, why: str) -> Iterator[Node]:
        self.feedback_message = f"{self.action.name} failed ({self._reason}); {why}"
        if self._tries or self._said:
            self._emit(f"giving up: {self.feedback_message}")
        self._recovering = None
        self.stop(Status.FAILURE)
        yield self

    def stop(self, new_status: Status = Status.INVALID) -> None:
        if new_status == Status.INVALID:
            self._recovering = None
        super().stop(new_status)


__all__ = ["RecoveryNode", "failure_of"]
