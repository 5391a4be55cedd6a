"""Conformance of the clipping algorithms (CLIP-01..05) against shapely (GEOS).

shapely clips in exact double-precision geometry with a closed window, the same model as the
reference, so end points are compared to 1e-9 and areas to 1e-9 relative. The one convention
difference: where the clipped part of a segment is a single point, shapely returns a Point (the
adapter: None) or, for a zero-length input segment, an empty geometry, while the reference keeps
a point segment ``q0 == q1`` (closed window; a zero-length segment inside must come back as a
point). :func:`conformance.rules.clipping.segment_divergence_rule` names those cases; the inputs
are in :mod:`conformance.inputs.clipping`, the pictures in :mod:`conformance.reporting.images`.

CLIP-03 (Cohen-Sutherland in 3D) is judged by shapely too, through two projections: a point is
in the box exactly when its (x, y) is in the (x, y) rectangle and its (x, z) in the (x, z) one,
so the box keeps the parameters t of the segment that both projected clips keep
(:func:`shapely_clip_3d`).
"""
from __future__ import annotations

import numpy as np

from conformance.inputs.clipping import (
    box_segments,
    convex_polygons,
    far_segments,
    grid_polygons,
    star_polygons,
    window_points,
    window_polygon,
    window_segments,
)
from conformance.judging.criteria import AtMost, Exact
from conformance.judging.measurement import Measurement
from conformance.registry import case
from conformance.reporting.images import (
    clipped_segments_picture,
    draw_window,
    mosaic,
    pixel_sets_to_rgb,
    polygon_tile,
    to_pixels,
    view_around,
)
from conformance.rules.clipping import (
    ENDPOINT_TOLERANCE,
    exact_clip,
    exact_clip_3d,
    kept_outside,
    relative_area_error,
    segment_divergence_rule,
    segment_divergence_rule_3d,
)
from reference_impl.clip import (
    boundary_bridges,
    cohen_sutherland,
    cohen_sutherland_3d,
    cohen_sutherland_simple,
    liang_barsky,
    liang_barsky_simple,
    point_in_window,
    sutherland_hodgman,
)
from reference_impl.geometry.polygon import polygon_area_simple

WINDOW = (-1.5, 0.25, 3.0, 2.75)        # deliberately not integral, not centred on 0
BOX = (-1.5, 0.25, -0.75, 3.0, 2.75, 1.5)  # CLIP-03: (xmin, ymin, zmin, xmax, ymax, zmax)
BOX_SEED = 20265
FAR_SEED, GRID_SEED = 20266, 20267
SEGMENT_SEED, POINT_SEED, CONVEX_SEED, CONCAVE_SEED = 20261, 20262, 20263, 20264
AREA_TOLERANCE = 1e-9       # relative; measured max ~1e-14 (see the cases' metrics)


# ----------------------------------------------------------------------------------------------
# Cases
# ----------------------------------------------------------------------------------------------
def _new_rule_counts() -> dict[str, int]:
    return {"single_point_touch": 0, "zero_length_in_window": 0, "sub_tolerance_piece": 0}


def _max_end_difference(first, second) -> float:
    return float(max(np.max(np.abs(first[0] - second[0])), np.max(np.abs(first[1] - second[1]))))


def _compare_segments(p0, p1, reference, other, covered, applied=None):
    """Rule counts, unclassified disagreements (with up to 5 examples), max end-point error.

    ``applied``, a list, receives ``(index, rule)`` for every disagreement a rule explains.
    """
    rules, unclassified, error, examples = _new_rule_counts(), 0, 0.0, []
    for i, (a, b, ref, oth, cov) in enumerate(zip(p0, p1, reference, other, covered)):
        if ref is not None and oth is not None:
            error = max(error, _max_end_difference(ref, oth))
        elif (ref is None) != (oth is None):
            rule = segment_divergence_rule(a, b, ref, oth, bool(cov), WINDOW)
            if rule is not None:
                rules[rule] += 1
                if applied is not None:
                    applied.append((i, rule))
                continue
            unclassified += 1
            if len(examples) < 5:
                examples.append({"p0": a.tolist(), "p1": b.tolist(),
                                 "reference": None if ref is None else [q.tolist() for q in ref],
                                 "other": None if oth is None else [q.tolist() for q in oth]})
    return rules, unclassified, error, examples


