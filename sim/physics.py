"""The physics handle: one pybullet client, the bodies in it by name, and its step.

Everything the simulated robot is made of, its base (:mod:`godhs_bt.sim.base`), arm
(:mod:`godhs_bt.sim.arm`), sensors (:mod:`godhs_bt.sim.sensors`), the articulated
carriers (:mod:`godhs_bt.sim.carriers`) and the scene builder (:mod:`godhs_bt.sim.models`),
takes a :class:`Physics` (and, where it needs the robot, a
:class:`~godhs_bt.sim.robot.Robot`) instead of the world, so that none of them depends
on :class:`~godhs_bt.sim.world.DarkoWorld` and the world only wires them together.

The handle keeps the registry of named bodies: obstacles by name (what the base stops
at and the arm must not touch), labels of bodies that are not obstacles (a scene's
items), and the floor. Box and multi-box shapes are made here, once.

Resting bodies. A home's items are looked at, not handled, yet each dynamic body costs
the engine every step (the flat's 52 settled items, dynamic, make its physics step about
twelve times dearer than with them at rest). Once settled, an item therefore *rests*: :meth:`Physics.rest`
makes it a static body (mass 0) where it lies, and :meth:`Physics.tick` wakes it (gives
its mass back) as soon as the robot or a moving door comes near it, so that it is pushed
as before, and lets it rest again once it is still and nothing is near.

Fidelity. The ``dynamic`` fidelity is this class: each part's per-tick controller sets
the robot's motors and :meth:`Physics.step` lets the physics engine integrate the robot
with the scene. The ``kinematic`` fidelity (:mod:`godhs_bt.sim.kinematic`: the robot
follows its paths at its limits and stops on contact, nothing integrated by the engine)
is a second implementation of exactly two things: the parts' per-tick controllers (which
set joint positions instead of motor targets) and this handle's :meth:`~Physics.step`
and :meth:`~Physics.tick` (which only update contacts). The registry, the shapes, the
scene's settling (:meth:`Physics.integrate`) and the sensors stay the same.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable, Iterable, Sequence
from typing import Any

from godhs_bt.deps import require
from godhs_bt.errors import WorldError

# A collision-filter group bit of the robot's alone (Bullet's own groups use the low bits).
ROBOT_COLLISION_GROUP = 0x40
GRAVITY_MPS2 = 9.81
OBSTACLE_RGBA = (0.6, 0.45, 0.3, 1.0)
FLOOR_RGBA = (0.85, 0.82, 0.75, 1.0)
FLOOR_THICKNESS_M = 0.1
# Resting bodies wake within this distance of a moving body's bounding box [m]: more than the
# base (1 m/s) or the hand moves in one 0.1 s tick, so a body is dynamic before it is touched.
WAKE_MARGIN_M = 0.15
# A woken body rests again once it is slower than this [m/s] (the speed at which items settle).
REST_SPEED_MPS = 0.005

# A box of a multi-box shape: (half extents, centre) [m] in the shape's frame.
BoxPart = tuple[Sequence[float], Sequence[float]]
Ranges = tuple[tuple[float, float], tuple[float, float]]


class Physics:
    """A pybullet client with gravity and the physics step of the robot's parameters.

    Args:
        physics_step_s: the time of one physics step [s].
        gui: open the pybullet window (OpenGL) instead of running headless (``DIRECT``).

    Attributes:
        p: the pybullet module.
        client: the physics client ID; None once closed.
        gui: whether the client has a window.
        obstacles: body ID -> the obstacle's name (walls, furniture, carriers).
        labels: body ID -> the label of a body that is no obstacle (a scene's item).
        floor: the floor's body ID, once it is built.
        resting: body ID -> its mass [kg], for each body resting as a static body.
        woken: body ID -> its mass [kg], for each resting body woken (dynamic until still again).
        robot_collision_group: the collision-filter group of the robot's links alone.

    Raises:
        WorldError: ``gui`` without a display.
    """

    robot_collision_group = ROBOT_COLLISION_GROUP

    def __init__(self, physics_step_s: float, gui: bool = False) -> None:
        if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            # pybullet's window would end the whole process when there is no X server.
            raise WorldError("gui: true needs a display, and DISPLAY is not set: run headless or under Xvfb")
        self.p: Any = require("pybullet")
        self.gui = gui
        self.client: int | None = self.p.connect(self.p.GUI if gui else self.p.DIRECT)
        self.obstacles: dict[int, str] = {}
        self.labels: dict[int, str] = {}
        self.floor: int | None = None
        self.resting: dict[int, float] = {}
        self.woken: dict[int, float] = {}
        self._solid: dict[int, list[int]] = {}
        p, c = self.p, self.client
        p.resetSimulation(physicsClientId=c)
        p.setGravity(0, 0, -GRAVITY_MPS2, physicsClientId=c)
        p.setTimeStep(physics_step_s, physicsClientId=c)

    def check_open(self) -> None:
        """Raise WorldError when the client has been closed."""
        if self.client is None:
            raise WorldError("the DARKO world is closed")

    def integrate(self) -> None:
        """Let the physics engine integrate every dynamic body over one physics step."""
        self.p.stepSimulation(physicsClientId=self.client)

    def step(self) -> None:
        """One physics step of the robot: the engine integrates it with the scene."""
        self.integrate()

    def tick(self, steps: int, after_step: Callable[[], None], moving: Iterable[int]) -> None:
        """One tick: wake what ``moving`` bodies come near, ``steps`` physics steps, rest what is still.

        Args:
            steps: the physics steps of one tick.
            after_step: called after every step (the parts' contact checks).
            moving: the bodies that may move this tick (the robot, carriers whose joint moves).
        """
        near = self._near(moving)
        for body in near & self.resting.keys():
            self.woken[body] = self.resting.pop(body)
            self._set_mass(body, self.woken[body])
        for _ in range(steps):
            self.step()
            after_step()
        c = self.client
        for body in [b for b in self.woken if b not in near]:
            speed = math.hypot(*self.p.getBaseVelocity(body, physicsClientId=c)[0])
            if speed < REST_SPEED_MPS:
                self.rest(body)

    def rest(self, body: int) -> None:
        """Make ``body`` static where it lies, until :meth:`tick` wakes it (see the module docstring)."""
        # Kept for waking: a static body's mass reads 0.
        mass = self.woken.pop(body, None)
        if mass is None:
            mass = float(self.p.getDynamicsInfo(body, -1, physicsClientId=self.client)[0])
        self.resting[body] = mass
        self._set_mass(body, 0.0)
        # A body made static keeps the velocity it had, and Bullet goes on moving it by it: a
        # rested item crept 4e-5 m every half second, so nothing rested for long stayed put.
        self.p.resetBaseVelocity(body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), physicsClientId=self.client)

    def _set_mass(self, body: int, mass_kg: float) -> None:
        self.p.changeDynamics(body, -1, mass=mass_kg, physicsClientId=self.client)

    def _solid_links(self, body: int) -> list[int]:
        """The links of ``body`` with a collision shape (-1 is its base), looked up once."""
        links = self._solid.get(body)
        if links is None:
            p, c = self.p, self.client
            everything = range(-1, p.getNumJoints(body, physicsClientId=c))
            # A link without a shape (the base's prismatic joints) has a bounding box at the origin.
            links = [link for link in everything if p.getCollisionShapeData(body, link, physicsClientId=c)]
            self._solid[body] = links
        return links

    def _near(self, moving: Iterable[int]) -> set[int]:
        """The bodies whose bounding boxes come within WAKE_MARGIN_M of those of ``moving``."""
        p, c = self.p, self.client
        near: set[int] = set()
        for body in moving:
            boxes = [p.getAABB(body, link, physicsClientId=c) for link in self._solid_links(body)]
            low = [min(b[0][i] for b in boxes) - WAKE_MARGIN_M for i in range(3)]
            high = [max(b[1][i] for b in boxes) + WAKE_MARGIN_M for i in range(3)]
            near.update(other for other, _ in p.getOverlappingObjects(low, high, physicsClientId=c) or ())
        return near

    def close(self) -> None:
        """Disconnect the physics client (safe to call twice)."""
        if self.client is not None:
            self.p.disconnect(physicsClientId=self.client)
            self.client = None

    # -- bodies -----------------------------------------------------------------------------------

    def box(self, center: Sequence[float], half_extents: Sequence[float], rgba: Sequence[float]) -> int:
        """Add a static box; returns its body ID.

        Args:
            center: the box's centre in the world [m].
            half_extents: its half extents along the world's axes [m].
            rgba: its colour.
        """
        p, c = self.p, self.client
        half = list(half_extents)
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba), physicsClientId=c)
        return int(p.createMultiBody(0, shape, visual, basePosition=list(center), physicsClientId=c))

    def add_obstacle(
        self,
        name: str,
        center: Sequence[float],
        half_extents: Sequence[float],
        rgba: Sequence[float] = OBSTACLE_RGBA,
    ) -> int:
        """Add a static box obstacle called ``name``; returns its body ID."""
        body = self.box(center, half_extents, rgba)
        self.obstacles[body] = name
        return body

    def add_floor(self, bounds_m: Ranges) -> int:
        """Add the floor over ((x_min, x_max), (y_min, y_max)) [m], its top at z = 0; returns its body ID.

        Raises:
            WorldError: there is a floor already.
        """
        if self.floor is not None:
            raise WorldError("the world has a floor already")
        (x0, x1), (y0, y1) = bounds_m
        half_z = FLOOR_THICKNESS_M / 2
        self.floor = self.box(
            ((x0 + x1) / 2, (y0 + y1) / 2, -half_z), ((x1 - x0) / 2, (y1 - y0) / 2, half_z), FLOOR_RGBA
        )
        return self.floor

    def shape_array(self, parts: Sequence[BoxPart], rgba: Sequence[float]) -> tuple[int, int]:
        """One collision and one visual shape of several boxes, each (half extents, centre) [m]."""
        p, c = self.p, self.client
        halves = [list(h) for h, _ in parts]
        centers = [list(x) for _, x in parts]
        collision = p.createCollisionShapeArray(
            [p.GEOM_BOX] * len(parts), halfExtents=halves, collisionFramePositions=centers, physicsClientId=c
        )
        visual = p.createVisualShapeArray(
            [p.GEOM_BOX] * len(parts), halfExtents=halves, visualFramePositions=centers,
            rgbaColors=[list(rgba)] * len(parts), physicsClientId=c,
        )  # fmt: skip
        return int(collision), int(visual)
