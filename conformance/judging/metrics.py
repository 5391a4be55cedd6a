"""Comparing two renders: silhouettes, ids, depth and colour.

Every function takes arrays in the framebuffer contract (reference_impl.framebuffer) and returns
a flat dict of named numbers, so that results, reports and thresholds all use the same names.
"""
from __future__ import annotations

import contextlib
import contextvars
import os

import numpy as np

from conformance.judging.edge_bins import near_segments
from reference_impl.geometry.polygon import distance_to_segments

# Distance (in pixels) from a pixel centre to a projected edge under which the two renderers may
# legitimately disagree about coverage (dEQP's PARTIAL pixels). Mesa's llvmpipe snaps vertices
# to 1/256 of a pixel (8 sub-pixel bits) and evaluates its edge functions in fixed point, so a
# centre within one such step of an edge can fall either way. Measured on the scene suite against
# pyrender/OSMesa: every coverage mismatch lies within 0.0015 px of an edge (0.37 of a step).
EDGE_EPSILON_PX = 1.0 / 256.0
# Above this many pixel x edge pairs, near_edges tests each edge against its nearby pixels only
# (conformance.judging.edge_bins: the same answer); below it, every pixel against every edge.
BINNED_PAIRS = 1_000_000

# SSIM parameters fixed by docs/conventions.md (those of Wang et al. 2004, as skimage documents
# them).
SSIM_PARAMETERS = dict(data_range=1.0, gaussian_weights=True, sigma=1.5,
                       use_sample_covariance=False)
# FLIP parameters (Andersson et al. 2020, NVIDIA's flip-evaluator): LDR images taken as sRGB, seen
# from 0.7 m on a 0.7 m wide screen of 3840 pixels, i.e. 67 pixels per degree of visual angle:
# the paper's default observer, so that our values read like published ones. FLIP is reported
# beside SSIM (``color.flip_mean``) and judges nothing: no criterion uses it.
FLIP_PARAMETERS = {"vc": [0.7, 3840, 0.7]}
FLIP_PIXELS_PER_DEGREE = 67.0     # what flip-evaluator derives from FLIP_PARAMETERS (67.02)


def near_edges(mask: np.ndarray, edges: np.ndarray | None, epsilon: float = EDGE_EPSILON_PX):
    """Of the pixels in ``mask``, which have their centre within ``epsilon`` of an edge."""
    rows, cols = np.nonzero(mask)
    if edges is None:
        return np.zeros(len(rows), bool), rows, cols
    if len(rows) * len(edges) > BINNED_PAIRS:       # a fine mesh: each edge's nearby pixels
        found = near_segments(mask, edges[:, 0], edges[:, 1], epsilon)
        if found is not None:
            return found, rows, cols
    centres = np.stack([cols + 0.5, rows + 0.5], axis=1).astype(np.float64)
    return distance_to_segments(centres, edges[:, 0], edges[:, 1]) <= epsilon, rows, cols


def silhouette(reference: np.ndarray, oracle: np.ndarray, edges=None,
               epsilon: float = EDGE_EPSILON_PX) -> dict[str, float]:
    """Coverage masks compared: mismatches split into those on an edge and the others, and IoU."""
    mismatch = reference != oracle
    on_edge, _, _ = near_edges(mismatch, edges, epsilon)
    union = np.count_nonzero(reference | oracle)
    return {"silhouette.mismatch": int(mismatch.sum()),
            "silhouette.mismatch_on_edge": int(on_edge.sum()),
            "silhouette.mismatch_outside_edge": int((~on_edge).sum()),
            "silhouette.iou": float(np.count_nonzero(reference & oracle) / union) if union else 1.0}


