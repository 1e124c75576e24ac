"""DARKO's omnidirectional base: motions toward (x, y, yaw) through waypoints, driven tick by tick.

The base is moved by velocity motors on its x, y and yaw joints, so contacts act on
it like on a real chassis: it cannot pass through a wall, it stops against it, and
the motion ends as blocked with the reason. A target whose footprint lies in an
obstacle or off the floor is refused before the base moves.

Each tick :meth:`Base.control` sets the velocity that brakes in time for what is
left of the path, within the speed and acceleration limits of darko.yaml;
:meth:`Base.check_contacts` runs after every physics step, since a base pushing
against a wall touches it only now and then.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from godhs_bt.capabilities import MotionState

from .physics import Physics, Ranges
from .robot import Robot

# Intermediate waypoints are passed within this distance at most (and within a tick's travel
# when slower); only the last needs the tolerance.
WAYPOINT_PASS_M = 0.15
# Ticks of full acceleration in which the base turns its course at a waypoint: the speed it
# takes a corner at. Taken at speed, a corner swings the base wide by what it travels while its
# velocity turns, and a path through a doorway leaves a few centimetres to either side.
CORNER_TICKS = 2
# The velocity motors' force limit [N]: enough for the chassis never to lag its commanded speed.
MOTOR_FORCE_N = 5000.0


@dataclass
class BaseMotion:
    """The state of one base motion.

    Attributes:
        waypoints: (x, y) points still to pass [m], the target's position last.
        target_yaw: the heading to reach at the target [rad].
        state: where the motion stands.
        reason: why it ended, when it did not succeed.
        feedback: the distance left to the target while it runs.
        velocity: the commanded (vx [m/s], vy [m/s], yaw rate [rad/s]).
        contacts_m: where on the base it touched what blocked it, (x, y) points [m]; none otherwise.
    """

    waypoints: list[tuple[float, float]]
    target_yaw: float
    state: MotionState = MotionState.RUNNING
    reason: str = ""
    feedback: str = ""
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    contacts_m: tuple[tuple[float, float], ...] = ()

    @property
    def done(self) -> bool:
        return self.state.done


def wrap_angle(angle: float) -> float:
    """``angle`` in [-pi, pi) [rad]."""
    return (angle + math.pi) % math.tau - math.pi


class Base:
    """The base of a :class:`~godhs_bt.sim.robot.Robot`: motions, motor commands, contact checks.

    Args:
        physics: the physics handle (obstacles by name).
        robot: the robot whose base joints it drives.
        floor_m: ((x_min, x_max), (y_min, y_max)) of the floor the base must stay on [m].
        tick_period_s: the time between two calls of :meth:`control` [s].
    """

    def __init__(self, physics: Physics, robot: Robot, floor_m: Ranges, tick_period_s: float) -> None:
        self.physics = physics
        self.robot = robot
        self.floor_m = floor_m
        self.tick_period_s = tick_period_s
        self.limits = robot.config.base
        self.motion: BaseMotion | None = None
        self._probe_body: int | None = None
        self._contacts_m: tuple[tuple[float, float], ...] = ()
        self._drive(np.zeros(3))

    def pose(self) -> tuple[float, float, float]:
        """The base's (x [m], y [m], yaw [rad]) in the world."""
        x, y, yaw = self.robot.joint_positions(self.limits.joints)
        return x, y, wrap_angle(yaw)

    def move(self, target: Sequence[float], path: Sequence[Sequence[float]] = ()) -> BaseMotion:
        """Start driving to ``target`` = (x, y, yaw) through the (x, y) waypoints of ``path``.

        A running motion is replaced (it ends as stopped); a target whose footprint overlaps
        an obstacle or leaves the floor is refused at once.
        """
        x, y, yaw = (float(v) for v in target)
        if self.motion is not None and not self.motion.done:
            self.motion.state, self.motion.reason = MotionState.STOPPED, "replaced by a new base motion"
        waypoints = [(float(px), float(py)) for px, py in path] + [(x, y)]
        motion = BaseMotion(waypoints=waypoints, target_yaw=wrap_angle(yaw))
        problem = self.footprint_problem(x, y, yaw)
        if problem is not None:
            motion.state, motion.reason = MotionState.REFUSED, f"the target ({x:.2f}, {y:.2f}) {problem}"
        self.motion = motion
        if motion.done:
            self._drive(np.zeros(3))
        self.report()
        return motion

    def stop(self) -> None:
        """Stop the base where it is."""
        if self.motion is not None and not self.motion.done:
            self.motion.state, self.motion.reason = MotionState.STOPPED, "stopped on request"
        self._drive(np.zeros(3))

    def footprint_problem(self, x: float, y: float, yaw: float) -> str | None:
        """What is wrong with the base's footprint at (x, y, yaw): off the floor or in an obstacle."""
        length, width = self.limits.footprint_m
        corners = [
            (x + dx * math.cos(yaw) - dy * math.sin(yaw), y + dx * math.sin(yaw) + dy * math.cos(yaw))
            for dx in (-length / 2, length / 2)
            for dy in (-width / 2, width / 2)
        ]
        xs, ys = [c[0] for c in corners], [c[1] for c in corners]
        (fx0, fx1), (fy0, fy1) = self.floor_m
        if min(xs) < fx0 or max(xs) > fx1 or min(ys) < fy0 or max(ys) > fy1:
            return "is outside the floor"
        overlapping = self.physics.p.getOverlappingObjects(
            [min(xs), min(ys), 0.05], [max(xs), max(ys), 0.6], physicsClientId=self.physics.client
        )
        obstacles = self.physics.obstacles
        candidates = {body for body, _link in overlapping or [] if body in obstacles}
        if not candidates:
            return None
        # The boxes' overlap is only a first test: a turned base's box, and a carrier's whose
        # door swings, are much larger than what they bound. The exact one is a probe of the
        # footprint's shape at the target.
        p, c = self.physics.p, self.physics.client
        probe = self._probe()
        p.resetBasePositionAndOrientation(
            probe, [x, y, 0.325], p.getQuaternionFromEuler([0.0, 0.0, yaw]), physicsClientId=c
        )
        try:
            for body in sorted(candidates):
                if p.getClosestPoints(probe, body, 0.0, physicsClientId=c):
                    return f"lies in {obstacles[body]}"
        finally:
            p.resetBasePositionAndOrientation(probe, [0.0, 0.0, -10.0], [0, 0, 0, 1], physicsClientId=c)
        return None

    def _probe(self) -> int:
        """A body of the footprint's shape (0.05 to 0.6 m high) colliding with nothing, below the floor."""
        if self._probe_body is None:
            p, c = self.physics.p, self.physics.client
            length, width = self.limits.footprint_m
            shape = p.createCollisionShape(
                p.GEOM_BOX, halfExtents=[length / 2, width / 2, 0.275], physicsClientId=c
            )
            body = int(p.createMultiBody(0, shape, -1, [0.0, 0.0, -10.0], physicsClientId=c))
            p.setCollisionFilterGroupMask(body, -1, 0, 0, physicsClientId=c)
            self._probe_body = body
        return self._probe_body

    # -- the world's extension points ------------------------------------------------------------

    def control(self) -> None:
        """Set this tick's velocity, or end the motion on arrival."""
        motion = self.motion
        if motion is None or motion.done:
            return
        base = self.limits
        dt = self.tick_period_s
        x, y, yaw = self.pose()
        # Waypoints already within reach are passed: within a tick's travel, so that a corner
        # taken slowly is taken where the path turns.
        travel = float(np.linalg.norm(motion.velocity[:2])) * dt
        passing = min(WAYPOINT_PASS_M, max(base.position_tolerance_m, travel))
        while len(motion.waypoints) > 1 and math.dist((x, y), motion.waypoints[0]) < passing:
            motion.waypoints.pop(0)
        gx, gy = motion.waypoints[0]
        distance = math.dist((x, y), (gx, gy))
        remaining = distance + sum(
            math.dist(a, b) for a, b in zip(motion.waypoints, motion.waypoints[1:], strict=False)
        )
        yaw_error = wrap_angle(motion.target_yaw - yaw)
        # Arrived: within tolerance, and slow enough to stop within one tick's deceleration.
        if (
            len(motion.waypoints) == 1
            and distance <= base.position_tolerance_m
            and abs(yaw_error) <= base.yaw_tolerance_rad
            and np.linalg.norm(motion.velocity[:2]) <= base.max_accel_mps2 * dt + 1e-9
            and abs(motion.velocity[2]) <= base.max_yaw_accel_radps2 * dt + 1e-9
        ):
            motion.state = MotionState.SUCCEEDED
            motion.velocity = np.zeros(3)
            self._drive(motion.velocity)
            return
        # The fastest speed from which braking one step of acceleration per tick still stops
        # within what is left of the path, within the speed limit.
        speed = min(
            base.max_speed_mps,
            _braking_speed(remaining, base.max_accel_mps2, dt),
            remaining / dt,
            _cornering_speed((x, y), motion.waypoints, base.max_accel_mps2, dt, passing),
        )
        direction = np.array([gx - x, gy - y]) / distance if distance > 1e-9 else np.zeros(2)
        turn = abs(yaw_error)
        yaw_speed = min(
            base.max_yaw_rate_radps, _braking_speed(turn, base.max_yaw_accel_radps2, dt), turn / dt
        )
        yaw_rate = math.copysign(yaw_speed, yaw_error)
        wanted = np.array([*(direction * speed), yaw_rate])
        change = wanted - motion.velocity
        limits = np.array([base.max_accel_mps2 * dt] * 2 + [base.max_yaw_accel_radps2 * dt])
        change[:2] = _steered(motion.velocity[:2], direction, speed, limits[0])
        change[2] = max(-limits[2], min(limits[2], change[2]))
        motion.velocity = motion.velocity + change
        self._drive(motion.velocity)

    def check_contacts(self) -> None:
        """End a running motion as blocked when the base drives into an obstacle."""
        motion = self.motion
        if motion is None or motion.done:
            return
        obstacle = self.driven_into(motion.velocity)
        if obstacle is not None:
            self.block(motion, obstacle)

    def driven_into(self, velocity: np.ndarray) -> str | None:
        """The name of an obstacle the robot touches and ``velocity`` drives into, or None."""
        p, c = self.physics.p, self.physics.client
        obstacles = self.physics.obstacles
        contacts = p.getContactPoints(bodyA=self.robot.body, physicsClientId=c) or []
        if not contacts:
            return None
        cx, cy, _ = self.pose()
        for contact in contacts:
            other, on_robot, normal_on_obstacle = contact[2], contact[5], contact[7]
            # Touching is blocked only when the base drives into the obstacle, so that a base
            # that stopped against a wall can back away from it. The velocity is the touching
            # point's: turning on the spot sweeps the corners and the folded arm round, and
            # into an open door as surely as driving does.
            vx = velocity[0] - velocity[2] * (on_robot[1] - cy)
            vy = velocity[1] + velocity[2] * (on_robot[0] - cx)
            into = vx * normal_on_obstacle[0] + vy * normal_on_obstacle[1]
            if other in obstacles and into < 0:
                # Every point of the touch with that obstacle: a side pressed flat on it touches
                # along its length, a corner at one point.
                self._contacts_m = tuple(
                    (float(point[5][0]), float(point[5][1]))
                    for point in p.getContactPoints(bodyA=self.robot.body, bodyB=other, physicsClientId=c)
                    or []
                )
                return obstacles[other]
        return None

    def block(self, motion: BaseMotion, obstacle: str) -> None:
        """End ``motion`` as blocked by ``obstacle`` and stop the base."""
        x, y, _ = self.pose()
        motion.state = MotionState.BLOCKED
        motion.reason = f"blocked by {obstacle} at ({x:.2f}, {y:.2f})"
        motion.contacts_m = self._contacts_m
        motion.velocity = np.zeros(3)
        self._drive(motion.velocity)

    def report(self) -> None:
        """Update a running motion's feedback: the straight-line distance left to its target."""
        motion = self.motion
        if motion is None or motion.done:
            return
        x, y, _ = self.pose()
        gx, gy = motion.waypoints[-1]
        motion.feedback = f"{math.hypot(gx - x, gy - y):.2f} m to ({gx:.2f}, {gy:.2f})"

    def _drive(self, velocity: np.ndarray) -> None:
        p = self.physics.p
        for name, v in zip(self.limits.joints, velocity, strict=True):
            p.setJointMotorControl2(
                self.robot.body, self.robot.joint_index(name), p.VELOCITY_CONTROL, targetVelocity=float(v),
                force=MOTOR_FORCE_N, physicsClientId=self.physics.client,
            )  # fmt: skip


