"""Conformance of line, circle and ellipse rasterisation (LINE-01..03, CIRC-01, CIRC-02) against
scikit-image 0.26's ``draw.line``, ``draw.circle_perimeter`` and ``draw.ellipse_perimeter``.

What each side does, measured on this version (pinned by the unit tests of the rules):

- ``skimage.draw.line`` is Bresenham from the start point with ``d = 2 dr - dc`` and the test
  ``d >= 0`` (it steps the minor axis at a tie), always drawing both end points. The reference
  follows the course, ``e = 2 dy - dx`` with ``e > 0``: at an exact midpoint tie it stays. So
  the two agree except at pixels where the ideal segment passes exactly half-way between two
  pixels; there skimage takes the one further along the minor axis (towards the end), the
  reference the nearer one. :func:`tie_step_rule` is that rule, and it excuses only what the
  convention predicts: the ties are counted from the segments alone
  (:func:`predicted_tie_pixels`), and every predicted tie must differ, so a reference that steps
  at ties like skimage fails too.
- LINE-01 with ``rounding="nearest"`` rounds the exact ordinate half up (towards +inf), so it
  agrees with skimage at ties whose minor axis runs positive and takes the other candidate when
  it runs negative: :func:`half_up_rule`, with the ties of the negative segments predicted the
  same way. (The course's truncating form differs from Bresenham wherever the ordinate's
  fraction is at least 1/2; its count is bounded by the value measured.)
- ``circle_perimeter(method="bresenham")`` uses ``d = 3 - 2r``, ``d += 4x + 6`` (E) or
  ``4(x - y) + 10`` (SE), ``d < 0`` -> E: ``d = 2h + 1`` of the course's integer ``h``, which has
  the same sign, so the decisions are identical; it plots while ``y >= x``, the course while
  ``y > x`` plus one more, which gives the same set. Identical pixel sets are expected.
- ``method="andres"`` (Andres' arithmetic circle, pixels with ``r - 1/2 <= d < r + 1/2``
  roughly) and ``ellipse_perimeter`` (Zingl's error-based ellipse, not a midpoint one) are other
  algorithms: checked dEQP-style, every pixel within one pixel (Chebyshev) of a pixel of the
  other set and the pixel counts within a measured bound, reported as known divergences whose
  size (pixel count ratios, differing radii) is bounded by the values measured.

The rules are :mod:`conformance.rules.lines`' and the seeded segments and radii
:mod:`conformance.inputs.lines`'.

Circles and ellipses are drawn about a centre off the origin, and LINE-03's requirement tests
must also reject broken lines (negative controls), so that a test accepting everything fails.
LINE-03 is also judged by shapely's geometry with none of the reference's predicates
(:func:`geometric_failures`): every pixel's square and its centre line across the minor axis
met by the ideal segment, consecutive squares touching, the least pixel count.
"""
from __future__ import annotations

import math

import numpy as np

from conformance.inputs.lines import SEGMENT_KINDS, line_segments, radii_pairs
from conformance.judging.criteria import Exact, KnownDivergence, Within
from conformance.judging.measurement import Measurement
from conformance.registry import case
from conformance.reporting.images import (
    concatenated_pixels,
    fan_picture,
    pixel_sets_to_rgb,
    rings_picture,
)
from conformance.rules.lines import (
    half_up_rule,
    is_midpoint_tie,
    pixels_far_from,
    predicted_tie_pixels,
    tie_step_rule,
)
from conformance.running.subject import judged_function
from reference_impl.raster.circles import (
    circle_octant_float,
    circle_perimeter,
    eight_way_symmetry,
)
from reference_impl.raster.ellipses import ellipse_perimeter
from reference_impl.raster.line_equation import line_equation
from reference_impl.raster.line_requirements import (
    is_connected,
    is_minimal,
    is_within_half_pixel,
    meets_segment_requirements,
)
from reference_impl.raster.lines import BRESENHAM_FORMS, line, line_simple

SEGMENT_SEED, ELLIPSE_SEED = 7, 11
N_SEGMENTS = 10_000
SPAN = 256                    # segment end points in [-SPAN, SPAN]^2
MAX_CIRCLE_RADIUS = 200
N_ELLIPSES = 500
MAX_ELLIPSE_RADIUS = 100
# Andres / midpoint pixel counts, measured for radii 0..200: Andres never has fewer (it is the
# thicker, gap-free circle) and at most twice as many (radius 1: all 8 neighbours against the 4
# axis pixels; 1.29 at most for radii >= 20). A broken circle on either side leaves this band.
ANDRES_COUNT_RATIO = (1.0, 2.0)
# |count(reference) - count(skimage)| / count(skimage) for ellipses: measured 0.143 at most on
# the seeded set (radii (4, 1)), 0.167 on every pair of radii 0..40 (thin ellipses with one
# radius 1, where Zingl's ellipse keeps the centre column longer); 0.2 allows for those and not
# for a missing arc (a quadrant is 25 % of the pixels).
ELLIPSE_COUNT_RELATIVE = 0.2
# Circles and ellipses are drawn about a centre whose row and column differ and are not 0, so
# that a centre coordinate taken for the other, or dropped, shows.
CENTRE = (23, -17)
# The scalar eight-octant loop (line_simple) and the course's six first-octant forms are checked
# against the batch form (line) on the first segments only: a Python loop a pixel (0.4 s for 2,000
# segments, 0.6 s for the forms on 300), while the batch form is the one compared with skimage.
SCALAR_SEGMENTS = 2000
COURSE_FORM_SEGMENTS = 300
# Segments whose slope is a dyadic rational (major a power of two, minor odd) have an exact
# midpoint tie at half their length, which the float form reaches exactly (e = 1/2).
DYADIC_TIES = np.array([(0, 0, minor, major) for major in (2, 4, 8, 16, 64, 256)
                        for minor in range(1, major, 2)][::3], np.int64)
# Negative controls of LINE-03: the requirement tests must reject broken copies of skimage's
# lines (a gap, a repeated pixel, a missing end, a pixel moved off the line, one beyond the end)
# of the first segments with at least 3 pixels.
CONTROL_SEGMENTS = 500
# LINE-03 judged by shapely's geometry: the case took 13 s on the first 1,000 segments (125,000
# pixels) and 500 broken copies of each kind; the first 300 segments (every kind of segment 40
# times over) and 150 copies of each kind keep it near 4 s.
GEOMETRY_SEGMENTS, GEOMETRY_CONTROLS = 300, 150

