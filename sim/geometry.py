"""A carrier's surfaces and the floor plan from the scene as built: the world's SceneGeometry.

The pose planner needs a carrier's cloud M_C, dense enough for its occluder (points at most
half a voxel apart, 1 cm for the default 2 cm voxels), its box (for the inside feature) and
the free floor around it. Until the mapping's GetCarrierPCL fuses the robot's captures, the
world gives them from its own model: :func:`surface_points` samples every face of the
carrier's collision boxes, door or drawer where they are now (an open fridge door is in the
cloud, so the planner keeps the base off it and sees it hide what is behind it), on a regular
grid of ``spacing_m``. This was chosen over captures from around the carrier, which would have
to drive the robot round it (or render several virtual views per carrier, each 20-40 ms at
320 x 240 and still sparse on surfaces seen at a grazing angle): the model's surfaces are
exact, the same on every run and cost a few milliseconds. What a depth camera cannot see (the
underside of a board, the back against a wall) is in this cloud; the planner's occlusion test
only gets more cautious from it.

:func:`floor_masks` rasterises the scene's rooms, walls and carriers (closed) onto the
mapping lattice: what the exploration would map, without its noise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from godhs_bt.capabilities import CarrierSurface, FloorMap

from .carriers import PANEL_THICKNESS_M
from .models import WALL_THICKNESS_M, _shelf_levels
from .physics import Physics
from .route import free_grid
from .scene import Scene, SceneError


@dataclass(frozen=True)
class CollisionShape:
    """One collision shape of a link, where it is now.

    Attributes:
        geometry: pybullet's geometry type (``GEOM_BOX``, ``GEOM_CYLINDER``, ...).
        dimensions: pybullet's dimensions of the shape [m]: a box's extents along its axes, a
            sphere's radius (thrice), a cylinder's height and radius.
        rotation: world from shape, 3 x 3.
        center: the shape's centre in the world [m].
    """

    geometry: int
    dimensions: np.ndarray
    rotation: np.ndarray
    center: np.ndarray


def collision_shapes(physics: Physics, body: int, link: int) -> list[CollisionShape]:
    """The collision shapes of ``body``'s ``link`` (-1 its base) in the world, as they are now."""
    p, c = physics.p, physics.client
    if link == -1:
        position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=c)
    else:
        # The shapes' frames are given from the link's inertial frame, entries 0 and 1.
        state = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=c)
        position, orientation = state[0], state[1]
    shapes = []
    for shape in p.getCollisionShapeData(body, link, physicsClientId=c):
        geometry, dimensions, local_position, local_orientation = shape[2], shape[3], shape[5], shape[6]
        where, turn = p.multiplyTransforms(position, orientation, local_position, local_orientation)
        shapes.append(
            CollisionShape(
                geometry=int(geometry),
                dimensions=np.asarray(dimensions, dtype=float),
                rotation=np.asarray(p.getMatrixFromQuaternion(turn)).reshape(3, 3),
                center=np.asarray(where, dtype=float),
            )
        )
    return shapes


def surface_points(
    physics: Physics, body: int, spacing_m: float, links: tuple[int, ...] | None = None
) -> np.ndarray:
    """Points every ``spacing_m`` on the faces of every collision box of ``body`` (of ``links``, -1
    the base; default all), N x 3 [m]."""
    from godhs_bt.planning.features import box_cloud

    p, c = physics.p, physics.client
    clouds = []
    for link in links if links is not None else range(-1, p.getNumJoints(body, physicsClientId=c)):
        for shape in collision_shapes(physics, body, link):
            if shape.geometry != p.GEOM_BOX:
                continue
            half = shape.dimensions / 2
            local = box_cloud(-half, half, spacing_m)
            clouds.append(local @ shape.rotation.T + shape.center)
    if not clouds:
        return np.zeros((0, 3))
    return np.concatenate(clouds)


