"""CLIP-02 and CLIP-03: Cohen-Sutherland segment clipping with region outcodes, in 2D and 3D.

The course ("Algorithme de Cohen et Sutherland") labels the nine regions around the window
with 4-bit codes, bit 1 being the rightmost::

    1001 | 1000 | 1010        above (y > ymax)
    -----+------+-----
    0001 | 0000 | 0010        bit 1 (value 1): x < xmin    bit 2 (value 2): x > xmax
    -----+------+-----
    0101 | 0100 | 0110        below (y < ymin)

so bit 1 (value 1) is left, bit 2 (value 2) right, bit 3 (value 4) below and bit 4 (value 8)
above, in continuous coordinates with y pointing up (the course's picture puts "above" on the
top row). The 3D extension ("Clipping 3D", 6-bit outcode) adds ``b4 : z > zmax`` and
``b5 : z < zmin``; counting the course's bits from b0 these have values 16 and 32.

The window is closed: a point on its edge has code 0.
"""
from __future__ import annotations

import numpy as np

from reference_impl.clip.point import (
    as_points,
    as_window,
    check_magnitude,
    segment_batch,
    segment_end_points,
)
from reference_impl.errors import InvalidInputError, finite_array

LEFT, RIGHT, BELOW, ABOVE = 1, 2, 4, 8
Z_ABOVE, Z_BELOW = 16, 32          # 3D only: z > zmax, z < zmin


def _boundaries_2d(box):
    """(bit, axis, edge, sign) per boundary, in bit order; outside when sign * (p - edge) > 0."""
    xmin, ymin, xmax, ymax = box
    return ((LEFT, 0, xmin, -1), (RIGHT, 0, xmax, 1), (BELOW, 1, ymin, -1), (ABOVE, 1, ymax, 1))


def _boundaries_3d(box):
    xmin, ymin, zmin, xmax, ymax, zmax = box
    return _boundaries_2d((xmin, ymin, xmax, ymax)) + ((Z_ABOVE, 2, zmax, 1),
                                                       (Z_BELOW, 2, zmin, -1))


def _codes(points: np.ndarray, boundaries) -> np.ndarray:
    code = np.zeros(len(points), np.int64)
    for bit, axis, edge, sign in boundaries:
        code |= np.where(sign * (points[:, axis] - edge) > 0, bit, 0)
    return code


def outcode(points, window) -> np.ndarray | int:
    """Cohen-Sutherland region codes of points against a window.

    Parameters
    ----------
    points : (N, 2) array_like or (2,) array_like
        Points (x, y).
    window : (4,) array_like
        ``(xmin, ymin, xmax, ymax)``.

    Returns
    -------
    codes : (N,) ndarray of int64, or int for a single point
        ``LEFT`` (1) if x < xmin, ``RIGHT`` (2) if x > xmax, ``BELOW`` (4) if y < ymin,
        ``ABOVE`` (8) if y > ymax, or-ed together; 0 inside or on the boundary.

    Notes
    -----
    The course's layout 1001 1000 1010 / 0001 0000 0010 / 0101 0100 0110 (see the module
    docstring for the bit values).

    Examples
    --------
    >>> outcode([[-1, 3], [1, 3], [3, 3], [-1, 1], [1, 1], [3, 1], [-1, -1], [1, -1], [3, -1]],
    ...         (0, 0, 2, 2)).reshape(3, 3)
    array([[ 9,  8, 10],
           [ 1,  0,  2],
           [ 5,  4,  6]])
    """
    single = np.ndim(points) == 1
    codes = _codes(as_points(points, "points"), _boundaries_2d(as_window(window)))
    return int(codes[0]) if single else codes


