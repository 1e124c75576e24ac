"""The base's trail and the way back along it."""

from __future__ import annotations

import itertools
import math

import pytest

from godhs_bt.navigation.trail import MAX_POSES, Trail, retrace_poses


def _driven(*poses: tuple[float, float, float]) -> Trail:
    trail = Trail()
    for a, b in itertools.pairwise(poses):
        trail = trail.moved(a, b)
    return trail


def test_motions_from_the_trail_s_end_extend_it_and_others_start_a_new_one() -> None:
    trail = _driven((0, 0, 0), (1, 0, 0), (1, 0, math.pi / 2), (1, 1, math.pi / 2))
    assert trail.poses == ((0, 0, 0), (1, 0, 0), (1, 0, math.pi / 2), (1, 1, math.pi / 2))
    assert trail.length_m() == pytest.approx(2.0)
    # Something moved the base to (5, 5) unseen: the next motion starts a new trail.
    assert trail.moved((5, 5, 0), (6, 5, 0)).poses == ((5, 5, 0), (6, 5, 0))
    # A motion that went nowhere changes nothing.
    assert trail.moved((1, 1, math.pi / 2), (1, 1, math.pi / 2)) is trail


def test_a_trail_keeps_its_last_poses() -> None:
    trail = _driven(*[(float(i), 0.0, 0.0) for i in range(MAX_POSES + 10)])
    assert len(trail.poses) == MAX_POSES and trail.poses[-1][0] == MAX_POSES + 9


def test_the_way_back_retraces_at_least_the_distance_asked_one_pose_at_a_time() -> None:
    trail = _driven((0, 0, 0), (1, 0, 0), (1.5, 0, 0), (2, 0, 0))
    back, left = retrace_poses(trail, (2, 0, 0), 0.8)
    assert back == [(1.5, 0, 0), (1, 0, 0)]
    assert left.poses == ((0, 0, 0), (1, 0, 0))
    back, left = retrace_poses(trail, (2, 0, 0), 10.0)
    assert back[-1] == (0, 0, 0) and left.poses == ((0, 0, 0),)


def test_a_base_turned_at_the_trail_s_end_turns_back_first() -> None:
    trail = _driven((0, 0, 0), (1, 0, 0))
    back, _ = retrace_poses(trail, (1.0, 0.0, 0.4), 0.5)
    assert back == [(1, 0, 0), (0, 0, 0)]


def test_a_base_off_its_trail_or_without_one_is_told_why() -> None:
    with pytest.raises(ValueError, match="holds no motion to retrace"):
        retrace_poses(Trail(), (0, 0, 0), 1.0)
    with pytest.raises(ValueError, match=r"stands 3.00 m from where its trail ends \(1.00, 0.00\)"):
        retrace_poses(_driven((0, 0, 0), (1, 0, 0)), (1.0, 3.0, 0.0), 1.0)


def test_a_trail_is_read_from_what_the_blackboard_holds() -> None:
    assert Trail.of(None) == Trail()
    assert Trail.of([[0, 0, 0], [1, 0, 0]]).poses == ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    with pytest.raises(TypeError, match="list of"):
        Trail.of(3)
