"""Conformance of polygon filling (FILL-01..FILL-06) against scikit-image and shapely.

What each side does on the boundary, which is the only place the definitions differ:

- scikit-image 0.26 (``skimage/_shared/geometry.pyx``, ``point_in_polygon``, after O'Rourke,
  *Computational Geometry in C*, 7.4) tests a point by counting crossings of the half-lines to
  its right and to its left: a point within 1e-12 of a vertex is VERTEX, a point whose left and
  right crossing counts differ in parity is EDGE, otherwise odd right crossings mean INSIDE.
  ``points_in_poly`` and ``draw.polygon`` keep INSIDE, VERTEX and EDGE: the *closed* polygon,
  with the even-odd rule. A crossing point of a self-intersecting polygon lies on two edges, so
  its left/right parities agree and it is decided by parity, not as EDGE.
- shapely (GEOS) ``contains`` is the strict interior; ``touches`` the boundary (exact predicates).
- The reference: FILL-01 and FILL-02 report boundary points outside (strict); FILL-03 and the
  FILL-05 scan-line use the half-open rule (a point on a left/lower edge is in, on a right/upper
  edge out: top-left on screen).

So every difference must be a point (or pixel centre) on the boundary. The rules of
:mod:`conformance.rules.fill` decide that independently of both sides: :func:`boundary_rule`,
exactly (a vertex, or a point on the half-integer grid of an integer polygon lying on an edge),
or, where only rounding separates a point from an edge, within ``BOUNDARY_TOLERANCE`` times the
polygon's size. :func:`classify_differences` counts the differences per rule (which side says
inside); only the side the two conventions allow may say inside on the boundary (skimage
against every reference test; the reference's half-open FILL-03 against shapely; neither for
the strict FILL-01/02 against shapely). A difference anywhere else, or on the boundary the other
way round, is unclassified and fails the case. And where the geometry decides it exactly (points
on the boundary of integer polygons), the reference's answer must be its own convention's
(:func:`predicted_boundary_inside`): a strict test that became closed, or a half-open rule facing
the other way, fails even where the oracle's convention would excuse it. FILL-04 disagreements
are allowed only at near-collinear float vertices (:func:`near_collinear_rule`); FILL-06 must
match exactly (no boundary question arises). The seeded polygons, points and flood images are
:mod:`conformance.inputs.fill`'.

FILL-04 asks shapely's adapter for validity, orientation and convexity (``is_valid``,
``is_ccw``, ``is_convex``).
"""
from __future__ import annotations

import numpy as np

from conformance.inputs.fill import POLYGON_KINDS as KINDS
from conformance.inputs.fill import fill_polygons, flood_images, sample_points
from conformance.judging.criteria import AtMost, Exact
from conformance.judging.measurement import Measurement
from conformance.judging.refusals import refusals_missed
from conformance.registry import case
from conformance.reporting.images import centres_picture, pixel_sets_to_rgb
from conformance.rules.fill import (
    OFF_BOUNDARY,
    ON_BOUNDARY,
    boundary_rule,
    classify_differences,
    near_collinear_rule,
    on_half_integer_grid,
    predicted_boundary_inside,
    unexplained_differences,
)
from oracles.exact_arithmetic import shoelace
from reference_impl.geometry.polygon import distance_to_boundary
from reference_impl.raster.point_in_polygon import (
    on_polygon_boundary,
    point_in_convex_polygon,
    point_in_polygon_crossings,
    point_in_polygon_winding,
)
from reference_impl.raster.polygon_shape import is_convex, polygon_orientation
from reference_impl.raster.scanline_fill import polygon, polygon_simple
from reference_impl.raster.seed_fill import seed_fill_scanline, seed_fill_stack

POLYGON_SEED, POINT_SEED, ORIENTATION_SEED, FLOOD_SEED = 7605, 7606, 7607, 7608
GRID = 64                    # FILL-05 image size; polygons reach 15 % beyond it on every side
FLOOD_SIZE = 96
# Disagreements at near-collinear float vertices (rounding decides the turn): measured 1 on
# the FILL-04 set (one of 88 polygons with inserted float midpoints); the rule may excuse no
# more than that.
NEAR_COLLINEAR_MEASURED = 1


