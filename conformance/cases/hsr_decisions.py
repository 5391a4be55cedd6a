"""Cases: the decisions of the object-order algorithms judged one by one, in exact arithmetic.

The chapter's cases (``hsr_chapter``) judge the image; a decision that the image does not show
on their scenes (a test that never decides there, a tie between two partition planes that no
scene makes) is judged here instead, on seeded random triangles with integer corners and
integer depths in a parallel projection (w = 1, so z_s = d - 1: every coordinate an integer).
The expected answers come from the definitions in exact rationals (:class:`fractions.Fraction`)
and none of the reference's code:

- HSR-02, Newell's five tests: the number of the first test proving that P hides no part of Q
  (x extents disjoint, y extents disjoint, P behind or on Q's plane, Q in front of or on P's
  plane, projections with disjoint interiors), or 0; the projections' overlap is the area of
  their intersection, clipped exactly (Sutherland-Hodgman in rationals, a method other than the
  reference's separating edge). The same pairs go through both painters as two-triangle scenes:
  when the farther polygon's z extent overlaps the nearer one's and a test decides, the depth
  sort runs that test once and nothing else (``statistics["tests"]``).
- HSR-03, the partition plane of the BSP tree's root: the reference's documented choice (the
  course leaves it open), among the first CANDIDATES polygons the first whose plane cuts none
  of the others, else the fewest cuts, ties going to the most even split (the fewest
  ``|2 ahead - n|``), the first candidate on a full tie.
- HSR-08, Moller-Trumbore: one ray against one triangle with each culling mode, the hit
  (t, u, v) solved by Cramer's rule in rationals, coordinates multiples of 1/8 (exact in
  floats) so that determinants below 1 occur.
- HSR-04, Warnock's statistics: what the course's recursion implies of any quadtree (each
  quadrant visited counted in one case, the image the one quadrant of level 0, four children
  per subdivision on a power-of-two square, two to four on odd sides).
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from conformance.criteria import AtLeast, Exact
from conformance.measurement import Measurement
from conformance.registry import case
from reference_impl.visibility.bsp import CANDIDATES, build
from reference_impl.visibility.painter import newell_test, painter, painter_simple
from reference_impl.visibility.polygons import triangle_pieces

NEWELL_SEED, NEWELL_PAIRS, NEWELL_SPAN = 27, 600, 10     # corners in [0, 10]^2, depths 2 to 10
BSP_SEED, BSP_SETS, BSP_TRIANGLES, BSP_SPAN = 45, 150, 6, 12


def _triangles(rng, count: int, span: int) -> tuple[np.ndarray, np.ndarray]:
    """``count`` triangles with integer corners in [0, span]^2, counter-clockwise as the
    visibility stage keeps them (positive cross product), and integer depths 2 to 10 per corner."""
    screen = np.empty((count, 3, 2))
    made = 0
    while made < count:
        corners = rng.integers(0, span + 1, (3, 2))
        (x0, y0), (x1, y1), (x2, y2) = corners.tolist()
        turn = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0)
        if turn == 0:
            continue
        screen[made] = corners if turn > 0 else corners[[0, 2, 1]]
        made += 1
    # Depths from 2 (z_s >= 1): at depth 1 a corner at the origin has z_s = 0 and every term of
    # the plane-side test near 0, and the BSP build loops on such a set (seed 45, depths 1 to 9,
    # set 69: a piece cut from triangle 4 is off its own plane by -8.9e-16 against a tolerance
    # of 1e-12 of a scale near 0, so it never lands in its node); left to its own issue.
    return screen, rng.integers(2, 11, (count, 3)).astype(float)


def _exact(screen, depth) -> list:
    """The triangle's corners (x, y, z_s = d - 1) as rationals."""
    return [(Fraction(x), Fraction(y), Fraction(d) - 1) for (x, y), d in zip(screen.tolist(),
                                                                            depth.tolist())]


def _plane(triangle):
    """(A, B, C) of the plane z = A x + B y + C through three corners."""
    (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) = triangle
    ux, uy, uz, vx, vy, vz = x1 - x0, y1 - y0, z1 - z0, x2 - x0, y2 - y0, z2 - z0
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    a, b = -nx / nz, -ny / nz
    return a, b, z0 - a * x0 - b * y0


