"""AA-02's adaptive sampler over its options, judged by its definition against shapely, and
AA-04's area sampling at widths other than 1.

The adaptive case of ``antialiasing.py`` runs one setting (3 x 3 a cell, refined once, tolerance
0), so a bug in another depth, grid or tolerance passes it. This case runs the sampler over its
options on the star scene and checks, with shapely's geometry and none of the reference's
predicates, what the definition says of any setting (``adaptive_pattern``'s docstring):

- every cell is sampled by a regular ``initial x initial`` grid and the leaves tile each pixel
  (their weights, the leaf's share of the pixel, sum to 1);
- a cell was split only where its samples disagreed by more than ``tolerance``, and a leaf above
  the deepest level agrees within it (samples inside or on the polygon by shapely);
- the estimate is exact wherever a leaf's square misses the polygon's boundary, so a pixel's
  error is at most the area of its leaves that the boundary meets (shapely's exact areas).
"""
from __future__ import annotations

import numpy as np

from conformance.inputs.antialiasing import float_segments, star_polygon
from conformance.judging.criteria import AtMost, Exact
from conformance.judging.measurement import Measurement
from conformance.registry import case
from reference_impl.raster.antialias import adaptive_pattern, estimate_coverage, polygon_scene
from reference_impl.raster.antialiased_lines import line_aa_area

SHAPE = (32, 32)
STAR = star_polygon()
# (initial, levels, tolerance): a one-sample grid (never split), no refinement, deep ones on 2x2
# to 4x4 grids, and tolerances at which a 0/1 scene still splits (0.5) and never does (1.0).
OPTIONS = ((1, 2, 0.0), (2, 0, 0.0), (2, 3, 0.0), (3, 2, 0.0), (4, 1, 0.0), (2, 2, 0.5),
           (3, 1, 1.0))
# Rounding of the weights' sums and of the estimate against exact areas: sums of at most a few
# thousand terms below 1, about 1e-15; 1e-12 leaves a thousand times that.
ROUNDING = 1e-12


def _leaves(samples, side: int):
    """Per sample: the leaf's (row, col, depth, i, j) key, its corner (x, y) and side."""
    size = side * np.sqrt(samples.weight)
    depth = np.rint(np.log(1 / size) / np.log(side)).astype(int) if side > 1 else \
        np.zeros(len(size), int)
    i = np.floor((samples.x - samples.cc) / size).astype(int)
    j = np.floor((samples.y - samples.rr) / size).astype(int)
    keys = np.stack([samples.rr, samples.cc, depth, i, j], axis=1)
    return keys, samples.cc + i * size, samples.rr + j * size, size


def _closed_inside(oracle, x, y) -> np.ndarray:
    points = np.stack([np.ravel(x), np.ravel(y)], axis=1)
    return (oracle.point_in_polygon(points, STAR) | oracle.on_boundary(points, STAR)).astype(float)


def _grid_spread(oracle, x0, y0, size, side: int) -> np.ndarray:
    """max - min of the closed inside test over each cell's regular side x side grid."""
    if len(x0) == 0:
        return np.zeros(0)
    offsets = (np.arange(side) + 0.5) / side
    ox, oy = (a.ravel() for a in np.meshgrid(offsets, offsets))
    values = _closed_inside(oracle, x0[:, None] + ox * size[:, None],
                            y0[:, None] + oy * size[:, None]).reshape(len(x0), -1)
    return np.ptp(values, axis=1)


def _check(oracle, initial: int, levels: int, tolerance: float, exact) -> dict[str, int]:
    scene = polygon_scene(STAR)
    samples = adaptive_pattern(scene, SHAPE, initial=initial, levels=levels, tolerance=tolerance)
    keys, x0, y0, size = _leaves(samples, initial)
    unique, first, counts = np.unique(keys, axis=0, return_index=True, return_counts=True)
    broken = {"grid": int(np.sum(counts != initial * initial))}
    weights = np.zeros(SHAPE)
    np.add.at(weights, (samples.rr, samples.cc), samples.weight)
    broken["weights"] = int(np.sum(np.abs(weights - 1) > ROUNDING))
    depth = unique[:, 2]
    lx, ly, ls = x0[first], y0[first], size[first]
    spread = _grid_spread(oracle, lx, ly, ls, initial)
    broken["leaf_disagrees"] = int(np.sum((spread > tolerance) & (depth < levels)))
    child = depth >= 1
    parent_size = ls[child] * initial           # the parent's index: the leaf's, // initial
    px = unique[child, 1] + unique[child, 3] // initial * parent_size
    py = unique[child, 0] + unique[child, 4] // initial * parent_size
    parents = np.unique(np.stack([px, py, parent_size], axis=1), axis=0)
    broken["split_agreed"] = int(np.sum(
        _grid_spread(oracle, parents[:, 0], parents[:, 1], parents[:, 2], initial) <= tolerance))
    meets = oracle.boundary_meets_boxes(STAR, np.stack([lx, ly, lx + ls, ly + ls], axis=1))
    bound = np.zeros(SHAPE)
    np.add.at(bound, (unique[meets, 0], unique[meets, 1]), ls[meets] ** 2)
    error = np.abs(estimate_coverage(scene, samples, SHAPE) - exact)
    broken["error_above_bound"] = int(np.sum(error > bound + ROUNDING))
    broken["samples"] = len(samples.x)
    return broken