def seen_nearby(ids: np.ndarray, rows: np.ndarray, cols: np.ndarray, wanted: np.ndarray):
    """Whether ``wanted[i]`` is among the ids of the 3 x 3 pixels around ``(rows[i], cols[i])``.

    >>> grid = np.array([[0, 0, 1], [0, 0, 1], [2, 2, 2]])
    >>> seen_nearby(grid, np.array([0, 0]), np.array([0, 0]), np.array([1, 2])).tolist()
    [False, False]
    >>> seen_nearby(grid, np.array([1]), np.array([1]), np.array([2])).tolist()
    [True]
    """
    padded = np.pad(ids, 1, constant_values=np.iinfo(np.int32).min)
    found = np.zeros(len(rows), bool)
    for dr in (0, 1, 2):
        for dc in (0, 1, 2):
            found |= padded[rows + dr, cols + dc] == wanted
    return found


def depth_ties(reference_ids, oracle_ids, reference_depth, oracle_depth, rows, cols,
               depth_tolerance: float):
    """Which of the pixels (rows, cols) are explained as two surfaces crossing at equal depth.

    The two visible surfaces must be at the same depth within ``depth_tolerance`` (relative),
    and each renderer's surface must show in the other's image within one pixel: where two
    surfaces interpenetrate, both are seen along the crossing line. Equal depth alone would
    excuse an object drawn under another's id (a relabelling is at the same depth everywhere).

    >>> mine, theirs, depth = np.array([[0, 1]]), np.array([[1, 0]]), np.ones((1, 2))
    >>> depth_ties(mine, theirs, depth, depth, np.array([0]), np.array([0]), 1e-6).tolist()
    [True]
    """
    both = (reference_ids[rows, cols] >= 0) & (oracle_ids[rows, cols] >= 0)
    reference_depths = np.where(both, reference_depth[rows, cols], 1.0)
    relative = np.abs(reference_depth[rows, cols] - oracle_depth[rows, cols]) / reference_depths
    crossing = (seen_nearby(reference_ids, rows, cols, oracle_ids[rows, cols])
                & seen_nearby(oracle_ids, rows, cols, reference_ids[rows, cols]))
    return both & (relative <= depth_tolerance) & crossing


def ids(reference_ids, oracle_ids, reference_depth, oracle_depth, edges=None,
        depth_tolerance: float = 1e-4, epsilon: float = EDGE_EPSILON_PX) -> dict[str, float]:
    """Visible-object ids compared where both renderers hit something.

    A disagreement is explained when the pixel centre is within ``epsilon`` of an edge, or when
    two surfaces cross there (:func:`depth_ties`: the same depth within ``depth_tolerance``,
    relative, and both surfaces seen within one pixel in both images), where which one wins is
    a rounding tie.
    """
    both = (reference_ids >= 0) & (oracle_ids >= 0)
    mismatch = both & (reference_ids != oracle_ids)
    on_edge, rows, cols = near_edges(mismatch, edges, epsilon)
    tie = ~on_edge & depth_ties(reference_ids, oracle_ids, reference_depth, oracle_depth,
                                 rows, cols, depth_tolerance)
    return {"ids.mismatch": int(mismatch.sum()), "ids.mismatch_on_edge": int(on_edge.sum()),
            "ids.mismatch_depth_tie": int(tie.sum()),
            "ids.mismatch_unexplained": int((~on_edge & ~tie).sum())}


def explained_pixels(reference_ids, oracle_ids, reference_depth, oracle_depth, edges=None,
                     depth_tolerance: float = 1e-4, epsilon: float = EDGE_EPSILON_PX):
    """Mask of the pixels where the two renders see different things for an explained reason:
    the centre lies within ``epsilon`` of an edge, or two surfaces cross there."""
    differ = reference_ids != oracle_ids
    on_edge, rows, cols = near_edges(differ, edges, epsilon)
    explained = np.zeros(differ.shape, bool)
    explained[rows, cols] = on_edge | depth_ties(reference_ids, oracle_ids, reference_depth,
                                                  oracle_depth, rows, cols, depth_tolerance)
    return explained


