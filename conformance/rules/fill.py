"""The filling cases' rules (FILL-01..05): every difference a point on the polygon's boundary.

The reference's point tests and scan-line fill differ from scikit-image's closed polygon and
shapely's strict interior only on the boundary (``conformance/cases/fill.py`` says what each
side does there). :func:`boundary_rule` decides whether a point is on it independently of both
sides: exactly (a vertex, or a point on the half-integer grid of an integer polygon lying on an
edge), or, where only rounding separates a point from an edge, within ``BOUNDARY_TOLERANCE``
times the polygon's size. :func:`classify_differences` counts the differences per rule, with
only the side the two conventions allow saying inside on the boundary, and
:func:`predicted_boundary_inside` says what the reference's own convention puts there, so that a
strict test made closed, or a half-open rule facing the other way, fails whatever the oracle.
FILL-04's orientation and convexity may differ only at near-collinear float vertices
(:func:`near_collinear_rule`).
"""
from __future__ import annotations

import numpy as np

from reference_impl.geometry.polygon import distance_to_boundary

# Differences are only allowed on the boundary. Exactly on it for integer coordinates; for
# fractional ones a point "on" an edge (an edge midpoint) is off by rounding, ~1e-15 times the
# polygon's size. 1e-9 leaves six orders of magnitude for that and none for a real mistake: the
# nearest off-boundary pixel centre of a random polygon is ~1e-4 away (see the metrics).
BOUNDARY_TOLERANCE = 1e-9
OFF_BOUNDARY, ON_BOUNDARY, NEAR_BOUNDARY = 0, 1, 2
BOUNDARY_SIDES = ("boundary_oracle_inside", "boundary_reference_inside")
# Below 2**24 every difference and product of multiples of 1/2 is exact in doubles.
EXACT_LIMIT = 2.0 ** 24


def exactly_on_boundary(points, vertices) -> np.ndarray:
    """On an edge [a, b]: ``(a - p) x (b - p) == 0`` and ``(a - p) . (b - p) <= 0``, in floats.

    Parameters
    ----------
    points : (N, 2) array_like
    vertices : (M, 2) array_like

    Returns
    -------
    (N,) bool array

    Notes
    -----
    Exact when every coordinate is a multiple of 1/2 below 2**24 (then every difference and
    product is computed without rounding); otherwise rounding may call a point near an edge on
    it, which is why :func:`boundary_rule` trusts it only for such points.

    Examples
    --------
    >>> square = [(0, 0), (4, 0), (4, 4), (0, 4)]
    >>> exactly_on_boundary([(2, 0), (4, 4), (2, 0.5), (5, 0)], square).tolist()
    [True, True, False, False]
    """
    pts = np.asarray(points, float).reshape(-1, 2)
    a = np.asarray(vertices, float)[None, :, :] - pts[:, None, :]
    b = np.roll(a, -1, axis=1)
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]
    return np.any((cross == 0) & (dot <= 0), axis=1)


def on_half_integer_grid(values) -> bool:
    """Whether every value is a multiple of 1/2 (where :func:`exactly_on_boundary` is exact).

    Examples
    --------
    >>> on_half_integer_grid([[0, 1.5], [2, -3]]), on_half_integer_grid([0.25])
    (True, False)
    """
    values = np.asarray(values, float)
    return bool(np.all(2 * values == np.round(2 * values)))