def _vectorised_mismatches(clip_segments, p0, p1, reference) -> int:
    """Segments where the vectorised form differs from the scalar one by even one bit."""
    accepted, q0, q1 = clip_segments(p0, p1, WINDOW)
    scalar = np.array([r is not None for r in reference])
    ends = [np.array([r[k] if r is not None else (np.nan, np.nan) for r in reference])
            for k in (0, 1)]
    same = np.all(q0 == ends[0], axis=1) & np.all(q1 == ends[1], axis=1)
    return int(np.sum(accepted != scalar) + np.sum(accepted & scalar & ~same))


def _segment_case(oracle, clip, clip_segments, other_clip, other_name) -> Measurement:
    p0, p1 = window_segments(SEGMENT_SEED, 10_000, WINDOW)
    reference = [clip(a, b, WINDOW) for a, b in zip(p0, p1)]
    shapely_result = [oracle.clip_segment(a, b, WINDOW) for a, b in zip(p0, p1)]
    points = np.array([r[0] if r is not None else a for r, a in zip(reference, p0)])
    vertices = window_polygon(WINDOW)
    covered = (np.asarray(oracle.point_in_polygon(points, vertices))
               | np.asarray(oracle.on_boundary(points, vertices)))
    applied: list[tuple[int, str]] = []     # (segment index, rule), filled by the comparison
    rules, unclassified, value, examples = _compare_segments(p0, p1, reference, shapely_result,
                                                             covered, applied)
    batch_mismatch = _vectorised_mismatches(clip_segments, p0, p1, reference)
    # The other reference algorithm, judged by the same rules (named from the side that kept
    # something; both sides' points lie in the window by construction).
    other = [other_clip(a, b, WINDOW) for a, b in zip(p0, p1)]
    kept_first = [(r, o) if r is not None else (o, r) for r, o in zip(reference, other)]
    cross_rules, cross_unclassified, cross_error, _ = _compare_segments(
        p0, p1, [k for k, _ in kept_first], [d for _, d in kept_first], np.ones(len(p0), bool))
    predicted = _single_point_predictions(p0, p1, reference, applied)
    far = kept_outside([clip(a, b, WINDOW) for a, b in zip(*far_segments(FAR_SEED, 2000, WINDOW))],
                       WINDOW)
    metrics = {"max_endpoint_error": value, "accept_reject_disagreements": float(unclassified),
               "classified_disagreements": float(sum(rules.values())),
               "accepted": float(sum(r is not None for r in reference)),
               "segments": float(len(p0)), "vectorised_vs_scalar_mismatches": float(batch_mismatch),
               f"vs_{other_name}.accept_reject_disagreements": float(cross_unclassified),
               f"vs_{other_name}.max_endpoint_difference": cross_error,
               "kept_outside_window": float(kept_outside(reference, WINDOW)),
               "far.kept_outside_window": float(far), **predicted}
    notes = (f"accept/reject disagreements with shapely: {sum(rules.values())} explained by the "
             f"single-point rules {rules}, {unclassified} not; max end-point error {value:.3g}; "
             f"{batch_mismatch} vectorised/scalar mismatches; {cross_unclassified} unexplained "
             f"disagreements with {other_name} (max end-point difference {cross_error:.3g})")
    return Measurement(metrics, rules,
                       {"seed": SEGMENT_SEED, "window": WINDOW,
                        f"divergence_rules_vs_{other_name}": cross_rules,
                        "unclassified_examples": examples},
                       {"segments (white both, red reference only, cyan shapely only)":
                            clipped_segments_picture(p0, p1, reference, shapely_result,
                                                     WINDOW)},
                       notes)


