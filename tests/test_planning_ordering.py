"""PosesSorting: lexicographic EE order, polar CH order (eq. 4) and the optimal order."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from godhs_bt.planning.errors import OrderingError
from godhs_bt.planning.ordering import (
    carrier_centroid,
    lexicographic_order,
    optimal_order,
    path_length,
    polar_order,
)
from godhs_bt.planning.viewpoints import EEPose


def test_points_on_a_circle_come_out_in_polar_order() -> None:
    rng = np.random.default_rng(4)
    angles = rng.uniform(-math.pi, math.pi, 24)
    centre = np.array([3.0, -1.0])
    positions = centre + 1.5 * np.column_stack([np.cos(angles), np.sin(angles)])
    order = polar_order(positions, centre)
    assert order == list(np.argsort(angles))
    assert polar_order(positions, centre, clockwise=True) == list(np.argsort(-angles))


def test_the_polar_order_starts_at_the_robot_and_goes_round_once() -> None:
    centre = np.zeros(2)
    angles = np.radians([0, 90, 180, 270])
    positions = np.column_stack([np.cos(angles), np.sin(angles)])
    assert polar_order(positions, centre, start_xy=(0.0, 2.0)) == [1, 2, 3, 0]
    assert polar_order(positions, centre, clockwise=True, start_xy=(0.0, 2.0)) == [1, 0, 3, 2]


def test_the_centroid_is_the_mean_of_the_cloud_in_the_plane() -> None:
    cloud = np.array([[0.0, 0.0, 5.0], [2.0, 0.0, 1.0], [2.0, 4.0, 0.0], [0.0, 4.0, 0.0]])
    np.testing.assert_allclose(carrier_centroid(cloud), [1.0, 2.0])


def test_lexicographic_order_is_z_then_y_then_x_then_the_angles() -> None:
    poses = [
        EEPose(0.0, 0.0, 1.0),  # 0
        EEPose(1.0, 0.0, 0.5),  # 1
        EEPose(0.0, 1.0, 0.5),  # 2
        EEPose(0.0, 0.0, 0.5, psi=0.5),  # 3
        EEPose(0.0, 0.0, 0.5, psi=0.5, theta=-0.5),  # 4
        EEPose(0.0, 0.0, 0.5 + 1e-6, psi=0.5, theta=-0.5, phi=0.1),  # 5: the same row as 4
        EEPose(0.0, 0.0, 0.5),  # 6
    ]
    assert lexicographic_order(poses) == [6, 4, 5, 3, 1, 2, 0]


def test_optimal_order_is_exact_on_small_sets() -> None:
    rng = np.random.default_rng(1)
    points = rng.uniform(0, 5, (7, 2))
    best = min(itertools.permutations(range(7)), key=lambda order: path_length(points, order))
    order = optimal_order(points)
    assert path_length(points, order) == pytest.approx(path_length(points, best))
    start = (0.0, 0.0)
    best = min(itertools.permutations(range(7)), key=lambda o: path_length(points, o, start))
    order = optimal_order(points, start=start)
    assert path_length(points, order, start) == pytest.approx(path_length(points, best, start))


def test_optimal_order_takes_a_distance_matrix() -> None:
    # Four poses round a carrier: going straight across (1 -> 3) costs 10, round it 1.
    distances = np.array([[0, 1, 10, 1], [1, 0, 1, 10], [10, 1, 0, 1], [1, 10, 1, 0]], dtype=float)
    order = optimal_order(distances=distances)
    assert sum(distances[a, b] for a, b in itertools.pairwise(order)) == 3


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(0, 2)), min_size=2, max_size=16),
    st.booleans(),
)
# More poses than the exact search takes, from a start: the paper's orders must keep the start first.
@example(points=[(0.0, 0.0, 0.0)] * 10 + [(-1.0, 0.0, 0.0)], with_start=True)
def test_the_optimal_order_is_never_longer_than_the_papers(points, with_start) -> None:
    positions = np.array(points)
    start = (0.0, 0.0, 1.0) if with_start else None
    poses = [EEPose(*p) for p in points]
    paper_ee = lexicographic_order(poses)
    paper_ch = polar_order(positions, positions[:, :2].mean(axis=0))
    order = optimal_order(positions, start=start, initial_orders=[paper_ee, paper_ch])
    assert sorted(order) == list(range(len(points)))
    for paper in (paper_ee, paper_ch):
        assert path_length(positions, order, start) <= path_length(positions, paper, start) + 1e-9


def test_bad_orders_name_what_is_wrong() -> None:
    with pytest.raises(OrderingError, match="not both"):
        optimal_order()
    with pytest.raises(OrderingError, match="square"):
        optimal_order(distances=np.zeros((2, 3)))
    with pytest.raises(OrderingError, match=r"permutation of 0\.\.2"):
        optimal_order(np.zeros((3, 2)), initial_orders=[[0, 0, 1]])
    with pytest.raises(OrderingError, match="finite N x d"):
        polar_order(np.array([math.nan, 1.0]), (0, 0))
