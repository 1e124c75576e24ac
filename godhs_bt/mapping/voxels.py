"""Points by voxel: one integer per voxel, so that grouping points is a 1-D sort.

``np.unique(cells, axis=0)`` sorts the rows as opaque byte strings, several times slower than a
1-D sort of as many integers; a cell's three coordinates, offset to start at 0, are one index
into the box the cells span (``np.ravel_multi_index``), and equal cells have equal indices.
"""

from __future__ import annotations

import numpy as np


def voxel_cells(points: np.ndarray, voxel_m: float) -> np.ndarray:
    """The voxel (anchored at the origin) of each point, N x 3 integers."""
    return np.floor(np.asarray(points) / voxel_m).astype(np.int64)


def cell_keys(cells: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One integer per cell (N x 3 integers): the keys, and the lowest cell and span that
    :func:`keys_cells` turns them back with."""
    low = cells.min(axis=0)
    span = cells.max(axis=0) - low + 1
    return np.ravel_multi_index((cells - low).T, span), low, span


def keys_cells(keys: np.ndarray, low: np.ndarray, span: np.ndarray) -> np.ndarray:
    """The cells of ``keys`` (:func:`cell_keys`), M x 3."""
    return np.column_stack(np.unravel_index(keys, span)) + low


def first_per_voxel(points: np.ndarray, voxel_m: float) -> np.ndarray:
    """The indices of the first point in each voxel, in the points' order: the same as
    ``np.sort(np.unique(voxel_cells(points, voxel_m), axis=0, return_index=True)[1])``."""
    if not len(points):
        return np.zeros(0, dtype=np.int64)
    keys, _, _ = cell_keys(voxel_cells(points, voxel_m))
    # return_index sorts stably, so each key's index is its first point's.
    _, first = np.unique(keys, return_index=True)
    return np.sort(first)


def voxel_centres(points: np.ndarray, voxel_m: float) -> np.ndarray:
    """The centres of the voxels that hold ``points``, M x 3 [m], in the order of their keys."""
    if not len(points):
        return np.zeros((0, 3))
    keys, low, span = cell_keys(voxel_cells(points, voxel_m))
    return (keys_cells(np.unique(keys), low, span) + 0.5) * voxel_m


__all__ = ["cell_keys", "first_per_voxel", "keys_cells", "voxel_cells", "voxel_centres"]