_IMAGE_KEY = "pixels (white both, red reference only, cyan skimage only)"


# ----------------------------------------------------------------------------------------------
# Line comparison machinery
# ----------------------------------------------------------------------------------------------
def _oracle_lines(oracle, segments):
    """skimage's pixels of every segment, concatenated like :func:`line`."""
    drawn = [oracle.line(*s) for s in segments.tolist()]
    counts = np.array([len(rr) for rr, _ in drawn])
    rr = np.concatenate([np.asarray(rr, np.int64) for rr, _ in drawn])
    cc = np.concatenate([np.asarray(cc, np.int64) for _, cc in drawn])
    return rr, cc, np.repeat(np.arange(len(segments)), counts)


def _offsets(segments, rr, cc, index):
    """Per pixel: (major offset k, minor offset), both counted from the start towards the end."""
    r0, c0, r1, c1 = segments[index].T
    dr, dc = r1 - r0, c1 - c0
    steep = np.abs(dr) > np.abs(dc)
    sign_r, sign_c = np.where(dr < 0, -1, 1), np.where(dc < 0, -1, 1)
    k = np.where(steep, (rr - r0) * sign_r, (cc - c0) * sign_c)
    minor = np.where(steep, (cc - c0) * sign_c, (rr - r0) * sign_r)
    return k, minor


def _pixel_keys(rr, cc, index):
    span = 4 * SPAN + 8                              # every pixel lies within ±2 SPAN
    return (index.astype(np.int64) * span + (rr + 2 * SPAN + 4)) * span + (cc + 2 * SPAN + 4)


def _sorted_unique(keys: np.ndarray) -> np.ndarray:
    """np.unique by sorting (numpy 2's hashing unique is several times slower on these keys)."""
    keys = np.sort(keys)
    return keys[np.concatenate([[True], keys[1:] != keys[:-1]])] if keys.size else keys


def _symmetric_difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    both = np.sort(np.concatenate([_sorted_unique(a), _sorted_unique(b)]))
    differs = both[1:] != both[:-1]
    once = np.concatenate([[True], differs]) & np.concatenate([differs, [True]])
    return both[once] if both.size else both


def _contained(values: np.ndarray, sorted_set: np.ndarray) -> np.ndarray:
    at = np.minimum(np.searchsorted(sorted_set, values), max(len(sorted_set) - 1, 0))
    return sorted_set[at] == values if sorted_set.size else np.zeros(len(values), bool)


