"""Looking out with the wrist camera: the arm's look-out pose and where panda_joint1 turns the view.

DARKO's only camera is on the Panda's hand. To see a room the robot holds the arm in a pose whose
camera looks out over the floor and turns the arm's first joint, which turns the view round the
base without the arm leaving the base's footprint. The exploration looks around this way, and
GetCarrierPCL turns the camera to a carrier it looks at again.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

# The Panda's pose whose wrist camera looks out over the floor, 18 deg down, from 1.7 m right above
# the arm's mount: the arm stands nearly upright, every link within 0.11 m of panda_joint1's axis, so
# turning that joint turns the view while the arm stays inside the base's footprint; the robot looks
# around, and drives through doorways, without touching a wall.
LOOK_POSE = [0.0, -0.26, 0.0, -0.2, 0.0, 1.2, 0.785]
# panda_joint1 positions of a look-around [rad]: with the D435's 87 deg, five views cover the circle.
LOOK_TURNS_RAD = [2.8, 1.4, 0.0, -1.4, -2.8]
# panda_joint1's limit, less a margin [rad].
JOINT1_LIMIT_RAD = 2.85


def look_joints(look_pose: Sequence[float], joint1: float) -> list[float]:
    """The arm's look pose with panda_joint1 at ``joint1`` (within its limit) [rad]."""
    pose = [float(v) for v in look_pose]
    pose[0] = max(-JOINT1_LIMIT_RAD, min(JOINT1_LIMIT_RAD, joint1))
    return pose


def joint1_towards(base_pose: tuple[float, float, float], x: float, y: float) -> float:
    """panda_joint1 in the look pose for the camera to look at (x, y) from ``base_pose`` [rad]:
    it looks along yaw + pi + panda_joint1 (the arm is mounted facing backwards)."""
    bx, by, yaw = base_pose
    return (math.atan2(y - by, x - bx) - yaw) % math.tau - math.pi


__all__ = ["JOINT1_LIMIT_RAD", "LOOK_POSE", "LOOK_TURNS_RAD", "joint1_towards", "look_joints"]
