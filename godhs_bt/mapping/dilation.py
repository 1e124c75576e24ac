"""Binary dilation by a robot-sized structuring element, the configuration-space step of the planners.

The base's rectangle turned to a heading covers some 200-600 cells of 5 cm, and
``scipy.ndimage.binary_dilation`` visits every one of them for every cell of the floor: a few
milliseconds per heading, which the lattice planner pays for each of its 16 headings and the
route planner for every heading it tries. Dilation by a structure is a convolution followed
by a threshold (a cell is reached when any structure cell lands on an obstacle), and through
the FFT its cost no longer grows with the structure: the same cells, several times faster.
"""

from __future__ import annotations

import numpy as np

# An FFT's convolution of 0/1 values is exact to well below this; a reached cell counts >= 1.
_THRESHOLD = 0.5


def dilate(mask: np.ndarray, structure: np.ndarray) -> np.ndarray:
    """The cells of ``mask`` dilated by ``structure`` (bool, odd sides, centred), as
    ``scipy.ndimage.binary_dilation(mask, structure)`` gives them: the border counts as free.

    Raises:
        ValueError: a structure that is not 2-D with odd sides, or a mask that is not 2-D.
    """
    from scipy import signal

    mask = np.asarray(mask, dtype=bool)
    structure = np.asarray(structure, dtype=bool)
    if mask.ndim != 2 or structure.ndim != 2 or structure.shape[0] % 2 == 0 or structure.shape[1] % 2 == 0:
        raise ValueError(
            "dilate takes a 2-D mask and a 2-D structure with odd sides, "
            f"got {mask.shape} and {structure.shape}"
        )
    if not mask.any() or not structure.any():
        return np.zeros_like(mask)
    reached = signal.fftconvolve(mask.astype(np.float32), structure.astype(np.float32), mode="same")
    return reached > _THRESHOLD


def grown(structure: np.ndarray, cells: int) -> np.ndarray:
    """``structure`` grown by a disc of ``cells`` radius (its Minkowski sum with the disc): one
    dilation by the result is a dilation by ``structure`` and then a margin of ``cells``."""
    from scipy import ndimage

    structure = np.asarray(structure, dtype=bool)
    if cells <= 0:
        return structure
    disc = np.hypot(*np.mgrid[-cells : cells + 1, -cells : cells + 1]) <= cells + 1e-9
    padded = np.pad(structure, cells)
    return ndimage.binary_dilation(padded, disc)