def depth(reference: np.ndarray, oracle: np.ndarray, same_surface=None) -> dict[str, float]:
    """Depth errors over the pixels both cover (and, if given, where both see the same object)."""
    both = np.isfinite(reference) & np.isfinite(oracle)
    if same_surface is not None:
        both &= same_surface
    if not both.any():
        return {"depth.pixels": 0, "depth.max_abs": float("nan"), "depth.max_rel": float("nan"),
                "depth.mean_abs": float("nan"), "depth.rmse": float("nan")}
    error = np.abs(reference[both].astype(np.float64) - oracle[both])
    return {"depth.pixels": int(both.sum()), "depth.max_abs": float(error.max()),
            "depth.max_rel": float((error / np.abs(reference[both])).max()),
            "depth.mean_abs": float(error.mean()),
            "depth.rmse": float(np.sqrt((error ** 2).mean()))}


# skimage's Gaussian window for sigma = 1.5 spans 11 pixels (truncate 3.5: radius 5); an image
# with a side under that has no full window, and skimage refuses it.
SSIM_WINDOW = 11


def ssim(reference: np.ndarray, oracle: np.ndarray) -> float:
    """SSIM with the explicit parameters of docs/conventions.md; images HxW or HxWx3 in [0, 1].

    An image with a side under SSIM_WINDOW pixels is one window: Wang et al.'s formula over the
    whole image, uniform weights (``single_window_ssim``).

    >>> image = np.linspace(0, 1, 48).reshape(4, 4, 3)
    >>> ssim(image, image)
    1.0
    """
    reference, oracle = np.asarray(reference, np.float64), np.asarray(oracle, np.float64)
    if min(reference.shape[:2]) < SSIM_WINDOW:
        return single_window_ssim(reference, oracle)
    from skimage.metrics import structural_similarity
    channel_axis = -1 if np.ndim(reference) == 3 else None
    return float(structural_similarity(reference, oracle, channel_axis=channel_axis,
                                       **SSIM_PARAMETERS))


def single_window_ssim(reference: np.ndarray, oracle: np.ndarray, data_range: float = 1.0):
    """SSIM of two images taken as one window (Wang et al. 2004, eq. 13), channels averaged.

    Means, variances and covariance over all the pixels of each channel (population
    statistics, as ``use_sample_covariance=False``), with C1 = (0.01 L)^2, C2 = (0.03 L)^2.

    >>> single_window_ssim(np.zeros((2, 2)), np.zeros((2, 2)))
    1.0
    """
    x = np.asarray(reference, np.float64).reshape(reference.shape[0] * reference.shape[1], -1)
    y = np.asarray(oracle, np.float64).reshape(x.shape)
    c1, c2 = (0.01 * data_range) ** 2, (0.03 * data_range) ** 2
    mx, my = x.mean(axis=0), y.mean(axis=0)
    vx, vy = x.var(axis=0), y.var(axis=0)
    cov = ((x - mx) * (y - my)).mean(axis=0)
    value = ((2 * mx * my + c1) * (2 * cov + c2)) / ((mx ** 2 + my ** 2 + c1) * (vx + vy + c2))
    return float(value.mean())


_last_flip: list = []       # (key, result): compare_renders and comparison_images ask in turn
# The metrics that judge nothing, measured for the report: off within judged_only().
REPORTED_ONLY = ("color.flip_mean", "color.ssim_raw")
_REPORTED = contextvars.ContextVar("reported_metrics", default=True)


@contextlib.contextmanager
def judged_only():
    """Within this block the metrics that judge nothing are not measured (:func:`reported`;
    :func:`flip` returns None): for a run that judges cases and makes no report, such as the
    cases under pytest, where FLIP (about 60 ms a comparison, a fifth of a 3D case's
    measurement) and the unmasked SSIM would be computed for no reader.

    >>> image = np.full((16, 16, 3), 0.5)
    >>> with judged_only():
    ...     flip(image, image) is None
    True
    """
    token = _REPORTED.set(False)
    try:
        yield
    finally:
        _REPORTED.reset(token)


def reported() -> bool:
    """Whether the metrics that judge nothing, shown in the report (FLIP, the unmasked SSIM),
    are measured here: False within :func:`judged_only`.

    >>> reported()
    True
    """
    return _REPORTED.get()


