"""Conformance of antialiasing (AA-01..AA-06) against scikit-image and shapely.

Two kinds of comparison:

- Same definition, so equality up to rounding: box filter vs ``downscale_local_mean``, Gaussian
  kernel vs ``skimage.filters.gaussian`` + decimation, unweighted line coverage vs shapely's
  exact areas (AA-04), the analytic cone integral vs a midpoint rule over shapely's exact cell
  areas (AA-05, second order, so its bound comes from the quadrature error), the cone filter
  (AA-03, on the grid and on scattered samples) vs the same weights from GEOS distances.
- Estimators of a coverage, judged by their error against shapely's exact coverage of the same
  polygon (the sampling patterns of AA-02 and Voronoi weighting of AA-03). Their thresholds come
  from theory where there is one (uniform random sampling: E|error| <= sqrt(a(1-a)/n) per pixel,
  jittering: n^(1/4) times better) and from measurement otherwise, each with its number below.
- Different definitions (AA-05 weighted vs unweighted area, AA-06 Gupta-Sproull vs skimage's
  ``line_aa``, which follows Zingl's "plotLineAA", intensity 1 - D over two pixels a step): a
  known divergence whose measured size is bounded on both sides (a gap that vanishes fails too).

An error bound alone would let a pattern that is not what the course names pass when its error
happens to stay low, so each pattern's definition is checked on its samples as well: one
jittered sample per stratum with independent offsets, no two Poisson samples closer than r, the
adaptive pattern's cost, Voronoi cells that tile the pixel, and at Bresenham's exact midpoint
ties the Gupta-Sproull triple centred where the course's ``e > 0`` puts it
(:mod:`conformance.rules.antialiasing`).

The polygon scene is a 7-point star (inner radius 6.1, outer 14.3) on a 32 x 32 image with
non-integer vertices, so that no edge lies on a pixel border
(:func:`conformance.inputs.antialiasing.star_polygon`). "Edge pixels" are those whose
exact coverage is strictly between 0 and 1: elsewhere every estimator is exact (checked, and
reported as ``error.off_edge_max``).
"""
from __future__ import annotations

from collections.abc import Callable
from functools import partial

import numpy as np

from conformance.inputs.antialiasing import float_segments, line_drawings, star_polygon
from conformance.judging.criteria import AtLeast, AtMost, Exact, KnownDivergence, Within
from conformance.judging.measurement import Measurement
from conformance.judging.metrics import ssim
from conformance.judging.refusals import refusals_missed
from conformance.registry import case
from conformance.reporting.images import signed_to_rgb
from conformance.rules.antialiasing import (
    gupta_sproull_tie_violations,
    jitter_statistics,
    min_sample_distance,
    opencv_sigma,
)
from reference_impl.raster.antialias import (
    downsample,
    downsample_simple,
    estimate_coverage,
    filter_kernel,
    polygon_scene,
    render_supersampled,
    sample_pattern,
    sample_weights,
    uniform_pattern,
    voronoi_weights,
)
from reference_impl.raster.antialiased_lines import (
    line_aa_area,
    line_aa_area_simple,
    line_aa_weighted,
)
from reference_impl.raster.gupta_sproull import line_gupta_sproull

SHAPE = (32, 32)
PATTERN_SEED = 0          # random patterns; measured numbers below are for this seed
SEGMENT_SEED = 7          # AA-04 random segments
WEIGHTED_SEED = 5         # AA-05 segments for the quadrature check
LINES_SEED = 11           # AA-05 / AA-06 line drawings


STAR = star_polygon()


def _exact_coverage(oracle, vertices, shape=SHAPE) -> np.ndarray:
    """shapely's exact area of the polygon in every pixel square [c, c+1] x [r, r+1]."""
    rows, cols = shape
    return np.array([[oracle.clip_polygon_area(vertices, (c, r, c + 1, r + 1))
                      for c in range(cols)] for r in range(rows)])


# A pixel fully inside or outside the star must be estimated exactly (every sample agrees), so
# any error off the edge pixels beyond rounding is a wrong sample position or weight.
OFF_EDGE = {"error.off_edge_max": AtMost(1e-9)}


def _coverage_measurement(estimate, exact, metrics=None, details=None) -> Measurement:
    """The coverage errors (mean over edge pixels: ``error.edge_mean``, and off the edge:
    ``error.off_edge_max``); images: estimate, exact, difference."""
    edge = (exact > 1e-12) & (exact < 1 - 1e-12)
    error = np.abs(estimate - exact)
    value = float(error[edge].mean())
    metrics = dict(metrics or {})
    metrics.update({"error.edge_mean": value, "error.all_mean": float(error.mean()),
                    "error.max": float(error.max()),
                    "error.off_edge_max": float(error[~edge].max(initial=0.0)),
                    "edge_pixels": int(edge.sum())})
    images = {"estimate": estimate, "exact (shapely)": exact,
              "estimate - exact": signed_to_rgb(estimate - exact, scale=0.25)}
    return Measurement(metrics, {}, dict(details or {}), images,
                       f"mean |error| {value:.4g} over {int(edge.sum())} edge pixels, "
                       f"{metrics['error.off_edge_max']:.3g} at most elsewhere")


# ----------------------------------------------------------------------------------------------
# AA-01 / AA-03 box and Gaussian against scikit-image: same definition, equal up to rounding
# ----------------------------------------------------------------------------------------------
@case("AA-01", scene="7-point star on 32x32, supersampled x3, x5, x7, box filter",
      oracle="skimage", metric="max_abs", criterion=AtMost(1e-12),
      covers=("factor-3-5-7", "filter-box"))
def box_supersampling_against_downscale_local_mean(oracle) -> Measurement:
    """Box filter of the k x k samples of each pixel vs skimage.transform.downscale_local_mean.

    Both are the mean of the same k^2 samples; only the summation order differs (measured
    3.3e-16 at most), so 1e-12 allows rounding and nothing else.
    """
    scene = polygon_scene(STAR)
    metrics = {}
    for k in (3, 5, 7):
        high = render_supersampled(scene, SHAPE, k)
        difference = np.abs(downsample(high, k, filter_kernel("box", k))
                            - oracle.downscale_local_mean(high, k))
        metrics[f"x{k}.max_abs"] = float(difference.max())
    metrics["max_abs"] = max(metrics.values())
    return Measurement(metrics, {}, {"factors": [3, 5, 7]},
                       {"x3 box": downsample(render_supersampled(scene, SHAPE, 3), 3)},
                       f"max |reference - downscale_local_mean| {metrics['max_abs']:.3g} over "
                       f"x3, x5, x7")