def _steered(velocity: np.ndarray, direction: np.ndarray, speed: float, budget: float) -> np.ndarray:
    """This tick's change of the (x, y) velocity, at most ``budget`` long, toward ``speed`` along
    ``direction``: the part across the direction is taken out first, so that after a corner the
    base stops drifting out before it speeds up along the new course. No direction: a stop."""
    if not direction.any():
        size = float(np.linalg.norm(velocity))
        return np.asarray(-velocity if size <= budget else -velocity * (budget / size))
    along = float(velocity @ direction)
    across = velocity - along * direction
    size = float(np.linalg.norm(across))
    fix = -across if size <= budget else -across * (budget / size)
    left = math.sqrt(max(budget**2 - float(fix @ fix), 0.0))
    return np.asarray(fix + max(-left, min(left, speed - along)) * direction)


def _cornering_speed(
    position: tuple[float, float],
    waypoints: Sequence[tuple[float, float]],
    accel: float,
    dt: float,
    passing_m: float,
) -> float:
    """The fastest speed from which the base still slows, in time, to the speed it may turn its
    course at each waypoint ahead, by the time it passes it (``passing_m`` before it): at a turn
    of angle a, a velocity of speed v changes by 2 v sin(a / 2), which :data:`CORNER_TICKS` ticks
    of acceleration allow."""
    limit = math.inf
    travelled = -passing_m
    previous = position
    for here, after in itertools.pairwise(waypoints):
        travelled += math.dist(previous, here)
        incoming = math.atan2(here[1] - previous[1], here[0] - previous[0])
        outgoing = math.atan2(after[1] - here[1], after[0] - here[0])
        turn = abs(wrap_angle(outgoing - incoming))
        if turn > 1e-6:
            corner = CORNER_TICKS * accel * dt / (2 * math.sin(turn / 2))
            limit = min(limit, _braking_speed(max(travelled, 0.0), accel, dt, corner))
        previous = here
    return limit


def _braking_speed(distance: float, accel: float, dt: float, end_speed: float = 0.0) -> float:
    """The largest speed v with v*dt + (v - a*dt)*dt + ... <= distance while slowing to
    ``end_speed`` (discrete braking)."""
    half_step = accel * dt / 2 + end_speed
    return end_speed - half_step + math.sqrt(half_step**2 + 2 * accel * distance)