def _clip_loop(a: np.ndarray, b: np.ndarray, boundaries):
    """The course's loop, for one segment in any dimension; returns (a, b) or None."""
    code_a, code_b = (int(_codes(p[None], boundaries)[0]) for p in (a, b))
    while True:
        if code_a | code_b == 0:
            return a, b                  # trivial accept: both end points inside
        if code_a & code_b:
            return None                  # trivial reject: both beyond the same boundary
        # Move an outside end point onto the boundary of its lowest set bit; the other end is
        # not beyond that boundary (else the AND would be non-zero), so the division is safe.
        outside_is_a = code_a != 0
        out, other, code = (a, b, code_a) if outside_is_a else (b, a, code_b)
        bit, axis, edge, _ = next(bd for bd in boundaries if code & bd[0])
        t = (edge - out[axis]) / (other[axis] - out[axis])
        moved = out + t * (other - out)
        moved[axis] = edge               # exactly on the boundary, whatever the rounding
        new_code = int(_codes(moved[None], boundaries)[0])
        if outside_is_a:
            a, code_a = moved, new_code
        else:
            b, code_b = moved, new_code


def cohen_sutherland_simple(p0, p1, window):
    """Clip the segment p0-p1 to a window with Cohen-Sutherland's outcodes (the course's form).

    The simple, course-following form of :func:`cohen_sutherland`, one segment at a time.

    Parameters
    ----------
    p0, p1 : (2,) array_like
        End points (x, y). ``p0 == p1`` is allowed (a zero-length segment).
    window : (4,) array_like
        ``(xmin, ymin, xmax, ymax)``, closed.

    Returns
    -------
    clipped : tuple of two (2,) float ndarrays, or None
        ``(q0, q1)``, the part inside the window in the direction p0 -> p1, or None when the
        segment misses the window. A segment touching the window at a single point (a corner,
        or a zero-length segment inside) gives ``q0 == q1``.

    Raises
    ------
    InvalidInputError
        NaN/inf or wrong shapes, an inverted window, coordinates above ``MAX_CLIP_COORDINATE``.

    Notes
    -----
    The course's algorithm: compute both outcodes; trivial accept when both are 0
    (``(b4 b3 b2 b1)_P5 | (b4 b3 b2 b1)_P6 = 0``), trivial reject when their AND is not 0,
    otherwise intersect with one boundary and repeat with the remaining part ("réitérer les
    tests avec les parties restantes"). The intersection uses the parametric form the course
    gives for the top boundary, ``t = (ymax - y0) / (y1 - y0)``, ``x = x0 + t (x1 - x0)``. The
    course does not say which boundary comes first; here the outside end point (p0 first) is
    moved onto the boundary of its lowest set bit: left, right, below, above. Results are
    accurate to a few units of roundoff of the largest coordinate involved.

    Examples
    --------
    >>> q0, q1 = cohen_sutherland_simple((-1, 0.5), (3, 0.5), (0, 0, 2, 2))
    >>> q0.tolist(), q1.tolist()
    ([0.0, 0.5], [2.0, 0.5])
    >>> cohen_sutherland_simple((-1, 3), (3, 3), (0, 0, 2, 2)) is None
    True
    """
    a, b = segment_end_points(p0, p1)
    return _clip_loop(a.copy(), b.copy(), _boundaries_2d(as_window(window)))


def cohen_sutherland(p0, p1, window):
    """Cohen-Sutherland on N segments at once (vectorised form of :func:`cohen_sutherland_simple`).

    Takes arrays of the end points :func:`cohen_sutherland_simple` takes one at a time.

    Parameters
    ----------
    p0, p1 : (N, 2) array_like
        End points of the segments.
    window : (4,) array_like
        ``(xmin, ymin, xmax, ymax)``, closed.

    Returns
    -------
    accepted : (N,) ndarray of bool
        Whether anything of the segment lies in the window.
    q0, q1 : (N, 2) ndarray of float
        Clipped end points (direction p0 -> p1); NaN where not accepted.

    Notes
    -----
    Same decisions and same arithmetic as the scalar form: each pass accepts or rejects the
    settled segments and moves one outside end point of every other segment onto the boundary
    of its lowest set bit. Each move puts a point exactly on a boundary that it never leaves
    again, so the loop ends after a few passes.

    Examples
    --------
    >>> ok, q0, q1 = cohen_sutherland([[-1, 0.5], [3, 3]], [[3, 0.5], [4, 4]], (0, 0, 2, 2))
    >>> ok.tolist(), q0[0].tolist(), q1[0].tolist()
    ([True, False], [0.0, 0.5], [2.0, 0.5])
    """
    a, b = (ends.copy() for ends in segment_batch(p0, p1))
    boundaries = _boundaries_2d(as_window(window))
    code_a, code_b = _codes(a, boundaries), _codes(b, boundaries)
    accepted = np.zeros(len(a), bool)
    active = np.ones(len(a), bool)
    while active.any():
        accepted |= active & ((code_a | code_b) == 0)
        active &= ((code_a | code_b) != 0) & ((code_a & code_b) == 0)
        for points, others, codes, move in ((a, b, code_a, active & (code_a != 0)),
                                            (b, a, code_b, active & (code_a == 0))):
            points[move] = _move_many(points[move], others[move], codes[move], boundaries)
            codes[move] = _codes(points[move], boundaries)
    a[~accepted] = np.nan
    b[~accepted] = np.nan
    return accepted, a, b


