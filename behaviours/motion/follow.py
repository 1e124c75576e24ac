"""Following a motion the world carries out: the shared body of the motion behaviours.

The world starts a motion (base, arm, door) and advances it between ticks; the
motion (:class:`godhs_bt.capabilities.Motion`) reports one
:class:`~godhs_bt.capabilities.MotionState`, a progress text while it runs and a
reason when it did not succeed. A behaviour that follows one starts it in
``initialise``, shows the world's progress text while it runs, does its own
bookkeeping when it succeeds, fails with the world's reason otherwise, and stops
the motion when the tree interrupts it (a robot must not keep moving for a branch
that no longer runs).
"""

from __future__ import annotations

from collections.abc import Callable

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Motion, MotionState, motion_end


def follow(motion: Motion) -> tuple[Status, str]:
    """What a behaviour following ``motion`` returns now, and its feedback.

    RUNNING with the world's progress text, SUCCESS (the caller says what it left behind) or
    FAILURE with the world's reason. MoveBase, MoveArm, the carrier behaviours, NavigateTo
    and Explore all follow their motions through this one function.
    """
    if motion.state is MotionState.RUNNING:
        return Status.RUNNING, motion.feedback
    if motion.state is MotionState.SUCCEEDED:
        return Status.SUCCESS, ""
    return Status.FAILURE, motion.reason


class FollowMotion(Behaviour):
    """Start a motion in ``initialise`` and follow it; subclasses say how (not registered itself)."""

    motion: Motion | None = None

    def start_motion(self) -> Motion:
        """Ask the world to start the motion; returns the world's motion object."""
        raise NotImplementedError

    def finish(self) -> str:
        """Write what success leaves behind; returns the feedback message."""
        raise NotImplementedError

    def stop_motion(self) -> None:
        """Stop the motion where it is."""
        raise NotImplementedError

    def initialise(self) -> None:
        self.motion = self.start_motion()

    def awaits(self) -> Callable[[], bool] | None:
        """The motion's end: until then ``update`` only shows the world's progress text."""
        return motion_end(self.motion)

    def update(self) -> Status:
        assert self.motion is not None
        status, message = follow(self.motion)
        self.feedback_message = self.finish() if status == Status.SUCCESS else message
        return status

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.motion is not None and not self.motion.state.done:
            self.stop_motion()


__all__ = ["FollowMotion", "follow"]
