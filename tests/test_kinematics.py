"""Pinocchio's kinematics of DARKO agree with pybullet's on the same URDF."""

from __future__ import annotations

import math

import numpy as np
import pybullet
import pytest

from godhs_bt.planning.kinematics import Kinematics, KinematicsError
from godhs_bt.robots.config import load_robot_config, pybullet_urdf

CONFIG = load_robot_config()
FRAMES = ("camera_optical_frame", "panda_hand", "lidar_link")


@pytest.fixture(scope="module")
def bullet() -> tuple[int, int, dict[str, int], dict[str, int]]:
    client = pybullet.connect(pybullet.DIRECT)
    robot = pybullet.loadURDF(str(pybullet_urdf(CONFIG)), useFixedBase=True, physicsClientId=client)
    joints, links = {}, {}
    for index in range(pybullet.getNumJoints(robot, physicsClientId=client)):
        info = pybullet.getJointInfo(robot, index, physicsClientId=client)
        joints[info[1].decode()] = index
        links[info[12].decode()] = index
    yield client, robot, joints, links
    pybullet.disconnect(client)


def _pose_error(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    position_mm = float(np.linalg.norm(a[:3, 3] - b[:3, 3]) * 1000)
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1) / 2
    return position_mm, math.degrees(math.acos(max(-1.0, min(1.0, cos))))


def test_frames_agree_with_pybullet_over_200_random_configurations(bullet) -> None:
    client, robot, joints, links = bullet
    kinematics = Kinematics(CONFIG)
    rng = np.random.default_rng(7)
    worst = (0.0, 0.0)
    for _ in range(200):
        values = {}
        for name in kinematics.joint_names:
            low, high = kinematics.joint_limits(name)
            low, high = max(low, -5.0), min(high, 5.0)
            values[name] = float(rng.uniform(low, high))
            pybullet.resetJointState(robot, joints[name], values[name], physicsClientId=client)
        q = kinematics.q(values)
        for frame in FRAMES:
            state = pybullet.getLinkState(
                robot, links[frame], computeForwardKinematics=True, physicsClientId=client
            )
            pose = np.eye(4)
            pose[:3, :3] = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
            pose[:3, 3] = state[4]
            error = _pose_error(kinematics.frame_pose(q, frame), pose)
            worst = (max(worst[0], error[0]), max(worst[1], error[1]))
    assert worst[0] < 1.0, f"position error {worst[0]:.3f} mm"
    assert worst[1] < 0.1, f"orientation error {worst[1]:.4f} deg"


def test_arm_only_model_at_a_locked_base_pose_matches_the_full_model() -> None:
    full = Kinematics(CONFIG)
    base = (1.5, -0.7, 0.9)
    arm = full.with_base_locked(base)
    assert arm.joint_names[:7] == list(CONFIG.arm.joints)
    assert not set(CONFIG.base.joints) & set(arm.joint_names)
    values = dict(zip(CONFIG.arm.joints, CONFIG.arm.home, strict=True))
    q_full = full.q({**values, "base_x": base[0], "base_y": base[1], "base_yaw": base[2]})
    for frame in FRAMES:
        error = _pose_error(full.frame_pose(q_full, frame), arm.frame_pose(arm.q(values), frame))
        assert error[0] < 1e-6 and error[1] < 1e-6


def test_the_arm_is_mounted_at_the_rbkairos_pose() -> None:
    kinematics = Kinematics(CONFIG)
    mount = kinematics.frame_pose(kinematics.q(), "panda_link0")
    np.testing.assert_allclose(mount[:3, 3], [-0.2731, 0.0, 0.56162], atol=1e-9)
    np.testing.assert_allclose(mount[:3, :3], [[-1, 0, 0], [0, -1, 0], [0, 0, 1]], atol=1e-9)


