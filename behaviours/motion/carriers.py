"""Opening and closing articulated carriers: the OpenCarrier, CloseCarrier and OpeningFailed behaviours.

The search looks inside cabinets, fridges and drawers, so a tree has to open them first and
close them after, and fall back (open it from another pose, try another carrier) when that
fails. OpenCarrier keeps each failed try (where the base stood, what stopped the door) on the
blackboard, and OpeningFailed, after the last, fails naming them all: the search goes on to its
next feature knowing why this one was given up. The behaviours talk to the world only through the
:class:`~godhs_bt.capabilities.Articulation` capability, as MoveBase does through Base, so that
a real robot's world can offer the same.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, Literal

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Articulation, Motion, MotionState
from godhs_bt.errors import DoorError
from godhs_bt.events import Recovery
from godhs_bt.params import Key, Param

from .follow import FollowMotion

_STATE = Key("state", "write", "{carrier, open} once it is done", default="{carrier_state}", log=True)


class _MoveCarrier(FollowMotion):
    """Drive a carrier's door or drawer to ``goal``; the shared body of OpenCarrier and CloseCarrier.

    Without a ``type_id`` it is not registered itself.
    """

    goal: ClassVar[Literal["open", "closed"]]
    keys: ClassVar[tuple[Key, ...]] = (_STATE,)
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
    blocks the door or drawer before that, or the world has no such carrier; the try (``at``, the
    pose the base opened it from, and the reason) is appended to ``tries`` for
    :class:`OpeningFailed`. Interrupted, it stops the joint where it is.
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
        Param("at", None, "the CH pose [x, y, theta] the base opens it from, kept with a failed try",
              default=None),
    )  # fmt: skip
    keys = (
        _STATE,
        Key("tries", "readwrite", "the failed tries to open it so far, [{carrier, at, reason}]; a "
            "failure appends its own", default="{door_tries}"),
    )  # fmt: skip

    def update(self) -> Status:
        status = super().update()
        assert self.motion is not None
        if status != Status.FAILURE:
            return status
        joint = self.capability(Articulation).carrier_state(self.p.carrier)
        refused = self.motion.state is MotionState.REFUSED
        if refused or not (joint.open_position > 0 and joint.position >= self.p.enough * joint.open_position):
            tries = self.read("tries", None) or []
            try_ = {"carrier": self.p.carrier, "at": self.p.at, "reason": self.feedback_message}
            self.write("tries", [*tries, try_])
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


class OpeningFailed(Behaviour):
    """FAILURE, always, naming the carrier, each pose its door or drawer was tried from and what
    stopped it there: the last child of a selector whose others are the tries (OpenCarrier from
    one pose after another), so that the search goes on to its next feature saying why this one
    was given up.

    A pose of ``poses`` with no try in ``tries`` is one the base did not reach (its drive failed,
    with its own error). The failure is an error of cause ``door_not_opened``.
    """

    type_id = "OpeningFailed"
    params = (
        Param("carrier", str, "the carrier whose door or drawer did not open (as the message names it)"),
        Param("poses", list, "the poses it was to be opened from, [{id, ch}] or [[x, y, theta]]"),
    )
    keys = (
        Key(
            "tries", "read", "the failed tries, [{carrier, at, reason}] (OpenCarrier)", default="{door_tries}"
        ),
    )

    def update(self) -> Status:
        raise DoorError(opening_failure(self.p.carrier, self.p.poses, self.read("tries", None) or []))


def opening_failure(carrier: str, poses: list[Any], tries: list[dict[str, Any]]) -> str:
    """What :class:`OpeningFailed` says: each pose and what stopped the door or drawer there."""
    if not poses:
        return f"{carrier}: no pose to open it from (the plan of its closed front has none)"
    parts = []
    for pose in poses:
        ch = pose.get("ch") if isinstance(pose, dict) else pose
        reasons = [str(t.get("reason")) for t in tries if _same_pose(t.get("at"), ch)]
        parts.append(f"from {_pose_text(ch)}: {'; '.join(reasons) or 'the base did not get there'}")
    tried = "the one pose" if len(poses) == 1 else f"any of the {len(poses)} poses"
    return f"{carrier} did not open from {tried} tried: " + "; ".join(parts)


def _same_pose(a: Any, b: Any) -> bool:
    # The try's pose is the very pose handed to OpenCarrier, read from the same list: equal values.
    return isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)) and list(a) == list(b)


def _pose_text(pose: Any) -> str:
    try:
        x, y, theta = (float(v) for v in pose)
    except (TypeError, ValueError):
        return repr(pose)
    return f"({x:.2f}, {y:.2f}, {math.degrees(theta):.0f} deg)"