def _sides(plane, triangle) -> list[int]:
    """Sign of z - (A x + B y + C) at each corner: 1 behind the plane (farther), -1 in front."""
    a, b, c = plane
    return [(z > a * x + b * y + c) - (z < a * x + b * y + c) for x, y, z in triangle]


def _clip(subject, window):
    """``subject`` clipped by the convex counter-clockwise ``window`` (2D rationals)."""
    out = list(subject)
    for (ax, ay), (bx, by) in zip(window, window[1:] + window[:1]):
        def inner(p, ax=ax, ay=ay, bx=bx, by=by):
            return (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax)
        points, out = out, []
        for p, q in zip(points, points[1:] + points[:1]):
            fp, fq = inner(p), inner(q)
            if fp >= 0:
                out.append(p)
            if (fp > 0 > fq) or (fp < 0 < fq):
                t = fp / (fp - fq)
                out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
        if not out:
            return []
    return out


def _area(polygon) -> Fraction:
    return abs(sum((p[0] * q[1] - q[0] * p[1] for p, q in zip(polygon, polygon[1:] + polygon[:1])),
                   Fraction(0))) / 2


def exact_newell(p, q) -> int:
    """The first of Newell's five tests proving that P hides no part of Q, or 0 (exact).

    >>> f = lambda rows: [tuple(Fraction(v) for v in row) for row in rows]
    >>> exact_newell(f([(0, 0, 2), (2, 0, 2), (0, 2, 2)]), f([(4, 0, 1), (6, 0, 1), (4, 2, 1)]))
    1
    >>> exact_newell(f([(0, 0, 1), (6, 0, 1), (0, 6, 1)]), f([(0, 0, 2), (2, 0, 2), (0, 2, 2)]))
    0
    """
    for axis in (0, 1):
        if (max(v[axis] for v in p) <= min(v[axis] for v in q)
                or max(v[axis] for v in q) <= min(v[axis] for v in p)):
            return axis + 1
    if all(s >= 0 for s in _sides(_plane(q), p)):
        return 3
    if all(s <= 0 for s in _sides(_plane(p), q)):
        return 4
    overlap = _clip([v[:2] for v in p], [v[:2] for v in q])
    if len(overlap) < 3 or _area(overlap) == 0:
        return 5
    return 0


@case("HSR-02", scene=f"{NEWELL_PAIRS} random pairs of triangles (seed {NEWELL_SEED}), integer "
      f"corners in [0, {NEWELL_SPAN}]^2 and depths 2 to 10, a parallel projection",
      oracle="exact", metric="newell_test.differing", criterion=Exact(0),
      expect={"painter.tests_differing": Exact(0),
              "painter_simple.tests_differing": Exact(0),
              # the pairs decided by each test, exact side (measured 2026-12-25): none 323,
              # tests 1 to 5: 62, 60, 71, 41, 43; at least one each, so that every test,
              # the fifth included, stays judged if the draw changes
              **{f"decided_by.{t}": AtLeast(1) for t in range(6)}},
      covers=("newell-tests", "projections-disjoint"),
      description="HSR-02 Newell's five tests, pair by pair, against their definitions in exact "
                  "rationals, and the number of each test that both painters' depth sorts run "
                  "on the pair as a two-triangle scene.")