def _single_point_predictions(p0, p1, reference, applied) -> dict[str, float]:
    """The single-point rules against exact arithmetic (:func:`exact_clip`).

    - ``exact.point_lost``: segments of which the closed window keeps exactly one point (a
      zero-length segment in it, or a touch) and the reference returns nothing: the closed
      window says it must keep that point (a point segment, or a piece shorter than the
      tolerance where rounding moves the touch);
    - ``exact.excused_piece``: disagreements a rule excused although the exact piece is longer
      than the tolerance: a rule excuses only what rounding can decide;
    - ``exact.zero_length_not_excused``: zero-length segments in the window that the
      ``zero_length_in_window`` rule did not name (shapely always drops them, so each one must
      differ).
    """
    exact = [exact_clip(a, b, WINDOW) for a, b in zip(p0, p1)]
    zero = [bool(np.array_equal(a, b)) for a, b in zip(p0, p1)]
    zero_in = sum(k == "point" and z for (k, _), z in zip(exact, zero))
    named = sum(rule == "zero_length_in_window" for _, rule in applied)
    return {"exact.single_points": float(sum(k == "point" for k, _ in exact)),
            "exact.zero_length_in_window": float(zero_in),
            "exact.point_lost": float(sum(k == "point" and r is None
                                          for (k, _), r in zip(exact, reference))),
            "exact.excused_piece": float(sum(exact[i][1] > ENDPOINT_TOLERANCE
                                             for i, _ in applied)),
            "exact.zero_length_not_excused": float(zero_in - named)}


def _segment_expectations(other_name: str) -> dict:
    """Every accept/reject disagreement explained by a rule, the vectorised form equal to the
    scalar one bit for bit, the other algorithm agreeing, the single-point rules applying
    exactly where exact arithmetic predicts them, and every kept end point in the closed window
    (exact float comparisons: a cut end point is put on its boundary, not an ulp beyond), on
    the random segments and on segments from 1e12 to 1e100 away (:func:`far_segments`)."""
    return {"accept_reject_disagreements": Exact(0), "vectorised_vs_scalar_mismatches": Exact(0),
            f"vs_{other_name}.accept_reject_disagreements": Exact(0),
            f"vs_{other_name}.max_endpoint_difference": AtMost(ENDPOINT_TOLERANCE),
            "exact.point_lost": Exact(0), "exact.excused_piece": Exact(0),
            "exact.zero_length_not_excused": Exact(0), "kept_outside_window": Exact(0),
            "far.kept_outside_window": Exact(0)}


@case("CLIP-02", scene=f"10,000 random segments (seed {SEGMENT_SEED}) against window {WINDOW}: "
      "generic, inside, outside, through corners, touching or along a boundary, zero-length, "
      "vertical, horizontal", oracle="shapely", metric="max_endpoint_error",
      criterion=AtMost(ENDPOINT_TOLERANCE), expect=_segment_expectations("liang_barsky"),
      covers=("segments-random", "inside-outside", "through-corner", "on-boundary",
              "zero-length", "far-end-points"))
def cohen_sutherland_against_shapely(oracle) -> Measurement:
    """Cohen-Sutherland (scalar, and its vectorised form) against shapely's LineString & box.

    Every accept/reject decision must agree except where a documented rule explains it (the
    clipped part is a single point); end points agree to 1e-9. Also reports the difference to
    Liang-Barsky on the same segments.
    """
    return _segment_case(oracle, cohen_sutherland_simple, cohen_sutherland, liang_barsky_simple,
                         "liang_barsky")


@case("CLIP-04", scene=f"10,000 random segments (seed {SEGMENT_SEED}) against window {WINDOW}: "
      "generic, inside, outside, through corners, touching or along a boundary, zero-length, "
      "vertical, horizontal", oracle="shapely", metric="max_endpoint_error",
      criterion=AtMost(ENDPOINT_TOLERANCE), expect=_segment_expectations("cohen_sutherland"),
      covers=("segments-random", "through-corner", "on-boundary", "zero-length", "far-end-points"))
def liang_barsky_against_shapely(oracle) -> Measurement:
    """Liang-Barsky (scalar, and its vectorised form) against shapely's LineString & box.

    Same rules as the Cohen-Sutherland case; also reports the difference to Cohen-Sutherland.
    """
    return _segment_case(oracle, liang_barsky_simple, liang_barsky, cohen_sutherland_simple,
                         "cohen_sutherland")


