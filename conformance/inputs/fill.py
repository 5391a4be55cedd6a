"""The seeded inputs of the polygon-filling cases (FILL-01..06): polygons of three kinds
(convex, star, self-intersecting; integer or not), points sampled in and around a polygon, and
the flood-fill images (mazes, nested rings). The contract of every generator:
:mod:`conformance.inputs`.
"""
from __future__ import annotations

import numpy as np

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
