"""AA-02 sampling patterns: regular, random uniform, jittered, Poisson disk and adaptive.

Each returns :class:`~reference_impl.raster.antialias.samples.PixelSamples`; :func:`sample_pattern`
dispatches on the pattern's name.
"""
from __future__ import annotations

from typing import cast

import numpy as np

from reference_impl.errors import InvalidInputError, finite_scalar, integer_scalar
from reference_impl.raster.antialias._checks import (
    check_budget,
    choice,
    image_shape,
    positive_int,
    seeded_rng,
)
from reference_impl.raster.antialias.samples import PixelSamples
from reference_impl.raster.antialias.scenes import Scene, evaluate

PATTERNS = ("regular", "uniform", "jittered", "poisson", "adaptive")


def _grid_side(n, name: str = "n") -> int:
    n = positive_int(n, name)
    side = int(round(np.sqrt(n)))
    if side * side != n:
        raise InvalidInputError(f"{name}: expected a perfect square (m x m grid), got {n}")
    return side


def _per_pixel(shape, offsets_x, offsets_y) -> PixelSamples:
    """Samples from offsets (rows, cols, n) inside each pixel, with equal weights."""
    rows, cols = shape
    n = offsets_x.shape[-1]
    grid_r, grid_c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    rr = np.repeat(grid_r[..., None], n, axis=2).ravel().astype(np.intp)
    cc = np.repeat(grid_c[..., None], n, axis=2).ravel().astype(np.intp)
    x = cc + np.broadcast_to(offsets_x, (rows, cols, n)).ravel()
    y = rr + np.broadcast_to(offsets_y, (rows, cols, n)).ravel()
    return PixelSamples(rr, cc, x, y, np.full(rr.shape, 1.0 / n))


def regular_pattern(shape, n: int) -> PixelSamples:
    """Regular m x m grid (n = m^2) at the centres of the sub-squares of every pixel.

    The same positions as :func:`render_supersampled` with k = m.

    >>> s = regular_pattern((1, 1), 4)
    >>> s.x, s.y
    (array([0.25, 0.75, 0.25, 0.75]), array([0.25, 0.25, 0.75, 0.75]))
    """
    rows, cols = image_shape(shape)
    side = _grid_side(n)
    check_budget(rows * cols * n, "n")
    centres = (np.arange(side) + 0.5) / side
    ox, oy = np.meshgrid(centres, centres)
    return _per_pixel((rows, cols), ox.ravel(), oy.ravel())


def uniform_pattern(shape, n: int, seed: int) -> PixelSamples:
    """n independent uniform samples in every pixel (the course's "aléatoire uniforme").

    >>> s = uniform_pattern((2, 3), 5, seed=1)
    >>> len(s.x), bool(np.all((s.x >= s.cc) & (s.x < s.cc + 1)))
    (30, True)
    """
    rows, cols = image_shape(shape)
    n = positive_int(n, "n")
    check_budget(rows * cols * n, "n")
    rng = seeded_rng(seed)
    offsets = rng.random((2, rows, cols, n))
    return _per_pixel((rows, cols), offsets[0], offsets[1])


def jittered_pattern(shape, n: int, seed: int) -> PixelSamples:
    """Jittering: the regular m x m grid, each sample moved uniformly inside its own stratum.

    >>> s = jittered_pattern((1, 1), 4, seed=0)
    >>> np.floor(s.x * 2).tolist(), np.floor(s.y * 2).tolist()
    ([0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0])
    """
    rows, cols = image_shape(shape)
    side = _grid_side(n)
    check_budget(rows * cols * n, "n")
    rng = seeded_rng(seed)
    cx, cy = np.meshgrid(np.arange(side), np.arange(side))
    jitter = rng.random((2, rows, cols, n))
    return _per_pixel((rows, cols), (cx.ravel() + jitter[0]) / side,
                      (cy.ravel() + jitter[1]) / side)