def _move_many(out: np.ndarray, other: np.ndarray, code: np.ndarray, boundaries) -> np.ndarray:
    """Each outside point moved along its segment onto the boundary of its lowest set bit."""
    lowest = code & -code
    axis = np.select([lowest == bd[0] for bd in boundaries], [bd[1] for bd in boundaries])
    edge = np.select([lowest == bd[0] for bd in boundaries], [bd[2] for bd in boundaries])
    rows = np.arange(len(out))
    t = (edge - out[rows, axis]) / (other[rows, axis] - out[rows, axis])
    moved = out + t[:, None] * (other - out)
    moved[rows, axis] = edge
    return moved


def outcode_3d(points, box) -> np.ndarray | int:
    """6-bit Cohen-Sutherland codes of 3D points against a box (xmin, ymin, zmin, xmax, ymax, zmax).

    Bits 1, 2, 4, 8 as in 2D (:func:`outcode`), plus ``Z_ABOVE`` (16) for z > zmax and
    ``Z_BELOW`` (32) for z < zmin (the course's b4 and b5).

    Examples
    --------
    >>> outcode_3d([[0.5, 0.5, 2], [0.5, 0.5, -1], [-1, 2, 0.5]], (0, 0, 0, 1, 1, 1)).tolist()
    [16, 32, 9]
    """
    single = np.ndim(points) == 1
    pts = check_magnitude(finite_array(points, "points", shape=(3,) if single else (None, 3)),
                          "points").reshape(-1, 3)
    codes = _codes(pts, _boundaries_3d(_as_box(box)))
    return int(codes[0]) if single else codes


def _as_box(box) -> np.ndarray:
    values = check_magnitude(finite_array(box, "box", shape=(6,)), "box")
    if np.any(values[:3] > values[3:]):
        raise InvalidInputError(f"box: expected (xmin, ymin, zmin, xmax, ymax, zmax) with each min "
                                f"<= max, got {tuple(float(v) for v in values)}")
    return values


def cohen_sutherland_3d(p0, p1, box):
    """Clip a 3D segment to an axis-aligned box with 6-bit outcodes (the course's 3D extension).

    Parameters
    ----------
    p0, p1 : (3,) array_like
        End points (x, y, z).
    box : (6,) array_like
        ``(xmin, ymin, zmin, xmax, ymax, zmax)``, closed.

    Returns
    -------
    clipped : tuple of two (3,) float ndarrays, or None
        The part inside the box in the direction p0 -> p1, or None.

    Notes
    -----
    "Clipping 3D : extension de l'algorithme de Cohen & Sutherland, 6 bits pour le outcode,
    b4 : z > zmax, b5 : z < zmin". The same loop as in 2D; the boundaries are taken in bit
    order left, right, below, above, z > zmax, z < zmin.

    Examples
    --------
    >>> q0, q1 = cohen_sutherland_3d((0.5, 0.5, -1), (0.5, 0.5, 3), (0, 0, 0, 1, 1, 1))
    >>> q0.tolist(), q1.tolist()
    ([0.5, 0.5, 0.0], [0.5, 0.5, 1.0])
    """
    a, b = segment_end_points(p0, p1, dimension=3)
    return _clip_loop(a.copy(), b.copy(), _boundaries_3d(_as_box(box)))
