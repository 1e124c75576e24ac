"""Self-collision and scene collision of DARKO's arm from its URDF's collision geometry (pinocchio + coal).

An IK solution (paper Sec. III-B, stage 4) is only a valid CH-to-EE mapping if the arm does
not run into itself or into the base. The URDF gives every link a collision shape (the base a
box, the Panda links the convex hulls shipped in pybullet_data); pinocchio loads them into a
``GeometryModel`` and coal tests the pairs.

Which pairs are tested: all pairs of links, less

* adjacent links (same joint, or parent and child joint), whose shapes touch at the joint by
  construction, and
* pairs in contact at the arm's home configuration (``arm.home`` of darko.yaml), which the
  robot holds safely, so their contact is an overlap of the coarse hulls, not a collision
  (MoveIt's setup assistant disables such "default" pairs the same way; the hand and its
  fingers are one such pair).

The hulls are coarse, so the test is conservative: it may refuse a configuration the real arm
could take (link5 against link7 at joint6 near its lower limit), never the other way round.
Shapes closer than ``margin_m`` (1 cm) count as touching: pybullet's hulls of the same meshes
stand up to a few millimetres proud of coal's, and the world stops an arm at pybullet's first
contact (link5 against the hand, 1 mm deep, on a move coal found free).

Scene collision (:class:`SceneCollision`) tests the arm's moving links against what stands
round one carrier (:class:`SceneObstacles`): the carrier's cloud as a coal octree of its
occupied voxels (the cloud the robot perceives, so no ground truth is needed), the floor plan's
blocked cells near the carrier as columns up to a wall's height in a second octree, and the
floor as a slab. An octree costs a few tens of microseconds per configuration against the
arm's hulls, where boxes of the voxels, one collision pair each, would cost milliseconds.
Its margin is 1 cm: the octree's voxels (2 cm) already stand up to a voxel proud of the points
they hold, so the arm keeps 1 to 3 cm off the carrier's surfaces, enough for a base that stops
a centimetre off its CH pose. The shapes rigid with the camera (link7, the hand, its fingers)
are also tested at an EE pose alone, before IK (:meth:`SceneCollision.wrist_pairs`): a camera
pose that puts the hand in a board is refused without a descent.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from godhs_bt.deps import require
from godhs_bt.mapping.voxels import voxel_centres
from godhs_bt.planning.errors import IKError
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.robots.config import package_dirs


def collision_support() -> str:
    """Empty when pinocchio can test collisions here; else why not (for docs and results)."""
    pin = require("pinocchio")
    if not (bool(getattr(pin, "WITH_COLLISION", False)) or bool(getattr(pin, "WITH_HPP_FCL", False))):
        return "the installed pinocchio is built without collision support (coal / hpp-fcl)"
    return ""


class CollisionCheck(Protocol):
    """What IK asks of a collision test: the pairs in contact at ``q``, and whether there are any."""

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]: ...

    def collides(self, q: np.ndarray) -> bool: ...


def _urdf_geometry(kinematics: Kinematics) -> Any:
    pin = require("pinocchio")
    # Filled in, not returned new: the model pinocchio returns when given none is never freed
    # (pinocchio issue #2077), one URDF's meshes lost with every checker built.
    geometry = pin.GeometryModel()
    urdf = str(kinematics.config.urdf_path)
    pin.buildGeomFromUrdf(kinematics.model, urdf, pin.COLLISION, geometry, package_dirs=package_dirs())
    return geometry


class SelfCollision:
    """Tests configurations of a :class:`Kinematics` model for self-collision.

    Args:
        kinematics: the model (full, or arm-only at a locked base pose); its configurations
            are what :meth:`colliding_pairs` takes.
        safe_q: a configuration known to be free (default: the arm's home, other joints
            neutral): pairs in contact there are not tested (see the module docstring).
        margin_m: shapes this close count as touching [m] (see the module docstring).

    Raises:
        IKError: pinocchio has no collision support (see :func:`collision_support`).
    """

    def __init__(
        self, kinematics: Kinematics, safe_q: np.ndarray | None = None, margin_m: float = 0.01
    ) -> None:
        problem = collision_support()
        if problem:
            raise IKError(f"cannot test self-collision: {problem}")
        self.pin = require("pinocchio")
        self.kinematics = kinematics
        model = kinematics.model
        geometry = _urdf_geometry(kinematics)
        objects = geometry.geometryObjects
        for first in range(len(objects)):
            for second in range(first + 1, len(objects)):
                a, b = int(objects[first].parentJoint), int(objects[second].parentJoint)
                if a != b and int(model.parents[a]) != b and int(model.parents[b]) != a:
                    geometry.addCollisionPair(self.pin.CollisionPair(first, second))
        self.geometry = geometry
        self.geometry_data = geometry.createData()
        if safe_q is None:
            arm = kinematics.config.arm
            safe_q = kinematics.q(dict(zip(arm.joints, arm.home, strict=True)))
        default = self._colliding(safe_q)
        for first, second in default:
            geometry.removeCollisionPair(self.pin.CollisionPair(first, second))
        self.geometry_data = geometry.createData()
        # After the pairs at home are found without it: the margin would disable pairs that
        # merely come near there.
        for request in self.geometry_data.collisionRequests:
            request.security_margin = margin_m
        self.disabled_at_home: list[tuple[str, str]] = [self._names(pair) for pair in default]

    @property
    def pair_count(self) -> int:
        """How many pairs of collision shapes are tested."""
        return len(self.geometry.collisionPairs)

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        """The pairs of links (by collision shape name) in contact at ``q``; empty when free."""
        return [self._names(pair) for pair in self._colliding(q)]

    def collides(self, q: np.ndarray) -> bool:
        """Whether any tested pair is in contact at ``q`` (stops at the first: cheaper than
        :meth:`colliding_pairs`, for the many configurations of a move)."""
        model, data = self.kinematics.model, self.kinematics.data
        return bool(self.pin.computeCollisions(model, data, self.geometry, self.geometry_data, q, True))

    def _colliding(self, q: np.ndarray) -> list[tuple[int, int]]:
        model, data = self.kinematics.model, self.kinematics.data
        self.pin.computeCollisions(model, data, self.geometry, self.geometry_data, q, False)
        return [
            (int(pair.first), int(pair.second))
            for index, pair in enumerate(self.geometry.collisionPairs)
            if self.geometry_data.collisionResults[index].isCollision()
        ]

    def _names(self, pair: Sequence[int]) -> tuple[str, str]:
        objects = self.geometry.geometryObjects
        return (str(objects[pair[0]].name), str(objects[pair[1]].name))


def shape_boxes(
    kinematics: Kinematics, q: np.ndarray, frame: str
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The axis-aligned box of every collision shape of the URDF at ``q``, in ``frame`` [m].

    Shape name -> (lower corner, upper corner): each shape's own bounding box, its eight
    corners carried into ``frame``, boxed again (so a little larger than the shape).
    """
    pin = require("pinocchio")
    model, data = kinematics.model, kinematics.data
    geometry = _urdf_geometry(kinematics)
    geometry_data = geometry.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, geometry, geometry_data)
    to_frame = np.linalg.inv(kinematics.frame_pose(q, frame))
    boxes = {}
    for index, shape in enumerate(geometry.geometryObjects):
        local = _box_corners(shape.geometry, to_frame @ np.asarray(geometry_data.oMg[index].homogeneous))
        boxes[str(shape.name)] = (local.min(axis=0), local.max(axis=0))
    return boxes