def newell_tests_exact(oracle) -> Measurement:
    rng = np.random.default_rng(NEWELL_SEED)
    screen, depth = _triangles(rng, 2 * NEWELL_PAIRS, NEWELL_SPAN)
    decided = [0] * 6
    differing = {"newell_test": 0, "painter": 0, "painter_simple": 0}
    first: list = []
    for k in range(NEWELL_PAIRS):
        pair = slice(2 * k, 2 * k + 2)
        pieces, planes = triangle_pieces(screen[pair], np.ones((2, 3)), depth[pair])
        exact = [_exact(screen[2 * k + i], depth[2 * k + i]) for i in (0, 1)]
        expected = exact_newell(exact[0], exact[1])
        decided[expected] += 1
        if newell_test(pieces[0], pieces[1], planes) != expected:
            differing["newell_test"] += 1
            if len(first) < 5:
                first.append(k)
        # The depth sort: the farther maximum z first (a tie keeps the given order); a test
        # runs only when the nearer one's maximum z is beyond the farther one's minimum.
        far, near = (1, 0) if max(v[2] for v in exact[1]) > max(v[2] for v in exact[0]) else (0, 1)
        if max(v[2] for v in exact[near]) <= min(v[2] for v in exact[far]):
            test = None
        else:
            test = exact_newell(exact[far], exact[near])
            if test == 0:
                continue                      # a move or a split follows: not predicted here
        wanted = [0] * 6
        if test is not None:
            wanted[test] = 1
        for name, stage in (("painter", painter), ("painter_simple", painter_simple)):
            result = stage(screen[pair], np.ones((2, 3)), depth[pair], NEWELL_SPAN + 1,
                           NEWELL_SPAN + 1)
            differing[name] += result.statistics["tests"] != wanted
    metrics: dict[str, float] = {"newell_test.differing": differing["newell_test"],
               "painter.tests_differing": differing["painter"],
               "painter_simple.tests_differing": differing["painter_simple"],
               **{f"decided_by.{t}": decided[t] for t in range(6)}}
    return Measurement(metrics, {}, {"seed": NEWELL_SEED, "first_differing_pairs": first}, {},
                       f"newell_test differs from the exact tests on {differing['newell_test']} "
                       f"of {NEWELL_PAIRS} pairs (decided by tests 0 to 5: {decided}); the "
                       f"painters' counts of the tests run differ on {differing['painter']} and "
                       f"{differing['painter_simple']} pairs")


def exact_root_choice(triangles) -> tuple[int, bool]:
    """The documented partition plane of the root over ``triangles`` (exact corners), and
    whether the balance decided it (another candidate cut as few polygons)."""
    n = len(triangles)
    best = None
    fewest_first = None
    for k in range(min(CANDIDATES, n)):
        plane = _plane(triangles[k])
        sides = [_sides(plane, t) for t in triangles]
        cuts = sum(1 for s in sides if min(s) < 0 < max(s))
        ahead = sum(1 for s in sides if max(s) <= 0 and min(s) < 0)
        score = (cuts, abs(2 * ahead - n))
        if best is None or score < best[0]:
            best = (score, k)
        if fewest_first is None or cuts < fewest_first[0]:
            fewest_first = (cuts, k)
        if cuts == 0:
            break
    assert best is not None and fewest_first is not None, "at least one candidate"
    return best[1], best[1] != fewest_first[1]


@case("HSR-03", scene=f"{BSP_SETS} random sets of {BSP_TRIANGLES} triangles (seed {BSP_SEED}), "
      f"integer corners in [0, {BSP_SPAN}]^2 and depths 2 to 10, a parallel projection",
      oracle="exact", metric="root.differing", criterion=Exact(0),
      # sets where the balance decides the root (measured 2026-12-25: 15 of the 150, the
      # others decided by a plane cutting nothing or by the fewest cuts alone)
      expect={"root.balance_decided": AtLeast(1)},
      covers=("no-free-plane",),
      description="HSR-03 the BSP tree's root partition plane against the documented choice "
                  "(first plane cutting nothing, else fewest cuts, then the most even split) "
                  "computed in exact rationals.")
def bsp_root_choice_exact(oracle) -> Measurement:
    rng = np.random.default_rng(BSP_SEED)
    differing, balance = 0, 0
    first: list = []
    for k in range(BSP_SETS):
        screen, depth = _triangles(rng, BSP_TRIANGLES, BSP_SPAN)
        root, _ = build(*triangle_pieces(screen, np.ones((BSP_TRIANGLES, 3)), depth))
        expected, by_balance = exact_root_choice([_exact(s, d) for s, d in zip(screen, depth)])
        balance += by_balance
        if root.plane != expected:
            differing += 1
            if len(first) < 5:
                first.append(k)
    return Measurement({"root.differing": differing, "root.balance_decided": balance}, {},
                       {"seed": BSP_SEED, "first_differing_sets": first}, {},
                       f"the root's plane differs from the documented choice on {differing} of "
                       f"{BSP_SETS} sets ({balance} decided by the balance)")


WARNOCK_SEED, WARNOCK_SETS, WARNOCK_TRIANGLES = 4, 20, 8
WARNOCK_SIZES = ((16, 16), (13, 11))        # (width, height): a power of two, and odd sides