# ----------------------------------------------------------------------------------------------
# CLIP-03: Cohen-Sutherland in 3D
# ----------------------------------------------------------------------------------------------
def shapely_clip_3d(oracle, p0, p1, box=BOX):
    """The part of the 3D segment p0-p1 in the box, from shapely's 2D clips of its (x, y) and
    (x, z) projections: ``(q0, q1)`` or None (nothing, or a single point of a segment of
    positive length, as the 2D adapter); a zero-length segment in the box comes back as itself.

    A projection of positive length keeps a parameter interval of the segment; a projection that
    is a point keeps all of it or nothing (shapely's covers of the rectangle).
    """
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    t_lo, t_hi = 0.0, 1.0
    for axes in ((0, 1), (0, 2)):
        window = (box[axes[0]], box[axes[1]], box[3 + axes[0]], box[3 + axes[1]])
        a, b = p0[list(axes)], p1[list(axes)]
        d = b - a
        if not np.any(d):
            rectangle = window_polygon(window)
            covered = (bool(np.asarray(oracle.point_in_polygon(a[None], rectangle))[0])
                       or bool(np.asarray(oracle.on_boundary(a[None], rectangle))[0]))
            if not covered:
                return None
            continue
        piece = oracle.clip_segment(a, b, window)
        if piece is None:
            return None
        ta, tb = sorted(float(np.dot(q - a, d) / np.dot(d, d)) for q in piece)
        t_lo, t_hi = max(t_lo, ta), min(t_hi, tb)
    if t_lo >= t_hi and np.any(p0 != p1):
        return None
    return p0 + t_lo * (p1 - p0), p0 + t_hi * (p1 - p0)


@case("CLIP-03", scene=f"4,000 random 3D segments (seed {BOX_SEED}) against box {BOX}: "
      "generic, inside, beyond a face, through a corner, ending on a face, in a face plane, "
      "zero-length, axis-parallel", oracle="shapely", metric="max_endpoint_error",
      criterion=AtMost(ENDPOINT_TOLERANCE),
      expect={"accept_reject_disagreements": Exact(0), "exact.point_lost": Exact(0),
              "exact.excused_piece": Exact(0), "kept_outside_box": Exact(0)},
      covers=("segments-random", "through-corner", "on-boundary", "zero-length"))
def cohen_sutherland_3d_against_shapely(oracle) -> Measurement:
    """Cohen-Sutherland with 6-bit outcodes against shapely's clips of two projections.

    Same rules as in 2D: accept/reject disagreements only where the kept part is a single point
    or a piece below the tolerance, and only where exact arithmetic says the box keeps a single
    point or less than the tolerance; kept end points in the closed box.
    """
    p0, p1 = box_segments(BOX_SEED, 4000, BOX)
    reference = [cohen_sutherland_3d(a, b, BOX) for a, b in zip(p0, p1)]
    theirs = [shapely_clip_3d(oracle, a, b) for a, b in zip(p0, p1)]
    exact = [exact_clip_3d(a, b, BOX) for a, b in zip(p0, p1)]
    rules: dict[str, float] = {"single_point": 0, "sub_tolerance_piece": 0}
    examples: list[dict] = []
    error, unclassified, excused = 0.0, 0, 0
    for i, (a, b, ref, oth) in enumerate(zip(p0, p1, reference, theirs)):
        if ref is not None and oth is not None:
            error = max(error, _max_end_difference(ref, oth))
        elif (ref is None) != (oth is None):
            rule = segment_divergence_rule_3d(a, b, ref, oth, BOX)
            if rule is None:
                unclassified += 1
                if len(examples) < 5:
                    examples.append({"p0": a.tolist(), "p1": b.tolist(),
                                     "reference": None if ref is None else
                                     [q.tolist() for q in ref],
                                     "shapely": None if oth is None else [q.tolist() for q in oth]})
                continue
            rules[rule] += 1
            excused += exact[i][1] > ENDPOINT_TOLERANCE
    lo, hi = np.array(BOX[:3]), np.array(BOX[3:])
    ends = np.array([q for r in reference if r is not None for q in r]).reshape(-1, 3)
    outside = np.any((ends < lo) | (ends > hi), axis=1)
    metrics = {"max_endpoint_error": error, "accept_reject_disagreements": float(unclassified),
               "accepted": float(sum(r is not None for r in reference)),
               "segments": float(len(p0)),
               "exact.single_points": float(sum(k == "point" for k, _ in exact)),
               "exact.point_lost": float(sum(k == "point" and r is None
                                             for (k, _), r in zip(exact, reference))),
               "exact.excused_piece": float(excused), "kept_outside_box": float(outside.sum())}
    notes = (f"accept/reject disagreements with shapely: {sum(rules.values())} explained by the "
             f"single-point rules {rules}, {unclassified} not; max end-point error {error:.3g}")
    return Measurement(metrics, rules, {"seed": BOX_SEED, "box": BOX,
                                        "unclassified_examples": examples}, {}, notes)


