"""Table II's figures of an executed plan: the EE and CH paths against the shortest through the same poses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.planning.path_ratios import Track, executed_ratios


def test_executed_ratios_of_a_hand_made_track() -> None:
    # Start at the origin; CH pose A at (1, 0), B at (1, 2); two captures at A, one at B.
    # The base goes A, then out to (3, 0) and back, then B: it drove 1 + 2 + 2 + 2 = 7 m
    # where the shortest tour from the start is 1 + 2 = 3 m. At A the camera goes from
    # (0, 0, 1) round a detour (0, 1, 1) to (1, 0, 1): 1 + sqrt(2) m where the straight line is 1 m.
    base = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 0], [3, 0, 0], [1, 0, 0], [1, 2, 0]])
    camera = np.array(
        [[0, 0, 1], [0, 0, 1], [0, 1, 1], [1, 0, 1], [1, 0, 1], [3, 0, 1], [1, 0, 1], [1, 2, 1]], dtype=float
    )
    track = Track(base.astype(float), camera, captures=(1, 3, 7))
    assert track.stops() == [[1, 3], [7]]
    ratios = executed_ratios(track)
    assert ratios.ch_m == pytest.approx(7.0) and ratios.ch_shortest_m == pytest.approx(3.0)
    assert ratios.ee_m == pytest.approx(1 + math.sqrt(2)) and ratios.ee_shortest_m == pytest.approx(1.0)
    assert ratios.ch_ratio == pytest.approx(7 / 3)


def test_executed_ratios_measure_ch_tours_in_the_given_distances() -> None:
    # Twice the straight line: the yardstick doubles, so the ratio halves.
    def doubled(nodes: np.ndarray) -> np.ndarray:
        return 2 * np.linalg.norm(nodes[:, None, :2] - nodes[None, :, :2], axis=-1)

    base = np.array([[0.0, 0, 0], [2, 0, 0]])
    track = Track(base, np.zeros((2, 3)), captures=(1,))
    assert executed_ratios(track, doubled).ch_ratio == pytest.approx(0.5)
    assert executed_ratios(Track(base, np.zeros((2, 3)), captures=())).ch_ratio == 1.0
