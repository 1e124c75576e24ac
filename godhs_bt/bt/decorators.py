"""Decorators godhs-bt adds to py_trees' own: a timeout on the world's clock, a node-guard.

SimTimeout: py_trees' Timeout counts wall-clock seconds, which is right on a real robot and
wrong in a simulation that runs many times faster (or slower) than real time:
"give up on this door after 20 s" must mean 20 simulated seconds. This
decorator keeps py_trees' semantics (the child is stopped and the decorator
fails once the time is up while the child still runs) but reads
``World.sim_time_s``, handed to it in ``setup(world=...)``.

Guard: py_trees' eternal guard takes a function as its condition; a spec writes a
node, which the guard ticks before every tick of its child.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import py_trees

from godhs_bt.errors import WorldError


class SimTimeout(py_trees.decorators.Timeout):
    """py_trees' Timeout measured in the world's simulated seconds.

    Args:
        name: the decorator name.
        child: the child behaviour or subtree.
        duration: the timeout [simulated s].
    """

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, duration: float) -> None:
        super().__init__(name=name, child=child, duration=duration)
        self.world: Any = None

    def setup(self, **kwargs: Any) -> None:
        """Take the world whose clock counts; without one the tree cannot run."""
        self.world = kwargs.get("world", self.world)
        if self.world is None:
            raise WorldError(
                f"{self.name}: 'timeout' with clock: sim needs a world, and this tree was set up without one "
                "(give the spec a 'world' section, or use clock: wall)"
            )

    def _now(self) -> float:
        return float(self.world.sim_time_s)

    def initialise(self) -> None:
        self.finish_time = self._now() + self.duration
        self.feedback_message = ""

    def awaits(self) -> Callable[[], bool] | None:
        """The time running out: until then, with its child waiting, it only counts down."""
        return lambda: self._now() > self.finish_time

    def update(self) -> py_trees.common.Status:
        now = self._now()
        if self.decorated.status == py_trees.common.Status.RUNNING and now > self.finish_time:
            self.feedback_message = f"timed out after {self.duration} s of sim time"
            self.decorated.stop(py_trees.common.Status.INVALID)
            return py_trees.common.Status.FAILURE
        if self.decorated.status == py_trees.common.Status.RUNNING:
            self.feedback_message = f"{self.finish_time - now:.1f} s of sim time left"
        else:
            self.feedback_message = "child finished before the timeout"
        return self.decorated.status


class Guard(py_trees.decorators.EternalGuard):
    """py_trees' eternal guard whose condition is a node ticked before every tick of the child.

    The child runs while the condition's status is not FAILURE; when it fails, the
    child is stopped and the guard fails.
    """

    def __init__(
        self, name: str, child: py_trees.behaviour.Behaviour, condition: py_trees.behaviour.Behaviour
    ):
        self.condition_node = condition
        super().__init__(name=name, child=child, condition=self._check)

    def _check(self) -> py_trees.common.Status:
        self.condition_node.tick_once()
        return self.condition_node.status

    def setup(self, **kwargs: Any) -> None:
        for node in self.condition_node.iterate():
            node.setup(**kwargs)
