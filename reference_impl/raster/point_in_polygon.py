"""FILL-01..FILL-03: point-in-polygon tests.

The course ("Remplissage : test de l'appartenance d'un point à un polygone") gives three tests,
implemented here, all vectorised over many points:

- FILL-01 :func:`point_in_convex_polygon`: outward edge normals and half-plane tests;
- FILL-02 :func:`winding_number` / :func:`point_in_polygon_winding`: the angle test;
- FILL-03 :func:`crossing_count` / :func:`point_in_polygon_crossings`: counting crossings of a
  ray ("4 points d'intersection / 3 points d'intersection"), with the limit cases settled by the
  half-open rule.

The polygon's orientation and convexity, which FILL-01 needs (FILL-04, "Identification d'un
polygone"), are in ``reference_impl.raster.polygon_shape``.

Conventions
-----------
- Points and vertices are ``(N, 2)`` arrays of continuous coordinates ``(x, y)``; no pixel grid.
  The crossing test casts its ray towards ``+x``. To test pixel centres the way
  :func:`reference_impl.raster.scanline_fill.polygon` fills them, pass ``x = col, y = row``
  (scikit-image's ``points_in_poly`` convention: pixel centres at integer coordinates; see
  ``scanline_fill`` for the 0.5 shift to docs/conventions.md's ``x = c + 0.5`` centres).
- Orientation and closing as in ``polygon_shape``: ``+1`` is counter-clockwise with y up; the
  last vertex joins the first, repeated vertices are dropped. Zero vertices, or fewer than 3
  distinct vertices, is a polygon of zero area: every point is outside.
- Boundary points (on an edge or a vertex), exactly, in floating point:
  FILL-01 and FILL-02 report them *outside* (strict interior, as the course's strict
  inequalities); FILL-03 follows the half-open rule (see :func:`crossing_count`), the rule the
  scan-line fill uses, so that a point on the shared edge of two polygons belongs to exactly one.
  :func:`on_polygon_boundary` finds them.
- Coordinates are limited to ``MAX_EXACT_COORDINATE`` (2**52, ``reference_impl.limits``) in
  magnitude: below it differences of coordinates are exact for integers and products of two
  differences cannot overflow, which the exact limit-case decisions rely on.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError
from reference_impl.raster._checks import as_points, as_vertices
from reference_impl.raster.polygon_shape import (
    distinct_vertices,
    is_convex,
    polygon_orientation,
    reentrant_vertices,
)

_CHUNK_ELEMENTS = 1 << 20     # points x edges evaluated at once: bounds the temporary arrays


def _chunks(n_points: int, n_edges: int):
    step = max(1, _CHUNK_ELEMENTS // max(n_edges, 1))
    for start in range(0, n_points, step):
        yield slice(start, min(start + step, n_points))


def _cross_and_dot(poly: np.ndarray, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a x b`` and ``a . b`` of the vectors from each point to the two ends of each edge.

    (P, N) arrays: the sign and angle of edge i seen from point p (the winding test), and
    whether p lies on it (collinear, between the ends).
    """
    a = poly[None, :, :] - pts[:, None, :]
    b = np.roll(a, -1, axis=1)
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]
    return cross, dot


