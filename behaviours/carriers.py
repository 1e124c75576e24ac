"""Opening and closing articulated carriers: the OpenCarrier and CloseCarrier behaviours.

The search looks inside cabinets, fridges and drawers, so a tree has to open them first and
close them after, and fall back (try another carrier, move closer) when that fails. Both
behaviours talk to the world only through ``open_carrier``/``close_carrier``, ``carrier_state``
and ``stop_carrier``, as MoveBase does through ``move_base``, so that a real robot's world can
offer the same calls.
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from godhs_bt.bt.params import Key, Param

from .motion import FollowMotion

_STATE = Key("state", "write", "{carrier, open} once it is done", default="{carrier_state}", log=True)


class _MoveCarrier(FollowMotion):
    """Drive a carrier's door or drawer to ``goal``; the shared body of OpenCarrier and CloseCarrier.

    Without a ``type_id`` it is not registered itself.
    """

    goal: ClassVar[Literal["open", "closed"]]
    start: ClassVar[str]
    keys = (_STATE,)

    success_state = "done"

    def start_motion(self) -> Any:
        world = self.require_world(self.start, "carrier_state", "stop_carrier")
        return getattr(world, self.start)(self.p.carrier)

    def progress(self, motion: Any) -> str:
        carrier = motion.carrier
        now = self.world.carrier_state(carrier.name)
        return f"{carrier.name} {carrier.part} at {now:.2f} of {motion.target:.2f} {carrier.unit}"

    def finish(self, motion: Any) -> str:
        carrier = motion.carrier
        self.write("state", {"carrier": carrier.name, "open": self.goal == "open"})
        return f"{carrier.name} {carrier.part} is {self.goal}"

    def stop_motion(self, motion: Any) -> None:
        # Interrupted mid-motion, the door stays where it is rather than swinging on unattended.
        self.world.stop_carrier(motion.carrier.name)


class OpenCarrier(_MoveCarrier):
    """Open a carrier's door or drawer: RUNNING while it moves, SUCCESS when open.

    FAILURE with the reason when the base is out of reach of the handle, something blocks the
    door or drawer, or the world has no such carrier. Interrupted, it stops the joint where it is.
    """

    type_id = "OpenCarrier"
    goal = "open"
    start = "open_carrier"
    params = (Param("carrier", str, "the carrier to open (its name in the world)"),)


class CloseCarrier(_MoveCarrier):
    """Close a carrier's door or drawer: RUNNING while it moves, SUCCESS when closed.

    FAILURE with the reason when the base is out of reach of the handle, something blocks the
    door or drawer, or the world has no such carrier. Interrupted, it stops the joint where it is.
    """

    type_id = "CloseCarrier"
    goal = "closed"
    start = "close_carrier"
    params = (Param("carrier", str, "the carrier to close (its name in the world)"),)
