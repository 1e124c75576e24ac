"""Following a motion the world carries out: the shared body of MoveBase, MoveArm and the carrier behaviours.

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

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Motion, MotionState


class FollowMotion(Behaviour):
    """Start a motion in ``initialise`` and follow it; subclasses say how (not registered itself)."""

    motion: Motion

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

    def update(self) -> Status:
        motion = self.motion
        if motion.state is MotionState.RUNNING:
            self.feedback_message = motion.feedback
            return Status.RUNNING
        if motion.state is MotionState.SUCCEEDED:
            self.feedback_message = self.finish()
            return Status.SUCCESS
        self.feedback_message = motion.reason
        return Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        motion = getattr(self, "motion", None)
        if new_status == Status.INVALID and motion is not None and not motion.state.done:
            self.stop_motion()