def crossing_x(x_low, y_low, dx, dy, y):
    """x where the edge from ``(x_low, y_low)`` (its lower end) crosses the line at ``y``.

    Multiplying before dividing makes the result exact whenever it is an integer and the
    vertices are integers (below 2**52): the limit cases (a pixel centre exactly on an edge)
    are then decided exactly. FILL-03 and the FILL-05 scan-line share this one formula, so
    they agree bit for bit.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        return x_low + ((y - y_low) * dx) / dy


def edges_low_high(poly: np.ndarray):
    """Each edge as (x_low, y_low, x_high, y_high), its lower-y end first (ties: either).

    The edges' layout of the crossing count and of the scan-line fill's edge table: edge i joins
    vertex i to vertex i + 1 (the last to the first).

    >>> [v.tolist() for v in edges_low_high(np.array([[0.0, 0.0], [2.0, 1.0], [0.0, 3.0]]))]
    [[0.0, 2.0, 0.0], [0.0, 1.0, 0.0], [2.0, 0.0, 0.0], [1.0, 3.0, 3.0]]
    """
    start, end = poly, np.roll(poly, -1, axis=0)
    start_is_low = start[:, 1] <= end[:, 1]
    low = np.where(start_is_low[:, None], start, end)
    high = np.where(start_is_low[:, None], end, start)
    return low[:, 0], low[:, 1], high[:, 0], high[:, 1]


def on_polygon_boundary(points, vertices) -> np.ndarray:
    """Which points lie exactly on an edge or a vertex of the polygon.

    Parameters
    ----------
    points : (P, 2) array_like
        Points ``(x, y)`` to locate.
    vertices : (N, 2) array_like
        Polygon vertices; the last joins the first.

    Returns
    -------
    on_boundary : (P,) ndarray of bool

    Notes
    -----
    A point p is on the edge [a, b] when ``(a - p) x (b - p) == 0`` (collinear) and
    ``(a - p) . (b - p) <= 0`` (between the ends). Exact for integer coordinates; for others
    the floating-point products decide.

    Examples
    --------
    >>> on_polygon_boundary([[0, 0], [1, 0], [1, 1], [2, 2]], [[0, 0], [2, 0], [2, 2], [0, 2]])
    array([ True,  True, False,  True])
    """
    pts = as_points(points)
    poly, _ = distinct_vertices(as_vertices(vertices))
    result = np.zeros(len(pts), bool)
    if len(poly) == 0:
        return result
    for part in _chunks(len(pts), len(poly)):
        cross, dot = _cross_and_dot(poly, pts[part])
        result[part] = np.any((cross == 0) & (dot <= 0), axis=1)
    return result


def point_in_convex_polygon(points, vertices) -> np.ndarray:
    """FILL-01: which points are strictly inside a convex polygon (half-plane tests).

    Parameters
    ----------
    points : (P, 2) array_like
        Points ``(x, y)`` to test.
    vertices : (N, 2) array_like
        Vertices of a convex polygon, in either order.

    Returns
    -------
    inside : (P,) ndarray of bool
        True where every signed distance ``n_i . (p - S_i)`` to the edges is negative.

    Raises
    ------
    InvalidInputError
        Bad coordinates, or a polygon that is not convex (the intersection of half-planes would
        not be the polygon).

    Notes
    -----
    The course: determine the "outward" normals ``n_i`` of the edges ``S_i S_{i+1}``, then p is
    inside when it is on the inner side of every edge's line (all ``n_i . (p - S_i) < 0``) and
    outside as soon as one is positive. A point with a zero and no positive value is on the
    boundary and reported outside (strict inequalities). The outward normal of edge ``e`` is
    ``(e_y, -e_x)`` for a counter-clockwise polygon (its interior is on the left of each
    edge) and the opposite for a clockwise one: the orientation comes from FILL-04.

    Examples
    --------
    >>> square = [[0, 0], [2, 0], [2, 2], [0, 2]]
    >>> point_in_convex_polygon([[1, 1], [3, 1], [2, 1]], square)
    array([ True, False, False])
    """
    pts = as_points(points)
    poly, _ = distinct_vertices(as_vertices(vertices))
    orientation = polygon_orientation(poly)
    if orientation == 0:
        return np.zeros(len(pts), bool)
    if not is_convex(poly):
        bad = reentrant_vertices(vertices)
        why = f"vertex {int(bad[0])} is re-entrant" if len(bad) else "it winds more than once"
        raise InvalidInputError(f"vertices: the polygon is not convex ({why}); use "
                                "point_in_polygon_crossings for any polygon")
    edge = np.roll(poly, -1, axis=0) - poly
    normal = orientation * np.stack([edge[:, 1], -edge[:, 0]], axis=1)
    inside = np.zeros(len(pts), bool)
    for part in _chunks(len(pts), len(poly)):
        offset = pts[part, None, :] - poly[None, :, :]
        signed = offset[..., 0] * normal[:, 0] + offset[..., 1] * normal[:, 1]
        inside[part] = np.all(signed < 0, axis=1)
    return inside


def winding_number(points, vertices) -> np.ndarray:
    """FILL-02: how many times the polygon winds around each point (sum of angles / 2 pi).

    Parameters
    ----------
    points : (P, 2) array_like
        Points ``(x, y)``, each the centre the edges' angles are measured from.
    vertices : (N, 2) array_like
        Polygon vertices (simple or self-intersecting).

    Returns
    -------
    winding : (P,) ndarray of int
        Signed winding number: ``+1`` inside a counter-clockwise simple polygon, ``-1`` inside a
        clockwise one, 0 outside. Undefined for points on the boundary (there the angle of the
        edge is pi and the sum is no multiple of 2 pi): test them with
        :func:`on_polygon_boundary`.

    Notes
    -----
    The course's "test d'angles": seen from p, the edges sweep a total angle of +-2 pi when p is
    inside and 0 when it is outside. Each edge's signed angle is ``atan2(cross, dot)`` of the
    vectors from p to its two ends, which is exact in sign and needs no acos clamping.

    Examples
    --------
    >>> winding_number([[1, 1], [3, 1]], [[0, 0], [2, 0], [2, 2], [0, 2]])
    array([1, 0])
    """
    pts = as_points(points)
    poly, _ = distinct_vertices(as_vertices(vertices))
    winding = np.zeros(len(pts), np.intp)
    if len(poly) < 3:
        return winding
    for part in _chunks(len(pts), len(poly)):
        cross, dot = _cross_and_dot(poly, pts[part])
        winding[part] = np.rint(np.arctan2(cross, dot).sum(axis=1) / (2 * np.pi))
    return winding


def point_in_polygon_winding(points, vertices, rule: str = "nonzero") -> np.ndarray:
    """FILL-02: which points are strictly inside, by the angle (winding) test.

    Parameters
    ----------
    points : (P, 2) array_like
        Points ``(x, y)`` to classify.
    vertices : (N, 2) array_like
        Polygon vertices, any orientation.
    rule : {"nonzero", "evenodd"}
        Inside when the winding number is non-zero, or when it is odd (the parity rule of the
        crossing test and of the scan-line fill; the two differ only for self-intersecting
        polygons).

    Returns
    -------
    inside : (P,) ndarray of bool
        Points on the boundary are reported outside.

    Examples
    --------
    >>> star = [[0, 10], [6, -8], [-9.5, 3], [9.5, 3], [-6, -8]]
    >>> point_in_polygon_winding([[0, 0], [0, 5]], star)
    array([ True,  True])
    >>> point_in_polygon_winding([[0, 0], [0, 5]], star, rule="evenodd")
    array([False,  True])
    """
    if rule not in ("nonzero", "evenodd"):
        raise InvalidInputError(f"rule: expected 'nonzero' or 'evenodd', got {rule!r}")
    winding = winding_number(points, vertices)
    inside = winding != 0 if rule == "nonzero" else (winding % 2) == 1
    return inside & ~on_polygon_boundary(points, vertices)


def crossing_count(points, vertices) -> np.ndarray:
    """FILL-03: how many edges a ray from each point towards +x crosses (half-open rule).

    Parameters
    ----------
    points : (P, 2) array_like
        Points ``(x, y)``, each the start of a ray towards ``+x``.
    vertices : (N, 2) array_like
        Polygon vertices (simple or self-intersecting).

    Returns
    -------
    count : (P,) ndarray of int
        Number of crossings; odd means inside.

    Notes
    -----
    The course counts intersections of a half-line with the edges (4: outside, 3: inside) and
    warns about the limit cases: the ray through a vertex (end of two edges), and edges tangent
    to the ray. The standard half-open rule settles both:

    - an edge counts when ``y_low <= y < y_high`` (its lower end belongs to it, its upper end
      does not): a vertex where the boundary goes on through the ray is counted once, a vertex
      where both edges lie on the same side (a tangent peak or valley) twice or not at all, and
      a horizontal edge (tangent, lying on the ray) never;
    - the crossing counts when it is strictly to the right, ``x < x_crossing``.

    So a point exactly on a "left" or "bottom" edge (lower y) is inside, one on a "right" or
    "top" edge outside: two polygons sharing an edge never both claim its points.

    Examples
    --------
    >>> square = [[0, 0], [2, 0], [2, 2], [0, 2]]
    >>> crossing_count([[1, 1], [-1, 1], [0, 1], [2, 1], [1, 0], [1, 2]], square)
    array([1, 2, 1, 0, 1, 0])
    """
    pts = as_points(points)
    poly, _ = distinct_vertices(as_vertices(vertices))
    count = np.zeros(len(pts), np.intp)
    if len(poly) < 2:
        return count
    x_low, y_low, x_high, y_high = edges_low_high(poly)
    dx, dy = x_high - x_low, y_high - y_low
    for part in _chunks(len(pts), len(poly)):
        px, py = pts[part, 0, None], pts[part, 1, None]
        spans = (y_low <= py) & (py < y_high)
        count[part] = np.sum(spans & (px < crossing_x(x_low, y_low, dx, dy, py)), axis=1)
    return count


def point_in_polygon_crossings(points, vertices) -> np.ndarray:
    """FILL-03: which points are inside by the parity of :func:`crossing_count`.

    Parameters
    ----------
    points : (P, 2) array_like
        Points ``(x, y)`` to classify by parity.
    vertices : (N, 2) array_like
        Polygon vertices (simple or self-intersecting: the even-odd rule).

    Returns
    -------
    inside : (P,) ndarray of bool
        Boundary points follow the half-open rule of :func:`crossing_count`.

    Examples
    --------
    >>> point_in_polygon_crossings([[1, 1], [3, 1]], [[0, 0], [2, 0], [2, 2], [0, 2]])
    array([ True, False])
    """
    return crossing_count(points, vertices) % 2 == 1
