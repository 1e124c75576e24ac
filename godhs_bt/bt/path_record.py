"""The robot's path as the runner sees it: ``path`` events of the base's and the hand's poses.

The path metrics (:func:`godhs_bt.metrics.path_lengths`) and the search's picture need where the
robot went during the whole episode, and no behaviour knows that: each sees only its own motion.
The runner advances the world, so it samples the robot once per tick (two pose reads) and keeps
a pose only when it has moved :data:`STEP_M` (or turned :data:`STEP_RAD`) since the last one kept,
or when it has just stopped, so that each motion's end is exact. A straight drive is then exact
and a curve is cut by chords of a few centimetres, short of its length by a fraction of a percent.

The kept poses go into the log in batches, some 30 bytes a pose instead of a log line each: one
``path`` event when the robot stands still and :data:`FLUSH_S` have passed since the last one
(so a killed run loses at most that much of its path), when :data:`BATCH` poses are waiting, and
at the episode's end. A search of the flat logs about 1700 poses in 40 events. An event carries
two series, each continuing the one of the previous event:

* ``base``: ``[tick, x, y, yaw]`` rows, the base's pose in the world [m, m, rad];
* ``ee``: ``[tick, x, y, z]`` rows, when the world has an arm: the end effector's position
  relative to the base (x ahead of and y left of the base's origin, z above the floor) [m].
  Relative to the base, so that its path is the arm's own motion: the same as the hand's path in
  the world while the base stands (as at a CH pose), without the base's drive counted again.
"""

from __future__ import annotations

import math
from typing import Any

from godhs_bt.capabilities import Arm, Base
from godhs_bt.events import Events, PathPoses

# A pose is kept when it is this far from the last one kept [m], or the base turned this far [rad].
STEP_M = 0.05
STEP_RAD = math.radians(10.0)
# Moving less than this from one tick to the next is standing still [m, rad]; more than the sway
# of a base or arm holding its pose in the dynamic fidelity.
STILL_M = 0.002
STILL_RAD = math.radians(0.2)
# Poses per ``path`` event at most, so that a long drive is in the log before it ends.
BATCH = 200
# Simulated time between two ``path`` events at least [s], unless a batch is full or the episode ends.
FLUSH_S = 10.0


class _Series:
    """One sampled series: the pose last kept, the last sample, and the rows not yet logged.

    ``turns``: the pose's last value is an angle (the base's yaw), compared on its own.
    """

    def __init__(self, turns: bool) -> None:
        self.turns = turns
        self.kept: tuple[float, ...] | None = None
        self.last: tuple[float, ...] | None = None
        self.rows: list[list[float]] = []

    def sample(self, tick: int, pose: tuple[float, ...]) -> bool:
        """Keep ``pose`` if it moved far enough or has just stopped; returns whether it stands still."""
        still = self.last is not None and not self._moved(self.last, pose, STILL_M, STILL_RAD)
        if self.kept is None or self._moved(self.kept, pose, STEP_M, STEP_RAD):
            self._keep(tick, pose)
        elif still and self._moved(self.kept, pose, STILL_M, STILL_RAD):
            # It stands, short of a step from the pose last kept: this is where its motion ended.
            self._keep(tick, pose)
        self.last = pose
        return still

    def _moved(self, a: tuple[float, ...], b: tuple[float, ...], step_m: float, step_rad: float) -> bool:
        if not self.turns:
            return math.dist(a, b) >= step_m
        turned = abs((a[-1] - b[-1] + math.pi) % (2 * math.pi) - math.pi)
        return math.dist(a[:-1], b[:-1]) >= step_m or turned >= step_rad

    def _keep(self, tick: int, pose: tuple[float, ...]) -> None:
        self.kept = pose
        # Millimetres: rounding adds to a path of 5 cm steps far less than its sampling cuts off.
        self.rows.append([tick, *(round(v, 3) for v in pose)])


class PathRecorder:
    """Samples a world's base (and arm) once per tick and emits ``path`` events (module docstring).

    Args:
        world: the world; nothing is recorded unless it provides :class:`~godhs_bt.capabilities.Base`.
        events: where the ``path`` events go.
    """

    def __init__(self, world: Any, events: Events) -> None:
        self.events = events
        self.base: Base | None = world if isinstance(world, Base) else None
        self.arm: Arm | None = world if self.base is not None and isinstance(world, Arm) else None
        self._base = _Series(turns=True)
        self._ee = _Series(turns=False)
        self._flushed_s = -FLUSH_S

    def sample(self, tick: int) -> None:
        """Read the poses at ``tick``; log what was kept once the robot stands still or a batch is full."""
        if self.base is None:
            return
        x, y, yaw = self.base.base_pose()
        still = self._base.sample(tick, (x, y, yaw))
        if self.arm is not None:
            ex, ey, ez = self.arm.ee_position()
            dx, dy = ex - x, ey - y
            cos, sin = math.cos(yaw), math.sin(yaw)
            still = self._ee.sample(tick, (cos * dx + sin * dy, -sin * dx + cos * dy, ez)) and still
        waiting = len(self._base.rows) + len(self._ee.rows)
        if waiting >= BATCH or (still and self.events.sim_time_s - self._flushed_s >= FLUSH_S):
            self.flush()

    def flush(self) -> None:
        """Emit the rows kept since the last ``path`` event, if any."""
        if not (self._base.rows or self._ee.rows):
            return
        self.events.emit(PathPoses(base=self._base.rows, ee=self._ee.rows if self.arm is not None else None))
        self._base.rows, self._ee.rows = [], []
        self._flushed_s = self.events.sim_time_s
