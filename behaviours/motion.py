"""Following a motion the world carries out: the shared body of MoveBase, MoveArm and the carrier behaviours.

The world starts a motion (base, arm, door) and advances it between ticks; the
motion object says whether it is still running, succeeded or ended with a
reason. A behaviour that follows one starts it in ``initialise``, reports
progress while it runs, does its own bookkeeping when it succeeds, fails with
the world's reason otherwise, and stops the motion when the tree interrupts it
(a robot must not keep moving for a branch that no longer runs).
"""

from __future__ import annotations

from typing import Any, ClassVar

from godhs_bt.bt.behaviour import Behaviour, Status


class FollowMotion(Behaviour):
    """Start a motion in ``initialise`` and follow it; subclasses say how (not registered itself)."""

    # The motion state that means success ("arrived" for the base and the arm, "done" for doors).
    success_state: ClassVar[str] = "arrived"

    def start_motion(self) -> Any:
        """Ask the world to start the motion; returns the world's motion object."""
        raise NotImplementedError

    def progress(self, motion: Any) -> str:
        """The feedback message while the motion runs."""
        raise NotImplementedError

    def finish(self, motion: Any) -> str:
        """Write what success leaves behind; returns the feedback message."""
        raise NotImplementedError

    def stop_motion(self, motion: Any) -> None:
        """Stop the motion where it is."""
        raise NotImplementedError

    def initialise(self) -> None:
        self.motion = self.start_motion()

    def update(self) -> Status:
        motion = self.motion
        if motion.state == "running":
            self.feedback_message = self.progress(motion)
            return Status.RUNNING
        if motion.state == self.success_state:
            self.feedback_message = self.finish(motion)
            return Status.SUCCESS
        self.feedback_message = motion.reason
        return Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        motion = getattr(self, "motion", None)
        if new_status == Status.INVALID and motion is not None and not motion.done:
            self.stop_motion(motion)