def poisson_disk_pattern(shape, min_distance: float, seed: int, attempts: int = 40) -> PixelSamples:
    """Poisson disk samples by dart throwing: no two samples closer than ``min_distance``.

    Parameters
    ----------
    shape : (int, int)
        Image (rows, cols).
    min_distance : float
        Minimum distance between any two samples of the whole image, in pixels, 0.02 <= r <= 1.
    seed : int
        Seed of ``numpy.random.default_rng``.
    attempts : int
        Darts thrown at every pixel; each is kept when it is at least ``min_distance`` from
        every sample already kept, in its pixel and in the 8 neighbouring pixels.

    Returns
    -------
    PixelSamples
        A varying number of samples per pixel, equal weights within each pixel: about
        ``0.45 / r^2`` with the default 40 darts (measured 11.1 at r = 0.2, 8.0 at r = 0.25),
        towards the ``0.7 / r^2`` of a saturated dart throwing with many more. A pixel may get
        no sample when ``attempts`` is small or r close to 1.

    Notes
    -----
    The course: "chaque point est placé de façon à ce qu'il soit suffisamment loin de tous les
    points déjà acceptés". Darts are thrown round by round, one per pixel, in the four classes
    of pixels (row parity, column parity), so that pixels thrown at together are two pixels
    apart and cannot conflict (hence r <= 1); the check against the neighbours makes the
    minimum distance hold across pixel borders too.

    Examples
    --------
    >>> s = poisson_disk_pattern((2, 2), 0.3, seed=3)
    >>> d = np.hypot(s.x[:, None] - s.x, s.y[:, None] - s.y) + np.eye(len(s.x)) * 9
    >>> bool(d.min() >= 0.3)
    True
    """
    rows, cols = image_shape(shape)
    radius = finite_scalar(min_distance, "min_distance")
    if not 0.02 <= radius <= 1:
        raise InvalidInputError(f"min_distance: expected 0.02 <= r <= 1, got {min_distance!r}")
    attempts = positive_int(attempts, "attempts")
    check_budget(rows * cols * attempts, "attempts")          # one dart a pixel an attempt
    rng = seeded_rng(seed)
    # disks of radius r/2 around the samples are disjoint and lie in the square grown by r/2
    capacity = int(np.ceil((1 + radius) ** 2 / (np.pi * radius ** 2 / 4)))
    check_budget(rows * cols * capacity * 9, "min_distance")
    points = np.full((rows + 2, cols + 2, capacity, 2), np.inf)   # padded: no neighbours outside
    count = np.zeros((rows, cols), np.intp)
    for _ in range(attempts):
        for pr, pc in ((0, 0), (0, 1), (1, 0), (1, 1)):
            grid_r, grid_c = np.meshgrid(np.arange(pr, rows, 2), np.arange(pc, cols, 2),
                                         indexing="ij")
            rr, cc = grid_r.ravel(), grid_c.ravel()
            dart = np.stack([cc, rr], axis=1) + rng.random((len(rr), 2))
            near = np.concatenate([points[rr + 1 + dr, cc + 1 + dc] for dr in (-1, 0, 1)
                                   for dc in (-1, 0, 1)], axis=1)
            d2 = np.sum((near - dart[:, None, :]) ** 2, axis=2)    # empty slots are at inf
            keep = np.all(d2 >= radius * radius, axis=1) & (count[rr, cc] < capacity)
            rr, cc, dart = rr[keep], cc[keep], dart[keep]
            points[rr + 1, cc + 1, count[rr, cc]] = dart
            count[rr, cc] += 1
    slots = np.arange(capacity) < count[..., None]
    rr, cc, _ = np.nonzero(slots)
    xy = points[1:-1, 1:-1][slots]
    return PixelSamples(rr.astype(np.intp), cc.astype(np.intp), xy[:, 0], xy[:, 1],
                        1.0 / count[rr, cc])


