"""The seeded inputs of the 2D cases: segments, polygons, points, images, radii.

Every generator takes its seed (and the window, box or span it draws around) as arguments and
draws from its own ``numpy.random.default_rng(seed)``, so that a case's input is a function of
the numbers its scene text names and nothing else; the seeds themselves are the case modules'
(``conformance/cases/*.py``), next to the cases that name them. Generators are grouped by the
chapter of the cases that use them: clipping (windows, boxes, far segments), filling (polygons
of three kinds, flood-fill images), antialiasing (the star scene, float segments) and lines and
circles (integer segments of seven kinds, radii pairs).

The order of the random draws is part of each generator's contract: a measured number in a
case's comment holds for exactly this sequence.
"""
from __future__ import annotations

import numpy as np

from reference_impl.geometry.polygon import polygon_area_simple


# ----------------------------------------------------------------------------------------------
# Clipping (CLIP-01..05)
# ----------------------------------------------------------------------------------------------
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


# ----------------------------------------------------------------------------------------------
# Polygon filling (FILL-01..06)
# ----------------------------------------------------------------------------------------------
POLYGON_KINDS = ("convex", "star", "self-intersecting")


def _cross(u, v) -> float:
    return float(u[0] * v[1] - u[1] * v[0])


def convex_hull(points) -> np.ndarray:
    """Counter-clockwise convex hull (Andrew's monotone chain), collinear points dropped.

    Examples
    --------
    >>> convex_hull([(0, 0), (2, 0), (1, 0), (1, 1), (2, 2), (0, 2)]).tolist()
    [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
    """
    pts = np.unique(np.asarray(points, float), axis=0)
    if len(pts) < 3:
        return pts

    def half(sequence):
        chain: list[np.ndarray] = []
        for p in sequence:
            while len(chain) >= 2 and _cross(chain[-1] - chain[-2], p - chain[-2]) <= 0:
                chain.pop()
            chain.append(p)
        return chain[:-1]
    return np.array(half(pts) + half(pts[::-1]))


def fill_polygons(seed: int, count: int, size: float):
    """``count`` polygons ``(kind, integer, vertices (x, y))``, kinds and integrality in turn.

    Parameters
    ----------
    seed, count : int
    size : float
        The image side; vertices reach 15 % beyond ``[0, size]`` on every side.

    Returns
    -------
    list of (str, bool, (N, 2) float array)

    Notes
    -----
    Kinds (:data:`POLYGON_KINDS`): convex (hull of random points), star-shaped (jittered sorted
    angles, random radii: simple and mostly concave), self-intersecting (random points in random
    order). Every second triple has its vertices rounded to integers, which puts pixel centres
    exactly on edges and vertices. Half of them are reversed (clockwise).

    Examples
    --------
    >>> [(kind, integer) for kind, integer, _ in fill_polygons(1, 4, 64)]
    [('convex', False), ('star', False), ('self-intersecting', False), ('convex', True)]
    """
    rng = np.random.default_rng(seed)
    lo, hi = -0.15 * size, 1.15 * size
    polygons = []
    for i in range(count):
        kind, integer = POLYGON_KINDS[i % 3], (i // 3) % 2 == 1
        if kind == "convex":
            raw = rng.uniform(lo, hi, (int(rng.integers(4, 20)), 2))
            vertices = convex_hull(np.round(raw) if integer else raw)
        elif kind == "star":
            k = int(rng.integers(5, 30))
            angles = (np.arange(k) + rng.uniform(0, 0.9, k)) * (2 * np.pi / k)
            radii = rng.uniform(0.1, 0.6) * size * rng.uniform(0.2, 1.0, k)
            centre = rng.uniform(0.2 * size, 0.8 * size, 2)
            vertices = centre + radii[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])
        else:
            vertices = rng.uniform(lo, hi, (int(rng.integers(4, 10)), 2))
        if integer:
            vertices = np.round(vertices)
            vertices = vertices[np.any(vertices != np.roll(vertices, 1, axis=0), axis=1)]
        if rng.random() < 0.5:
            vertices = vertices[::-1]
        polygons.append((kind, integer, np.ascontiguousarray(vertices)))
    return polygons


def sample_points(rng, vertices, count: int = 300) -> np.ndarray:
    """Random points around a polygon, its integer grid points, vertices and edge midpoints.

    ``rng`` is the caller's generator (one for all the polygons of a case): ``count`` uniform
    points in the polygon's box grown by 2, up to ``count`` of the integer points there, then
    every vertex and every edge midpoint.

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> sample_points(np.random.default_rng(1), square, count=3)[-4:].tolist()
    [[0.5, 0.0], [1.0, 0.5], [0.5, 1.0], [0.0, 0.5]]
    """
    lo, hi = vertices.min(axis=0) - 2, vertices.max(axis=0) + 2
    grid = np.stack(np.meshgrid(np.arange(np.floor(lo[0]), np.ceil(hi[0]) + 1),
                                np.arange(np.floor(lo[1]), np.ceil(hi[1]) + 1)), -1).reshape(-1, 2)
    grid = grid[rng.choice(len(grid), min(len(grid), count), replace=False)]
    midpoints = (vertices + np.roll(vertices, -1, axis=0)) / 2
    return np.concatenate([rng.uniform(lo, hi, (count, 2)), grid, vertices, midpoints])