def compare_lines(segments, reference, oracle, rule):
    """(rule count, unclassified count, differing segments) over the symmetric difference.

    Pixels are aligned by (segment, major offset) when both sides draw exactly one pixel per
    major offset 0..n; a pixel of the symmetric difference is classified when ``rule`` holds
    for the pair at its position. Whatever is not classified, including segments where either
    side is not one-pixel-per-step, counts as unclassified.
    """
    ref_keys, ora_keys = _pixel_keys(*reference), _pixel_keys(*oracle)
    differing = _symmetric_difference(ref_keys, ora_keys)
    extent = np.maximum(np.abs(segments[:, 2] - segments[:, 0]),
                        np.abs(segments[:, 3] - segments[:, 1]))
    aligned = []
    for rr, cc, index in (reference, oracle):
        k, minor = _offsets(segments, rr, cc, index)
        order = np.lexsort((k, index))
        regular = len(k) == int(np.sum(extent + 1))     # else not one pixel per step: unclassified
        if regular:
            expected = (np.arange(len(k))
                        - np.repeat(np.cumsum(extent + 1) - extent - 1, extent + 1))
            regular = bool(np.all(k[order] == expected))
        aligned.append((regular, order, k, minor, index))
    classified = np.zeros(0, np.int64)
    if aligned[0][0] and aligned[1][0]:
        (_, o1, k, ref_minor, index), (_, o2, _, ora_minor, _) = aligned
        k, index, ref_minor, ora_minor = k[o1], index[o1], ref_minor[o1], ora_minor[o2]
        r0, c0, r1, c1 = segments[index].T
        steep = np.abs(r1 - r0) > np.abs(c1 - c0)
        minor_extent = np.where(steep, np.abs(c1 - c0), np.abs(r1 - r0))
        minor_sign = np.sign(np.where(steep, c1 - c0, r1 - r0))
        at = np.flatnonzero(ref_minor != ora_minor)
        ok = rule(k[at], extent[index[at]], minor_extent[at], minor_sign[at],
                  ref_minor[at], ora_minor[at])
        ref_rr, ref_cc, ref_index = (a[o1] for a in reference)
        ora_rr, ora_cc, ora_index = (a[o2] for a in oracle)
        good = at[ok]
        classified = np.concatenate([_pixel_keys(ref_rr[good], ref_cc[good], ref_index[good]),
                                     _pixel_keys(ora_rr[good], ora_cc[good], ora_index[good])])
    explained = _contained(differing, np.sort(classified))
    segments_differing = len(_sorted_unique(differing // (4 * SPAN + 8) ** 2))
    return int(explained.sum()), int((~explained).sum()), segments_differing


def _bresenham_batch(segments):
    return line(segments)[:2]


def _drawn_lines(draw, segments):
    """(rr, cc, index) of ``draw(r0, c0, r1, c1) -> (rr, cc)`` on each segment, as the batch
    ``line(segments)`` gives them."""
    drawn = [draw(*segment) for segment in segments.tolist()]
    rr = np.concatenate([np.asarray(r, np.int64).ravel() for r, _ in drawn] or [[]])
    cc = np.concatenate([np.asarray(c, np.int64).ravel() for _, c in drawn] or [[]])
    counts = [np.size(r) for r, _ in drawn]
    return rr.astype(np.int64), cc.astype(np.int64), np.repeat(np.arange(len(segments)), counts)


def _equation_lines(segments, rounding="nearest"):
    """LINE-01 (second version) on (r0, c0, r1, c1) segments: x is the column, y the row."""
    def draw(r0, c0, r1, c1):
        xx, yy = line_equation(c0, r0, c1, r1, rounding)
        return yy, xx
    return _drawn_lines(draw, segments)


def _line_measurement(rule_name, rule_counts, unclassified, differing_segments, predicted,
                      segments, kinds, total_pixels, images, extra_metrics=None,
                      convention="") -> Measurement:
    details = {"seed": SEGMENT_SEED,
               "segments_per_kind": {k: int(np.sum(kinds == k)) for k in SEGMENT_KINDS},
               "span": [-SPAN, SPAN]}
    metrics = {"unclassified": float(unclassified), "tie_pixels.predicted": float(predicted),
               "tie_pixels.missing": float(predicted - rule_counts),
               "segments": float(len(segments)), "segments_differing": float(differing_segments),
               "reference_pixels": float(total_pixels), **(extra_metrics or {})}
    notes = (f"{rule_counts} differing pixels at exact midpoint ties ({convention}) in "
             f"{differing_segments} of {len(segments):,} segments; the segments' ties predict "
             f"{predicted}; {unclassified} differing pixels no rule explains")
    return Measurement(metrics, {rule_name: int(rule_counts)}, details, images, notes)


# ----------------------------------------------------------------------------------------------
# LINE-02, LINE-01, LINE-03
# ----------------------------------------------------------------------------------------------
# Every differing pixel must be a tie pixel (unclassified == 0), and every tie the segments
# contain must differ (tie_pixels.missing == 0): a reference that steps at ties (e >= 0) would
# match skimage exactly and fail the second condition. Measured: 15,228 tie pixels in 2,858
# segments (LINE-02), 6,930 in 1,426 (LINE-01, negative minor axis only), both equal to the
# prediction.
def scalar_mismatches(segments, batch) -> int:
    """Segments where the scalar eight-octant loop :func:`line_simple` draws other pixels (or
    another order) than the batch form ``batch = line(segments)``."""
    bounds = np.searchsorted(batch[2], np.arange(len(segments) + 1))
    return sum(not (np.array_equal(rr, batch[0][lo:hi]) and np.array_equal(cc, batch[1][lo:hi]))
               for (rr, cc), lo, hi in zip((line_simple(*s) for s in segments.tolist()),
                                           bounds[:-1], bounds[1:]))


def course_form_mismatches(segments) -> int:
    """(form, segment) pairs where one of the course's first-octant forms (float error, no
    division, no 1/2, sign test, single update, integer) differs from the batch form, each
    segment moved to the first octant: from (0, 0) to (major, minor).

    The first form accumulates ``dy/dx`` in floats, so at an exact midpoint tie its error may
    land on either side of 1/2 (its docstring): there, and only there, it may differ, unless
    ``dy/dx`` is a dyadic rational (its reduced denominator a power of two), which floats add
    exactly: then the tie is exactly ``e = 1/2`` and the form keeps the row as the others do.
    """
    dr, dc = np.abs(segments[:, 2] - segments[:, 0]), np.abs(segments[:, 3] - segments[:, 1])
    major, minor = np.maximum(dr, dc), np.minimum(dr, dc)
    rr, cc, index = line(np.stack([np.zeros_like(major), np.zeros_like(major), minor, major], 1))
    bounds = np.searchsorted(index, np.arange(len(major) + 1))
    bad = 0
    for i, (x2, y2) in enumerate(zip(major.tolist(), minor.tolist())):
        expected_x, expected_y = cc[bounds[i]:bounds[i + 1]], rr[bounds[i]:bounds[i + 1]]
        for form in BRESENHAM_FORMS:
            xx, yy = form(0, 0, x2, y2)
            if not np.array_equal(xx, expected_x) or len(yy) != len(expected_y):
                bad += 1
                continue
            differ = np.flatnonzero(yy != expected_y)
            denominator = x2 // math.gcd(x2, y2) if x2 else 1
            inexact = denominator & (denominator - 1) != 0       # not a power of two
            allowed = (is_midpoint_tie(differ, x2, y2) if form is BRESENHAM_FORMS[0] and inexact
                       else np.zeros(len(differ), bool))
            bad += not np.all(allowed)
    return bad


@case("LINE-02", scene=f"{N_SEGMENTS:,} random segments (seed {SEGMENT_SEED}) in "
      f"[-{SPAN}, {SPAN}]^2: uniform, shallow, steep, diagonal, zero-length, axis-aligned, "
      f"forced ties", oracle="skimage", metric="unclassified", criterion=Exact(0),
      expect={"tie_pixels.missing": Exact(0), "scalar_vs_batch_mismatches": Exact(0),
              "course_forms_vs_batch_mismatches": Exact(0), "empty_batch_pixels": Exact(0)},
      covers=("octant-all", "axis-aligned", "diagonal", "zero-length", "midpoint-tie",
              "course-forms", "empty-batch"))
def bresenham_against_skimage_line(oracle) -> Measurement:
    """Eight-octant Bresenham (batch form) against skimage.draw.line, pixel sets per segment.

    The course's ``e > 0`` keeps the nearer pixel at an exact midpoint tie, skimage's ``d >= 0``
    steps: the two must differ at exactly the ties and nowhere else. The scalar loop and the
    course's successive first-octant forms must draw the batch form's pixels.
    """
    segments, kinds = line_segments(SEGMENT_SEED, N_SEGMENTS, SPAN)
    reference = line(segments)
    counts, unclassified, differing = compare_lines(
        segments, reference, _oracle_lines(oracle, segments),
        lambda k, n, m, sign, ref, ora: tie_step_rule(k, n, m, ref, ora))
    images = {_IMAGE_KEY: fan_picture(_bresenham_batch, oracle.line)}
    head = segments[:SCALAR_SEGMENTS]
    # An empty batch (no segment, as a list or a (0, 4) array) draws no pixel.
    empty = len(line([])[0]) + len(line(np.zeros((0, 4), np.int64))[0])
    consistency = {"empty_batch_pixels": float(empty),
                   "scalar_vs_batch_mismatches": float(scalar_mismatches(head, line(head))),
                   "course_forms_vs_batch_mismatches": float(course_form_mismatches(
                       np.concatenate([segments[:COURSE_FORM_SEGMENTS], DYADIC_TIES])))}
    return _line_measurement("midpoint-tie", counts, unclassified, differing,
                             predicted_tie_pixels(segments), segments, kinds, len(reference[0]),
                             images, consistency,
                             convention="the course's e > 0 stays, skimage's d >= 0 steps")


# Every segment between two points of a small grid, zero-length ones included: each octant,
# every slope with a denominator up to GRID_SIDE - 1 and every midpoint tie those hold, where
# the random segments above draw from a few kinds. The same two conditions: measured 5,536 tie
# pixels in 2,000 of 6,561 segments, equal to the prediction, nothing unclassified.
GRID_SIDE = 9


@case("LINE-02", scene=f"every segment between two points of a {GRID_SIDE} x {GRID_SIDE} grid",
      oracle="skimage", metric="unclassified", criterion=Exact(0),
      expect={"tie_pixels.missing": Exact(0)},
      covers=("grid-exhaustive",), judges=("line",))
def bresenham_grid_against_skimage_line(oracle) -> Measurement:
    """Eight-octant Bresenham, one segment at a time (``line_simple``, or a subject's ``line``)
    against skimage.draw.line on every segment of a grid: pixel sets per segment, differing at
    exactly the midpoint ties."""
    side = np.arange(GRID_SIDE)
    points = np.stack(np.meshgrid(side, side, indexing="ij"), axis=-1).reshape(-1, 2)
    segments = np.hstack([np.repeat(points, len(points), axis=0),
                          np.tile(points, (len(points), 1))])
    counts, unclassified, differing = compare_lines(
        segments, _drawn_lines(judged_function("line", line_simple), segments),
        _oracle_lines(oracle, segments),
        lambda k, n, m, sign, ref, ora: tie_step_rule(k, n, m, ref, ora))
    predicted = predicted_tie_pixels(segments)
    return Measurement(
        {"unclassified": float(unclassified), "tie_pixels.predicted": float(predicted),
         "tie_pixels.missing": float(predicted - counts), "segments": float(len(segments)),
         "segments_differing": float(differing)},
        {"midpoint-tie": counts}, {"grid_side": GRID_SIDE},
        notes=f"{counts} differing pixels at exact midpoint ties in {differing} of "
              f"{len(segments):,} segments; the ties predict {predicted}; {unclassified} "
              f"differing pixels no rule explains")


# The course's truncating form, (int)(a x + b) towards zero, differs from skimage wherever the
# ordinate's fraction is at least 1/2 (or, below zero, wherever it is not an integer): measured
# 873,550 differing pixels on these segments, a deterministic count (both sides exact integer
# arithmetic), so any other truncation shows.
TRUNCATE_DIFFERING_PIXELS = 873_550


@case("LINE-01", scene=f"{N_SEGMENTS:,} random segments (seed {SEGMENT_SEED}), the second "
      f"(x or y stepping) version rounded to nearest", oracle="skimage", metric="unclassified",
      criterion=Exact(0), expect={"tie_pixels.missing": Exact(0),
                                  "truncate.differing_pixels": Exact(TRUNCATE_DIFFERING_PIXELS)},
      covers=("octant-all", "rounding-nearest", "rounding-truncate"))
def equation_against_skimage_line(oracle) -> Measurement:
    """y = a x + b (x = (y - b) / a when steep), exact, rounded half up, against draw.line.

    Half up agrees with skimage at the ties of segments whose minor axis runs positive and must
    differ at every tie of those where it runs negative. The course's truncating form is
    measured too (``truncate.*``): it differs from any nearest-pixel line wherever the
    ordinate's fraction is >= 1/2, by a count measured once.
    """
    segments, kinds = line_segments(SEGMENT_SEED, N_SEGMENTS, SPAN)
    reference = _equation_lines(segments)
    oracle_pixels = _oracle_lines(oracle, segments)
    counts, unclassified, differing = compare_lines(segments, reference, oracle_pixels,
                                                     half_up_rule)
    truncated = _equation_lines(segments, "truncate")
    truncate_differing = _symmetric_difference(_pixel_keys(*truncated),
                                               _pixel_keys(*oracle_pixels)).size
    images = {_IMAGE_KEY: fan_picture(lambda s: _equation_lines(s)[:2], oracle.line)}
    return _line_measurement("half-up-at-negative-tie", counts, unclassified, differing,
                             predicted_tie_pixels(segments, minor_sign=-1), segments, kinds,
                             len(reference[0]), images,
                             {"truncate.differing_pixels": float(truncate_differing)},
                             convention="half up picks the nearer pixel where the minor axis "
                                        "runs negative, skimage steps towards the end")


def requirement_failures(segments, rr, cc, index) -> dict[str, int]:
    """Segments failing each LINE-03 requirement (8-connected, minimal, within 1/2 pixel), by
    ``meets_segment_requirements``, the three tests at once."""
    bounds = np.searchsorted(index, np.arange(len(segments) + 1))
    failures = {"connected": 0, "minimal": 0, "within_half_pixel": 0}
    for i, (r0, c0, r1, c1) in enumerate(segments.tolist()):
        pr, pc = rr[bounds[i]:bounds[i + 1]], cc[bounds[i]:bounds[i + 1]]
        for name, met in meets_segment_requirements(pr, pc, r0, c0, r1, c1).items():
            failures[name] += not met
    return failures


def middle_moved_away(pr, pc, r0, c0, r1, c1):
    """A copy of a line's pixels (pr, pc) with the middle pixel moved one pixel further from the
    ideal segment along the minor axis: a broken line the half-pixel tests must reject.

    >>> rows, cols = middle_moved_away(np.array([0, 0, 1]), np.array([0, 1, 2]), 0, 0, 1, 2)
    >>> rows.tolist(), cols.tolist()
    ([0, -1, 1], [0, 1, 2])
    """
    mid = len(pr) // 2
    steep = abs(r1 - r0) > abs(c1 - c0)
    # the ideal minor coordinate at the middle pixel, against the pixel's: move away from it
    t = (pr[mid] - r0) / (r1 - r0) if steep else (pc[mid] - c0) / (c1 - c0)
    ideal = c0 + t * (c1 - c0) if steep else r0 + t * (r1 - r0)
    away = 1 if (pc[mid] if steep else pr[mid]) >= ideal else -1
    moved_r, moved_c = pr.copy(), pc.copy()
    if steep:
        moved_c[mid] += away
    else:
        moved_r[mid] += away
    return moved_r, moved_c


def four_connected(pr, pc) -> tuple[np.ndarray, np.ndarray]:
    """The 8-connected pixels (pr, pc) made 4-connected: at each diagonal step the pixel of the
    row's step alone inserted before it.

    >>> [a.tolist() for a in four_connected(np.array([0, 1, 1]), np.array([0, 1, 2]))]
    [[0, 1, 1, 1], [0, 0, 1, 2]]
    """
    rows, cols = [int(pr[0])], [int(pc[0])]
    for r, c in zip(pr[1:].tolist(), pc[1:].tolist()):
        if r != rows[-1] and c != cols[-1]:
            rows.append(r)
            cols.append(cols[-1])
        rows.append(r)
        cols.append(c)
    return np.array(rows), np.array(cols)


def requirement_control_misses(segments, rr, cc, index) -> dict[str, int]:
    """How many broken copies of the given lines each requirement test fails to reject.

    For each segment with at least 3 pixels (the first ``CONTROL_SEGMENTS``): the middle pixel
    removed (not connected), repeated (neither connected nor minimal), the last pixel removed
    (not minimal), the middle pixel moved one pixel further from the ideal segment along the
    minor axis (not within 1/2), and one pixel added beyond the end (not within the segment);
    and for the one-point segment at each one's start, its pixel moved one step along its row
    or its column (not within 1/2). With 4-connectivity: the line made a staircase
    (:func:`four_connected`) must pass both tests, the line itself (where it steps diagonally)
    fail the connection, the staircase less its last pixel fail minimality.
    """
    bounds = np.searchsorted(index, np.arange(len(segments) + 1))
    misses = {"connected": 0, "minimal": 0, "within_half_pixel": 0, "connected4": 0,
              "minimal4": 0}
    done = 0
    for i, (r0, c0, r1, c1) in enumerate(segments.tolist()):
        pr, pc = rr[bounds[i]:bounds[i + 1]], cc[bounds[i]:bounds[i + 1]]
        if len(pr) < 3 or done == CONTROL_SEGMENTS:
            continue
        done += 1
        mid = len(pr) // 2
        moved_r, moved_c = middle_moved_away(pr, pc, r0, c0, r1, c1)
        beyond = (np.append(pr, 2 * pr[-1] - pr[-2]), np.append(pc, 2 * pc[-1] - pc[-2]))
        gap = (np.delete(pr, mid), np.delete(pc, mid))
        repeated = (np.insert(pr, mid, pr[mid]), np.insert(pc, mid, pc[mid]))
        misses["connected"] += is_connected(*gap, 8) + is_connected(*repeated, 8)
        misses["minimal"] += (is_minimal(*repeated, r0, c0, r1, c1, 8)
                              + is_minimal(pr[:-1], pc[:-1], r0, c0, r1, c1, 8))
        misses["within_half_pixel"] += (is_within_half_pixel(moved_r, moved_c, r0, c0, r1, c1)
                                        + is_within_half_pixel(*beyond, r0, c0, r1, c1))
        # 4-connectivity: the line made a staircase (a pixel added at each diagonal step, the
        # row's step first) is 4-connected and 4-minimal; the 8-connected line, with a
        # diagonal step, is not 4-connected, and the staircase less a pixel not 4-minimal.
        stair_r, stair_c = four_connected(pr, pc)
        diagonal = bool(np.any((np.diff(pr) != 0) & (np.diff(pc) != 0)))
        misses["connected4"] += ((not is_connected(stair_r, stair_c, 4))
                                 + (diagonal and is_connected(pr, pc, 4)))
        misses["minimal4"] += ((not is_minimal(stair_r, stair_c, r0, c0, r1, c1, 4))
                               + is_minimal(stair_r[:-1], stair_c[:-1], r0, c0, r1, c1, 4))
    # The degenerate segment of one point (r0 = r1, c0 = c1), at each segment's start: its pixel
    # moved one step along its row, or its column, is no longer the point's pixel.
    for r0, c0 in segments[:CONTROL_SEGMENTS, :2].tolist():
        for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0)):
            misses["within_half_pixel"] += is_within_half_pixel([r0 + dr], [c0 + dc],
                                                                r0, c0, r0, c0)
    return misses