def adaptive_pattern(scene: Scene, shape, initial: int = 2, levels: int = 3,
                     tolerance: float = 0.0) -> PixelSamples:
    """Adaptive sampling: refine the cells whose samples disagree (edges, object changes).

    Parameters
    ----------
    scene : callable
        Coverage scene; adaptive sampling needs it to decide where to refine.
    shape : (int, int)
        Image (rows, cols).
    initial : int
        Each cell is sampled by an ``initial`` x ``initial`` regular grid (default 2).
    levels : int
        Refinement levels (default 3): a cell whose samples differ by more than ``tolerance`` is
        split into ``initial`` x ``initial`` cells, each sampled afresh, up to ``levels`` times,
        so a pixel on an edge ends with up to ``initial ** (levels + 1)`` samples a side there.
    tolerance : float
        Largest spread (max - min) of a cell's values that counts as agreement.

    Returns
    -------
    PixelSamples
        Samples of the final (leaf) cells, each weighted by its share of the cell's area, so
        the weights of every pixel sum to 1. Samples of refined cells are discarded.

    Notes
    -----
    The course: "raffinement progressif de certaines zones particulières du pixel", criteria
    "on se trouve sur un contour", "passage d'un objet à un autre". Like every adaptive scheme
    it misses a feature thinner than a cell that no sample of the cell hits.

    Examples
    --------
    >>> from reference_impl.raster.antialias import polygon_scene
    >>> strip = polygon_scene([(0, 0), (0.3, 0), (0.3, 1), (0, 1)])
    >>> s = adaptive_pattern(strip, (1, 1), initial=2, levels=2)
    >>> len(s.x), float(np.sum(s.weight * strip(s.x, s.y)))
    (40, 0.25)
    """
    rows, cols = image_shape(shape)
    side = positive_int(initial, "initial")
    levels = integer_scalar(levels, "levels")
    if levels < 0:
        raise InvalidInputError(f"levels: expected an integer >= 0, got {levels!r}")
    tolerance = finite_scalar(tolerance, "tolerance")
    rr, cc = (a.ravel() for a in np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij"))
    x0, y0, size = cc.astype(float), rr.astype(float), np.ones(rr.shape)
    offsets = (np.arange(side) + 0.5) / side
    ox, oy = (a.ravel() for a in np.meshgrid(offsets, offsets))
    leaves, evaluated = [], 0
    for level in range(levels + 1):
        evaluated += len(x0) * side * side          # every level's samples are kept or refined
        check_budget(evaluated, "levels")
        x = x0[:, None] + ox * size[:, None]
        y = y0[:, None] + oy * size[:, None]
        values = evaluate(scene, x, y)
        split = np.ptp(values, axis=1) > tolerance if level < levels else np.zeros(len(x), bool)
        done = ~split
        weight = np.repeat((size[done] ** 2 / side ** 2)[:, None], side * side, axis=1)
        leaves.append((np.repeat(rr[done], side * side), np.repeat(cc[done], side * side),
                       x[done].ravel(), y[done].ravel(), weight.ravel()))
        # the children of a split cell are its sub-squares, whose corners are x0 + i * size / side
        child = size[split] / side
        x0 = (x0[split][:, None] + (ox * side - 0.5) * child[:, None]).ravel()
        y0 = (y0[split][:, None] + (oy * side - 0.5) * child[:, None]).ravel()
        rr, cc = np.repeat(rr[split], side * side), np.repeat(cc[split], side * side)
        size = np.repeat(child, side * side)
    parts = [np.concatenate(p) for p in zip(*leaves)]
    order = np.lexsort((parts[1], parts[0]))
    return PixelSamples(parts[0][order].astype(np.intp), parts[1][order].astype(np.intp),
                        *(p[order] for p in parts[2:]))


def sample_pattern(name: str, shape, n: int | None = None, seed: int = 0, *, scene=None,
                   min_distance: float | None = None, **options) -> PixelSamples:
    """AA-02 dispatcher: ``name`` in ``PATTERNS`` with that pattern's arguments.

    ``n`` (samples per pixel) serves regular, uniform and jittered; ``min_distance`` serves
    poisson; ``scene`` serves adaptive (``options`` go to the pattern function).

    >>> len(sample_pattern("jittered", (2, 2), n=9, seed=4).x)
    36
    """
    name = choice(name, "pattern", PATTERNS)
    if options and name not in ("poisson", "adaptive"):
        raise InvalidInputError(f"options: the {name} pattern takes none, got {sorted(options)}")
    # n left out (None) goes on as it is: the pattern's own check refuses it in one line, after
    # the shape's, as a direct call does.
    count = cast(int, n)
    if name == "regular":
        return regular_pattern(shape, count)
    if name == "uniform":
        return uniform_pattern(shape, count, seed)
    if name == "jittered":
        return jittered_pattern(shape, count, seed)
    if name == "poisson":
        if min_distance is None:
            raise InvalidInputError("min_distance: the poisson pattern needs a minimum distance")
        return poisson_disk_pattern(shape, min_distance, seed, **options)
    if scene is None:
        raise InvalidInputError("scene: the adaptive pattern needs the scene it refines on")
    return adaptive_pattern(scene, shape, **options)