def maze(rng, cells: int) -> np.ndarray:
    """A perfect maze (iterative depth-first carving): walls 1, corridors 0, side 2 cells + 1.

    Examples
    --------
    >>> maze(np.random.default_rng(1), 1).tolist()
    [[1, 1, 1], [1, 0, 1], [1, 1, 1]]
    """
    grid = np.ones((2 * cells + 1, 2 * cells + 1), np.int16)
    grid[1::2, 1::2] = 0
    visited = np.zeros((cells, cells), bool)
    visited[0, 0], stack = True, [(0, 0)]
    while stack:
        r, c = stack[-1]
        options = [(r + dr, c + dc) for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0))
                   if 0 <= r + dr < cells and 0 <= c + dc < cells and not visited[r + dr, c + dc]]
        if not options:
            stack.pop()
            continue
        nr, nc = options[int(rng.integers(len(options)))]
        grid[r + nr + 1, c + nc + 1] = 0             # the wall between the two cells
        visited[nr, nc] = True
        stack.append((nr, nc))
    return grid


def nested_rings(size: int) -> np.ndarray:
    """Concentric square walls (1) two pixels apart, each with one opening, on alternate sides:
    one long winding corridor (0), the deepest recursion a seed fill can meet.

    Examples
    --------
    >>> nested_rings(6).tolist()[:2]
    [[1, 1, 1, 1, 1, 1], [1, 0, 0, 0, 0, 1]]
    """
    grid = np.zeros((size, size), np.int16)
    for k in range(0, size // 2 - 1, 2):
        far = size - 1 - k
        grid[k, k:far + 1] = grid[far, k:far + 1] = 1
        grid[k:far + 1, k] = grid[k:far + 1, far] = 1
        if k:
            grid[(k, k + 1) if (k // 2) % 2 else (far, far - 1)] = 0
    return grid


def flood_images(seed: int, size: int) -> list[tuple[str, np.ndarray]]:
    """Nine named int16 test images ``size x size``: thresholded noise (4), blocky 3-level
    labels (2), a perfect maze, the maze with 5 % of its walls removed, nested rings.

    Examples
    --------
    >>> [name for name, _ in flood_images(1, 12)][-3:]
    ['perfect maze', 'maze with 5% walls removed', 'nested rings']
    """
    rng = np.random.default_rng(seed)
    images = [(f"noise p={p}", (rng.random((size, size)) < p).astype(np.int16))
              for p in (0.35, 0.45, 0.55, 0.65)]
    for flips in (0.0, 0.1):
        labels = np.kron(rng.integers(0, 3, (size // 4, size // 4)), np.ones((4, 4), np.int16))
        noise = rng.random(labels.shape) < flips
        labels[noise] = rng.integers(0, 3, int(noise.sum()))
        images.append((f"3-level blocks, {flips:.0%} flipped", labels.astype(np.int16)))
    perfect = maze(rng, (size - 1) // 2)
    holed = perfect.copy()
    holed[rng.random(holed.shape) < 0.05] = 0
    images += [("perfect maze", perfect), ("maze with 5% walls removed", holed),
               ("nested rings", nested_rings(size))]
    return images


# ----------------------------------------------------------------------------------------------
# Antialiasing (AA-01..06)
# ----------------------------------------------------------------------------------------------
def star_polygon(points: int = 7, inner: float = 6.1, outer: float = 14.3,
                 center=(16.2, 15.9), phase: float = 0.1) -> np.ndarray:
    """The star scene's vertices (x, y): ``2 * points`` vertices, alternately outer and inner.

    The defaults are the antialiasing cases' scene: non-integer vertices, so that no edge lies
    on a pixel border of the 32 x 32 image.

    Examples
    --------
    >>> star_polygon(2, 1.0, 2.0, (0.0, 0.0), 0.0).round(6).tolist()
    [[2.0, 0.0], [0.0, 1.0], [-2.0, 0.0], [-0.0, -1.0]]
    """
    angle = np.linspace(0, 2 * np.pi, 2 * points, endpoint=False) + phase
    radius = np.where(np.arange(2 * points) % 2 == 0, outer, inner)
    return np.stack([center[0] + radius * np.cos(angle), center[1] + radius * np.sin(angle)], 1)


def float_segments(seed: int, count: int, lo: float, hi: float) -> list[tuple]:
    """Float segments ``(r0, c0, r1, c1)`` with ends in ``[lo, hi]``; every 10th horizontal,
    the next vertical, the next at 45 degrees.

    Examples
    --------
    >>> r0, c0, r1, c1 = float_segments(1, 1, 0.0, 10.0)[0]
    >>> bool(r0 == r1)
    True
    """
    rng = np.random.default_rng(seed)
    segments = []
    for i in range(count):
        r0, c0, r1, c1 = rng.uniform(lo, hi, 4)
        if i % 10 == 0:
            r1 = r0
        elif i % 10 == 1:
            c1 = c0
        elif i % 10 == 2:
            r1 = r0 + abs(c1 - c0) * (1 if r0 < (lo + hi) / 2 else -1) * 0.5
            c1 = c0 + (c1 - c0) * 0.5
        segments.append((r0, c0, r1, c1))
    return segments


def line_drawings(seed: int, count: int = 24, size: int = 64) -> list[tuple[int, int, int, int]]:
    """``count`` integer segments ``(r0, c0, r1, c1)`` of positive length, ends 4 pixels or more
    inside a ``size x size`` image.

    Examples
    --------
    >>> all(4 <= v < 60 for segment in line_drawings(1, 3) for v in segment)
    True
    """
    rng = np.random.default_rng(seed)
    segments: list[tuple[int, int, int, int]] = []
    while len(segments) < count:
        r0, c0, r1, c1 = (int(v) for v in rng.integers(4, size - 4, 4))
        if (r0, c0) != (r1, c1):
            segments.append((r0, c0, r1, c1))
    return segments


# ----------------------------------------------------------------------------------------------
# Lines, circles, ellipses (LINE-01..03, CIRC-01..02)
# ----------------------------------------------------------------------------------------------
SEGMENT_KINDS = ("uniform", "shallow", "steep", "diagonal", "zero-length", "axis-aligned",
                 "forced-tie")


def line_segments(seed: int, count: int, span: int):
    """``count`` integer segments of the :data:`SEGMENT_KINDS` in turn, ends in ``[-span, span]^2``
    (a segment's end may reach ``2 span``).

    Returns
    -------
    segments : (count, 4) int64 array of (r0, c0, r1, c1)
    kinds : (count,) str array

    Notes
    -----
    uniform: both end points uniform in the span; shallow/steep: the minor extent under a
    quarter of the major one; diagonal: ``|dr| == |dc|``; zero-length; axis-aligned; forced-tie:
    even major and odd minor extent, so that the ideal segment crosses a midpoint exactly at
    half its length (other ties occur in every kind).

    Examples
    --------
    >>> segments, kinds = line_segments(1, 7, 16)
    >>> kinds.tolist()[:3], segments.shape
    (['uniform', 'shallow', 'steep'], (7, 4))
    """
    rng = np.random.default_rng(seed)
    kinds = np.array([SEGMENT_KINDS[i % len(SEGMENT_KINDS)] for i in range(count)])
    start = rng.integers(-span, span + 1, (count, 2))
    major = rng.integers(1, span + 1, count)
    minor = rng.integers(0, major + 1)                            # any slope up to 1
    quarter = np.isin(kinds, ("shallow", "steep"))
    minor[quarter] = rng.integers(0, major // 4 + 1)[quarter]
    minor[kinds == "diagonal"] = major[kinds == "diagonal"]
    minor[kinds == "axis-aligned"] = 0
    tie = kinds == "forced-tie"
    major[tie] = 2 * rng.integers(1, span // 2 + 1, tie.sum())
    minor[tie] = 2 * rng.integers(0, major[tie] // 2) + 1       # odd, below the major extent
    major[kinds == "zero-length"] = minor[kinds == "zero-length"] = 0
    along_rows = (kinds == "steep") | ((kinds != "shallow") & (rng.random(count) < 0.5))
    delta = np.where(along_rows[:, None], np.stack([major, minor], 1),
                     np.stack([minor, major], 1)) * rng.choice([-1, 1], (count, 2))
    end = np.where((kinds == "uniform")[:, None], rng.integers(-span, span + 1, (count, 2)),
                   start + delta)
    return np.concatenate([start, end], axis=1).astype(np.int64), kinds


def radii_pairs(seed: int, count: int, max_radius: int) -> np.ndarray:
    """(count, 2) ``(r_radius, c_radius)`` in ``0..max_radius``: 60 % uniform, 20 % thin (one
    radius 0..3), 10 % equal, 10 % small (both 0..6).

    Examples
    --------
    >>> pairs = radii_pairs(1, 10, 50)
    >>> bool(pairs[7, 0] == pairs[7, 1]), bool(pairs[6].max() <= 6)
    (True, True)
    """
    rng = np.random.default_rng(seed)
    pairs = rng.integers(0, max_radius + 1, (count, 2))
    kind = np.arange(count) % 10
    thin = kind >= 8
    pairs[thin, kind[thin] - 8] = rng.integers(0, 4, thin.sum())
    pairs[kind == 7, 1] = pairs[kind == 7, 0]
    pairs[kind == 6] = rng.integers(0, 7, ((kind == 6).sum(), 2))
    return pairs