@case("AA-02", scene=f"7-point star on 32x32, adaptive sampling with {len(OPTIONS)} settings of "
      "initial (1..4), levels (0..3) and tolerance (0, 0.5, 1)", oracle="shapely",
      metric="definition_violations", criterion=Exact(0),
      covers=("pattern-adaptive", "adaptive-options"))
def adaptive_options_against_geometry(oracle) -> Measurement:
    """The adaptive sampler at every option setting against its definition (module docstring):
    ``definition_violations`` counts cells of a wrong grid, pixels whose weights do not sum to
    1, leaves that disagree above the deepest level, splits of cells that agreed, and pixels
    whose error exceeds the area of their leaves the boundary meets."""
    exact = oracle.cell_areas(STAR, SHAPE, 1)
    metrics: dict[str, float] = {}
    total = 0
    for initial, levels, tolerance in OPTIONS:
        broken = _check(oracle, initial, levels, tolerance, exact)
        label = f"i{initial}_l{levels}_t{tolerance:g}"
        for key, value in broken.items():
            metrics[f"{label}.{key}"] = float(value)
        total += sum(v for k, v in broken.items() if k != "samples")
    metrics["definition_violations"] = float(total)
    return Measurement(metrics, {}, {"seed": None, "options": [list(o) for o in OPTIONS]}, {},
                       f"{total} violations of the definition over {len(OPTIONS)} settings")


# AA-04 at other widths: thin (0.1, 0.5) and thick (2, 3.7) bands, whose corners reach two and
# three pixels away from the axis (a width-1 band meets at most the pixels next to its axis).
WIDTHS = (0.1, 0.5, 2.0, 3.7)
WIDTH_SEED, N_WIDTH_SEGMENTS = 41, 60
# Both sides compute the same areas in double precision (the width-1 case measures 8e-15); 1e-9
# is the precision the shapely adapter claims, as for that case.
WIDTH_BOUND = 1e-9


@case("AA-04", scene=f"{N_WIDTH_SEGMENTS} random float segments in 48x48 (seed {WIDTH_SEED}) "
      f"at widths {', '.join(map(str, WIDTHS))}", oracle="shapely", metric="error.max",
      criterion=AtMost(WIDTH_BOUND), covers=("width-other", "random-segments"))
def area_sampling_widths_against_shapely(oracle) -> Measurement:
    """Unweighted area sampling of bands of other widths vs shapely's exact areas (flat caps):
    ``error.max`` is the largest |coverage - exact area| over every pixel and width."""
    shape = (48, 48)
    worst = {width: 0.0 for width in WIDTHS}
    for segment in float_segments(WIDTH_SEED, N_WIDTH_SEGMENTS, 5.0, 42.0):
        r0, c0, r1, c1 = segment
        for width in WIDTHS:
            rr, cc, val = line_aa_area(r0, c0, r1, c1, width=width)
            ours = np.zeros(shape)
            keep = (rr >= 0) & (rr < shape[0]) & (cc >= 0) & (cc < shape[1])
            np.add.at(ours, (rr[keep], cc[keep]), val[keep])
            exact = oracle.line_coverage((c0 + 0.5, r0 + 0.5), (c1 + 0.5, r1 + 0.5), shape, width)
            worst[width] = max(worst[width], float(np.abs(ours - exact).max()))
    return Measurement({"error.max": max(worst.values()),
                        **{f"error.max_width_{w:g}": v for w, v in worst.items()}}, {},
                       {"seed": WIDTH_SEED, "widths": list(WIDTHS)}, {},
                       f"max |coverage - exact area| {max(worst.values()):.3g} over "
                       f"{len(WIDTHS)} widths")