_COARSE_M = 0.05


@dataclass(frozen=True)
class SceneObstacles:
    """What the arm must keep off round one carrier, in the world frame: named coal shapes.

    Built once per plan and shared by the :class:`SceneCollision` of every CH pose.

    Attributes:
        shapes: (name, coal collision geometry, its translation in the world [m]) per obstacle:
            ``carrier``, ``walls``, ``floor``.
        voxel_m: the side of the carrier octree's voxels [m].
        coarse: the carrier's and the walls' points thinned to one per 5 cm voxel, N x 3 [m]:
            what :meth:`SceneCollision.wrist_free` culls with before coal.
    """

    shapes: tuple[tuple[str, Any, tuple[float, float, float]], ...]
    voxel_m: float
    coarse: np.ndarray

    @classmethod
    def from_points(
        cls,
        carrier_points: np.ndarray,
        blocked_xy: np.ndarray | None = None,
        cell_m: float = 0.05,
        wall_height_m: float = 2.5,
        voxel_m: float = 0.02,
        floor_xy: Sequence[float] | None = None,
    ) -> SceneObstacles:
        """The obstacles from the carrier's cloud and the floor plan's blocked cells.

        Args:
            carrier_points: the carrier's cloud M_C, N x 3 world points [m].
            blocked_xy: centres of the floor plan's blocked cells near the carrier (walls,
                other furniture), M x 2 [m]; each stands as a column from the floor to
                ``wall_height_m``. None or empty: no walls.
            cell_m: the side of those cells [m] (the columns' voxels).
            wall_height_m: how high a blocked cell stands [m].
            voxel_m: the side of the carrier octree's voxels [m].
            floor_xy: (x, y) round which a 10 m floor slab lies under z = 0; None: no floor.
        """
        coal = require("coal")
        shapes: list[tuple[str, Any, tuple[float, float, float]]] = []
        points = np.asarray(carrier_points, dtype=float).reshape(-1, 3)
        solid = [points]
        if len(points):
            shapes.append(("carrier", coal.makeOctree(points, voxel_m), (0.0, 0.0, 0.0)))
        if blocked_xy is not None and len(blocked_xy):
            layers = (np.arange(max(1, math.ceil(wall_height_m / cell_m))) + 0.5) * cell_m
            xy = np.asarray(blocked_xy, dtype=float).reshape(-1, 2)
            columns = np.column_stack([np.repeat(xy, len(layers), axis=0), np.tile(layers, len(xy))])
            shapes.append(("walls", coal.makeOctree(columns, cell_m), (0.0, 0.0, 0.0)))
            solid.append(columns)
        if floor_xy is not None:
            centre = (float(floor_xy[0]), float(floor_xy[1]), -0.05)
            shapes.append(("floor", coal.Box(10.0, 10.0, 0.1), centre))
        return cls(tuple(shapes), float(voxel_m), voxel_centres(np.concatenate(solid), _COARSE_M))


