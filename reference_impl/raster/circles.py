"""CIRC-01: the midpoint (Bresenham) circle, second octant plus eight-way symmetry.

Course, "Algorithmes de Bresenham pour le tracé de cercles": centre at the origin, integer
radius, only the second octant is computed, from ``(0, r)`` while ``y > x``, with the decision
variable evaluated at the midpoint ``M = (x + 1, y - 1/2)`` of the two candidates E and SE::

    e_i = f(x_i + 1, y_i - 1/2) = (x_i + 1)**2 + (y_i - 1/2)**2 - r**2,    e_0 = 5/4 - r
    e_i < 0 (M inside):  E,  e_{i+1} = e_i + 2 x_i + 3
    otherwise:           SE, e_{i+1} = e_i + 2 x_i - 2 y_i + 5

and then ``h = e - 1/4``, ``h_0 = 1 - r``, which is an integer, so ``h < -1/4`` becomes ``h < 0``.
(The course's slide writes ``f = x**2 + y**2 - r**2`` and then ``(x+1)**2 - (y-1/2)**2``: a
typo, its increments are those of ``+``.)

One deliberate reading of the slide: its loop plots ``AfficherPixel(x, y)`` *before*
``x = x + 1``, which would plot the new y at the old x (for r = 1: (0, 1) then (0, 0)). We plot
after incrementing x, i.e. the pixel E ``(x_i + 1, y_i)`` or SE ``(x_i + 1, y_i - 1)`` that the
course's own derivation chooses (Foley et al., "MidpointCircle", the same loop).

The octant's ``(x, y)`` become pixels ``(r + y, c + x)`` and their eight mirror images; the set
is symmetric, so which of x, y is the row does not matter.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array
from reference_impl.limits import MAX_INTEGER_COORDINATE
from reference_impl.raster._checks import integer_coordinate

MAX_RADIUS = 10 ** 6            # about 5.7 million pixels, a few seconds of the Python loop


def integer_radius(value, name: str = "radius") -> int:
    """``value`` as an exact Python int radius in ``0..MAX_RADIUS``, or InvalidInputError.

    The input check of every radius of the circle and ellipse modules (a half-axis is a radius):
    an integer as :func:`~reference_impl.raster._checks.integer_coordinate` takes it, not negative,
    and small enough for the Python loop.

    >>> integer_radius(5.0)
    5
    """
    radius = integer_coordinate(value, name)
    if radius < 0:
        raise InvalidInputError(f"{name}: expected a radius >= 0, got {radius}")
    if radius > MAX_RADIUS:
        raise InvalidInputError(f"{name}: radius {radius} is above the limit of {MAX_RADIUS} "
                                f"(about {int(5.66 * MAX_RADIUS)} pixels)")
    return radius


# Course form (CIRC-01, step 1 of 2: float decision), kept beside its neighbour on purpose.
def circle_octant_float(radius):
    """CIRC-01, the course's first form: float decision ``e0 = 5/4 - r``.

    Parameters
    ----------
    radius : int
        Radius, ``>= 0``.

    Returns
    -------
    x, y : ndarray of intp
        The second octant, from ``(0, r)`` towards the diagonal (``x`` rising).

    Notes
    -----
    Every value of ``e`` is a multiple of 1/4 below 2**53, so the floats are exact and this
    form agrees with :func:`circle_octant` everywhere (tested).

    Examples
    --------
    >>> x, y = circle_octant_float(5)
    >>> list(zip(x.tolist(), y.tolist()))
    [(0, 5), (1, 5), (2, 5), (3, 4), (4, 3)]
    """
    radius = integer_radius(radius)
    x, y = 0, radius
    e = 5.0 / 4.0 - radius          # midpoint (1, r - 1/2) of the first choice
    xs, ys = [x], [y]
    while y > x:
        if e < 0:                   # M inside the circle: E
            e = e + 2 * x + 3
        else:                       # M on or outside: SE
            e = e + 2 * x - 2 * y + 5
            y = y - 1
        x = x + 1
        xs.append(x)
        ys.append(y)
    return np.asarray(xs, np.intp), np.asarray(ys, np.intp)


# Course form (CIRC-01, step 2 of 2: integer decision), kept beside its neighbour on purpose.
def circle_octant(radius):
    """CIRC-01, the integer form: ``h0 = 1 - r``, E ``h += 2x + 3``, SE ``h += 2(x - y) + 5``.

    Parameters
    ----------
    radius : int
        Radius, ``>= 0``.

    Returns
    -------
    x, y : ndarray of intp
        The second octant, from ``(0, r)`` while ``y > x``; the last point may lie just past the
        diagonal (its mirror image is then part of the circle anyway).

    Notes
    -----
    ``h = e - 1/4`` is an integer, so the course's ``h < -1/4`` is ``h < 0``. ``h == 0`` means
    ``e == 1/4 > 0``, the midpoint outside the circle: SE. (``e`` is never 0, so the course's
    ``e < 0`` / ``e > 0`` split has no tie.)

    Examples
    --------
    >>> x, y = circle_octant(5)
    >>> list(zip(x.tolist(), y.tolist()))
    [(0, 5), (1, 5), (2, 5), (3, 4), (4, 3)]
    >>> circle_octant(0)
    (array([0]), array([0]))
    """
    radius = integer_radius(radius)
    x, y = 0, radius
    h = 1 - radius
    xs, ys = [x], [y]
    while y > x:
        if h < 0:
            h = h + 2 * x + 3
        else:
            h = h + 2 * (x - y) + 5
            y = y - 1
        x = x + 1
        xs.append(x)
        ys.append(y)
    return np.asarray(xs, np.intp), np.asarray(ys, np.intp)


def eight_way_symmetry(x, y):
    """The eight images ``(±x, ±y)`` and ``(±y, ±x)`` of octant points, without duplicates.

    Parameters
    ----------
    x, y : (N,) array_like of int
        Points of one octant, the centre at the origin.

    Returns
    -------
    x8, y8 : ndarray of intp
        The course's ``AfficherPixelCercle`` order (``(x, y), (x, -y), (-x, y), (-x, -y),
        (y, x), (y, -x), (-y, x), (-y, -x)`` for each point in turn), each point kept once.

    Examples
    --------
    >>> x8, y8 = eight_way_symmetry([0], [1])
    >>> list(zip(x8.tolist(), y8.tolist()))
    [(0, 1), (0, -1), (1, 0), (-1, 0)]
    """
    x, y = _octant_points(x, y)
    x8 = np.stack([x, x, -x, -x, y, y, -y, -y], axis=1).ravel()
    y8 = np.stack([y, -y, y, -y, x, -x, x, -x], axis=1).ravel()
    return unique_in_order(x8, y8)


def _octant_points(x, y) -> tuple[np.ndarray, np.ndarray]:
    x = finite_array(x, "x", shape=(None,))
    y = finite_array(y, "y", shape=(None,))
    if len(x) != len(y):
        raise InvalidInputError(f"x, y: expected the same length, got {len(x)} and {len(y)}")
    for name, values in (("x", x), ("y", y)):
        if np.any(values != np.round(values)) or np.any(np.abs(values) > MAX_INTEGER_COORDINATE):
            raise InvalidInputError(f"{name}: expected integers within ±2**53")
    return x.astype(np.intp), y.astype(np.intp)


def unique_in_order(a, b):
    """The distinct pairs ``(a[i], b[i])``, each kept at its first occurrence, in order.

    The mirror images of an octant (a quadrant) repeat the pixels on the axes and diagonals; this
    drops the repeats without reordering the curve.

    >>> [v.tolist() for v in unique_in_order(np.array([0, 1, 0, 2]), np.array([5, 4, 5, 3]))]
    [[0, 1, 2], [5, 4, 3]]
    """
    _, first = np.unique(np.stack([a, b]), axis=1, return_index=True)
    keep = np.sort(first)
    return a[keep], b[keep]


def circle_perimeter(r, c, radius):
    """Pixels of a circle by the midpoint algorithm.

    Parameters
    ----------
    r, c : int
        Centre (row, column).
    radius : int
        Radius, ``>= 0``; 0 gives the centre pixel.

    Returns
    -------
    rr, cc : ndarray of intp
        The perimeter pixels, each once, in the order of :func:`eight_way_symmetry`.

    Raises
    ------
    InvalidInputError
        Non-integral or non-finite values, a negative radius, a radius above ``MAX_RADIUS``.

    Notes
    -----
    :func:`circle_octant` (the course's integer form) mirrored eight ways. The pixels are those
    of ``skimage.draw.circle_perimeter(r, c, radius, method="bresenham")``, whose decision
    ``d = 3 - 2r`` is ``2h + 1`` (same sign as ``h`` for integer ``h``), checked by the
    conformance case for every radius 0..200.

    Examples
    --------
    >>> img = np.zeros((7, 7), np.uint8)
    >>> img[circle_perimeter(3, 3, 3)] = 1
    >>> img
    array([[0, 0, 1, 1, 1, 0, 0],
           [0, 1, 0, 0, 0, 1, 0],
           [1, 0, 0, 0, 0, 0, 1],
           [1, 0, 0, 0, 0, 0, 1],
           [1, 0, 0, 0, 0, 0, 1],
           [0, 1, 0, 0, 0, 1, 0],
           [0, 0, 1, 1, 1, 0, 0]], dtype=uint8)
    """
    r, c = integer_coordinate(r, "r"), integer_coordinate(c, "c")
    x8, y8 = eight_way_symmetry(*circle_octant(radius))
    return r + y8, c + x8
