"""LINE-03: the three requirements of a discrete segment ("Trois impératifs").

The course asks of a discrete segment that (1) every pixel be crossed by the continuous segment,
(2) the pixels be connected (4- or 8-connectivity) and (3) there be as few as possible. Each is
a predicate here, over the pixels ``rr, cc`` of a segment in drawing order (as
:func:`reference_impl.raster.lines.line_simple` returns them) and its end points
``(r0, c0, r1, c1)``: :func:`is_within_half_pixel`, :func:`is_connected`, :func:`is_minimal`,
and the three together, :func:`meets_segment_requirements`. They judge any segment, Bresenham's
or another rasteriser's; every test is exact in integers, for coordinates up to
``±MAX_INTEGER_COORDINATE`` (2**53).
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array
from reference_impl.limits import MAX_INTEGER_COORDINATE
from reference_impl.raster._checks import END_POINTS, integer_coordinates

CONNECTIVITIES = (4, 8)


def _check_connectivity(connectivity: int) -> None:
    if connectivity not in CONNECTIVITIES:
        raise InvalidInputError(f"connectivity: expected 4 or 8, got {connectivity!r}")


def _pixels(rr, cc):
    rr = finite_array(rr, "rr", shape=(None,))
    cc = finite_array(cc, "cc", shape=(None,))
    if len(rr) != len(cc):
        raise InvalidInputError(f"rr, cc: expected the same length, got {len(rr)} and {len(cc)}")
    if len(rr) == 0:
        raise InvalidInputError("rr, cc: expected at least one pixel")
    both = np.stack([rr, cc])
    if np.any(both != np.round(both)):
        raise InvalidInputError("rr, cc: expected integer pixel indices")
    if np.abs(both).max() > MAX_INTEGER_COORDINATE:
        raise InvalidInputError("rr, cc: expected pixel indices within ±2**53")
    rr, cc = both.astype(np.int64)
    return rr, cc


def _exact_products(offsets: np.ndarray, *extents: int):
    """Offsets and extents as Python-int object arrays when their products could overflow int64.

    Offsets of coordinates up to 2**53 reach 2**54 and their products 2**108; small segments keep
    the fast int64 arithmetic.
    """
    if max(int(np.abs(offsets).max()), *map(abs, extents)) < 2 ** 30:
        return (offsets, *extents)
    return (offsets.astype(object), *extents)       # Python ints: exact at any size


def is_connected(rr, cc, connectivity: int = 8) -> bool:
    """Whether consecutive pixels touch: by a side (4-connectivity) or a side or corner (8).

    Parameters
    ----------
    rr, cc : (N,) array_like of int
        Pixels in drawing order (as
        :func:`~reference_impl.raster.lines.line_simple` returns them).
    connectivity : {4, 8}

    Returns
    -------
    bool
        True when every pixel touches the next one (a single pixel is connected).

    Notes
    -----
    Course, "Trois impératifs", the second: "Tout point du segment discret touche au moins un
    autre point soit par l'un de ses côtés (4-connexité), soit par un de ses sommets
    (8-connexité)", read along the drawing order so that a path, not a blob, is required.

    Examples
    --------
    >>> is_connected([0, 0, 1], [0, 1, 2]), is_connected([0, 0, 1], [0, 1, 2], connectivity=4)
    (True, False)
    """
    _check_connectivity(connectivity)
    rr, cc = _pixels(rr, cc)
    step_r, step_c = np.abs(np.diff(rr)), np.abs(np.diff(cc))
    if connectivity == 8:
        return bool(np.all(np.maximum(step_r, step_c) == 1))
    return bool(np.all(step_r + step_c == 1))


def is_minimal(rr, cc, r0, c0, r1, c1, connectivity: int = 8) -> bool:
    """Whether the segment has as few pixels as a connected segment can have.

    Parameters
    ----------
    rr, cc : (N,) array_like of int
        The pixels of the discrete segment.
    r0, c0, r1, c1 : int
        Its end points.
    connectivity : {4, 8}
        The connectivity it was drawn with.

    Returns
    -------
    bool
        True when the pixels are all distinct and number ``max(|dr|, |dc|) + 1`` (8-connected)
        or ``|dr| + |dc| + 1`` (4-connected), the least a connected path can cover.

    Notes
    -----
    Course, the third requirement: "On trace le moins de points possibles."

    Examples
    --------
    >>> is_minimal([0, 0, 1], [0, 1, 2], 0, 0, 1, 2), is_minimal([0, 1, 1], [0, 0, 1], 0, 0, 1, 1)
    (True, False)
    """
    _check_connectivity(connectivity)
    rr, cc = _pixels(rr, cc)
    r0, c0, r1, c1 = integer_coordinates((r0, c0, r1, c1), END_POINTS)
    dr, dc = abs(r1 - r0), abs(c1 - c0)
    least = (max(dr, dc) if connectivity == 8 else dr + dc) + 1
    if len(rr) != least:
        return False
    width = int(cc.max() - cc.min()) + 1
    if (int(rr.max() - rr.min()) + 1) * width >= 2 ** 62:     # keys would overflow int64
        return len(np.unique(np.stack([rr, cc], axis=1), axis=0)) == len(rr)
    keys = np.sort((rr - rr.min()) * width + (cc - cc.min()))
    return bool(np.all(keys[1:] != keys[:-1]))                  # all distinct


def is_within_half_pixel(rr, cc, r0, c0, r1, c1) -> bool:
    """Whether every pixel lies within half a pixel of the ideal segment along the minor axis.

    Parameters
    ----------
    rr, cc : (N,) array_like of int
        The pixels to judge, in any order.
    r0, c0, r1, c1 : int
        The end points of the ideal (continuous) segment.

    Returns
    -------
    bool
        True when every pixel's major coordinate lies within the segment's range and its minor
        coordinate is at most 1/2 from the ideal segment's at that major coordinate (a tie at
        exactly 1/2 is allowed: both candidates are then equally good).

    Notes
    -----
    Course, the first requirement: "Tout point du segment discret est traversé par le segment
    continu", made precise as Bresenham's criterion: the continuous segment crosses the pixel's
    column (row, for steep segments) within half a pixel of its centre. Tested exactly in
    integers: ``|2 (minor - minor0) dmajor - 2 (major - major0) dminor| <= |dmajor|``.

    Examples
    --------
    >>> is_within_half_pixel([0, 0, 1, 1], [0, 1, 2, 3], 0, 0, 1, 3)
    True
    >>> is_within_half_pixel([0, 1, 1, 1], [0, 1, 2, 3], 0, 0, 1, 3)
    False
    """
    rr, cc = _pixels(rr, cc)
    r0, c0, r1, c1 = integer_coordinates((r0, c0, r1, c1), END_POINTS)
    dr, dc = r1 - r0, c1 - c0
    if abs(dr) > abs(dc):
        major, minor, major0, minor0, d_major, d_minor = rr, cc, r0, c0, dr, dc
    else:
        major, minor, major0, minor0, d_major, d_minor = cc, rr, c0, r0, dc, dr
    if d_major == 0:
        return bool(np.all((rr == r0) & (cc == c0)))
    t = (major - major0) * np.sign(d_major)                 # 0 .. |d_major| inside the segment
    inside = (t >= 0) & (t <= abs(d_major))
    offsets, d_major, d_minor = _exact_products(np.stack([minor - minor0, major - major0]),
                                                d_major, d_minor)
    gap = 2 * offsets[0] * d_major - 2 * offsets[1] * d_minor
    return bool(np.all(inside & (np.abs(gap) <= abs(d_major))))


def meets_segment_requirements(rr, cc, r0, c0, r1, c1) -> dict[str, bool]:
    """The three requirements of LINE-03 for an 8-connected segment, by name.

    Examples
    --------
    >>> from reference_impl.raster.lines import line_simple
    >>> meets_segment_requirements(*line_simple(0, 0, 3, 7), 0, 0, 3, 7)
    {'connected': True, 'minimal': True, 'within_half_pixel': True}
    """
    return {"connected": is_connected(rr, cc, 8),
            "minimal": is_minimal(rr, cc, r0, c0, r1, c1, 8),
            "within_half_pixel": is_within_half_pixel(rr, cc, r0, c0, r1, c1)}