@case("CLIP-01", scene=f"20,000 points (seed {POINT_SEED}) around window {WINDOW}, a quarter "
      "exactly on its edges or corners, some one ulp off an edge", oracle="shapely",
      metric="differing_points", criterion=Exact(0),
      covers=("points-random", "on-edge", "ulp-off-edge"))
def point_in_window_against_shapely(oracle) -> Measurement:
    """The closed point/window test against shapely's covers (contains or touches) of the box."""
    points = window_points(POINT_SEED, WINDOW)
    reference = point_in_window(points, WINDOW)
    vertices = window_polygon(WINDOW)
    covers = (np.asarray(oracle.point_in_polygon(points, vertices))
              | np.asarray(oracle.on_boundary(points, vertices)))
    differing = int(np.sum(reference != covers))
    size = 256
    view = view_around(WINDOW, 0.5)
    shown = points[:: 8]
    ref_px = to_pixels(shown[reference[:: 8]], view, size)
    ora_px = to_pixels(shown[covers[:: 8]], view, size)
    rgb = pixel_sets_to_rgb((size, size), ref_px, ora_px)
    draw_window(rgb, view, WINDOW)
    return Measurement({"differing_points": float(differing), "points": float(len(points)),
                        "inside_or_on_edge": float(reference.sum()),
                        "on_boundary": float(np.sum(np.asarray(oracle.on_boundary(points,
                                                                                  vertices))))},
                       {}, {"seed": POINT_SEED, "window": WINDOW},
                       {"points kept (white both, red reference only, cyan shapely only)": rgb},
                       f"{differing} of {len(points)} points classified differently")


def _measure_polygons(oracle, polygons):
    """Per polygon: relative area error, bridge pairs, and shapely's number of pieces; plus up
    to 6 pictures of each kind, and how many clipped polygons repeat a vertex other than a window
    corner (a crossing output twice, which its docstring rules out; a corner does come twice where
    a concave subject goes round it outside: the spike out to the corner and back)."""
    errors, bridges, pieces, tiles = [], [], [], {"plain": [], "bridged": []}
    repeated = 0
    corners = window_polygon(WINDOW)
    for subject in polygons:
        clipped = sutherland_hodgman(subject, WINDOW)
        # (a subject touching the window at one vertex leaves that vertex alone: no repetition)
        twice = clipped[np.all(clipped == np.roll(clipped, -1, axis=0), axis=1)
                        & (len(clipped) > 1)]
        repeated += bool(np.any(~np.any(np.all(twice[:, None] == corners[None], axis=2), axis=1)))
        area = polygon_area_simple(clipped)
        errors.append(relative_area_error(area, oracle.clip_polygon_area(subject, WINDOW)))
        found = boundary_bridges(clipped, WINDOW)
        bridges.append(len(found))
        pieces.append(oracle.clip_polygon_parts(subject, WINDOW))
        kind = "bridged" if len(found) else "plain"
        if len(tiles[kind]) < 6 and area > 0:
            tiles[kind].append(polygon_tile(subject, clipped, WINDOW, bridges=found))
    return np.array(errors), np.array(bridges), np.array(pieces), tiles, repeated


# The seeded subjects of the CLIP-05 cases against shapely: name -> (seed, subjects drawn for
# an oracle, whose validity test the grid's polygons need).
SUBJECTS = {
    "convex": (CONVEX_SEED, lambda oracle: convex_polygons(CONVEX_SEED, 2000, WINDOW)),
    "concave": (CONCAVE_SEED, lambda oracle: star_polygons(CONCAVE_SEED, 1000, WINDOW)),
    "on_boundary": (GRID_SEED,
                    lambda oracle: grid_polygons(oracle.is_valid, GRID_SEED, 1000, WINDOW)),
}


