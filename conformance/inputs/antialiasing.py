"""The inputs of the antialiasing cases (AA-01..06): the star scene, seeded float segments and
line drawings. The contract of every generator: :mod:`conformance.inputs`.
"""
from __future__ import annotations

import numpy as np


def star_polygon(points: int = 7, inner: float = 6.1, outer: float = 14.3,
                 center=(16.2, 15.9), phase: float = 0.1) -> np.ndarray:
    """The star scene's vertices (x, y): ``2 * points`` vertices, alternately outer and inner.

    The defaults are the antialiasing cases' scene: non-integer vertices, so that no edge lies
    on a pixel border of the 32 x 32 image.

    Examples
    --------
    >>> star_polygon(2, 1.0, 2.0, (0.0, 0.0), 0.0).round(6).tolist()
    [[2.0, 0.0], [0.0, 1.0], [-2.0, 0.0], [-0.0, -1.0]]
    """
    angle = np.linspace(0, 2 * np.pi, 2 * points, endpoint=False) + phase
    radius = np.where(np.arange(2 * points) % 2 == 0, outer, inner)
    return np.stack([center[0] + radius * np.cos(angle), center[1] + radius * np.sin(angle)], 1)


def float_segments(seed: int, count: int, lo: float, hi: float) -> list[tuple]:
    """Float segments ``(r0, c0, r1, c1)`` with ends in ``[lo, hi]``; every 10th horizontal,
    the next vertical, the next at 45 degrees.

    Examples
    --------
    >>> r0, c0, r1, c1 = float_segments(1, 1, 0.0, 10.0)[0]
    >>> bool(r0 == r1)
    True
    """
    rng = np.random.default_rng(seed)
    segments = []
    for i in range(count):
        r0, c0, r1, c1 = rng.uniform(lo, hi, 4)
        if i % 10 == 0:
            r1 = r0
        elif i % 10 == 1:
            c1 = c0
        elif i % 10 == 2:
            r1 = r0 + abs(c1 - c0) * (1 if r0 < (lo + hi) / 2 else -1) * 0.5
            c1 = c0 + (c1 - c0) * 0.5
        segments.append((r0, c0, r1, c1))
    return segments


def line_drawings(seed: int, count: int = 24, size: int = 64) -> list[tuple[int, int, int, int]]:
    """``count`` integer segments ``(r0, c0, r1, c1)`` of positive length, ends 4 pixels or more
    inside a ``size x size`` image.

    Examples
    --------
    >>> all(4 <= v < 60 for segment in line_drawings(1, 3) for v in segment)
    True
    """
    rng = np.random.default_rng(seed)
    segments: list[tuple[int, int, int, int]] = []
    while len(segments) < count:
        r0, c0, r1, c1 = (int(v) for v in rng.integers(4, size - 4, 4))
        if (r0, c0) != (r1, c1):
            segments.append((r0, c0, r1, c1))
    return segments
