"""Pixel-list helpers shared by the raster tests: a drawing's pixels as a mask, as a set, and
whether two drawings are the same pixels in the same order."""
from __future__ import annotations

import numpy as np


def pixel_mask(rr, cc, shape) -> np.ndarray:
    """An int image of ``shape``, 1 at the pixels ``(rr, cc)`` and 0 elsewhere."""
    out = np.zeros(shape, int)
    out[rr, cc] = 1
    return out


def pixel_set(rr, cc) -> set:
    """The pixels ``(rr, cc)`` as a set of ``(row, column)`` pairs (order and repeats dropped)."""
    return set(zip(np.atleast_1d(rr).tolist(), np.atleast_1d(cc).tolist()))


def same_pixels(a, b) -> bool:
    """Whether two ``(rr, cc)`` results hold the same pixels in the same order."""
    return np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