def flip(reference: np.ndarray, oracle: np.ndarray) -> tuple[float, np.ndarray] | None:
    """Mean FLIP error of two RGB images in [0, 1] and its error map (HxW, 0 to 1), or None
    when flip-evaluator is not installed (the ``report`` extra) or within :func:`judged_only`.

    FLIP estimates how different the two images look to an observer flipping between them
    (0 identical, 1 as different as black and white), with :data:`FLIP_PARAMETERS`.

    >>> image = np.full((16, 16, 3), 0.5)
    >>> flip(image, image)[0]
    0.0
    """
    # flip-evaluator runs OpenMP threads (its own libgomp, read when it loads): on this 2-core
    # machine shared with renderers, one thread took 0.2 s a 160x120 call, two 0.5 s (measured
    # under a load of 7). One, unless the user chose otherwise.
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    if not reported():
        return None
    try:
        import flip_evaluator
    except ImportError:
        return None
    reference = np.ascontiguousarray(np.clip(reference, 0, 1), np.float32)
    oracle = np.ascontiguousarray(np.clip(oracle, 0, 1), np.float32)
    key = (reference.shape, hash(reference.tobytes()), hash(oracle.tobytes()))
    if not _last_flip or _last_flip[0][0] != key:
        error_map, mean, _ = flip_evaluator.evaluate(
            reference, oracle, "LDR", applyMagma=False, parameters=dict(FLIP_PARAMETERS))
        _last_flip[:] = [(key, (float(mean), np.asarray(error_map, np.float32).reshape(
            reference.shape[:2])))]
    return _last_flip[0][1]


def color(reference: np.ndarray, oracle: np.ndarray) -> dict[str, float]:
    """SSIM, PSNR and max absolute error of two RGB images."""
    reference, oracle = reference.astype(np.float64), oracle.astype(np.float64)
    mse = float(np.mean((reference - oracle) ** 2))
    return {"color.ssim": ssim(reference, oracle),
            "color.psnr": float("inf") if mse == 0 else float(10 * np.log10(1.0 / mse)),
            "color.max_abs": float(np.abs(reference - oracle).max())}


# A pixel centre closer than this to an edge (in pixels) is not decided by float64 geometry:
# screen coordinates of a few hundred carry rounding of ~1e-13 px, so 1e-9 px leaves four orders
# of magnitude; a centre exactly on the edge (in exact rational arithmetic) is decided by the
# top-left rule instead.
GEOMETRY_UNDECIDED_PX = 1e-9


def edge_sides(point, triangle):
    """Exact signed side of ``point`` against each edge of ``triangle`` (positive inside), the
    distance in pixels, and whether each edge is a top or left one (y points down).

    Parameters
    ----------
    point : (2,) array_like
        A pixel centre (x, y).
    triangle : (3, 2) array_like
        Screen-space corners; edge k runs from corner k to corner k + 1.

    Returns
    -------
    sides : list of 3 fractions.Fraction
        The side of the point against each edge, in exact rational arithmetic: positive towards
        the third corner, 0 exactly on the edge's line.
    distances : list of 3 float
        The point's distance to each edge's line, in pixels.
    top_left : list of 3 bool
        Whether each edge is a left edge (inward normal towards +x) or a top one (horizontal,
        the inside below, y down): the edges the top-left rule keeps.

    Examples
    --------
    >>> sides, distances, top_left = edge_sides((1, 1), [(0, 0), (4, 0), (0, 4)])
    >>> [float(s) for s in sides], distances, top_left
    ([4.0, 8.0, 4.0], [1.0, 1.414213562373095, 1.0], [True, False, True])
    """
    from fractions import Fraction
    corners = [(Fraction(float(x)), Fraction(float(y))) for x, y in triangle]
    px, py = Fraction(float(point[0])), Fraction(float(point[1]))
    sides, distances, top_left = [], [], []
    for k in range(3):
        (ax, ay), (bx, by), (cx, cy) = corners[k], corners[(k + 1) % 3], corners[(k + 2) % 3]
        nx, ny = -(by - ay), bx - ax               # a normal of edge a -> b ...
        if nx * (cx - ax) + ny * (cy - ay) < 0:    # ... turned towards the third corner
            nx, ny = -nx, -ny
        side = nx * (px - ax) + ny * (py - ay)
        length = float(nx * nx + ny * ny) ** 0.5
        sides.append(side)
        distances.append(abs(float(side)) / length if length else 0.0)
        # Inward normal towards +x: a left edge; horizontal with the inside below (+y): a top edge.
        top_left.append(nx > 0 or (nx == 0 and ny > 0))
    return sides, distances, top_left