class SceneCollision:
    """Tests configurations of an arm-only model at one CH pose against :class:`SceneObstacles`.

    Only the links that move with the arm's joints are tested (the base and the arm's fixed
    link0 stand where the chassis test put them, off the carrier and the walls).

    Args:
        kinematics: the arm-only model with the base locked at the CH pose (its universe is
            the world, where the obstacles are).
        obstacles: what stands round the carrier.
        margin_m: shapes this close count as touching [m] (see the module docstring).

    Raises:
        IKError: pinocchio has no collision support (see :func:`collision_support`).
    """

    def __init__(
        self,
        kinematics: Kinematics,
        obstacles: SceneObstacles,
        margin_m: float = 0.01,
        shapes: CollisionShapes | None = None,
    ) -> None:
        problem = collision_support()
        if problem:
            raise IKError(f"cannot test scene collision: {problem}")
        self.pin = require("pinocchio")
        self.kinematics = kinematics
        geometry = shapes.geometry(kinematics) if shapes is not None else _urdf_geometry(kinematics)
        objects = geometry.geometryObjects
        moving = [index for index, shape in enumerate(objects) if int(shape.parentJoint) != 0]
        for name, shape, translation in obstacles.shapes:
            placement = self.pin.SE3(np.eye(3), np.array(translation))
            obstacle = geometry.addGeometryObject(self.pin.GeometryObject(name, 0, placement, shape))
            for link in moving:
                geometry.addCollisionPair(self.pin.CollisionPair(link, obstacle))
        self.geometry = geometry
        self.geometry_data = geometry.createData()
        for request in self.geometry_data.collisionRequests:
            request.security_margin = margin_m
        self._coal = require("coal")
        self._request = self._coal.CollisionRequest()
        self._request.security_margin = margin_m
        self._obstacles = [
            (name, shape, self._coal.Transform3s(np.eye(3), np.array(translation)))
            for name, shape, translation in obstacles.shapes
        ]
        self._wrist = self._wrist_shapes()
        self._coarse = obstacles.coarse
        self._floor = any(name == "floor" for name, _, _ in obstacles.shapes)
        self._margin_m = margin_m

    def _wrist_shapes(self) -> list[tuple[str, Any, np.ndarray]]:
        """The shapes rigid with the camera (the last arm joint's link, the hand, the fingers at
        home), each with its placement in the camera's frame."""
        config = self.kinematics.config
        model, data = self.kinematics.model, self.kinematics.data
        home = self.kinematics.q(dict(zip(config.arm.joints, config.arm.home, strict=True)))
        last = model.getJointId(config.arm.joints[-1])
        # Pinocchio numbers joints depth first: the fingers, children of the hand, come after it.
        rigid = set(range(last, model.njoints))
        self.pin.forwardKinematics(model, data, home)
        self.pin.updateGeometryPlacements(model, data, self.geometry, self.geometry_data)
        to_camera = np.linalg.inv(self.kinematics.frame_pose(home, config.camera.frame))
        return [
            (str(shape.name), shape.geometry, to_camera @ np.array(self.geometry_data.oMg[index].homogeneous))
            for index, shape in enumerate(self.geometry.geometryObjects)
            if int(shape.parentJoint) in rigid
        ]

    def wrist_pairs(self, camera_pose: np.ndarray) -> list[tuple[str, str]]:
        """The (shape, obstacle) pairs in contact with the camera at ``camera_pose`` (4x4, world)
        for the shapes rigid with it: whatever IK finds for that pose has them there, so a pose
        with any is refused before IK (``panda_hand_0`` in a shelf's board)."""
        pairs = []
        for name, shape, in_camera in self._wrist:
            placed = np.asarray(camera_pose) @ in_camera
            transform = self._coal.Transform3s(placed[:3, :3].copy(), placed[:3, 3].copy())
            for obstacle, other, where in self._obstacles:
                result = self._coal.CollisionResult()
                if self._coal.collide(shape, transform, other, where, self._request, result):
                    pairs.append((name, obstacle))
        return pairs

    def wrist_free(self, camera_poses: Sequence[np.ndarray]) -> np.ndarray:
        """Which of the camera poses (4x4, world) leave the shapes rigid with the camera free
        (:meth:`wrist_pairs` empty), as a bool mask. A sphere round those shapes culls the poses
        with no obstacle voxel near (most of them) before coal tests the others."""
        from scipy.spatial import cKDTree

        poses = np.asarray(camera_poses, dtype=float).reshape(-1, 4, 4)
        free = np.ones(len(poses), dtype=bool)
        if not len(poses) or not self._wrist:
            return free
        corners = np.concatenate([_box_corners(shape, in_camera) for _, shape, in_camera in self._wrist])
        centre = (corners.min(axis=0) + corners.max(axis=0)) / 2
        radius = float(np.linalg.norm(corners - centre, axis=1).max()) + self._margin_m
        centres = poses[:, :3, :3] @ centre + poses[:, :3, 3]
        near = centres[:, 2] - radius <= self._margin_m if self._floor else np.zeros(len(poses), dtype=bool)
        if len(self._coarse):
            # A coarse voxel's centre stands within half its diagonal of what the voxel holds.
            reach = radius + _COARSE_M * math.sqrt(3) / 2
            counts = cKDTree(self._coarse).query_ball_point(centres, reach, return_length=True)
            near |= np.asarray(counts) > 0
        for index in np.flatnonzero(near):
            free[index] = not self.wrist_pairs(poses[index])
        return free

    @property
    def pair_count(self) -> int:
        """How many (link, obstacle) pairs are tested."""
        return len(self.geometry.collisionPairs)

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        """The (link shape, obstacle) pairs in contact at ``q``; empty when free."""
        model, data = self.kinematics.model, self.kinematics.data
        self.pin.computeCollisions(model, data, self.geometry, self.geometry_data, q, False)
        objects = self.geometry.geometryObjects
        return [
            (str(objects[pair.first].name), str(objects[pair.second].name))
            for index, pair in enumerate(self.geometry.collisionPairs)
            if self.geometry_data.collisionResults[index].isCollision()
        ]

    def collides(self, q: np.ndarray) -> bool:
        """Whether any link touches any obstacle at ``q`` (stops at the first)."""
        model, data = self.kinematics.model, self.kinematics.data
        return bool(self.pin.computeCollisions(model, data, self.geometry, self.geometry_data, q, True))


