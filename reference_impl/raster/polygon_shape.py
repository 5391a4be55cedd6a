"""FILL-04: identifying a polygon, its orientation and convexity from the turns at its vertices.

The course ("Identification d'un polygone") reads a polygon's shape from the signs of the cross
products ``S_{i-1}S_i ^ S_iS_{i+1}`` of consecutive edges (its S1..S4 and S1..S5 tables): all of
one sign for a convex polygon, and the sign gives the orientation; a vertex of the other sign is
re-entrant. Here :func:`vertex_turns` (the table), :func:`polygon_orientation`,
:func:`is_convex` and :func:`reentrant_vertices`; the point-in-polygon tests
(``reference_impl.raster.point_in_polygon``, FILL-01..03) build on them.

Conventions
-----------
- Vertices are an ``(N, 2)`` array of continuous coordinates ``(x, y)``, checked by
  :func:`~reference_impl.raster._checks.as_vertices` (within ``MAX_EXACT_COORDINATE``, 2**52).
- Orientation: ``+1`` is counter-clockwise in a frame with x to the right and y up (positive
  signed area, shapely's ``is_ccw``). In image coordinates (x = col, y = row, rows going down)
  the same polygon looks clockwise on screen.
- A polygon is closed implicitly (the last vertex joins the first); a repeated closing vertex and
  repeated consecutive vertices are dropped (:func:`distinct_vertices`). Fewer than 3 distinct
  vertices is a polygon of zero area: orientation 0, not convex.
"""
from __future__ import annotations

import numpy as np

from reference_impl.raster._checks import as_vertices