def _shapely_predicate(oracle, name: str, vertices) -> bool:
    """``is_valid``, ``is_ccw`` or ``is_convex`` from the shapely adapter."""
    return bool(getattr(oracle, name)(vertices))


# ----------------------------------------------------------------------------------------------
# FILL-01..03: point in polygon
# ----------------------------------------------------------------------------------------------
def _oracle_inside(oracle, vertices):
    """The oracle's point test for ``vertices`` (:func:`_oracle_test`), as ``inside(points)``."""
    test = _oracle_test(oracle)
    return lambda points: test(points, vertices)


def _points_case(oracle, test, kinds, convention: str, simple_only: bool,
                 allowed: tuple[str, ...]) -> Measurement:
    rng = np.random.default_rng(POINT_SEED)
    polygons = [p for p in fill_polygons(POLYGON_SEED, 150, GRID) if p[0] in kinds]
    rules: dict[str, float] = {"boundary_oracle_inside": 0, "boundary_reference_inside": 0,
                               "near_boundary_rounding": 0}
    examples: list[dict] = []
    unclassified, points_total, boundary_points, skipped = 0, 0, 0, 0
    exact_boundary, against = 0, 0
    nearest_off_boundary = np.inf
    picture = None
    for kind, integer, vertices in polygons:
        if simple_only and not _shapely_predicate(oracle, "is_valid", vertices):
            skipped += 1
            continue
        points = sample_points(rng, vertices)
        reference = np.asarray(test(points, vertices), bool)
        inside = _oracle_inside(oracle, vertices)
        truth = np.asarray(inside(points), bool)
        labels = boundary_rule(points, vertices)
        boundary = labels != OFF_BOUNDARY
        counts, missed = classify_differences(reference, truth, labels, allowed)
        for rule, n in counts.items():
            rules[rule] += n
        unclassified += missed
        points_total += len(points)
        boundary_points += int(boundary.sum())
        # The convention is checked where the geometry decides it exactly: polygons with
        # integer vertices (a float polygon's vertex can have edges too flat for the nudge).
        on = (labels == ON_BOUNDARY) & on_half_integer_grid(vertices)
        exact_boundary += int(on.sum())
        against += int(np.sum(reference[on] != predicted_boundary_inside(inside, points[on],
                                                                         convention)))
        distances = distance_to_boundary(points[~boundary], vertices)
        nearest_off_boundary = min(nearest_off_boundary, float(distances.min(initial=np.inf)))
        if missed and len(examples) < 5:
            bad = np.flatnonzero(unexplained_differences(reference, truth, labels, allowed))[0]
            examples.append({"kind": kind, "vertices": vertices.tolist(),
                             "point": points[bad].tolist(), "reference": bool(reference[bad])})
        if picture is None and integer and kind == kinds[-1]:
            picture = centres_picture(test, _oracle_test(oracle), vertices, GRID)
    details = {"seed": {"polygons": POLYGON_SEED, "points": POINT_SEED},
               "unclassified_examples": examples, "polygons_skipped_invalid": skipped,
               "reference_boundary_rule": _BOUNDARY_WORDS[convention],
               "allowed_boundary_rules": list(allowed)}
    metrics = {"unclassified": float(unclassified), "points": float(points_total),
               "polygons": float(len(polygons) - skipped),
               "boundary_points": float(boundary_points),
               "boundary.exact_points": float(exact_boundary),
               "boundary.against_convention": float(against),
               "nearest_off_boundary_distance": nearest_off_boundary}
    images = {} if picture is None else {
        "pixel centres inside (white both, red reference only, cyan oracle only)": picture}
    notes = (f"{unclassified} differences off the boundary or on it against the pair's "
             f"conventions (allowed: {', '.join(allowed) or 'none'}); boundary differences "
             f"{rules}; {against} of {exact_boundary} points exactly on the boundary against "
             f"the reference's rule ({_BOUNDARY_WORDS[convention]})")
    return Measurement(metrics, rules, details, images, notes)


