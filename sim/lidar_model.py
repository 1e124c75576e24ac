"""The LiDAR's model of the home: its shapes in a ray caster of their own instead of Bullet's.

A 720-beam scan asked of Bullet (``pybullet.rayTestBatch``) cost 3 to 4.6 ms in a furnished home
against 1.7 ms on the empty floor: pybullet converts every ray to and from Python lists and
Bullet walks its broadphase per ray, whatever the geometry. A home's collision shapes are boxes
(walls, the floor, the carriers' boards and doors, most items), spheres and cylinders (the other
items), so a :class:`LidarModel` casts the scan itself: the boxes triangulated (12 triangles
each, exact) into open3d's ``RaycastingScene`` (Intel Embree's bounding-volume hierarchy, about
0.07 ms for the scan), the spheres and cylinders in closed form with numpy.

Most of a home never moves; what may (a carrier's door or drawer, an item the robot pushes or a
drawer carries) is gathered apart, body by body: the model reads the movable bodies' poses and
joint positions at each scan (a few dozen pybullet calls), gathers again the shapes of those that
moved, and then builds the caster again from the fixed shapes, gathered once, and the movable
ones (a door while it opens; an item pushed). Bodies added after a scan are noticed by the body
count. A shape of any other kind (a mesh, a capsule) is left to Bullet: each scan, the beams
whose ray reaches its bounding box before the modelled shapes are cast by Bullet, the same
query as without a model.

The answers are exact where Bullet's are not: Bullet's ray test against a convex shape is a
convex cast that stops within a tolerance, so its ranges run up to a few millimetres short, it
reports hits on boxes a ray passes a fraction of a millimetre away from (a pillow whose top lies
0.1 mm below the LiDAR's plane), and now and then misses a 2 cm board or a chair's back by tens
of centimetres: over a route in a bundled home, 0.2% to 3.6% of the beams differ by more than a
millimetre. The model's float32 vertices are a few micrometres
off at a home's scale. tests/test_sim_lidar_model.py checks every beam over a route in every
bundled home against Bullet, and every beam where the two differ against the exact intersection.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from godhs_bt.deps import require

from .geometry import CollisionShape, collision_shapes
from .physics import Physics
from .robot import Robot
from .sensors import bullet_cast

# A box's corners (the signs of its half extents) and its 12 triangles over them.
_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
_TRIANGLES = np.array(
    [
        [0, 1, 3], [0, 3, 2],  # x = -1
        [4, 6, 7], [4, 7, 5],  # x = +1
        [0, 4, 5], [0, 5, 1],  # y = -1
        [2, 3, 7], [2, 7, 6],  # y = +1
        [0, 2, 6], [0, 6, 4],  # z = -1
        [1, 5, 7], [1, 7, 3],  # z = +1
    ],
    dtype=np.uint32,
)  # fmt: skip
# Bounding boxes of the shapes left to Bullet grow by this much before the beams are tested
# against them [m]: Bullet's boxes include its margins, this covers the float error of the test.
GATE_PAD_M = 1e-3

# A movable body's shapes are gathered again once its pose or a joint has moved this much since
# [m, rad, quaternion component]: a door held by its motor, an item at rest, wobble by less in the
# dynamic fidelity, and the shapes stay within micrometres of where they are (a lever of 1 m).
MOVED_TOLERANCE = 1e-5

Link = tuple[int, int]


class LidarModel:
    """The home's shapes in a ray caster (see the module docstring).

    Args:
        physics: the physics handle whose bodies are modelled.
        robot: the robot, whose links every ray passes (never modelled, never hit).

    Attributes:
        fixed: the (body, link) pairs that never move (walls, the floor, carriers' shells).
        movable: those that may move (doors, drawers, items), cast where they are now.
        others: those with a shape the model does not cast (a mesh, a capsule), left to Bullet.
    """

    def __init__(self, physics: Physics, robot: Robot) -> None:
        self.physics = physics
        self.robot = robot
        self.fixed: list[Link] = []
        self.movable: list[Link] = []
        self.others: list[Link] = []
        self._bodies = -1
        # Movable bodies: (body, whether its base may move, its joint count, its movable links).
        self._movers: list[tuple[int, bool, int, list[int]]] = []
        # Per movable body: where it was when its shapes were gathered, and those shapes.
        self._gathered: dict[int, tuple[tuple[float, ...], _Parts]] = {}
        self._fixed = _Parts([], [], [], [], [], [])
        self._shapes = _Shapes.of([])

    def cast(self, origin: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The body ID (-1 for none) and hit fraction of each ray from ``origin`` to one of ``ends``,
        the nearest hit other than the robot's (as :func:`godhs_bt.sim.sensors.bullet_cast`)."""
        p, c = self.physics.p, self.physics.client
        if p.getNumBodies(physicsClientId=c) != self._bodies:
            self._sort()
            self._gathered = {}
            sorted_now = True
        else:
            sorted_now = False
        # One caster for fixed and movable shapes (one cast), built again when something moved:
        # a door while it opens, an item pushed.
        if self._gather_moved() or sorted_now:
            self._shapes = _Shapes.of([self._fixed, *(parts for _, parts in self._gathered.values())])
        rays = ends - origin
        bodies, fractions = self._shapes.cast(origin, rays)
        gated = self._gated(origin, rays, np.minimum(fractions, 1.0))
        if gated.any():
            bodies[gated], fractions[gated] = bullet_cast(self.physics, self.robot, origin, ends[gated])
        missed = ~(fractions <= 1.0)
        bodies[missed], fractions[missed] = -1, 1.0
        return bodies, fractions

    def _sort(self) -> None:
        """Sort every link with a collision shape into fixed, movable or others (the class docstring),
        keeping the fixed ones' shapes."""
        p, c = self.physics.p, self.physics.client
        self.fixed, self.movable, self.others, self._movers = [], [], [], []
        self._fixed = _Parts([], [], [], [], [], [])
        for index in range(p.getNumBodies(physicsClientId=c)):
            body = p.getBodyUniqueId(index, physicsClientId=c)
            if body == self.robot.body:
                continue
            joints = p.getNumJoints(body, physicsClientId=c)
            mass = p.getDynamicsInfo(body, -1, physicsClientId=c)[0]
            fixed_base = body not in self.physics.labels and mass == 0
            movable: list[int] = []
            for link in range(-1, joints):
                shapes = collision_shapes(self.physics, body, link)
                if not shapes:
                    continue
                if any(shape.geometry not in _Parts.kinds(p) for shape in shapes):
                    self.others.append((body, link))
                elif link == -1 and fixed_base:
                    self.fixed.append((body, link))
                    self._fixed.add(p, body, shapes)
                else:
                    self.movable.append((body, link))
                    movable.append(link)
            if movable:
                self._movers.append((body, not fixed_base, joints, movable))
        self._bodies = p.getNumBodies(physicsClientId=c)

    def _gather_moved(self) -> bool:
        """Gather the shapes of each movable body that moved since they were last gathered (its base
        pose or a joint position differs by more than MOVED_TOLERANCE); whether any had."""
        p, c = self.physics.p, self.physics.client
        moved = False
        for body, base_moves, joints, links in self._movers:
            where: tuple[float, ...] = ()
            if base_moves:
                position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=c)
                where += position + orientation
            if joints:
                where += tuple(state[0] for state in p.getJointStates(body, range(joints), physicsClientId=c))
            known = self._gathered.get(body)
            if known is not None and (known[0] == where or _within(known[0], where, MOVED_TOLERANCE)):
                continue
            self._gathered[body] = (where, _Parts.of(self.physics, [(body, link) for link in links]))
            moved = True
        return moved

    def _gated(self, origin: np.ndarray, rays: np.ndarray, reach: np.ndarray) -> np.ndarray:
        """Which rays (origin + t rays, t in [0, reach]) meet the bounding box of a link left to Bullet."""
        if not self.others:
            return np.zeros(len(rays), dtype=bool)
        p, c = self.physics.p, self.physics.client
        boxes = np.array([p.getAABB(body, link, physicsClientId=c) for body, link in self.others])
        low, high = boxes[:, 0] - GATE_PAD_M, boxes[:, 1] + GATE_PAD_M
        # The slab test, rays x boxes: the ray's parameter interval inside each axis' slab.
        with np.errstate(divide="ignore", invalid="ignore"):
            inverse = 1.0 / rays[:, None, :]
            near = (low[None] - origin) * inverse
            far = (high[None] - origin) * inverse
        enter = np.fmin(near, far)
        leave = np.fmax(near, far)
        # A ray parallel to a slab (its component 0) is inside it for every t, or for none.
        parallel = rays[:, None, :] == 0.0
        inside = (origin >= low[None]) & (origin <= high[None])
        enter = np.where(parallel, np.where(inside, -np.inf, np.inf), enter)
        leave = np.where(parallel, np.where(inside, np.inf, -np.inf), leave)
        first = np.maximum(enter.max(axis=2), 0.0)
        last = np.minimum(leave.min(axis=2), reach[:, None])
        return np.asarray((first <= last).any(axis=1), dtype=bool)