# Pixel sets whose bounding box spans 2**62 cells or more (indices go to +-2**53): is_minimal
# cannot key the pixels in int64 there and compares them pairwise instead. With the segment
# (0, 0)-(0, 2) (3 pixels the least): three distinct far pixels, a repeated one, one too few.
FAR = 2 ** 52
FAR_SETS = (([0, 2 ** 31, FAR], [0, -FAR, FAR]), ([0, FAR, 0], [0, FAR, 0]),
            ([-FAR, FAR], [0, FAR]))


def far_minimal_wrong() -> int:
    """How many FAR_SETS is_minimal judges otherwise than the definition: as many pixels as
    the longer axis of (0, 0)-(0, 2) plus one, all distinct (Python integers and sets)."""
    wrong = 0
    for rr, cc in FAR_SETS:
        pairs = list(zip(rr, cc))
        wanted = len(pairs) == 3 and len(set(pairs)) == len(pairs)
        wrong += is_minimal(rr, cc, 0, 0, 0, 2, 8) != wanted
    return wrong


@case("LINE-03", scene=f"the {N_SEGMENTS:,} LINE-02 random segments (seed {SEGMENT_SEED}); "
      "pixel sets spanning 2**62 cells", oracle="skimage", metric="failures",
      criterion=Exact(0), expect={"control_misses": Exact(0), "far.wrong": Exact(0)},
      covers=("broken-lines", "octant-all", "point-segment", "far-pixels", "connectivity-4"))