def swept_points(
    physics: Physics,
    body: int,
    open_position: float,
    spacing_m: float,
    steps: int = 5,
    joints: Sequence[int] = (0,),
) -> np.ndarray:
    """The moving links' surfaces (those of ``joints``: a door's, a drawer's, both leaves of a double
    door) at ``steps`` positions from closed to ``open_position``, the joints put back where they
    were: where the door or drawer goes while it opens."""
    p, c = physics.p, physics.client
    now = [p.getJointState(body, joint, physicsClientId=c)[0] for joint in joints]
    clouds = []
    try:
        for position in np.linspace(0.0, open_position, steps):
            for joint in joints:
                p.resetJointState(body, joint, float(position), physicsClientId=c)
            clouds.append(surface_points(physics, body, spacing_m, links=tuple(joints)))
    finally:
        for joint, position in zip(joints, now, strict=True):
            p.resetJointState(body, joint, position, physicsClientId=c)
    return np.concatenate(clouds)


def carrier_surface(
    physics: Physics,
    scene: Scene,
    bodies: dict[str, int],
    name: str,
    spacing_m: float,
    drawer_travel_m: float = 0.0,
) -> CarrierSurface:
    """The :class:`~godhs_bt.capabilities.CarrierSurface` of the scene's carrier ``name``.

    Raises:
        SceneError: no such carrier (naming the scene's carriers), or a spacing that is not positive.
    """
    if not (math.isfinite(spacing_m) and spacing_m > 0):
        raise SceneError(f"a carrier's surface spacing must be a positive length [m], got {spacing_m!r}")
    if name not in bodies:
        raise SceneError(f"the scene has no carrier '{name}'", choices=sorted(bodies))
    carrier = scene.carrier(name)
    model = carrier.model.name
    levels: tuple[float, ...] = ()
    if carrier.model.body == "shelf":
        levels = tuple(_shelf_levels(carrier.size_m[2]))
    elif carrier.model.body == "tv_stand":
        levels = (PANEL_THICKNESS_M, carrier.size_m[2])
    from godhs_bt.catalogue import CarrierBox

    box = CarrierBox(
        center_xy=(carrier.pose[0], carrier.pose[1]),
        yaw_rad=carrier.pose[2],
        size_m=carrier.size_m,
        opening=carrier.model.opening,
        panel_m=PANEL_THICKNESS_M,
        levels_m=levels,
        drawer_travel_m=drawer_travel_m,
    )
    return CarrierSurface(
        carrier=name, model=model, points=surface_points(physics, bodies[name], spacing_m), box=box
    )


def floor_masks(scene: Scene, resolution_m: float) -> FloorMap:
    """The scene's floor plan on the mapping lattice (cells anchored at the world's origin).

    Occupied: walls (a wall's thickness round every room edge but the doorways) and the
    carriers' footprints; free: every other cell inside a room.
    """
    if not (math.isfinite(resolution_m) and resolution_m > 0):
        raise SceneError(f"a floor map's resolution must be a positive length [m], got {resolution_m!r}")
    (x0, x1), (y0, y1) = scene.bounds_m
    margin = WALL_THICKNESS_M
    offset = (math.floor((x0 - margin) / resolution_m), math.floor((y0 - margin) / resolution_m))
    end = (math.ceil((x1 + margin) / resolution_m), math.ceil((y1 + margin) / resolution_m))
    # free_grid works on its own grid from the scene's corner; resample it onto the lattice.
    clear, corner = free_grid(scene, clearance_m=0.0, grid_m=resolution_m)
    shape = (end[0] - offset[0], end[1] - offset[1])
    i, j = np.meshgrid(np.arange(shape[0]), np.arange(shape[1]), indexing="ij")
    cx = (offset[0] + i + 0.5) * resolution_m
    cy = (offset[1] + j + 0.5) * resolution_m
    si = np.floor((cx - corner[0]) / resolution_m).astype(int)
    sj = np.floor((cy - corner[1]) / resolution_m).astype(int)
    inside = (si >= 0) & (si < clear.shape[0]) & (sj >= 0) & (sj < clear.shape[1])
    free = np.zeros(shape, dtype=bool)
    free[inside] = clear[si[inside], sj[inside]]
    return FloorMap(occupied=~free, free=free, offset_cells=offset, resolution_m=float(resolution_m))


__all__ = [
    "CollisionShape",
    "carrier_surface",
    "collision_shapes",
    "floor_masks",
    "surface_points",
    "swept_points",
]
