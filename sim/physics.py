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

Fidelity. Today the world is ``dynamic``: each part's per-tick controller sets the
robot's motors and :meth:`Physics.step` lets the physics engine integrate the robot with
the scene. A ``kinematic`` fidelity (the robot follows its paths at its limits and stops
on contact, nothing of the robot integrated by the engine) slots in at exactly two
places: the parts' per-tick controllers (which would set joint positions instead of
motor targets) and this handle's :meth:`~Physics.step` (which would only update
contacts). The registry, the shapes and the sensors stay the same.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from typing import Any

from godhs_bt.deps import require
from godhs_bt.errors import WorldError

# A collision-filter group bit of the robot's alone (Bullet's own groups use the low bits).
ROBOT_COLLISION_GROUP = 0x40
GRAVITY_MPS2 = 9.81
OBSTACLE_RGBA = (0.6, 0.45, 0.3, 1.0)
FLOOR_RGBA = (0.85, 0.82, 0.75, 1.0)
FLOOR_THICKNESS_M = 0.1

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
        p, c = self.p, self.client
        p.resetSimulation(physicsClientId=c)
        p.setGravity(0, 0, -GRAVITY_MPS2, physicsClientId=c)
        p.setTimeStep(physics_step_s, physicsClientId=c)

    def check_open(self) -> None:
        """Raise WorldError when the client has been closed."""
        if self.client is None:
            raise WorldError("the DARKO world is closed")

    def step(self) -> None:
        """Run one physics step."""
        self.p.stepSimulation(physicsClientId=self.client)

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
