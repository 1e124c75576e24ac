"""The pybullet world of DARKO: a floor with walls, the robot, and its base driven tick by tick.

A :class:`DarkoWorld` implements :class:`godhs_bt.world.World`. Each
:meth:`~DarkoWorld.advance` runs the controllers once and then steps the
physics ``tick_period_s / physics_step_s`` times (both from darko.yaml), so the
behaviour tree sees the robot move between ticks. It runs headless
(``pybullet.DIRECT``) unless ``gui`` is set, is deterministic for a given seed,
and :meth:`~DarkoWorld.close` releases the physics client, so tests can open and
close many worlds.

The base is moved by velocity motors on its x, y and yaw joints, so contacts act
on it like on a real chassis: it cannot pass through a wall, it stops against
it, and the motion ends with the reason. A target whose footprint lies in an
obstacle is refused before the base moves.

The arm (:mod:`godhs_bt.sim.arm`) follows synchronised, speed-limited joint-space
trajectories tick by tick, stops at the first contact with itself or the scene,
and refuses targets beyond its joints' limits.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from godhs_bt.deps import require
from godhs_bt.errors import WorldError
from godhs_bt.robot import RobotConfig, load_robot_config, pybullet_urdf

from . import carriers as articulated
from . import models, sensors
from .arm import MOTOR_FORCE_NM, Arm, ArmMotion
from .scene import Scene, resolve_scene_path
from .scene import load_scene as load_scene_file

# The flat of the GODHS paper spans x -6..12 m and y -6..6 m (18 m x 12 m).
DEFAULT_FLOOR_M = ((-6.0, 12.0), (-6.0, 6.0))
WALL_HEIGHT_M = 2.5
WALL_THICKNESS_M = 0.1
# Intermediate waypoints are passed within this distance; only the last needs the tolerance.
WAYPOINT_PASS_M = 0.15
_SETTINGS = ("robot", "gui", "floor_m", "walls", "start", "scene")


@dataclass
class BaseMotion:
    """The state of one base motion.

    Attributes:
        waypoints: (x, y) points still to pass, the target's position last.
        target_yaw: the heading to reach at the target [rad].
        state: "running", "arrived", "blocked", "refused" or "stopped".
        reason: why it ended, when it did not arrive.
    """

    waypoints: list[tuple[float, float]]
    target_yaw: float
    state: str = "running"
    reason: str = ""
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))

    @property
    def done(self) -> bool:
        return self.state != "running"


def wrap_angle(angle: float) -> float:
    """``angle`` in [-pi, pi)."""
    return (angle + math.pi) % math.tau - math.pi


class DarkoWorld:
    """DARKO in pybullet (see the module docstring).

    Args:
        config: the robot parameters.
        gui: open the pybullet window (OpenGL) instead of running headless.
        seed: seeds every random draw of the world (sensor noise).
        floor_m: ((x_min, x_max), (y_min, y_max)) of the floor [m].
        walls: surround the floor with walls.
        start: the base's initial (x, y, yaw) [m, m, rad].
    """

    # A collision-filter group bit of DARKO's alone (Bullet's own groups use the low bits).
    ROBOT_COLLISION_GROUP = 0x40

    def __init__(
        self,
        config: RobotConfig | None = None,
        gui: bool = False,
        seed: int = 0,
        floor_m: tuple[tuple[float, float], tuple[float, float]] = DEFAULT_FLOOR_M,
        walls: bool = True,
        start: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        self.p = require("pybullet")
        self.config = config or load_robot_config()
        self.rng = np.random.default_rng(seed)
        if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            # pybullet's window would end the whole process when there is no X server.
            raise WorldError("gui: true needs a display, and DISPLAY is not set: run headless or under Xvfb")
        self.client: int | None = self.p.connect(self.p.GUI if gui else self.p.DIRECT)
        self.gui = gui
        self._steps = 0
        self.obstacles: dict[int, str] = {}
        # Names of bodies that are not obstacles (a scene's items), for label_of.
        self.labels: dict[int, str] = {}
        self.outer_walls: list[int] = []
        self.scene_model: models.SceneModel | None = None
        p, c = self.p, self.client
        p.resetSimulation(physicsClientId=c)
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        p.setTimeStep(self.config.sim.physics_step_s, physicsClientId=c)
        self.floor_m = floor_m
        (x0, x1), (y0, y1) = floor_m
        self.floor = self._box(
            ((x0 + x1) / 2, (y0 + y1) / 2, -0.05), ((x1 - x0) / 2, (y1 - y0) / 2, 0.05), (0.85, 0.82, 0.75, 1)
        )
        if walls:
            self._add_walls(floor_m)
        self.robot = p.loadURDF(str(pybullet_urdf(self.config)), useFixedBase=True, physicsClientId=c)
        # The robot's own collision group, which it shares with nothing: contacts are unchanged, and
        # the LiDAR's rays leave it out with one mask instead of re-casting the rays that hit it.
        for link in range(-1, p.getNumJoints(self.robot, physicsClientId=c)):
            p.setCollisionFilterGroupMask(self.robot, link, self.ROBOT_COLLISION_GROUP, -1, physicsClientId=c)
        self.joints: dict[str, int] = {}
        self.links: dict[str, int] = {}
        for index in range(p.getNumJoints(self.robot, physicsClientId=c)):
            info = p.getJointInfo(self.robot, index, physicsClientId=c)
            self.joints[info[1].decode()] = index
            self.links[info[12].decode()] = index
        for name, value in zip(self.config.base.joints, start, strict=True):
            p.resetJointState(self.robot, self.joint_index(name), value, physicsClientId=c)
        for name, value in zip(self.config.arm.joints, self.config.arm.home, strict=True):
            p.resetJointState(self.robot, self.joint_index(name), value, physicsClientId=c)
        self._hold_arm(self.config.arm.home)
        self.base_motion: BaseMotion | None = None
        self._drive_base(np.zeros(3))
        # Motion controllers run once per tick before the physics steps; step checks after each
        # physics step. The robot's parts (arm, sensors, carriers) add theirs.
        self._controllers: list[Callable[[], None]] = [self._control_base]
        self._step_checks: list[Callable[[], None]] = [self._check_base_contacts]
        self.arm = Arm(self)
        self._controllers.append(self.arm.control)
        self._step_checks.append(self.arm.check_contacts)
        self.carriers: dict[str, articulated.Carrier] = {}
        self._controllers.append(self._drive_carriers)

    @classmethod
    def from_config(cls, settings: Mapping[str, Any], seed: int = 0) -> DarkoWorld:
        """Build from a spec's ``world`` settings (``type: darko``); WorldError names a bad one."""
        for key in settings:
            if key not in _SETTINGS:
                raise WorldError(f"darko world has no setting {key!r}", choices=_SETTINGS)
        robot = settings.get("robot")
        config = load_robot_config(robot) if robot is not None else None
        gui = settings.get("gui", False)
        if not isinstance(gui, bool):
            raise WorldError(f"darko world: 'gui' must be true or false, got {gui!r}")
        walls = settings.get("walls", True)
        if not isinstance(walls, bool):
            raise WorldError(f"darko world: 'walls' must be true or false, got {walls!r}")
        floor = settings.get("floor_m", [list(r) for r in DEFAULT_FLOOR_M])
        if not _is_ranges(floor):
            raise WorldError(
                f"darko world: 'floor_m' must be [[x_min, x_max], [y_min, y_max]] in metres, got {floor!r}"
            )
        start = settings.get("start", [0.0, 0.0, 0.0])
        if not (isinstance(start, list) and len(start) == 3 and all(_is_number(v) for v in start)):
            raise WorldError(f"darko world: 'start' must be [x, y, yaw] (m, m, rad), got {start!r}")
        ranges = ((float(floor[0][0]), float(floor[0][1])), (float(floor[1][0]), float(floor[1][1])))
        scene_setting = settings.get("scene")
        if scene_setting is None:
            return cls(
                config, gui=gui, seed=seed, floor_m=ranges, walls=walls, start=[float(v) for v in start]
            )
        if not isinstance(scene_setting, str):
            raise WorldError(
                f"darko world: 'scene' must be a bundled scene's name or a file, got {scene_setting!r}"
            )
        # A SceneError (a GodhsError) names the file, the line and the rule broken.
        scene = load_scene_file(resolve_scene_path(scene_setting))
        # The scene brings its floor and walls; the robot starts at its start, if it has one.
        first = scene.start if scene.start is not None else [float(v) for v in start]
        world = cls(config, gui=gui, seed=seed, floor_m=scene.bounds_m, walls=False, start=first)
        try:
            world.load_scene(scene)
        except BaseException:
            world.close()
            raise
        return world

    # -- World protocol ------------------------------------------------------------------------

    @property
    def tick_period_s(self) -> float:
        return self.config.sim.tick_period_s

    @property
    def sim_time_s(self) -> float:
        return self._steps * self.config.sim.physics_step_s

    def advance(self) -> None:
        """Run the controllers, then step the physics for one tick period."""
        self._check_open()
        for control in self._controllers:
            control()
        for _ in range(self.config.sim.steps_per_tick):
            self.p.stepSimulation(physicsClientId=self.client)
            self._steps += 1
            # After every physics step: a base pushing against a wall touches it only now and then.
            for check in self._step_checks:
                check()

    def close(self) -> None:
        """Disconnect the physics client (safe to call twice)."""
        if self.client is not None:
            self.p.disconnect(physicsClientId=self.client)
            self.client = None

    def __enter__(self) -> DarkoWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- the robot ------------------------------------------------------------------------------

    def joint_index(self, name: str) -> int:
        """pybullet's index of a joint, looked up by name."""
        try:
            return self.joints[name]
        except KeyError:
            raise WorldError(f"DARKO has no joint '{name}'", choices=self.joints) from None

    def link_index(self, name: str) -> int:
        """pybullet's index of a link (a URDF frame), looked up by name."""
        try:
            return self.links[name]
        except KeyError:
            raise WorldError(f"DARKO has no link '{name}'", choices=self.links) from None

    def base_pose(self) -> tuple[float, float, float]:
        """The base's (x [m], y [m], yaw [rad]) in the world."""
        self._check_open()
        x, y, yaw = (
            self.p.getJointState(self.robot, self.joint_index(n), physicsClientId=self.client)[0]
            for n in self.config.base.joints
        )
        return float(x), float(y), wrap_angle(float(yaw))

    def arm_joints(self) -> dict[str, float]:
        """The arm's joint positions by name [rad]."""
        self._check_open()
        return {
            name: float(
                self.p.getJointState(self.robot, self.joint_index(name), physicsClientId=self.client)[0]
            )
            for name in self.config.arm.joints
        }

    def move_base(self, target: Sequence[float], path: Sequence[Sequence[float]] = ()) -> BaseMotion:
        """Start driving the base to ``target`` = (x, y, yaw) through the (x, y) waypoints of ``path``.

        The motion advances with every :meth:`advance`; its state says when it ends. A target
        whose footprint overlaps an obstacle is refused at once.
        """
        self._check_open()
        x, y, yaw = (float(v) for v in target)
        waypoints = [(float(px), float(py)) for px, py in path] + [(x, y)]
        motion = BaseMotion(waypoints=waypoints, target_yaw=wrap_angle(yaw))
        problem = self.footprint_problem(x, y, yaw)
        if problem is not None:
            motion.state, motion.reason = "refused", f"the target ({x:.2f}, {y:.2f}) {problem}"
        self.base_motion = motion
        if motion.done:
            self._drive_base(np.zeros(3))
        return motion

    def stop_base(self) -> None:
        """Stop the base where it is."""
        if self.base_motion is not None and not self.base_motion.done:
            self.base_motion.state, self.base_motion.reason = "stopped", "stopped on request"
        self._drive_base(np.zeros(3))

    def footprint_problem(self, x: float, y: float, yaw: float) -> str | None:
        """What is wrong with the base's footprint at (x, y, yaw): off the floor or in an obstacle."""
        length, width = self.config.base.footprint_m
        corners = [
            (x + dx * math.cos(yaw) - dy * math.sin(yaw), y + dx * math.sin(yaw) + dy * math.cos(yaw))
            for dx in (-length / 2, length / 2)
            for dy in (-width / 2, width / 2)
        ]
        xs, ys = [c[0] for c in corners], [c[1] for c in corners]
        (fx0, fx1), (fy0, fy1) = self.floor_m
        if min(xs) < fx0 or max(xs) > fx1 or min(ys) < fy0 or max(ys) > fy1:
            return "is outside the floor"
        overlapping = self.p.getOverlappingObjects(
            [min(xs), min(ys), 0.05], [max(xs), max(ys), 0.6], physicsClientId=self.client
        )
        for body, _link in overlapping or []:
            if body in self.obstacles:
                return f"lies in {self.obstacles[body]}"
        return None

    # -- the arm --------------------------------------------------------------------------------

    def move_arm(self, target: Mapping[str, Any] | Sequence[Any] | str) -> ArmMotion:
        """Start moving the arm to ``target`` (see :mod:`godhs_bt.sim.arm`).

        Args:
            target: joint name -> rad (joints left out keep their position), a list of the 7
                positions in ``arm.joints`` order, or "home".

        Returns:
            The motion, advancing with every :meth:`advance`; "refused" at once, with the
            reason, for an unknown joint or a position beyond a joint's limits.
        """
        self._check_open()
        return self.arm.move(target)

    def stop_arm(self) -> None:
        """Stop the arm where it is."""
        self._check_open()
        self.arm.stop()

    # -- sensors -----------------------------------------------------------------------------------

    def lidar_scan(self) -> sensors.LidarScan:
        """A LiDAR scan now (see :func:`godhs_bt.sim.sensors.lidar_scan`)."""
        self._check_open()
        return sensors.lidar_scan(self)

    def capture(self) -> sensors.CameraImages:
        """The camera's RGB, depth and segmentation images now (see :func:`godhs_bt.sim.sensors.capture`)."""
        self._check_open()
        return sensors.capture(self)

    def label_of(self, body_id: int) -> str:
        """What a body ID of a scan or a segmentation mask is: "darko", "floor", an obstacle's name.

        -1 (nothing hit) is "nothing"; a body the world has no name for is "body <id>".
        """
        if body_id == self.robot:
            return "darko"
        if body_id == self.floor:
            return "floor"
        if body_id < 0:
            return "nothing"
        return self.obstacles.get(body_id) or self.labels.get(body_id, f"body {body_id}")

    # -- building the world --------------------------------------------------------------------

    def add_box(self, name: str, center: Sequence[float], half_extents: Sequence[float]) -> int:
        """Add a static box obstacle; returns its body ID."""
        body = self._box(center, half_extents, (0.6, 0.45, 0.3, 1))
        self.obstacles[body] = name
        return body

    def _box(self, center: Sequence[float], half_extents: Sequence[float], rgba: Sequence[float]) -> int:
        p, c = self.p, self.client
        half = list(half_extents)
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba), physicsClientId=c)
        return int(p.createMultiBody(0, shape, visual, basePosition=list(center), physicsClientId=c))

    def _add_walls(self, floor_m: tuple[tuple[float, float], tuple[float, float]]) -> None:
        (x0, x1), (y0, y1) = floor_m
        t, h = WALL_THICKNESS_M / 2, WALL_HEIGHT_M / 2
        cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
        for name, center, half in (
            ("the south wall", (cx, y0 - t, h), (hx + 2 * t, t, h)),
            ("the north wall", (cx, y1 + t, h), (hx + 2 * t, t, h)),
            ("the west wall", (x0 - t, cy, h), (t, hy, h)),
            ("the east wall", (x1 + t, cy, h), (t, hy, h)),
        ):
            self.outer_walls.append(self.add_box(name, center, half))

    def load_scene(self, scene: Scene) -> models.SceneModel:
        """Build a scene's rooms, carriers and items here (see :mod:`godhs_bt.sim.models`).

        The floor becomes the scene's bounds, the robot goes to the scene's start (if it has
        one) and the items settle; the ground truth is returned and kept as ``scene_model``.
        """
        self._check_open()
        self.scene_model = models.build_scene(self, scene)
        return self.scene_model

    # -- articulated carriers --------------------------------------------------------------------

    def add_hinged_box(
        self, name: str, center: Sequence[float], size_m: Sequence[float], **options: Any
    ) -> articulated.Carrier:
        """Add a cabinet with a hinged door (options: see :func:`godhs_bt.sim.carriers.add_hinged_box`)."""
        return articulated.add_hinged_box(self, name, center, size_m, **options)

    def add_drawer_box(
        self, name: str, center: Sequence[float], size_m: Sequence[float], **options: Any
    ) -> articulated.Carrier:
        """Add a cabinet with a drawer (options: see :func:`godhs_bt.sim.carriers.add_drawer_box`)."""
        return articulated.add_drawer_box(self, name, center, size_m, **options)

    def open_carrier(self, name: str) -> articulated.CarrierMotion:
        """Start opening the carrier ``name``; the motion advances with every :meth:`advance`."""
        return articulated.start(self, name, "open")

    def close_carrier(self, name: str) -> articulated.CarrierMotion:
        """Start closing the carrier ``name``; the motion advances with every :meth:`advance`."""
        return articulated.start(self, name, "closed")

    def stop_carrier(self, name: str) -> None:
        """Stop the carrier ``name``'s door or drawer where it is."""
        articulated.stop(self, name)

    def carrier_state(self, name: str) -> float:
        """The joint position of the carrier ``name``: 0 is closed [rad for a door, m for a drawer]."""
        return articulated.position(self, name)

    def _drive_carriers(self) -> None:
        articulated.drive(self)

    # -- control ---------------------------------------------------------------------------------

    def _check_open(self) -> None:
        if self.client is None:
            raise WorldError("the DARKO world is closed")

    def _hold_arm(self, positions: Sequence[float]) -> None:
        p = self.p
        for name, target, speed in zip(
            self.config.arm.joints, positions, self.config.arm.max_joint_speed_radps, strict=True
        ):
            p.setJointMotorControl2(
                self.robot, self.joint_index(name), p.POSITION_CONTROL, targetPosition=target,
                maxVelocity=speed, force=MOTOR_FORCE_NM, physicsClientId=self.client,
            )  # fmt: skip

    def _drive_base(self, velocity: np.ndarray) -> None:
        p = self.p
        for name, v in zip(self.config.base.joints, velocity, strict=True):
            p.setJointMotorControl2(
                self.robot, self.joint_index(name), p.VELOCITY_CONTROL, targetVelocity=float(v),
                force=5000, physicsClientId=self.client,
            )  # fmt: skip

    def _control_base(self) -> None:
        motion = self.base_motion
        if motion is None or motion.done:
            return
        base = self.config.base
        dt = self.tick_period_s
        x, y, yaw = self.base_pose()
        # Waypoints already within reach are passed.
        while len(motion.waypoints) > 1 and math.dist((x, y), motion.waypoints[0]) < WAYPOINT_PASS_M:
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
            motion.state = "arrived"
            motion.velocity = np.zeros(3)
            self._drive_base(motion.velocity)
            return
        # The fastest speed from which braking one step of acceleration per tick still stops
        # within what is left of the path, within the speed limit.
        speed = min(base.max_speed_mps, _braking_speed(remaining, base.max_accel_mps2, dt), remaining / dt)
        direction = np.array([gx - x, gy - y]) / distance if distance > 1e-9 else np.zeros(2)
        turn = abs(yaw_error)
        yaw_speed = min(
            base.max_yaw_rate_radps, _braking_speed(turn, base.max_yaw_accel_radps2, dt), turn / dt
        )
        yaw_rate = math.copysign(yaw_speed, yaw_error)
        wanted = np.array([*(direction * speed), yaw_rate])
        change = wanted - motion.velocity
        limits = np.array([base.max_accel_mps2 * dt] * 2 + [base.max_yaw_accel_radps2 * dt])
        linear = np.linalg.norm(change[:2])
        if linear > limits[0]:
            change[:2] *= limits[0] / linear
        change[2] = max(-limits[2], min(limits[2], change[2]))
        motion.velocity = motion.velocity + change
        self._drive_base(motion.velocity)

    def _check_base_contacts(self) -> None:
        motion = self.base_motion
        if motion is None or motion.done:
            return
        for contact in self.p.getContactPoints(bodyA=self.robot, physicsClientId=self.client) or []:
            other, normal_on_obstacle = contact[2], contact[7]
            # Touching is blocked only when the base drives into the obstacle, so that a base
            # that stopped against a wall can back away from it.
            into = motion.velocity[0] * normal_on_obstacle[0] + motion.velocity[1] * normal_on_obstacle[1]
            if other in self.obstacles and into < 0:
                x, y, _ = self.base_pose()
                motion.state = "blocked"
                motion.reason = f"blocked by {self.obstacles[other]} at ({x:.2f}, {y:.2f})"
                motion.velocity = np.zeros(3)
                self._drive_base(motion.velocity)
                return


def _braking_speed(distance: float, accel: float, dt: float) -> float:
    """The largest speed v with v*dt + (v - a*dt)*dt + ... <= distance (discrete braking)."""
    half_step = accel * dt / 2
    return -half_step + math.sqrt(half_step**2 + 2 * accel * distance)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_ranges(value: Any) -> bool:
    return (
        isinstance(value, list)
        and len(value) == 2
        and all(
            isinstance(r, list) and len(r) == 2 and all(_is_number(v) for v in r) and r[0] < r[1]
            for r in value
        )
    )