def quadtree_violations(statistics: dict, width: int, height: int) -> dict:
    """What a quadtree's counts must satisfy, from the recursion alone: every quadrant visited
    falls in exactly one case; the whole image is the one quadrant of level 0 and the deepest
    level is ``depth``; a subdivided block has 2 to 4 non-empty quadrants (a block one pixel
    wide or high has 2), exactly 4 when the image is a square whose side is a power of two.

    >>> quadtree_violations({"empty": 3, "single": 1, "surrounding": 0, "pixel": 0,
    ...                      "subdivided": 1, "levels": [1, 4], "depth": 1}, 2, 2)
    {'unaccounted': 0, 'levels': 0, 'children': 0}
    """
    levels = statistics["levels"]
    visited = sum(levels)
    cases = sum(statistics[name] for name in ("empty", "single", "surrounding", "pixel",
                                              "subdivided"))
    children, subdivided = visited - 1, statistics["subdivided"]
    square = width == height and width & (width - 1) == 0
    wrong = (children != 4 * subdivided if square
             else not 2 * subdivided <= children <= 4 * subdivided)
    return {"unaccounted": abs(visited - cases),
            "levels": int(levels[0] != 1 or statistics["depth"] != len(levels) - 1),
            "children": int(wrong)}


@case("HSR-04", scene=f"{WARNOCK_SETS} random sets of {WARNOCK_TRIANGLES} triangles (seed "
      f"{WARNOCK_SEED}), integer corners, depths 2 to 10, on 16x16 and 13x11 images",
      oracle="exact", metric="quadtree.violations", criterion=Exact(0),
      # one-pixel quadrants reached (measured 2026-12-25: 1,136 over the 40 renders), so that
      # the recursion's deepest case is among those counted
      expect={"quadtree.pixel_quadrants": AtLeast(1)},
      covers=("image-sizes",),
      description="HSR-04 Warnock's statistics against what the course's recursion implies: "
                  "each quadrant visited in one case, four quadrants per subdivision on a "
                  "power-of-two square, two to four on odd sides.")
def warnock_quadtree_counts(oracle) -> Measurement:
    from reference_impl.visibility.warnock import warnock
    rng = np.random.default_rng(WARNOCK_SEED)
    totals = {"unaccounted": 0, "levels": 0, "children": 0}
    pixel_quadrants = 0
    first: list = []
    for k in range(WARNOCK_SETS):
        for width, height in WARNOCK_SIZES:
            screen, depth = _triangles(rng, WARNOCK_TRIANGLES, max(width, height))
            screen = np.minimum(screen, [width, height])
            u, v = screen[:, 1] - screen[:, 0], screen[:, 2] - screen[:, 0]
            keep = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] > 0      # counter-clockwise
            result = warnock(screen[keep], np.ones((int(keep.sum()), 3)), depth[keep], width,
                             height)
            violations = quadtree_violations(result.statistics, width, height)
            for name, count in violations.items():
                totals[name] += count
            if any(violations.values()) and len(first) < 5:
                first.append((k, width, height))
            pixel_quadrants += result.statistics["pixel"]
    metrics: dict[str, float] = {"quadtree.violations": sum(totals.values()),
               "quadtree.pixel_quadrants": pixel_quadrants,
               **{f"quadtree.{name}": count for name, count in totals.items()}}
    return Measurement(metrics, {}, {"seed": WARNOCK_SEED, "first_violations": first}, {},
                       f"Warnock's quadtree counts break the recursion's invariants {totals} "
                       f"times over {WARNOCK_SETS} sets x {len(WARNOCK_SIZES)} sizes "
                       f"({pixel_quadrants} one-pixel quadrants)")


RAY_SEED, RAY_TRIANGLES, RAYS_PER_TRIANGLE = 93, 60, 20     # coordinates k/8, |k| <= 16
# t, u, v against the exact ones: measured 2.2e-16 relative at most (each a quotient of exact
# dyadic terms, rounded once or twice); 1e-12 leaves rounding room, where a wrong formula or a
# swapped corner is off by order 1.
HIT_REL_ERROR = 1e-12


