"""DARKO's arm motion: synchronised joint-space trajectories, executed tick by tick, stopped on contact.

A motion goes in a straight line in joint space from where the arm is to the
target, on a minimum-jerk (quintic) profile shared by all joints, so they start
and arrive together. The joint that needs longest at its speed limit
(``max_joint_speed_radps * speed_scale``) sets the duration, rounded up to whole
ticks, so no joint is ever asked to go faster than its limit.

Each tick the controller sets every joint's position motor to the waypoint of
the end of that tick, with the motor's velocity capped at the speed that covers
the rest of the way to it in one tick. With a position gain of 1 the joint then
moves at that constant speed and reaches the waypoint as the tick ends: the
velocity cap shapes the motion, the profile shapes the caps. The motion has
succeeded when, after the last waypoint, every joint is within
``joint_tolerance_rad`` of its target; a joint that does not get there within
:data:`SETTLE_S` (pushed off its target) ends it as BLOCKED.

A target the arm cannot take (an unknown joint, a value beyond a joint's limits
from the URDF, a list of the wrong length) is refused: :meth:`Arm.move` returns
an :class:`ArmMotion` in state REFUSED with the reason, as the base does, and
the arm does not move. Nothing is raised, so a
behaviour fails with the reason like for any other ending.

Collisions are checked after every physics step while the arm moves, and the
arm stops where it is, in state COLLIDED, at the first one:

* with the scene: pybullet's contact points of the arm's links with any other
  body (obstacles by their name, the floor, carriers, ...), which the physics
  step has just computed;
* with itself: ``getClosestPoints`` between pairs of the robot's links. The
  robot is loaded without ``URDF_USE_SELF_COLLISION``, so pybullet simulates no
  self contacts (which would also make the links push each other apart); the
  query measures the pairs instead, and only the pairs that can touch by
  accident: links joined by a joint (the convex hulls of neighbouring Panda
  links overlap) and pairs already touching in the home configuration (the
  closed fingers) are left out, the rest is measured, about fifty queries of a
  few microseconds each per step.

Contacts already there when a motion starts (the arm stopped against a shelf)
are tolerated until the links part, go deeper or press harder, so that the arm
can move away from what it touched but not push on into it. There is no check
of the path before starting: pybullet has no cheap copy of the world to try the
configurations in, so collisions are found as they happen, within one physics
step.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from godhs_bt.capabilities import MotionState
from godhs_bt.errors import WorldError

from .physics import Physics
from .robot import Robot

# Peak speed of the quintic profile 10s^3 - 15s^4 + 6s^5 relative to the average speed.
QUINTIC_PEAK = 1.875
# A contact tolerated at the start of a motion ends the motion once it is this much deeper (the
# measure of self-contacts, which pybullet does not simulate) or presses this much harder (the
# measure of contacts with the scene, whose depth the physics keeps near zero). Holding still
# against something presses with next to nothing; pushing into it with hundreds of newtons.
DEEPER_SLACK_M = 0.002
HARDER_SLACK_N = 10.0
# After the last waypoint the joints have this long to come within tolerance, so a motion
# that cannot settle (a joint pushed off its target) ends instead of running for ever.
SETTLE_S = 2.0
# The arm's position motors: well above the Panda's joint torques, so gravity never bends the arm.
MOTOR_FORCE_NM = 200.0
NAMED_CONFIGURATIONS = ("home",)

# A contact: (arm link, other body, other body's link); the other body is the robot for a
# self-contact.
Contact = tuple[int, int, int]
# How a contact touches: (deepest distance [m], negative when penetrating; normal force [N]).
Touch = tuple[float, float]


@dataclass(frozen=True)
class JointTrajectory:
    """A straight line in joint space on a quintic profile, sampled at the end of each tick.

    Attributes:
        start_rad: the joint positions at the start, in the arm's joint order.
        goal_rad: the joint positions at the end.
        ticks: how many ticks it lasts (0 when start and goal are the same).
    """

    start_rad: np.ndarray
    goal_rad: np.ndarray
    ticks: int

    @classmethod
    def synchronised(
        cls, start_rad: np.ndarray, goal_rad: np.ndarray, max_speeds_radps: np.ndarray, tick_period_s: float
    ) -> JointTrajectory:
        """The trajectory whose slowest joint peaks at its speed limit, rounded up to whole ticks."""
        duration_s = QUINTIC_PEAK * float(np.max(np.abs(goal_rad - start_rad) / max_speeds_radps))
        return cls(start_rad, goal_rad, math.ceil(duration_s / tick_period_s))

    def waypoint(self, tick: int) -> np.ndarray:
        """The joint positions at the end of tick ``tick`` (counted from 1); the goal from the last on."""
        s = 1.0 if tick >= self.ticks else tick / self.ticks
        return self.start_rad + (self.goal_rad - self.start_rad) * (10 * s**3 - 15 * s**4 + 6 * s**5)


@dataclass
class ArmMotion:
    """The state of one arm motion.

    Attributes:
        target: the joint positions to reach by name [rad] (all 7; empty when refused).
        state: where the motion stands.
        reason: why it ended, when it did not succeed.
        feedback: the largest joint error left while it runs.
        trajectory: the planned trajectory (None when refused).
        ticks_done: the ticks whose waypoints have been commanded.
        tolerated: contacts there at the start, with the deepest distance [m] and the
            largest normal force [N] they may reach.
    """

    target: dict[str, float]
    state: MotionState = MotionState.RUNNING
    reason: str = ""
    feedback: str = ""
    trajectory: JointTrajectory | None = None
    ticks_done: int = 0
    tolerated: dict[Contact, Touch] = field(default_factory=dict)

    @property
    def done(self) -> bool:
        return self.state.done


class Arm:
    """The Panda of a :class:`~godhs_bt.sim.robot.Robot`: motions, motor commands, collision checks.

    Built once the robot is loaded and in its home configuration (the self-collision pairs
    are chosen there), and holds the arm there. :meth:`control` runs once per tick,
    :meth:`check_contacts` after every physics step and :meth:`report` after each tick.

    Args:
        physics: the physics handle (obstacles by name, the floor).
        robot: the robot whose arm it drives.
        tick_period_s: the time between two calls of :meth:`control` [s].
    """

    def __init__(self, physics: Physics, robot: Robot, tick_period_s: float) -> None:
        self.physics = physics
        self.robot = robot
        self.tick_period_s = tick_period_s
        p, c, body = physics.p, physics.client, robot.body
        arm = robot.config.arm
        self.config = arm
        self.joints = arm.joints
        self._indices = [robot.joint_index(name) for name in arm.joints]
        self.limits_rad: dict[str, tuple[float, float]] = {}
        for name, index in zip(arm.joints, self._indices, strict=True):
            info = p.getJointInfo(body, index, physicsClientId=c)
            self.limits_rad[name] = (float(info[8]), float(info[9]))
        self.max_speeds_radps = np.array(arm.max_joint_speed_radps) * arm.speed_scale
        # A joint whose waypoint stays put may still correct a tolerance's worth of drift per tick.
        self._min_speeds_radps = np.minimum(self.max_speeds_radps, arm.joint_tolerance_rad / tick_period_s)
        self.link_names = {index: name for name, index in robot.links.items()}
        parents = {
            index: int(p.getJointInfo(body, index, physicsClientId=c)[16]) for index in robot.links.values()
        }
        # The links the arm's joints move: the first arm joint's link and everything below it.
        self.arm_links = {index for index in parents if self._indices[0] in _ancestry(index, parents)}
        self.self_pairs = self._self_collision_pairs(parents)
        self._self_links = sorted({link for pair in self.self_pairs for link in pair})
        # Each pair's two links as rows of the links' boxes, to test every pair's boxes at once.
        row = {link: i for i, link in enumerate(self._self_links)}
        self._pair_rows = np.array(
            [[row[a] for a, _ in self.self_pairs], [row[b] for _, b in self.self_pairs]], dtype=int
        ).reshape(2, -1)
        self.motion: ArmMotion | None = None
        self.hold(arm.home)

    # -- requests --------------------------------------------------------------------------------

    def positions_rad(self) -> np.ndarray:
        """The joint positions in the arm's joint order [rad]."""
        p, c, body = self.physics.p, self.physics.client, self.robot.body
        return np.array([p.getJointState(body, index, physicsClientId=c)[0] for index in self._indices])

    def move(self, target: Mapping[str, Any] | Sequence[Any] | str) -> ArmMotion:
        """Start a motion to ``target``, or refuse it with the reason (see the module docstring).

        Args:
            target: joint name -> rad (joints left out keep their position), a list of one
                position per joint in the arm's order, or a named configuration ("home").
        """
        current = self.positions_rad()
        if self.motion is not None and not self.motion.done:
            self.motion.state, self.motion.reason = MotionState.STOPPED, "replaced by a new arm motion"
        try:
            goal = self.resolve(target, current)
        except WorldError as exc:
            self.motion = ArmMotion(target={}, state=MotionState.REFUSED, reason=str(exc))
            self.hold(list(current))
            return self.motion
        trajectory = JointTrajectory.synchronised(current, goal, self.max_speeds_radps, self.tick_period_s)
        self.motion = ArmMotion(
            target=dict(zip(self.joints, (float(v) for v in goal), strict=True)),
            trajectory=trajectory,
            tolerated={
                contact: (distance_m - DEEPER_SLACK_M, force_n + HARDER_SLACK_N)
                for contact, (distance_m, force_n) in self.contacts().items()
            },
        )
        self.report()
        return self.motion

    def stop(self) -> None:
        """Stop the arm where it is."""
        motion = self.motion
        if motion is not None and not motion.done:
            motion.state, motion.reason = MotionState.STOPPED, "stopped on request"
        self.hold(list(self.positions_rad()))

    def hold(self, positions: Sequence[float]) -> None:
        """Hold the joints at ``positions`` (the arm's joint order) [rad], each at its full speed."""
        p = self.physics.p
        for index, target, speed in zip(
            self._indices, positions, self.config.max_joint_speed_radps, strict=True
        ):
            p.setJointMotorControl2(
                self.robot.body, index, p.POSITION_CONTROL, targetPosition=target,
                maxVelocity=speed, force=MOTOR_FORCE_NM, physicsClientId=self.physics.client,
            )  # fmt: skip

    def resolve(self, target: Mapping[str, Any] | Sequence[Any] | str, current_rad: np.ndarray) -> np.ndarray:
        """The goal positions in joint order for ``target``, the others kept at ``current_rad``.

        Raises:
            WorldError: naming the joint that is unknown, not a number or beyond its limits.
        """
        count = len(self.joints)
        if isinstance(target, str):
            if target not in NAMED_CONFIGURATIONS:
                raise WorldError(
                    f"the arm has no configuration named {target!r}", choices=NAMED_CONFIGURATIONS
                )
            values: dict[str, Any] = dict(zip(self.joints, self.config.home, strict=True))
        elif isinstance(target, Mapping):
            for name in target:
                if name not in self.joints:
                    raise WorldError(f"the arm has no joint {name!r}", choices=self.joints)
            values = dict(target)
        elif isinstance(target, Sequence):
            if len(target) != count:
                raise WorldError(
                    f"an arm target lists {count} joint positions ({', '.join(self.joints)}), "
                    f"got {len(target)}"
                )
            values = dict(zip(self.joints, target, strict=True))
        else:
            raise WorldError(
                f"an arm target is a list of {count} joint positions, a mapping joint name -> rad "
                f"or a configuration name ({', '.join(NAMED_CONFIGURATIONS)}), got {target!r}"
            )
        goal = current_rad.copy()
        for i, name in enumerate(self.joints):
            if name not in values:
                continue
            value = values[name]
            if not _is_finite_number(value):
                raise WorldError(f"{name} = {value!r} is not a joint position (a number in rad)")
            low, high = self.limits_rad[name]
            if not low <= value <= high:
                raise WorldError(
                    f"{name} = {value:g} rad is beyond its limits [{round(low, 4)}, {round(high, 4)}]"
                )
            goal[i] = float(value)
        return goal

    # -- the world's extension points --------------------------------------------------------

    def control(self) -> None:
        """Command this tick's waypoint, or end the motion: succeeded, or blocked when it does not settle."""
        motion = self.motion
        if motion is None or motion.done or motion.trajectory is None:
            return
        trajectory = motion.trajectory
        current = self.positions_rad()
        if motion.ticks_done >= trajectory.ticks:
            errors = np.abs(trajectory.goal_rad - current)
            if float(np.max(errors)) <= self.config.joint_tolerance_rad:
                motion.state = MotionState.SUCCEEDED
                # Held at full speed from now on: the last waypoint's speed cap is only a creep.
                self.hold(list(trajectory.goal_rad))
                return
            settling_s = (motion.ticks_done - trajectory.ticks) * self.tick_period_s
            if settling_s >= SETTLE_S:
                worst = int(np.argmax(errors))
                self.halt(
                    motion,
                    MotionState.BLOCKED,
                    f"{self.joints[worst]} did not settle: {errors[worst]:.3f} rad from its target "
                    f"{SETTLE_S:g} s after the trajectory ended",
                )
                return
        motion.ticks_done += 1
        self.follow(motion, current, trajectory.waypoint(motion.ticks_done))

    def follow(self, motion: ArmMotion, current_rad: np.ndarray, waypoint_rad: np.ndarray) -> None:
        """Command the motors to reach ``waypoint_rad`` from ``current_rad`` as this tick ends."""
        speeds = np.clip(
            np.abs(waypoint_rad - current_rad) / self.tick_period_s,
            self._min_speeds_radps,
            self.max_speeds_radps,
        )
        p, c = self.physics.p, self.physics.client
        for index, position, speed in zip(self._indices, waypoint_rad, speeds, strict=True):
            p.setJointMotorControl2(
                self.robot.body, index, p.POSITION_CONTROL, targetPosition=float(position),
                maxVelocity=float(speed), positionGain=1.0, force=MOTOR_FORCE_NM, physicsClientId=c,
            )  # fmt: skip

    def check_contacts(self) -> None:
        """Stop a running motion at the first contact that was not there at its start, or got worse."""
        motion = self.motion
        if motion is None or motion.done:
            return
        self.judge(motion, self.contacts())

    def judge(self, motion: ArmMotion, contacts: Mapping[Contact, Touch]) -> None:
        """Stop ``motion`` at a new or worse contact of ``contacts``; else follow the tolerated ones."""
        collision = self.new_contact(motion, contacts)
        if collision is not None:
            self.halt(motion, MotionState.COLLIDED, self.describe(collision))
            return
        for contact in [c for c in motion.tolerated if c not in contacts]:
            del motion.tolerated[contact]  # parted: touching again is a new contact
        for contact, (distance_m, force_n) in contacts.items():
            allowed = motion.tolerated[contact]
            # Easing off: going back in is held to the lightest touch reached.
            motion.tolerated[contact] = (
                max(allowed[0], distance_m - DEEPER_SLACK_M),
                min(allowed[1], force_n + HARDER_SLACK_N),
            )

    @staticmethod
    def new_contact(motion: ArmMotion, contacts: Mapping[Contact, Touch]) -> Contact | None:
        """The first of ``contacts`` that was not there at the motion's start or got worse, or None."""
        for contact, (distance_m, force_n) in contacts.items():
            allowed = motion.tolerated.get(contact)
            if allowed is None or distance_m < allowed[0] or force_n > allowed[1]:
                return contact
        return None

    def report(self) -> None:
        """Update a running motion's feedback: the joint furthest from its target, and how far."""
        motion = self.motion
        if motion is None or motion.done:
            return
        current = dict(zip(self.joints, self.positions_rad(), strict=True))
        name, error_rad = max(
            ((name, abs(value - current[name])) for name, value in motion.target.items()),
            key=lambda item: item[1],
        )
        motion.feedback = f"{error_rad:.3f} rad to go ({name})"

    # -- helpers -----------------------------------------------------------------------------

    def describe(self, contact: Contact) -> str:
        """A contact in words: "panda_link7 touches the shelf", "self-collision: ..."."""
        link, body, other_link = contact
        if body == self.robot.body:
            return f"self-collision: {self.link_names[link]} touches {self.link_names[other_link]}"
        return f"{self.link_names[link]} touches {self._body_name(body)}"

    def _body_name(self, body: int) -> str:
        if body in self.physics.obstacles:
            return self.physics.obstacles[body]
        if body == self.physics.floor:
            return "the floor"
        name = self.physics.p.getBodyInfo(body, physicsClientId=self.physics.client)[1].decode()
        return f"body {body} ({name})"

    def halt(self, motion: ArmMotion, state: MotionState, reason: str) -> None:
        """End ``motion`` in ``state`` with ``reason`` and hold the arm where it is."""
        motion.state, motion.reason = state, reason
        self.hold(list(self.positions_rad()))

    def contacts(self) -> dict[Contact, Touch]:
        """The arm's contacts now: the scene's from the last physics step, the self-contacts measured."""
        p, c, robot = self.physics.p, self.physics.client, self.robot.body
        found: dict[Contact, Touch] = {}
        for point in p.getContactPoints(bodyA=robot, physicsClientId=c) or ():
            link, body, other_link, distance_m, force_n = point[3], point[2], point[4], point[8], point[9]
            if body != robot and link in self.arm_links:
                key = (link, body, other_link)
                deepest_m, total_n = found.get(key, (distance_m, 0.0))
                found[key] = (min(deepest_m, distance_m), total_n + force_n)
        # Only pairs whose bounding boxes (which pybullet grows by the collision margin) overlap
        # can touch: a few of the fifty or so, each measured at every check of every motion.
        if not self.self_pairs:
            return found
        boxes = np.array([p.getAABB(robot, link, physicsClientId=c) for link in self._self_links])
        first, second = boxes[self._pair_rows[0]], boxes[self._pair_rows[1]]
        apart = ((first[:, 0] > second[:, 1]) | (second[:, 0] > first[:, 1])).any(axis=1)
        for index in np.flatnonzero(~apart):
            a, b = self.self_pairs[index]
            points = p.getClosestPoints(robot, robot, 0.0, a, b, physicsClientId=c)
            if points:
                # The arm's link first, as in a contact with the scene.
                key = (a, robot, b) if a in self.arm_links else (b, robot, a)
                found[key] = (min(point[8] for point in points), 0.0)
        return found

    def _self_collision_pairs(self, parents: dict[int, int]) -> list[tuple[int, int]]:
        """The pairs of the robot's links to measure for self-collision (see the module docstring)."""
        p, c, robot = self.physics.p, self.physics.client, self.robot.body
        solid = [i for i in sorted(parents) if p.getCollisionShapeData(robot, i, physicsClientId=c)]

        def solid_parent(index: int) -> int | None:
            # Through links without collision geometry (panda_link8 between link7 and the hand).
            return next((a for a in _ancestry(index, parents)[1:] if a in solid), None)

        pairs = []
        for a, b in itertools.combinations(solid, 2):
            if a not in self.arm_links and b not in self.arm_links:
                continue  # the arm's joints never move these two against each other
            if solid_parent(a) == b or solid_parent(b) == a:
                continue
            if p.getClosestPoints(robot, robot, 0.0, a, b, physicsClientId=c):
                continue  # touching in the home configuration, by design
            pairs.append((a, b))
        return pairs


def _ancestry(index: int, parents: dict[int, int]) -> list[int]:
    """``index`` and its parent links up to the root (pybullet's -1, not included)."""
    chain = []
    while index != -1:
        chain.append(index)
        index = parents[index]
    return chain


def _is_finite_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
