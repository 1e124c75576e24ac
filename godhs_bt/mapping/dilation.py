"""Binary dilation by a robot-sized structuring element, the configuration-space step of the planners.

The base's rectangle turned to a heading covers some 200-600 cells of 5 cm, and
``scipy.ndimage.binary_dilation`` visits every one of them for every cell of the floor: a few
milliseconds per heading, which the lattice planner pays for each of its 16 headings and the
route planner for every heading it tries. Dilation by a structure is a convolution followed
by a threshold (a cell is reached when any structure cell lands on an obstacle), and through
the FFT its cost no longer grows with the structure: the same cells, several times faster.

The planners dilate the same few masks (a floor map's obstacles) by the same few structures (the
base and the folded arm at each heading) over and over: the lattice its 16 headings of one map,
every route round a carrier the headings it tries. So the spectra of both are kept (the last
:data:`SPECTRA` of them, by content), and a dilation whose mask and structure were seen before
is one inverse transform.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict

import numpy as np

# An FFT's convolution of 0/1 values is exact to well below this; a reached cell counts >= 1.
_THRESHOLD = 0.5
# Spectra kept: a 20 m x 15 m floor of 5 cm cells has spectra of about half a megabyte.
SPECTRA = 96
# Structure sides are padded up to a multiple of this, so that structures of a little different
# size (the base turned to different headings) share the transform's size and the mask's spectrum.
_SIDE_STEP = 32

_spectra: OrderedDict[tuple[str, tuple[int, int]], np.ndarray] = OrderedDict()
_spectra_lock = threading.Lock()


def dilate(mask: np.ndarray, structure: np.ndarray) -> np.ndarray:
    """The cells of ``mask`` dilated by ``structure`` (bool, odd sides, centred), as
    ``scipy.ndimage.binary_dilation(mask, structure)`` gives them: the border counts as free.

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
    full = fft.irfft2(_spectrum(mask, shape) * _spectrum(structure, shape), s=shape)
    # The middle of the convolution, as scipy.signal.fftconvolve's mode "same" takes it.
    top, left = (a - 1) // 2, (b - 1) // 2
    return np.asarray(full[top : top + m, left : left + n] > _THRESHOLD)


def _padded(side: int) -> int:
    return -(-side // _SIDE_STEP) * _SIDE_STEP + 1


def _spectrum(array: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """The real FFT of the 0/1 ``array`` zero-padded to ``shape``; from the cache for a content seen."""
    from scipy import fft

    digest = hashlib.blake2b(np.packbits(array).tobytes(), digest_size=16)
    digest.update(repr(array.shape).encode())
    key = (digest.hexdigest(), shape)
    with _spectra_lock:
        if key in _spectra:
            _spectra.move_to_end(key)
            return _spectra[key]
    spectrum = fft.rfft2(array.astype(np.float32), s=shape)
    spectrum.flags.writeable = False
    with _spectra_lock:
        _spectra[key] = spectrum
        while len(_spectra) > SPECTRA:
            _spectra.popitem(last=False)
    return spectrum


def forget_spectra() -> None:
    """Drop the kept spectra (an episode's floor maps, of no use to the next)."""
    with _spectra_lock:
        _spectra.clear()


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