def boundary_rule(points, vertices, tolerance: float = BOUNDARY_TOLERANCE) -> np.ndarray:
    """The rule every FILL difference must satisfy: the point is on the polygon's boundary.

    Parameters
    ----------
    points : (N, 2) array_like
    vertices : (M, 2) array_like
    tolerance : float
        Relative to the polygon's size (its largest coordinate, at least 1).

    Returns
    -------
    (N,) int8 array
        ``ON_BOUNDARY`` (equal to a vertex, or exactly on an edge when that is decidable
        exactly: point and vertices on the half-integer grid, see :func:`exactly_on_boundary`),
        ``NEAR_BOUNDARY`` (other points within ``tolerance`` times the polygon's size of an
        edge: only the rounding of the coordinates, e.g. of an edge midpoint, separates them
        from it, so either side's answer is right) or ``OFF_BOUNDARY``. For exactly decidable
        points there is no tolerance: near but not on is off.

    Examples
    --------
    >>> square = [(0, 0), (4, 0), (4, 4), (0, 4)]
    >>> boundary_rule([(2, 0), (2, 0.5), (2, 2), (0.1, 4 + 1e-12)], square).tolist()
    [1, 0, 0, 2]
    """
    a = np.asarray(vertices, float)
    pts = np.asarray(points, float).reshape(-1, 2)
    scale = max(1.0, float(np.max(np.abs(a)))) if a.size else 1.0
    labels = np.where(distance_to_boundary(pts, a) <= tolerance * scale,
                      NEAR_BOUNDARY, OFF_BOUNDARY).astype(np.int8)
    if on_half_integer_grid(a) and scale < EXACT_LIMIT:
        exact = (np.all(2 * pts == np.round(2 * pts), axis=1)
                 & (np.max(np.abs(pts), axis=1) < EXACT_LIMIT))
        labels[exact] = np.where(exactly_on_boundary(pts[exact], a), ON_BOUNDARY, OFF_BOUNDARY)
    if a.size and pts.size:                     # a vertex itself is on the boundary, exactly
        labels[np.any(np.all(pts[:, None, :] == a[None, :, :], axis=2), axis=1)] = ON_BOUNDARY
    return labels


def classify_differences(reference: np.ndarray, oracle: np.ndarray, labels: np.ndarray,
                         allowed: tuple[str, ...] = BOUNDARY_SIDES):
    """Counts of differing points per rule, and of those no rule explains.

    Parameters
    ----------
    reference, oracle : (N,) bool array_like
        Each side's inside answers.
    labels : (N,) int array
        :func:`boundary_rule`'s labels of the points.
    allowed : tuple of str
        The boundary rules the two sides' conventions explain: a closed oracle against a
        strict or half-open reference can only say inside where the reference does not, so a
        boundary difference the other way is a real difference and counts as unclassified.

    Returns
    -------
    rules : dict
        ``boundary_oracle_inside`` / ``boundary_reference_inside`` (exactly on the boundary,
        the named side says inside), ``near_boundary_rounding`` (within rounding of it, either
        side).
    unclassified : int
        :func:`unexplained_differences`' count.

    Examples
    --------
    >>> labels = np.array([ON_BOUNDARY, ON_BOUNDARY, NEAR_BOUNDARY, OFF_BOUNDARY])
    >>> classify_differences([False, True, True, True], [True, False, False, False], labels,
    ...                      ("boundary_oracle_inside",))
    ({'boundary_oracle_inside': 1, 'boundary_reference_inside': 1, 'near_boundary_rounding': 1}, 2)
    """
    reference, oracle = np.asarray(reference, bool), np.asarray(oracle, bool)
    differ = reference != oracle
    on, near = labels == ON_BOUNDARY, labels == NEAR_BOUNDARY
    rules = {"boundary_oracle_inside": int(np.sum(differ & on & oracle)),
             "boundary_reference_inside": int(np.sum(differ & on & reference)),
             "near_boundary_rounding": int(np.sum(differ & near))}
    return rules, int(np.sum(unexplained_differences(reference, oracle, labels, allowed)))


