"""Self-collision of DARKO from the collision geometry of its URDF (pinocchio + coal).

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
Scene collisions (arm against the carrier) are not tested here.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from godhs_bt.deps import require
from godhs_bt.planning.errors import IKError
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.robots.config import package_dirs


def collision_support() -> str:
    """Empty when pinocchio can test collisions here; else why not (for docs and results)."""
    pin = require("pinocchio")
    if not (bool(getattr(pin, "WITH_COLLISION", False)) or bool(getattr(pin, "WITH_HPP_FCL", False))):
        return "the installed pinocchio is built without collision support (coal / hpp-fcl)"
    return ""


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
        geometry = self.pin.buildGeomFromUrdf(
            model, str(kinematics.config.urdf_path), self.pin.COLLISION, package_dirs=package_dirs()
        )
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
    geometry = pin.buildGeomFromUrdf(
        model, str(kinematics.config.urdf_path), pin.COLLISION, package_dirs=package_dirs()
    )
    geometry_data = geometry.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, geometry, geometry_data)
    to_frame = np.linalg.inv(kinematics.frame_pose(q, frame))
    boxes = {}
    for index, shape in enumerate(geometry.geometryObjects):
        shape.geometry.computeLocalAABB()
        low, high = np.asarray(shape.geometry.aabb_local.min_), np.asarray(shape.geometry.aabb_local.max_)
        corners = np.array(
            [[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
        )
        placement = geometry_data.oMg[index]
        world = corners @ np.asarray(placement.rotation).T + np.asarray(placement.translation)
        local = world @ to_frame[:3, :3].T + to_frame[:3, 3]
        boxes[str(shape.name)] = (local.min(axis=0), local.max(axis=0))
    return boxes


__all__ = ["SelfCollision", "collision_support", "shape_boxes"]