def _box_corners(shape: Any, placement: np.ndarray) -> np.ndarray:
    """The eight corners of a coal shape's local bounding box, carried by ``placement`` (4x4)."""
    shape.computeLocalAABB()
    low, high = np.asarray(shape.aabb_local.min_), np.asarray(shape.aabb_local.max_)
    corners = np.array(
        [[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
    )
    return np.asarray(corners @ placement[:3, :3].T + placement[:3, 3])


class CollisionShapes:
    """A robot model's collision shapes and self-collision checkers, made once and kept by whoever
    keeps the model (its :class:`~godhs_bt.planning.chassis.ArmReach`, a session's caches').

    Reading the URDF's collision shapes takes some 30 ms, and IK tests the arm-only model of every
    CH pose of every carrier feature planned: every CH pose's model has the same joints (only the
    locked base's placement differs), so one load serves all (:meth:`geometry`, a copy each). A
    self-collision checker depends on the arm's joints only, and its data, written by each test,
    is not to be shared between threads: one per model and thread (:meth:`self_collision`).
    Pickled, it is an empty one.
    """

    def __init__(self) -> None:
        self._geometry: dict[tuple[str, int], Any] = {}
        self._lock = threading.Lock()
        self._checkers = threading.local()

    def geometry(self, kinematics: Kinematics) -> Any:
        """A copy of the URDF's collision shapes for ``kinematics``' model (a pinocchio GeometryModel)."""
        key = (str(kinematics.config.urdf_path), int(kinematics.nq))
        with self._lock:
            loaded = self._geometry.get(key)
        if loaded is None:
            loaded = _urdf_geometry(kinematics)
            with self._lock:
                loaded = self._geometry.setdefault(key, loaded)
        return loaded.copy()

    def self_collision(self, kinematics: Kinematics) -> SelfCollision:
        """The self-collision checker of ``kinematics``' arm (the full model's, base locked at the
        origin), this thread's."""
        key = (str(kinematics.config.urdf_path), tuple(kinematics.joint_names))
        checkers: dict[tuple[str, tuple[str, ...]], SelfCollision] = self._checkers.__dict__.setdefault(
            "by_model", {}
        )
        if key not in checkers:
            checkers[key] = SelfCollision(kinematics.with_base_locked((0.0, 0.0, 0.0)))
        return checkers[key]

    def __reduce__(self) -> tuple[type[CollisionShapes], tuple[()]]:
        return (CollisionShapes, ())


__all__ = [
    "CollisionCheck",
    "CollisionShapes",
    "SceneCollision",
    "SceneObstacles",
    "SelfCollision",
    "collision_support",
    "shape_boxes",
]