def test_the_optical_frame_looks_along_the_hand() -> None:
    kinematics = Kinematics(CONFIG)
    q = kinematics.q(dict(zip(CONFIG.arm.joints, CONFIG.arm.home, strict=True)))
    hand = kinematics.frame_pose(q, "panda_hand")
    camera = kinematics.frame_pose(q, "camera_optical_frame")
    np.testing.assert_allclose(camera[:3, 2], hand[:3, 2], atol=1e-9)  # +z along the optical axis


def test_unknown_names_list_the_valid_ones() -> None:
    kinematics = Kinematics(CONFIG)
    with pytest.raises(KinematicsError) as info:
        kinematics.q({"panda_joint9": 0.0})
    assert "panda_joint7" in (info.value.choices or [])
    with pytest.raises(KinematicsError, match="unknown frame 'hnd'"):
        kinematics.frame_pose(kinematics.q(), "hnd")
    with pytest.raises(KinematicsError, match="12 values"):
        kinematics.frame_pose(np.zeros(3), "panda_hand")


def test_frame_jacobian_matches_finite_differences_of_forward_kinematics() -> None:
    arm = Kinematics(CONFIG).with_base_locked((0.3, -0.4, 1.1))
    rng = np.random.default_rng(3)
    q = arm.q(dict(zip(CONFIG.arm.joints, CONFIG.arm.home, strict=True)))
    q[:7] += rng.uniform(-0.3, 0.3, 7)
    frame = "camera_optical_frame"
    jacobian = arm.frame_jacobian(q, frame, reference="local_world_aligned")
    assert jacobian.shape == (6, arm.nq)
    step = 1e-6
    pose = arm.frame_pose(q, frame)
    for column in range(arm.nq):
        moved = q.copy()
        moved[column] += step
        after = arm.frame_pose(moved, frame)
        linear = (after[:3, 3] - pose[:3, 3]) / step
        skew = (after[:3, :3] @ pose[:3, :3].T - np.eye(3)) / step
        angular = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
        np.testing.assert_allclose(jacobian[:3, column], linear, atol=1e-5)
        np.testing.assert_allclose(jacobian[3:, column], angular, atol=1e-5)
    local = arm.frame_jacobian(q, frame)
    rotation = pose[:3, :3]
    np.testing.assert_allclose(local[:3], rotation.T @ jacobian[:3], atol=1e-9)
    np.testing.assert_allclose(local[3:], rotation.T @ jacobian[3:], atol=1e-9)
    with pytest.raises(KinematicsError, match="unknown reference frame 'body'"):
        arm.frame_jacobian(q, frame, reference="body")


def test_the_reach_bound_is_never_exceeded_and_is_the_sum_of_the_panda_links() -> None:
    arm = Kinematics(CONFIG).with_base_locked((0.0, 0.0, 0.0))
    bound = arm.reach_bound("panda_joint1", "camera_optical_frame")
    # Panda: 0.316 + 0.0825 + hypot(0.0825, 0.384) + 0.088 to joint 7, then the rigid hand to the camera.
    link7 = arm.frame_pose(arm.q(), "panda_link7")
    camera = arm.frame_pose(arm.q(), "camera_optical_frame")
    expected = 0.316 + 0.0825 + math.hypot(0.0825, 0.384) + 0.088
    expected += float(np.linalg.norm((np.linalg.inv(link7) @ camera)[:3, 3]))
    assert bound == pytest.approx(expected, abs=1e-6)
    rng = np.random.default_rng(0)
    shoulder = arm.frame_pose(arm.q(), "panda_link1")[:3, 3]
    for _ in range(500):
        q = arm.q()
        for name in CONFIG.arm.joints:
            q[arm.q_index(name)] = rng.uniform(*arm.joint_limits(name))
        assert np.linalg.norm(arm.frame_pose(q, "camera_optical_frame")[:3, 3] - shoulder) <= bound
    with pytest.raises(KinematicsError, match="not moved by joint 'panda_joint7'"):
        arm.reach_bound("panda_joint7", "panda_link1")
