"""The line and circle cases' rules (LINE-01..02, CIRC-01..02): midpoint ties and the one-pixel
tolerance of curves drawn by other algorithms.

skimage's ``draw.line`` steps the minor axis at an exact midpoint tie (``d >= 0``), the course's
Bresenham stays (``e > 0``): :func:`tie_step_rule` is that convention, :func:`half_up_rule`
LINE-01's rounding half up, and :func:`predicted_tie_pixels` counts the ties from the segments
alone, so that a rule excuses only the ties the segments contain and every one of them must
differ. Curves drawn by other algorithms (Andres circles, Zingl's ellipse) are held to dEQP's
tolerance: every pixel within one pixel of the other set (:func:`pixels_far_from`).
"""
from __future__ import annotations

import numpy as np


def is_midpoint_tie(k, major, minor) -> np.ndarray:
    """Whether the ideal segment passes exactly half-way between two pixels at step ``k``.

    Parameters
    ----------
    k : int array_like
        Step along the major axis, from the start.
    major, minor : int array_like
        The absolute extents (``major >= minor``); a zero-length segment has no tie.

    Returns
    -------
    bool array: the ideal minor offset ``k minor / major`` has fraction exactly 1/2, i.e.
    ``2 k minor = major (mod 2 major)``, in integers.

    Examples
    --------
    >>> is_midpoint_tie(np.arange(5), 4, 1).tolist()       # offsets 0, .25, .5, .75, 1
    [False, False, True, False, False]
    """
    k, major, minor = (np.asarray(v, np.int64) for v in (k, major, minor))
    return (major > 0) & ((2 * k * minor) % (2 * np.maximum(major, 1)) == major)


def tie_step_rule(k, major, minor, reference_offset, oracle_offset) -> np.ndarray:
    """LINE-02 rule "midpoint-tie": at an exact tie the reference keeps the nearer candidate
    (the course's strict ``e > 0``) and skimage the one further towards the end (``d >= 0``).

    Parameters
    ----------
    k, major, minor : int array_like
        As :func:`is_midpoint_tie`.
    reference_offset, oracle_offset : int array_like
        Each side's minor-axis offset at step ``k``, from the start, positive towards the end.

    Returns
    -------
    bool array: a tie, the reference at the nearer candidate and skimage at the next one.

    Examples
    --------
    >>> tie_step_rule(2, 4, 1, 0, 1), tie_step_rule(2, 4, 1, 1, 0)   # the other way round
    (np.True_, np.False_)
    """
    near = (2 * np.asarray(k, np.int64) * np.asarray(minor, np.int64)
            - np.asarray(major, np.int64)) // np.maximum(2 * np.asarray(major, np.int64), 1)
    return (is_midpoint_tie(k, major, minor) & (np.asarray(reference_offset) == near)
            & (np.asarray(oracle_offset) == near + 1))


def half_up_rule(k, major, minor, minor_sign, reference_offset, oracle_offset) -> np.ndarray:
    """LINE-01 rule "half-up-at-negative-tie": rounding the exact ordinate half up (towards
    +inf) picks the nearer candidate at a tie when the minor axis runs negative, where skimage
    steps towards the end; with a positive minor axis both take the same pixel.

    Parameters
    ----------
    k, major, minor, reference_offset, oracle_offset
        As :func:`tie_step_rule`.
    minor_sign : int array_like
        The sign of the segment's minor-axis extent.

    Examples
    --------
    >>> half_up_rule(2, 4, 1, -1, 0, 1), half_up_rule(2, 4, 1, 1, 0, 1)
    (np.True_, np.False_)
    """
    return (np.asarray(minor_sign) < 0) & tie_step_rule(k, major, minor, reference_offset,
                                                        oracle_offset)


def predicted_tie_pixels(segments, minor_sign=None) -> int:
    """How many differing pixels the tie conventions predict, counted from the segments alone.

    Parameters
    ----------
    segments : (N, 4) int array_like of (r0, c0, r1, c1)
    minor_sign : {None, 1, -1}
        Keep only the segments whose minor axis runs that way: LINE-01's half-up rounding
        differs from skimage only where it runs negative.

    Returns
    -------
    int: two (one per side) at every step ``k`` of every segment where the ideal segment passes
    exactly half-way between two pixels (:func:`is_midpoint_tie`).

    Examples
    --------
    >>> segments = [[0, 0, 1, 4], [0, 0, 3, 9], [0, 0, -1, 4], [5, 5, 5, 5]]
    >>> predicted_tie_pixels(segments), predicted_tie_pixels(segments, minor_sign=-1)
    (4, 2)
    """
    segments = np.asarray(segments, np.int64).reshape(-1, 4)
    dr, dc = segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1]
    major, minor = np.maximum(np.abs(dr), np.abs(dc)), np.minimum(np.abs(dr), np.abs(dc))
    if minor_sign is not None:
        steep = np.abs(dr) > np.abs(dc)
        keep = np.sign(np.where(steep, dc, dr)) == minor_sign
        major, minor = major[keep], minor[keep]
    index = np.repeat(np.arange(len(major)), major + 1)
    k = np.arange(len(index)) - np.repeat(np.cumsum(major + 1) - major - 1, major + 1)
    return 2 * int(np.sum(is_midpoint_tie(k, major[index], minor[index])))


def pixels_far_from(pixels, other) -> int:
    """How many distinct pixels of ``pixels`` have no pixel of ``other`` within one pixel
    (Chebyshev distance <= 1, the dEQP tolerance for rasterised curves).

    Parameters
    ----------
    pixels, other : (rr, cc) pairs of int array_like

    Returns
    -------
    int

    Examples
    --------
    >>> pixels_far_from(([0, 0, 5], [0, 2, 5]), ([1], [1]))    # (5, 5) is 4 pixels away
    1
    >>> pixels_far_from(([0], [0]), ([], []))
    1
    """
    (pr, pc), (orr, occ) = (np.asarray(pixels, np.int64), np.asarray(other, np.int64))
    if pr.size == 0:
        return 0
    if orr.size == 0:
        return len(set(zip(pr.tolist(), pc.tolist())))
    lo_r, lo_c = min(pr.min(), orr.min()) - 1, min(pc.min(), occ.min()) - 1
    shape = (max(pr.max(), orr.max()) - lo_r + 2, max(pc.max(), occ.max()) - lo_c + 2)
    near = np.zeros(shape, bool)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            near[orr - lo_r + dr, occ - lo_c + dc] = True
    mask = np.zeros(shape, bool)
    mask[pr - lo_r, pc - lo_c] = True
    return int(np.sum(mask & ~near))
