"""The kinematic fidelity of the DARKO world: the robot follows its paths and stops on contact.

A search benchmark runs many episodes, and in the dynamic fidelity most of an episode's
wall time is the physics engine integrating the robot, a dozen steps per tick. Here nothing is
integrated. Each part is the dynamic part with the same controller (the base's speed and
acceleration profile, the arm's synchronised quintic trajectories, the carriers' joint
speed and stall rule) and only the carrying-out of a tick's command replaced: the joint
states are set to where the command takes them by the end of the tick, and pybullet's
collision detection (``performCollisionDetection``, then the contact points, without a
step) says what they touch there.

* The base: the controller's velocity (x, y in the world, yaw rate) over one tick. When the
  robot then touches an obstacle it drives into (the dynamic base's rule), the tick's motion
  is bisected to the first touching pose, where the base stops, blocked with the same reason.
* The arm: the tick's waypoint, with the configurations on the way checked no more than
  :data:`ARM_CHECK_RAD` apart (so a link cannot skip through a shelf board within a tick);
  at the first new contact (scene or self, as in the dynamic arm) the way is bisected and the
  arm stops touching, collided with the same description. Contact forces are zero here, so a
  contact there at the start of a motion is tolerated by its depth alone.
* A carrier's door (each leaf of a double door) or drawer: at most ``speed * tick_period_s``
  towards its goal, stopping where the moving link would press deeper into the robot or an
  obstacle; the dynamic controller's stall rule then ends the motion as blocked, naming what the
  link touches. The items lying in a drawer move with it, as friction carries them in the
  dynamic world.

Sensors, the clock (one tick period per advance) and the scene are those of the dynamic
world; the scene's items settle with the engine as there, then stay where they settled:
nothing else moves them (the base, for which items are no obstacles, passes them).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence

import numpy as np

from godhs_bt.capabilities import MotionState

from .arm import DEEPER_SLACK_M, Arm, ArmMotion, Contact
from .base import Base
from .carriers import JOINT, Carrier, Carriers
from .physics import Physics

# Halvings of a tick's motion that find where a contact begins: 0.1 m / 2^7 < 1 mm of the base,
# 0.05 rad / 2^7 < 0.4 mrad of an arm joint.
BISECTIONS = 7
# The largest joint step between two collision checks of the arm [rad]: about 4 cm at the hand.
ARM_CHECK_RAD = 0.05
# An item within this of a drawer's moving link lies in it, and moves with it [m]: items settle
# onto the drawer's floor with the engine, to within a millimetre.
RIDING_M = 0.005


class KinematicPhysics(Physics):
    """The physics handle of the kinematic fidelity: a step only updates the contacts."""

    def step(self) -> None:
        """Update the contacts and bounding boxes of the bodies where they are; nothing moves."""
        self.p.performCollisionDetection(physicsClientId=self.client)

    def tick(self, steps: int, after_step: Callable[[], None], moving: Iterable[int]) -> None:
        """One tick: the parts have moved in their controllers; bring the contacts up to date once.

        Nothing is integrated, so there are no physics steps to check after and no resting
        bodies to wake: ``steps``, ``after_step`` and ``moving`` are not needed.
        """
        self.step()


def _bisect(touches: Callable[[float], bool], free: float, hit: float) -> float:
    """The fraction of a motion, between a free one and a touching one, where touching begins."""
    for _ in range(BISECTIONS):
        middle = (free + hit) / 2
        if touches(middle):
            hit = middle
        else:
            free = middle
    return hit


class KinematicBase(Base):
    """The base of the kinematic fidelity: the controller's velocity is integrated, not motored."""

    def control(self) -> None:
        """Set this tick's velocity (the dynamic controller), then move by it, stopping at an obstacle."""
        super().control()
        motion = self.motion
        if motion is None or motion.done:
            return
        start = np.array(self.robot.joint_positions(self.limits.joints))
        step = motion.velocity * self.tick_period_s
        blocking: list[str] = []

        def touches(fraction: float) -> bool:
            self.robot.reset_joints(self.limits.joints, (start + step * fraction).tolist())
            self.physics.step()
            obstacle = self.driven_into(motion.velocity)
            if obstacle is not None:
                blocking[:] = [obstacle]
            return obstacle is not None

        if touches(1.0):
            # Stopped touching, as the dynamic base stops at the touch.
            touches(_bisect(touches, 0.0, 1.0))
            self.block(motion, blocking[0])

    def _drive(self, velocity: np.ndarray) -> None:
        """No motors: :meth:`control` moves the base."""