@dataclass(frozen=True)
class _Parts:
    """The collision shapes of some links where they are now, in the world, each with its body."""

    corners: list[np.ndarray]  # per box, its 8 corners
    box_owners: list[int]
    spheres: list[list[float]]  # per sphere, its centre and radius
    sphere_owners: list[int]
    cylinders: list[
        np.ndarray
    ]  # per cylinder, (4, 4): world from cylinder | centre, then radius, half height
    cylinder_owners: list[int]

    @staticmethod
    def kinds(p: Any) -> tuple[int, ...]:
        """The pybullet geometry types the model casts."""
        return (p.GEOM_BOX, p.GEOM_SPHERE, p.GEOM_CYLINDER)

    @classmethod
    def of(cls, physics: Physics, links: list[Link]) -> _Parts:
        """The collision shapes of ``links``, where they are now."""
        parts = cls([], [], [], [], [], [])
        for body, link in links:
            parts.add(physics.p, body, collision_shapes(physics, body, link))
        return parts

    def add(self, p: Any, body: int, shapes: list[CollisionShape]) -> None:
        """Add ``body``'s ``shapes`` (of :meth:`kinds`)."""
        for shape in shapes:
            if shape.geometry == p.GEOM_BOX:
                self.corners.append(shape.center + (_CORNERS * shape.dimensions / 2) @ shape.rotation.T)
                self.box_owners.append(body)
            elif shape.geometry == p.GEOM_SPHERE:
                self.spheres.append([*shape.center, shape.dimensions[0]])
                self.sphere_owners.append(body)
            else:
                # pybullet gives a cylinder's dimensions as (height, radius) along its z axis.
                height, radius = shape.dimensions[:2]
                frame = np.zeros((3, 4))
                frame[:, :3] = shape.rotation
                frame[:, 3] = shape.center
                self.cylinders.append(np.concatenate([frame, [[radius, height / 2, 0.0, 0.0]]]))
                self.cylinder_owners.append(body)