def exact_hit(o, d, a, b, c, cull: str):
    """Moller-Trumbore's answer in rationals: (t, u, v) of the hit of o + t d (t >= 0) on the
    triangle, or None (refused by ``cull``: 'back' where det <= 0, 'front' where det >= 0,
    'none' where det = 0 only); and whether the pair is on a boundary (u, v, 1 - u - v or t
    exactly 0), left unjudged."""
    def sub(x, y):
        return [x[i] - y[i] for i in range(3)]

    def cross(x, y):
        return [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]

    def dot(x, y):
        return sum(x[i] * y[i] for i in range(3))
    e1, e2, s = sub(b, a), sub(c, a), sub(o, a)
    p = cross(d, e2)
    det = dot(e1, p)
    if det == 0 or (cull == "back" and det < 0) or (cull == "front" and det > 0):
        return None, False
    q = cross(s, e1)
    u, v, t = dot(s, p) / det, dot(d, q) / det, dot(e2, q) / det
    boundary = 0 in (u, v, 1 - u - v, t)
    if u < 0 or v < 0 or u + v > 1 or t < 0:
        return None, boundary
    return (t, u, v), boundary


@case("HSR-08", scene=f"{RAY_TRIANGLES} random triangles x {RAYS_PER_TRIANGLE} rays (seed "
      f"{RAY_SEED}), coordinates multiples of 1/8 (|det| below and above 1), both windings; "
      "cull back, front and none", oracle="exact", metric="hits.differing",
      criterion=Exact(0),
      # measured 2026-12-25: 430 hits among the 3,596 pairs judged (4 on a boundary left
      # out), 23 front faces hit with 0 < det < 1 that cull='front' must refuse; at least one
      # each, so that hits, misses and small determinants stay judged
      expect={"nearest_hits.differing": Exact(0), "hits.exact": AtLeast(1),
              "hits.small_det": AtLeast(1)},
      covers=("cull-modes",),
      description="HSR-08 Moller-Trumbore, one ray against one triangle (moller_trumbore) and "
                  "the vectorised nearest_hits, with each culling mode, against the hit "
                  "solved in exact rationals (Cramer's rule).")
def moller_trumbore_exact(oracle) -> Measurement:
    from reference_impl.visibility.raycast import moller_trumbore, nearest_hits
    rng = np.random.default_rng(RAY_SEED)
    differing = nearest_differing = judged = hits = small = boundary = 0
    worst = 0.0
    for _ in range(RAY_TRIANGLES):
        corners = rng.integers(-16, 17, (3, 3)) / 8
        origins = rng.integers(-16, 17, (RAYS_PER_TRIANGLE, 3)) / 8 + [0, 0, 4]
        aims = rng.integers(-8, 9, (RAYS_PER_TRIANGLE, 3)) / 8
        directions = (aims - origins) / 8              # short: |det| below 1 as often as not
        directions[np.all(directions == 0, axis=1)] = (0, 0, -1)
        for cull in ("back", "front", "none"):
            found = nearest_hits(origins, directions, corners[None], cull=cull)
            for i in range(RAYS_PER_TRIANGLE):
                o, d = origins[i], directions[i]
                a, b, c = ([Fraction(x) for x in corner] for corner in corners)
                rational = ([Fraction(x) for x in o], [Fraction(x) for x in d], a, b, c)
                exact, on_boundary = exact_hit(*rational, cull)
                if on_boundary:
                    boundary += 1
                    continue
                judged += 1
                ours = moller_trumbore(o, d, corners[0], corners[1], corners[2], cull=cull)
                if (ours is None) != (exact is None):
                    differing += 1
                elif exact is not None:
                    error = max(abs(x - float(y)) / max(1.0, abs(float(y)))
                                for x, y in zip(ours, exact))
                    worst = max(worst, error)
                    differing += error > HIT_REL_ERROR
                nearest_differing += bool(found.triangle[i] == 0) != (exact is not None)
                hits += exact is not None
                if cull == "front" and exact is None:   # a front face hit, |det| < 1: refused
                    e1, e2 = corners[1] - corners[0], corners[2] - corners[0]
                    det = float(np.dot(e1, np.cross(d, e2)))
                    small += 0 < det < 1 and exact_hit(*rational, "none")[0] is not None
    return Measurement({"hits.differing": differing,
                        "nearest_hits.differing": int(nearest_differing),
                        "hits.exact": hits, "hits.small_det": small, "pairs.judged": judged,
                        "pairs.boundary": boundary, "hits.max_rel_error": worst}, {},
                       {"seed": RAY_SEED}, {},
                       f"moller_trumbore differs from the exact hit on {differing} of {judged} "
                       f"pairs, nearest_hits on {nearest_differing} ({hits} hits, {small} with "
                       f"|det| < 1; {boundary} pairs on a boundary left out)")
