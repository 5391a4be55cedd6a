"""Conformance of the clipping algorithms (CLIP-01..05) against shapely (GEOS).

shapely clips in exact double-precision geometry with a closed window, the same model as the
reference, so end points are compared to 1e-9 and areas to 1e-9 relative. The one convention
difference: where the clipped part of a segment is a single point, shapely returns a Point (the
adapter: None) or, for a zero-length input segment, an empty geometry, while the reference keeps
a point segment ``q0 == q1`` (closed window; a zero-length segment inside must come back as a
point). :func:`segment_divergence_rule` names those cases.

CLIP-03 (Cohen-Sutherland in 3D) is judged by shapely too, through two projections: a point is
in the box exactly when its (x, y) is in the (x, y) rectangle and its (x, z) in the (x, z) one,
so the box keeps the parameters t of the segment that both projected clips keep
(:func:`shapely_clip_3d`).
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from conformance.criteria import AtMost, Exact
from conformance.images import pixel_sets_to_rgb
from conformance.measurement import Measurement
from conformance.registry import case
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
from reference_impl.geometry.polygon import even_odd_inside

WINDOW = (-1.5, 0.25, 3.0, 2.75)        # deliberately not integral, not centred on 0
BOX = (-1.5, 0.25, -0.75, 3.0, 2.75, 1.5)  # CLIP-03: (xmin, ymin, zmin, xmax, ymax, zmax)
BOX_SEED = 20265
FAR_SEED, GRID_SEED = 20266, 20267
SEGMENT_SEED, POINT_SEED, CONVEX_SEED, CONCAVE_SEED = 20261, 20262, 20263, 20264
ENDPOINT_TOLERANCE = 1e-9   # GEOS and the reference both round once or twice per coordinate
                            # (measured max 4.4e-16); 1e-9 leaves room only for real errors
AREA_TOLERANCE = 1e-9       # relative; measured max ~1e-14 (see the cases' metrics)


def _window_polygon(window=WINDOW) -> np.ndarray:
    xmin, ymin, xmax, ymax = window
    return np.array([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]])


# ----------------------------------------------------------------------------------------------
# Inputs
# ----------------------------------------------------------------------------------------------
def random_segments(seed: int, count: int = 10_000, window=WINDOW):
    """``count`` segments (p0, p1 arrays), a tenth of each kind below, the rest generic.

    Kinds: generic (ends anywhere around the window), fully inside, fully outside beyond one
    side, through a corner (many touch it at that single point), ending exactly on a boundary,
    lying along a boundary, zero-length (inside, outside, on an edge), vertical, horizontal.
    """
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = window
    w, h = xmax - xmin, ymax - ymin
    n = count // 10

    def around(k):
        return np.column_stack([rng.uniform(xmin - w, xmax + w, k),
                                rng.uniform(ymin - h, ymax + h, k)])

    def inside(k):
        return np.column_stack([rng.uniform(xmin, xmax, k), rng.uniform(ymin, ymax, k)])

    def on_edge(k):
        points = inside(k)
        side = rng.integers(0, 4, k)
        points[side == 0, 0], points[side == 1, 0] = xmin, xmax
        points[side == 2, 1], points[side == 3, 1] = ymin, ymax
        return points

    corners = _window_polygon(window)[rng.integers(0, 4, n)]
    direction = rng.normal(size=(n, 2))
    along = on_edge(n)
    along_to = along.copy()
    on_x = (along[:, 0] == xmin) | (along[:, 0] == xmax)
    along_to[on_x, 1] = rng.uniform(ymin - h, ymax + h, on_x.sum())
    along_to[~on_x, 0] = rng.uniform(xmin - w, xmax + w, (~on_x).sum())
    beyond = inside(n) + np.array([[w * 1.5, 0], [-w * 1.5, 0], [0, h * 1.5], [0, -h * 1.5]])[
        rng.integers(0, 4, n)]
    zero = np.concatenate([inside(n // 3), around(n // 3), on_edge(n - 2 * (n // 3))])
    vertical, horizontal = around(n), around(n)
    vertical[: n // 4, 0], horizontal[: n // 4, 1] = xmin, ymax      # some on a boundary line
    vertical_to, horizontal_to = vertical.copy(), horizontal.copy()
    vertical_to[:, 1] = rng.uniform(ymin - h, ymax + h, n)
    horizontal_to[:, 0] = rng.uniform(xmin - w, xmax + w, n)
    generic = count - 8 * n
    p0 = np.concatenate([around(generic), inside(n), beyond, corners - direction, around(n),
                         along, zero, vertical, horizontal])
    p1 = np.concatenate([around(generic), inside(n), beyond + rng.normal(scale=0.3, size=(n, 2)),
                         corners + direction, on_edge(n), along_to, zero, vertical_to,
                         horizontal_to])
    return p0, p1


def convex_polygons(seed: int, count: int, window=WINDOW):
    """Convex polygons: 3 to 24 points at sorted random angles on random rotated ellipses."""
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = window
    polygons = []
    for _ in range(count):
        k = int(rng.integers(3, 25))
        angles = np.sort(rng.uniform(0, 2 * np.pi, k))
        radii = rng.uniform(0.2, 3.0, 2)
        rotation = rng.uniform(0, np.pi)
        centre = rng.uniform([xmin - 2, ymin - 2], [xmax + 2, ymax + 2])
        local = np.column_stack([radii[0] * np.cos(angles), radii[1] * np.sin(angles)])
        c, s = np.cos(rotation), np.sin(rotation)
        polygons.append(centre + local @ np.array([[c, s], [-s, c]]))
    return polygons


def star_polygons(seed: int, count: int, window=WINDOW):
    """Simple, mostly concave polygons: sorted angles with random radii (star-shaped)."""
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = window
    polygons = []
    for _ in range(count):
        k = int(rng.integers(5, 30))
        # Jittered even angles: consecutive gaps stay below pi, so the polygon is simple.
        angles = (np.arange(k) + rng.uniform(0, 0.9, k)) * (2 * np.pi / k)
        radii = rng.uniform(0.3, 4.0) * rng.uniform(0.15, 1.0, k)
        centre = rng.uniform([xmin - 1, ymin - 1], [xmax + 1, ymax + 1])
        polygons.append(centre + radii[:, None] * np.column_stack([np.cos(angles), np.sin(angles)]))
    return polygons


# ----------------------------------------------------------------------------------------------
# Divergence rules and measures (each unit-tested in tests/reference_impl/clip/)
# ----------------------------------------------------------------------------------------------
def distance_to_window_boundary(points, window=WINDOW) -> np.ndarray:
    """Distance of points inside (or on) the window to its nearest edge."""
    xmin, ymin, xmax, ymax = window
    x, y = np.asarray(points, float).reshape(-1, 2).T
    return np.min([x - xmin, xmax - x, y - ymin, ymax - y], axis=0)


def distance_to_segment(points, p0, p1) -> np.ndarray:
    """Distance of points to the closed segment p0-p1 (a point when p0 == p1)."""
    pts = np.asarray(points, float).reshape(-1, 2)
    a, d = np.asarray(p0, float), np.asarray(p1, float) - np.asarray(p0, float)
    length2 = float(d @ d)
    t = np.clip((pts - a) @ d / length2, 0.0, 1.0) if length2 > 0 else np.zeros(len(pts))
    return np.hypot(*(pts - a - t[:, None] * d).T)


def segment_divergence_rule(p0, p1, reference, oracle_piece, point_covered: bool,
                            window=WINDOW, tolerance: float = ENDPOINT_TOLERANCE) -> str | None:
    """The documented rule explaining a reference/shapely accept-reject disagreement, or None.

    ``reference`` is the reference's ``(q0, q1)`` or None; ``oracle_piece`` the adapter's
    result; ``point_covered`` whether shapely says the window covers ``reference[0]``. Whatever
    the rule, the piece kept must lie on the input segment (within ``tolerance``): a point or
    tiny piece anywhere else is a wrong result, not a convention.

    - ``"zero_length_in_window"``: a zero-length segment lying in the window; the reference
      returns it as ``q0 == q1``, shapely's intersection of a zero-length LineString is empty.
    - ``"single_point_touch"``: the segment only touches the closed window at one point; the
      reference returns that point as ``q0 == q1``, shapely a Point (the adapter: None).
    - ``"sub_tolerance_piece"``: the segment grazes the window (typically through a corner):
      one side found nothing, or a single point, the other a piece shorter than ``tolerance``
      lying within ``tolerance`` of the window's boundary. Rounding decides such touches.
    """
    if (reference is None) == (oracle_piece is None):
        return None
    piece = reference if reference is not None else oracle_piece
    if np.any(distance_to_segment(piece, p0, p1) > tolerance):
        return None
    length = float(np.hypot(*(np.asarray(piece[1]) - np.asarray(piece[0]))))
    if reference is not None and length == 0 and point_covered:
        return "zero_length_in_window" if np.array_equal(p0, p1) else "single_point_touch"
    if length <= tolerance and np.all(distance_to_window_boundary(piece, window) <= tolerance):
        return "sub_tolerance_piece"
    return None


def far_segments(seed: int, count: int = 2000, window=WINDOW):
    """Segments through a random point of the window with end points 1e12 to 1e100 away: there
    ``p0 + t (p1 - p0)`` loses every digit of the window's size, and only the snapping and
    clamping of the cut end points keeps them in the window (the closed window's promise)."""
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = window
    magnitude = 10.0 ** rng.uniform(12, 100, count)
    angle = rng.uniform(0, 2 * np.pi, count)
    direction = np.column_stack([np.cos(angle), np.sin(angle)]) * magnitude[:, None]
    centre = np.column_stack([rng.uniform(xmin, xmax, count), rng.uniform(ymin, ymax, count)])
    return centre + direction, centre - rng.uniform(0.5, 2.0, count)[:, None] * direction


def kept_outside(results, window=WINDOW) -> int:
    """End points of the kept pieces outside the closed window (exact float comparisons)."""
    xmin, ymin, xmax, ymax = window
    ends = np.array([q for r in results if r is not None for q in r]).reshape(-1, 2)
    return int(np.sum((ends[:, 0] < xmin) | (ends[:, 0] > xmax) | (ends[:, 1] < ymin)
                      | (ends[:, 1] > ymax)))


def exact_clip(p0, p1, window=WINDOW) -> tuple[str, float]:
    """What the closed window keeps of the segment p0-p1, decided in exact rational arithmetic:
    ``(kind, length)`` with kind ``"miss"``, ``"point"`` (a single point: a zero-length segment
    in the window, or a segment touching it at one point) or ``"piece"`` (positive length), and
    the length of what is kept (0 unless a piece), rounded once at the end.

    Every float is a rational, so the parametric interval ``[t_enter, t_exit]`` of the segment
    in the four half-planes is computed without rounding (``fractions.Fraction``): the
    harness's own prediction of where the single-point rules must apply, independent of the
    reference and of GEOS.

    >>> exact_clip((-2.5, 0.75), (0.5, 0.75), (-1.5, 0.25, 3.0, 2.75))
    ('piece', 2.0)
    >>> exact_clip((-2.5, 0.25), (-1.5, -0.75), (-1.5, 0.25, 3.0, 2.75))
    ('miss', 0.0)
    >>> exact_clip((-2.5, 1.25), (-1.5, 0.25), (-1.5, 0.25, 3.0, 2.75))
    ('point', 0.0)
    """
    (x0, y0), (x1, y1) = ((Fraction(float(v)) for v in p) for p in (p0, p1))
    xmin, ymin, xmax, ymax = (Fraction(float(v)) for v in window)
    t_enter, t_exit = Fraction(0), Fraction(1)
    for p, q in ((y0 - y1, y0 - ymin), (x0 - x1, x0 - xmin), (y1 - y0, ymax - y0),
                 (x1 - x0, xmax - x0)):
        if p == 0:
            if q < 0:
                return "miss", 0.0
        elif p < 0:
            t_enter = max(t_enter, q / p)
        else:
            t_exit = min(t_exit, q / p)
    if t_enter > t_exit:
        return "miss", 0.0
    if t_enter == t_exit or (x0 == x1 and y0 == y1):
        return "point", 0.0
    return "piece", float(t_exit - t_enter) * float(np.hypot(float(x1 - x0), float(y1 - y0)))


def shoelace_area(vertices) -> float:
    """Area of a polygon (absolute value of the shoelace sum), computed about its centroid.

    Subtracting the mean vertex first keeps the products small, so a small polygon far from
    the origin keeps its relative accuracy.
    """
    v = np.asarray(vertices, float).reshape(-1, 2)
    if len(v) < 3:
        return 0.0
    v = v - v.mean(axis=0)
    x, y = v[:, 0], v[:, 1]
    return abs(float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))) / 2