@dataclass(frozen=True)
class _Shapes:
    """Collision shapes ready to cast: boxes in one Embree scene, spheres and cylinders as arrays,
    each shape with the body it belongs to."""

    boxes: Any  # open3d's RaycastingScene, or None without boxes
    box_owners: np.ndarray
    spheres: np.ndarray  # (N, 4): centre, radius
    sphere_owners: np.ndarray
    cylinders: np.ndarray  # (N, 4, 4): world from cylinder's rotation | centre, then radius, half height
    cylinder_owners: np.ndarray

    @classmethod
    def of(cls, gathered: list[_Parts]) -> _Shapes:
        """The shapes of every one of ``gathered``."""
        corners = [box for parts in gathered for box in parts.corners]
        boxes = None
        if corners:
            o3d = require("open3d")
            boxes = o3d.t.geometry.RaycastingScene()
            vertices = np.concatenate(corners).astype(np.float32)
            first_corners = 8 * np.arange(len(corners), dtype=np.uint32)
            triangles = (_TRIANGLES[None] + first_corners[:, None, None]).reshape(-1, 3)
            boxes.add_triangles(o3d.core.Tensor(vertices), o3d.core.Tensor(triangles))

        def owners(name: str) -> np.ndarray:
            return np.asarray([body for parts in gathered for body in getattr(parts, name)], dtype=np.int64)

        spheres = [sphere for parts in gathered for sphere in parts.spheres]
        cylinders = [cylinder for parts in gathered for cylinder in parts.cylinders]
        return cls(
            boxes=boxes,
            box_owners=owners("box_owners"),
            spheres=np.asarray(spheres, dtype=float).reshape(-1, 4),
            sphere_owners=owners("sphere_owners"),
            cylinders=np.asarray(cylinders, dtype=float).reshape(-1, 4, 4),
            cylinder_owners=owners("cylinder_owners"),
        )

    def cast(self, origin: np.ndarray, rays: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each ray's nearest shape: its owner (-1 for none) and the hit's fraction of the ray (inf: none)."""
        bodies = np.full(len(rays), -1, dtype=np.int64)
        fractions = np.full(len(rays), np.inf)
        if self.boxes is not None:
            o3d = require("open3d")
            packed = np.empty((len(rays), 6), dtype=np.float32)
            packed[:, :3] = origin
            packed[:, 3:] = rays
            # One thread: a search's workers keep the cores busy (godhs_bt.deps.one_blas_thread).
            answer = self.boxes.cast_rays(o3d.core.Tensor(packed), nthreads=1)
            # The direction is the whole ray, so t_hit is the hit's fraction of it (inf: no hit).
            fractions = answer["t_hit"].numpy().astype(np.float64)
            hit = np.isfinite(fractions)
            boxes = np.where(hit, answer["primitive_ids"].numpy().astype(np.int64), 0) // len(_TRIANGLES)
            bodies = np.where(hit, self.box_owners[boxes], -1)
        for owners, shapes, hits in (
            (self.sphere_owners, self.spheres, _sphere_hits),
            (self.cylinder_owners, self.cylinders, _cylinder_hits),
        ):
            rays_at, shapes_at = _candidates(origin, rays, _bounding_spheres(shapes))
            if len(rays_at) == 0:
                continue
            t = hits(origin, rays[rays_at], shapes[shapes_at])
            # The nearest hit per ray: the pairs in order of t, each ray's first.
            order = np.lexsort((t, rays_at))
            rays_at, shapes_at, t = rays_at[order], shapes_at[order], t[order]
            first = np.ones(len(rays_at), dtype=bool)
            first[1:] = rays_at[1:] != rays_at[:-1]
            rays_at, shapes_at, t = rays_at[first], shapes_at[first], t[first]
            closer = t < fractions[rays_at]
            bodies[rays_at[closer]] = owners[shapes_at[closer]]
            fractions[rays_at[closer]] = t[closer]
        return bodies, fractions


def _within(a: tuple[float, ...], b: tuple[float, ...], tolerance: float) -> bool:
    """Whether every number of ``a`` is within ``tolerance`` of ``b``'s."""
    return all(abs(x - y) <= tolerance for x, y in zip(a, b, strict=True))


def _bounding_spheres(shapes: np.ndarray) -> np.ndarray:
    """(M, 4): the centre and radius of a sphere round each sphere (M, 4) or cylinder (M, 4, 4)."""
    if shapes.ndim == 2:
        return shapes
    radius, half = shapes[:, 3, 0], shapes[:, 3, 1]
    return np.concatenate([shapes[:, :3, 3], np.hypot(radius, half)[:, None]], axis=1)


def _candidates(origin: np.ndarray, rays: np.ndarray, spheres: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (ray, shape) pairs where the ray meets the shape's bounding sphere: a scan's rays fan out
    from one origin, so a shape is in the cone of the rays within its angular radius."""
    if len(spheres) == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    towards = spheres[:, :3] - origin
    distance = np.linalg.norm(towards, axis=1)
    radius = spheres[:, 3]
    length = np.linalg.norm(rays, axis=1)
    # cos of the angle between each ray and each centre, against cos of the sphere's angular radius;
    # a sphere round the origin is met by every ray.
    cosines = (rays @ towards.T) / (length[:, None] * np.maximum(distance, 1e-12)[None])
    with np.errstate(invalid="ignore"):
        cone = np.sqrt(np.maximum(0.0, 1.0 - (radius / np.maximum(distance, 1e-12)) ** 2))
    meets = (cosines >= cone[None] - 1e-9) | (distance <= radius)[None]
    meets &= distance - radius <= length[:, None]
    rays_at, shapes_at = np.nonzero(meets)
    return rays_at, shapes_at


def _sphere_hits(origin: np.ndarray, rays: np.ndarray, spheres: np.ndarray) -> np.ndarray:
    """Per (ray, sphere) pair: the fraction of the ray where it enters the sphere, inf where it does not."""
    offset = origin - spheres[:, :3]
    a = (rays**2).sum(axis=1)
    b = (rays * offset).sum(axis=1)  # half the linear coefficient
    c = (offset**2).sum(axis=1) - spheres[:, 3] ** 2
    return _first_root(a, b, c)


def _cylinder_hits(origin: np.ndarray, rays: np.ndarray, cylinders: np.ndarray) -> np.ndarray:
    """Per (ray, capped cylinder) pair: the fraction of the ray where it enters the cylinder, inf where
    it does not."""
    rotation, center = cylinders[:, :3, :3], cylinders[:, :3, 3]
    radius, half = cylinders[:, 3, 0], cylinders[:, 3, 1]
    # The ray and its origin in the cylinder's frame (its axis z).
    local_origin = np.matmul((origin - center)[:, None, :], rotation)[:, 0]
    local_rays = np.matmul(rays[:, None, :], rotation)[:, 0]
    dx, dy, dz = local_rays.T
    ox, oy, oz = local_origin.T
    side = _first_root(dx**2 + dy**2, dx * ox + dy * oy, ox**2 + oy**2 - radius**2)
    with np.errstate(invalid="ignore"):
        side[~(np.abs(oz + side * dz) <= half)] = np.inf
    caps = np.full_like(side, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        for level in (-half, half):
            t = (level - oz) / dz
            x, y = ox + t * dx, oy + t * dy
            onto = (t >= 0) & (x**2 + y**2 <= radius**2)
            caps = np.where(onto & (t < caps), t, caps)
    return np.minimum(side, caps)


def _first_root(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The smaller non-negative root t of a t^2 + 2 b t + c = 0, inf where there is none."""
    with np.errstate(divide="ignore", invalid="ignore"):
        discriminant = b**2 - a * c
        t = (-b - np.sqrt(discriminant)) / a
    t[~(discriminant >= 0) | ~(t >= 0)] = np.inf
    return t


__all__ = ["LidarModel"]
