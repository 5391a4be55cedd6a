"""Input checks shared by the line, circle and ellipse rasterisers (one place, one wording).

Private to ``reference_impl.raster``: each public function of ``line_equation``, ``lines``,
``line_requirements``, ``circles``, ``ellipses`` and ``antialiased_lines`` checks its input once
with these, then trusts it. (The antialiasing package keeps its own, ``antialias._checks``.)
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, integer_scalar
from reference_impl.limits import MAX_INTEGER_COORDINATE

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