def relative_area_error(reference: float, oracle: float) -> float:
    """``|a - b| / max(a, b)``, 0 when both are 0 (nothing of the polygon in the window)."""
    scale = max(abs(reference), abs(oracle))
    return 0.0 if scale == 0 else abs(reference - oracle) / scale


# ----------------------------------------------------------------------------------------------
# Pictures
# ----------------------------------------------------------------------------------------------
def _view(window, margin: float):
    xmin, ymin, xmax, ymax = window
    w, h = xmax - xmin, ymax - ymin
    return xmin - margin * w, ymin - margin * h, xmax + margin * w, ymax + margin * h


def _to_pixels(points, view, size):
    """(x, y) to (rr, cc) on a size x size grid over ``view``, y up (row 0 at the top)."""
    x0, y0, x1, y1 = view
    points = np.asarray(points, float).reshape(-1, 2)
    cc = np.floor((points[:, 0] - x0) / (x1 - x0) * size).astype(np.intp)
    rr = size - 1 - np.floor((points[:, 1] - y0) / (y1 - y0) * size).astype(np.intp)
    return rr, cc


def _segment_pixels(p0, p1, view, size, samples=400):
    t = np.linspace(0, 1, samples)[:, None, None]
    points = (np.asarray(p0)[None] * (1 - t) + np.asarray(p1)[None] * t).reshape(-1, 2)
    return _to_pixels(points, view, size)


