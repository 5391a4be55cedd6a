"""Plane polygons: the even-odd inside test, the shoelace area, clipping by a half-plane, the
distance to segments and to a polygon's boundary.

Plane geometry shared by the reference (the antialiasing code) and the harness (the pictures of
the clipping cases, their areas, the fill cases' boundary rule, the edge tolerance of the image
metrics). A polygon is an (N, 2) array of (x, y) vertices, in order. The course's
window clipping (CLIP-05, axis-aligned boundaries, crossings snapped onto them) is
``reference_impl.clip.sutherland_hodgman``; :func:`clip_convex_polygon` here (vectorised, with
its one-polygon form :func:`clip_convex_polygon_simple`) is the general half-plane step the Voronoi
cells and the antialiased lines' pixel pieces need.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array, finite_scalar


def _polygon_vertices(vertices) -> np.ndarray:
    array = finite_array(vertices, "vertices")
    if array.size == 0:
        return np.zeros((0, 2))
    return finite_array(array, "vertices", shape=(None, 2))


def even_odd_inside(vertices, x, y) -> np.ndarray:
    """The even-odd crossing test: which points (x, y) lie inside the polygon.

    Parameters
    ----------
    vertices : (N, 2) array_like
        Polygon vertices (x, y), any orientation, self-intersections allowed; fewer than three
        enclose nothing.
    x, y : array_like
        Point coordinates, broadcast together.

    Returns
    -------
    bool array of the broadcast shape of ``x`` and ``y``.

    Notes
    -----
    A horizontal ray from the point crosses edge (a, b) when ``(a.y > y) != (b.y > y)`` and the
    crossing lies right of the point; an odd number of crossings means inside. The half-open
    test counts a vertex on the ray once, so no point falls between two edges.

    Examples
    --------
    >>> square = [(1, 1), (3, 1), (3, 3), (1, 3)]
    >>> even_odd_inside(square, np.array([2.0, 0.5]), np.array([2.0, 2.0])).tolist()
    [True, False]
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    inside = np.zeros(np.broadcast(x, y).shape, bool)
    poly = _polygon_vertices(vertices)
    for (ax, ay), (bx, by) in zip(poly, np.roll(poly, -1, axis=0)):
        straddles = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_cross = ax + (y - ay) * (bx - ax) / (by - ay)
        inside ^= straddles & (x < x_cross)       # one loop per edge: memory stays O(points)
    return inside


def polygon_area_simple(vertices) -> float:
    """Area of a polygon by the shoelace formula (absolute value), computed about its mean
    vertex: the one-polygon form of :func:`polygon_area`, which measures many polygons at once.

    Parameters
    ----------
    vertices : (N, 2) array_like
        Polygon vertices (x, y), either orientation; fewer than three enclose nothing.

    Returns
    -------
    float
        ``|sum(x_i y_(i+1) - x_(i+1) y_i)| / 2``, the area of a simple polygon (a polygon with
        zero-area bridge edges, as Sutherland-Hodgman leaves them, keeps the area of its pieces).

    Notes
    -----
    Subtracting the mean vertex first keeps the products small, so a small polygon far from the
    origin keeps its relative accuracy (the clipping cases compare areas to 1e-9 relative).

    Examples
    --------
    >>> polygon_area_simple([(0, 0), (2, 0), (0, 1)])
    1.0
    >>> polygon_area_simple([(1e8, 1e8), (1e8 + 1, 1e8), (1e8, 1e8 + 1)])
    0.5
    """
    p = _polygon_vertices(vertices)
    if len(p) < 3:
        return 0.0
    p = p - p.mean(axis=0)
    x, y = p[:, 0], p[:, 1]
    return abs(float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))) / 2


def clip_convex_polygon_simple(vertices, normal, offset) -> np.ndarray:
    """Sutherland-Hodgman step: the part of a convex polygon where ``normal . p <= offset``.

    The simple one-polygon version (a loop over edges), kept beside the vectorised
    :func:`clip_convex_polygon` that the algorithms use.

    >>> clip_convex_polygon_simple([(0, 0), (2, 0), (2, 2), (0, 2)], (1, 0), 1.0).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [0.0, 2.0]]
    """
    p = _polygon_vertices(vertices)
    normal = finite_array(normal, "normal", shape=(2,))
    offset = finite_scalar(offset, "offset")
    out = []
    for a, b in zip(p, np.roll(p, -1, axis=0)):
        da, db = a @ normal - offset, b @ normal - offset
        if da <= 0:
            out.append(a)
        if (da <= 0) != (db <= 0):                 # the edge crosses the line: keep the crossing
            out.append(a + da / (da - db) * (b - a))
    return np.array(out).reshape(-1, 2)


def _polygon_batch(vertices, count) -> tuple[np.ndarray, np.ndarray]:
    """(P, M, 2) vertices and (P,) counts in 0..M, checked (the layout of clip_convex_polygon)."""
    vertices = finite_array(vertices, "vertices", shape=(None, None, 2))
    count = finite_array(count, "count", shape=(len(vertices),))
    if np.any(count != np.round(count)) or np.any((count < 0) | (count > vertices.shape[1])):
        raise InvalidInputError(f"count: expected integers in 0..{vertices.shape[1]}")
    return vertices, count.astype(np.intp)


