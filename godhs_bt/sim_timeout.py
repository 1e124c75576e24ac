"""A timeout on the world's simulated clock.

py_trees' Timeout counts wall-clock seconds, which is right on a real robot and
wrong in a simulation that runs many times faster (or slower) than real time:
"give up on this door after 20 s" must mean 20 simulated seconds. This
decorator keeps py_trees' semantics (the child is stopped and the decorator
fails once the time is up while the child still runs) but reads
``World.sim_time_s``, handed to it in ``setup(world=...)``.
"""

from __future__ import annotations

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