def _polygon_mask(vertices, view, size) -> np.ndarray:
    """Even-odd point-in-polygon at the pixel centres of the grid."""
    x0, y0, x1, y1 = view
    centres = (np.arange(size) + 0.5) / size
    px = x0 + centres[None, :] * (x1 - x0)
    py = y1 - centres[:, None] * (y1 - y0)
    return even_odd_inside(np.asarray(vertices, float).reshape(-1, 2), px, py)


def _window_outline(rgb, view, size, window):
    corners = _window_polygon(window)
    rr, cc = _segment_pixels(corners, np.roll(corners, -1, axis=0), view, size)
    keep = (rr >= 0) & (rr < size) & (cc >= 0) & (cc < size)
    rgb[rr[keep], cc[keep]] = (1.0, 0.85, 0.2)


def _polygon_tile(subject, clipped, window, size=128, bridges=()):
    """Subject in grey, clipped result in green, window in yellow, bridge edges in red."""
    view = _view(window, 0.6)
    rgb = np.zeros((size, size, 3), np.float32)
    rgb[_polygon_mask(subject, view, size)] = 0.35
    if len(clipped) >= 3:
        rgb[_polygon_mask(clipped, view, size)] = (0.2, 0.75, 0.3)
    _window_outline(rgb, view, size, window)
    for i, _ in bridges:
        rr, cc = _segment_pixels(clipped[i][None], clipped[(i + 1) % len(clipped)][None], view,
                                 size)
        keep = (rr >= 0) & (rr < size) & (cc >= 0) & (cc < size)
        rgb[rr[keep], cc[keep]] = (1.0, 0.2, 0.2)
    return rgb


