"""The seeded inputs of the line and circle cases (LINE-01..03, CIRC-01..02): integer segments
of seven kinds (:data:`SEGMENT_KINDS`) and pairs of radii. The contract of every generator:
:mod:`conformance.inputs`.
"""
from __future__ import annotations

import numpy as np

SEGMENT_KINDS = ("uniform", "shallow", "steep", "diagonal", "zero-length", "axis-aligned",
                 "forced-tie")


def line_segments(seed: int, count: int, span: int):
    """``count`` integer segments of the :data:`SEGMENT_KINDS` in turn, ends in ``[-span, span]^2``
    (a segment's end may reach ``2 span``).

    Returns
    -------
    segments : (count, 4) int64 array of (r0, c0, r1, c1)
    kinds : (count,) str array

    Notes
    -----
    uniform: both end points uniform in the span; shallow/steep: the minor extent under a
    quarter of the major one; diagonal: ``|dr| == |dc|``; zero-length; axis-aligned; forced-tie:
    even major and odd minor extent, so that the ideal segment crosses a midpoint exactly at
    half its length (other ties occur in every kind).

    Examples
    --------
    >>> segments, kinds = line_segments(1, 7, 16)
    >>> kinds.tolist()[:3], segments.shape
    (['uniform', 'shallow', 'steep'], (7, 4))
    """
    rng = np.random.default_rng(seed)
    kinds = np.array([SEGMENT_KINDS[i % len(SEGMENT_KINDS)] for i in range(count)])
    start = rng.integers(-span, span + 1, (count, 2))
    major = rng.integers(1, span + 1, count)
    minor = rng.integers(0, major + 1)                            # any slope up to 1
    quarter = np.isin(kinds, ("shallow", "steep"))
    minor[quarter] = rng.integers(0, major // 4 + 1)[quarter]
    minor[kinds == "diagonal"] = major[kinds == "diagonal"]
    minor[kinds == "axis-aligned"] = 0
    tie = kinds == "forced-tie"
    major[tie] = 2 * rng.integers(1, span // 2 + 1, tie.sum())
    minor[tie] = 2 * rng.integers(0, major[tie] // 2) + 1       # odd, below the major extent
    major[kinds == "zero-length"] = minor[kinds == "zero-length"] = 0
    along_rows = (kinds == "steep") | ((kinds != "shallow") & (rng.random(count) < 0.5))
    delta = np.where(along_rows[:, None], np.stack([major, minor], 1),
                     np.stack([minor, major], 1)) * rng.choice([-1, 1], (count, 2))
    end = np.where((kinds == "uniform")[:, None], rng.integers(-span, span + 1, (count, 2)),
                   start + delta)
    return np.concatenate([start, end], axis=1).astype(np.int64), kinds


def radii_pairs(seed: int, count: int, max_radius: int) -> np.ndarray:
    """(count, 2) ``(r_radius, c_radius)`` in ``0..max_radius``: 60 % uniform, 20 % thin (one
    radius 0..3), 10 % equal, 10 % small (both 0..6).

    Examples
    --------
    >>> pairs = radii_pairs(1, 10, 50)
    >>> bool(pairs[7, 0] == pairs[7, 1]), bool(pairs[6].max() <= 6)
    (True, True)
    """
    rng = np.random.default_rng(seed)
    pairs = rng.integers(0, max_radius + 1, (count, 2))
    kind = np.arange(count) % 10
    thin = kind >= 8
    pairs[thin, kind[thin] - 8] = rng.integers(0, 4, thin.sum())
    pairs[kind == 7, 1] = pairs[kind == 7, 0]
    pairs[kind == 6] = rng.integers(0, 7, ((kind == 6).sum(), 2))
    return pairs