def segment_requirements(oracle) -> Measurement:
    """The course's three requirements on the reference's lines and on skimage's.

    ``failures`` counts the segments failing a requirement, reference and skimage together;
    ``control_misses`` the broken copies of skimage's lines that a requirement test accepts
    (:func:`requirement_control_misses`): a test that accepts everything would pass otherwise.
    """
    segments = line_segments(SEGMENT_SEED, N_SEGMENTS, SPAN)[0]
    reference = line(segments)
    oracle_pixels = _oracle_lines(oracle, segments)
    ref_fail = requirement_failures(segments, *reference)
    ora_fail = requirement_failures(segments, *oracle_pixels)
    misses = requirement_control_misses(segments, *oracle_pixels)
    value = sum(ref_fail.values()) + sum(ora_fail.values())
    metrics = {"failures": float(value), "segments": float(len(segments)),
               "control_misses": float(sum(misses.values())),
               **{f"reference.{k}": float(v) for k, v in ref_fail.items()},
               **{f"skimage.{k}": float(v) for k, v in ora_fail.items()},
               **{f"control_misses.{k}": float(v) for k, v in misses.items()},
               "far.wrong": float(far_minimal_wrong())}
    details = {"seed": SEGMENT_SEED, "requirements": {
        "connected": "consecutive pixels 8-adjacent",
        "minimal": "max(|dr|, |dc|) + 1 distinct pixels",
        "within_half_pixel": "minor-axis distance to the ideal segment <= 1/2"}}
    images = {_IMAGE_KEY: fan_picture(_bresenham_batch, oracle.line)}
    return Measurement(metrics, {}, details, images,
                       f"segments failing a requirement: reference {ref_fail}, skimage {ora_fail}")


