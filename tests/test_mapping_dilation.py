"""The FFT dilation of the configuration-space step gives scipy's cells exactly."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import ndimage

from godhs_bt.mapping.dilation import dilate, grown


@settings(max_examples=150, deadline=None)
@given(
    mask=arrays(bool, st.tuples(st.integers(1, 40), st.integers(1, 40))),
    half=st.tuples(st.integers(0, 6), st.integers(0, 6)),
    seed=st.integers(0, 2**32 - 1),
)
def test_dilation_matches_scipy_for_any_structure_asymmetric_ones_too(mask, half, seed) -> None:
    structure = np.random.default_rng(seed).random((2 * half[0] + 1, 2 * half[1] + 1)) < 0.4
    assert np.array_equal(dilate(mask, structure), ndimage.binary_dilation(mask, structure))


def test_growing_a_structure_is_dilating_by_it_then_by_a_disc() -> None:
    mask = np.zeros((30, 30), bool)
    mask[12, 9] = mask[20, 21] = True
    box = np.zeros((5, 9), bool)
    box[1:4, :6] = True  # off centre, as the arm's overhang is behind the base
    disc = np.hypot(*np.mgrid[-2:3, -2:3]) <= 2
    twice = ndimage.binary_dilation(ndimage.binary_dilation(mask, box), disc)
    assert np.array_equal(dilate(mask, grown(box, 2)), twice)
    assert np.array_equal(grown(box, 0), box)


def test_an_even_sided_structure_is_refused_naming_the_shapes() -> None:
    with pytest.raises(ValueError, match=r"odd sides.*\(4, 3\)"):
        dilate(np.zeros((5, 5), bool), np.ones((4, 3), bool))


def test_a_dilation_seen_before_gives_the_same_cells_and_a_changed_mask_new_ones() -> None:
    # The spectra are kept by content in the memo the caller hands in: the same mask and
    # structure again, and the same mask changed in place, each give scipy's cells.
    from godhs_bt.planning.memo import Memo

    spectra: Memo[np.ndarray] = Memo(96)
    rng = np.random.default_rng(0)
    mask = rng.random((120, 90)) < 0.02
    structures = [rng.random((2 * h + 1, 2 * h + 3)) < 0.5 for h in range(3, 9)]
    for _ in range(2):
        for structure in structures:
            cells = dilate(mask, structure, spectra)
            assert np.array_equal(cells, ndimage.binary_dilation(mask, structure))
            assert np.array_equal(cells, dilate(mask, structure))
    assert spectra.hits >= len(structures) + 1
    mask[60, 45] = not mask[60, 45]
    assert np.array_equal(dilate(mask, structures[0], spectra), ndimage.binary_dilation(mask, structures[0]))
