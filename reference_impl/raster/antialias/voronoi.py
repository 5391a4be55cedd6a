"""AA-03 weighted Monte Carlo: each sample weighted by the area of its Voronoi cell.
"""
from __future__ import annotations

import numpy as np

from reference_impl.geometry.polygon import clip_convex_polygon, polygon_area
from reference_impl.raster.antialias._checks import (
    check_budget,
)
from reference_impl.raster.antialias.samples import PixelSamples, as_samples


def voronoi_weights(samples: PixelSamples) -> np.ndarray:
    """AA-03 weighted Monte Carlo: the exact area of each sample's Voronoi cell in its pixel.

    Parameters
    ----------
    samples : PixelSamples
        Any pattern (the course applies it to random samples).

    Returns
    -------
    (N,) float array
        Cell areas; within each pixel they sum to 1 (the cells tile the pixel square).

    Notes
    -----
    The course: "Subdiviser l'espace (du pixel) avec un diagramme de Voronoï; pondération par
    l'aire du point échantillonné". The cell of sample s_i is the pixel square clipped by the
    half-planes ``|p - s_i| <= |p - s_j|``, i.e. ``(s_j - s_i) . p <= (|s_j|^2 - |s_i|^2) / 2``,
    for every other sample s_j of the same pixel: exact up to rounding (no estimation grid).
    Pixels with fewer samples are padded with far-away dummies whose bisectors miss the square.
    Two samples at the same position share their cell and each gets its full area.

    Examples
    --------
    >>> s = PixelSamples(np.array([0, 0]), np.array([0, 0]), np.array([0.25, 0.75]),
    ...                  np.array([0.5, 0.5]), np.array([0.5, 0.5]))
    >>> voronoi_weights(s)
    array([0.5, 0.5])
    """
    n = len(as_samples(samples).x)
    if n == 0:
        return np.zeros(0)
    pixels = np.stack([samples.rr, samples.cc], axis=1)
    pixel = np.unique(pixels, axis=0, return_inverse=True)[1].ravel()
    order = np.argsort(pixel, kind="stable")
    starts = np.searchsorted(pixel[order], np.arange(pixel.max() + 1))
    rank = np.empty(n, np.intp)
    rank[order] = np.arange(n) - starts[pixel[order]]
    width = int(rank.max()) + 1
    check_budget(n * width * 2, "samples")
    local = np.full((pixel.max() + 1, width, 2), 1e3)     # local coordinates: pixel = [0, 1]^2
    local[pixel, rank] = np.stack([samples.x - samples.cc, samples.y - samples.rr], axis=1)
    owners = local[pixel, rank]                                     # (n, 2)
    square = np.array([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
    cells, count = np.repeat(square[None], n, axis=0), np.full(n, 4)
    for shift in range(1, width):
        other = local[pixel, (rank + shift) % width]                # (n, 2)
        normal = other - owners
        offset = (np.sum(other ** 2, axis=1) - np.sum(owners ** 2, axis=1)) / 2
        cells, count = clip_convex_polygon(cells, count, normal, offset)
    return polygon_area(cells, count)
