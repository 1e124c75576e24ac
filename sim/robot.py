"""The robot's body in the physics: its body ID, joints and links by name, and its parameters.

The parts of the simulated DARKO (base, arm, sensors) and the carriers, which name the
robot when it blocks a door, take this small handle rather than the world. Joints and
links are looked up by name, never by index, so the pybullet model and the pinocchio
model of the same URDF agree.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from godhs_bt.errors import WorldError
from godhs_bt.robots.config import RobotConfig, pybullet_urdf

from .physics import Physics


class Robot:
    """DARKO loaded into a physics client, its base at ``start`` and its arm at home.

    Args:
        physics: the physics handle to load it into.
        config: the robot parameters.
        start: the base's initial (x, y, yaw) [m, m, rad].

    Attributes:
        body: the robot's body ID.
        config: the robot parameters.
        joints: joint name -> pybullet joint index.
        links: link name (a URDF frame) -> pybullet link index.
    """

    def __init__(self, physics: Physics, config: RobotConfig, start: Sequence[float]) -> None:
        self.physics = physics
        self.config = config
        p, c = physics.p, physics.client
        # Headless frames are rendered by TinyRenderer, for which the detailed meshes are costly.
        urdf = pybullet_urdf(config, collision_visuals=not physics.gui)
        self.body = int(p.loadURDF(str(urdf), useFixedBase=True, physicsClientId=c))
        # The robot's own collision group, which it shares with nothing: contacts are unchanged, and
        # the LiDAR's rays leave it out with one mask instead of re-casting the rays that hit it.
        for link in range(-1, p.getNumJoints(self.body, physicsClientId=c)):
            p.setCollisionFilterGroupMask(
                self.body, link, physics.robot_collision_group, -1, physicsClientId=c
            )
        self.joints: dict[str, int] = {}
        self.links: dict[str, int] = {}
        for index in range(p.getNumJoints(self.body, physicsClientId=c)):
            info = p.getJointInfo(self.body, index, physicsClientId=c)
            self.joints[info[1].decode()] = index
            self.links[info[12].decode()] = index
        self.reset_joints(config.base.joints, start)
        self.reset_joints(config.arm.joints, config.arm.home)

    def joint_index(self, name: str) -> int:
        """pybullet's index of a joint, looked up by name."""
        try:
            return self.joints[name]
        except KeyError:
            raise WorldError(f"DARKO has no joint '{name}'", choices=self.joints) from None

    def link_index(self, name: str) -> int:
        """pybullet's index of a link (a URDF frame), looked up by name."""
        try:
            return self.links[name]
        except KeyError:
            raise WorldError(f"DARKO has no link '{name}'", choices=self.links) from None

    def joint_positions(self, names: Sequence[str]) -> list[float]:
        """The positions of the joints ``names``, in that order [rad or m]."""
        p, c = self.physics.p, self.physics.client
        if not names:
            return []
        states = p.getJointStates(self.body, [self.joint_index(n) for n in names], physicsClientId=c)
        return [float(state[0]) for state in states]

    def reset_joints(self, names: Sequence[str], positions: Sequence[float]) -> None:
        """Put the joints ``names`` at ``positions`` at once, without simulating the way there."""
        p, c = self.physics.p, self.physics.client
        indices = [self.joint_index(name) for name in names]
        if len(indices) != len(positions):
            raise ValueError(f"{len(indices)} joints and {len(positions)} positions")
        if not indices:
            return
        # One call for all of them: the arm's kinematic checks put it somewhere new several times a
        # tick, and a call per joint cost five times as much.
        p.resetJointStatesMultiDof(
            self.body, indices, [[float(value)] for value in positions], physicsClientId=c
        )

    def link_pose(self, link: str) -> np.ndarray:
        """The pose of one of the robot's links (a URDF frame) in the world, 4x4 homogeneous."""
        p = self.physics.p
        state = p.getLinkState(
            self.body,
            self.link_index(link),
            computeForwardKinematics=True,
            physicsClientId=self.physics.client,
        )
        # Entries 4 and 5 are the URDF link frame; 0 and 1 would be its centre of mass.
        pose = np.eye(4)
        pose[:3, :3] = np.reshape(p.getMatrixFromQuaternion(state[5]), (3, 3))
        pose[:3, 3] = state[4]
        return pose
