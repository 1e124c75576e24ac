"""The robot handle: DARKO's joints and links looked up by name."""

from __future__ import annotations

import pytest

from godhs_bt.errors import WorldError
from godhs_bt.sim.world import DarkoWorld


def test_joints_and_links_are_looked_up_by_name() -> None:
    with DarkoWorld() as world:
        assert world.robot.joint_index("panda_joint1") != world.robot.joint_index("base_yaw")
        with pytest.raises(WorldError) as info:
            world.robot.joint_index("elbow")
        assert "panda_joint4" in (info.value.choices or [])
        assert world.robot.link_index("camera_optical_frame") >= 0
        with pytest.raises(WorldError, match="no link 'wrist'"):
            world.robot.link_index("wrist")


def test_it_starts_at_the_start_with_the_arm_at_home() -> None:
    with DarkoWorld(start=(1.0, -2.0, 0.5)) as world:
        config = world.config
        assert world.robot.joint_positions(config.base.joints) == pytest.approx([1.0, -2.0, 0.5])
        assert world.robot.joint_positions(config.arm.joints) == pytest.approx(config.arm.home)
        pose = world.robot.link_pose("base_link")
        assert pose[:2, 3] == pytest.approx([1.0, -2.0], abs=1e-6)