def distinct_vertices(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop vertices equal to their predecessor (cyclically); return them and the kept indices.

    A zero-length edge has no direction, so no normal and no turn: it must not vote.

    Parameters
    ----------
    vertices : (N, 2) ndarray of float
        Polygon vertices, checked (:func:`~reference_impl.raster._checks.as_vertices`).

    Returns
    -------
    kept : (M, 2) ndarray of float
        The vertices left, in order; one if all are the same point.
    indices : (M,) ndarray of intp
        Their indices in ``vertices``.

    Examples
    --------
    A closing vertex repeating the first, and a repeated vertex:

    >>> kept, indices = distinct_vertices(np.array([[0, 0], [1, 0], [1, 0], [1, 1], [0, 0.]]))
    >>> kept.tolist(), indices.tolist()
    ([[1.0, 0.0], [1.0, 1.0], [0.0, 0.0]], [1, 3, 4])
    """
    if len(vertices) == 0:
        return vertices, np.zeros(0, np.intp)
    keep = np.any(vertices != np.roll(vertices, 1, axis=0), axis=1)
    keep[0] |= not keep.any()          # every vertex the same point: keep one
    return vertices[keep], np.flatnonzero(keep)


def vertex_turns(vertices) -> np.ndarray:
    """FILL-04: cross product ``S_{i-1}S_i ^ S_iS_{i+1}`` at every vertex (the course's table).

    Parameters
    ----------
    vertices : (N, 2) array_like
        Polygon vertices, used as given (no duplicate removal).

    Returns
    -------
    turns : (N,) ndarray of float
        Positive where the boundary turns left (counter-clockwise), negative where it turns
        right, zero for collinear edges.

    Examples
    --------
    The course's convex polygon S1..S4 ("Si p1 x p2 > 0 alors ccw"):

    >>> vertex_turns([[0, 0], [2, 1], [2, 3], [0, 3]])
    array([6., 4., 4., 6.])
    """
    incoming, outgoing = _edges_at_vertices(as_vertices(vertices))
    return incoming[:, 0] * outgoing[:, 1] - incoming[:, 1] * outgoing[:, 0]


def _edges_at_vertices(poly: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The edges arriving at and leaving each vertex, ``S_{i-1}S_i`` and ``S_iS_{i+1}``."""
    return poly - np.roll(poly, 1, axis=0), np.roll(poly, -1, axis=0) - poly


def polygon_orientation(vertices) -> int:
    """FILL-04: +1 for a counter-clockwise polygon, -1 for clockwise, 0 for zero area.

    Parameters
    ----------
    vertices : (N, 2) array_like
        Vertices of a simple polygon ``(x, y)`` (for a self-intersecting one: the orientation
        of its outer loop at the lowest-x vertex).

    Returns
    -------
    orientation : int
        ``+1``, ``-1`` or ``0``; counter-clockwise with x to the right and y up.

    Notes
    -----
    The course reads the orientation from the sign of the turns ``p1 x p2``; they all agree for a
    convex polygon, not for a concave one (the re-entrant vertex has the other sign). The turn
    at the lowest-x (then lowest-y) vertex always has the polygon's sign: that vertex is on the
    convex hull, so it cannot be re-entrant. Only if that turn is zero (a degenerate spike, or all
    vertices collinear) does the signed (shoelace) area decide.

    Examples
    --------
    >>> polygon_orientation([[0, 0], [2, 1], [1, 2], [2, 3], [0, 3]])
    1
    >>> polygon_orientation([[0, 3], [2, 3], [1, 2], [2, 1], [0, 0]])
    -1
    """
    poly, _ = distinct_vertices(as_vertices(vertices))
    if len(poly) < 3:
        return 0
    extreme = np.lexsort((poly[:, 1], poly[:, 0]))[0]
    turn = vertex_turns(poly)[extreme]
    if turn != 0:
        return int(np.sign(turn))
    area2 = np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    return int(np.sign(area2))


def is_convex(vertices) -> bool:
    """FILL-04: True when the polygon is convex (no sign change among the turns, one loop).

    Parameters
    ----------
    vertices : (N, 2) array_like
        Polygon vertices, in either order.

    Returns
    -------
    convex : bool

    Notes
    -----
    The course: a change of sign along the boundary marks a re-entrant vertex, hence a concave
    polygon. Two more checks make the test complete: collinear vertices (turn 0) are allowed
    unless the boundary turns back on itself there, and the total turning must be one full
    turn, since a star polygon (a pentagram) turns the same way at every vertex but twice around.
    Zero-area polygons are not convex.

    Examples
    --------
    >>> is_convex([[0, 0], [2, 1], [2, 3], [0, 3]])
    True
    >>> is_convex([[0, 0], [2, 1], [1, 2], [2, 3], [0, 3]])
    False
    """
    poly, _ = distinct_vertices(as_vertices(vertices))
    orientation = polygon_orientation(poly)
    if orientation == 0:
        return False
    turns = vertex_turns(poly)
    incoming, outgoing = _edges_at_vertices(poly)
    dots = np.sum(incoming * outgoing, axis=1)
    if np.any((turns == 0) & (dots < 0)) or np.any(np.sign(turns) == -orientation):
        return False
    return bool(abs(np.arctan2(turns, dots).sum()) < 3 * np.pi)


def reentrant_vertices(vertices) -> np.ndarray:
    """FILL-04: indices of the re-entrant vertices (turn of the sign opposite to the polygon's).

    Parameters
    ----------
    vertices : (N, 2) array_like
        Polygon vertices.

    Returns
    -------
    indices : ndarray of intp
        Indices into ``vertices`` (repeated vertices are skipped); empty for a convex or a
        zero-area polygon.

    Examples
    --------
    The course's concave polygon S1..S5, where S3 (index 2) is re-entrant:

    >>> reentrant_vertices([[0, 0], [2, 1], [1, 2], [2, 3], [0, 3]])
    array([2])
    """
    poly, kept = distinct_vertices(as_vertices(vertices))
    orientation = polygon_orientation(poly)
    if orientation == 0:
        return np.zeros(0, np.intp)
    return kept[np.sign(vertex_turns(poly)) == -orientation]