def _oracle_test(oracle):
    """The oracle's point test as ``test(points, vertices)``: skimage's closed points_in_poly,
    or shapely's strict contains."""
    if oracle.name == "skimage":
        return oracle.points_in_poly
    return oracle.point_in_polygon


_BOUNDARY_WORDS = {
    "strict": "the reference's FILL-01/02 report boundary points outside",
    "half-open": "the reference's FILL-03 half-open rule keeps left/lower edges, drops right/upper"}
# Which boundary differences each pair of conventions explains (classify_differences): skimage
# fills the closed polygon, so only it may say inside on the boundary; shapely's contains is
# strict, so against the strict FILL-01/02 none may differ, against the half-open FILL-03 only
# the reference may say inside.
_CLOSED_ORACLE = ("boundary_oracle_inside",)
# Every case: no unexplained difference, and every point exactly on the boundary where the
# reference's own convention puts it (boundary.against_convention), so that a strict test made
# closed, or a half-open one facing the other way, fails against any oracle.
_POINT_EXPECT = {"boundary.against_convention": Exact(0)}


@case("FILL-01", scene=f"50 random convex polygons (seed {POLYGON_SEED}, half with integer "
      f"vertices) x ~700 points each (seed {POINT_SEED}): random, grid, vertices, edge midpoints",
      oracle="skimage", metric="unclassified", criterion=Exact(0),
      expect=_POINT_EXPECT,
      covers=("points-random", "on-vertex", "on-edge", "orientation-both"))
def convex_test_against_skimage(oracle) -> Measurement:
    """Half-plane test (outward normals) against skimage.measure.points_in_poly (closed)."""
    return _points_case(oracle, point_in_convex_polygon, ("convex",), "strict", False,
                        _CLOSED_ORACLE)


@case("FILL-01", scene=f"50 random convex polygons (seed {POLYGON_SEED}) x ~700 points each "
      f"(seed {POINT_SEED})", oracle="shapely", metric="unclassified", criterion=Exact(0),
      expect=_POINT_EXPECT,
      covers=("points-random", "on-vertex", "on-edge", "orientation-both"))
def convex_test_against_shapely(oracle) -> Measurement:
    """Half-plane test against shapely contains (strict interior: boundary points agree too)."""
    return _points_case(oracle, point_in_convex_polygon, ("convex",), "strict", True, ())


def _even_odd_winding(points, vertices):
    return point_in_polygon_winding(points, vertices, rule="evenodd")


@case("FILL-02", scene=f"150 random convex, star-shaped and self-intersecting polygons (seed "
      f"{POLYGON_SEED}) x ~700 points (seed {POINT_SEED}); even-odd winding",
      oracle="skimage", metric="unclassified", criterion=Exact(0),
      expect=_POINT_EXPECT,
      covers=("points-random", "on-vertex", "on-edge", "self-intersecting"))
def winding_test_against_skimage(oracle) -> Measurement:
    """Angle (winding) test, even-odd (skimage's parity), against points_in_poly."""
    return _points_case(oracle, _even_odd_winding, KINDS, "strict", False, _CLOSED_ORACLE)


@case("FILL-02", scene=f"simple polygons among 150 random ones (seed {POLYGON_SEED}; shapely "
      f"is_valid) x ~700 points (seed {POINT_SEED}); non-zero winding",
      oracle="shapely", metric="unclassified", criterion=Exact(0),
      expect=_POINT_EXPECT,
      covers=("points-random", "on-vertex", "on-edge"))
def winding_test_against_shapely(oracle) -> Measurement:
    """Angle (winding) test, non-zero rule, against shapely contains on valid polygons."""
    return _points_case(oracle, point_in_polygon_winding, KINDS, "strict", True, ())


@case("FILL-03", scene=f"150 random convex, star-shaped and self-intersecting polygons (seed "
      f"{POLYGON_SEED}) x ~700 points (seed {POINT_SEED})", oracle="skimage",
      metric="unclassified", criterion=Exact(0), expect=_POINT_EXPECT,
      covers=("points-random", "vertex-on-ray", "on-edge", "self-intersecting"))
