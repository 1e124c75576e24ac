"""The recoveries of the base: Retrace, MoveSideways and ClearContacts, the children a ``recovery``
node ticks when the drive it guards failed (:mod:`godhs_bt.bt.recovery`).

As Nav2's recovery behaviours (BackUp, Spin, ClearCostmap) do for its navigators, each changes
one thing that may have failed the drive, and the drive is tried again:

* Retrace: the base drives back the way it came, along its trail
  (:mod:`godhs_bt.navigation.trail`): it drove in, so that way was free, whatever the map says
  now (a CH pose whose heading the map has no room for, a dead-end strip beside a bed);
* MoveSideways: the base steps aside at its heading (it is omnidirectional) to where the floor
  map has room;
* ClearContacts: the contacts the drives marked on the floor map, where the base touched what
  the map did not show (a door since closed, a jamb touched in passing), are forgotten.

A recovery that cannot apply (no trail to retrace, no room aside, no contact to clear) fails
at once saying why, with no ``error`` event: the drive's own error is the search's, and the
recovery node moves on to its next recovery.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Arm, Base, Motion, MotionState, motion_end
from godhs_bt.navigation.trail import ON_TRAIL_M, Trail
from godhs_bt.params import Key, Param

from ..planning.stage import CLOUD, FLOOR

# The contacts the drives mark, which NavigateToCHPose writes and ClearContacts forgets.
CONTACTS = Key(
    "contacts",
    "readwrite",
    "[x, y] points where the base touched what the map did not show",
    default="{contacts}",
)
# Optional: a base that has driven nowhere yet has no trail (Retrace then says so).
TRAIL = Key(
    "trail",
    "readwrite",
    "the base's trail (Trail): the poses the drives to CH poses drove through, NavigateToCHPose's",
    default="{base_trail}",
)


class _BaseRecovery(Behaviour):
    """A recovery that folds the arm, then drives the base through poses one motion each (not
    registered itself): subclasses say which poses in :meth:`plan`."""

    requires = (Base, Arm)
    _poses: list[tuple[float, float, float]]
    _motion: Motion | None = None
    _start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    # What the motion under way is: "fold" (the arm home first), "base", or "refold" (the arm
    # home again after the base moved, when it could not fold first).
    _phase = "fold"
    _unfolded = ""

    def plan(self) -> list[tuple[float, float, float]] | str:
        """The poses to drive to, or why there are none."""
        raise NotImplementedError

    def arrived(self) -> str:
        """Write what the recovery leaves behind; its feedback."""
        raise NotImplementedError

    def initialise(self) -> None:
        self._motion, self._poses, self._phase, self._unfolded = None, [], "fold", ""
        planned = self.plan()
        if isinstance(planned, str):
            self.feedback_message = planned
            return
        self._poses = planned
        # The arm out of the way first, as every drive does: held out, it sweeps what the base passes.
        self._motion = self.capability(Arm).move_arm("home")

    def awaits(self) -> Callable[[], bool] | None:
        """The end of the motion under way: until then ``update`` returns RUNNING."""
        return motion_end(self._motion)

    def update(self) -> Status:
        if self._motion is None:
            return Status.FAILURE
        state = self._motion.state
        if state is MotionState.RUNNING:
            return Status.RUNNING
        base = self.capability(Base)
        here = base.base_pose()
        if self._phase == "base":
            self.moved(here)
            if state is not MotionState.SUCCEEDED:
                self.feedback_message = f"the base could not move: {self._motion.reason}"
                return Status.FAILURE
        elif self._phase == "fold" and state is not MotionState.SUCCEEDED:
            # The arm touches what it inspected (the drive failed so): the base moves all the
            # same, which may take the arm off it, and the arm folds after.
            self._unfolded = self._motion.reason
        elif self._phase == "refold":
            if state is not MotionState.SUCCEEDED:
                self.feedback_message = (
                    f"the base moved, and the arm still cannot fold: {self._motion.reason}"
                )
                return Status.FAILURE
            self._unfolded = ""
        if self._poses:
            self._phase, self._start = "base", here
            self._motion = base.move_base(self._poses.pop(0))
            return Status.RUNNING
        if self._unfolded:
            self._phase = "refold"
            self._motion = self.capability(Arm).move_arm("home")
            return Status.RUNNING
        self.feedback_message = self.arrived()
        return Status.SUCCESS

    def moved(self, here: tuple[float, float, float]) -> None:
        """Record the base motion that just ended (from ``self._start`` to ``here``)."""

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self._motion is not None and not self._motion.state.done:
            self.capability(Base).stop_base()
            self.capability(Arm).stop_arm()


class Retrace(_BaseRecovery):
    """Drive the base back along its trail, at least ``distance_m`` (or all of it), one motion per
    pose of the trail: the way it came, which it swept. SUCCESS back there, with the trail cut
    where it now stands; FAILURE at once when it has no trail or does not stand at its end, or when
    a motion back is blocked, saying why."""

    type_id = "Retrace"
    params = (Param("distance_m", float, "how far back along the trail at least (m)", default=1.0,
                    minimum=0.0),)  # fmt: skip
    keys = (TRAIL,)

    _original: tuple[tuple[float, float, float], ...] = ()
    _at = 0

    def plan(self) -> list[tuple[float, float, float]] | str:
        from godhs_bt.navigation.trail import retrace_poses

        trail = Trail.of(self.read("trail", None))
        try:
            poses, _ = retrace_poses(trail, self.capability(Base).base_pose(), self.p.distance_m)
        except ValueError as exc:
            return str(exc)
        # The trail's poses, and the index of the one the base stands at.
        self._original, self._at = trail.poses, len(trail.poses) - 1
        return poses

    def moved(self, here: tuple[float, float, float]) -> None:
        # The trail keeps what lies behind the base: up to the pose reached, or, stopped short of
        # it, up to where it stopped on the way there (which the trail swept too).
        if math.dist(here[:2], self._original[self._at - 1][:2]) <= ON_TRAIL_M:
            self._at -= 1
            trail = Trail(self._original[: self._at + 1])
        else:
            trail = Trail(self._original[: self._at + 1]).moved(self._original[self._at], here)
        self.write("trail", trail)

    def arrived(self) -> str:
        x, y, _ = self.capability(Base).base_pose()
        return f"retraced {self.p.distance_m:g} m or more of the way it came, back to ({x:.2f}, {y:.2f})"


class MoveSideways(_BaseRecovery):
    """Step the base ``distance_m`` (or half of it) to its left or right at its heading, where the
    floor map has room (:func:`~godhs_bt.navigation.poses.sideways_poses`), the first the world
    accepts. SUCCESS there, the step added to the trail; FAILURE when no side has room."""

    type_id = "MoveSideways"
    params = (Param("distance_m", float, "how far aside (m)", default=0.3, minimum=0.0),)
    keys = (
        FLOOR,
        CLOUD,
        TRAIL,
    )  # fmt: skip

    def plan(self) -> list[tuple[float, float, float]] | str:
        from godhs_bt.navigation.poses import sideways_poses

        here = self.capability(Base).base_pose()
        poses = sideways_poses(
            self.read("floor"), self.read("cloud"), here, self.p.distance_m, caches=self.services.caches
        )
        if not poses:
            return (
                f"no room on the floor map {self.p.distance_m:g} m or {self.p.distance_m / 2:g} m to "
                f"either side of the base at ({here[0]:.2f}, {here[1]:.2f})"
            )
        # One step: the first side with room (a refused step fails; the recovery node goes on).
        return poses[:1]

    def moved(self, here: tuple[float, float, float]) -> None:
        self.write("trail", Trail.of(self.read("trail", None)).moved(self._start, here))

    def arrived(self) -> str:
        x, y, _ = self.capability(Base).base_pose()
        return f"stepped aside to ({x:.2f}, {y:.2f})"


class ClearContacts(Behaviour):
    """Forget the contacts marked on the floor map (the map as the exploration left it, without
    them): SUCCESS with how many; FAILURE when none is marked, or the map keeps no copy without
    them."""

    type_id = "ClearContacts"
    keys = (
        Key("floor", "readwrite", "the floor map (FloorMap); written without the contacts",
            default="{floor_map}", written_by="GetCarrierCloud or GetMappedCarrier"),
        CONTACTS,
    )  # fmt: skip

    def update(self) -> Status:
        contacts = self.read("contacts", None) or []
        if not contacts:
            self.feedback_message = "no contact is marked on the floor map: nothing to clear"
            return Status.FAILURE
        unmarked = self.read("floor").unmarked
        if unmarked is None:
            self.feedback_message = "the floor map keeps no copy without its contacts"
            return Status.FAILURE
        self.write("floor", unmarked)
        self.write("contacts", [])
        self.feedback_message = f"forgot the {len(contacts)} contact point(s) marked on the floor map"
        return Status.SUCCESS


__all__ = ["CONTACTS", "TRAIL", "ClearContacts", "MoveSideways", "Retrace"]
