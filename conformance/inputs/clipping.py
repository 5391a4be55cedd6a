"""The seeded inputs of the clipping cases (CLIP-01..05): window polygons, segments around a
window (generic, inside, beyond, through a corner, ending on an edge, along one, zero-length),
far segments, points on and around the edges, convex, star and quarter-grid polygons, and 3D
segments around a box. The contract of every generator: :mod:`conformance.inputs`.
"""
from __future__ import annotations

import numpy as np

from reference_impl.geometry.polygon import polygon_area_simple


def window_polygon(window) -> np.ndarray:
    """The clip window ``(xmin, ymin, xmax, ymax)`` as a counter-clockwise (4, 2) polygon.

    Examples
    --------
    >>> window_polygon((0, 1, 2, 3)).tolist()
    [[0, 1], [2, 1], [2, 3], [0, 3]]
    """
    xmin, ymin, xmax, ymax = window
    return np.array([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]])


def window_segments(seed: int, count: int, window):
    """``count`` segments ``(p0, p1)`` around a window: a tenth of each kind below, the rest
    generic.

    Parameters
    ----------
    seed : int
    count : int
        Number of segments (a multiple of 10 gives equal kinds).
    window : (xmin, ymin, xmax, ymax)

    Returns
    -------
    p0, p1 : (count, 2) float arrays

    Notes
    -----
    Kinds: generic (ends anywhere around the window), fully inside, fully outside beyond one
    side, through a corner (many touch it at that single point), ending exactly on a boundary,
    lying along a boundary, zero-length (inside, outside, on an edge), vertical, horizontal.

    Examples
    --------
    >>> p0, p1 = window_segments(1, 20, (0.0, 0.0, 1.0, 1.0))
    >>> p0.shape, p1.shape
    ((20, 2), (20, 2))
    """
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = window
    w, h = xmax - xmin, ymax - ymin
    n = count // 10

    def around(k):
        return np.column_stack([rng.uniform(xmin - w, xmax + w, k),
                                rng.uniform(ymin - h, ymax + h, k)])

    def inside(k):
        return np.column_stack([rng.uniform(xmin, xmax, k), rng.uniform(ymin, ymax, k)])

    def on_edge(k):
        points = inside(k)
        side = rng.integers(0, 4, k)
        points[side == 0, 0], points[side == 1, 0] = xmin, xmax
        points[side == 2, 1], points[side == 3, 1] = ymin, ymax
        return points

    corners = window_polygon(window)[rng.integers(0, 4, n)]
    direction = rng.normal(size=(n, 2))
    along = on_edge(n)
    along_to = along.copy()
    on_x = (along[:, 0] == xmin) | (along[:, 0] == xmax)
    along_to[on_x, 1] = rng.uniform(ymin - h, ymax + h, on_x.sum())
    along_to[~on_x, 0] = rng.uniform(xmin - w, xmax + w, (~on_x).sum())
    beyond = inside(n) + np.array([[w * 1.5, 0], [-w * 1.5, 0], [0, h * 1.5], [0, -h * 1.5]])[
        rng.integers(0, 4, n)]
    zero = np.concatenate([inside(n // 3), around(n // 3), on_edge(n - 2 * (n // 3))])
    vertical, horizontal = around(n), around(n)
    vertical[: n // 4, 0], horizontal[: n // 4, 1] = xmin, ymax      # some on a boundary line
    vertical_to, horizontal_to = vertical.copy(), horizontal.copy()
    vertical_to[:, 1] = rng.uniform(ymin - h, ymax + h, n)
    horizontal_to[:, 0] = rng.uniform(xmin - w, xmax + w, n)
    generic = count - 8 * n
    p0 = np.concatenate([around(generic), inside(n), beyond, corners - direction, around(n),
                         along, zero, vertical, horizontal])
    p1 = np.concatenate([around(generic), inside(n), beyond + rng.normal(scale=0.3, size=(n, 2)),
                         corners + direction, on_edge(n), along_to, zero, vertical_to,
                         horizontal_to])
    return p0, p1


def far_segments(seed: int, count: int, window):
    """Segments through a random point of the window with end points 1e12 to 1e100 away.

    There ``p0 + t (p1 - p0)`` loses every digit of the window's size, and only the snapping and
    clamping of the cut end points keeps them in the window (the closed window's promise).

    Returns
    -------
    p0, p1 : (count, 2) float arrays

    Examples
    --------
    >>> p0, p1 = far_segments(1, 3, (0.0, 0.0, 1.0, 1.0))
    >>> bool(np.all(np.abs(p0) > 1e11))
    True
    """
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = window
    magnitude = 10.0 ** rng.uniform(12, 100, count)
    angle = rng.uniform(0, 2 * np.pi, count)
    direction = np.column_stack([np.cos(angle), np.sin(angle)]) * magnitude[:, None]
    centre = np.column_stack([rng.uniform(xmin, xmax, count), rng.uniform(ymin, ymax, count)])
    return centre + direction, centre - rng.uniform(0.5, 2.0, count)[:, None] * direction


def window_points(seed: int, window, n: int = 5000) -> np.ndarray:
    """``4 n`` points around a window: three quarters generic, a quarter exactly on its edge
    lines or corners, or one ulp either side of its left edge (where a closed test must flip).

    Examples
    --------
    >>> window_points(1, (0.0, 0.0, 1.0, 1.0), n=5).shape
    (20, 2)
    """
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = window
    generic = np.column_stack([rng.uniform(xmin - 2, xmax + 2, 3 * n),
                               rng.uniform(ymin - 2, ymax + 2, 3 * n)])
    edge = np.column_stack([rng.uniform(xmin - 1, xmax + 1, n), rng.uniform(ymin - 1, ymax + 1, n)])
    side = rng.integers(0, 6, n)
    edge[side == 0, 0], edge[side == 1, 0] = xmin, xmax
    edge[side == 2, 1], edge[side == 3, 1] = ymin, ymax
    edge[side == 4] = window_polygon(window)[rng.integers(0, 4, (side == 4).sum())]
    nudged = side == 5
    edge[nudged, 0] = np.nextafter(xmin, xmin + rng.choice([-1.0, 1.0], nudged.sum()))
    return np.concatenate([generic, edge])


def convex_polygons(seed: int, count: int, window) -> list[np.ndarray]:
    """Convex polygons: 3 to 24 points at sorted random angles on random rotated ellipses,
    centred up to 2 units beyond the window.

    Examples
    --------
    >>> [len(p) >= 3 for p in convex_polygons(1, 2, (0.0, 0.0, 1.0, 1.0))]
    [True, True]
    """
    return _drawn(_ellipse_polygon, seed, count, window)


def _drawn(make, seed: int, count: int, window) -> list[np.ndarray]:
    """``count`` polygons ``make(rng, window)``, one after the other from one generator seeded
    with ``seed``."""
    rng = np.random.default_rng(seed)
    return [make(rng, window) for _ in range(count)]


def _centre_around(rng, window, margin: float) -> np.ndarray:
    """A uniform point of the window grown by ``margin`` on every side."""
    xmin, ymin, xmax, ymax = window
    return rng.uniform([xmin - margin, ymin - margin], [xmax + margin, ymax + margin])


def _ellipse_polygon(rng, window) -> np.ndarray:
    k = int(rng.integers(3, 25))
    angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    radii = rng.uniform(0.2, 3.0, 2)
    rotation = rng.uniform(0, np.pi)
    centre = _centre_around(rng, window, 2)
    local = np.column_stack([radii[0] * np.cos(angles), radii[1] * np.sin(angles)])
    c, s = np.cos(rotation), np.sin(rotation)
    return centre + local @ np.array([[c, s], [-s, c]])


def star_polygons(seed: int, count: int, window) -> list[np.ndarray]:
    """Simple, mostly concave polygons of 5 to 29 vertices: sorted angles with random radii
    (star-shaped), centred up to 1 unit beyond the window.

    Examples
    --------
    >>> [len(p) >= 5 for p in star_polygons(1, 2, (0.0, 0.0, 1.0, 1.0))]
    [True, True]
    """
    return _drawn(_star_polygon, seed, count, window)


def _star_polygon(rng, window) -> np.ndarray:
    k = int(rng.integers(5, 30))
    # Jittered even angles: consecutive gaps stay below pi, so the polygon is simple.
    angles = (np.arange(k) + rng.uniform(0, 0.9, k)) * (2 * np.pi / k)
    radii = rng.uniform(0.3, 4.0) * rng.uniform(0.15, 1.0, k)
    return _centre_around(rng, window, 1) + radii[:, None] * np.column_stack([np.cos(angles),
                                                                             np.sin(angles)])


def grid_polygons(is_valid, seed: int, count: int, window) -> list[np.ndarray]:
    """Simple star-shaped polygons with vertices on the grid of step 1/4 that holds the window's
    edges: many vertices and whole edges lie exactly on the window's boundary lines and corners.

    Parameters
    ----------
    is_valid : callable
        ``is_valid(vertices) -> bool``, the oracle's validity (shapely's ``is_valid``): only
        valid polygons of positive area are kept.
    seed, count, window
        As :func:`star_polygons`, of which up to ``4 count`` are drawn and rounded to the grid.

    Notes
    -----
    Consecutive repeated vertices are merged after rounding.

    Examples
    --------
    >>> found = grid_polygons(lambda v: True, 1, 2, (0.0, 0.0, 1.0, 1.0))
    >>> [bool(np.all(p * 4 == np.round(p * 4))) for p in found]
    [True, True]
    """
    polygons = []
    for vertices in star_polygons(seed, 4 * count, window):
        grid = np.round(vertices * 4) / 4
        grid = grid[np.any(grid != np.roll(grid, 1, axis=0), axis=1)]
        if len(grid) >= 3 and is_valid(grid) and polygon_area_simple(grid) > 0:
            polygons.append(grid)
        if len(polygons) == count:
            break
    return polygons


def box_segments(seed: int, count: int, box):
    """``count`` 3D segments ``(p0, p1)`` around a box ``(xmin, ymin, zmin, xmax, ymax, zmax)``,
    an eighth of each kind.

    Notes
    -----
    Kinds: generic (ends anywhere around the box), inside, beyond one face, through a corner,
    ending on a face, lying in a face plane, zero-length (inside, around, on a face), parallel
    to an axis (some in a face plane).

    Examples
    --------
    >>> p0, p1 = box_segments(1, 16, (0, 0, 0, 1, 1, 1))
    >>> p0.shape, p1.shape
    ((16, 3), (16, 3))
    """
    rng = np.random.default_rng(seed)
    lo, hi = np.array(box[:3]), np.array(box[3:])
    size = hi - lo
    n = count // 8

    def around(k):
        return rng.uniform(lo - size, hi + size, (k, 3))

    def inside(k):
        return rng.uniform(lo, hi, (k, 3))

    def on_face(points):
        axis, upper = rng.integers(0, 3, len(points)), rng.random(len(points)) < 0.5
        points[np.arange(len(points)), axis] = np.where(upper, hi[axis], lo[axis])
        return points, axis, upper

    beyond_axis = rng.integers(0, 3, n)
    shift = np.zeros((n, 3))
    shift[np.arange(n), beyond_axis] = 1.5 * size[beyond_axis] * rng.choice([-1, 1], n)
    beyond = inside(n) + shift
    corners = np.where(rng.random((n, 3)) < 0.5, lo, hi)
    direction = rng.normal(size=(n, 3))
    face_end, _, _ = on_face(inside(n))
    plane_a, axis, upper = on_face(inside(n))
    plane_b = around(n)
    plane_b[np.arange(n), axis] = plane_a[np.arange(n), axis]
    zero = np.concatenate([inside(n // 3), around(n // 3), on_face(inside(n - 2 * (n // 3)))[0]])
    parallel_a = around(n)
    keep_axis = rng.integers(0, 3, n)
    parallel_b = parallel_a.copy()
    parallel_b[np.arange(n), keep_axis] = rng.uniform((lo - size)[keep_axis],
                                                      (hi + size)[keep_axis])
    on_plane = rng.random(n) < 0.25                      # some run along a face plane
    other = (keep_axis + 1) % 3
    parallel_a[on_plane, other[on_plane]] = lo[other[on_plane]]
    parallel_b[on_plane, other[on_plane]] = lo[other[on_plane]]
    generic = count - 7 * n
    p0 = np.concatenate([around(generic), inside(n), beyond, corners - direction, around(n),
                         plane_a, zero, parallel_a])
    p1 = np.concatenate([around(generic), inside(n), beyond + rng.normal(scale=0.3, size=(n, 3)),
                         corners + direction, face_end, plane_b, zero, parallel_b])
    return p0, p1