def crossing_test_against_skimage(oracle) -> Measurement:
    """Crossing count (half-open rule) against points_in_poly (closed, even-odd)."""
    return _points_case(oracle, point_in_polygon_crossings, KINDS, "half-open", False,
                        _CLOSED_ORACLE)


@case("FILL-03", scene=f"simple polygons among 150 random ones (seed {POLYGON_SEED}) x ~700 "
      f"points (seed {POINT_SEED})", oracle="shapely", metric="unclassified", criterion=Exact(0),
      expect=_POINT_EXPECT,
      covers=("points-random", "vertex-on-ray", "on-edge"))
def crossing_test_against_shapely(oracle) -> Measurement:
    """Crossing count (half-open rule) against shapely contains (strict interior)."""
    return _points_case(oracle, point_in_polygon_crossings, KINDS, "half-open", True,
                        ("boundary_reference_inside",))


# ----------------------------------------------------------------------------------------------
# FILL-02, FILL-03, FILL-05: polygons without area, and polygons outside the image
# ----------------------------------------------------------------------------------------------
# (rows, cols): no vertex, one, two (a segment), three collinear, and triangles wholly beyond
# each side of an 8 x 8 image. None encloses a pixel centre of the image; skimage draws the
# vertex pixels of the zero-area ones (its boundary pixels), the course's fill none.
DEGENERATE_POLYGONS: tuple[tuple[list[int], list[int]], ...] = (
    ([], []), ([3], [4]), ([1, 5], [1, 5]), ([1, 2, 3], [1, 2, 3]), ([20, 22, 25], [1, 5, 2]),
    ([-5, -3, -6], [1, 5, 2]), ([1, 5, 2], [20, 22, 25]), ([1, 5, 2], [-9, -12, -20]))
DEGENERATE_SHAPE = (8, 8)


def _on_closed_segment(p, a, b) -> bool:
    """Whether the integer point ``p`` lies on the closed segment ``ab`` (exact integers:
    collinear, and within the segment's box)."""
    cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    return cross == 0 and min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) \
        and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


_DEGENERATE_SCENE = (f"{len(DEGENERATE_POLYGONS)} polygons: no vertex, one, two, three "
                     f"collinear, triangles beyond each side of an 8x8 image")


@case("FILL-05", scene=_DEGENERATE_SCENE, oracle="exact", metric="pixels", criterion=Exact(0),
      expect={"arrays_unequal": Exact(0)}, covers=("degenerate-polygon", "beyond-image"))
def degenerate_polygons_fill_exact(oracle) -> Measurement:
    """The scan-line fill of polygons with no area or wholly outside the image draws no pixel:
    ``rr`` and ``cc`` both empty."""
    pixels = unequal = 0
    for rows, cols in DEGENERATE_POLYGONS:
        rr, cc = polygon(np.array(rows, float), np.array(cols, float), shape=DEGENERATE_SHAPE)
        pixels += max(len(rr), len(cc))
        unequal += len(rr) != len(cc)
    return Measurement({"pixels": float(pixels), "arrays_unequal": float(unequal)}, {},
                       {"seed": None, "polygons": len(DEGENERATE_POLYGONS)}, {},
                       f"{pixels} pixels drawn over {len(DEGENERATE_POLYGONS)} polygons of no "
                       f"area or beyond the image")


@case("FILL-02", scene=_DEGENERATE_SCENE + ", the integer points of [-1, 6]^2", oracle="exact",
      metric="inside_points", criterion=Exact(0),
      expect={"boundary_points_differing": Exact(0)}, covers=("degenerate-polygon",))
