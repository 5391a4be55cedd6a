"""Input checks shared by the rasterisers of ``reference_impl.raster`` (one place, one wording).

Private to ``reference_impl.raster``: each public function of ``line_equation``, ``lines``,
``line_requirements``, ``circles``, ``ellipses`` and ``antialiased_lines`` (integer pixel
coordinates), and of ``polygon_shape``, ``point_in_polygon`` and ``scanline_fill`` (continuous
vertices and points) checks its input once with these, then trusts it. (The antialiasing package
keeps its own, ``antialias._checks``.)
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array, integer_scalar
from reference_impl.limits import MAX_EXACT_COORDINATE, MAX_INTEGER_COORDINATE

#: A segment may not have more pixels than this: about 10 s of the course's Python loop and
#: 80 MB a coordinate array; beyond it a clear error instead of a long loop or a MemoryError.
MAX_LINE_PIXELS = 10 ** 7

#: The argument names of a segment's end points: the course's ``(x, y)`` pairs, scikit-image's
#: ``(row, column)`` pairs.
COURSE_END_POINTS = ("x1", "y1", "x2", "y2")
END_POINTS = ("r0", "c0", "r1", "c1")


def integer_coordinate(value, name: str) -> int:
    """``value`` as an exact Python int within ``±MAX_INTEGER_COORDINATE``, or InvalidInputError.

    Parameters
    ----------
    value : int or float
        A pixel coordinate; a float must be finite and integral.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    int
        The coordinate, exact.

    Notes
    -----
    Integers are kept as they are (``integer_scalar`` goes through a float, which would round
    values beyond 2**53); ``MAX_INTEGER_COORDINATE`` (2**53, ``reference_impl.limits``) is where
    floats still hold every integer exactly.

    Examples
    --------
    >>> integer_coordinate(3.0, "r0"), integer_coordinate(2 ** 53, "c0")
    (3, 9007199254740992)
    """
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        number = int(value)
    else:
        number = integer_scalar(value, name)
    if abs(number) > MAX_INTEGER_COORDINATE:
        raise InvalidInputError(f"{name}: expected a coordinate within ±2**53, got {number}")
    return number


def integer_coordinates(values, names) -> tuple[int, ...]:
    """Each of ``values`` checked by :func:`integer_coordinate` under the matching name.

    Parameters
    ----------
    values : sequence of int or float
        Coordinates, e.g. a segment's end points ``(r0, c0, r1, c1)``.
    names : sequence of str
        Their argument names, in the same order.

    Returns
    -------
    tuple of int

    Examples
    --------
    >>> integer_coordinates((0, 1.0, 2, 3), ("r0", "c0", "r1", "c1"))
    (0, 1, 2, 3)
    """
    return tuple(integer_coordinate(v, n) for v, n in zip(values, names))


def check_pixel_count(count: int, limit: int, what: str) -> None:
    """Refuse a drawing of more than ``limit`` pixels, naming it (``what``) in the message.

    Parameters
    ----------
    count : int
        Pixels the drawing would have.
    limit : int
        The most allowed (``MAX_LINE_PIXELS`` for one segment).
    what : str
        What would be drawn, e.g. ``"the segment"``.

    Examples
    --------
    >>> check_pixel_count(10, 10, "the segment")
    >>> check_pixel_count(11, 10, "the segment")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    reference_impl.errors.InvalidInputError: the segment would have 11 pixels, more than the ...
    """
    if count > limit:
        raise InvalidInputError(f"{what} would have {count} pixels, more than the limit of "
                                f"{limit}; split it or clip it to the image first")


def segment_end_points(values, names) -> tuple[int, ...]:
    """A segment's four end-point coordinates, checked, and its pixel count under the limit.

    Parameters
    ----------
    values : (4,) sequence of int or float
        ``(x1, y1, x2, y2)`` (the course's forms) or ``(r0, c0, r1, c1)`` (:func:`line_simple`).
    names : (4,) sequence of str
        Their argument names.

    Returns
    -------
    tuple of four int

    Raises
    ------
    InvalidInputError
        As :func:`integer_coordinate`, or more than ``MAX_LINE_PIXELS`` pixels
        (``max(|dx|, |dy|) + 1``, the length of an 8-connected segment).

    Examples
    --------
    >>> segment_end_points((1, 1, 5, 6.0), ("x1", "y1", "x2", "y2"))
    (1, 1, 5, 6)
    """
    a0, b0, a1, b1 = integer_coordinates(values, names)
    check_pixel_count(max(abs(a1 - a0), abs(b1 - b0)) + 1, MAX_LINE_PIXELS, "the segment")
    return a0, b0, a1, b1


def index_arrays(*sequences) -> tuple[np.ndarray, ...]:
    """Each sequence of pixel indices as an ``intp`` array (what indexes an image).

    Examples
    --------
    >>> index_arrays([0, 1], [2, 3])
    (array([0, 1]), array([2, 3]))
    """
    return tuple(np.asarray(s, dtype=np.intp) for s in sequences)


def check_exact_magnitude(array: np.ndarray, name: str) -> np.ndarray:
    """Refuse continuous coordinates beyond ``MAX_EXACT_COORDINATE`` (2**52) in magnitude.

    Below it differences of coordinates are exact for integers and products of two differences
    cannot overflow, which the exact limit-case decisions of the fill algorithms rely on
    (``reference_impl.limits`` derives the bound).

    Parameters
    ----------
    array : ndarray of float
        Coordinates, already finite.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    ndarray
        ``array`` itself.

    Examples
    --------
    >>> check_exact_magnitude(np.array([2.0 ** 52, -1.0]), "rows").tolist()
    [4503599627370496.0, -1.0]
    """
    if array.size and np.max(np.abs(array)) > MAX_EXACT_COORDINATE:
        raise InvalidInputError(f"{name}: coordinates must not exceed 2**52 in magnitude, got "
                                f"{np.max(np.abs(array)):g}")
    return array


def as_vertices(vertices, name: str = "vertices") -> np.ndarray:
    """``vertices`` as a finite float ``(N, 2)`` array; an empty sequence gives ``(0, 2)``.

    Parameters
    ----------
    vertices : (N, 2) array_like
        Polygon vertices ``(x, y)``, within ``MAX_EXACT_COORDINATE``.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    (N, 2) ndarray of float
        The vertices in order, ``(0, 2)`` for none.

    Examples
    --------
    >>> as_vertices([[0, 0], [2, 1]]).tolist(), as_vertices([]).shape
    ([[0.0, 0.0], [2.0, 1.0]], (0, 2))
    """
    array = finite_array(vertices, name)
    if array.size == 0:
        return np.zeros((0, 2))
    return check_exact_magnitude(finite_array(array, name, shape=(None, 2)), name)


def as_points(points, name: str = "points") -> np.ndarray:
    """``points`` as a finite float ``(N, 2)`` array (a single ``(x, y)`` becomes ``(1, 2)``).

    Parameters
    ----------
    points : (N, 2) or (2,) array_like
        Points ``(x, y)``, within ``MAX_EXACT_COORDINATE``.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    (N, 2) ndarray of float
        One row a point.

    Examples
    --------
    >>> as_points((1, 2)).tolist()
    [[1.0, 2.0]]
    """
    array = finite_array(points, name)
    if array.size == 0:
        return np.zeros((0, 2))
    array = finite_array(array, name, shape=(2,) if array.ndim == 1 else (None, 2))
    return check_exact_magnitude(array, name).reshape(-1, 2)