def geometric_failures(oracle, segments, rr, cc, index) -> dict[str, int]:
    """Segments failing each LINE-03 requirement as shapely's geometry judges it, with none of
    the reference's predicates: ``crossed``, some pixel's closed square not met by the ideal
    segment (centre to centre, ``oracle.pixels_crossed``); ``centre_line``, some pixel whose
    centre line across the minor axis (length 1, through its centre) the ideal segment does not
    meet: Bresenham's "within 1/2 pixel", and stronger than ``crossed``, which a pixel moved
    one step off the line can still pass where the segment clips a corner of its square
    (``oracle.segments_meet``); ``connected``, two consecutive
    pixels whose squares do not touch or coincide (``oracle.pixels_adjacent``); ``minimal``,
    a number of distinct pixels other than ``max(|dr|, |dc|) + 1`` or a pixel drawn twice.
    """
    r0, c0, r1, c1 = (segments[index, k] for k in range(4))
    start = np.stack([c0 + 0.5, r0 + 0.5], axis=1)
    end = np.stack([c1 + 0.5, r1 + 0.5], axis=1)
    crossed = oracle.pixels_crossed(start, end, rr, cc)
    # The pixel's centre line across the minor axis (a column's for a shallow segment, a row's
    # for a steep one): the ideal segment meets it within 1/2 pixel of the centre, or not.
    steep = np.abs(r1 - r0) > np.abs(c1 - c0)
    x, y = cc + 0.5, rr + 0.5
    low = np.stack([np.where(steep, x - 0.5, x), np.where(steep, y, y - 0.5)], 1)
    high = np.stack([np.where(steep, x + 0.5, x), np.where(steep, y, y + 0.5)], 1)
    across = oracle.segments_meet(start, end, low, high)
    same = index[:-1] == index[1:]
    adjacent = oracle.pixels_adjacent(rr[:-1][same], cc[:-1][same], rr[1:][same], cc[1:][same])
    n = len(segments)
    least = np.maximum(np.abs(segments[:, 2] - segments[:, 0]),
                       np.abs(segments[:, 3] - segments[:, 1])) + 1
    drawn = np.bincount(index, minlength=n)
    distinct = np.bincount(np.unique(np.stack([index, rr, cc]), axis=1)[0], minlength=n)
    return {"crossed": int(np.count_nonzero(np.bincount(index[~crossed], minlength=n))),
            "centre_line": int(np.count_nonzero(np.bincount(index[~across], minlength=n))),
            "connected": int(np.count_nonzero(
                np.bincount(index[:-1][same][~adjacent], minlength=n))),
            "minimal": int(np.count_nonzero((drawn != least) | (distinct != drawn)))}


def geometric_control_misses(oracle, segments, rr, cc, index) -> dict[str, int]:
    """How many broken copies of the given lines shapely's judges fail to reject: the copies of
    :func:`requirement_control_misses` (a gap and a repeated pixel: not connected; a repeated
    pixel and a missing end: not minimal; the middle pixel moved away from the ideal segment
    and a pixel beyond the end: its centre line not met; the pixel beyond: its square not met
    either), each judged by the requirement it breaks. The moved pixel is not judged by
    ``crossed``: its square still meets the segment in 83 of 500 copies (measured),
    at a corner or along a side."""
    bounds = np.searchsorted(index, np.arange(len(segments) + 1))
    copies: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {
        "gap": [], "repeated": [], "short": [], "moved": [], "beyond": []}
    kept: list[int] = []
    for i, (r0, c0, r1, c1) in enumerate(segments.tolist()):
        pr, pc = rr[bounds[i]:bounds[i + 1]], cc[bounds[i]:bounds[i + 1]]
        if len(pr) < 3 or len(kept) == GEOMETRY_CONTROLS:
            continue
        kept.append(i)
        mid = len(pr) // 2
        moved_r, moved_c = middle_moved_away(pr, pc, r0, c0, r1, c1)
        copies["gap"].append((np.delete(pr, mid), np.delete(pc, mid)))
        copies["repeated"].append((np.insert(pr, mid, pr[mid]), np.insert(pc, mid, pc[mid])))
        copies["short"].append((pr[:-1], pc[:-1]))
        copies["moved"].append((moved_r, moved_c))
        copies["beyond"].append((np.append(pr, 2 * pr[-1] - pr[-2]),
                                 np.append(pc, 2 * pc[-1] - pc[-2])))
    broken = {"gap": ("connected",), "repeated": ("connected", "minimal"),
              "short": ("minimal",), "moved": ("centre_line",),
              "beyond": ("crossed", "centre_line")}
    misses = {"crossed": 0, "centre_line": 0, "connected": 0, "minimal": 0}
    chosen = segments[kept]
    for name, pixels in copies.items():
        counts = [len(p[0]) for p in pixels]
        failures = geometric_failures(oracle, chosen, np.concatenate([p[0] for p in pixels]),
                                      np.concatenate([p[1] for p in pixels]),
                                      np.repeat(np.arange(len(kept)), counts))
        for requirement in broken[name]:
            misses[requirement] += len(kept) - failures[requirement]
    return misses


@case("LINE-03", scene=f"the first {GEOMETRY_SEGMENTS:,} LINE-02 random segments "
                        f"(seed {SEGMENT_SEED})",
      oracle="shapely", metric="failures", criterion=Exact(0),
      expect={"control_misses": Exact(0)},
      covers=("broken-lines", "octant-all"))
def segment_requirements_geometry(oracle) -> Measurement:
    """The course's three requirements on the reference's lines, judged by shapely's geometry
    (pixel squares met by the ideal segment, squares touching, the least pixel count) rather
    than by the reference's own predicates.

    ``failures`` counts the reference's segments failing a requirement; ``control_misses`` the
    broken copies of the reference's lines that a geometric judge accepts
    (:func:`geometric_control_misses`).
    """
    segments = line_segments(SEGMENT_SEED, N_SEGMENTS, SPAN)[0][:GEOMETRY_SEGMENTS]
    rr, cc, index = line(segments)
    failures = geometric_failures(oracle, segments, rr, cc, index)
    misses = geometric_control_misses(oracle, segments, rr, cc, index)
    metrics = {"failures": float(sum(failures.values())), "segments": float(len(segments)),
               "pixels": float(len(rr)), "control_misses": float(sum(misses.values())),
               **{f"reference.{k}": float(v) for k, v in failures.items()},
               **{f"control_misses.{k}": float(v) for k, v in misses.items()}}
    details = {"seed": SEGMENT_SEED, "pixel": "(row r, col c) is the square [c, c+1] x [r, r+1]; "
               "the ideal segment joins the end pixels' centres", "requirements": {
                   "crossed": "every pixel's closed square meets the ideal segment",
                   "centre_line": "the ideal segment meets every pixel's centre line across "
                                  "the minor axis",
                   "connected": "consecutive pixels' squares distinct and touching",
                   "minimal": "max(|dr|, |dc|) + 1 pixels, all distinct"}}
    return Measurement(metrics, {}, details, {},
                       f"reference segments failing a requirement (shapely): {failures}; "
                       f"broken copies accepted: {misses}")