def degenerate_polygons_points_exact(oracle) -> Measurement:
    """The point tests (winding, crossings) put no point inside a polygon without area, and
    the boundary test puts a point on one exactly where it lies on a closed edge (every point
    of a one-vertex polygon's vertex, of a segment's; none of an empty polygon)."""
    inside = differing = 0
    grid = [(x, y) for x in range(-1, 7) for y in range(-1, 7)]
    points = np.array(grid, float)
    for rows, cols in DEGENERATE_POLYGONS[:4]:
        vertices = np.column_stack([cols, rows]).astype(float).reshape(-1, 2)
        for test in (point_in_polygon_winding, point_in_polygon_crossings):
            inside += int(test(points, vertices).sum())
        corners = list(zip(cols, rows))
        edges = list(zip(corners, corners[1:] + corners[:1]))
        expected = np.array([any(_on_closed_segment(p, a, b) for a, b in edges) for p in grid])
        differing += int((on_polygon_boundary(points, vertices) != expected).sum())
    return Measurement({"inside_points": float(inside),
                        "boundary_points_differing": float(differing)}, {},
                       {"seed": None, "polygons": 4}, {},
                       f"{inside} points inside the polygons without area; {differing} "
                       f"boundary answers differ from their closed edges")


# ----------------------------------------------------------------------------------------------
# FILL-04: orientation and convexity
# ----------------------------------------------------------------------------------------------
def _with_collinear_midpoints(vertices: np.ndarray) -> np.ndarray:
    """Insert every edge's midpoint: same polygon, a zero turn at every other vertex."""
    midpoints = (vertices + np.roll(vertices, -1, axis=0)) / 2
    return np.stack([vertices, midpoints], axis=1).reshape(-1, 2)


@case("FILL-04", scene=f"300 random polygons (seed {ORIENTATION_SEED}): convex, star-shaped, "
      "self-intersecting, integer or not, cw or ccw, some with collinear vertices",
      oracle="shapely", metric="disagreements", criterion=Exact(0),
      expect={"rules.near_collinear_vertex": AtMost(NEAR_COLLINEAR_MEASURED)},
      covers=("orientation-both", "collinear-vertices", "self-intersecting"))
def orientation_and_convexity_against_shapely(oracle) -> Measurement:
    """polygon_orientation vs exterior.is_ccw, is_convex vs 'equals its convex hull'."""
    polygons = fill_polygons(ORIENTATION_SEED, 300, GRID)
    rng = np.random.default_rng(ORIENTATION_SEED)
    orientation_bad = convexity_bad = invalid_convex = 0
    rules: dict[str, float] = {"near_collinear_vertex": 0}
    counts = {"valid": 0, "invalid_skipped": 0, "ccw": 0, "convex": 0, "with_collinear": 0}
    examples: list[dict] = []
    for kind, _integer, vertices in polygons:
        if rng.random() < 0.3:
            vertices = _with_collinear_midpoints(vertices)
            counts["with_collinear"] += 1
        if not _shapely_predicate(oracle, "is_valid", vertices):
            counts["invalid_skipped"] += 1
            invalid_convex += is_convex(vertices)   # self-intersecting is never convex
            continue
        counts["valid"] += 1
        ccw = _shapely_predicate(oracle, "is_ccw", vertices)
        convex = _shapely_predicate(oracle, "is_convex", vertices)
        counts["ccw"] += ccw
        counts["convex"] += convex
        bad_o = (polygon_orientation(vertices) == 1) != ccw
        bad_c = is_convex(vertices) != convex
        if (bad_o or bad_c) and near_collinear_rule(vertices):
            rules["near_collinear_vertex"] += 1
            continue
        orientation_bad += bad_o
        convexity_bad += bad_c
        if (bad_o or bad_c) and len(examples) < 5:
            examples.append({"kind": kind, "vertices": vertices.tolist(), "shapely_ccw": ccw,
                             "shapely_convex": convex})
    value = orientation_bad + convexity_bad + invalid_convex
    notes = (f"on {counts['valid']} valid polygons: orientation disagreements {orientation_bad}, "
             f"convexity {convexity_bad}; {rules['near_collinear_vertex']} disagreements at "
             f"near-collinear float vertices; {invalid_convex} invalid polygons called convex")
    return Measurement({"disagreements": float(value),
                        "orientation_disagreements": float(orientation_bad),
                        "convexity_disagreements": float(convexity_bad),
                        "invalid_called_convex": float(invalid_convex),
                        **{f"polygons.{k}": float(v) for k, v in counts.items()}},
                       rules, {"seed": ORIENTATION_SEED, "counts": counts,
                               "unclassified_examples": examples}, {}, notes)


