"""Opening and closing articulated carriers: the OpenCarrier and CloseCarrier behaviours.

The search looks inside cabinets, fridges and drawers, so a tree has to open them first and
close them after, and fall back (try another carrier, move closer) when that fails. Both
behaviours talk to the world only through the :class:`~godhs_bt.capabilities.Articulation`
capability, as MoveBase does through Base, so that a real robot's world can offer the same.
"""

from __future__ import annotations

from typing import ClassVar, Literal

from godhs_bt.bt.behaviour import Status
from godhs_bt.capabilities import Articulation, Motion, MotionState
from godhs_bt.events import Recovery
from godhs_bt.params import Key, Param

from .follow import FollowMotion

_STATE = Key("state", "write", "{carrier, open} once it is done", default="{carrier_state}", log=True)


class _MoveCarrier(FollowMotion):
    """Drive a carrier's door or drawer to ``goal``; the shared body of OpenCarrier and CloseCarrier.

    Without a ``type_id`` it is not registered itself.
    """

    goal: ClassVar[Literal["open", "closed"]]
    keys = (_STATE,)
    requires = (Articulation,)

    def start_motion(self) -> Motion:
        articulation = self.capability(Articulation)
        if self.goal == "open":
            return articulation.open_carrier(self.p.carrier)
        return articulation.close_carrier(self.p.carrier)

    def finish(self) -> str:
        joint = self.capability(Articulation).carrier_state(self.p.carrier)
        self.write("state", {"carrier": joint.carrier, "open": self.goal == "open"})
        return f"{joint.carrier} {joint.part} is {self.goal}"

    def stop_motion(self) -> None:
        # Interrupted mid-motion, the door stays where it is rather than swinging on unattended.
        self.capability(Articulation).stop_carrier(self.p.carrier)


class OpenCarrier(_MoveCarrier):
    """Open a carrier's door or drawer: RUNNING while it moves, SUCCESS when open.

    A door or drawer stopped short of open, but past ``enough`` of the way (a fridge door that
    swung against the robot at 87 of its 92 degrees), is open enough to look inside: SUCCESS,
    saying where it stopped and why, with a ``recovery`` event; the plans after it read where the
    joint stands. FAILURE with the reason when the base is out of reach of the handle, something
    blocks the door or drawer before that, or the world has no such carrier. Interrupted, it
    stops the joint where it is.
    """

    type_id = "OpenCarrier"
    goal = "open"
    params = (
        Param("carrier", str, "the carrier to open (its name in the world)"),
        Param(
            "enough",
            float,
            "the share of the way to open past which a door or drawer stopped short counts as open",
            default=0.75,
            minimum=0.0,
            maximum=1.0,
        ),
    )

    def update(self) -> Status:
        status = super().update()
        assert self.motion is not None
        if status != Status.FAILURE or self.motion.state is MotionState.REFUSED:
            return status
        joint = self.capability(Articulation).carrier_state(self.p.carrier)
        if not (joint.open_position > 0 and joint.position >= self.p.enough * joint.open_position):
            return status
        why = self.feedback_message
        self.write("state", {"carrier": joint.carrier, "open": True})
        self.feedback_message = (
            f"{joint.carrier} {joint.part} open at {joint.position:.2f} of {joint.open_position:.2f} "
            f"{joint.unit}, enough to look inside ({why})"
        )
        self.events.emit(Recovery(node=self.name, message=self.feedback_message))
        return Status.SUCCESS


class CloseCarrier(_MoveCarrier):
    """Close a carrier's door or drawer: RUNNING while it moves, SUCCESS when closed.

    FAILURE with the reason when the base is out of reach of the handle, something blocks the
    door or drawer, or the world has no such carrier. Interrupted, it stops the joint where it is.
    """

    type_id = "CloseCarrier"
    goal = "closed"
    params = (Param("carrier", str, "the carrier to close (its name in the world)"),)