# ----------------------------------------------------------------------------------------------
# CIRC-01, CIRC-02
# ----------------------------------------------------------------------------------------------
def _unique_pixels(rr_cc):
    rr, cc = (np.atleast_1d(np.asarray(a, np.int64)) for a in rr_cc)
    pixels = np.unique(np.stack([rr, cc]), axis=1)
    return pixels[0], pixels[1]


@case("CIRC-01", scene=f"every radius 0..{MAX_CIRCLE_RADIUS}", oracle="skimage",
      metric="differing_pixels", criterion=Exact(0),
      covers=("radius-zero", "radius-small", "radius-large", "centre-offset"),
      judges=("circle_perimeter",))
def midpoint_circle_against_skimage_bresenham(oracle) -> Measurement:
    """Midpoint circle (integer form, or a subject's ``circle_perimeter``) against
    circle_perimeter(method="bresenham").

    skimage's ``d = 3 - 2r`` is ``2h + 1`` of the course's ``h``: same decisions, so identical
    pixel sets are expected, with no rule.
    """
    return _against_bresenham(oracle, judged_function("circle_perimeter", circle_perimeter))


def float_form_perimeter(r, c, radius):
    """The course's first form of the midpoint circle (``circle_octant_float``, the decision
    ``e`` in floats from ``5/4 - r``) mirrored eight ways, as ``circle_perimeter`` mirrors the
    integer form: the reference's own two steps, composed.

    >>> sorted(zip(*(a.tolist() for a in float_form_perimeter(0, 0, 1))))
    [(-1, 0), (0, -1), (0, 1), (1, 0)]
    """
    x8, y8 = eight_way_symmetry(*circle_octant_float(radius))
    return r + y8, c + x8


@case("CIRC-01", scene=f"every radius 0..{MAX_CIRCLE_RADIUS}, the float form", oracle="skimage",
      metric="differing_pixels", criterion=Exact(0))
def midpoint_circle_float_form_against_skimage_bresenham(oracle) -> Measurement:
    """Midpoint circle, the course's float form (``e0 = 5/4 - r``, E ``e += 2x + 3``, SE
    ``e += 2x - 2y + 5``) against circle_perimeter(method="bresenham").

    ``e = h + 1/4`` of the integer ``h`` (every value a multiple of 1/4, exact in floats) has
    the sign of skimage's ``d = 2h + 1``: the same decisions, so identical pixel sets are
    expected, with no rule. The pipeline draws with the integer form; this case judges the
    course's first form, which no other case runs.
    """
    return _against_bresenham(oracle, float_form_perimeter)


def _against_bresenham(oracle, perimeter) -> Measurement:
    """The pixel sets of ``perimeter(r, c, radius)`` against skimage's Bresenham circle, for
    every radius 0..MAX_CIRCLE_RADIUS about CENTRE."""
    differing, radii_differing = 0, []
    for radius in range(MAX_CIRCLE_RADIUS + 1):
        ref = set(zip(*(a.tolist() for a in _unique_pixels(perimeter(*CENTRE, radius)))))
        ora = set(zip(*(a.tolist() for a in _unique_pixels(
            oracle.circle_perimeter(*CENTRE, radius, method="bresenham")))))
        if ref != ora:
            differing += len(ref ^ ora)
            radii_differing.append(radius)
    return Measurement({"differing_pixels": float(differing), "radii": MAX_CIRCLE_RADIUS + 1.0,
                        "radii_differing": float(len(radii_differing))}, {},
                       {"seed": None, "radii": [0, MAX_CIRCLE_RADIUS],
                        "radii_differing": radii_differing[:50]},
                       {_IMAGE_KEY: rings_picture(
                           perimeter, lambda r, c, s: oracle.circle_perimeter(r, c, s))},
                       f"{differing} differing pixels over radii 0..{MAX_CIRCLE_RADIUS}, at "
                       f"radii {radii_differing[:20]}")


def _deqp(pairs_of_sets, count_ok):
    """(far pixels, count violations, counts, identical) over (key, reference, oracle) triples."""
    far, violations, identical, counts = 0, [], 0, []
    for key, ref, ora in pairs_of_sets:
        far += pixels_far_from(ref, ora) + pixels_far_from(ora, ref)
        n_ref, n_ora = len(ref[0]), len(ora[0])
        counts.append((n_ref, n_ora))
        if not count_ok(n_ref, n_ora):
            violations.append(key)
        identical += set(zip(*(a.tolist() for a in ref))) == set(zip(*(a.tolist() for a in ora)))
    return far, violations, np.array(counts, float), identical


ANDRES_REASON = ("Andres' arithmetic circle (pixels with r - 1/2 <= d < r + 1/2) is thicker and "
                 "gap-free by design; the midpoint circle is the thinnest 8-connected one")


# The main value (pixels farther than 1 px from the other set + radii outside the count band)
# must be 0; the divergence's size is bounded by its measured values: the mean Andres/midpoint
# pixel count ratio over radii 20..200, measured 1.12222739 (an annulus of width 1 has ~2 pi r
# pixels, the midpoint circle 4 sqrt(2) r: pi / (2 sqrt(2)) = 1.1107 as r grows), and the radii
# where the two sets differ, measured 200 of 201 (all but radius 0). The ratio is a mean of
# ratios of integer counts, the same on every run: one pixel more or less on the largest
# circle (1,132 midpoint pixels) moves it by 1 / (1,132 x 181) = 4.9e-6, so the band is
# +-2e-6 around the measured value, under half of that.
ANDRES_MEAN_RATIO = (1.1222254, 1.1222294)
@case("CIRC-01", scene=f"every radius 0..{MAX_CIRCLE_RADIUS}, Andres circles", oracle="skimage",
      metric="far_pixels_and_count_violations",
      criterion=KnownDivergence(0, 0, ANDRES_REASON),
      expect={"count_ratio.mean_radius_ge_20": Within(*ANDRES_MEAN_RATIO),
              "rules.andres-algorithm": Exact(200)},
      covers=("radius-zero", "radius-small", "radius-large", "centre-offset"))
