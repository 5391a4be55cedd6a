"""CLIP-04: Liang-Barsky parametric segment clipping against a rectangular window.

The segment is ``P(t) = p0 + t (p1 - p0)``, ``0 <= t <= 1``. For each boundary, in the
course's order bottom, left, top, right, the inside half-plane reads ``t * p <= q``:

=========  ===========  ===============
boundary   p            q
=========  ===========  ===============
bottom     -(y1 - y0)   y0 - ymin
left       -(x1 - x0)   x0 - xmin
top        y1 - y0      ymax - y0
right      x1 - x0      xmax - x0
=========  ===========  ===============

``p < 0``: the line enters the half-plane at ``t = q / p``; ``p > 0``: it leaves there;
``p == 0``: it is parallel, entirely inside (``q >= 0``) or outside (``q < 0``).
The window is closed, so a segment touching it at one point is kept as a point segment.
"""
from __future__ import annotations

import numpy as np

from reference_impl.clip.point import as_window, segment_batch, segment_end_points

BOTTOM, LEFT, TOP, RIGHT = range(4)            # the course's order
_AXIS = np.array([1, 0, 1, 0])                 # which coordinate each boundary fixes
_EDGE_INDEX = np.array([1, 0, 3, 2])           # its value in (xmin, ymin, xmax, ymax)


def _inside(points: np.ndarray, box: np.ndarray) -> np.ndarray:
    return np.all((box[:2] <= points) & (points <= box[2:]), axis=-1)


def _cut_end(point: np.ndarray, side: int | None, box: np.ndarray) -> np.ndarray:
    """Put a cut end point exactly on the boundary that gave its parameter, and in the window.

    ``p0 + t d`` is rounded: without this the fixed coordinate can miss the boundary by an ulp,
    and with huge coordinates (1e300) by far more than the window's size.
    """
    if side is not None:
        point[_AXIS[side]] = box[_EDGE_INDEX[side]]
    return np.clip(point, box[:2], box[2:])


def liang_barsky_simple(p0, p1, window):
    """Clip the segment p0-p1 to a window with Liang and Barsky's parametric method.

    The simple, course-following form of :func:`liang_barsky`, one segment at a time.

    Parameters
    ----------
    p0, p1 : (2,) array_like
        The segment ``P(t) = p0 + t (p1 - p0)``, ``0 <= t <= 1``; ``p0 == p1`` is allowed.
    window : (4,) array_like
        The closed window ``(xmin, ymin, xmax, ymax)`` whose four boundaries bound ``t``.

    Returns
    -------
    clipped : tuple of two (2,) float ndarrays, or None
        ``(P(t_enter), P(t_exit))``, in the direction p0 -> p1, or None when the segment misses
        the window.

    Raises
    ------
    InvalidInputError
        Coordinates that are NaN, infinite or above ``MAX_CLIP_COORDINATE``, wrong shapes, an
        inverted window.

    Notes
    -----
    The course ("Algorithme de Liang et Barsky"): intersect the line with the boundaries in the
    order bottom, left, top, right, sort the parameters and compare with the expected order:
    keep the segment when the two entering parameters come before the two leaving ones
    ("si t1 < t2 < t3 < t4 alors segment à conserver, sinon segment rejeté"). That comparison
    is ``t_enter = max(0, entering t) <= t_exit = min(1, leaving t)``; ties are kept (closed
    window). An end point inside the window is returned unchanged; a cut one is put exactly
    on the boundary that cut it (among equal parameters, the last in the course's order).

    Examples
    --------
    Entering by the bottom (``t = 1/2``), leaving by the right (``t = 3/4``):

    >>> [q.tolist() for q in liang_barsky_simple((0.5, -1), (2.5, 1), (0, 0, 2, 2))]
    [[1.5, 0.0], [2.0, 0.5]]
    >>> liang_barsky_simple((-1, 1.5), (1.5, 4), (0, 0, 2, 2)) is None
    True
    """
    a, b = segment_end_points(p0, p1)
    box = as_window(window)
    xmin, ymin, xmax, ymax = box
    d = b - a
    tests = ((-d[1], a[1] - ymin), (-d[0], a[0] - xmin), (d[1], ymax - a[1]), (d[0], xmax - a[0]))
    t_enter, t_exit, enter_side, exit_side = 0.0, 1.0, None, None
    for side, (p, q) in enumerate(tests):
        if p == 0:
            if q < 0:
                return None          # parallel to this boundary and beyond it
            continue
        with np.errstate(over="ignore"):
            t = q / p                # a nearly parallel line: +-inf, which still orders right
        # ">=": a parameter equal to 0 or 1 still names the boundary that cuts, since it may be
        # 1 only by rounding (p1 an ulp outside)
        if p < 0 and t >= t_enter:
            t_enter, enter_side = t, side
        elif p > 0 and t <= t_exit:
            t_exit, exit_side = t, side
    if t_enter > t_exit:
        return None                  # it leaves a half-plane before entering another
    # An end point inside the window is kept exactly: its t is 0 or 1 only up to rounding.
    q0 = a.copy() if _inside(a, box) else _cut_end(a + t_enter * d, enter_side, box)
    q1 = b.copy() if _inside(b, box) else _cut_end(a + t_exit * d, exit_side, box)
    return q0, q1


