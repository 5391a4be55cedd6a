"""The definitions the antialiasing estimators are checked against (AA-02, AA-03, AA-06).

An error bound alone would let a sampling pattern that is not the one the course names pass
when its error happens to stay low, so each pattern's definition is checked on its samples:
one jittered sample per stratum with independent offsets (:func:`jitter_statistics`), no two
Poisson samples closer than r (:func:`min_sample_distance`), and, at Bresenham's exact midpoint
ties, the Gupta-Sproull triple centred where the course's ``e > 0`` puts it
(:func:`gupta_sproull_tie_violations`). :func:`opencv_sigma` is the Gaussian kernel's sigma rule
given to skimage, written here from OpenCV's documentation rather than taken from the reference.
"""
from __future__ import annotations

import numpy as np

from reference_impl.raster.gupta_sproull import line_gupta_sproull


def opencv_sigma(size: int) -> float:
    """OpenCV's documented sigma of a ``size``-tap Gaussian kernel (``getGaussianKernel``):
    ``0.3 * ((size - 1) / 2 - 1) + 0.8``.

    Examples
    --------
    >>> [round(opencv_sigma(s), 3) for s in (3, 5, 7)]
    [0.8, 1.1, 1.4]
    """
    return 0.3 * ((size - 1) / 2 - 1) + 0.8


def jitter_statistics(samples, side: int, shape) -> dict[str, float]:
    """The jittered pattern's definition, checked on its samples.

    Parameters
    ----------
    samples : PixelSamples
        Sample positions ``x``, ``y`` (in pixels) of an image of ``shape``.
    side : int
        Strata a pixel side (``side x side`` strata a pixel).
    shape : (rows, cols)

    Returns
    -------
    dict
        ``strata_violations``: strata with no sample or several (0 for a jittered pattern);
        ``jitter_correlation``: |Pearson correlation| of the x and y offsets within the strata
        (near 0 for independent offsets).

    Examples
    --------
    >>> from reference_impl.raster.antialias import jittered_pattern, regular_pattern
    >>> jitter_statistics(jittered_pattern((2, 2), 4, 0), 2, (2, 2))["strata_violations"]
    0.0
    >>> jitter_statistics(regular_pattern((2, 2), 4), 1, (2, 2))["strata_violations"]  # 4 each
    4.0
    """
    fx, fy = samples.x * side, samples.y * side
    stratum = (np.floor(fy).astype(np.int64) * (shape[1] * side) + np.floor(fx).astype(np.int64))
    counts = np.bincount(stratum, minlength=shape[0] * shape[1] * side * side)
    jx, jy = fx - np.floor(fx), fy - np.floor(fy)
    return {"strata_violations": float(np.sum(counts != 1)),
            "jitter_correlation": float(abs(np.corrcoef(jx, jy)[0, 1]))}


def min_sample_distance(samples, shape) -> float:
    """The smallest distance between two samples of the whole image, or 1 if it is larger.

    Parameters
    ----------
    samples : PixelSamples
        Sample positions ``x``, ``y`` and their pixels ``rr``, ``cc``, of an image of ``shape``.
    shape : (rows, cols)

    Notes
    -----
    Two samples less than a pixel apart lie in the same or neighbouring pixels, so each pixel's
    samples are compared with those of its 3 x 3 neighbourhood (slots padded with inf).

    Examples
    --------
    >>> from reference_impl.raster.antialias import regular_pattern
    >>> min_sample_distance(regular_pattern((3, 3), 4), (3, 3))
    0.5
    """
    rows, cols = shape
    flat = samples.rr * cols + samples.cc
    order = np.argsort(flat, kind="stable")
    slot = np.arange(len(flat)) - np.searchsorted(flat[order], flat[order])
    grid = np.full((rows + 2, cols + 2, int(slot.max()) + 1, 2), np.inf)
    grid[samples.rr[order] + 1, samples.cc[order] + 1, slot] = np.stack(
        [samples.x[order], samples.y[order]], axis=1)
    own = grid[1:-1, 1:-1]
    best = 1.0
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            other = grid[1 + dr:rows + 1 + dr, 1 + dc:cols + 1 + dc]
            with np.errstate(invalid="ignore"):
                d2 = np.sum((own[:, :, :, None, :] - other[:, :, None, :, :]) ** 2, axis=4)
            if dr == dc == 0:
                d2[:, :, np.arange(d2.shape[2]), np.arange(d2.shape[2])] = np.inf
            best = min(best, float(np.sqrt(np.nanmin(np.where(np.isnan(d2), np.inf, d2)))))
    return best


def gupta_sproull_tie_violations(segments) -> tuple[int, int]:
    """(tie steps, tie steps whose lit pixels are not centred on the nearer candidate).

    Parameters
    ----------
    segments : sequence of (r0, c0, r1, c1) integers
        Drawn by the reference's ``line_gupta_sproull``.

    Returns
    -------
    (int, int)

    Notes
    -----
    At step ``k`` of a segment with extents ``major >= minor``, the ideal minor offset is
    ``k minor / major``; it is a tie when that is ``near + 1/2`` exactly (``2 k minor = major
    (mod 2 major)``). The course's Bresenham keeps the nearer pixel there (``e > 0``), so the
    lit triple is offsets ``near - 1, near, near + 1``, never ``near + 2``. Offsets are counted
    from the start towards the end on both axes.

    Examples
    --------
    >>> gupta_sproull_tie_violations([(0, 0, 1, 4), (0, 0, 3, 9)])   # one tie, at (0,0)-(1,4)
    (1, 0)
    """
    ties = bad = 0
    for r0, c0, r1, c1 in segments:
        dr, dc = r1 - r0, c1 - c0
        steep = abs(dr) > abs(dc)
        major, minor = (abs(dr), abs(dc)) if steep else (abs(dc), abs(dr))
        if major == 0:
            continue
        sign_r, sign_c = (1 if dr >= 0 else -1), (1 if dc >= 0 else -1)
        rr, cc, val = line_gupta_sproull(r0, c0, r1, c1)
        k = np.where(steep, (rr - r0) * sign_r, (cc - c0) * sign_c)
        offset = np.where(steep, (cc - c0) * sign_c, (rr - r0) * sign_r)
        lit = set(zip(k[val > 0].tolist(), offset[val > 0].tolist()))
        for step in range(major + 1):
            if (2 * step * minor) % (2 * major) != major:
                continue
            ties += 1
            near = step * minor // major
            bad += (step, near + 2) in lit or (step, near - 1) not in lit
    return ties, bad