def _mosaic(tiles, columns=3):
    """Tiles side by side, ``columns`` a row, the last row padded with black."""
    tiles = list(tiles) + [np.zeros_like(tiles[0])] * (-len(tiles) % columns)
    rows = [np.concatenate(tiles[i:i + columns], axis=1) for i in range(0, len(tiles), columns)]
    return np.concatenate(rows, axis=0)


def _segments_picture(p0, p1, reference, oracle, window, size=256, count=60):
    """Clipped pieces, reference versus shapely (both white, reference only red, shapely only
    cyan), over the original segments in dark grey and the window in yellow."""
    view = _view(window, 0.6)
    pieces = [[], []]
    for side, results in enumerate((reference, oracle)):
        for result in results[:count]:
            if result is not None:
                pieces[side].append(_segment_pixels(result[0][None], result[1][None], view, size))
    as_set = [tuple(np.concatenate(a) for a in zip(*found)) if found else (np.zeros(0, int),) * 2
              for found in pieces]
    rgb = pixel_sets_to_rgb((size, size), *as_set)
    rr, cc = _segment_pixels(p0[:count], p1[:count], view, size)
    keep = (rr >= 0) & (rr < size) & (cc >= 0) & (cc < size)
    background = rgb[rr[keep], cc[keep]].sum(axis=1) == 0
    rgb[rr[keep][background], cc[keep][background]] = 0.3
    _window_outline(rgb, view, size, window)
    return rgb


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
            rule = segment_divergence_rule(a, b, ref, oth, bool(cov))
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
    p0, p1 = random_segments(SEGMENT_SEED)
    reference = [clip(a, b, WINDOW) for a, b in zip(p0, p1)]
    shapely_result = [oracle.clip_segment(a, b, WINDOW) for a, b in zip(p0, p1)]
    points = np.array([r[0] if r is not None else a for r, a in zip(reference, p0)])
    vertices = _window_polygon()
    covered = (np.asarray(oracle.point_in_polygon(points, vertices))
               | np.asarray(oracle.on_boundary(points, vertices)))
    applied = []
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
    far = kept_outside([clip(a, b, WINDOW) for a, b in zip(*far_segments(FAR_SEED))])
    metrics = {"max_endpoint_error": value, "accept_reject_disagreements": float(unclassified),
               "classified_disagreements": float(sum(rules.values())),
               "accepted": float(sum(r is not None for r in reference)),
               "segments": float(len(p0)), "vectorised_vs_scalar_mismatches": float(batch_mismatch),
               f"vs_{other_name}.accept_reject_disagreements": float(cross_unclassified),
               f"vs_{other_name}.max_endpoint_difference": cross_error,
               "kept_outside_window": float(kept_outside(reference)),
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
                            _segments_picture(p0, p1, reference, shapely_result, WINDOW)},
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
    exact = [exact_clip(a, b) for a, b in zip(p0, p1)]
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
      criterion=AtMost(ENDPOINT_TOLERANCE), expect=_segment_expectations("liang_barsky"))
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
      criterion=AtMost(ENDPOINT_TOLERANCE), expect=_segment_expectations("cohen_sutherland"))
