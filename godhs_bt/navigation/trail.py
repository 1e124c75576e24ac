"""The base's trail: the poses it drove through, so that a recovery can drive it back the way it came.

A base that drove itself into a dead end (a strip between a bed and a wall, a CH pose whose
heading the floor map has no room for) may find no route out on the map, although the way it
came was free: it drove it. The drive to a CH pose (:class:`~godhs_bt.navigation.drive.CHDrive`)
drives one straight motion per leg, so the poses at which its motions ended, in order, are a
path the base has swept; :func:`retrace_poses` reads it backwards. Motions the trail did not see
(another behaviour moved the base) break it: a motion that starts away from the trail's end
starts a new trail.

A trail is immutable (a new one per motion), so that the blackboard's copy never changes under
a reader, and bounded to the last :data:`MAX_POSES` poses: a recovery backs out of a dead end,
it does not retrace the episode.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .space import Pose, PoseLike

# The poses a trail keeps, the most recent.
MAX_POSES = 40
# A base within this of the trail's last pose stands on the trail [m, rad]: the world's
# arrival tolerance with room for a base that settled after its motion.
ON_TRAIL_M, ON_TRAIL_RAD = 0.08, 0.1


def _pose(value: PoseLike) -> Pose:
    x, y, yaw = (float(v) for v in value)
    return (x, y, yaw)


def _near(a: Pose, b: Pose) -> bool:
    return (
        math.dist(a[:2], b[:2]) <= ON_TRAIL_M and abs(math.remainder(a[2] - b[2], math.tau)) <= ON_TRAIL_RAD
    )


@dataclass(frozen=True)
class Trail:
    """The poses the base drove through, oldest first, each reached from the one before by one
    straight motion (or a turn in place).

    Attributes:
        poses: (x [m], y [m], yaw [rad]) in the order driven.
    """

    poses: tuple[Pose, ...] = ()

    @classmethod
    def of(cls, value: object) -> Trail:
        """A trail from what the blackboard holds: a Trail, a list of [x, y, yaw], or nothing."""
        if isinstance(value, Trail):
            return value
        if not value:
            return cls()
        if not isinstance(value, Sequence):
            raise TypeError(f"a trail is a list of [x, y, yaw] poses, got {type(value).__name__}")
        return cls(tuple(_pose(pose) for pose in value))

    def moved(self, start: PoseLike, end: PoseLike) -> Trail:
        """The trail after one motion from ``start`` to ``end``: extended when the motion began
        where the trail ends, else a new trail of the two (what moved the base between them did
        not say how)."""
        a, b = _pose(start), _pose(end)
        if _near(a, b):
            return self if self.poses else Trail((a,))
        poses = self.poses if self.poses and _near(self.poses[-1], a) else (a,)
        return Trail((*poses, b)[-MAX_POSES:])

    def length_m(self) -> float:
        """The length of the trail in the plane [m]."""
        return sum(math.dist(a[:2], b[:2]) for a, b in zip(self.poses, self.poses[1:], strict=False))


def retrace_poses(trail: Trail, here: PoseLike, distance_m: float) -> tuple[list[Pose], Trail]:
    """The poses to drive back to, one motion each, to retrace at least ``distance_m`` of the
    trail from ``here`` (or all of it), and the trail left once they are driven. A base at the
    trail's end but turned turns back to the trail's heading first.

    Raises:
        ValueError: the base does not stand at the trail's end (it says where each is), or the
            trail has no pose behind it.
    """
    at = _pose(here)
    if len(trail.poses) < 2:
        raise ValueError(
            "the base's trail holds no motion to retrace (none was driven since it was last moved)"
        )
    last = trail.poses[-1]
    back: list[Pose] = []
    if math.dist(last[:2], at[:2]) <= ON_TRAIL_M and not _near(last, at):
        # Turned in place since (to a CH pose's heading the trail did not see): turned back first,
        # the same sweep the other way.
        back.append(last)
    elif not _near(last, at):
        raise ValueError(
            f"the base at ({at[0]:.2f}, {at[1]:.2f}) stands {math.dist(at[:2], last[:2]):.2f} m from "
            f"where its trail ends ({last[0]:.2f}, {last[1]:.2f}): something moved it that the trail "
            "did not see"
        )
    driven = 0.0
    index = len(trail.poses) - 1
    while index > 0 and driven < distance_m:
        driven += math.dist(trail.poses[index][:2], trail.poses[index - 1][:2])
        index -= 1
        back.append(trail.poses[index])
    return back, Trail(trail.poses[: index + 1])


__all__ = ["MAX_POSES", "ON_TRAIL_M", "ON_TRAIL_RAD", "Trail", "retrace_poses"]
