"""DARKO's kinematics in pinocchio, built from the same URDF that pybullet loads.

The full model has the base joints (x, y, yaw) followed by the Panda's joints;
:meth:`Kinematics.with_base_locked` gives the arm-only model at a fixed chassis
pose, which is what inverse kinematics for one CH pose needs. Joints and frames
are looked up by name; configurations are passed as name -> value mappings or
as vectors in the model's own order (:attr:`Kinematics.joint_names`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from godhs_bt.deps import require
from godhs_bt.errors import GodhsError
from godhs_bt.robots.config import RobotConfig, package_dirs


class KinematicsError(GodhsError):
    """An unknown joint or frame, or a configuration of the wrong size."""


class Kinematics:
    """Forward kinematics of DARKO (or of its arm at a locked base pose).

    Args:
        config: the robot parameters (for the URDF and the base joint names).
    """

    def __init__(self, config: RobotConfig, _model: Any = None) -> None:
        self.pin = require("pinocchio")
        self.config = config
        if _model is None:
            _model = self.pin.buildModelFromUrdf(str(config.urdf_path))
        self.model = _model
        self.data = self.model.createData()
        # Every joint of the URDF here is one-dimensional (prismatic or revolute).
        self.joint_names: list[str] = [self.model.names[i] for i in range(1, self.model.njoints)]

    @property
    def nq(self) -> int:
        return int(self.model.nq)

    def with_base_locked(self, base_pose: Sequence[float]) -> Kinematics:
        """The arm-only model with the base fixed at ``base_pose`` = (x [m], y [m], yaw [rad])."""
        reference = self.pin.neutral(self.model)
        for name, value in zip(self.config.base.joints, base_pose, strict=True):
            reference[self.q_index(name)] = value
        locked = [self._joint_id(name) for name in self.config.base.joints]
        reduced = self.pin.buildReducedModel(self.model, locked, reference)
        return Kinematics(self.config, _model=reduced)

    def q(self, values: Mapping[str, float] | None = None) -> np.ndarray:
        """A configuration vector: the model's neutral one with ``values`` (joint name -> value) set."""
        q = np.array(self.pin.neutral(self.model), dtype=float)
        for name, value in (values or {}).items():
            q[self.q_index(name)] = value
        return q

    def frame_pose(self, q: np.ndarray, frame: str) -> np.ndarray:
        """The 4x4 pose of ``frame`` in the world for configuration ``q``."""
        self._check_size(q)
        frame_id = self._frame_id(frame)
        self.pin.forwardKinematics(self.model, self.data, q)
        placement = self.pin.updateFramePlacement(self.model, self.data, frame_id)
        return np.array(placement.homogeneous)

    def frame_jacobian(self, q: np.ndarray, frame: str, reference: str = "local") -> np.ndarray:
        """The 6 x nv Jacobian of ``frame`` at ``q``: rows (linear [m], angular [rad]) per joint velocity.

        Args:
            q: a configuration in the model's order.
            frame: the frame's name.
            reference: where the twist is expressed: ``local`` (the frame's own axes, what the
                SE(3) log error of :mod:`godhs_bt.planning.ik` needs), ``local_world_aligned``
                (the frame's origin, the world's axes) or ``world`` (the world's origin and axes).
        """
        self._check_size(q)
        references = {
            "local": self.pin.ReferenceFrame.LOCAL,
            "local_world_aligned": self.pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
            "world": self.pin.ReferenceFrame.WORLD,
        }
        if reference not in references:
            raise KinematicsError(f"unknown reference frame '{reference}'", choices=references)
        frame_id = self._frame_id(frame)
        return np.array(
            self.pin.computeFrameJacobian(self.model, self.data, q, frame_id, references[reference])
        )

    def joint_limits(self, name: str) -> tuple[float, float]:
        """(lower, upper) limit of a joint [rad or m]."""
        index = self.q_index(name)
        return float(self.model.lowerPositionLimit[index]), float(self.model.upperPositionLimit[index])

    def q_index(self, name: str) -> int:
        """Where joint ``name`` sits in a configuration (and, all joints being 1-DoF, a velocity)."""
        return int(self.model.joints[self._joint_id(name)].idx_q)

    def reach_bound(self, joint: str, frame: str) -> float:
        """An upper bound on the distance from ``joint``'s origin to ``frame``'s origin [m].

        The sum of the link lengths between them (triangle inequality), plus the travel of any
        prismatic joint on the way, so no configuration puts ``frame`` farther than this: a
        target beyond it is out of reach, not a failure of a solver.

        Raises:
            KinematicsError: unknown names, or ``frame`` does not move with ``joint``.
        """
        top = self._joint_id(joint)
        frame_obj = self.model.frames[self._frame_id(frame)]
        bound = float(np.linalg.norm(frame_obj.placement.translation))
        current = int(frame_obj.parentJoint)
        while current != top:
            if current == 0:
                raise KinematicsError(f"frame '{frame}' is not moved by joint '{joint}'")
            bound += float(np.linalg.norm(self.model.jointPlacements[current].translation))
            if "Prismatic" in self.model.joints[current].shortname():
                index = int(self.model.joints[current].idx_q)
                bound += float(
                    max(abs(self.model.lowerPositionLimit[index]), abs(self.model.upperPositionLimit[index]))
                )
            current = int(self.model.parents[current])
        return bound

    def _check_size(self, q: np.ndarray) -> None:
        if len(q) != self.nq:
            raise KinematicsError(
                f"a configuration has {self.nq} values ({', '.join(self.joint_names)}), got {len(q)}"
            )

    def _joint_id(self, name: str) -> int:
        if not self.model.existJointName(name):
            raise KinematicsError(f"unknown joint '{name}'", choices=self.joint_names)
        return int(self.model.getJointId(name))

    def _frame_id(self, name: str) -> int:
        if not self.model.existFrame(name):
            raise KinematicsError(f"unknown frame '{name}'", choices=[f.name for f in self.model.frames])
        return int(self.model.getFrameId(name))


__all__ = ["Kinematics", "KinematicsError", "package_dirs"]