def coverage_by_geometry(points: np.ndarray, triangles: np.ndarray):
    """Whether each point (x, y) is covered by one of the screen triangles, decided exactly.

    Each candidate triangle's edge functions are evaluated in exact rational arithmetic from
    the float64 corners: a centre strictly inside every edge is covered; exactly on an edge it
    is covered only for a top or left edge (the top-left rule); within GEOMETRY_UNDECIDED_PX of
    an edge but not on it, float64 rendering cannot decide and the point is reported undecided.
    Zero-area triangles cover nothing. Returns ``(covered, decided)`` boolean arrays.

    >>> tri = np.array([[[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]])
    >>> coverage_by_geometry(np.array([[1.0, 1.0], [0.0, 2.0], [2.0, 2.0], [5.0, 5.0]]), tri)
    (array([ True,  True, False, False]), array([ True,  True,  True,  True]))
    """
    points = np.asarray(points, np.float64).reshape(-1, 2)
    covered = np.zeros(len(points), bool)
    decided = np.ones(len(points), bool)
    if triangles is None or len(triangles) == 0:
        return covered, decided
    low, high = triangles.min(axis=1), triangles.max(axis=1)
    for i, point in enumerate(points):
        near = np.flatnonzero(np.all((low <= point) & (point <= high), axis=1))
        for t in near:
            (ax, ay), (bx, by), (cx, cy) = triangles[t].tolist()
            if (bx - ax) * (cy - ay) == (by - ay) * (cx - ax):
                continue                        # degenerate: no area, no coverage
            sides, distances, top_left = edge_sides(point, triangles[t])
            inside = all(s > 0 or (s == 0 and tl) for s, tl in zip(sides, top_left))
            if any(0 < d <= GEOMETRY_UNDECIDED_PX for s, d in zip(sides, distances) if s != 0):
                decided[i] = False
            if inside:
                covered[i] = True
    return covered, decided


def band_against_geometry(reference_coverage: np.ndarray, oracle_coverage: np.ndarray,
                          edges, triangles, epsilon: float = EDGE_EPSILON_PX,
                          band: np.ndarray | None = None) -> dict[str, int]:
    """The pixels the edge band excuses, checked against the reference's own geometry.

    A coverage mismatch within ``epsilon`` of an edge is excused for the oracle (its fixed-point
    rasteriser may fall either way there), but the reference samples exactly: at every such
    pixel whose centre the float64 geometry decides, the reference's coverage must be what the
    exact point-in-triangle test with the top-left rule gives. Breaking the tie rule, the pixel
    centre or the edge test in the reference shows here even where the band would hide it.
    ``band`` (H, W), where given, is the mask of the excused pixels (a classification's,
    ``conformance.judging.pixel_classes``) instead of those within ``epsilon`` of any edge.
    """
    if band is None:
        on_edge, rows, cols = near_edges(reference_coverage != oracle_coverage, edges, epsilon)
        rows, cols = rows[on_edge], cols[on_edge]
    else:
        rows, cols = np.nonzero(band)
    if triangles is None:
        return {"silhouette.band_checked": 0, "silhouette.band_against_geometry": 0,
                "silhouette.band_undecided": int(len(rows))}
    centres = np.stack([cols + 0.5, rows + 0.5], axis=1)
    covered, decided = coverage_by_geometry(centres, triangles)
    wrong = decided & (covered != reference_coverage[rows, cols])
    return {"silhouette.band_checked": int(decided.sum()),
            "silhouette.band_against_geometry": int(wrong.sum()),
            "silhouette.band_undecided": int((~decided).sum())}
