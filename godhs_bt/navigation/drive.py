"""The drive to a CH pose: arm folded home, a back off when needed, a step out, then a route.

:class:`CHDrive` is the work NavigateToCHPose starts and steps each tick: it asks the world for
one motion at a time through the :class:`~godhs_bt.capabilities.Base` and
:class:`~godhs_bt.capabilities.Arm` capabilities and, when a motion ends, decides the next from
how it ended. The base first steps ``depart_m`` forward (away from the carrier its arm faced),
then follows :func:`~godhs_bt.navigation.routes.ch_route`: holding its heading to a place where
it can turn in place, turning there, and holding the CH pose's heading to it. A base that holds
its heading is planned for exactly, as its rectangle and the folded arm's overhang past its rear
(:func:`~godhs_bt.navigation.space.drive_space`); turning sweeps both round, which only the place
chosen for it leaves room for. The depart step is left out where
:func:`~godhs_bt.navigation.poses.depart_pose` finds no room for it on the floor map, or the world
refuses it (something in front). The route's corners are driven one straight motion each.

Recoveries, each reported with why (:attr:`CHDrive.recoveries`), so that one contact does not
fail every route planned after it:

* the arm cannot fold (it touches what it inspected): the base steps ``depart_m`` ahead, away
  from it, where the floor map has room, and the arm folds again;
* the base stands where the floor map has no room for it (it stopped against something, or a
  contact was marked there): it backs off in a straight line to the nearest pose at its heading
  that is free (:func:`~godhs_bt.navigation.poses.free_pose`), before it plans;
* a motion is blocked: the base backs off :data:`BACKOFF_STEP_M` the way it came, and the cells
  before its leading side are marked occupied in the contacts and the floor map
  (:func:`~godhs_bt.navigation.contacts.mark_contacts`), so that routes planned after keep off
  what the map did not show (a door left open, furniture the LiDAR saw only in part). The drive
  then fails with the reason;
* a leg of the route is refused (its end would put the base into something the map does not
  show): the leading side of the base's outline there is marked the same way and the route
  planned again from where the base stands, up to :data:`MAX_REPLANS` times;
* no route leads there on the map with the contacts marked, but one does without them (a contact
  at a doorway's jamb closed the doorway on the map): the contacts are forgotten, reported as a
  recovery, and the base drives that route.

What the drive cannot mend itself, a tree's ``recovery`` node may (:mod:`godhs_bt.bt.recovery`):
the drive says whether its failure lies where the base stands (:attr:`CHDrive.stuck`), and keeps
the base's trail (:mod:`~godhs_bt.navigation.trail`), every motion it drove, which a recovery
retraces.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from godhs_bt.capabilities import MotionState, motion_end
from godhs_bt.errors import GodhsError
from godhs_bt.mapping.paths import GoalBlockedError
from godhs_bt.planning.clouds import opened_cloud
from godhs_bt.vocabulary import FailureCause

from .contacts import CONTACT_SPAN_M, contact_points, mark_contacts
from .poses import BACKOFF_M, depart_pose, free_pose
from .routes import AT_POSE_M, AT_POSE_RAD, Leg, ch_route, route_planners
from .space import Point, Pose, PoseLike
from .trail import Trail

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from godhs_bt.caches import Caches
    from godhs_bt.capabilities import Arm, Articulation, Base, FloorMap, Motion
    from godhs_bt.planning.inspection import CarrierCloud

# How often a route a leg of which the world refused is planned again, the leg marked [count].
MAX_REPLANS = 2
# The step back after a blocked motion [m]: off the contact, two cells of the floor map.
BACKOFF_STEP_M = 0.1
# A door or drawer opened less than this is shut [rad or m].
SHUT_POSITION = 0.02


class Phase(enum.Enum):
    """What the motion under way is for; its value names it in feedback and reasons."""

    ARM = "arm"  # the arm folding home
    UNFOLD = "unfold"  # the base's step ahead after the arm could not fold; the arm folds again after it
    FREE = "free"  # the base backing off to where the floor map has room for it
    DEPART = "depart"  # the step out of the last pose
    ROUTE = "route"  # a leg of the route
    BACK_OFF = "back off"  # the step back after a blocked motion; the drive then fails


class DriveState(enum.Enum):
    """Where a drive stands."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


