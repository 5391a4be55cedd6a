"""CIRC-02: the midpoint ellipse, two regions plus four-way symmetry.

The course names ellipses among the primitives to trace ("Traçage : segments de droites,
cercles, ellipses") without giving an algorithm, so this is the standard textbook form, the
midpoint ellipse of Foley, van Dam, Feiner & Hughes, *Computer Graphics: Principles and
Practice* (2nd ed., section 3.4, "MidpointEllipse"), the circle's method (CIRC-01) carried over
to ``f(x, y) = b**2 x**2 + a**2 y**2 - a**2 b**2`` with ``a`` the x (column) radius and ``b``
the y (row) radius. The choices written down:

- Quadrant from ``(0, b)`` to ``(a, 0)``, x rising, mirrored to ``(±x, ±y)``.
- Region 1 (slope above -1, x steps every time) while the gradient test at the next midpoint
  holds, ``a**2 (y - 1/2) > b**2 (x + 1)`` (Foley's test; Hearn & Baker test ``b**2 x < a**2 y``
  at the current pixel instead, which overshoots on small radii). Decision at
  ``(x + 1, y - 1/2)``: ``d1 < 0`` (inside) E, else SE.
- Region 2 (y steps every time) while ``y > 0``; decision at ``(x + 1/2, y - 1)``: ``d2 < 0``
  (inside) SE, else S.
- Both decisions are kept multiplied by 4, so that they are integers (``d1_0 = 4 b**2 -
  4 a**2 b + a**2``) and exact for any radius.
- A flat ellipse can leave region 1 at ``y = 0`` before ``x = a`` (for a = 10, b = 1 at x = 9);
  the textbook loop then never plots the tip ``(a, 0)``. We finish the quadrant along
  ``y = 0`` up to ``x = a``, which closes the curve.
- ``a = 0`` or ``b = 0`` give the degenerate ellipse, a segment (both: one pixel).
"""
from __future__ import annotations

import numpy as np

from reference_impl.raster._checks import integer_coordinate
from reference_impl.raster.circles import MAX_RADIUS, integer_radius, unique_in_order


def ellipse_quadrant(a, b):
    """CIRC-02: one quadrant of the midpoint ellipse, incremental integer form.

    Parameters
    ----------
    a : int
        Radius along x (columns), ``>= 0``.
    b : int
        Radius along y (rows), ``>= 0``.

    Returns
    -------
    x, y : ndarray of intp
        Pixels from ``(0, b)`` to ``(a, 0)``, x never falling, y never rising.

    Notes
    -----
    Foley et al.'s "MidpointEllipse" with its decisions times 4 (see the module docstring). Each
    increment is the difference of ``4 f`` between consecutive midpoints, so this equals
    :func:`ellipse_quadrant_direct`, which evaluates ``f`` at each midpoint (tested).

    Examples
    --------
    >>> x, y = ellipse_quadrant(4, 2)
    >>> list(zip(x.tolist(), y.tolist()))
    [(0, 2), (1, 2), (2, 2), (3, 1), (4, 0)]
    """
    a, b = integer_radius(a, "a"), integer_radius(b, "b")
    aa, bb = a * a, b * b
    x, y = 0, b
    xs, ys = [x], [y]
    d1 = 4 * bb - 4 * aa * b + aa                       # 4 f(1, b - 1/2)
    while aa * (2 * y - 1) > 2 * bb * (x + 1):          # region 1
        if d1 < 0:
            d1 += 4 * bb * (2 * x + 3)
        else:
            d1 += 4 * bb * (2 * x + 3) + 4 * aa * (2 - 2 * y)
            y -= 1
        x += 1
        xs.append(x)
        ys.append(y)
    d2 = bb * (2 * x + 1) ** 2 + 4 * aa * (y - 1) ** 2 - 4 * aa * bb   # 4 f(x + 1/2, y - 1)
    while y > 0:                                        # region 2
        if d2 < 0:
            d2 += 4 * bb * (2 * x + 2) + 4 * aa * (3 - 2 * y)
            x += 1
        else:
            d2 += 4 * aa * (3 - 2 * y)
        y -= 1
        xs.append(x)
        ys.append(y)
    xs.extend(range(x + 1, a + 1))                      # the tip of a flat ellipse
    ys.extend([0] * (a - x))
    return np.asarray(xs, np.intp), np.asarray(ys, np.intp)


