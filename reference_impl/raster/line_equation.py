"""LINE-01: segments from the cartesian equation ``y = a x + b`` (the course's two versions).

The course's first tool for drawing a segment ("Tracé de segments par l'équation cartésienne"):
compute ``a`` and ``b`` from the end points, then light ``(x, (int)(a x + b))`` for every x
(:func:`line_equation_x`), or step y instead when the slope is above 1 (:func:`line_equation`).
The functions take the course's ``(x1, y1, x2, y2)`` and return ``xx, yy``, the pixels
``AfficherPixel(x, y)`` would light, both end points included (the course's example
"Tracé : (1,1) à (5,6)" lists (5,6)).

The ordinate is evaluated exactly, as a fraction over ``dx``, so that no float error moves a
pixel; ``rounding`` chooses the course's ``(int)`` cast or rounding to nearest. Limits as in
``reference_impl.raster.lines``: coordinates within ``±MAX_INTEGER_COORDINATE`` (2**53) and at
most ``MAX_LINE_PIXELS`` (10**7) pixels, else an :class:`InvalidInputError`.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError
from reference_impl.raster._checks import COURSE_END_POINTS, index_arrays, segment_end_points

ROUNDINGS = ("truncate", "nearest")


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


def _step_x(x1, y1, x2, y2, rounding):
    """One pixel per column: y = a x + b, with a = dy/dx and b = y1 - a x1."""
    dx, dy = x2 - x1, y2 - y1
    if dx == 0:                         # a single point (callers reject a vertical segment)
        return index_arrays([x1], [y1])
    if dx < 0:                          # same a = dy/dx, positive denominator
        dx, dy = -dx, -dy
    step = 1 if x2 >= x1 else -1
    offset = np.arange(0, x2 - x1 + step, step, dtype=np.int64)
    # a x + b = y1 + dy (x - x1) / dx, evaluated exactly so that no float error moves a pixel
    # (the course evaluates it in floats: "lenteur due à l'utilisation de réels")
    yy = _rounded_ordinate(y1, dy * offset, dx, rounding)
    return index_arrays(x1 + offset, yy)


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
    x1, y1, x2, y2 = segment_end_points((x1, y1, x2, y2), COURSE_END_POINTS)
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
    x1, y1, x2, y2 = segment_end_points((x1, y1, x2, y2), COURSE_END_POINTS)
    if abs(y2 - y1) <= abs(x2 - x1):
        return _step_x(x1, y1, x2, y2, rounding)
    # x = (y - b) / a is the same equation with the roles of x and y exchanged
    yy, xx = _step_x(y1, x1, y2, x2, rounding)
    return xx, yy