def liang_barsky(p0, p1, window):
    """Liang-Barsky on N segments at once (vectorised form of :func:`liang_barsky_simple`).

    Takes arrays of the end points :func:`liang_barsky_simple` takes one at a time.

    Parameters
    ----------
    p0, p1 : (N, 2) array_like
        One segment ``p0[i] + t (p1[i] - p0[i])`` a row.
    window : (4,) array_like
        The closed window, as in :func:`liang_barsky_simple`.

    Returns
    -------
    accepted : (N,) ndarray of bool
        Whether ``t_enter <= t_exit`` (something of the segment is kept).
    q0, q1 : (N, 2) ndarray of float
        ``P(t_enter)`` and ``P(t_exit)`` of each accepted segment; NaN where not accepted.

    Notes
    -----
    The same decisions as the scalar form, ties included: among equal parameters the last
    boundary in the order bottom, left, top, right is the one that cuts.

    Examples
    --------
    >>> ok, q0, q1 = liang_barsky([[-1, 0.5], [3, 3]], [[3, 0.5], [4, 4]], (0, 0, 2, 2))
    >>> ok.tolist(), q0[0].tolist(), q1[0].tolist()
    ([True, False], [0.0, 0.5], [2.0, 0.5])
    """
    a, b = segment_batch(p0, p1)
    box = as_window(window)
    xmin, ymin, xmax, ymax = box
    d = b - a
    p = np.stack([-d[:, 1], -d[:, 0], d[:, 1], d[:, 0]], axis=1)
    q = np.stack([a[:, 1] - ymin, a[:, 0] - xmin, ymax - a[:, 1], xmax - a[:, 0]], axis=1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t = q / p
    t_in = np.where(p < 0, t, -np.inf)
    t_out = np.where(p > 0, t, np.inf)
    # the last of equal parameters, as in the scalar loop's ">=" and "<="
    enter_side = 3 - np.argmax(t_in[:, ::-1], axis=1)
    exit_side = 3 - np.argmin(t_out[:, ::-1], axis=1)
    rows = np.arange(len(a))
    t_enter = np.maximum(t_in[rows, enter_side], 0.0)
    t_exit = np.minimum(t_out[rows, exit_side], 1.0)
    accepted = ~np.any((p == 0) & (q < 0), axis=1) & (t_enter <= t_exit)
    q0, q1 = a.copy(), b.copy()
    # As in the scalar form: an end point outside is cut, and snapped onto the boundary whose
    # parameter is t_enter (t >= 0), resp. t_exit (t <= 1), if there is one.
    for ends, t_end, side, named in ((q0, t_enter, enter_side, t_in[rows, enter_side] >= 0),
                                     (q1, t_exit, exit_side, t_out[rows, exit_side] <= 1)):
        cut = accepted & ~_inside(ends, box)
        moved = a[cut] + t_end[cut, None] * d[cut]
        snap = named[cut]
        moved[np.flatnonzero(snap), _AXIS[side[cut][snap]]] = box[_EDGE_INDEX[side[cut][snap]]]
        ends[cut] = np.clip(moved, box[:2], box[2:])
    q0[~accepted] = np.nan
    q1[~accepted] = np.nan
    return accepted, q0, q1
