"""CLIP-01: clipping points against a rectangular window, and the window checks the other
clipping algorithms share.

Conventions (all of ``reference_impl.clip``): continuous (x, y) coordinates, no pixel grid; a
window is ``(xmin, ymin, xmax, ymax)``; the window is *closed*: a point on its edge is inside.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array
from reference_impl.limits import MAX_CLIP_COORDINATE


def check_magnitude(array: np.ndarray, name: str) -> np.ndarray:
    """Refuse coordinates whose differences could overflow float64.

    Coordinates up to ``MAX_CLIP_COORDINATE`` (1e300, ``reference_impl.limits``) keep every
    difference (``x1 - x0``, ``xmax - x``) finite in float64 (max about 1.8e308); beyond that a
    difference could overflow to inf, so larger values are refused.

    >>> check_magnitude(np.array([1e300, -2.0]), "p0").tolist()
    [1e+300, -2.0]
    """
    if array.size and np.max(np.abs(array)) > MAX_CLIP_COORDINATE:
        raise InvalidInputError(f"{name}: coordinates must not exceed {MAX_CLIP_COORDINATE:g} in "
                                f"magnitude (differences would overflow), got "
                                f"{np.max(np.abs(array)):g}")
    return array


def as_window(window, name: str = "window") -> np.ndarray:
    """``window`` as a float array ``[xmin, ymin, xmax, ymax]``, checked finite and not inverted.

    A zero-width or zero-height window (``xmin == xmax``) is allowed: it is a closed segment.
    """
    box = check_magnitude(finite_array(window, name, shape=(4,)), name)
    xmin, ymin, xmax, ymax = box
    if xmin > xmax or ymin > ymax:
        raise InvalidInputError(f"{name}: expected (xmin, ymin, xmax, ymax) with xmin <= xmax and "
                                f"ymin <= ymax, got {tuple(float(v) for v in box)}")
    return box


def as_points(points, name: str) -> np.ndarray:
    """``points`` as a finite float array of shape (N, 2) (a single (x, y) becomes (1, 2))."""
    array = finite_array(points, name)
    array = finite_array(array, name, shape=(2,) if array.ndim == 1 else (None, 2))
    return check_magnitude(array, name).reshape(-1, 2)


def segment_end_points(p0, p1, dimension: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """The two end points of one segment, checked: finite, of ``dimension`` coordinates each.

    Parameters
    ----------
    p0, p1 : (dimension,) array_like
        End points, within ``MAX_CLIP_COORDINATE``.
    dimension : int
        2 for a window, 3 for a box (CLIP-03).

    Returns
    -------
    a, b : (dimension,) ndarray of float

    Examples
    --------
    >>> [p.tolist() for p in segment_end_points((0, 1), (2, 3))]
    [[0.0, 1.0], [2.0, 3.0]]
    """
    a = check_magnitude(finite_array(p0, "p0", shape=(dimension,)), "p0")
    b = check_magnitude(finite_array(p1, "p1", shape=(dimension,)), "p1")
    return a, b


def segment_batch(p0, p1) -> tuple[np.ndarray, np.ndarray]:
    """The end points of N plane segments, checked: two ``(N, 2)`` arrays of the same length.

    The input of the vectorised clippers (``cohen_sutherland``, ``liang_barsky``).

    Parameters
    ----------
    p0, p1 : (N, 2) array_like
        Start and end points, one segment a row, within ``MAX_CLIP_COORDINATE``.

    Returns
    -------
    a, b : (N, 2) ndarray of float

    Examples
    --------
    >>> a, b = segment_batch([[0, 1]], [[2, 3]])
    >>> a.shape, b.tolist()
    ((1, 2), [[2.0, 3.0]])
    """
    a = check_magnitude(finite_array(p0, "p0", shape=(None, 2)), "p0")
    b = check_magnitude(finite_array(p1, "p1", shape=(None, 2)), "p1")
    if len(a) != len(b):
        raise InvalidInputError(f"p0, p1: expected the same number of end points, got {len(a)} "
                                f"and {len(b)}")
    return a, b


def point_in_window(points, window) -> np.ndarray:
    """Which points lie in the closed window ``xmin <= x <= xmax`` and ``ymin <= y <= ymax``.

    Parameters
    ----------
    points : (N, 2) array_like or (2,) array_like
        Points (x, y) in continuous coordinates.
    window : (4,) array_like
        ``(xmin, ymin, xmax, ymax)`` with ``xmin <= xmax`` and ``ymin <= ymax``.

    Returns
    -------
    inside : (N,) ndarray of bool
        True where the point is inside or on the boundary of the window (one entry for a
        single point).

    Raises
    ------
    InvalidInputError
        NaN or infinite coordinates, a wrong shape, an inverted window, or coordinates above
        ``MAX_CLIP_COORDINATE`` in magnitude.

    Notes
    -----
    The course's point/window test ("Clipping de points : Point / Fenêtre"): the point is kept
    when ``xmin <= x <= xmax`` and ``ymin <= y <= ymax``. The inequalities are not strict, so
    the window is closed, as every algorithm of ``reference_impl.clip`` assumes.

    Examples
    --------
    >>> point_in_window([[1, 1], [0, 2], [3, 1], [1, -0.5]], (0, 0, 2, 2))
    array([ True,  True, False, False])
    """
    pts = as_points(points, "points")
    xmin, ymin, xmax, ymax = as_window(window)
    x, y = pts[:, 0], pts[:, 1]
    return (xmin <= x) & (x <= xmax) & (ymin <= y) & (y <= ymax)
