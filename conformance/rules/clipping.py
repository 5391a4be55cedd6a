"""The clipping cases' rules (CLIP-01..05): single-point touches and sub-tolerance pieces.

shapely clips in exact double-precision geometry with a closed window, the model of the
reference, so kept end points agree to :data:`ENDPOINT_TOLERANCE`. The one convention
difference: where the clipped part of a segment is a single point, shapely returns a Point (the
adapter: None) or, for a zero-length input segment, an empty geometry, while the reference keeps
a point segment ``q0 == q1``. :func:`segment_divergence_rule` (and its 3D form) names those
cases; :func:`exact_clip` (and :func:`exact_clip_3d`) predicts them in exact rational
arithmetic, independently of both sides, so that a rule excuses only what the closed window
predicts.
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from reference_impl.geometry.polygon import distance_to_segments

ENDPOINT_TOLERANCE = 1e-9   # GEOS and the reference both round once or twice per coordinate
                            # (measured max 4.4e-16); 1e-9 leaves room only for real errors


def distance_to_window_boundary(points, window) -> np.ndarray:
    """Distance of points inside (or on) the window to its nearest edge.

    Parameters
    ----------
    points : (N, 2) array_like
    window : (xmin, ymin, xmax, ymax)

    Returns
    -------
    (N,) float array; negative for a point outside (by how far it is beyond the nearest side).

    Examples
    --------
    >>> distance_to_window_boundary([(1.0, 0.5), (0.0, 1.0)], (0, 0, 2, 2)).tolist()
    [0.5, 0.0]
    """
    xmin, ymin, xmax, ymax = window
    x, y = np.asarray(points, float).reshape(-1, 2).T
    return np.min([x - xmin, xmax - x, y - ymin, ymax - y], axis=0)


def _disputed_piece(p0, p1, reference, oracle_piece, tolerance: float):
    """The piece only one side kept, when it lies on the segment p0-p1 within ``tolerance``
    (both ends); None when the sides agree on keeping something or not, or the piece is off the
    segment (a wrong result, which no rule excuses)."""
    if (reference is None) == (oracle_piece is None):
        return None
    piece = reference if reference is not None else oracle_piece
    ends = np.asarray(piece, float).reshape(2, -1)
    return None if np.any(distance_to_segments(ends, [p0], [p1]) > tolerance) else piece


def segment_divergence_rule(p0, p1, reference, oracle_piece, point_covered: bool, window,
                            tolerance: float = ENDPOINT_TOLERANCE) -> str | None:
    """The documented rule explaining a reference/shapely accept-reject disagreement, or None.

    Parameters
    ----------
    p0, p1 : (2,) array_like
        The input segment.
    reference : (q0, q1) or None
        What the reference keeps.
    oracle_piece : (q0, q1) or None
        What the shapely adapter keeps (None for nothing or a single point).
    point_covered : bool
        Whether shapely says the window covers ``reference[0]``.
    window : (xmin, ymin, xmax, ymax)
    tolerance : float
        Whatever the rule, the piece kept must lie on the input segment within it: a point or
        tiny piece anywhere else is a wrong result, not a convention.

    Returns
    -------
    str or None
        ``"zero_length_in_window"``: a zero-length segment lying in the window; the reference
        returns it as ``q0 == q1``, shapely's intersection of a zero-length LineString is empty.
        ``"single_point_touch"``: the segment only touches the closed window at one point; the
        reference returns that point as ``q0 == q1``, shapely a Point (the adapter: None).
        ``"sub_tolerance_piece"``: the segment grazes the window (typically through a corner):
        one side found nothing, or a single point, the other a piece shorter than ``tolerance``
        lying within ``tolerance`` of the window's boundary. Rounding decides such touches.
        None when the two sides agree, or disagree in a way no rule explains.

    Examples
    --------
    >>> corner = np.array([2.0, 2.0])
    >>> segment_divergence_rule(np.array([1.0, 3.0]), np.array([3.0, 1.0]), (corner, corner),
    ...                         None, True, (0, 0, 2, 2))
    'single_point_touch'
    >>> segment_divergence_rule(np.array([1.0, 3.0]), np.array([3.0, 1.0]), (corner, corner),
    ...                         (corner, corner), True, (0, 0, 2, 2)) is None     # both agree
    True
    """
    piece = _disputed_piece(p0, p1, reference, oracle_piece, tolerance)
    if piece is None:
        return None
    length = float(np.hypot(*(np.asarray(piece[1]) - np.asarray(piece[0]))))
    if reference is not None and length == 0 and point_covered:
        return "zero_length_in_window" if np.array_equal(p0, p1) else "single_point_touch"
    if length <= tolerance and np.all(distance_to_window_boundary(piece, window) <= tolerance):
        return "sub_tolerance_piece"
    return None


def distance_to_box_surface(points, box) -> np.ndarray:
    """Distance of points to the surface of the box ``(xmin, ymin, zmin, xmax, ymax, zmax)``,
    from inside or outside.

    Examples
    --------
    >>> distance_to_box_surface([(0.5, 0.5, 0.25), (0.5, 0.5, 3.0)], (0, 0, 0, 1, 1, 1)).tolist()
    [0.25, 2.0]
    """
    pts = np.asarray(points, float).reshape(-1, 3)
    lo, hi = np.array(box[:3]), np.array(box[3:])
    outside = np.linalg.norm(np.maximum(np.maximum(lo - pts, pts - hi), 0), axis=1)
    depth = np.min(np.minimum(pts - lo, hi - pts), axis=1)
    return np.where(outside > 0, outside, np.maximum(depth, 0))


def segment_divergence_rule_3d(p0, p1, reference, oracle_piece, box,
                               tolerance: float = ENDPOINT_TOLERANCE) -> str | None:
    """The 3D counterpart of :func:`segment_divergence_rule`, for a box.

    Parameters
    ----------
    p0, p1 : (3,) array_like
        The input segment.
    reference, oracle_piece : (q0, q1) or None
        What each side keeps.
    box : (xmin, ymin, zmin, xmax, ymax, zmax)
    tolerance : float
        The kept piece must lie on the segment within it.

    Returns
    -------
    str or None
        ``"single_point"``: the reference keeps a point segment where shapely finds no piece (a
        zero-length segment in the box, or a touch); ``"sub_tolerance_piece"``: one side keeps
        a piece shorter than the tolerance within the tolerance of the box's surface; None
        otherwise.

    Examples
    --------
    >>> corner = np.ones(3)
    >>> segment_divergence_rule_3d(np.array([2.0, 2, 2]), np.zeros(3) + 1, (corner, corner),
    ...                            None, (0, 0, 0, 1, 1, 1))
    'single_point'
    >>> segment_divergence_rule_3d(np.array([2.0, 2, 2]), np.zeros(3) + 1, (corner + 1, corner),
    ...                            None, (0, 0, 0, 1, 1, 1)) is None     # a whole piece lost
    True
    """
    piece = _disputed_piece(p0, p1, reference, oracle_piece, tolerance)
    if piece is None:
        return None
    length = float(np.linalg.norm(np.asarray(piece[1]) - np.asarray(piece[0])))
    lo, hi = np.array(box[:3]), np.array(box[3:])
    in_box = bool(np.all((lo <= piece[0]) & (piece[0] <= hi)))
    if reference is not None and length == 0 and in_box:
        return "single_point"
    if length <= tolerance and np.all(distance_to_box_surface(piece, box) <= tolerance):
        return "sub_tolerance_piece"
    return None


def _exact_interval(half_planes) -> tuple[Fraction, Fraction] | None:
    """Liang-Barsky's parameter interval ``[t_enter, t_exit]`` of a segment in the half-planes
    ``p t <= q`` (``(p, q)`` Fractions, one pair a boundary), or None when it is empty."""
    t_enter, t_exit = Fraction(0), Fraction(1)
    for p, q in half_planes:
        if p == 0:
            if q < 0:
                return None
        elif p < 0:
            t_enter = max(t_enter, q / p)
        else:
            t_exit = min(t_exit, q / p)
    return None if t_enter > t_exit else (t_enter, t_exit)


def exact_clip(p0, p1, window) -> tuple[str, float]:
    """What the closed window keeps of the segment p0-p1, decided in exact rational arithmetic.

    Parameters
    ----------
    p0, p1 : (2,) array_like
    window : (xmin, ymin, xmax, ymax)

    Returns
    -------
    kind : str
        ``"miss"``, ``"point"`` (a single point: a zero-length segment in the window, or a
        segment touching it at one point) or ``"piece"`` (positive length).
    length : float
        The length of what is kept (0 unless a piece), rounded once at the end.

    Notes
    -----
    Every float is a rational, so the parametric interval ``[t_enter, t_exit]`` of the segment
    in the four half-planes is computed without rounding (``fractions.Fraction``): the
    harness's own prediction of where the single-point rules must apply, independent of the
    reference and of GEOS.

    Examples
    --------
    >>> exact_clip((-2.5, 0.75), (0.5, 0.75), (-1.5, 0.25, 3.0, 2.75))
    ('piece', 2.0)
    >>> exact_clip((-2.5, 0.25), (-1.5, -0.75), (-1.5, 0.25, 3.0, 2.75))
    ('miss', 0.0)
    >>> exact_clip((-2.5, 1.25), (-1.5, 0.25), (-1.5, 0.25, 3.0, 2.75))
    ('point', 0.0)
    """
    (x0, y0), (x1, y1) = ((Fraction(float(v)) for v in p) for p in (p0, p1))
    xmin, ymin, xmax, ymax = (Fraction(float(v)) for v in window)
    interval = _exact_interval(((y0 - y1, y0 - ymin), (x0 - x1, x0 - xmin), (y1 - y0, ymax - y0),
                                (x1 - x0, xmax - x0)))
    if interval is None:
        return "miss", 0.0
    t_enter, t_exit = interval
    if t_enter == t_exit or (x0 == x1 and y0 == y1):
        return "point", 0.0
    return "piece", float(t_exit - t_enter) * float(np.hypot(float(x1 - x0), float(y1 - y0)))


def exact_clip_3d(p0, p1, box) -> tuple[str, float]:
    """:func:`exact_clip` for a 3D segment and a box ``(xmin, ymin, zmin, xmax, ymax, zmax)``.

    Examples
    --------
    >>> exact_clip_3d((0, 1, 0), (0, 1, 4), (-1, 0, -1, 1, 2, 1))
    ('piece', 1.0)
    >>> exact_clip_3d((2, 1, 0), (1, 1, 2), (-1, 0, -1, 1, 2, 1))
    ('miss', 0.0)
    >>> exact_clip_3d((2, 1, 0), (1, 1, 1), (-1, 0, -1, 1, 2, 1))
    ('point', 0.0)
    """
    a, b = [Fraction(float(v)) for v in p0], [Fraction(float(v)) for v in p1]
    lo, hi = [Fraction(float(v)) for v in box[:3]], [Fraction(float(v)) for v in box[3:]]
    interval = _exact_interval(pair for axis in range(3)
                               for pair in ((a[axis] - b[axis], a[axis] - lo[axis]),
                                            (b[axis] - a[axis], hi[axis] - a[axis])))
    if interval is None:
        return "miss", 0.0
    t_enter, t_exit = interval
    if t_enter == t_exit or a == b:
        return "point", 0.0
    length = float(np.linalg.norm(np.subtract(np.asarray(p1, float), np.asarray(p0, float))))
    return "piece", float(t_exit - t_enter) * length


def kept_outside(results, window) -> int:
    """End points of the kept pieces outside the closed window (exact float comparisons).

    Parameters
    ----------
    results : sequence of (q0, q1) or None
    window : (xmin, ymin, xmax, ymax)

    Returns
    -------
    int: the closed window's promise is 0 (a cut end point is put on its boundary, not an ulp
    beyond).

    Examples
    --------
    >>> kept_outside([(np.array([0.0, 0.0]), np.array([1.0, 2.0 + 1e-15])), None], (0, 0, 2, 2))
    1
    """
    xmin, ymin, xmax, ymax = window
    ends = np.array([q for r in results if r is not None for q in r]).reshape(-1, 2)
    return int(np.sum((ends[:, 0] < xmin) | (ends[:, 0] > xmax) | (ends[:, 1] < ymin)
                      | (ends[:, 1] > ymax)))


def relative_area_error(reference: float, oracle: float) -> float:
    """``|a - b| / max(a, b)``, 0 when both are 0 (nothing of the polygon in the window).

    Examples
    --------
    >>> relative_area_error(2.0, 1.5), relative_area_error(0.0, 0.0)
    (0.25, 0.0)
    """
    scale = max(abs(reference), abs(oracle))
    return 0.0 if scale == 0 else abs(reference - oracle) / scale
