"""Which pixel centres lie within a distance of a projected edge, tested edge by nearby pixel.

``conformance.judging.metrics.near_edges`` asks it of every differing pixel: against all edges at
once the cost is pixels x edges, which on a fine mesh (16,000 triangles, thousands of differing
pixels under a lighting divergence) takes seconds a comparison. A centre can be within
``epsilon`` of a segment only inside the segment's bounding box grown by ``epsilon``, so each
segment is tested against the centres of the pixels in that box only, with the same distance
arithmetic as ``reference_impl.geometry.polygon.distance_to_segments``: the answer is the same,
pixel for pixel.
"""
from __future__ import annotations

import numpy as np

# The boxes are grown by this much more than epsilon, so that a centre at exactly epsilon from a
# segment is never left out by the rounding of the box's bounds (the distance decides).
_MARGIN = 1e-6
# Most (pixel, segment) pairs made at once; beyond it (long edges of large triangles) the
# caller tests every pixel against every segment.
MAX_PAIRS = 4_000_000


def near_segments(mask: np.ndarray, starts: np.ndarray, ends: np.ndarray, epsilon: float
                  ) -> np.ndarray | None:
    """For each pixel of ``mask`` (in ``np.nonzero`` order), whether its centre (column + 0.5,
    row + 0.5) lies within ``epsilon`` of a segment ``starts[e]``-``ends[e]`` (x, y); None when
    the boxes hold more than MAX_PAIRS pixel-segment pairs.

    >>> mask = np.zeros((4, 4), bool); mask[1, :] = True
    >>> near_segments(mask, np.array([[0.0, 1.5]]), np.array([[2.0, 1.5]]), 0.01).tolist()
    [True, True, False, False]
    """
    height, width = mask.shape
    low = np.minimum(starts, ends) - (epsilon + _MARGIN) - 0.5
    high = np.maximum(starts, ends) + (epsilon + _MARGIN) - 0.5
    col0 = np.clip(np.ceil(low[:, 0]), 0, width).astype(np.int64)
    col1 = np.clip(np.floor(high[:, 0]), -1, width - 1).astype(np.int64)
    row0 = np.clip(np.ceil(low[:, 1]), 0, height).astype(np.int64)
    row1 = np.clip(np.floor(high[:, 1]), -1, height - 1).astype(np.int64)
    across = np.maximum(col1 - col0 + 1, 0)
    counts = across * np.maximum(row1 - row0 + 1, 0)
    total = int(counts.sum())
    if total > MAX_PAIRS:
        return None
    segment = np.repeat(np.arange(len(starts)), counts)
    offset = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
    cols = col0[segment] + offset % np.maximum(across[segment], 1)
    rows = row0[segment] + offset // np.maximum(across[segment], 1)
    wanted = mask[rows, cols]
    segment, rows, cols = segment[wanted], rows[wanted], cols[wanted]
    start = starts[segment]
    edge = ends[segment] - start
    away = np.stack([cols + 0.5, rows + 0.5], axis=1).astype(np.float64) - start
    length2 = np.sum(edge * edge, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.clip(np.sum(away * edge, axis=1) / length2, 0, 1)
    t = np.where(length2 > 0, t, 0.0)                   # a point segment: its only point
    away -= t[:, None] * edge
    close = np.sqrt(np.sum(away * away, axis=1)) <= epsilon
    index = np.full(mask.shape, -1, np.int64)
    index[mask] = np.arange(int(mask.sum()))
    found = np.zeros(int(mask.sum()), bool)
    found[index[rows[close], cols[close]]] = True
    return found
