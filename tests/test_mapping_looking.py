"""The wrist camera's look-out pose and where panda_joint1 turns the view."""

from __future__ import annotations

import math

import pytest

from godhs_bt.mapping.looking import JOINT1_LIMIT_RAD, LOOK_POSE, LOOK_TURNS_RAD, joint1_towards, look_joints


def test_the_look_pose_turns_only_panda_joint1_within_its_limit() -> None:
    assert look_joints(LOOK_POSE, 1.0) == [1.0, *LOOK_POSE[1:]]
    assert look_joints(LOOK_POSE, 4.0)[0] == JOINT1_LIMIT_RAD
    assert look_joints(LOOK_POSE, -4.0)[0] == -JOINT1_LIMIT_RAD
    assert all(abs(turn) <= JOINT1_LIMIT_RAD for turn in LOOK_TURNS_RAD)


@pytest.mark.parametrize(
    ("base", "point", "joint1"),
    [
        ((0.0, 0.0, 0.0), (-1.0, 0.0), 0.0),  # the arm is mounted facing backwards
        ((0.0, 0.0, 0.0), (1.0, 0.0), -math.pi),
        ((0.0, 0.0, 0.0), (0.0, -1.0), math.pi / 2),
        ((1.0, 1.0, math.pi / 2), (1.0, 0.0), 0.0),
    ],
)
def test_panda_joint1_turns_the_camera_to_a_point(
    base: tuple[float, float, float], point: tuple[float, float], joint1: float
) -> None:
    assert joint1_towards(base, *point) == pytest.approx(joint1)
