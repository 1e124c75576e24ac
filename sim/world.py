"""The pybullet world of DARKO: the robot's parts and a scene in one physics client, ticked together.

A :class:`DarkoWorld` implements :class:`godhs_bt.world.World` and the capabilities
Clock, Base, Arm, Lidar, Camera and Articulation (:mod:`godhs_bt.capabilities`).
It wires parts that each take the physics handle (:mod:`godhs_bt.sim.physics`)
and the robot handle (:mod:`godhs_bt.sim.robot`), never the world: the base
(:mod:`godhs_bt.sim.base`), the arm (:mod:`godhs_bt.sim.arm`), the sensors
(:mod:`godhs_bt.sim.sensors`), the articulated carriers
(:mod:`godhs_bt.sim.carriers`) and the scene builder (:mod:`godhs_bt.sim.models`).

Each :meth:`~DarkoWorld.advance` runs the parts' controllers once, steps the
physics ``tick_period_s / physics_step_s`` times (both from darko.yaml) with the
contact checks after every step, and then lets the parts report their motions'
progress, so the behaviour tree sees the robot move between ticks. That is the
``dynamic`` fidelity; in the ``kinematic`` one (:mod:`godhs_bt.sim.kinematic`) the
controllers set the joints where the tick takes them, stopping on contact, and
the clock advances by the same tick period. A fidelity is one set of part
implementations (:data:`PARTS`), so the world's code is the same for both. It runs
headless unless ``gui`` is set, is deterministic for a given seed, and
:meth:`~DarkoWorld.close` releases the physics client, so tests can open and
close many worlds.

The floor is built once, first: over a scene's bounds when there is a scene
(whose walls enclose its rooms), else over ``floor_m`` with four outer walls
when ``walls`` is set. The world type's settings are declared in
:mod:`godhs_bt.sim.settings`.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from godhs_bt.capabilities import CarrierJoint, CarrierSurface, FloorMap, ItemClass
from godhs_bt.catalogue import ITEMS, MODELS, CarrierModel
from godhs_bt.errors import WorldError
from godhs_bt.robots.config import RobotConfig, load_robot_config
from godhs_bt.sensing import CameraImages, LidarScan

from . import geometry, models, sensors
from .arm import Arm, ArmMotion
from .base import Base, BaseMotion
from .carriers import Carrier, CarrierMotion, Carriers
from .kinematic import KinematicArm, KinematicBase, KinematicCarriers, KinematicPhysics
from .lidar_model import LidarModel
from .physics import Physics, Ranges
from .robot import Robot
from .scene import Scene, load_scene, resolve_scene_path
from .settings import DEFAULT_FLOOR_M, FIDELITIES


@dataclass(frozen=True)
class Fidelity:
    """The implementations of the parts that a fidelity replaces (see :mod:`godhs_bt.sim.physics`)."""

    physics: type[Physics]
    base: type[Base]
    arm: type[Arm]
    carriers: type[Carriers]


PARTS = {
    "dynamic": Fidelity(Physics, Base, Arm, Carriers),
    "kinematic": Fidelity(KinematicPhysics, KinematicBase, KinematicArm, KinematicCarriers),
}


class DarkoWorld:
    """DARKO in pybullet (see the module docstring).

    Args:
        config: the robot parameters (darko.yaml's by default).
        gui: open the pybullet window (OpenGL) instead of running headless.
        seed: seeds every random draw of the world (sensor noise, item placement).
        floor_m: ((x_min, x_max), (y_min, y_max)) of the floor [m], when there is no scene.
        walls: surround that floor with walls, when there is no scene.
        start: the base's initial (x, y, yaw) [m, m, rad], unless the scene has a start.
        scene: a home to build: its bounds give the floor and its walls replace the outer ones.
        fidelity: "dynamic" (the physics engine integrates the robot) or "kinematic" (the robot
            follows its paths and trajectories, stopping on contact: :mod:`godhs_bt.sim.kinematic`).

    Attributes:
        fidelity: the world's fidelity.
        config: the robot parameters.
        physics: the physics handle (pybullet client, named bodies).
        robot: the robot handle (body ID, joints and links by name).
        base, arm, carriers: the robot's base, its arm, and the articulated carriers.
        floor_m: the floor the base must stay on [m].
        rng: the world's random generator (sensor noise, item placement), seeded by ``seed``.
        scene_model: the scene built, with its ground truth; None without a scene.
    """

    def __init__(
        self,
        config: RobotConfig | None = None,
        gui: bool = False,
        seed: int = 0,
        floor_m: Ranges = DEFAULT_FLOOR_M,
        walls: bool = True,
        start: Sequence[float] = (0.0, 0.0, 0.0),
        scene: Scene | None = None,
        fidelity: str = "dynamic",
    ) -> None:
        if fidelity not in PARTS:
            raise WorldError(f"the DARKO world has no fidelity {fidelity!r}", choices=FIDELITIES)
        parts = PARTS[fidelity]
        self.fidelity = fidelity
        self.config = config or load_robot_config()
        self.rng = np.random.default_rng(seed)
        self.physics = parts.physics(self.config.sim.physics_step_s, gui=gui)
        self._steps = 0
        self._outer_walls: list[int] = []
        self._lidar_model: LidarModel | None = None
        try:
            if scene is not None:
                floor_m = scene.bounds_m
                start = scene.start if scene.start is not None else start
                self.physics.add_floor(models.floor_bounds(scene))
            else:
                self.physics.add_floor(floor_m)
                if walls:
                    self._outer_walls = models.build_outer_walls(self.physics, floor_m)
            self.floor_m = floor_m
            self.robot = Robot(self.physics, self.config, start)
            self.base = parts.base(self.physics, self.robot, floor_m, self.tick_period_s)
            self.arm = parts.arm(self.physics, self.robot, self.tick_period_s)
            self.carriers = parts.carriers(self.physics, self.robot, self.tick_period_s)
            self.scene_model: models.SceneModel | None = None
            if scene is not None:
                self.scene_model = models.build_scene(self.physics, self.carriers, scene, self.rng)
        except BaseException:
            self.close()
            raise

    @classmethod
    def from_config(cls, settings: Mapping[str, Any], seed: int = 0) -> DarkoWorld:
        """Build from a spec's ``world`` settings (``type: darko``).

        Args:
            settings: every setting of :data:`godhs_bt.sim.settings.WORLD`, checked and with the
                defaults filled in (:meth:`godhs_bt.world.WorldType.check`).
            seed: the episode's random seed.

        Raises:
            RobotConfigError: the robot parameter file cannot be read or is invalid.
            SceneError: the scene file breaks a rule (it names the file, the line and the rule).
        """
        robot = settings["robot"]
        config = load_robot_config(robot) if robot is not None else None
        scene = load_scene(resolve_scene_path(settings["scene"])) if settings["scene"] is not None else None
        (x0, x1), (y0, y1) = settings["floor_m"]
        return cls(
            config,
            gui=settings["gui"],
            seed=seed,
            floor_m=((float(x0), float(x1)), (float(y0), float(y1))),
            walls=settings["walls"],
            start=[float(v) for v in settings["start"]],
            scene=scene,
            fidelity=settings["fidelity"],
        )

    # -- World and Clock ------------------------------------------------------------------------

    @property
    def tick_period_s(self) -> float:
        return float(self.config.sim.tick_period_s)

    @property
    def sim_time_s(self) -> float:
        return float(self._steps * self.config.sim.physics_step_s)

    def advance(self) -> None:
        """Run the controllers, step the physics for one tick period, then report progress."""
        self.physics.check_open()
        self.base.control()
        self.arm.control()
        self.carriers.control()
        moving = [self.robot.body, *self.carriers.moving_bodies()]
        self.physics.tick(self.config.sim.steps_per_tick, self._check_contacts, moving)
        self._steps += self.config.sim.steps_per_tick
        self.base.report()
        self.arm.report()
        self.carriers.report()

    def _check_contacts(self) -> None:
        # After every physics step: a base pushing against a wall touches it only now and then.
        self.base.check_contacts()
        self.arm.check_contacts()

    def close(self) -> None:
        """Disconnect the physics client (safe to call twice)."""
        self.physics.close()

    def __enter__(self) -> DarkoWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- Base -----------------------------------------------------------------------------------

    def base_pose(self) -> tuple[float, float, float]:
        """The base's (x [m], y [m], yaw [rad]) in the world."""
        self.physics.check_open()
        return self.base.pose()

    def move_base(self, target: Sequence[float], path: Sequence[Sequence[float]] = ()) -> BaseMotion:
        """Start driving the base to ``target`` = (x, y, yaw) through the (x, y) waypoints of ``path``.

        The motion advances with every :meth:`advance`; a target whose footprint overlaps an
        obstacle or leaves the floor is refused at once (see :mod:`godhs_bt.sim.base`).
        """
        self.physics.check_open()
        return self.base.move(target, path)

    def stop_base(self) -> None:
        """Stop the base where it is."""
        self.physics.check_open()
        self.base.stop()

    # -- Arm ------------------------------------------------------------------------------------

    def arm_joints(self) -> dict[str, float]:
        """The arm's joint positions by name [rad]."""
        self.physics.check_open()
        return dict(
            zip(self.config.arm.joints, self.robot.joint_positions(self.config.arm.joints), strict=True)
        )

    def ee_position(self) -> tuple[float, float, float]:
        """The end effector's (x, y, z) in the world [m]: the origin of darko.yaml's end_effector_frame."""
        self.physics.check_open()
        x, y, z = self.robot.link_pose(self.config.arm.end_effector_frame)[:3, 3]
        return float(x), float(y), float(z)

    def move_arm(self, target: Mapping[str, Any] | Sequence[Any] | str) -> ArmMotion:
        """Start moving the arm to ``target`` (see :mod:`godhs_bt.sim.arm`).

        Args:
            target: joint name -> rad (joints left out keep their position), a list of the 7
                positions in ``arm.joints`` order, or "home".

        Returns:
            The motion, advancing with every :meth:`advance`; refused at once, with the reason,
            for an unknown joint or a position beyond a joint's limits.
        """
        self.physics.check_open()
        return self.arm.move(target)

    def stop_arm(self) -> None:
        """Stop the arm where it is."""
        self.physics.check_open()
        self.arm.stop()

    # -- Lidar and Camera -----------------------------------------------------------------------

    def lidar_scan(self) -> LidarScan:
        """A LiDAR scan now (see :func:`godhs_bt.sim.sensors.lidar_scan`)."""
        self.physics.check_open()
        if self._lidar_model is None:
            self._lidar_model = LidarModel(self.physics, self.robot)
        return sensors.lidar_scan(self.physics, self.robot, self.rng, self.sim_time_s, self._lidar_model)

    def capture(self) -> CameraImages:
        """The camera's RGB, depth and segmentation images now (see :func:`godhs_bt.sim.sensors.capture`)."""
        self.physics.check_open()
        return sensors.capture(self.physics, self.robot, self.sim_time_s)

    def label_of(self, segment_id: int) -> str:
        """What a body ID of a scan or a segmentation mask is: "darko", "floor", an obstacle's name.

        -1 (nothing hit) is "nothing"; a body the world has no name for is "body <id>".
        """
        if segment_id == self.robot.body:
            return "darko"
        if segment_id == self.physics.floor:
            return "floor"
        if segment_id < 0:
            return "nothing"
        named = self.physics.obstacles.get(segment_id) or self.physics.labels.get(segment_id)
        return named or f"body {segment_id}"

    def class_of(self, segment_id: int) -> str:
        """The semantic class of a body ID: a carrier's model, an item's type, "wall", "floor", ...

        See :meth:`godhs_bt.capabilities.Camera.class_of`. A body of no class the catalogue knows (an
        obstacle a user added by name) is "obstacle".
        """
        if segment_id in (self.robot.body, self.physics.floor) or segment_id < 0:
            return self.label_of(segment_id)
        return self._classes.get(segment_id, "obstacle")

    def carrier_classes(self) -> dict[str, CarrierModel]:
        """The catalogue's models and the scene's (:meth:`godhs_bt.capabilities.Camera.carrier_classes`)."""
        declared = self.scene_model.scene.carrier_models if self.scene_model is not None else {}
        return {**MODELS, **declared}

    def item_classes(self) -> dict[str, ItemClass]:
        """The catalogue's item types and the scene's, with their categories and the scene's
        ``like:`` hints (:class:`godhs_bt.capabilities.ItemClasses`)."""
        declared = self.scene_model.scene.item_types if self.scene_model is not None else {}
        return {name: ItemClass(kind.category, kind.like) for name, kind in {**ITEMS, **declared}.items()}

    @functools.cached_property
    def _classes(self) -> dict[int, str]:
        classes: dict[int, str] = {}
        if self.scene_model is not None:
            built = self.scene_model
            classes.update(dict.fromkeys(built.walls, "wall"))
            for carrier in built.scene.carriers:
                classes[built.carrier_bodies[carrier.id]] = carrier.model.name
            classes.update(built.item_types)
        classes.update(dict.fromkeys(self._outer_walls, "wall"))
        return classes

    # -- Articulation ---------------------------------------------------------------------------

    def open_carrier(self, name: str) -> CarrierMotion:
        """Start opening the carrier ``name``; the motion advances with every :meth:`advance`."""
        return self.carriers.start(name, "open")

    def close_carrier(self, name: str) -> CarrierMotion:
        """Start closing the carrier ``name``; the motion advances with every :meth:`advance`."""
        return self.carriers.start(name, "closed")

    def stop_carrier(self, name: str) -> None:
        """Stop the carrier ``name``'s door or drawer where it is."""
        self.carriers.stop(name)

    def carrier_state(self, name: str) -> CarrierJoint:
        """The state of the carrier ``name``'s door or drawer (position 0 is closed)."""
        return self.carriers.state(name)

    def articulated_at(self, x: float, y: float) -> str | None:
        """The articulated carrier whose footprint (its carcass's box seen from above) holds (x, y)."""
        p, client = self.physics.p, self.physics.client
        for name, carrier in self.carriers.items():
            low, high = p.getAABB(carrier.body, -1, physicsClientId=client)
            if low[0] <= x <= high[0] and low[1] <= y <= high[1]:
                return name
        return None

    # -- SceneGeometry --------------------------------------------------------------------------

    def carrier_surface(self, name: str, spacing_m: float, swept: bool = False) -> CarrierSurface:
        """The scene's carrier ``name``: its surfaces every ``spacing_m`` as they are now, and its box.

        See :mod:`godhs_bt.sim.geometry`; raises WorldError in a world without a scene.
        """
        built = self._built_scene("a carrier's surfaces")
        carrier = self.carriers.get(name)
        travel = carrier.open_position if carrier is not None and carrier.part == "drawer" else 0.0
        surface = geometry.carrier_surface(
            self.physics, built.scene, built.carrier_bodies, name, spacing_m, drawer_travel_m=travel
        )
        if swept and carrier is not None:
            sweep = geometry.swept_points(
                self.physics, carrier.body, carrier.open_position, spacing_m, joints=carrier.joints
            )
            surface = dataclasses.replace(surface, sweep=sweep)
        return surface

    def floor_map(self, resolution_m: float) -> FloorMap:
        """The scene's floor plan on the mapping lattice (see :func:`godhs_bt.sim.geometry.floor_masks`)."""
        return geometry.floor_masks(self._built_scene("a floor map").scene, resolution_m)

    def _built_scene(self, what: str) -> models.SceneModel:
        if self.scene_model is None:
            raise WorldError(f"{what} comes from the world's scene, and this world was built without one")
        return self.scene_model

    # -- building the world ---------------------------------------------------------------------

    def add_box(self, name: str, center: Sequence[float], half_extents: Sequence[float]) -> int:
        """Add a static box obstacle; returns its body ID."""
        self.physics.check_open()
        return self.physics.add_obstacle(name, center, half_extents)

    def add_hinged_box(
        self, name: str, center: Sequence[float], size_m: Sequence[float], **options: Any
    ) -> Carrier:
        """Add a cabinet with a hinged door (options: see :meth:`.carriers.Carriers.add_hinged_box`)."""
        return self.carriers.add_hinged_box(name, center, size_m, **options)

    def add_double_door_box(
        self, name: str, center: Sequence[float], size_m: Sequence[float], **options: Any
    ) -> Carrier:
        """Add a cabinet with a double door (options: see :meth:`.carriers.Carriers.add_double_door_box`)."""
        return self.carriers.add_double_door_box(name, center, size_m, **options)

    def add_drawer_box(
        self, name: str, center: Sequence[float], size_m: Sequence[float], **options: Any
    ) -> Carrier:
        """Add a cabinet with a drawer (options: see :meth:`.carriers.Carriers.add_drawer_box`)."""
        return self.carriers.add_drawer_box(name, center, size_m, **options)