def measure_polygons(oracle, subjects: str) -> Measurement:
    """Shoelace area of the Sutherland-Hodgman result against shapely's intersection area, for
    each polygon of ``SUBJECTS[subjects]``, with the bridge edges the single vertex list
    carries."""
    seed, draw = SUBJECTS[subjects]
    polygons = draw(oracle)
    errors, bridges, pieces, tiles, repeated = _measure_polygons(oracle, polygons)
    value, bridged = float(errors.max()), int(np.sum(bridges > 0))
    multipart = pieces > 1
    metrics = {"max_relative_area_error": value, "mean_relative_area_error": float(errors.mean()),
               "polygons": float(len(polygons)), "polygons_with_bridge_edges": float(bridged),
               "bridge_edge_pairs": float(bridges.sum()),
               "shapely_multipolygons": float(multipart.sum()),
               "shapely_multipolygon_where_bridged": float(np.sum(multipart & (bridges > 0))),
               "multipolygon_without_bridge": float(np.sum(multipart & (bridges == 0))),
               "polygons_with_repeated_vertex_off_corner": float(repeated)}
    details = {"seed": seed, "window": WINDOW,
               "divergence": ("single vertex list with overlapping boundary edges (reference) "
                              "versus several polygons (shapely); same area")}
    images = {name: mosaic(found) for name, found in
              (("subject grey, clipped green, window yellow", tiles["plain"]),
               ("bridge edges in red", tiles["bridged"])) if found}
    notes = (f"max relative area error {value:.3g}; {bridged} of {len(polygons)} clipped "
             f"polygons carry zero-area bridge edges along the window boundary; shapely returns "
             f"a MultiPolygon for {int(multipart.sum())} subjects, "
             f"{int(metrics['shapely_multipolygon_where_bridged'])} of them bridged")
    return Measurement(metrics, {"bridge_edges_along_window_boundary": bridged}, details,
                       images, notes)


# The CLIP-05 cases against shapely, one for each family of subjects (measure_polygons):
# (subjects, case name, scene, expectations, description).
POLYGON_CASES = (
    # A convex polygon meets a rectangle in one convex piece: no bridge may appear.
    ("convex", "sutherland_hodgman_convex_against_shapely",
     f"2,000 random convex polygons, 3-24 vertices (seed {CONVEX_SEED})",
     {"rules.bridge_edges_along_window_boundary": Exact(0), "shapely_multipolygons": Exact(0),
      "polygons_with_repeated_vertex_off_corner": Exact(0)},
     "Shoelace area of the Sutherland-Hodgman result against shapely's intersection area."),
    # Sutherland-Hodgman returns one vertex list, so where the intersection falls apart
    # (shapely: a MultiPolygon) the pieces must come joined by bridges along the window
    # boundary: a multipolygon without a bridge is a lost piece. A subject that goes round a
    # window corner outside leaves a spike out to that corner and back, a bridge too. Measured:
    # 143 of the 1,000 subjects bridged, 130 of them multipolygons in shapely (the other 13 are
    # corner spikes).
    ("concave", "sutherland_hodgman_concave_against_shapely",
     f"1,000 random star-shaped concave polygons, 5-29 vertices (seed {CONCAVE_SEED})",
     {"multipolygon_without_bridge": Exact(0),
      "rules.bridge_edges_along_window_boundary": Exact(143),
      "polygons_with_repeated_vertex_off_corner": Exact(0)},
     "Concave subjects: areas still agree, but the output may carry zero-area bridge edges."),
    # Vertices and edges exactly on the window's boundary lines: where Sutherland-Hodgman's four
    # cases meet their limit (an end on the boundary is inside, and is its own crossing, so no
    # vertex may come twice but a corner). Measured: 158 of the 1,000 subjects bridged; shapely
    # finds 106 multipolygons, 59 of them bridged: the other pieces touch at a vertex on the
    # boundary, through which the single vertex list passes without a bridge.
    ("on_boundary", "sutherland_hodgman_on_boundary_against_shapely",
     f"1,000 random simple polygons on the 1/4 grid of the window's edges (seed {GRID_SEED})",
     {"polygons_with_repeated_vertex_off_corner": Exact(0),
      "rules.bridge_edges_along_window_boundary": Exact(158)},
     "Subjects with vertices on the window's boundary lines: areas, bridges, no vertex twice."),
)
# The input-domain region each set of subjects reaches (docs/input-domains.md).
SUBJECT_REGIONS = {"convex": ("convex-subject",), "concave": ("concave-subject",),
                   "on_boundary": ("vertices-on-boundary",)}
for _subjects, _name, _scene, _expect, _description in POLYGON_CASES:
    case("CLIP-05", scene=f"{_scene}, window {WINDOW}", oracle="shapely",
         metric="max_relative_area_error", criterion=AtMost(AREA_TOLERANCE), expect=_expect,
         name=_name, params={"subjects": _subjects}, description=_description,
         covers=SUBJECT_REGIONS[_subjects])(measure_polygons)
