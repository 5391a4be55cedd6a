"""LINE-02: Bresenham's line, the course's successive first-octant forms and the eight octants.

The course derives Bresenham's algorithm in steps, each form kept here beside the previous one
(:data:`BRESENHAM_FORMS`): the float error ``e += dy/dx`` (:func:`bresenham_float`), without the
division, without the ``/2``, the sign test, one update of ``e`` a step, and the final form
``e = 2dy - dx``, ``IncH = 2dy``, ``IncD = 2(dy - dx)`` (:func:`bresenham_integer`). Then the
final form in all eight octants, the line every other module draws:

- the course's first-octant forms take the course's ``(x1, y1, x2, y2)`` and return ``xx, yy``,
  the pixels ``AfficherPixel(x, y)`` would light;
- :func:`line_simple` (the course's loop, one segment) takes scikit-image's ``(r0, c0, r1, c1)``
  and returns ``rr, cc``; :func:`line`, its vectorised form, takes an ``(N, 4)`` array of such
  rows and returns the same pixels segment after segment (and which segment each belongs to).
  The course's ``x`` is the column and ``y`` the row, so ``bresenham_integer(c0, r0, c1, r1)``
  returns ``cc, rr`` of ``line_simple(r0, c0, r1, c1)`` in the first octant.

Every segment includes both end points. The course's Bresenham loops (``while (x < x2)
{ AfficherPixel(x, y); ... }``) stop before plotting ``(x2, y2)``; we plot it too, as the
course's cartesian example does (LINE-01, ``reference_impl.raster.line_equation``) and as
``skimage.draw.line`` does. The three requirements of a discrete segment (LINE-03) are checked
by ``reference_impl.raster.line_requirements``.

Limits: coordinates must lie within ``±MAX_INTEGER_COORDINATE`` (2**53, where floats still hold
every integer exactly; ``reference_impl.limits`` derives it) and a segment may not have more than
``MAX_LINE_PIXELS`` (10**7) pixels; a batch given to :func:`line` may not have more than
``MAX_BATCH_PIXELS`` (5 * 10**7) pixels in all (about 2 GB of int64 work arrays). Beyond these
an :class:`InvalidInputError` says so, rather than a long loop or a MemoryError.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array
from reference_impl.limits import MAX_INTEGER_COORDINATE
from reference_impl.raster._checks import (
    COURSE_END_POINTS,
    END_POINTS,
    MAX_LINE_PIXELS,
    check_pixel_count,
    index_arrays,
    segment_end_points,
)

MAX_BATCH_PIXELS = 5 * 10 ** 7
#: :func:`line` evaluates its closed form over runs of whole segments of about this many pixels:
#: 2**16 pixels' eight float64 work arrays (4 MB) stay in the CPU cache.
RUN_PIXELS = 1 << 16


# ---------------------------------------------------------------------------------------------
# LINE-02: Bresenham, the course's successive first-octant forms
# ---------------------------------------------------------------------------------------------

def _first_octant(x1, y1, x2, y2):
    x1, y1, x2, y2 = segment_end_points((x1, y1, x2, y2), COURSE_END_POINTS)
    dx, dy = x2 - x1, y2 - y1
    if not 0 <= dy <= dx:
        raise InvalidInputError(f"x1, y1, x2, y2: the course's forms need the first octant "
                                f"x2 >= x1, y2 >= y1, x2 - x1 >= y2 - y1; got dx={dx}, dy={dy} "
                                f"(use line_simple() for the other octants)")
    return x1, y1, x2, dx, dy


# Course form (LINE-02, step 1 of 6), kept beside its neighbours on purpose.
def bresenham_float(x1, y1, x2, y2):
    """LINE-02, "Algorithme de base": float error ``e += dy/dx``, step y when ``e > 0.5``.

    Parameters
    ----------
    x1, y1, x2, y2 : int
        End points in the first octant (``0 <= y2 - y1 <= x2 - x1``).

    Returns
    -------
    xx, yy : ndarray of intp
        ``dx + 1`` pixels from ``(x1, y1)`` to ``(x2, y2)``.

    Notes
    -----
    The course's first form, literally (floats included). Where the ideal line passes exactly
    through a midpoint (``e == 0.5`` in exact arithmetic) the accumulated float error can land
    on either side of 0.5, so this form may step y one column earlier than the integer forms
    there, e.g. (0,0)-(6,5) at x = 3; everywhere else it agrees with them. The integer forms
    exist to remove this (and the division).

    Examples
    --------
    >>> bresenham_float(0, 0, 4, 1)[1]
    array([0, 0, 0, 1, 1])
    """
    x, y, x2, dx, dy = _first_octant(x1, y1, x2, y2)
    a = dy / dx if dx else 0.0
    e = 0.0
    xx, yy = [], []
    while x < x2:
        xx.append(x)
        yy.append(y)
        e = e + a
        x = x + 1
        if e > 0.5:
            y = y + 1
            e = e - 1
    xx.append(x)
    yy.append(y)
    return index_arrays(xx, yy)


# Course form (LINE-02, step 2 of 6), kept beside its neighbours on purpose.
def bresenham_no_division(x1, y1, x2, y2):
    """LINE-02, "supprimer la division par dx": ``e += dy``, step when ``e > dx/2``, ``e -= dx``.

    The float form with ``e`` scaled by ``dx``: ``e`` is now an integer, compared with
    ``dx / 2``. Same parameters and result as :func:`bresenham_float`, without its float error.

    Examples
    --------
    >>> bresenham_no_division(0, 0, 4, 1)[1]
    array([0, 0, 0, 1, 1])
    """
    x, y, x2, dx, dy = _first_octant(x1, y1, x2, y2)
    e = 0
    xx, yy = [], []
    while x < x2:
        xx.append(x)
        yy.append(y)
        e = e + dy
        x = x + 1
        if e > dx / 2:
            y = y + 1
            e = e - dx
    xx.append(x)
    yy.append(y)
    return index_arrays(xx, yy)


# Course form (LINE-02, step 3 of 6), kept beside its neighbours on purpose.
def bresenham_no_half(x1, y1, x2, y2):
    """LINE-02, "division par 2 à supprimer": ``e += 2 dy``, step when ``e > dx``, ``e -= 2 dx``.

    Everything doubled, so that the comparison needs no ``/ 2``. Same result as
    :func:`bresenham_no_division`.

    Examples
    --------
    >>> bresenham_no_half(0, 0, 4, 1)[1]
    array([0, 0, 0, 1, 1])
    """
    x, y, x2, dx, dy = _first_octant(x1, y1, x2, y2)
    e = 0
    xx, yy = [], []
    while x < x2:
        xx.append(x)
        yy.append(y)
        e = e + 2 * dy
        x = x + 1
        if e > dx:
            y = y + 1
            e = e - 2 * dx
    xx.append(x)
    yy.append(y)
    return index_arrays(xx, yy)


# Course form (LINE-02, step 4 of 6), kept beside its neighbours on purpose.
def bresenham_sign_test(x1, y1, x2, y2):
    """LINE-02, "tester le signe de e": start at ``e = -dx`` so that the test is ``e > 0``.

    :func:`bresenham_no_half` with ``e`` shifted by ``-dx``. Same result.

    Examples
    --------
    >>> bresenham_sign_test(0, 0, 4, 1)[1]
    array([0, 0, 0, 1, 1])
    """
    x, y, x2, dx, dy = _first_octant(x1, y1, x2, y2)
    e = -dx
    xx, yy = [], []
    while x < x2:
        xx.append(x)
        yy.append(y)
        e = e + 2 * dy
        x = x + 1
        if e > 0:
            y = y + 1
            e = e - 2 * dx
    xx.append(x)
    yy.append(y)
    return index_arrays(xx, yy)


# Course form (LINE-02, step 5 of 6), kept beside its neighbours on purpose.
def bresenham_single_update(x1, y1, x2, y2):
    """LINE-02, "modifier e qu'une seule fois": ``e = 2 dy - dx``, ``+= 2(dy - dx)`` or ``2 dy``.

    :func:`bresenham_sign_test` with the next increment ``2 dy`` folded into ``e`` in advance, so
    that each iteration changes ``e`` once. Same result.

    Examples
    --------
    >>> bresenham_single_update(0, 0, 4, 1)[1]
    array([0, 0, 0, 1, 1])
    """
    x, y, x2, dx, dy = _first_octant(x1, y1, x2, y2)
    e = 2 * dy - dx
    xx, yy = [], []
    while x < x2:
        xx.append(x)
        yy.append(y)
        x = x + 1
        if e > 0:
            y = y + 1
            e = e + 2 * (dy - dx)
        else:
            e = e + 2 * dy
    xx.append(x)
    yy.append(y)
    return index_arrays(xx, yy)


# Course form (LINE-02, step 6 of 6), kept beside its neighbours on purpose.
def bresenham_integer(x1, y1, x2, y2):
    """LINE-02, the course's final form: ``e = 2 dy - dx``, ``IncH = 2 dy``, ``IncD = 2(dy - dx)``.

    Parameters and returns as :func:`bresenham_float` (end points in the first octant, the
    ``dx + 1`` pixels from ``(x1, y1)`` to ``(x2, y2)``), without its float error.

    Notes
    -----
    Course, "calculer d'avance les deux incréments possibles pour e : déplacement horizontal ou
    diagonal". Integers only, one addition and one sign test a pixel. The test is strict
    (``e > 0``): where the ideal line passes exactly through the midpoint between two pixels,
    the horizontal pixel (E) wins.

    Examples
    --------
    >>> xx, yy = bresenham_integer(0, 0, 6, 2)
    >>> yy
    array([0, 0, 1, 1, 1, 2, 2])
    """
    x, y, x2, dx, dy = _first_octant(x1, y1, x2, y2)
    e = 2 * dy - dx
    inc_h = 2 * dy
    inc_d = 2 * (dy - dx)
    xx, yy = [], []
    while x < x2:
        xx.append(x)
        yy.append(y)
        x = x + 1
        if e > 0:
            y = y + 1
            e = e + inc_d
        else:
            e = e + inc_h
    xx.append(x)
    yy.append(y)
    return index_arrays(xx, yy)


BRESENHAM_FORMS = (bresenham_float, bresenham_no_division, bresenham_no_half,
                   bresenham_sign_test, bresenham_single_update, bresenham_integer)


# ---------------------------------------------------------------------------------------------
# LINE-02 in all eight octants: the course's loop (line_simple) and its vectorised form (line)
# ---------------------------------------------------------------------------------------------

def line_simple(r0, c0, r1, c1):
    """Bresenham's line between two pixels, in any of the eight octants (the course's loop).

    The simple, course-following form of :func:`line`, one segment at a time; :func:`line` draws
    the same pixels for many segments at once.

    Parameters
    ----------
    r0, c0 : int
        Start pixel (row, column).
    r1, c1 : int
        End pixel (row, column).

    Returns
    -------
    rr, cc : ndarray of intp
        The ``max(|r1 - r0|, |c1 - c0|) + 1`` pixels, in order from the start to the end
        (``rr, cc`` index an image directly, as ``skimage.draw.line``'s do).

    Raises
    ------
    InvalidInputError
        Non-integral or non-finite coordinates, coordinates beyond ``±MAX_INTEGER_COORDINATE``,
        more than ``MAX_LINE_PIXELS`` pixels.

    Notes
    -----
    The course's final form (:func:`bresenham_integer`) run in the first octant of a renamed
    frame: ``x`` is the axis with the larger extent (columns when ``|dc| >= |dr|``), and both
    axes step by the sign of their extent. The decision ``e > 0`` is strict, so at an exact
    midpoint tie the pixel stays on the row (column) of the previous one, counted from the start:
    the line is not symmetric: ``line_simple(a, b)`` and ``line_simple(b, a)`` differ where
    ties occur.
    ``skimage.draw.line`` uses ``d >= 0`` instead, i.e. steps at ties.

    Examples
    --------
    >>> rr, cc = line_simple(0, 0, 2, 6)
    >>> rr
    array([0, 0, 1, 1, 1, 2, 2])
    >>> line_simple(3, 3, 3, 3)
    (array([3]), array([3]))
    """
    r0, c0, r1, c1 = segment_end_points((r0, c0, r1, c1), END_POINTS)
    dr, dc = r1 - r0, c1 - c0
    steep = abs(dr) > abs(dc)
    # rename so that the loop is the course's first-octant loop, x the major axis
    x, y, dx, dy, sx, sy = ((r0, c0, abs(dr), abs(dc), _sign(dr), _sign(dc)) if steep else
                            (c0, r0, abs(dc), abs(dr), _sign(dc), _sign(dr)))
    e, inc_h, inc_d = 2 * dy - dx, 2 * dy, 2 * (dy - dx)
    xx, yy = [], []
    for _ in range(dx + 1):
        xx.append(x)
        yy.append(y)
        x += sx
        if e > 0:
            y += sy
            e += inc_d
        else:
            e += inc_h
    rr, cc = (xx, yy) if steep else (yy, xx)
    return index_arrays(rr, cc)


def _sign(value: int) -> int:
    return (value > 0) - (value < 0)


def _segments(segments) -> np.ndarray:
    """(N, 4) int64 array of (r0, c0, r1, c1), checked like
    :func:`~reference_impl.raster._checks.integer_coordinate`."""
    try:
        raw = np.asarray(segments)
    except (TypeError, ValueError):     # ragged rows: finite_array names the argument
        raw = finite_array(segments, "segments", shape=(None, 4))
    if raw.shape in ((0,), (0, 4)):
        return np.zeros((0, 4), np.int64)   # an empty batch draws nothing
    if raw.dtype.kind in "iu" and raw.ndim == 2 and raw.shape[1] == 4:
        array = raw                     # integers stay exact (no float round trip)
    else:
        array = finite_array(segments, "segments", shape=(None, 4))
        bad = np.argwhere(array != np.round(array))
        if len(bad):
            raise InvalidInputError(f"segments: expected integer coordinates, got "
                                    f"{array[tuple(bad[0])]} at index {tuple(map(int, bad[0]))}")
    # max and min apart: np.abs of the most negative int64 is negative
    if array.size and (array.max() > MAX_INTEGER_COORDINATE
                       or array.min() < -MAX_INTEGER_COORDINATE):
        raise InvalidInputError("segments: expected coordinates within ±2**53")
    return array.astype(np.int64)


def line(segments):
    """Bresenham's lines of many segments at once, vectorised (no Python loop per segment).

    The vectorised form of :func:`line_simple` (the course's loop): the same pixels, for an
    ``(N, 4)`` array of the segments it takes one at a time.

    Parameters
    ----------
    segments : (N, 4) array_like of int
        One segment a row, ``(r0, c0, r1, c1)`` as in :func:`line_simple`; an empty sequence
        draws nothing.

    Returns
    -------
    rr, cc : ndarray of intp
        The pixels of every segment, segment after segment, each in drawing order.
    segment_index : ndarray of intp
        The row of ``segments`` each pixel belongs to.

    Raises
    ------
    InvalidInputError
        As :func:`line_simple`, for any segment; also a total of more than ``MAX_BATCH_PIXELS``.

    Notes
    -----
    The course's loop has a closed form. Its error before step ``k`` is
    ``e = 2(k + 1) dy - (2 y_k + 1) dx``, so it steps exactly when ``(k + 1) dy / dx`` passes
    ``y_k + 1/2`` strictly: the minor offset of pixel ``k`` is ``k dy / dx`` rounded to the
    nearest integer, ties rounded down (towards the start)::

        y_k = ceil((2 k dy - dx) / (2 dx)) = floor((2 k dy + dx - 1) / (2 dx))

    numpy evaluates it for all pixels of a run of segments at once. The result equals
    :func:`line_simple` segment by segment (tested).

    Examples
    --------
    >>> rr, cc, index = line([[0, 0, 2, 6], [5, 5, 5, 5]])
    >>> rr, index
    (array([0, 0, 1, 1, 1, 2, 2, 5]), array([0, 0, 0, 0, 0, 0, 0, 1]))
    """
    table, steep, counts = _segment_table(_segments(segments))
    if len(counts) and np.max(counts) > MAX_LINE_PIXELS:
        i = int(np.argmax(counts))
        check_pixel_count(int(counts[i]), MAX_LINE_PIXELS, f"segment {i}")
    ends = np.cumsum(counts)
    total = int(ends[-1]) if len(ends) else 0
    check_pixel_count(total, MAX_BATCH_PIXELS, "the batch of segments")
    rr, cc = np.empty(total, np.intp), np.empty(total, np.intp)
    # runs of whole segments of about RUN_PIXELS pixels keep the work arrays in the CPU cache
    cuts = np.unique(np.searchsorted(ends, np.arange(0, total, RUN_PIXELS), side="right"))
    for lo, hi in zip(cuts, np.append(cuts[1:], len(counts))):
        p0, p1, reps = int(ends[lo] - counts[lo]), int(ends[hi - 1]), counts[lo:hi]
        first, twice_minor, bias, twice_major, major0, minor0, major_step, minor_step = (
            np.repeat(column, reps) for column in table[:, lo:hi])
        k = np.arange(p0, p1, dtype=np.float64)
        k -= first
        # float64 is exact here: every value is an integer of at most 2**53, and floor(p / q)
        # of the rounded quotient is exact while p < 2**53 (a fractional p / q is at least 1/q
        # from an integer); MAX_LINE_PIXELS keeps p = 2 k dy + dx - 1 below 2 * 10**14
        minor = np.floor((k * twice_minor + bias) / twice_major)
        minor *= minor_step
        minor += minor0
        k *= major_step
        k += major0
        steep_here = np.repeat(steep[lo:hi], reps)
        rr[p0:p1] = np.where(steep_here, k, minor)
        cc[p0:p1] = np.where(steep_here, minor, k)
    segment_index = np.repeat(np.arange(len(counts), dtype=np.intp), counts)
    return rr, cc, segment_index


def _segment_table(seg: np.ndarray):
    """Per segment: float64 rows of what the closed form of :func:`line` needs, steep, counts."""
    r0, c0, r1, c1 = seg.T
    dr, dc = r1 - r0, c1 - c0
    steep = np.abs(dr) > np.abs(dc)
    major = np.where(steep, np.abs(dr), np.abs(dc))
    minor = np.where(steep, np.abs(dc), np.abs(dr))
    counts = major + 1
    table = np.stack([np.cumsum(counts) - counts,               # index of the segment's first pixel
                      2 * minor, np.maximum(major - 1, 0),      # 2 dy and dx - 1 (0 for one pixel)
                      np.maximum(2 * major, 1),                 # 2 dx
                      np.where(steep, r0, c0), np.where(steep, c0, r0),
                      np.where(steep, np.sign(dr), np.sign(dc)),
                      np.where(steep, np.sign(dc), np.sign(dr))]).astype(np.float64)
    return table, steep, counts
