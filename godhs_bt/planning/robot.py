"""DARKO as the planners see it: its kinematics and its arm's reach, made together.

Every stage of the pose planner and every route planner asks for both: the kinematics for IK and
the base's footprint, the reach for the fast test of which CH poses reach an EE pose and for the
folded arm's overhang a route keeps off. The reach samples 4000 arm configurations (about a
second), so a session builds the model once and keeps it (:meth:`godhs_bt.caches.Caches.robot_model`).
"""

from __future__ import annotations

from typing import NamedTuple

from godhs_bt.planning.chassis import ArmReach
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.robots.config import load_robot_config


class RobotModel(NamedTuple):
    """DARKO's full kinematic model and its arm's reach (:class:`~godhs_bt.planning.chassis.ArmReach`)."""

    kinematics: Kinematics
    reach: ArmReach


def robot_model(urdf: str | None = None) -> RobotModel:
    """The model of the robot of ``urdf`` (None: darko.yaml's), built now."""
    kinematics = Kinematics(load_robot_config(urdf) if urdf else load_robot_config())
    return RobotModel(kinematics, ArmReach.from_kinematics(kinematics))


__all__ = ["RobotModel", "robot_model"]
