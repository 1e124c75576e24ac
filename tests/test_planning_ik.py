"""Levenberg-Marquardt IK of DARKO's arm: FK(IK(T)) = T whenever it reports success."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from godhs_bt.planning.collision import SelfCollision
from godhs_bt.planning.errors import IKError
from godhs_bt.planning.ik import IKOptions, IKSolver, pose_error
from godhs_bt.planning.kinematics import Kinematics, KinematicsError
from godhs_bt.robots.config import load_robot_config

CONFIG = load_robot_config()
FRAME = CONFIG.camera.frame
TOLERANCE = (1e-3, math.radians(0.5))


@pytest.fixture(scope="module")
def arm() -> Kinematics:
    return Kinematics(CONFIG).with_base_locked((0.5, -0.2, 0.3))


@pytest.fixture(scope="module")
def checker(arm: Kinematics) -> SelfCollision:
    return SelfCollision(arm)


def _within_limits(arm: Kinematics, q: np.ndarray) -> bool:
    return all(
        arm.joint_limits(name)[0] - 1e-12 <= q[arm.q_index(name)] <= arm.joint_limits(name)[1] + 1e-12
        for name in arm.joint_names
    )


def _random_target(rng: np.random.Generator, center: np.ndarray, distance_m: float) -> np.ndarray:
    """A pose at ``distance_m`` from ``center`` in a random direction, with a random orientation."""
    direction = rng.normal(size=3)
    target = np.eye(4)
    target[:3, :3] = Rotation.random(random_state=int(rng.integers(1 << 30))).as_matrix()
    target[:3, 3] = center + direction / np.linalg.norm(direction) * distance_m
    return target


def test_fk_of_ik_matches_poses_of_random_collision_free_configurations(arm, checker) -> None:
    solver = IKSolver(arm, self_collision=checker)
    rng = np.random.default_rng(11)
    results = []
    while len(results) < 60:
        q = solver.random_configuration(rng)
        if checker.colliding_pairs(q):
            continue
        target = arm.frame_pose(q, FRAME)
        result = solver.solve(target)
        results.append(result)
        assert _within_limits(arm, result.q), result.q
        if result.success:
            position, orientation = pose_error(arm.frame_pose(result.q, FRAME), target)
            assert position <= TOLERANCE[0] and orientation <= TOLERANCE[1]
            assert result.position_error_m == pytest.approx(position)
            assert result.self_collision_checked and not checker.colliding_pairs(result.q)
            assert not result.reason
        else:
            assert result.reason
    rate = sum(r.success for r in results) / len(results)
    assert rate >= 0.9, f"success rate {rate:.2f}"


def test_targets_beyond_the_reach_bound_fail_with_that_reason(arm) -> None:
    solver = IKSolver(arm)
    rng = np.random.default_rng(2)
    shoulder = solver.shoulder_position()
    for _ in range(20):
        target = _random_target(rng, shoulder, solver.reach_m * rng.uniform(1.01, 3))
        result = solver.solve(target)
        assert not result.success
        assert "beyond the arm's reach bound" in result.reason
        assert result.iterations == 0


def test_a_sample_of_failures_within_the_bound_also_fails_with_ten_times_the_effort(arm) -> None:
    """Failures inside the reach bound are checked by a much stronger search (no proof, evidence)."""
    solver = IKSolver(arm)
    strong = IKSolver(arm, options=IKOptions(max_iterations=300, random_seeds=40, rng_seed=9))
    rng = np.random.default_rng(3)
    shoulder = solver.shoulder_position()
    failures = []
    while len(failures) < 6:
        target = _random_target(rng, shoulder, solver.reach_m * rng.uniform(0.6, 1.0))
        result = solver.solve(target)
        if not result.success:
            assert "no seed of 10 converged" in result.reason
            failures.append(target)
    confirmed = sum(not strong.solve(target).success for target in failures)
    assert confirmed >= 5


def test_seeds_that_stall_are_given_up_early_and_reach_what_patient_seeds_reach(arm) -> None:
    stalling = IKSolver(arm)
    patient = IKSolver(arm, options=IKOptions(stall_iterations=0))
    rng = np.random.default_rng(17)
    shoulder = stalling.shoulder_position()
    solved = {"stalling": 0, "patient": 0}
    iterations = {"stalling": 0, "patient": 0}
    for _ in range(40):
        # Half of these are poses the arm reaches, half lie within its bound but out of reach.
        target = _random_target(rng, shoulder, stalling.reach_m * rng.uniform(0.3, 1.0))
        for name, solver in (("stalling", stalling), ("patient", patient)):
            result = solver.solve(target)
            solved[name] += result.success
            iterations[name] += result.iterations
    assert solved["stalling"] >= solved["patient"] - 1
    assert iterations["stalling"] < 0.8 * iterations["patient"]


def test_joint_limits_hold_when_the_target_pulls_the_arm_against_them(arm) -> None:
    solver = IKSolver(arm, options=IKOptions(random_seeds=2))
    shoulder = solver.shoulder_position()
    target = np.eye(4)
    target[:3, 3] = shoulder + np.array([0.0, 0.0, -0.5])  # down through the base: against joints 2 and 4
    result = solver.solve(target)
    assert _within_limits(arm, result.q)


def test_the_fingers_keep_their_seed_values(arm) -> None:
    solver = IKSolver(arm)
    q = solver.random_configuration(np.random.default_rng(5))
    target = arm.frame_pose(q, FRAME)
    seed = arm.q({"panda_finger_joint1": 0.03, "panda_finger_joint2": 0.02})
    result = solver.solve(target, seed=seed)
    assert result.q[arm.q_index("panda_finger_joint1")] == 0.03
    assert result.q[arm.q_index("panda_finger_joint2")] == 0.02


def test_bad_requests_name_what_is_wrong(arm) -> None:
    solver = IKSolver(arm)
    with pytest.raises(IKError, match="finite 4x4 pose"):
        solver.solve(np.eye(3))
    skewed = np.eye(4)
    skewed[0, 0] = 2.0
    with pytest.raises(IKError, match="rigid transform"):
        solver.solve(skewed)
    with pytest.raises(KinematicsError, match="an IK seed has 9 values"):
        solver.solve(np.eye(4), seed=np.zeros(7))
    with pytest.raises(KinematicsError, match="unknown frame 'cam'"):
        IKSolver(arm, frame="cam")
    with pytest.raises(IKError, match="max_iterations must be a whole number"):
        IKOptions(max_iterations=0)
    with pytest.raises(IKError, match="position_tolerance_m must be a positive number"):
        IKOptions(position_tolerance_m=-1.0)
    with pytest.raises(IKError, match="stall_ratio must lie between 0 and 1"):
        IKOptions(stall_ratio=1.5)
    with pytest.raises(IKError, match="stall_iterations must be a whole number >= 0"):
        IKOptions(stall_iterations=-2)


def test_a_target_inside_the_base_is_refused_for_self_collision_not_reported_reached(arm, checker) -> None:
    values = dict(zip(CONFIG.arm.joints, (2.9, 1.6, 0.0, -0.5, 0.0, 1.5, 0.0), strict=True))
    q = arm.q(values)
    assert checker.colliding_pairs(q)
    result = IKSolver(arm, self_collision=checker).solve(arm.frame_pose(q, FRAME))
    if result.success:
        assert not checker.colliding_pairs(result.q)
    else:
        assert "collides with the robot itself" in result.reason
        assert result.colliding_pairs
