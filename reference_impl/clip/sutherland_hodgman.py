"""CLIP-05: Sutherland-Hodgman polygon clipping against a rectangular window.

The subject polygon is clipped against one window boundary after the other; each pass walks
the polygon's edges S -> P and applies the course's four cases:

1. S inside,  P inside:  output P;
2. S inside,  P outside: output the intersection I;
3. S outside, P outside: output nothing;
4. S outside, P inside:  output I, then P.

The window is closed (a vertex on a boundary is inside). The result is one vertex list. For a
concave subject whose intersection with the window has several pieces, the pieces come out
joined by zero-area "bridge" edges running back and forth along the window boundary:
:func:`boundary_bridges` finds them.
"""
from __future__ import annotations

import numpy as np

from reference_impl.clip.point import as_window, check_magnitude
from reference_impl.errors import InvalidInputError, finite_array


def _as_vertices(vertices, name: str, minimum: int) -> np.ndarray:
    array = check_magnitude(finite_array(vertices, name, shape=(None, 2)), name)
    if len(array) < minimum:
        raise InvalidInputError(f"{name}: expected at least {minimum} vertices (a polygon), "
                                f"got {len(array)}")
    return array


def _clip_to_half_plane(vertices: list, axis: int, edge: float, sign: int) -> list:
    """One pass of the course's four cases; inside is ``sign * (v[axis] - edge) <= 0``."""
    output = []
    for i, p in enumerate(vertices):
        s = vertices[i - 1]                       # the edge S -> P, closing the polygon at i = 0
        s_in, p_in = sign * (s[axis] - edge) <= 0, sign * (p[axis] - edge) <= 0
        if s_in != p_in:                          # cases 2 and 4: the edge crosses the boundary
            crossing = s + (edge - s[axis]) / (p[axis] - s[axis]) * (p - s)
            crossing[axis] = edge                 # exactly on the boundary, whatever the rounding
            # An end already on the boundary is its own crossing: do not output it twice.
            if (s[axis] if s_in else p[axis]) != edge:
                output.append(crossing)
        if p_in:                                  # cases 1 and 4
            output.append(p)
    return output


def sutherland_hodgman(subject_vertices, window) -> np.ndarray:
    """Clip a polygon to a rectangular window, one boundary at a time (Sutherland-Hodgman).

    Parameters
    ----------
    subject_vertices : (N, 2) array_like
        The polygon's vertices (x, y) in order (either orientation), N >= 3. The closing edge
        from the last vertex back to the first is implied.
    window : (4,) array_like
        ``(xmin, ymin, xmax, ymax)``, closed.

    Returns
    -------
    clipped : (M, 2) ndarray of float
        The clipped polygon's vertices, in the subject's orientation; shape (0, 2) when
        nothing of the polygon lies in the window.

    Raises
    ------
    InvalidInputError
        Fewer than 3 vertices (an empty polygon included), NaN/inf, a wrong shape, an inverted
        window, coordinates above ``MAX_CLIP_COORDINATE``.

    Notes
    -----
    The course ("Algorithme de Sutherland et Hodgeman"): for each boundary and each polygon,
    test both ends of every edge; in case 2 or 4 compute the intersection with the boundary,
    insert the new points, delete the points outside. The boundaries come in the order left,
    right, bottom, top (Cohen-Sutherland's bit order). A crossing is not output a second time
    when the edge's inside end already lies on the boundary. Concave subjects may give
    zero-area bridge edges along the boundary (see :func:`boundary_bridges`); the area is
    still the area of the intersection.

    Examples
    --------
    >>> sutherland_hodgman([[1, 1], [3, 1], [1, 3]], (0, 0, 2, 2)).tolist()
    [[1.0, 2.0], [1.0, 1.0], [2.0, 1.0], [2.0, 2.0]]
    """
    polygon = list(_as_vertices(subject_vertices, "subject_vertices", 3))
    xmin, ymin, xmax, ymax = as_window(window)
    for axis, edge, sign in ((0, xmin, -1), (0, xmax, 1), (1, ymin, -1), (1, ymax, 1)):
        polygon = _clip_to_half_plane(polygon, axis, edge, sign)
        if not polygon:
            break
    return np.array(polygon, dtype=float).reshape(-1, 2)


def boundary_bridges(vertices, window) -> np.ndarray:
    """Pairs of edges of a clipped polygon that overlap along a window boundary.

    Parameters
    ----------
    vertices : (M, 2) array_like
        A polygon, typically the output of :func:`sutherland_hodgman` (M may be 0). Edge i
        runs from vertex i to vertex i + 1 (and the last one back to vertex 0).
    window : (4,) array_like
        The window it was clipped to.

    Returns
    -------
    pairs : (K, 2) ndarray of intp
        ``(i, j)``, i < j, for each two edges lying on the same window boundary line whose
        extents overlap by a positive length: a degenerate, zero-area bridge that
        Sutherland-Hodgman draws when it joins separate pieces of a concave polygon.

    Notes
    -----
    Two edges of a simple polygon never overlap, so any such pair is an artefact of the single
    output list. Points are compared exactly: :func:`sutherland_hodgman` puts every crossing
    exactly on its boundary.

    Examples
    --------
    A "U" upside down whose arch lies above the window: two pieces joined along y = 2.

    >>> arch = [[0, 0], [1, 0], [1, 3], [3, 3], [3, 0], [4, 0], [4, 4], [0, 4]]
    >>> clipped = sutherland_hodgman(arch, (-1, -1, 5, 2))
    >>> clipped.tolist()
    [[0.0, 2.0], [0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [3.0, 2.0], [3.0, 0.0], [4.0, 0.0], [4.0, 2.0]]
    >>> boundary_bridges(clipped, (-1, -1, 5, 2)).tolist()
    [[3, 7]]
    """
    v = check_magnitude(finite_array(vertices, "vertices", shape=(None, 2)), "vertices")
    xmin, ymin, xmax, ymax = as_window(window)
    following = np.roll(v, -1, axis=0)
    pairs: set[tuple[int, int]] = set()
    for axis, edge in ((0, xmin), (0, xmax), (1, ymin), (1, ymax)):
        index = np.flatnonzero((v[:, axis] == edge) & (following[:, axis] == edge))
        ends = np.stack([v[index, 1 - axis], following[index, 1 - axis]])
        low, high = ends.min(axis=0), ends.max(axis=0)
        overlap = np.minimum(high[:, None], high[None]) > np.maximum(low[:, None], low[None])
        first, second = np.nonzero(np.triu(overlap, 1))
        pairs.update(zip(index[first].tolist(), index[second].tolist()))
    return np.array(sorted(pairs), dtype=np.intp).reshape(-1, 2)
