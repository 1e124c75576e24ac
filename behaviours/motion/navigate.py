"""Driving to the poses of an inspection plan: NavigateToCHPose (the base) and NavigateToEEPose (the arm).

NavigateToCHPose is an adapter round :class:`~godhs_bt.navigation.drive.CHDrive`, which does the
work (fold the arm, back off, step out, plan and drive the route, mark contacts, replan): the
behaviour starts it with the blackboard's floor map, cloud and contacts, steps it every tick,
writes back the map and the contacts it marked, reports its recoveries as ``recovery`` events
and its end as SUCCESS or FAILURE with the reason. NavigateToEEPose follows the arm's motion to
an EE pose's IK solution.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Arm, Articulation, Base, Motion
from godhs_bt.errors import GodhsError
from godhs_bt.events import Error, Recovery
from godhs_bt.navigation.trail import Trail
from godhs_bt.params import Key, Param

from ..planning.stage import CLOUD, REASON
from .follow import FollowMotion
from .recovery import CONTACTS, TRAIL

if TYPE_CHECKING:
    from godhs_bt.navigation.drive import CHDrive


class NavigateToCHPose(Behaviour):
    """Drive the base to a CH pose: arm folded home, a back off when needed, a step out, then a
    route on the floor map (:class:`~godhs_bt.navigation.drive.CHDrive`, which says how and
    which recoveries it makes; each is a ``recovery`` event).

    The contacts the drive marks (where the base touched what the map did not show) are written
    to ``{contacts}`` and the floor map, so that routes planned after keep off them. RUNNING while
    the arm or the base moves, SUCCESS at the pose (at once when already there), FAILURE with the
    reason when no route leads there or a motion is blocked or refused.
    """

    type_id = "NavigateToCHPose"
    params = (
        Param("pose", list, "the CH pose [x, y, theta] (m, m, rad)"),
        Param("depart_m", float, "the straight step out of the last pose, ahead (m)", default=0.4,
              minimum=0.0),
    )  # fmt: skip
    keys = (
        Key("floor", "readwrite", "the floor map (FloorMap); written with the contacts marked",
            default="{floor_map}", written_by="GetCarrierCloud or GetMappedCarrier"),
        CLOUD,
        CONTACTS,
        TRAIL,
        Key("stuck", "write", "whether the drive failed where the base stands (not at its goal): "
            "what a recovery node's condition reads", default="{base_stuck}"),
        REASON,
    )  # fmt: skip
    requires = (Base, Arm)
    drive: CHDrive | None = None

    def initialise(self) -> None:
        from godhs_bt.navigation.drive import CHDrive

        articulation = self.world if isinstance(self.world, Articulation) else None
        self.drive = CHDrive(
            self.capability(Base),
            self.capability(Arm),
            self.p.pose,
            self.read("floor"),
            self.read("cloud"),
            self.read("contacts", None) or [],
            depart_m=self.p.depart_m,
            caches=self.services.caches,
            articulation=articulation,
            trail=Trail.of(self.read("trail", None)),
        )

    def update(self) -> Status:
        from godhs_bt.navigation.drive import DriveState

        drive = self.drive
        assert drive is not None
        trail = drive.trail
        state = drive.step()
        if drive.trail is not trail:
            self.write("trail", drive.trail)
        for message in drive.take_recoveries():
            self.events.emit(Recovery(node=self.name, message=message))
        marked = drive.take_map()
        if marked is not None:
            floor, contacts = marked
            self.write("contacts", contacts)
            self.write("floor", floor)
        self.feedback_message = drive.feedback
        if state is not DriveState.RUNNING:
            self.write("stuck", drive.stuck)
        if state is DriveState.FAILED:
            self.write("reason", f"{self.name}: {drive.reason}")
            self.events.emit(Error(node=self.name, message=drive.reason, cause=drive.cause))
            return Status.FAILURE
        return Status.SUCCESS if state is DriveState.SUCCEEDED else Status.RUNNING

    def awaits(self) -> Callable[[], bool] | None:
        """The end of the drive's motion under way (:meth:`~godhs_bt.navigation.drive.CHDrive.awaits`)."""
        return self.drive.awaits() if self.drive is not None else None

    def terminate(self, new_status: Status) -> None:
        if self.drive is not None:
            if new_status == Status.INVALID:
                self.drive.stop()
            # The behaviour stays in the tree for the rest of the episode, one per CH pose: the
            # drive's floor map and cloud are let go of.
            self.drive = None


class NavigateToEEPose(FollowMotion):
    """Move the arm to an EE pose's IK solution (a joint trajectory): RUNNING, SUCCESS on arrival.

    FAILURE with the reason when the arm touches the scene or itself (it stops there) or the
    configuration is refused; an EE pose without a solution fails at once.
    """

    type_id = "NavigateToEEPose"
    params = (Param("joints", dict, "the IK solution {joint name: rad}"),)
    keys = (REASON,)
    requires = (Arm,)

    def start_motion(self) -> Motion:
        if not self.p.joints:
            raise GodhsError("this EE pose has no IK solution")
        return self.capability(Arm).move_arm(dict(self.p.joints))

    def finish(self) -> str:
        return "at the EE pose"

    def update(self) -> Status:
        status = super().update()
        if status == Status.FAILURE:
            self.write("reason", f"{self.name}: {self.feedback_message}")
        return status

    def stop_motion(self) -> None:
        self.capability(Arm).stop_arm()


__all__ = ["NavigateToCHPose", "NavigateToEEPose"]
