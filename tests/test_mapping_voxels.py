"""Points by voxel: the 1-D keys group points exactly as a row-wise unique does."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from godhs_bt.mapping.voxels import cell_keys, first_per_voxel, keys_cells, voxel_cells, voxel_centres

coordinates = st.floats(-50.0, 50.0, allow_nan=False, allow_infinity=False)
clouds = st.integers(1, 300).flatmap(lambda n: arrays(np.float64, (n, 3), elements=coordinates))


@settings(max_examples=200, deadline=None)
@given(clouds, st.sampled_from([0.005, 0.02, 0.1, 1.0]))
def test_first_per_voxel_is_the_first_point_of_each_voxel(points: np.ndarray, voxel_m: float) -> None:
    cells = np.floor(points / voxel_m).astype(np.int64)
    _, first = np.unique(cells, axis=0, return_index=True)
    assert np.array_equal(first_per_voxel(points, voxel_m), np.sort(first))


@settings(max_examples=200, deadline=None)
@given(clouds, st.sampled_from([0.02, 0.3]))
def test_voxel_centres_are_the_occupied_voxels(points: np.ndarray, voxel_m: float) -> None:
    cells = np.unique(np.floor(points / voxel_m).astype(np.int64), axis=0)
    expected = {tuple(row) for row in (cells + 0.5) * voxel_m}
    centres = voxel_centres(points, voxel_m)
    assert len(centres) == len(expected)
    assert {tuple(row) for row in centres} == expected


def test_keys_turn_back_into_their_cells() -> None:
    cells = voxel_cells(np.array([[-1.01, 2.0, 0.3], [4.0, -3.5, 0.0], [-1.01, 2.0, 0.3]]), 0.1)
    keys, low, span = cell_keys(cells)
    assert keys[0] == keys[2] != keys[1]
    assert np.array_equal(keys_cells(keys, low, span), cells)


@pytest.mark.parametrize("points", [np.zeros((0, 3))])
def test_no_points(points: np.ndarray) -> None:
    assert first_per_voxel(points, 0.1).shape == (0,)
    assert voxel_centres(points, 0.1).shape == (0, 3)
