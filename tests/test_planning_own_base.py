"""What the robot's own base hides of a view (godhs_bt.planning.own_base)."""

from __future__ import annotations

import math

import numpy as np

from godhs_bt.planning.chassis import CHPose
from godhs_bt.planning.own_base import SIGHT_SAMPLES, hidden_shares
from godhs_bt.planning.viewpoints import EEPose

# DARKO's base_link box (darko.urdf): 0.76 x 0.665 m, from 0.02 to 0.56 m up.
BOX = ((-0.38, -0.3325, 0.02), (0.38, 0.3325, 0.56))


def _strip(x: float, ys: tuple[float, float], z: float, count: int = 10) -> np.ndarray:
    return np.column_stack([np.full(count, x), np.linspace(*ys, count), np.full(count, z)])


def test_a_camera_beside_the_base_looking_across_it_sees_nothing_behind_it() -> None:
    camera = EEPose(0.0, 0.6, 0.4, psi=-math.pi / 2)  # beside the base's left, looking right
    behind = _strip(0.0, (-0.8, -1.0), 0.3)  # beyond the base's right side
    shares = hidden_shares([CHPose(0.0, 0.0, 0.0)], [camera], [behind], BOX)
    assert shares.shape == (1, 1) and shares[0, 0] == 1.0
    # Above the base's top, the same points over it are in view.
    high = EEPose(0.0, 0.6, 1.3, theta=-math.radians(40), psi=-math.pi / 2)
    assert hidden_shares([CHPose(0.0, 0.0, 0.0)], [high], [_strip(0.0, (-1.4, -1.6), 0.3)], BOX)[0, 0] == 0.0


def test_the_base_hides_what_is_on_its_far_side_whichever_way_it_faces() -> None:
    camera = EEPose(1.0, 0.0, 0.4, psi=math.pi)  # looking along -x at points at x = -1
    points = _strip(-1.0, (-0.2, 0.2), 0.3)
    poses = [CHPose(0.0, 0.0, theta) for theta in (0.0, math.pi / 2, 2.0)]
    np.testing.assert_allclose(hidden_shares(poses, [camera], [points], BOX)[:, 0], 1.0)
    # The base moved aside hides nothing; half across the line of sight, about half.
    aside = hidden_shares(
        [CHPose(0.0, 1.0, 0.0), CHPose(0.0, 0.5, 0.0)], [camera], [_strip(-1.0, (0.0, 1.0), 0.3, 20)], BOX
    )
    assert aside[0, 0] < 0.3 and 0.3 < aside[1, 0] < 0.8


def test_the_floor_the_base_stands_on_is_left_out_of_the_share() -> None:
    camera = EEPose(0.0, 0.6, 1.3, theta=-math.radians(80), psi=-math.pi / 2)
    under = _strip(0.0, (-0.3, 0.3), 0.05)
    assert hidden_shares([CHPose(0.0, 0.0, 0.0)], [camera], [under], BOX)[0, 0] == 0.0


def test_only_the_pairs_asked_for_are_tested_and_many_points_are_sampled() -> None:
    camera = EEPose(0.0, 0.6, 0.4, psi=-math.pi / 2)
    many = _strip(0.0, (-0.8, -1.0), 0.3, 10 * SIGHT_SAMPLES)
    poses = [CHPose(0.0, 0.0, 0.0), CHPose(0.0, 0.0, 0.0)]
    shares = hidden_shares(
        poses, [camera, camera], [many, np.zeros((0, 3))], BOX, np.array([[True, True], [False, True]])
    )
    assert shares.tolist() == [[1.0, 0.0], [0.0, 0.0]]
