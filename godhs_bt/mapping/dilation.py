"""Binary dilation by a robot-sized structuring element, the configuration-space step of the planners.

The base's rectangle turned to a heading covers some 200-600 cells of 5 cm, and
``scipy.ndimage.binary_dilation`` visits every one of them for every cell of the floor: a few
milliseconds per heading, which the lattice planner pays for each of its 16 headings and the
route planner for every heading it tries. Dilation by a structure is a convolution followed
by a threshold (a cell is reached when any structure cell lands on an obstacle), and through
the FFT its cost no longer grows with the structure: the same cells, several times faster.

The planners dilate the same few masks (a floor map's obstacles) by the same few structures (the
base and the folded arm at each heading) over and over: the lattice its 16 headings of one map,
every route round a carrier the headings it tries. So a caller may keep the spectra of both, by
content, in a :class:`~godhs_bt.planning.memo.Memo` it hands to :func:`dilate` (a session's
``Caches.spectra``), and a dilation whose mask and structure were seen before is one inverse
transform.
"""

from __future__ import annotations

import hashlib
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from godhs_bt.planning.memo import Memo

# An FFT's convolution of 0/1 values is exact to well below this; a reached cell counts >= 1.
_THRESHOLD = 0.5
# Structure sides are padded up to a multiple of this, so that structures of a little different
# size (the base turned to different headings) share the transform's size and the mask's spectrum.
_SIDE_STEP = 32


def dilate(mask: np.ndarray, structure: np.ndarray, spectra: Memo[np.ndarray] | None = None) -> np.ndarray:
    """The cells of ``mask`` dilated by ``structure`` (bool, odd sides, centred), as
    ``scipy.ndimage.binary_dilation(mask, structure)`` gives them: the border counts as free.

    ``spectra``: where the transforms of masks and structures are kept by their content, for a
    caller that dilates the same ones again (see the module docstring); None: none is kept.

    Raises:
        ValueError: a structure that is not 2-D with odd sides, or a mask that is not 2-D.
    """
    mask = np.asarray(mask, dtype=bool)
    structure = np.asarray(structure, dtype=bool)
    if mask.ndim != 2 or structure.ndim != 2 or structure.shape[0] % 2 == 0 or structure.shape[1] % 2 == 0:
        raise ValueError(
            "dilate takes a 2-D mask and a 2-D structure with odd sides, "
            f"got {mask.shape} and {structure.shape}"
        )
    if not mask.any() or not structure.any():
        return np.zeros_like(mask)
    from scipy import fft

    (m, n), (a, b) = mask.shape, structure.shape
    # Large enough for the whole linear convolution, so that the circular one is the same.
    shape = (
        fft.next_fast_len(m + _padded(a) - 1, real=True),
        fft.next_fast_len(n + _padded(b) - 1, real=True),
    )
    full = fft.irfft2(_spectrum(mask, shape, spectra) * _spectrum(structure, shape, spectra), s=shape)
    # The middle of the convolution, as scipy.signal.fftconvolve's mode "same" takes it.
    top, left = (a - 1) // 2, (b - 1) // 2
    return np.asarray(full[top : top + m, left : left + n] > _THRESHOLD)


def _padded(side: int) -> int:
    return -(-side // _SIDE_STEP) * _SIDE_STEP + 1


def _spectrum(array: np.ndarray, shape: tuple[int, int], spectra: Memo[np.ndarray] | None) -> np.ndarray:
    """The real FFT of the 0/1 ``array`` zero-padded to ``shape``; from ``spectra`` for a content seen."""
    from scipy import fft

    def make() -> np.ndarray:
        spectrum: np.ndarray = fft.rfft2(array.astype(np.float32), s=shape)
        spectrum.flags.writeable = False
        return spectrum

    if spectra is None:
        return make()
    digest = hashlib.blake2b(np.packbits(array).tobytes(), digest_size=16)
    digest.update(repr(array.shape).encode())
    return spectra.get_or_make((digest.hexdigest(), shape), make)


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