def ellipse_quadrant_direct(a, b):
    """The same quadrant, evaluating ``4 f`` at each midpoint: the simple version, for checking.

    Examples
    --------
    >>> [p.tolist() for p in ellipse_quadrant_direct(4, 2)]
    [[0, 1, 2, 3, 4], [2, 2, 2, 1, 0]]
    """
    a, b = integer_radius(a, "a"), integer_radius(b, "b")

    def four_f(twice_x, twice_y):                      # 4 f(x, y) from 2x, 2y
        return b * b * twice_x ** 2 + a * a * twice_y ** 2 - 4 * a * a * b * b
    x, y = 0, b
    xs, ys = [x], [y]
    while a * a * (2 * y - 1) > 2 * b * b * (x + 1):
        y -= four_f(2 * x + 2, 2 * y - 1) >= 0         # SE unless the midpoint is inside
        x += 1
        xs.append(x)
        ys.append(y)
    while y > 0:
        x += four_f(2 * x + 1, 2 * y - 2) < 0          # SE when the midpoint is inside
        y -= 1
        xs.append(x)
        ys.append(y)
    xs.extend(range(x + 1, a + 1))
    ys.extend([0] * (a - x))
    return np.asarray(xs, np.intp), np.asarray(ys, np.intp)


def ellipse_perimeter(r, c, r_radius, c_radius):
    """Pixels of an axis-aligned ellipse by the midpoint algorithm.

    Parameters
    ----------
    r, c : int
        Centre (row, column).
    r_radius, c_radius : int
        Half-axes along rows and columns, ``>= 0`` (as ``skimage.draw.ellipse_perimeter``).

    Returns
    -------
    rr, cc : ndarray of intp
        The perimeter pixels, each once, quadrant point by quadrant point.

    Raises
    ------
    InvalidInputError
        A non-integral or non-finite centre or half-axis, a negative half-axis, or one above
        ``MAX_RADIUS``.

    Notes
    -----
    :func:`ellipse_quadrant` with ``a = c_radius`` (x, columns) and ``b = r_radius`` (y, rows),
    mirrored four ways. ``skimage.draw.ellipse_perimeter`` uses another algorithm (Zingl's
    Bresenham-type error ellipse); the conformance case measures how far the two differ.
    With equal radii the pixels are not always those of :func:`~reference_impl.raster.circles.
    circle_perimeter`, whose octant symmetry forces the diagonal to agree.

    Examples
    --------
    >>> img = np.zeros((5, 9), np.uint8)
    >>> img[ellipse_perimeter(2, 4, 2, 4)] = 1
    >>> img
    array([[0, 0, 1, 1, 1, 1, 1, 0, 0],
           [0, 1, 0, 0, 0, 0, 0, 1, 0],
           [1, 0, 0, 0, 0, 0, 0, 0, 1],
           [0, 1, 0, 0, 0, 0, 0, 1, 0],
           [0, 0, 1, 1, 1, 1, 1, 0, 0]], dtype=uint8)
    """
    r, c = integer_coordinate(r, "r"), integer_coordinate(c, "c")
    x, y = ellipse_quadrant(integer_radius(c_radius, "c_radius"),
                            integer_radius(r_radius, "r_radius"))
    x4 = np.stack([x, -x, x, -x], axis=1).ravel()
    y4 = np.stack([y, y, -y, -y], axis=1).ravel()
    x4, y4 = unique_in_order(x4, y4)
    return r + y4, c + x4


__all__ = ["MAX_RADIUS", "ellipse_quadrant", "ellipse_quadrant_direct", "ellipse_perimeter"]