def midpoint_circle_against_skimage_andres(oracle) -> Measurement:
    """Midpoint circle against circle_perimeter(method="andres"): a different algorithm, so a
    dEQP-style check (one-pixel tolerance, pixel-count ratio within ANDRES_COUNT_RATIO)."""
    lo, hi = ANDRES_COUNT_RATIO
    triples = ((radius, _unique_pixels(circle_perimeter(*CENTRE, radius)),
                _unique_pixels(oracle.circle_perimeter(*CENTRE, radius, method="andres")))
               for radius in range(MAX_CIRCLE_RADIUS + 1))
    far, violations, counts, identical = _deqp(
        triples, lambda n_ref, n_ora: lo * n_ref <= n_ora <= hi * n_ref)
    ratio = counts[:, 1] / counts[:, 0]
    metrics = {"far_pixels_and_count_violations": float(far + len(violations)),
               "far_pixels": float(far), "count_violations": float(len(violations)),
               "count_ratio.max": float(ratio.max()), "count_ratio.min": float(ratio.min()),
               "count_ratio.max_radius_ge_20": float(ratio[20:].max()),
               "count_ratio.mean_radius_ge_20": float(ratio[20:].mean()),
               "radii_identical": float(identical)}
    details = {"seed": None, "count_ratio_band": list(ANDRES_COUNT_RATIO),
               "radii_outside_count_band": violations[:20]}
    images = {_IMAGE_KEY: rings_picture(
        circle_perimeter, lambda r, c, s: oracle.circle_perimeter(r, c, s, method="andres"))}
    notes = (f"{identical} of {len(counts)} radii identical; {far} pixels farther than 1 px from "
             f"the other set; Andres/midpoint pixel count ratio {ratio.min():.3f}.."
             f"{ratio.max():.3f} (radii >= 20: <= {ratio[20:].max():.4f})")
    return Measurement(metrics, {"andres-algorithm": int(len(counts) - identical)}, details,
                       images, notes)


ZINGL_REASON = ("different algorithms: the midpoint ellipse (regions 1 and 2 of the decision "
                "variable) against Zingl's error-based ellipse, every pixel within 1 px")


# The main value as for Andres circles must be 0; the divergence's measured size: the total
# pixel count ratio midpoint/Zingl, measured 1.0050091 (124,394 against 123,774 pixels; the
# midpoint ellipse has more pixels on 83 ellipses, fewer on 5), the largest relative count
# difference, measured 1/7 (one pixel of 7 at radii (4, 1)), and the ellipses that differ,
# measured 168 of 500. Both values are ratios of integer counts, the same on every run: one
# pixel more or less on either side moves the total ratio by 1 / 123,774 = 8.1e-6, so its band
# is +-4e-6 (half a pixel); any other ratio of counts below 1,000 is 1.4e-4 or more from 1/7,
# so +-1e-6 keeps exactly that one. The midpoint ellipse itself is judged exactly by
# conformance/cases/exact_definitions.py.
ZINGL_TOTAL_RATIO = (1.0050051, 1.0050131)
ZINGL_LARGEST_RELATIVE = (1 / 7 - 1e-6, 1 / 7 + 1e-6)
@case("CIRC-02", scene=f"{N_ELLIPSES} random radii pairs 0..{MAX_ELLIPSE_RADIUS} (seed "
      f"{ELLIPSE_SEED}): uniform, thin, equal, small", oracle="skimage",
      metric="far_pixels_and_count_violations",
      criterion=KnownDivergence(0, 0, ZINGL_REASON),
      expect={"count_ratio.total": Within(*ZINGL_TOTAL_RATIO),
              "count_relative_difference.max": Within(*ZINGL_LARGEST_RELATIVE),
              "rules.zingl-algorithm": Exact(168)},
      covers=("radius-zero", "radii-equal", "radius-thin", "radii-random", "centre-offset"))
def midpoint_ellipse_against_skimage(oracle) -> Measurement:
    """Midpoint ellipse against ellipse_perimeter (Zingl's algorithm): dEQP-style check."""
    pairs = radii_pairs(ELLIPSE_SEED, N_ELLIPSES, MAX_ELLIPSE_RADIUS)
    triples = ((tuple(p), _unique_pixels(ellipse_perimeter(*CENTRE, *p)),
                _unique_pixels(oracle.ellipse_perimeter(*CENTRE, *p))) for p in pairs.tolist())
    far, violations, counts, identical = _deqp(
        triples, lambda n_ref, n_ora: abs(n_ref - n_ora) <= ELLIPSE_COUNT_RELATIVE * n_ora)
    relative = np.abs(counts[:, 0] - counts[:, 1]) / counts[:, 1]
    worst = tuple(pairs[int(np.argmax(relative))].tolist())
    metrics = {"far_pixels_and_count_violations": float(far + len(violations)),
               "far_pixels": float(far), "count_violations": float(len(violations)),
               "ellipses_identical": float(identical), "ellipses": float(len(pairs)),
               "count_relative_difference.max": float(relative.max()),
               "count_ratio.total": float(counts[:, 0].sum() / counts[:, 1].sum()),
               "count_difference.max": float(np.max(counts[:, 0] - counts[:, 1])),
               "count_difference.min": float(np.min(counts[:, 0] - counts[:, 1]))}
    details = {"seed": ELLIPSE_SEED, "count_relative_bound": ELLIPSE_COUNT_RELATIVE,
               "worst_radii": worst, "outside_count_bound": [list(v) for v in violations[:20]]}
    shown = ((30, 12), (6, 28), (20, 20), (29, 1))
    images = {_IMAGE_KEY: pixel_sets_to_rgb(
        (64, 64), concatenated_pixels([ellipse_perimeter(32, 32, a, b) for a, b in shown]),
        concatenated_pixels([oracle.ellipse_perimeter(32, 32, a, b) for a, b in shown]))}
    notes = (f"{identical} of {len(pairs)} ellipses identical; {far} pixels farther than 1 px "
             f"from the other set; count difference at most {relative.max():.3f} of skimage's "
             f"(radii {worst})")
    return Measurement(metrics, {"zingl-algorithm": int(len(pairs) - identical)}, details,
                       images, notes)