@runtime_checkable
class Touching(Protocol):
    """A motion that says where the base touched what stopped it (the pybullet world's does)."""

    @property
    def contacts_m(self) -> Sequence[Sequence[float]]:
        """(x, y) points on the base where it touched [m]; none when it touched nothing."""
        ...


class CHDrive:
    """The drive of the base to the CH pose ``goal`` (see the module docstring): created, then
    :meth:`step` each tick until :attr:`state` is no longer RUNNING.

    Args:
        base: the world's base.
        arm: the world's arm.
        goal: the CH pose (x [m], y [m], yaw [rad]).
        floor: the floor map the routes are planned on.
        cloud: the carrier's cloud (the routes keep off its footprint).
        contacts: (x, y) points where the base touched what the map did not show, so far [m].
        depart_m: the straight step out of the last pose, ahead [m].
        caches: the session's caches (routes, planners, the robot model).
        articulation: the world's doors and drawers, when it has them: a cloud planned shut whose
            door the world has open is drawn open (:func:`~godhs_bt.planning.clouds.opened_cloud`).
        trail: the base's trail so far (:mod:`~godhs_bt.navigation.trail`), extended by every
            motion of the base the drive makes.

    Attributes:
        state: running, succeeded or failed.
        feedback: what the drive is doing, or where it ended.
        reason: why it failed ("" otherwise).
        stuck: whether the failure may lie where the base stands (a start without room, no way
            from it, a motion blocked or refused), which moving the base may mend; False when it
            lies at the goal (a CH pose the map has no room for) or the drive did not fail.
        cause: the kind of that failure (a route not planned, a motion the world refused).
        floor: the floor map, with the contacts marked since.
        contacts: the contacts, with those marked since.
        trail: the base's trail, with the motions driven since.
        motion: the motion under way (None: none was needed).
    """

    def __init__(
        self,
        base: Base,
        arm: Arm,
        goal: PoseLike,
        floor: FloorMap,
        cloud: CarrierCloud,
        contacts: Sequence[Sequence[float]] = (),
        *,
        depart_m: float,
        caches: Caches,
        articulation: Articulation | None = None,
        trail: Trail | None = None,
    ) -> None:
        self.base, self.arm, self.articulation, self.caches = base, arm, articulation, caches
        self.trail = trail or Trail()
        self._motion_from: Pose | None = None
        tx, ty, tyaw = (float(v) for v in goal)
        self.goal: Pose = (tx, ty, tyaw)
        self.floor, self.cloud = floor, cloud
        self.contacts: list[Sequence[float]] = list(contacts)
        self.depart_m = depart_m
        self.state = DriveState.RUNNING
        self.feedback = ""
        self.reason = ""
        self.cause: FailureCause = "no_route"
        self.stuck = False
        self.motion: Motion | None = None
        self._recoveries: list[str] = []
        self._map_changed = False
        self._phases: list[Phase] = []
        self._legs: list[Leg] = []
        self._arm_recovered = False
        self._leg_from: Pose | None = None
        self._leg_target: Pose = (0.0, 0.0, 0.0)
        self._replans = 0
        self._failure = ""
        self._opened: tuple[tuple[int, float], CarrierCloud] | None = None
        x, y, yaw = base.base_pose()
        if math.hypot(tx - x, ty - y) > AT_POSE_M or abs(math.remainder(tyaw - yaw, math.tau)) > AT_POSE_RAD:
            self._phases = [Phase.ARM, Phase.FREE, Phase.DEPART, Phase.ROUTE]
            self.motion = arm.move_arm("home")

    @property
    def phase(self) -> Phase | None:
        """What the motion under way is for (None once done)."""
        return self._phases[0] if self._phases else None

    def take_recoveries(self) -> list[str]:
        """The recoveries since the last call, in order, each saying what went wrong and what now."""
        recoveries, self._recoveries = self._recoveries, []
        return recoveries

    def take_map(self) -> tuple[FloorMap, list[Sequence[float]]] | None:
        """The floor map and the contacts when they changed since the last call, else None."""
        if not self._map_changed:
            return None
        self._map_changed = False
        return self.floor, self.contacts

    def stop(self) -> None:
        """Stop the base and the arm where they are, when a motion is under way."""
        if self.motion is not None and not self.motion.state.done:
            self.base.stop_base()
            self.arm.stop_arm()

    def step(self) -> DriveState:
        """Look at the motion under way; when it has ended, start the next one (or end the drive)."""
        while self.state is DriveState.RUNNING and self._advance():
            pass
        return self.state

    def awaits(self) -> Callable[[], bool] | None:
        """While a motion of the drive runs, the test of its end: until then :meth:`step` only
        updates the feedback. None when the drive is done or about to decide."""
        if self.state is not DriveState.RUNNING or not self._phases:
            return None
        return motion_end(self.motion)

    def _advance(self) -> bool:
        """One decision on the motion under way: whether to look again (a motion ended and the
        next one was started, or none was needed), not while it runs or once the drive is done."""
        if not self._phases:
            x, y, yaw = self.base.base_pose()
            self.feedback = f"at ({x:.2f}, {y:.2f}, {yaw:.2f})"
            self.state = DriveState.SUCCEEDED
            return False
        motion = self.motion
        assert motion is not None
        phase = self._phases[0]
        if motion.state is MotionState.RUNNING:
            self.feedback = f"{phase.value}: {motion.feedback}"
            return False
        x, y, yaw = self.base.base_pose()
        if phase is not Phase.ARM and self._motion_from is not None:
            # Ended where it ended (arrived, stopped, blocked): the straight way there was swept.
            self.trail = self.trail.moved(self._motion_from, (x, y, yaw))
            self._motion_from = None
        state = motion.state
        if phase is Phase.BACK_OFF:
            # The step back after a blocked motion: the drive fails with that reason.
            if state is not MotionState.SUCCEEDED:
                return self._fail(f"{self._failure}; backing off failed too: {motion.reason}")
            return self._fail(f"{self._failure}; backed off {BACKOFF_STEP_M:g} m")
        if phase is Phase.ARM and state is not MotionState.SUCCEEDED and not self._arm_recovered:
            self._step_ahead_to_fold(motion, (x, y, yaw))
            return True
        if phase is Phase.UNFOLD:
            # Whether or not the step ahead succeeded, the arm tries to fold once more.
            self._phases.pop(0)
            self.motion = self.arm.move_arm("home")
            return True
        optional = phase in (Phase.DEPART, Phase.FREE) and state is MotionState.REFUSED
        if state is MotionState.REFUSED and phase is Phase.ROUTE and self._replans < MAX_REPLANS:
            self._replans += 1
            self._mark_refused(motion, (x, y))
            return True
        if state is not MotionState.SUCCEEDED and not optional:
            if state is MotionState.BLOCKED and self._leg_from is not None:
                self._back_off(motion, f"{phase.value}: {motion.reason}", (x, y, yaw))
                return True
            return self._fail(f"{phase.value}: {motion.reason}")
        if phase is Phase.ARM:
            self._phases.pop(0)
            if self._back_off_to_room((x, y, yaw)):
                return True
            phase = self._phases[0]
        if phase is Phase.FREE:
            self._phases.pop(0)
            # Decided on the floor map as route_distances decides it, so that the tour's lengths
            # are what the base drives.
            self._move(depart_pose(self.floor, self._cloud(), (x, y, yaw), self.depart_m, caches=self.caches))
            return True
        if phase is Phase.DEPART:
            self._phases.pop(0)
            if not self._plan((x, y, yaw)):
                return False
        if not self._legs:
            self._phases.pop(0)
            return True
        waypoints, target = self._legs.pop(0)
        self._move(target, waypoints)
        return True

    def _step_ahead_to_fold(self, motion: Motion, here: Pose) -> None:
        """The arm could not fold: step the base ahead, away from what it touches, to fold again."""
        x, y, yaw = here
        self._arm_recovered = True
        cloud = self._cloud()
        steps = (
            depart_pose(self.floor, cloud, here, d, caches=self.caches)
            for d in (self.depart_m, BACKOFF_STEP_M)
        )
        # Where the floor map has no room ahead (the carrier it inspected is not the one the map
        # holds now), the short step all the same: the world stops it on contact.
        ahead = (x + BACKOFF_STEP_M * math.cos(yaw), y + BACKOFF_STEP_M * math.sin(yaw), yaw)
        step = next((s for s in steps if s != here), ahead)
        self._recover(
            f"the arm cannot fold ({motion.reason}): stepping the base "
            f"{math.dist(step[:2], (x, y)):.2f} m ahead, away from it, to fold again"
        )
        self._phases[:0] = [Phase.UNFOLD]
        self._motion_from = here
        self.motion = self.base.move_base(step)

    def _back_off_to_room(self, here: Pose) -> bool:
        """Back off to the nearest pose with room on the floor map, when the base has none where it
        stands; whether it now does."""
        x, y, _ = here
        cloud = self._cloud()
        planners = route_planners(self.floor, cloud, self.caches)
        target = free_pose(self.floor, cloud, here, planners=planners, caches=self.caches)
        if target is None:
            self._recover(
                f"the base at ({x:.2f}, {y:.2f}) has no room on the floor map and no free pose "
                f"lies within {BACKOFF_M:g} m: planning from where it stands"
            )
        elif target != here:
            self._recover(
                f"the base at ({x:.2f}, {y:.2f}) has no room on the floor map (it stopped against "
                f"something): backing off {math.dist(target[:2], (x, y)):.2f} m to "
                f"({target[0]:.2f}, {target[1]:.2f}) before planning"
            )
            self._move(target)
            return True
        return False

    def _plan(self, here: Pose) -> bool:
        """Plan the route from ``here``; whether there is one (else the drive failed)."""
        cloud = self._cloud()
        try:
            self._legs = ch_route(
                self.floor,
                cloud,
                here,
                self.goal,
                route_planners(self.floor, cloud, self.caches),
                caches=self.caches,
            )
        except GodhsError as exc:
            legs = self._route_unmarked(cloud, here)
            if legs is None:
                # A CH pose with no room for the base is the goal's fault: moving the base does
                # not give it room. Any other failure may lie where the base stands.
                self._fail(f"no route to the CH pose: {exc}", stuck=not isinstance(exc, GoalBlockedError))
                return False
            self._legs = legs
            self._recover(
                f"no route on the floor map with the contacts marked so far ({exc}): they close "
                "the way, so they are forgotten and the route is planned on the map without them"
            )
        return True

    def _cloud(self) -> CarrierCloud:
        """The carrier's cloud as the world stands now. A cloud planned with the carrier shut
        (it has a sweep, which routes may cross) while its door or drawer stands open, left so
        by a plan that failed after it opened it, gets the door where it stands: else the
        routes cross the open door and the base runs into it."""
        cloud, box = self.cloud, self.cloud.box
        if cloud.sweep is None or box is None or not box.opening or self.articulation is None:
            return cloud
        handle = self.articulation.articulated_at(float(box.center_xy[0]), float(box.center_xy[1]))
        if handle is None:
            return cloud
        position = float(self.articulation.carrier_state(handle).position)
        if abs(position) < SHUT_POSITION:
            return cloud
        key = (id(cloud), round(position, 3))
        if self._opened is None or self._opened[0] != key:
            self._opened = (key, opened_cloud(cloud, position))
        return self._opened[1]

    def _move(self, target: Pose, waypoints: Sequence[Point] = ()) -> None:
        self._leg_from = self._motion_from = self.base.base_pose()
        self._leg_target = (float(target[0]), float(target[1]), float(target[2]))
        self.motion = self.base.move_base(target, waypoints)

    def _route_unmarked(self, cloud: CarrierCloud, start: Pose) -> list[Leg] | None:
        """The route on the floor map without the contacts marked on it, which then replaces the
        map and the contacts (they are forgotten); None when there were none or it has no route
        either. A contact at a doorway's jamb, marked a cell or two into the opening, can close
        the doorway on the map for good, and with it every room behind."""
        unmarked = self.floor.unmarked
        if unmarked is None:
            return None
        try:
            legs = ch_route(
                unmarked,
                cloud,
                start,
                self.goal,
                route_planners(unmarked, cloud, self.caches),
                caches=self.caches,
            )
        except GodhsError:
            return None
        self.floor, self.contacts, self._map_changed = unmarked, [], True
        return legs

    def _mark_refused(self, motion: Motion, here: Point) -> None:
        """A leg the world refused (its end puts the base into something the map does not show,
        low furniture the LiDAR passes over): the leading side of the base's outline there is
        marked like a contact, and the route is planned again from here on the marked map."""
        tx, ty, tyaw = self._leg_target
        heading = math.atan2(ty - here[1], tx - here[0]) if math.dist((tx, ty), here) > 1e-6 else tyaw
        self._mark(contact_points((tx, ty, tyaw), heading, depth_m=0.0, caches=self.caches))
        self._recover(
            f"route: {motion.reason}: marked the refused leg's leading side on the floor map, "
            f"planning again ({self._replans} of {MAX_REPLANS})"
        )
        self._phases = [Phase.DEPART, Phase.ROUTE]
        self._legs = []

    def _mark(self, points: ArrayLike) -> None:
        """Add ``points`` (N x 2 [m]) to the contacts and mark them occupied on the floor map."""
        marked = [[round(float(px), 3), round(float(py), 3)] for px, py in np.asarray(points)]
        self.contacts = [*self.contacts, *marked]
        self.floor = mark_contacts(self.floor, points)
        self._map_changed = True

    def _back_off(self, motion: Motion, reason: str, pose: Pose) -> None:
        """Mark the contact, step back away from it (the way the blocked motion came when the
        world does not say where it touched), then fail with ``reason``."""
        assert self._leg_from is not None
        x, y, yaw = pose
        fx, fy, _ = self._leg_from
        tx, ty, _ = self._leg_target
        travelled = math.hypot(x - fx, y - fy)
        said = motion.contacts_m if isinstance(motion, Touching) else ()
        touched = np.asarray(said, dtype=float).reshape(-1, 2)
        if len(touched):
            # The world says where the base touched: it backs away from there. The way it came
            # would be wrong for a corner that a turn swept into an open door, and a turn moves
            # the base's centre a little too.
            cx, cy = touched.mean(axis=0)
            heading = math.atan2(float(cy) - y, float(cx) - x)
        elif travelled < 1e-3:
            # Blocked at once: the way it was going is the motion's target.
            heading = math.atan2(ty - y, tx - x)
        else:
            heading = math.atan2(y - fy, x - fx)
        points = contact_points((x, y, yaw), heading, caches=self.caches)
        if len(touched):
            # The world says where the base touched: only the leading side there is marked, so a
            # corner that touched a door's jamb does not close the doorway on the map.
            gaps = np.linalg.norm(points[:, None, :] - touched[None, :, :], axis=2).min(axis=1)
            near = gaps <= CONTACT_SPAN_M
            points = points[near] if near.any() else points
        self._mark(points)
        back = (x - BACKOFF_STEP_M * math.cos(heading), y - BACKOFF_STEP_M * math.sin(heading), yaw)
        self._recover(
            f"{reason}: marked the contact on the floor map, backing off {BACKOFF_STEP_M:g} m to "
            f"({back[0]:.2f}, {back[1]:.2f})"
        )
        self._failure = reason
        self._phases = [Phase.BACK_OFF]
        self._leg_from = None
        self._motion_from = pose
        self.motion = self.base.move_base(back)

    def _recover(self, message: str) -> None:
        self._recoveries.append(message)

    def _fail(self, reason: str, stuck: bool = True) -> bool:
        self.state = DriveState.FAILED
        self.reason = self.feedback = reason
        self.stuck = stuck
        return False


__all__ = ["BACKOFF_STEP_M", "MAX_REPLANS", "CHDrive", "DriveState", "Phase", "Touching"]