class KinematicArm(Arm):
    """The arm of the kinematic fidelity: each tick's waypoint is set, checked for contacts on the way."""

    def hold(self, positions: Sequence[float]) -> None:
        """No motors: the joints stay where they were set."""

    def follow(self, motion: ArmMotion, current_rad: np.ndarray, waypoint_rad: np.ndarray) -> None:
        """Move to ``waypoint_rad``, stopping at the first new contact on the way (module docstring)."""
        delta = waypoint_rad - current_rad
        checks = max(1, math.ceil(float(np.max(np.abs(delta))) / ARM_CHECK_RAD))
        found: list[Contact] = []

        def touches(fraction: float) -> bool:
            self.robot.reset_joints(self.joints, (current_rad + delta * fraction).tolist())
            self.physics.step()
            contacts = self.contacts()
            contact = self.new_contact(motion, contacts)
            if contact is None:
                self.judge(motion, contacts)
                return False
            found[:] = [contact]
            return True

        free = 0.0
        for check in range(1, checks + 1):
            fraction = check / checks
            if touches(fraction):
                touches(_bisect(touches, free, fraction))
                self.halt(motion, MotionState.COLLIDED, self.describe(found[0]))
                return
            free = fraction


class KinematicCarriers(Carriers):
    """The carriers of the kinematic fidelity: a door's leaves or a drawer are set, not motored, each tick."""

    def _command_joint(self, carrier: Carrier, joint: int, target: float) -> None:
        """Move the joint towards ``target`` by one tick at the carrier's speed, stopping where it presses."""
        p, c = self.physics.p, self.physics.client
        now = float(p.getJointState(carrier.body, joint, physicsClientId=c)[0])
        limit = carrier.speed * self.tick_period_s
        step = max(-limit, min(limit, target - now))
        if step == 0.0:
            return
        # A contact there already (an open door against a wall) may stay, but not get deeper.
        allowed = min(0.0, self._clearance(carrier, joint)) - DEEPER_SLACK_M

        riders = self._riders(carrier) if carrier.part == "drawer" else []
        before = p.getLinkState(carrier.body, joint, physicsClientId=c)[4] if riders else None

        def touches(fraction: float) -> bool:
            p.resetJointState(carrier.body, joint, now + step * fraction, physicsClientId=c)
            self.physics.step()
            return self._clearance(carrier, joint) < allowed

        if touches(1.0):
            touches(_bisect(touches, 0.0, 1.0))
        if before is not None:
            moved = np.subtract(p.getLinkState(carrier.body, joint, physicsClientId=c)[4], before)
            for body in riders:
                position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=c)
                p.resetBasePositionAndOrientation(
                    body, np.add(position, moved), orientation, physicsClientId=c
                )
            self.physics.step()

    def _riders(self, carrier: Carrier) -> list[int]:
        """The items lying in the carrier's drawer: those its moving link touches (see RIDING_M)."""
        p, c = self.physics.p, self.physics.client
        return [
            body
            for body in self.physics.labels
            if p.getClosestPoints(carrier.body, body, RIDING_M, linkIndexA=JOINT, physicsClientId=c)
        ]

    def _clearance(self, carrier: Carrier, joint: int) -> float:
        """The smallest distance of the joint's moving link to the robot or an obstacle [m], inf if
        none near."""
        p, c = self.physics.p, self.physics.client
        points = p.getContactPoints(bodyA=carrier.body, linkIndexA=joint, physicsClientId=c) or ()
        distances = [
            point[8]
            for point in points
            if point[2] == self.robot.body
            or (point[2] in self.physics.obstacles and point[2] != carrier.body)
        ]
        return min(distances, default=math.inf)