def unexplained_differences(reference, oracle, labels, allowed=BOUNDARY_SIDES) -> np.ndarray:
    """Mask of the differences that :func:`classify_differences` counts as unclassified: off
    the boundary, or on it with the side saying inside that ``allowed`` does not name.

    Examples
    --------
    >>> labels = np.array([ON_BOUNDARY, ON_BOUNDARY, OFF_BOUNDARY])
    >>> unexplained_differences([False, True, True], [True, False, False], labels,
    ...                         ("boundary_oracle_inside",)).tolist()
    [False, True, True]
    """
    reference, oracle = np.asarray(reference, bool), np.asarray(oracle, bool)
    on = labels == ON_BOUNDARY
    wrong_side = (on & oracle & ("boundary_oracle_inside" not in allowed)
                  | on & reference & ("boundary_reference_inside" not in allowed))
    return (reference != oracle) & ((labels == OFF_BOUNDARY) | wrong_side)


def near_collinear_rule(vertices, tolerance: float = 1e-9) -> bool:
    """A non-integer polygon with a vertex whose turn is below ``tolerance`` (sine of the angle).

    There float rounding, not the algorithm, decides whether the vertex turns left, right or not
    at all, so orientation and convexity may legitimately differ from GEOS's exact predicates.
    With integer vertices every turn is computed exactly and this rule never applies.

    Examples
    --------
    >>> near_collinear_rule([(0, 0), (1, 0), (2, 0), (1, 1)])          # integer: exact turns
    False
    >>> near_collinear_rule([(0, 0), (1.5, 0), (3, 0), (1, 1)])
    True
    >>> near_collinear_rule([(0, 0), (1.5, 0), (3, 0.5), (1, 1)])
    False
    """
    v = np.asarray(vertices, float)
    if np.all(v == np.round(v)):
        return False
    incoming, outgoing = v - np.roll(v, 1, axis=0), np.roll(v, -1, axis=0) - v
    cross = incoming[:, 0] * outgoing[:, 1] - incoming[:, 1] * outgoing[:, 0]
    lengths = np.linalg.norm(incoming, axis=1) * np.linalg.norm(outgoing, axis=1)
    return bool(np.any(np.abs(cross) <= tolerance * lengths))


# The half-open rule's infinitesimal offsets (FILL-03, FILL-05: a boundary point is inside when
# (x + e', y + e) is, 0 < e << e'), made finite. It is applied only to points exactly on the
# boundary of polygons with integer vertices (here within [-30, 90]): a non-horizontal edge
# has |dx/dy| <= 120, below e' / e = 1e4, so the two offsets keep their order; and an edge not
# through a half-integer point is at least 0.5 / 170 ~ 3e-3 away from it (a cross product of
# half-integers is a multiple of 1/2), so the nudge of 1e-5 crosses no other edge.
HALF_OPEN_NUDGE = (1e-5, 1e-9)


def predicted_boundary_inside(oracle_inside, points, rule: str) -> np.ndarray:
    """What the reference's boundary convention says at points exactly on the boundary.

    Parameters
    ----------
    oracle_inside : callable
        ``oracle_inside(points) -> bool array`` classifies the moved points, which are off the
        boundary, so the oracle's own boundary convention plays no part.
    points : (N, 2) array_like
        Points exactly on the boundary.
    rule : str
        ``"strict"`` (FILL-01/02: boundary points are outside) or ``"half-open"`` (FILL-03/05:
        inside when the point moved by ``HALF_OPEN_NUDGE`` is, i.e. where the interior lies
        towards +x, or along a horizontal edge or at a vertex towards +y then +x).

    Returns
    -------
    (N,) bool array

    Examples
    --------
    >>> def square(p):
    ...     return (p[:, 0] > 0) & (p[:, 0] < 4) & (p[:, 1] > 0) & (p[:, 1] < 4)
    >>> left_and_right = [(0, 2), (4, 2)]
    >>> predicted_boundary_inside(square, left_and_right, "half-open").tolist()
    [True, False]
    >>> predicted_boundary_inside(square, left_and_right, "strict").tolist()
    [False, False]
    """
    pts = np.asarray(points, float).reshape(-1, 2)
    if rule == "strict" or len(pts) == 0:
        return np.zeros(len(pts), bool)
    return np.asarray(oracle_inside(pts + np.array(HALF_OPEN_NUDGE)), bool)