GAUSSIAN_CASES = ((3, 3), (5, 5), (7, 7), (3, 5), (3, 7), (5, 7), (5, 3), (7, 3), (7, 5))


@case("AA-03", scene="7-point star on 32x32, supersampled x3/x5/x7, Gaussian 3x3, 5x5, 7x7",
      oracle="skimage", metric="max_abs", criterion=AtMost(1e-12),
      expect={"simple.max_abs": AtMost(1e-12)},
      covers=("kernel-sizes", "filter-gaussian", "kernel-beyond-pixel-simple"))
def gaussian_filter_against_skimage_gaussian(oracle) -> Measurement:
    """Gaussian kernel (size s, sigma in samples) vs skimage.filters.gaussian + decimation.

    Matching parameters: skimage's radius is ``int(truncate * sigma + 0.5)``, so
    ``truncate = (s - 1) / 2 / sigma`` gives the reference's s x s support; both normalise the
    sampled Gaussian to sum 1 (separable in skimage, 2D here); ``mode="nearest"`` is the
    reference's edge padding (used when s > k); decimation keeps the sample at each pixel
    centre, index ``k // 2 + k * r`` (odd k). sigma = OpenCV's rule (0.8, 1.1, 1.4), written
    here from OpenCV's documentation and given to skimage, while the reference's kernel uses its
    own default. Measured 2.2e-16 at most: 1e-12 allows rounding only (a sigma off by 1 % gives
    ~1e-4). Where the kernel is wider than k, the pixel loop ``downsample_simple`` is judged the
    same way (measured 2.2e-16 too).
    """
    scene = polygon_scene(STAR)
    metrics = {}
    for k, size in GAUSSIAN_CASES:
        high = render_supersampled(scene, SHAPE, k)
        sigma = opencv_sigma(size)
        ours = downsample(high, k, filter_kernel("gaussian", k, size=size))
        theirs = oracle.gaussian(high, sigma, truncate=(size - 1) / 2 / sigma,
                                 mode="nearest")[k // 2::k, k // 2::k]
        metrics[f"x{k}.{size}x{size}.max_abs"] = float(np.abs(ours - theirs).max())
        if size > k:        # the pixel loop too, where the kernel reaches beyond the pixel
            metrics[f"simple.x{k}.{size}x{size}.max_abs"] = float(np.abs(
                downsample_simple(high, k, filter_kernel("gaussian", k, size=size))
                - theirs).max())
    metrics["simple.max_abs"] = max(v for key, v in metrics.items() if key.startswith("simple."))
    metrics["max_abs"] = max(v for key, v in metrics.items() if not key.startswith("simple."))
    return Measurement(metrics, {}, {"(k, size)": [list(c) for c in GAUSSIAN_CASES],
                                     "sigma": {s: opencv_sigma(s) for s in (3, 5, 7)}},
                       {"x5 gaussian 5x5": downsample(render_supersampled(scene, SHAPE, 5), 5,
                                                      filter_kernel("gaussian", 5))},
                       f"max |reference - gaussian then decimation| {metrics['max_abs']:.3g} "
                       f"over {len(GAUSSIAN_CASES)} (k, size) pairs")


# ----------------------------------------------------------------------------------------------
# AA-03 cone filter against the same weights computed from shapely's geometry
# ----------------------------------------------------------------------------------------------
CONE_CASES = ((3, 3), (5, 5), (7, 7), (3, 5), (5, 7))


def _cone_of_cells(oracle, areas, k: int, size: int) -> np.ndarray:
    """The cone-filtered pixel values of a k x supersampled image of cell coverages, computed
    from geometry: for each pixel, the size x size cells centred on it, each weighted by
    ``1 - d / R`` with d the GEOS distance from the cell's centre to the pixel's centre and R
    the distance from the pixel's centre to a corner of the footprint (size/k pixels a side),
    normalised by the sum of the weights. Cells beyond the image are empty (the star stays
    1.9 px from the border, beyond every footprint)."""
    rows, cols = areas.shape[0] // k, areas.shape[1] // k
    m = (size - k) // 2
    padded = np.pad(areas, m)
    r, c, i, j = np.meshgrid(np.arange(rows), np.arange(cols), np.arange(size), np.arange(size),
                             indexing="ij")
    cell_row, cell_col = r * k - m + i, c * k - m + j              # cell index in the image
    centres = np.stack([(cell_col + 0.5) / k, (cell_row + 0.5) / k], -1).reshape(-1, 2)
    pixel = np.stack([c + 0.5, r + 0.5], -1).reshape(-1, 2)
    corner = pixel + size / (2 * k)
    weight = 1 - oracle.distances(centres, pixel) / oracle.distances(corner, pixel)
    weight = weight.reshape(r.shape)
    values = padded[cell_row + m, cell_col + m]
    return (weight * values).sum(axis=(2, 3)) / weight.sum(axis=(2, 3))


def _cone_of_samples(oracle, samples, sigma: float | None = None) -> np.ndarray:
    """The cone-weighted coverage of scattered samples from geometry: each sample inside the
    star (GEOS) weighted by ``max(1 - d / R, 0)``, d its distance to its pixel's centre and R
    the distance from the centre to the pixel's corner, normalised per pixel; with ``sigma``,
    weighted by the Gaussian ``exp(-d^2 / (2 sigma^2))`` instead."""
    points = np.stack([samples.x, samples.y], 1)
    centre = np.stack([samples.cc + 0.5, samples.rr + 0.5], 1)
    inside = (oracle.point_in_polygon(points, STAR) | oracle.on_boundary(points, STAR))
    d = oracle.distances(points, centre)
    weight = (np.maximum(1 - d / oracle.distances(centre + 0.5, centre), 0.0) if sigma is None
              else np.exp(-d ** 2 / (2 * sigma ** 2)))
    flat = samples.rr * SHAPE[1] + samples.cc
    total = np.bincount(flat, weights=weight * inside, minlength=SHAPE[0] * SHAPE[1])
    norm = np.bincount(flat, weights=weight, minlength=SHAPE[0] * SHAPE[1])
    return (total / norm).reshape(SHAPE)


# sample_weights' Gaussian at its default sigma (0.3 px), below and above a pixel.
SAMPLE_SIGMAS = (0.3, 0.7, 1.5)


@case("AA-03", scene="7-point star on 32x32, cells of 1/k px (k = 3, 5, 7) with shapely's "
                     "exact areas, cone filter 3x3 to 7x7; 16 uniform samples a pixel "
                     f"(seed {PATTERN_SEED}), cone and Gaussian weights (sigma "
                     f"{', '.join(map(str, SAMPLE_SIGMAS))})",
      oracle="shapely", metric="max_abs", criterion=AtMost(1e-12),
      expect={"sigma.refusals_missed": Exact(0)},
      covers=("kernel-sizes", "filter-cone", "samples-gaussian"))
def cone_filter_against_geometry(oracle) -> Measurement:
    """The cone filter of ``filter_kernel`` (samples on the k x k grid, footprint size/k
    pixels) and of ``sample_weights`` (scattered samples, radius the pixel's half-diagonal;
    and its Gaussian, at three sigmas) against the same definition computed from geometry
    (:func:`_cone_of_cells`, :func:`_cone_of_samples`): distances by GEOS, inside-ness by
    GEOS, no offset or radius of the reference's code.

    The grid filter is given the cells' exact coverages (shapely) as its supersampled image,
    so that both sides weight the same numbers: measured 7.8e-16 at most, and
    1e-12 allows rounding only. A cone radius R/sqrt(2) (the half side for the half diagonal)
    changes the x5 5x5 result by 0.17; unnormalised x5 weights sum to 11.7.
    """
    metrics, images = {}, {}
    for k, size in CONE_CASES:
        areas = oracle.cell_areas(STAR, SHAPE, k) * k * k          # coverage of each cell
        ours = downsample(areas, k, filter_kernel("cone", k, size=size))
        theirs = _cone_of_cells(oracle, areas, k, size)
        metrics[f"grid.x{k}.{size}x{size}.max_abs"] = float(np.abs(ours - theirs).max())
        if (k, size) == (5, 5):
            images["x5 cone 5x5"] = ours
    samples = uniform_pattern(SHAPE, 16, seed=PATTERN_SEED)
    ours = estimate_coverage(polygon_scene(STAR), samples, SHAPE,
                             sample_weights(samples, "cone"))
    theirs = _cone_of_samples(oracle, samples)
    metrics["samples.max_abs"] = float(np.abs(ours - theirs).max())
    images["uniform x16 cone"] = ours
    for sigma in SAMPLE_SIGMAS:
        ours = estimate_coverage(polygon_scene(STAR), samples, SHAPE,
                                 sample_weights(samples, "gaussian", sigma))
        theirs = _cone_of_samples(oracle, samples, sigma)
        metrics[f"samples.gaussian.{sigma}.max_abs"] = float(np.abs(ours - theirs).max())
    # sigma's domain is > 0: zero, negative and non-finite ones are refused, by both filters
    refused: list[tuple[Callable, tuple]] = [
        (sample_weights, (samples, "gaussian", bad)) for bad in (0.0, -0.3, np.nan)]
    refused += [(filter_kernel, ("gaussian", 3, 3, bad)) for bad in (0.0, -1.0, np.inf)]
    missed = float(refusals_missed(refused))
    metrics["max_abs"] = max(metrics.values())
    metrics["sigma.refusals_missed"] = missed
    return Measurement(metrics, {}, {"(k, size)": [list(c) for c in CONE_CASES],
                                     "seed": PATTERN_SEED}, images,
                       f"max |reference cone - geometric cone| {metrics['max_abs']:.3g} over "
                       f"{len(CONE_CASES)} grid filters and 16 uniform samples a pixel")


# ----------------------------------------------------------------------------------------------
# AA-01 / AA-02 / AA-03 estimators against shapely's exact coverage
# ----------------------------------------------------------------------------------------------
# Regular x3/x5/x7 errors measured 0.0338, 0.0162, 0.0090 (about k^-1.8, between the k^-1 of a
# worst-case edge and the k^-2 of a random one). 0.0105 is 16 % above the x7 value: the same
# grid shifted by half a sub-pixel measures 0.048, a cone filter over the x7 block 0.032.
REGULAR_X7_BOUND = 0.0105
# The error must fall with k at least as fast as k^-1 (a worst-case edge, one sub-pixel row
# misjudged): x5/x3 <= 3/5 and x7/x5 <= 5/7. Measured 0.479 and 0.556.


@case("AA-01", scene="7-point star on 32x32, regular supersampling x3, x5, x7 + box filter",
      oracle="shapely", metric="error.edge_mean", criterion=AtMost(REGULAR_X7_BOUND),
      expect={**OFF_EDGE, "error_ratio.x5_over_x3": AtMost(3 / 5),
              "error_ratio.x7_over_x5": AtMost(5 / 7)},
      covers=("factor-3-5-7", "filter-box"))
def supersampling_against_exact_coverage(oracle) -> Measurement:
    """Supersampled coverage vs the exact area of the star in each pixel; error must fall with k.

    ``error.edge_mean`` is the mean |error| over edge pixels at x7.
    """
    scene = polygon_scene(STAR)
    exact = _exact_coverage(oracle, STAR)
    edge = (exact > 1e-12) & (exact < 1 - 1e-12)
    errors, estimates = {}, {}
    for k in (3, 5, 7):
        estimates[k] = downsample(render_supersampled(scene, SHAPE, k), k)
        errors[k] = float(np.abs(estimates[k] - exact)[edge].mean())
    measured = _coverage_measurement(estimates[7], exact,
                                     {**{f"x{k}.edge_mean": e for k, e in errors.items()},
                                      "error_ratio.x5_over_x3": errors[5] / errors[3],
                                      "error_ratio.x7_over_x5": errors[7] / errors[5]})
    measured.images["x3 estimate - exact"] = signed_to_rgb(estimates[3] - exact, scale=0.25)
    return measured


# The polygon scene's other kinds, beside the star (non-convex, crossing itself): a triangle, the
# fewest vertices a polygon has, and a convex pentagon, vertices off the pixel grid. Measured at
# x7: edge mean 0.0058 (triangle) and 0.0070 (pentagon), both under the star's REGULAR_X7_BOUND;
# off the edge exact (2.2e-16).
POLYGON_KINDS = {"triangle": ((3.3, 2.1), (28.7, 9.4), (11.2, 29.6)),
                 "convex pentagon": ((4.2, 16.0), (12.5, 3.7), (27.1, 6.3), (29.4, 21.8),
                                     (14.6, 28.9))}


@case("AA-01", scene="a triangle and a convex pentagon on 32x32, regular supersampling x3, x5, "
                     "x7 + box filter",
      oracle="shapely", metric="error.edge_mean", criterion=AtMost(REGULAR_X7_BOUND),
      expect=OFF_EDGE, covers=("factor-3-5-7", "filter-box", "polygon-kinds"))
def supersampling_polygon_kinds_against_exact_coverage(oracle) -> Measurement:
    """Supersampled coverage of a triangle and of a convex pentagon vs their exact areas in each
    pixel: ``error.edge_mean`` the larger of the two edge means at x7, ``error.off_edge_max``
    the largest error off the edges at any k."""
    metrics: dict[str, float] = {}
    images = {}
    for name, vertices in POLYGON_KINDS.items():
        scene, exact = polygon_scene(vertices), _exact_coverage(oracle, vertices)
        edge = (exact > 1e-12) & (exact < 1 - 1e-12)
        for k in (3, 5, 7):
            error = np.abs(downsample(render_supersampled(scene, SHAPE, k), k) - exact)
            metrics[f"{name}.x{k}.edge_mean"] = float(error[edge].mean())
            metrics[f"{name}.x{k}.off_edge_max"] = float(error[~edge].max(initial=0.0))
        images[f"{name} x7"] = downsample(render_supersampled(scene, SHAPE, 7), 7)
    metrics["error.edge_mean"] = max(v for k, v in metrics.items() if k.endswith("x7.edge_mean"))
    metrics["error.off_edge_max"] = max(v for k, v in metrics.items()
                                        if k.endswith("off_edge_max"))
    return Measurement(metrics, {}, {"polygons": {k: list(v) for k, v in POLYGON_KINDS.items()}},
                       images, f"x7 edge mean at most {metrics['error.edge_mean']:.3g}, off the "
                               f"edges {metrics['error.off_edge_max']:.3g}")


# Thresholds per pattern, 16 samples a pixel (Poisson: ~11), seed PATTERN_SEED; "seeds 0-4" are
# the same case measured with seeds 0 to 4 to see the spread:
# - uniform: E|e| <= sqrt(E e^2) = sqrt(a (1 - a) / n) per pixel; over this star's edge pixels
#   sqrt(mean a(1-a) / 16) = 0.0906 (recomputed as theory.rms_bound). Measured 0.0644
#   (0.063-0.075 over seeds 0-4).
UNIFORM_BOUND = 0.0906
# - jittered: one sample per stratum of 1/n; only the ~sqrt(n) strata an edge crosses are
#   uncertain, so the error is n^(1/4) = 2 times smaller: bound 0.0906 / 2. Measured 0.0364
#   (0.033-0.037 over seeds 0-4).
JITTERED_BOUND = 0.0453
# - regular 4x4: deterministic, measured 0.0217; 0.025 leaves 15 % (the grid at the sub-square
#   corners instead of their centres measures 0.086).
REGULAR_BOUND = 0.025
# - Poisson disk r = 0.2 (11.1 samples a pixel, dart throwing, 40 darts a pixel): measured 0.0504
#   (0.046-0.056 over seeds 0-4), between jittered and the uniform bound for n = 11 (0.109);
#   0.061 = the worst seed + 10 %.
POISSON_BOUND = 0.061
# - adaptive 3x3, refined once to 9x9 where the samples disagree (16.3 samples a pixel on
#   average): measured 0.0135, below the regular 4x4's 0.0217 at the same cost; its largest
#   errors are star tips that no coarse sample sees. 0.017 = measured + 25 %.
ADAPTIVE_BOUND = 0.017
# - Voronoi-weighted uniform (AA-03): measured 0.0434 (0.042-0.049 over seeds 0-4) against
#   0.0644 unweighted on the same samples; 0.054 = the worst seed + 10 %.
VORONOI_BOUND = 0.054


def _theory(exact, n):
    edge = (exact > 1e-12) & (exact < 1 - 1e-12)
    return float(np.sqrt(np.mean((exact * (1 - exact))[edge]) / n))


@case("AA-02", scene="7-point star on 32x32, regular 4x4 samples a pixel, box",
      oracle="shapely", metric="error.edge_mean", criterion=AtMost(REGULAR_BOUND),
      expect=OFF_EDGE,
      covers=("pattern-regular", "pattern-by-name"))
def regular_pattern_against_exact_coverage(oracle) -> Measurement:
    """Regular 4x4 grid (centres of the sub-squares) vs exact coverage."""
    exact = _exact_coverage(oracle, STAR)
    estimate = estimate_coverage(polygon_scene(STAR), sample_pattern("regular", SHAPE, 16),
                                 SHAPE)
    return _coverage_measurement(estimate, exact, {"samples_per_pixel": 16.0})


@case("AA-02", scene=f"7-point star on 32x32, 16 uniform random samples a pixel (seed "
      f"{PATTERN_SEED})", oracle="shapely", metric="error.edge_mean",
      criterion=AtMost(UNIFORM_BOUND), expect=OFF_EDGE,
      covers=("pattern-uniform", "pattern-by-name"))
def uniform_pattern_against_exact_coverage(oracle) -> Measurement:
    """Uniform random samples vs exact coverage; bound sqrt(a(1-a)/n) from the binomial."""
    exact = _exact_coverage(oracle, STAR)
    estimate = estimate_coverage(polygon_scene(STAR),
                                 sample_pattern("uniform", SHAPE, 16, PATTERN_SEED), SHAPE)
    return _coverage_measurement(estimate, exact, {"samples_per_pixel": 16.0,
                                                   "theory.rms_bound": _theory(exact, 16)},
                                 {"seed": PATTERN_SEED})


# Independent offsets: with 16,384 samples the correlation of two independent uniforms has a
# standard deviation of 1/128 = 0.0078; measured 0.0103. 0.05 is six standard deviations.
JITTER_CORRELATION_BOUND = 0.05


@case("AA-02", scene=f"7-point star on 32x32, jittered 4x4 samples a pixel (seed "
      f"{PATTERN_SEED})", oracle="shapely", metric="error.edge_mean",
      criterion=AtMost(JITTERED_BOUND),
      expect={**OFF_EDGE, "strata_violations": Exact(0),
              "jitter_correlation": AtMost(JITTER_CORRELATION_BOUND)},
      covers=("pattern-jittered", "pattern-by-name"))
def jittered_pattern_against_exact_coverage(oracle) -> Measurement:
    """Jittered (stratified) samples vs exact coverage; n^(1/4) better than uniform."""
    exact = _exact_coverage(oracle, STAR)
    samples = sample_pattern("jittered", SHAPE, 16, PATTERN_SEED)
    estimate = estimate_coverage(polygon_scene(STAR), samples, SHAPE)
    return _coverage_measurement(estimate, exact,
                                 {"samples_per_pixel": 16.0,
                                  "theory.rms_bound": _theory(exact, 16) / 16 ** 0.25,
                                  **jitter_statistics(samples, 4, SHAPE)},
                                 {"seed": PATTERN_SEED})


# The Poisson disk's definition: no two samples of the image closer than r = 0.2 (measured
# 0.2000014 at the closest pair, across or within pixels).
@case("AA-02", scene=f"7-point star on 32x32, Poisson disk r=0.2 (seed {PATTERN_SEED})",
      oracle="shapely", metric="error.edge_mean", criterion=AtMost(POISSON_BOUND),
      expect={**OFF_EDGE, "min_sample_distance": AtLeast(0.2)},
      covers=("pattern-poisson", "pattern-by-name"))
def poisson_pattern_against_exact_coverage(oracle) -> Measurement:
    """Poisson disk (dart throwing, min distance 0.2 px across pixels) vs exact coverage."""
    exact = _exact_coverage(oracle, STAR)
    samples = sample_pattern("poisson", SHAPE, seed=PATTERN_SEED, min_distance=0.2)
    estimate = estimate_coverage(polygon_scene(STAR), samples, SHAPE)
    per_pixel = len(samples.x) / (SHAPE[0] * SHAPE[1])
    return _coverage_measurement(estimate, exact,
                                 {"samples_per_pixel": per_pixel,
                                  "theory.uniform_rms_bound": _theory(exact, per_pixel),
                                  "min_sample_distance": min_sample_distance(samples, SHAPE)},
                                 {"seed": PATTERN_SEED, "min_distance": 0.2})


# Adaptive sampling's point is its cost: measured 16.31 samples a pixel (9 everywhere, 81 where
# the coarse samples disagree), against 81 for refining everywhere. 17 = measured + 4 %.
ADAPTIVE_SAMPLES_BOUND = 17.0


@case("AA-02", scene="7-point star on 32x32, adaptive: 3x3 a pixel, refined once to 9x9",
      oracle="shapely", metric="error.edge_mean", criterion=AtMost(ADAPTIVE_BOUND),
      expect={**OFF_EDGE, "samples_per_pixel": AtMost(ADAPTIVE_SAMPLES_BOUND)},
      covers=("pattern-adaptive", "pattern-by-name"))
def adaptive_pattern_against_exact_coverage(oracle) -> Measurement:
    """Adaptive sampling (refine where the coarse samples disagree) vs exact coverage."""
    exact = _exact_coverage(oracle, STAR)
    scene = polygon_scene(STAR)
    samples = sample_pattern("adaptive", SHAPE, scene=scene, initial=3, levels=1)
    estimate = estimate_coverage(scene, samples, SHAPE)
    return _coverage_measurement(estimate, exact,
                                 {"samples_per_pixel": len(samples.x) / (SHAPE[0] * SHAPE[1])},
                                 {"initial": 3, "levels": 1})


# The Voronoi cells of a pixel's samples tile it (areas sum to 1 up to rounding), and weighting
# by them must beat equal weights on the same samples: weighted / unweighted error measured
# 0.674 (0.0434 / 0.0644); below 1 is the property the course states.
@case("AA-03", scene=f"7-point star on 32x32, 16 uniform samples a pixel (seed {PATTERN_SEED}) "
      "weighted by their Voronoi cell areas", oracle="shapely", metric="error.edge_mean",
      criterion=AtMost(VORONOI_BOUND),
      expect={**OFF_EDGE, "cell_area_sum.max_dev": AtMost(1e-9),
              "weighted_over_unweighted": AtMost(1.0)},
      covers=("filter-voronoi",))
def voronoi_weighting_against_exact_coverage(oracle) -> Measurement:
    """Weighted Monte Carlo (exact Voronoi cell areas) vs exact coverage; beats equal weights."""
    exact = _exact_coverage(oracle, STAR)
    scene = polygon_scene(STAR)
    samples = uniform_pattern(SHAPE, 16, PATTERN_SEED)
    weights = voronoi_weights(samples)
    unweighted = estimate_coverage(scene, samples, SHAPE)
    edge = (exact > 1e-12) & (exact < 1 - 1e-12)
    unweighted_error = float(np.abs(unweighted - exact)[edge].mean())
    measured = _coverage_measurement(
        estimate_coverage(scene, samples, SHAPE, weights), exact,
        {"unweighted.edge_mean": unweighted_error,
         "cell_area_sum.max_dev": float(np.abs(np.bincount(
             samples.rr * SHAPE[1] + samples.cc, weights) - 1).max())},
        {"seed": PATTERN_SEED})
    measured.metrics["weighted_over_unweighted"] = (measured.metrics["error.edge_mean"]
                                                    / unweighted_error)
    return measured


# ----------------------------------------------------------------------------------------------
# AA-04 unweighted area sampling: exact
# ----------------------------------------------------------------------------------------------
def _scatter(shape, rr, cc, val, combine=np.maximum):
    image = np.zeros(shape)
    keep = (rr >= 0) & (rr < shape[0]) & (cc >= 0) & (cc < shape[1])
    combine.at(image, (rr[keep], cc[keep]), val[keep])
    return image


def _shapely_line(oracle, segment, shape, width=1.0):
    """shapely's exact coverage of ``segment = (r0, c0, r1, c1)``; the reference's point (r, c)
    is shapely's (c + 0.5, r + 0.5)."""
    r0, c0, r1, c1 = segment
    return oracle.line_coverage((c0 + 0.5, r0 + 0.5), (c1 + 0.5, r1 + 0.5), shape, width)


def _last_worst(values) -> int:
    """The index of the last largest of ``values``, a NaN counting as the largest: a segment
    whose error is NaN is the worst one, never skipped by a comparison that NaN makes False.

    >>> _last_worst([1.0, 3.0, 2.0, 3.0]), _last_worst([1.0, float("nan"), 3.0])
    (3, 1)
    """
    backwards = np.asarray(values, float)[::-1]
    return len(backwards) - 1 - int(np.argmax(backwards))   # argmax stops at the first NaN


# The course form loops over pixels in Python: the first 20 segments
# (every kind of the 200, every 10th being axis-aligned or diagonal) judge it.
COURSE_FORM_SEGMENTS = 20


@case("AA-04", scene=f"200 random float segments in 48x48 (seed {SEGMENT_SEED}), width 1; "
      "every 10th horizontal, vertical or 45 degrees", oracle="shapely",
      metric="error.max", criterion=AtMost(1e-9),
      expect={"course_form.error.max": AtMost(1e-9)},
      covers=("random-segments", "axis-aligned", "diagonal", "course-form"))
def area_sampling_against_shapely(oracle) -> Measurement:
    """Exact pixel coverage of a width-1 band (flat caps) vs shapely's intersection areas; the
    course's pixel-by-pixel form (``line_aa_area_simple``, the specification beside the
    vectorised one) on the first :data:`COURSE_FORM_SEGMENTS` segments too.

    Both compute the same areas in double precision; measured 8e-15 at most. 1e-9 is the
    precision the oracle's own docstring claims.
    """
    shape = (48, 48)
    means: list[float] = []
    maxima: list[float] = []
    pairs: list[tuple[np.ndarray, np.ndarray, tuple]] = []     # (ours, exact, segment)
    for segment in float_segments(SEGMENT_SEED, 200, 3.0, 44.0):
        ours = _scatter(shape, *line_aa_area(*segment))
        exact = _shapely_line(oracle, segment, shape)
        error = np.abs(ours - exact)
        means.append(float(error[(ours > 0) | (exact > 0)].mean()))
        maxima.append(float(error.max()))
        pairs.append((ours, exact, segment))
    course_form = max(float(np.abs(_scatter(shape, *line_aa_area_simple(*segment))
                                   - exact).max())
                      for _, exact, segment in pairs[:COURSE_FORM_SEGMENTS])
    worst_index = _last_worst(maxima)
    worst = maxima[worst_index]
    ours, exact, segment = pairs[worst_index]
    return Measurement({"error.max": worst, "error.mean": float(np.mean(means)),
                        "course_form.error.max": course_form}, {},
                       {"seed": SEGMENT_SEED, "segments": 200, "worst_segment": list(segment)},
                       {"worst segment": ours,
                        "difference x1e12": signed_to_rgb((ours - exact) * 1e12, scale=1.0)},
                       f"max |coverage - exact area| {worst:.3g} over 200 segments")


# ----------------------------------------------------------------------------------------------
# AA-05 weighted area sampling
# ----------------------------------------------------------------------------------------------
# The analytic cone integral vs a midpoint rule over cells of 1/F pixel whose band areas are
# shapely's exact ones. Measured max error 9.4e-3 (F=4), 2.2e-3 (F=8), 5.0e-4 (F=16): second
# order, as a midpoint rule on a Lipschitz weight with exact cell areas is. At F=16 the bound
# 1e-3 is twice the measured error and half the F=8 one: a wrong normalisation (1 instead of
# pi/3) or a missing wedge term is off by > 1e-2.
QUADRATURE_FACTOR = 16
WEIGHTED_BOUND = 1e-3


@case("AA-05", scene=f"8 random float segments in 16x16 (seed {WEIGHTED_SEED}), cone filter "
      "of radius 1", oracle="shapely", metric="error.max", criterion=AtMost(WEIGHTED_BOUND),
      expect={"missing_pixels.max": AtMost(WEIGHTED_BOUND)},
      covers=("random-segments",))
def weighted_sampling_against_quadrature(oracle) -> Measurement:
    """AA-05's closed form against its definition integrated numerically over shapely's areas.

    ``error.max`` over the pixels the reference returns; ``missing_pixels.max``, the largest
    quadrature value of a pixel of the 16 x 16 grid that it does not return (a pixel whose disk
    the band meets must be there).
    """
    shape, factor = (16, 16), QUADRATURE_FACTOR
    rng = np.random.default_rng(WEIGHTED_SEED)
    centres = (np.arange(shape[0] * factor) + 0.5) / factor
    x, y = np.meshgrid(centres, centres)
    worst, count, missing = 0.0, 0, 0.0
    for r0, c0, r1, c1 in (tuple(rng.uniform(4, 12, 4)) for _ in range(8)):
        rr, cc, val = line_aa_weighted(r0, c0, r1, c1)
        cells = oracle.line_coverage(((c0 + 0.5) * factor, (r0 + 0.5) * factor),
                                     ((c1 + 0.5) * factor, (r1 + 0.5) * factor),
                                     (shape[0] * factor, shape[1] * factor), width=factor)
        cells /= factor ** 2                                   # areas in pixels^2
        for r, c, v in zip(rr, cc, val):
            weight = np.maximum(1 - np.hypot(x - (c + 0.5), y - (r + 0.5)), 0)
            worst = max(worst, abs(float(np.sum(weight * cells)) / (np.pi / 3) - float(v)))
            count += 1
        missing = max(missing, _largest_missing(cells, set(zip(rr.tolist(), cc.tolist())),
                                                shape, factor, x, y))
    return Measurement({"error.max": worst, "pixels": count, "missing_pixels.max": missing}, {},
                       {"seed": WEIGHTED_SEED, "cells_per_pixel_side": factor}, {},
                       f"max |analytic - midpoint rule on exact areas| {worst:.3g} over {count} "
                       f"pixels")


def _largest_missing(cells, returned, shape, factor, x, y) -> float:
    """The largest cone-weighted coverage (midpoint rule over ``cells``) of a pixel of ``shape``
    that is not in ``returned``; only the cells within the pixel's unit disk are summed."""
    largest = 0.0
    for r in range(shape[0]):
        for c in range(shape[1]):
            if (r, c) in returned:
                continue
            rows = slice(max(int((r - 0.5) * factor), 0), int(np.ceil((r + 1.5) * factor)))
            cols = slice(max(int((c - 0.5) * factor), 0), int(np.ceil((c + 1.5) * factor)))
            weight = np.maximum(1 - np.hypot(x[rows, cols] - (c + 0.5), y[rows, cols] - (r + 0.5)),
                                0)
            largest = max(largest, float(np.sum(weight * cells[rows, cols])) / (np.pi / 3))
    return largest


def _per_line_error(draw, exact_of, segments, shape):
    """Mean over segments of the mean |value - exact| over the pixels either side lights."""
    errors = []
    for segment in segments:
        ours, exact = _scatter(shape, *draw(*segment)), exact_of(segment)
        errors.append(float(np.abs(ours - exact)[(ours > 0) | (exact > 0)].mean()))
    return float(np.mean(errors))


# Weighted and unweighted area differ by definition (a pixel centred on the line: 0.780 vs 1;
# its neighbour at distance 1: 0.110 vs 0). Measured mean |difference| 0.0492943213 per line.
# The gap must not vanish (a weighted sampling that returned the plain area measures 0) nor
# move: the value is deterministic (seeded lines, closed-form cone integrals and GEOS areas;
# the same to the last digit on every run), its rounding about 1e-16 (a mean of ~2,000 terms
# of size 1e-1), so the band is the measured value +-1e-9 (DIVERGENCE_MARGIN), which leaves
# other machines' libm and SIMD rounding 10^6 times their size. AA-05's exact case is
# ``weighted_sampling_against_quadrature``.
DIVERGENCE_MARGIN = 1e-9
WEIGHTED_VS_AREA_MEASURED = 0.049294321300348
WEIGHTED_VS_AREA_LOWER = WEIGHTED_VS_AREA_MEASURED - DIVERGENCE_MARGIN
WEIGHTED_VS_AREA_BOUND = WEIGHTED_VS_AREA_MEASURED + DIVERGENCE_MARGIN


WEIGHTED_REASON = ("weighted area sampling (cone over a radius-1 disk) is a different quantity "
                   "from the unweighted area: a pixel on the line gets 0.78, its neighbours 0.11")


@case("AA-05", scene=f"24 random integer segments in 64x64 (seed {LINES_SEED})",
      oracle="shapely", metric="mean_abs_difference",
      criterion=KnownDivergence(WEIGHTED_VS_AREA_LOWER, WEIGHTED_VS_AREA_BOUND, WEIGHTED_REASON),
      covers=("random-segments",))
def weighted_sampling_against_exact_area(oracle) -> Measurement:
    """Cone-weighted coverage vs shapely's unweighted area: different quantities, measured gap.

    ``mean_abs_difference`` is the mean over lines of the mean |weighted - exact area| over the
    pixels either side lights.
    """
    shape = (64, 64)
    segments = line_drawings(LINES_SEED)
    value = _per_line_error(line_aa_weighted,
                            lambda s: _shapely_line(oracle, s, shape), segments, shape)
    weighted = np.zeros(shape)
    exact = np.zeros(shape)
    for segment in segments:
        weighted = np.maximum(weighted, _scatter(shape, *line_aa_weighted(*segment)))
        exact = np.maximum(exact, _shapely_line(oracle, segment, shape))
    return Measurement({"mean_abs_difference": value,
                        "max_abs_difference": float(np.abs(weighted - exact).max())}, {},
                       {"seed": LINES_SEED, "segments": len(segments)},
                       {"weighted": weighted, "exact area": exact,
                        "weighted - exact": signed_to_rgb(weighted - exact)},
                       f"mean |weighted - exact unweighted area| per line {value:.4f}")


# ----------------------------------------------------------------------------------------------
# AA-06 Gupta-Sproull
# ----------------------------------------------------------------------------------------------
# SSIM (skimage's parameters of docs/conventions.md) of 24 lines drawn by Gupta-Sproull
# (Gaussian of the distance) against skimage.draw.line_aa: measured 0.99191558240 (cone
# filter: 0.9752). Broken variants measured: vertical instead of perpendicular distance 0.9755,
# centre pixel only 0.882, Gaussian sigma 0.5 instead of 0.399 0.968; the two filters light 3
# and 2 pixels a step, so SSIM 1 (identical drawings) means the reference no longer follows
# Gupta-Sproull. The value is deterministic (seeded lines, the same to the last digit on every
# run): the band is the measured value +-DIVERGENCE_MARGIN (see AA-05's above). The algorithm
# itself is judged exactly by conformance/cases/exact_definitions.py.
GUPTA_SPROULL_SSIM_MEASURED = 0.99191558240294
GUPTA_SPROULL_SSIM_BOUND = GUPTA_SPROULL_SSIM_MEASURED - DIVERGENCE_MARGIN
GUPTA_SPROULL_SSIM_UPPER = GUPTA_SPROULL_SSIM_MEASURED + DIVERGENCE_MARGIN
# The size of the difference itself: mean |Gupta-Sproull - line_aa| over the pixels either side
# lights, measured 0.0466028624103, +-DIVERGENCE_MARGIN.
GUPTA_SPROULL_LINE_AA_DIFFERENCE = (0.046602862410255 - DIVERGENCE_MARGIN,
                                    0.046602862410255 + DIVERGENCE_MARGIN)
GUPTA_SPROULL_REASON = ("Gupta-Sproull lights 3 pixels a step with exp(-D^2 / (2 sigma^2)), "
                        "sigma = 1/sqrt(2 pi); line_aa (Zingl) lights 2 with 1 - D")


# Segments with exact midpoint ties (even major, odd minor extent; one a direction of the eight
# octants): the course's Bresenham keeps the nearer pixel there (e > 0), so the lit triple at a
# tie step is centred on it: offsets near - 1, near, near + 1, never near + 2.
TIE_SEGMENTS = [(32, 32, 32 + dr, 32 + dc) for dr, dc in
                ((30, 7), (7, 30), (-30, 7), (-7, 30), (30, -7), (7, -30), (-30, -7), (-7, -30),
                 (12, 5), (-20, 9), (26, -3), (-4, -1))]


@case("AA-06", scene=f"24 random integer segments in 64x64 (seed {LINES_SEED}), max-combined",
      oracle="skimage", metric="ssim.gaussian_vs_line_aa",
      criterion=KnownDivergence(GUPTA_SPROULL_SSIM_BOUND, GUPTA_SPROULL_SSIM_UPPER,
                                GUPTA_SPROULL_REASON),
      expect={"mean_abs_difference": Within(*GUPTA_SPROULL_LINE_AA_DIFFERENCE),
              "tie_steps_against_convention": Exact(0)},
      covers=("random-segments", "midpoint-tie", "filter-gaussian"))
def gupta_sproull_against_line_aa(oracle) -> Measurement:
    """Gupta-Sproull vs skimage's line_aa (Zingl): distance filters that differ by design.

    Metrics also give each one's mean |error| per line against the exact unweighted area, taken
    from the reference's AA-04 (equal to shapely's to 1e-14, see that case).
    """
    shape = (64, 64)
    segments = line_drawings(LINES_SEED)

    def drawing(draw):
        image = np.zeros(shape)
        for segment in segments:
            image = np.maximum(image, _scatter(shape, *draw(*segment)))
        return image
    gaussian, skimage_aa = drawing(line_gupta_sproull), drawing(oracle.line_aa)
    cone = drawing(partial(line_gupta_sproull, filter="cone"))
    area = drawing(line_aa_area)
    value = ssim(gaussian, skimage_aa)

    def exact_of(segment):
        return _scatter(shape, *line_aa_area(*segment))
    lit = (gaussian > 0) | (skimage_aa > 0)
    ties, against = gupta_sproull_tie_violations(segments + TIE_SEGMENTS)
    metrics = {"ssim.gaussian_vs_line_aa": value, "ssim.cone_vs_line_aa": ssim(cone, skimage_aa),
               "ssim.gaussian_vs_exact_area": ssim(gaussian, area),
               "ssim.line_aa_vs_exact_area": ssim(skimage_aa, area),
               "mean_abs_difference": float(np.abs(gaussian - skimage_aa)[lit].mean()),
               "tie_steps": float(ties), "tie_steps_against_convention": float(against),
               "error.gaussian_vs_exact_area": _per_line_error(line_gupta_sproull, exact_of,
                                                               segments, shape),
               "error.line_aa_vs_exact_area": _per_line_error(oracle.line_aa, exact_of,
                                                              segments, shape)}
    return Measurement(metrics, {}, {"seed": LINES_SEED, "segments": len(segments)},
                       {"gupta-sproull": gaussian, "skimage line_aa": skimage_aa,
                        "gupta-sproull - line_aa": signed_to_rgb(gaussian - skimage_aa)},
                       f"SSIM {value:.4f} against line_aa "
                       f"({metrics['ssim.cone_vs_line_aa']:.4f} with the cone filter); mean "
                       f"|difference| {metrics['mean_abs_difference']:.4f} over the pixels "
                       f"either side lights")


# Mean |Gupta-Sproull - exact area| per line, measured 0.0513474137 (Gaussian) and 0.0677
# (cone); skimage's line_aa gives 0.0389 on the same lines. Deterministic as the others: the
# measured value +-DIVERGENCE_MARGIN.
GUPTA_SPROULL_AREA_MEASURED = 0.051347413665733
GUPTA_SPROULL_AREA_BOUND = GUPTA_SPROULL_AREA_MEASURED + DIVERGENCE_MARGIN
GUPTA_SPROULL_AREA_LOWER = GUPTA_SPROULL_AREA_MEASURED - DIVERGENCE_MARGIN


@case("AA-06", scene=f"24 random integer segments in 64x64 (seed {LINES_SEED})",
      oracle="shapely", metric="error.gaussian",
      criterion=KnownDivergence(GUPTA_SPROULL_AREA_LOWER, GUPTA_SPROULL_AREA_BOUND,
                                "intensity from the distance to the axis, not from the covered "
                                "area"),
      covers=("random-segments", "filter-gaussian"))
def gupta_sproull_against_exact_area(oracle) -> Measurement:
    """Gupta-Sproull (a distance filter) vs shapely's exact area: a measured, bounded gap.

    ``error.gaussian`` is the mean over lines of the mean |Gupta-Sproull - exact area| over the
    pixels either side lights.
    """
    shape = (64, 64)
    segments = line_drawings(LINES_SEED)

    def exact_of(segment):
        return _shapely_line(oracle, segment, shape)
    value = _per_line_error(line_gupta_sproull, exact_of, segments, shape)
    cone = _per_line_error(partial(line_gupta_sproull, filter="cone"), exact_of, segments, shape)
    return Measurement({"error.gaussian": value, "error.cone": cone}, {},
                       {"seed": LINES_SEED, "segments": len(segments)}, {},
                       f"mean |Gupta-Sproull - exact area| per line {value:.4f} (cone filter "
                       f"{cone:.4f})")