def liang_barsky_against_shapely(oracle) -> Measurement:
    """Liang-Barsky (scalar, and its vectorised form) against shapely's LineString & box.

    Same rules as the Cohen-Sutherland case; also reports the difference to Cohen-Sutherland.
    """
    return _segment_case(oracle, liang_barsky_simple, liang_barsky, cohen_sutherland_simple,
                         "cohen_sutherland")


# ----------------------------------------------------------------------------------------------
# CLIP-03: Cohen-Sutherland in 3D
# ----------------------------------------------------------------------------------------------
def random_segments_3d(seed: int, count: int = 4000, box=BOX):
    """``count`` 3D segments (p0, p1 arrays), an eighth of each kind: generic (ends anywhere
    around the box), inside, beyond one face, through a corner, ending on a face, lying in a face
    plane, zero-length (inside, around, on a face), parallel to an axis (some in a face plane)."""
    rng = np.random.default_rng(seed)
    lo, hi = np.array(box[:3]), np.array(box[3:])
    size = hi - lo
    n = count // 8

    def around(k):
        return rng.uniform(lo - size, hi + size, (k, 3))

    def inside(k):
        return rng.uniform(lo, hi, (k, 3))

    def on_face(points):
        axis, upper = rng.integers(0, 3, len(points)), rng.random(len(points)) < 0.5
        points[np.arange(len(points)), axis] = np.where(upper, hi[axis], lo[axis])
        return points, axis, upper

    beyond_axis = rng.integers(0, 3, n)
    shift = np.zeros((n, 3))
    shift[np.arange(n), beyond_axis] = 1.5 * size[beyond_axis] * rng.choice([-1, 1], n)
    beyond = inside(n) + shift
    corners = np.where(rng.random((n, 3)) < 0.5, lo, hi)
    direction = rng.normal(size=(n, 3))
    face_end, _, _ = on_face(inside(n))
    plane_a, axis, upper = on_face(inside(n))
    plane_b = around(n)
    plane_b[np.arange(n), axis] = plane_a[np.arange(n), axis]
    zero = np.concatenate([inside(n // 3), around(n // 3), on_face(inside(n - 2 * (n // 3)))[0]])
    parallel_a = around(n)
    keep_axis = rng.integers(0, 3, n)
    parallel_b = parallel_a.copy()
    parallel_b[np.arange(n), keep_axis] = rng.uniform((lo - size)[keep_axis],
                                                      (hi + size)[keep_axis])
    on_plane = rng.random(n) < 0.25                      # some run along a face plane
    other = (keep_axis + 1) % 3
    parallel_a[on_plane, other[on_plane]] = lo[other[on_plane]]
    parallel_b[on_plane, other[on_plane]] = lo[other[on_plane]]
    generic = count - 7 * n
    p0 = np.concatenate([around(generic), inside(n), beyond, corners - direction, around(n),
                         plane_a, zero, parallel_a])
    p1 = np.concatenate([around(generic), inside(n), beyond + rng.normal(scale=0.3, size=(n, 3)),
                         corners + direction, face_end, plane_b, zero, parallel_b])
    return p0, p1


def exact_clip_3d(p0, p1, box=BOX) -> tuple[str, float]:
    """:func:`exact_clip` for a 3D segment and a box ``(xmin, ymin, zmin, xmax, ymax, zmax)``.

    >>> exact_clip_3d((0, 1, 0), (0, 1, 4), (-1, 0, -1, 1, 2, 1))
    ('piece', 1.0)
    >>> exact_clip_3d((2, 1, 0), (1, 1, 2), (-1, 0, -1, 1, 2, 1))
    ('miss', 0.0)
    >>> exact_clip_3d((2, 1, 0), (1, 1, 1), (-1, 0, -1, 1, 2, 1))
    ('point', 0.0)
    """
    a, b = [Fraction(float(v)) for v in p0], [Fraction(float(v)) for v in p1]
    lo, hi = [Fraction(float(v)) for v in box[:3]], [Fraction(float(v)) for v in box[3:]]
    t_enter, t_exit = Fraction(0), Fraction(1)
    for axis in range(3):
        for p, q in ((a[axis] - b[axis], a[axis] - lo[axis]), (b[axis] - a[axis],
                                                               hi[axis] - a[axis])):
            if p == 0:
                if q < 0:
                    return "miss", 0.0
            elif p < 0:
                t_enter = max(t_enter, q / p)
            else:
                t_exit = min(t_exit, q / p)
    if t_enter > t_exit:
        return "miss", 0.0
    if t_enter == t_exit or a == b:
        return "point", 0.0
    length = float(np.linalg.norm(np.subtract(np.asarray(p1, float), np.asarray(p0, float))))
    return "piece", float(t_exit - t_enter) * length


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
            rectangle = _window_polygon(window)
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


def _distance_to_segment_3d(points, p0, p1) -> np.ndarray:
    pts = np.asarray(points, float).reshape(-1, 3)
    a, d = np.asarray(p0, float), np.asarray(p1, float) - np.asarray(p0, float)
    length2 = float(d @ d)
    t = np.clip((pts - a) @ d / length2, 0.0, 1.0) if length2 > 0 else np.zeros(len(pts))
    return np.linalg.norm(pts - a - t[:, None] * d, axis=1)


def _distance_to_box_surface(points, box=BOX) -> np.ndarray:
    """Distance of points to the surface of the box (inside or outside)."""
    pts = np.asarray(points, float).reshape(-1, 3)
    lo, hi = np.array(box[:3]), np.array(box[3:])
    outside = np.linalg.norm(np.maximum(np.maximum(lo - pts, pts - hi), 0), axis=1)
    depth = np.min(np.minimum(pts - lo, hi - pts), axis=1)
    return np.where(outside > 0, outside, np.maximum(depth, 0))


def segment_divergence_rule_3d(p0, p1, reference, oracle_piece, box=BOX,
                               tolerance: float = ENDPOINT_TOLERANCE) -> str | None:
    """The 3D counterpart of :func:`segment_divergence_rule`: ``"single_point"`` (the
    reference keeps a point segment where shapely finds no piece: a zero-length segment in the
    box, or a touch) or ``"sub_tolerance_piece"`` (one side keeps a piece shorter than the
    tolerance within the tolerance of the box's surface), the kept piece on the segment."""
    if (reference is None) == (oracle_piece is None):
        return None
    piece = reference if reference is not None else oracle_piece
    if np.any(_distance_to_segment_3d(piece, p0, p1) > tolerance):
        return None
    length = float(np.linalg.norm(np.asarray(piece[1]) - np.asarray(piece[0])))
    lo, hi = np.array(box[:3]), np.array(box[3:])
    in_box = bool(np.all((lo <= piece[0]) & (piece[0] <= hi)))
    if reference is not None and length == 0 and in_box:
        return "single_point"
    if length <= tolerance and np.all(_distance_to_box_surface(piece, box) <= tolerance):
        return "sub_tolerance_piece"
    return None


@case("CLIP-03", scene=f"4,000 random 3D segments (seed {BOX_SEED}) against box {BOX}: "
      "generic, inside, beyond a face, through a corner, ending on a face, in a face plane, "
      "zero-length, axis-parallel", oracle="shapely", metric="max_endpoint_error",
      criterion=AtMost(ENDPOINT_TOLERANCE),
      expect={"accept_reject_disagreements": Exact(0), "exact.point_lost": Exact(0),
              "exact.excused_piece": Exact(0), "kept_outside_box": Exact(0)})
def cohen_sutherland_3d_against_shapely(oracle) -> Measurement:
    """Cohen-Sutherland with 6-bit outcodes against shapely's clips of two projections.

    Same rules as in 2D: accept/reject disagreements only where the kept part is a single point
    or a piece below the tolerance, and only where exact arithmetic says the box keeps a single
    point or less than the tolerance; kept end points in the closed box.
    """
    p0, p1 = random_segments_3d(BOX_SEED)
    reference = [cohen_sutherland_3d(a, b, BOX) for a, b in zip(p0, p1)]
    theirs = [shapely_clip_3d(oracle, a, b) for a, b in zip(p0, p1)]
    exact = [exact_clip_3d(a, b) for a, b in zip(p0, p1)]
    rules = {"single_point": 0, "sub_tolerance_piece": 0}
    error, unclassified, excused, examples = 0.0, 0, 0, []
    for i, (a, b, ref, oth) in enumerate(zip(p0, p1, reference, theirs)):
        if ref is not None and oth is not None:
            error = max(error, _max_end_difference(ref, oth))
        elif (ref is None) != (oth is None):
            rule = segment_divergence_rule_3d(a, b, ref, oth)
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
      metric="differing_points", criterion=Exact(0))
def point_in_window_against_shapely(oracle) -> Measurement:
    """The closed point/window test against shapely's covers (contains or touches) of the box."""
    rng = np.random.default_rng(POINT_SEED)
    xmin, ymin, xmax, ymax = WINDOW
    n = 5000
    generic = np.column_stack([rng.uniform(xmin - 2, xmax + 2, 3 * n),
                               rng.uniform(ymin - 2, ymax + 2, 3 * n)])
    edge = np.column_stack([rng.uniform(xmin - 1, xmax + 1, n), rng.uniform(ymin - 1, ymax + 1, n)])
    side = rng.integers(0, 6, n)
    edge[side == 0, 0], edge[side == 1, 0] = xmin, xmax
    edge[side == 2, 1], edge[side == 3, 1] = ymin, ymax
    edge[side == 4] = _window_polygon()[rng.integers(0, 4, (side == 4).sum())]
    # One ulp either way of a boundary: the closed test must flip exactly there.
    nudged = side == 5
    edge[nudged, 0] = np.nextafter(xmin, xmin + rng.choice([-1.0, 1.0], nudged.sum()))
    points = np.concatenate([generic, edge])
    reference = point_in_window(points, WINDOW)
    vertices = _window_polygon()
    covers = (np.asarray(oracle.point_in_polygon(points, vertices))
              | np.asarray(oracle.on_boundary(points, vertices)))
    differing = int(np.sum(reference != covers))
    size = 256
    view = _view(WINDOW, 0.5)
    shown = points[:: 8]
    ref_px = _to_pixels(shown[reference[:: 8]], view, size)
    ora_px = _to_pixels(shown[covers[:: 8]], view, size)
    rgb = pixel_sets_to_rgb((size, size), ref_px, ora_px)
    _window_outline(rgb, view, size, WINDOW)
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
    corners = _window_polygon()
    for subject in polygons:
        clipped = sutherland_hodgman(subject, WINDOW)
        # (a subject touching the window at one vertex leaves that vertex alone: no repetition)
        twice = clipped[np.all(clipped == np.roll(clipped, -1, axis=0), axis=1)
                        & (len(clipped) > 1)]
        repeated += bool(np.any(~np.any(np.all(twice[:, None] == corners[None], axis=2), axis=1)))
        area = shoelace_area(clipped)
        errors.append(relative_area_error(area, oracle.clip_polygon_area(subject, WINDOW)))
        found = boundary_bridges(clipped, WINDOW)
        bridges.append(len(found))
        pieces.append(oracle.clip_polygon_parts(subject, WINDOW))
        kind = "bridged" if len(found) else "plain"
        if len(tiles[kind]) < 6 and area > 0:
            tiles[kind].append(_polygon_tile(subject, clipped, WINDOW, bridges=found))
    return np.array(errors), np.array(bridges), np.array(pieces), tiles, repeated


def _polygon_case(oracle, polygons, seed) -> Measurement:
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
    images = {name: _mosaic(found) for name, found in
              (("subject grey, clipped green, window yellow", tiles["plain"]),
               ("bridge edges in red", tiles["bridged"])) if found}
    notes = (f"max relative area error {value:.3g}; {bridged} of {len(polygons)} clipped "
             f"polygons carry zero-area bridge edges along the window boundary; shapely returns "
             f"a MultiPolygon for {int(multipart.sum())} subjects, "
             f"{int(metrics['shapely_multipolygon_where_bridged'])} of them bridged")
    return Measurement(metrics, {"bridge_edges_along_window_boundary": bridged}, details,
                       images, notes)


def grid_polygons(oracle, seed: int, count: int, window=WINDOW):
    """Simple star-shaped polygons with vertices on the grid of step 1/4 that holds the window's
    edges (-1.5, 3.0; 0.25, 2.75): many vertices and whole edges lie exactly on the window's
    boundary lines and corners. Consecutive repeated vertices are merged; only valid polygons
    (shapely's is_valid) are kept."""
    polygons = []
    for vertices in star_polygons(seed, 4 * count, window):
        grid = np.round(vertices * 4) / 4
        grid = grid[np.any(grid != np.roll(grid, 1, axis=0), axis=1)]
        if len(grid) >= 3 and oracle.is_valid(grid) and shoelace_area(grid) > 0:
            polygons.append(grid)
        if len(polygons) == count:
            break
    return polygons


# A convex polygon meets a rectangle in one convex piece: no bridge may appear.
@case("CLIP-05", scene=f"2,000 random convex polygons, 3-24 vertices (seed {CONVEX_SEED}), "
      f"window {WINDOW}", oracle="shapely", metric="max_relative_area_error",
      criterion=AtMost(AREA_TOLERANCE),
      expect={"rules.bridge_edges_along_window_boundary": Exact(0),
              "shapely_multipolygons": Exact(0),
              "polygons_with_repeated_vertex_off_corner": Exact(0)})
def sutherland_hodgman_convex_against_shapely(oracle) -> Measurement:
    """Shoelace area of the Sutherland-Hodgman result against shapely's intersection area."""
    return _polygon_case(oracle, convex_polygons(CONVEX_SEED, 2000), CONVEX_SEED)


# Sutherland-Hodgman returns one vertex list, so where the intersection falls apart (shapely: a
# MultiPolygon) the pieces must come joined by bridges along the window boundary: a
# multipolygon without a bridge is a lost piece. A subject that goes round a window corner
# outside leaves a spike out to that corner and back, a bridge too. Measured: 143 of the 1,000
# subjects bridged, 130 of them multipolygons in shapely (the other 13 are corner spikes).
@case("CLIP-05", scene=f"1,000 random star-shaped concave polygons, 5-29 vertices "
      f"(seed {CONCAVE_SEED}), window {WINDOW}", oracle="shapely",
      metric="max_relative_area_error", criterion=AtMost(AREA_TOLERANCE),
      expect={"multipolygon_without_bridge": Exact(0),
              "rules.bridge_edges_along_window_boundary": Exact(143),
              "polygons_with_repeated_vertex_off_corner": Exact(0)})
def sutherland_hodgman_concave_against_shapely(oracle) -> Measurement:
    """Concave subjects: areas still agree, but the output may carry zero-area bridge edges."""
    return _polygon_case(oracle, star_polygons(CONCAVE_SEED, 1000), CONCAVE_SEED)


# Vertices and edges exactly on the window's boundary lines: where Sutherland-Hodgman's four
# cases meet their limit (an end on the boundary is inside, and is its own crossing, so no
# vertex may come twice but a corner). Measured: 158 of the 1,000 subjects bridged; shapely
# finds 106 multipolygons, 59 of them bridged: the other pieces touch at a vertex on the
# boundary, through which the single vertex list passes without a bridge.
@case("CLIP-05", scene=f"1,000 random simple polygons on the 1/4 grid of the window's edges "
      f"(seed {GRID_SEED}), window {WINDOW}", oracle="shapely",
      metric="max_relative_area_error", criterion=AtMost(AREA_TOLERANCE),
      expect={"polygons_with_repeated_vertex_off_corner": Exact(0),
              "rules.bridge_edges_along_window_boundary": Exact(158)})
def sutherland_hodgman_on_boundary_against_shapely(oracle) -> Measurement:
    """Subjects with vertices on the window's boundary lines: areas, bridges, no vertex twice."""
    return _polygon_case(oracle, grid_polygons(oracle, GRID_SEED, 1000), GRID_SEED)