def clip_convex_polygon(vertices, count, normal, offset):
    """Vectorised Sutherland-Hodgman: clip P convex polygons by one half-plane each.

    The vectorised form of :func:`clip_convex_polygon_simple`: arrays of the polygons, normals
    and offsets it takes one at a time (the polygons padded to one length, with their counts).

    Parameters
    ----------
    vertices : (P, M, 2) array
        Polygon vertices; only the first ``count[p]`` of row p are used.
    count : (P,) int array
        Vertex count of each polygon.
    normal : (P, 2) array
        Half-plane normals; a zero normal with offset >= 0 keeps the whole polygon.
    offset : (P,) array
        Polygon p keeps the points with ``normal[p] . x <= offset[p]``.

    Returns
    -------
    vertices, count
        The clipped polygons in the same layout (M grows by at most 1 for convex input).

    Examples
    --------
    >>> squares = np.array([[(0, 0), (2, 0), (2, 2), (0, 2)]] * 2, float)
    >>> clipped, count = clip_convex_polygon(squares, [4, 4], [(1, 0), (0, 1)], [1.0, 0.5])
    >>> polygon_area(clipped, count)
    array([2., 1.])
    """
    vertices, count = _polygon_batch(vertices, count)
    normal = finite_array(normal, "normal", shape=(len(vertices), 2))
    offset = finite_array(offset, "offset", shape=(len(vertices),))
    n_poly, capacity, _ = vertices.shape
    index = np.arange(capacity)
    valid = index < count[:, None]
    following = np.where(index + 1 < count[:, None], index + 1, 0)
    b = np.take_along_axis(vertices, following[..., None], axis=1)
    da = np.einsum("pmk,pk->pm", vertices, normal) - offset[:, None]
    db = np.take_along_axis(da, following, axis=1)
    a_in = da <= 0
    crosses = valid & (a_in != (db <= 0))
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(crosses, da / np.where(crosses, da - db, 1.0), 0.0)
    crossing = vertices + t[..., None] * (b - vertices)
    # each edge a->b emits [a if inside] then [crossing if it crosses]: Sutherland-Hodgman order
    emits = np.stack([valid & a_in, crosses], axis=2).reshape(n_poly, 2 * capacity)
    points = np.stack([vertices, crossing], axis=2).reshape(n_poly, 2 * capacity, 2)
    new_count = emits.sum(axis=1)
    slot = np.cumsum(emits, axis=1) - 1
    out = np.zeros((n_poly, max(int(new_count.max(initial=0)), 1), 2))
    pi, ji = np.nonzero(emits)
    out[pi, slot[pi, ji]] = points[pi, ji]
    return out, new_count


def polygon_area(vertices, count) -> np.ndarray:
    """Shoelace areas (absolute) of the polygons in :func:`clip_convex_polygon`'s layout.

    The vectorised form of :func:`polygon_area_simple`: polygon p is the first ``count[p]``
    vertices of ``vertices[p]``.

    >>> polygon_area([[(0, 0), (2, 0), (0, 1), (0, 0)]] * 2, [3, 2]).tolist()
    [1.0, 0.0]
    """
    vertices, count = _polygon_batch(vertices, count)
    index = np.arange(vertices.shape[1])
    valid = index < count[:, None]
    following = np.where(index + 1 < count[:, None], index + 1, 0)
    b = np.take_along_axis(vertices, following[..., None], axis=1)
    cross = vertices[..., 0] * b[..., 1] - vertices[..., 1] * b[..., 0]
    return np.abs(np.sum(np.where(valid, cross, 0.0), axis=1)) / 2


def distance_to_segments(points, starts, ends, chunk: int = 128) -> np.ndarray:
    """Distance from each point to the nearest of the closed segments ``starts[e]``-``ends[e]``.

    Parameters
    ----------
    points : (N, D) array_like
        Points of any dimension D (the plane here, 3D for the clipping box's rule).
    starts, ends : (E, D) array_like
        Segment end points; a segment with ``starts[e] == ends[e]`` is that point.
    chunk : int
        Points handled at once (memory grows as ``chunk * E``; the result does not depend on it).

    Returns
    -------
    (N,) float array
        ``min_e |p - (a_e + t (b_e - a_e))|`` with ``t`` the projection's parameter clamped to
        [0, 1]; ``inf`` for every point when there is no segment.

    Examples
    --------
    >>> distance_to_segments([(0, 1), (3, 0), (1, 0)], [(0, 0)], [(2, 0)]).tolist()
    [1.0, 1.0, 0.0]
    >>> distance_to_segments([(1, 1, 1)], [(1, 1, 3)], [(1, 1, 3)]).tolist()
    [2.0]
    """
    pts = finite_array(points, "points", shape=(None, None))
    starts = finite_array(starts, "starts")
    if starts.size == 0:
        return np.full(len(pts), np.inf)
    starts = finite_array(starts, "starts", shape=(None, pts.shape[1]))
    ends = finite_array(ends, "ends", shape=starts.shape)
    edge = ends - starts
    length2 = np.sum(edge * edge, axis=1)
    nearest = np.empty(len(pts))
    for first in range(0, len(pts), chunk):
        offset = pts[first:first + chunk, None, :] - starts[None, :, :]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.clip(np.sum(offset * edge, axis=2) / length2, 0, 1)
        t = np.where(length2 > 0, t, 0.0)               # a point segment: its only point
        away = offset - t[..., None] * edge
        nearest[first:first + chunk] = np.sqrt(np.min(np.sum(away * away, axis=2), axis=1))
    return nearest


def distance_to_boundary(points, vertices) -> np.ndarray:
    """Distance from each point to the nearest edge of the closed polygon (inside or outside).

    Parameters
    ----------
    points : (N, 2) array_like
    vertices : (M, 2) array_like
        Polygon vertices, in order; the last joins the first.

    Returns
    -------
    (N,) float array; ``inf`` for a polygon with no vertex.

    Examples
    --------
    >>> distance_to_boundary([(1, 1), (3, 1), (1, 2)], [(0, 0), (2, 0), (2, 2), (0, 2)]).tolist()
    [1.0, 1.0, 0.0]
    """
    v = _polygon_vertices(vertices)
    return distance_to_segments(points, v, np.roll(v, -1, axis=0))
