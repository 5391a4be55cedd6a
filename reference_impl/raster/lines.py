"""LINE-01, LINE-02 and LINE-03: segments from the cartesian equation, Bresenham's successive
forms, and the three requirements of a discrete segment.

Two coordinate conventions meet here:

- the course's first-octant functions (``line_equation*``, ``bresenham_*``) take the course's
  ``(x1, y1, x2, y2)`` and return ``xx, yy``, the pixels ``AfficherPixel(x, y)`` would light;
- :func:`line_simple` (the course's loop, one segment) takes scikit-image's ``(r0, c0, r1, c1)``
  and returns ``rr, cc``; :func:`line`, its vectorised form, takes an ``(N, 4)`` array of such
  rows and returns the same pixels segment after segment (and which segment each belongs to).
  The course's ``x`` is the column and ``y`` the row, so ``bresenham_integer(c0, r0, c1, r1)``
  returns ``cc, rr`` of ``line_simple(r0, c0, r1, c1)`` in the first octant.

Every segment includes both end points. The course's Bresenham loops (``while (x < x2)
{ AfficherPixel(x, y); ... }``) stop before plotting ``(x2, y2)``; we plot it too, as the
course's cartesian example does ("Tracé : (1,1) à (5,6)" lists (5,6)) and as
``skimage.draw.line`` does.

Limits: coordinates must lie within ``±MAX_INTEGER_COORDINATE`` (2**53, where floats still hold
every integer exactly; ``reference_impl.limits`` derives it) and a segment may not have more than
``MAX_LINE_PIXELS`` (10**7) pixels; a batch given to :func:`line` may not have more than
``MAX_BATCH_PIXELS`` (5 * 10**7) pixels in all (about 2 GB of int64 work arrays). Beyond these
an :class:`InvalidInputError` says so, rather than a long loop or a MemoryError.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array, integer_scalar
from reference_impl.limits import MAX_INTEGER_COORDINATE

MAX_LINE_PIXELS = 10 ** 7
MAX_BATCH_PIXELS = 5 * 10 ** 7
ROUNDINGS = ("truncate", "nearest")


# ---------------------------------------------------------------------------------------------
# Input checks shared by the line, circle and ellipse modules
# ---------------------------------------------------------------------------------------------

def integer_coordinate(value, name: str) -> int:
    """``value`` as an exact Python int within ``±MAX_INTEGER_COORDINATE``, or InvalidInputError.

    Integers are kept as they are (``integer_scalar`` goes through a float, which would round
    values beyond 2**53); floats must be finite and integral.
    """
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        number = int(value)
    else:
        number = integer_scalar(value, name)
    if abs(number) > MAX_INTEGER_COORDINATE:
        raise InvalidInputError(f"{name}: expected a coordinate within ±2**53, got {number}")
    return number


def _check_pixel_count(count: int, limit: int, what: str) -> None:
    if count > limit:
        raise InvalidInputError(f"{what} would have {count} pixels, more than the limit of "
                                f"{limit}; split it or clip it to the image first")


def _index_arrays(*sequences) -> tuple[np.ndarray, ...]:
    return tuple(np.asarray(s, dtype=np.intp) for s in sequences)


# ---------------------------------------------------------------------------------------------
# LINE-01: the cartesian equation y = a x + b
# ---------------------------------------------------------------------------------------------

def _rounded_ordinate(y1: int, numerator: np.ndarray, denominator: int,
                      rounding: str) -> np.ndarray:
    """``y1 + numerator / denominator`` (denominator > 0) rounded exactly, in integers.

    Split as ``y1 + q + r / denominator`` with ``0 <= r < denominator``, so that nothing larger
    than the segment's own extents is multiplied: ``y1`` may be near 2**53 and ``dy * x`` would
    overflow int64 there.
    """
    quotient, remainder = np.divmod(numerator, denominator)
    floor = y1 + quotient
    if rounding == "truncate":
        # C's (int) cast truncates towards zero: one above the floor for a negative non-integer
        return floor + ((remainder > 0) & (floor < 0))
    return floor + (2 * remainder >= denominator)                   # floor(v + 1/2)


def _check_rounding(rounding: str) -> None:
    if rounding not in ROUNDINGS:
        raise InvalidInputError(f"rounding: expected one of {ROUNDINGS}, got {rounding!r}")


def _course_points(x1, y1, x2, y2):
    names = ("x1", "y1", "x2", "y2")
    x1, y1, x2, y2 = (integer_coordinate(v, n) for v, n in zip((x1, y1, x2, y2), names))
    _check_pixel_count(max(abs(x2 - x1), abs(y2 - y1)) + 1, MAX_LINE_PIXELS, "the segment")
    return x1, y1, x2, y2


def _step_x(x1, y1, x2, y2, rounding):
    """One pixel per column: y = a x + b, with a = dy/dx and b = y1 - a x1."""
    dx, dy = x2 - x1, y2 - y1
    if dx == 0:                         # a single point (callers reject a vertical segment)
        return _index_arrays([x1], [y1])
    if dx < 0:                          # same a = dy/dx, positive denominator
        dx, dy = -dx, -dy
    step = 1 if x2 >= x1 else -1
    offset = np.arange(0, x2 - x1 + step, step, dtype=np.int64)
    # a x + b = y1 + dy (x - x1) / dx, evaluated exactly so that no float error moves a pixel
    # (the course evaluates it in floats: "lenteur due à l'utilisation de réels")
    yy = _rounded_ordinate(y1, dy * offset, dx, rounding)
    return _index_arrays(x1 + offset, yy)


def line_equation_x(x1, y1, x2, y2, rounding: str = "truncate"):
    """LINE-01, first version: step x, light ``(x, (int)(a x + b))``.

    Parameters
    ----------
    x1, y1, x2, y2 : int
        End points, the course's ``(x, y)`` coordinates. ``x1 != x2`` unless the segment is a
        single point.
    rounding : {"truncate", "nearest"}
        ``"truncate"`` is the course's ``(int)`` cast (towards zero); ``"nearest"`` rounds
        half up, ``floor(a x + b + 1/2)``.

    Returns
    -------
    xx, yy : ndarray of intp
        One pixel per column from ``x1`` to ``x2`` (both included).

    Raises
    ------
    InvalidInputError
        Non-integral or non-finite coordinates, a vertical segment (no equation ``y = a x + b``),
        more than ``MAX_LINE_PIXELS`` pixels.

    Notes
    -----
    Course, "Tracé de segments par l'équation cartésienne", ``DroiteSimple``, "Incrémentation
    suivant l'axe x": ``a = (y2 - y1) / (x2 - x1)``, ``b = y1 - a x1``. For a slope above 1 the
    pixels are not connected: the course's (1,1)-(5,6) example jumps from (4,4) to (5,6).
    ``a x + b`` is evaluated exactly as a fraction over ``dx``.

    Examples
    --------
    >>> xx, yy = line_equation_x(1, 1, 5, 6)
    >>> list(zip(xx.tolist(), yy.tolist()))
    [(1, 1), (2, 2), (3, 3), (4, 4), (5, 6)]
    """
    _check_rounding(rounding)
    x1, y1, x2, y2 = _course_points(x1, y1, x2, y2)
    if x1 == x2 and y1 != y2:
        raise InvalidInputError("x1, x2: x1 == x2 makes a vertical segment, which has no equation "
                                "y = a x + b; use line_equation, which steps y")
    return _step_x(x1, y1, x2, y2, rounding)


def line_equation(x1, y1, x2, y2, rounding: str = "truncate"):
    """LINE-01, second version: step x when ``|slope| <= 1``, else step y with ``x = (y - b)/a``.

    Parameters
    ----------
    x1, y1, x2, y2 : int
        End points, the course's ``(x, y)`` coordinates.
    rounding : {"truncate", "nearest"}
        As in :func:`line_equation_x`.

    Returns
    -------
    xx, yy : ndarray of intp
        ``max(|dx|, |dy|) + 1`` pixels from ``(x1, y1)`` to ``(x2, y2)``.

    Notes
    -----
    Course: "Il faut switcher entre les deux versions en fonction de la pente de la droite :
    pente < 1 : version x, pente > 1 : version y" (a slope of exactly 1 takes the x version).
    With ``rounding="nearest"`` the pixels are those of Bresenham's line except where the ideal
    ordinate is exactly half-way between two pixels: rounding half up picks the larger one.

    Examples
    --------
    >>> xx, yy = line_equation(1, 1, 5, 6)
    >>> list(zip(xx.tolist(), yy.tolist()))
    [(1, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6)]
    """
    _check_rounding(rounding)
    x1, y1, x2, y2 = _course_points(x1, y1, x2, y2)
    if abs(y2 - y1) <= abs(x2 - x1):
        return _step_x(x1, y1, x2, y2, rounding)
    # x = (y - b) / a is the same equation with the roles of x and y exchanged
    yy, xx = _step_x(y1, x1, y2, x2, rounding)
    return xx, yy


# ---------------------------------------------------------------------------------------------
# LINE-02: Bresenham, the course's successive first-octant forms
# ---------------------------------------------------------------------------------------------

def _first_octant(x1, y1, x2, y2):
    x1, y1, x2, y2 = _course_points(x1, y1, x2, y2)
    dx, dy = x2 - x1, y2 - y1
    if not 0 <= dy <= dx:
        raise InvalidInputError(f"x1, y1, x2, y2: the course's forms need the first octant "
                                f"x2 >= x1, y2 >= y1, x2 - x1 >= y2 - y1; got dx={dx}, dy={dy} "
                                f"(use line_simple() for the other octants)")
    return x1, y1, x2, dx, dy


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
    return _index_arrays(xx, yy)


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
    return _index_arrays(xx, yy)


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
    return _index_arrays(xx, yy)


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
    return _index_arrays(xx, yy)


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
    return _index_arrays(xx, yy)


def bresenham_integer(x1, y1, x2, y2):
    """LINE-02, the course's final form: ``e = 2 dy - dx``, ``IncH = 2 dy``, ``IncD = 2(dy - dx)``.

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
    return _index_arrays(xx, yy)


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
    names = ("r0", "c0", "r1", "c1")
    r0, c0, r1, c1 = (integer_coordinate(v, n) for v, n in zip((r0, c0, r1, c1), names))
    dr, dc = r1 - r0, c1 - c0
    _check_pixel_count(max(abs(dr), abs(dc)) + 1, MAX_LINE_PIXELS, "the segment")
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
    return _index_arrays(rr, cc)