# A spike at the lowest of the leftmost vertices: the polygon goes straight down from it and
# back up past it, so that the extreme vertex's two neighbours are on one vertical line
# through it (its turn is 0) and the orientation is the signed area's: the shoelace sum in
# rationals, from the vertices as given (floats taken exactly). Integer and non-integer
# polygons of every kind, half of them reversed.
SPIKE_SEED, SPIKE_POLYGONS = 41, 120


def _with_spike(vertices: np.ndarray, depth: float) -> np.ndarray:
    extreme = int(np.lexsort((vertices[:, 1], vertices[:, 0]))[0])
    p = vertices[extreme]
    spike = [p, p - [0.0, depth], p + [0.0, depth / 2]]
    return np.concatenate([vertices[:extreme], spike, vertices[extreme + 1:]])


def exact_signed_area_sign(vertices) -> int:
    """The sign of the shoelace sum of ``vertices`` (x, y), in rationals."""
    total = shoelace((float(x), float(y)) for x, y in vertices)
    return (total > 0) - (total < 0)


@case("FILL-04", scene=f"{SPIKE_POLYGONS} random polygons (seed {SPIKE_SEED}) with a spike at "
      "the extreme vertex, either orientation", oracle="exact", metric="orientation_differing",
      # every spike puts a zero turn at the extreme vertex: the signed area decides each one
      criterion=Exact(0), expect={"extreme_turn_zero": Exact(SPIKE_POLYGONS)},
      covers=("extreme-vertex-collinear",))
def orientation_with_a_spike_exact(oracle) -> Measurement:
    """polygon_orientation where the extreme vertex's turn is 0 (its neighbours on one
    vertical line through it) against the sign of the signed area in rationals."""
    from reference_impl.raster.polygon_shape import vertex_turns
    rng = np.random.default_rng(SPIKE_SEED)
    differing = zero_turns = 0
    for _kind, _integer, vertices in fill_polygons(SPIKE_SEED, SPIKE_POLYGONS, GRID):
        if rng.random() < 0.5:
            vertices = vertices[::-1]
        spiked = _with_spike(vertices, float(rng.integers(1, 4)))
        extreme = int(np.lexsort((spiked[:, 1], spiked[:, 0]))[0])
        zero_turns += vertex_turns(spiked)[extreme] == 0
        differing += polygon_orientation(spiked) != exact_signed_area_sign(spiked)
    return Measurement({"orientation_differing": float(differing),
                        "extreme_turn_zero": float(zero_turns)}, {},
                       {"seed": SPIKE_SEED}, {},
                       f"polygon_orientation differs from the signed area's sign on "
                       f"{differing} of {SPIKE_POLYGONS} spiked polygons ({zero_turns} with a "
                       f"zero turn at the extreme vertex)")


# ----------------------------------------------------------------------------------------------
# FILL-05: scan-line fill
# ----------------------------------------------------------------------------------------------
def _mask(shape, rr, cc) -> np.ndarray:
    mask = np.zeros(shape, bool)
    mask[np.asarray(rr, int), np.asarray(cc, int)] = True
    return mask


@case("FILL-05", scene=f"300 random polygons (seed {POLYGON_SEED}) on a {GRID}x{GRID} grid, "
      "reaching beyond it: convex, star-shaped, self-intersecting; half with integer vertices",
      oracle="skimage", metric="unclassified", criterion=Exact(0),
      expect={"simple_vs_vectorised_mismatches": Exact(0),
              "boundary.against_convention": Exact(0)},
      covers=("vertex-on-scan-line", "horizontal-edge", "beyond-image", "self-intersecting"))
def scanline_fill_against_skimage(oracle) -> Measurement:
    """Scan-line fill (SI/LCA, parity, half-open boundary) against skimage.draw.polygon."""
    rules: dict[str, float] = {"boundary_oracle_inside": 0, "boundary_reference_inside": 0,
                               "near_boundary_rounding": 0}
    per_kind = {f"{k}{' (integer)' if i else ''}": 0 for k in KINDS for i in (False, True)}
    unclassified = simple_mismatch = pixels = exact_boundary = against = 0
    examples: list[dict] = []
    pictures: dict[str, np.ndarray] = {}
    shape = (GRID, GRID)
    rr_all, cc_all = np.mgrid[:GRID, :GRID]
    all_centres = np.column_stack([cc_all.ravel(), rr_all.ravel()]).astype(float)
    for kind, integer, vertices in fill_polygons(POLYGON_SEED, 300, GRID):
        rows, cols = vertices[:, 1], vertices[:, 0]
        ref_rr, ref_cc = polygon(rows, cols, shape=shape)
        simple_rr, simple_cc = polygon_simple(rows, cols, shape=shape)
        simple_mismatch += not (np.array_equal(ref_rr, simple_rr)
                                and np.array_equal(ref_cc, simple_cc))
        ref = _mask(shape, ref_rr, ref_cc)
        ora_rr, ora_cc = oracle.polygon(rows, cols, shape=shape)
        ora = _mask(shape, ora_rr, ora_cc)
        differ = ref != ora
        labels = np.zeros(shape, np.int8)
        centres = np.column_stack([cc_all[differ], rr_all[differ]]).astype(float)
        labels[differ] = boundary_rule(centres, vertices)
        counts, missed = classify_differences(ref, ora, labels, _CLOSED_ORACLE)
        for rule, n in counts.items():
            rules[rule] += n
        per_kind[f"{kind}{' (integer)' if integer else ''}"] += int(differ.sum())
        if integer:          # only there can a pixel centre lie exactly on the boundary
            on = boundary_rule(all_centres, vertices) == ON_BOUNDARY
            predicted = predicted_boundary_inside(   # the lambda is called right here
                lambda points: oracle.points_in_poly(points, vertices),  # noqa: B023
                all_centres[on], "half-open")
            exact_boundary += int(on.sum())
            against += int(np.sum(ref.ravel()[on] != predicted))
        unclassified += missed
        pixels += int(ref.sum())
        if missed and len(examples) < 5:
            r, c = np.argwhere(unexplained_differences(ref, ora, labels, _CLOSED_ORACLE))[0]
            examples.append({"kind": kind, "rows": rows.tolist(), "cols": cols.tolist(),
                             "pixel": [int(r), int(c)], "reference": bool(ref[r, c])})
        label = f"{kind}{', integer vertices' if integer else ''}"
        if (integer or kind == "self-intersecting") and label not in pictures and len(pictures) < 3:
            pictures[label] = pixel_sets_to_rgb(shape, (ref_rr, ref_cc), (ora_rr, ora_cc))
    notes = (f"{unclassified} pixels differ off the boundary or where the reference fills a "
             f"boundary pixel skimage does not; boundary pixels {rules} (skimage fills the closed "
             f"polygon, the reference's half-open top-left rule leaves bottom and right edges); "
             f"{against} of {exact_boundary} centres exactly on the boundary against the "
             f"top-left rule; {simple_mismatch} simple/vectorised mismatches")
    return Measurement({"unclassified": float(unclassified), "reference_pixels": float(pixels),
                        "simple_vs_vectorised_mismatches": float(simple_mismatch),
                        "boundary.exact_pixels": float(exact_boundary),
                        "boundary.against_convention": float(against)},
                       rules, {"seed": POLYGON_SEED, "differing_pixels_per_kind": per_kind,
                               "unclassified_examples": examples},
                       {f"{k} (white both, red reference only, cyan skimage only)": v
                        for k, v in pictures.items()}, notes)