def _sign(value: int) -> int:
    return (value > 0) - (value < 0)


def _segments(segments) -> np.ndarray:
    """(N, 4) int64 array of (r0, c0, r1, c1), checked like :func:`integer_coordinate`."""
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
        _check_pixel_count(int(counts[i]), MAX_LINE_PIXELS, f"segment {i}")
    ends = np.cumsum(counts)
    total = int(ends[-1]) if len(ends) else 0
    _check_pixel_count(total, MAX_BATCH_PIXELS, "the batch of segments")
    rr, cc = np.empty(total, np.intp), np.empty(total, np.intp)
    # runs of whole segments of about _RUN pixels keep the work arrays in the CPU cache
    cuts = np.unique(np.searchsorted(ends, np.arange(0, total, _RUN), side="right"))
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


_RUN = 1 << 16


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


# ---------------------------------------------------------------------------------------------
# LINE-03: the three requirements of a discrete segment
# ---------------------------------------------------------------------------------------------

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
        Pixels in drawing order (as :func:`line_simple` returns them).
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
    if connectivity not in (4, 8):
        raise InvalidInputError(f"connectivity: expected 4 or 8, got {connectivity!r}")
    rr, cc = _pixels(rr, cc)
    step_r, step_c = np.abs(np.diff(rr)), np.abs(np.diff(cc))
    if connectivity == 8:
        return bool(np.all(np.maximum(step_r, step_c) == 1))
    return bool(np.all(step_r + step_c == 1))


def _end_points(r0, c0, r1, c1):
    names = ("r0", "c0", "r1", "c1")
    return tuple(integer_coordinate(v, n) for v, n in zip((r0, c0, r1, c1), names))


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
    if connectivity not in (4, 8):
        raise InvalidInputError(f"connectivity: expected 4 or 8, got {connectivity!r}")
    rr, cc = _pixels(rr, cc)
    r0, c0, r1, c1 = _end_points(r0, c0, r1, c1)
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
        The pixels of the discrete segment.
    r0, c0, r1, c1 : int
        Its end points.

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
    r0, c0, r1, c1 = _end_points(r0, c0, r1, c1)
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
    >>> meets_segment_requirements(*line_simple(0, 0, 3, 7), 0, 0, 3, 7)
    {'connected': True, 'minimal': True, 'within_half_pixel': True}
    """
    return {"connected": is_connected(rr, cc, 8),
            "minimal": is_minimal(rr, cc, r0, c0, r1, c1, 8),
            "within_half_pixel": is_within_half_pixel(rr, cc, r0, c0, r1, c1)}