# ----------------------------------------------------------------------------------------------
# FILL-06: seed fill
# ----------------------------------------------------------------------------------------------
def _flood_case(oracle, connectivity: int) -> Measurement:
    rng = np.random.default_rng(FLOOD_SEED + connectivity)
    new_value = 99                                   # in no test image: marks skimage's region
    differing = {"scanline": 0, "stack": 0, "scanline_boundary_mode": 0}
    regions, region_pixels = 0, 0
    examples: list[dict] = []
    picture: dict[str, np.ndarray] = {}
    refusals_missed = 0
    for name, image in flood_images(FLOOD_SEED, FLOOD_SIZE):
        rows, cols = image.shape
        refusals_missed += _refusals_missed(image, connectivity)
        # three random seeds, and the four corners: the seed's domain ends at the border
        corners = [(0, 0), (0, cols - 1), (rows - 1, 0), (rows - 1, cols - 1)]
        for seed in [tuple(int(v) for v in rng.integers(0, image.shape, 2)) for _ in range(3)] \
                + corners:
            truth = np.asarray(oracle.flood_fill(image, seed, new_value, connectivity)) == new_value
            results = {"scanline": seed_fill_scanline(image, seed, connectivity),
                       "stack": seed_fill_stack(image, seed, connectivity)}
            if image.max() <= 1:                     # binary: the boundary colour is the other
                results["scanline_boundary_mode"] = seed_fill_scanline(
                    image, seed, connectivity, boundary_value=1 - int(image[seed]))
            for method, (rr, cc) in results.items():
                wrong = int(np.sum(_mask(image.shape, rr, cc) != truth))
                differing[method] += wrong
                if wrong and len(examples) < 5:
                    examples.append({"image": name, "seed": list(seed), "method": method,
                                     "differing_pixels": wrong})
            regions += 1
            region_pixels += int(truth.sum())
            if name == "maze with 5% walls removed" and not picture:
                rr, cc = results["scanline"]
                picture[f"{name}, seed {seed} (white both, red reference only, cyan skimage "
                        "only; walls not drawn)"] = pixel_sets_to_rgb(image.shape, (rr, cc),
                                                                      np.nonzero(truth))
    value = sum(differing.values())
    return Measurement({"differing_pixels": float(value), "regions": float(regions),
                        "refusals_missed": float(refusals_missed),
                        "region_pixels": float(region_pixels),
                        **{f"differing.{k}": float(v) for k, v in differing.items()}},
                       {}, {"seed": FLOOD_SEED + connectivity, "image_seed": FLOOD_SEED,
                            "unclassified_examples": examples}, picture,
                       f"{regions} regions ({region_pixels} pixels); differing pixels per "
                       f"method {differing}")


def _refusals_missed(image, connectivity: int) -> int:
    """How many seeds one step outside the image (beyond each side, the other coordinate
    inside) both seed fills fail to refuse with InvalidInputError: the seed's domain is the
    image, and skimage cannot judge it (a negative seed wraps round there, as numpy indexes)."""
    rows, cols = image.shape
    outside = ((-1, cols // 2), (rows, cols // 2), (rows // 2, -1), (rows // 2, cols))
    return refusals_missed((fill, (image, seed, connectivity)) for seed in outside
                           for fill in (seed_fill_scanline, seed_fill_stack))


@case("FILL-06", scene=f"9 images {FLOOD_SIZE}x{FLOOD_SIZE} (seed {FLOOD_SEED}: noise, 3-level "
      "blocks, mazes, nested rings) x 3 random seeds and the 4 corners, 4-connected",
      oracle="skimage", metric="differing_pixels", criterion=Exact(0),
      expect={"refusals_missed": Exact(0)},
      covers=("connectivity-4", "deep-recursion", "seed-border"))
def seed_fill_4_against_skimage(oracle) -> Measurement:
    """Scan-line and stack seed fills, 4-connected, against skimage flood_fill (connectivity=1)."""
    return _flood_case(oracle, 4)


@case("FILL-06", scene=f"9 images {FLOOD_SIZE}x{FLOOD_SIZE} (seed {FLOOD_SEED}: noise, 3-level "
      "blocks, mazes, nested rings) x 3 random seeds and the 4 corners, 8-connected",
      oracle="skimage", metric="differing_pixels", criterion=Exact(0),
      expect={"refusals_missed": Exact(0)},
      covers=("connectivity-8", "deep-recursion", "seed-border"))
def seed_fill_8_against_skimage(oracle) -> Measurement:
    """Scan-line and stack seed fills, 8-connected, against skimage flood_fill (connectivity=2)."""
    return _flood_case(oracle, 8)
