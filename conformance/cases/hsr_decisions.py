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
  sort runs that test once and nothing else (``statistics["tests"]``), moving and splitting
  nothing; where no test decides, it moves Q once if Q can go first (the reversed tests 3' and
  4'), and splits otherwise.
- HSR-03, the partition plane of the BSP tree's root: the reference's documented choice (the
  course leaves it open), among the first five polygons the first whose plane cuts none
  of the others, else the fewest cuts, ties going to the most even split (the fewest
  ``|2 ahead - n|``), the first candidate on a full tie.
- HSR-08, Moller-Trumbore: one ray against one triangle with each culling mode, the hit
  (t, u, v) solved by Cramer's rule in rationals, coordinates multiples of 1/8 (exact in
  floats) so that determinants below 1 occur.
- HSR-08, the nearest hit on a tie: triangles drawn twice and coplanar pairs, the nearest t
  solved in rationals; the winner is at that t and never a later copy of a triangle, in the
  BVH's search and the course's.
- HSR-08, the t range: closed at both ends, on flat triangles whose BVH boxes start at the hit.
- HSR-01, the back-face test: the sign of the eye vector's dot product with the normal in
  rationals, on faces of 2^-30 and 2^20 units, eyes at infinity and in the face's own plane.
- HSR-07, the Z-buffer's coverage: triangles with corners at multiples of 1/2 px (edges
  through centres), both forms against the top-left rule derived and evaluated in integers.
- HSR-04, Warnock's statistics: what the course's recursion implies of any quadtree (each
  quadrant visited counted in one case, the image the one quadrant of level 0, four children
  per subdivision on a power-of-two square, two to four on odd sides).
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from conformance.judging.criteria import AtLeast, Exact
from conformance.judging.measurement import Measurement
from conformance.registry import case
from oracles.exact_arithmetic import shoelace
from reference_impl.visibility.bsp import build
from reference_impl.visibility.painter import newell_test, painter, painter_simple
from reference_impl.visibility.polygons import triangle_pieces

NEWELL_SEED, NEWELL_PAIRS, NEWELL_SPAN = 27, 600, 10     # corners in [0, 10]^2, depths 2 to 10
BSP_SEED, BSP_SETS, BSP_TRIANGLES, BSP_SPAN = 45, 150, 6, 12
# The documented choice looks at the first five polygons (bsp.py's docstring); the number is
# the specification here, not read from the module it judges.
ROOT_CANDIDATES = 5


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
    # Depths from 2 (z_s >= 1), the draws the measured counts beside each case come from. (At
    # depth 1 a corner at the origin has z_s = 0, where the BSP build once looped: the set is
    # tests/reference_impl/visibility/test_bsp.py's OFF_OWN_PLANE.)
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
    if len(overlap) < 3 or shoelace(overlap) == 0:
        return 5
    return 0


@case("HSR-02", scene=f"{NEWELL_PAIRS} random pairs of triangles (seed {NEWELL_SEED}), integer "
      f"corners in [0, {NEWELL_SPAN}]^2 and depths 2 to 10, a parallel projection",
      oracle="exact", metric="newell_test.differing", criterion=Exact(0),
      expect={"painter.tests_differing": Exact(0),
              "painter_simple.tests_differing": Exact(0),
              # where a test decides, nothing is moved or split; where none does, Q is moved
              # once if it can go first (3' or 4'), else the two are split (measured:
              # 263 pairs overlap in z with no test deciding, 23 of them movable)
              "painter.steps_differing": Exact(0), "painter_simple.steps_differing": Exact(0),
              "pairs.overlapping_undecided": AtLeast(1), "pairs.movable": AtLeast(1),
              # the pairs decided by each test, exact side (measured): none 323,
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
    steps_differing = {"painter": 0, "painter_simple": 0}
    undecided = movable_pairs = 0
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
        wanted = [0] * 6
        if test:
            wanted[test] = 1
        for name, stage in (("painter", painter), ("painter_simple", painter_simple)):
            result = stage(screen[pair], np.ones((2, 3)), depth[pair], NEWELL_SPAN + 1,
                           NEWELL_SPAN + 1)
            moves, splits = result.statistics["moves"], result.statistics["splits"]
            if test == 0:
                # No test deciding: where Q can go first (3': Q behind P's plane, or 4': P in
                # front of Q's), the course moves it, once, and then test 3 decides; else P
                # and Q cut each other.
                movable = (all(x >= 0 for x in _sides(_plane(exact[far]), exact[near]))
                           or all(x <= 0 for x in _sides(_plane(exact[near]), exact[far])))
                steps_differing[name] += (moves, splits) != (1, 0) if movable else splits == 0
                undecided += name == "painter"
                movable_pairs += movable and name == "painter"
            else:
                steps_differing[name] += moves + splits != 0
            if test != 0:
                differing[name] += result.statistics["tests"] != wanted
    metrics: dict[str, float] = {"newell_test.differing": differing["newell_test"],
               "painter.tests_differing": differing["painter"],
               "painter_simple.tests_differing": differing["painter_simple"],
               "painter.steps_differing": steps_differing["painter"],
               "painter_simple.steps_differing": steps_differing["painter_simple"],
               "pairs.overlapping_undecided": undecided, "pairs.movable": movable_pairs,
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
    for k in range(min(ROOT_CANDIDATES, n)):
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
      # sets where the balance decides the root (measured: 15 of the 150, the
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
      # one-pixel quadrants reached (measured: 1,136 over the 40 renders), so that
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



def _warnock_sets(rng, grid: int):
    """The sets of ``warnock_quadrant_cases``: (screen, depth, width, height), corners on a grid
    of 1/grid pixel (grid 2: on pixel centres and pixel corners, where boxes and edges pass
    exactly through the centres a quadrant is judged at)."""
    for _ in range(WARNOCK_SETS):
        for width, height in WARNOCK_SIZES:
            screen, depth = _triangles(rng, WARNOCK_TRIANGLES, grid * max(width, height))
            screen = np.minimum(screen / grid, [width, height])
            u, v = screen[:, 1] - screen[:, 0], screen[:, 2] - screen[:, 0]
            keep = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] > 0      # counter-clockwise
            yield screen[keep], depth[keep], width, height


@case("HSR-04", scene=f"{WARNOCK_SETS} random sets of {WARNOCK_TRIANGLES} triangles (seed "
      f"{WARNOCK_SEED}) on 16x16 and 13x11 images, corners on the pixel grid and on the "
      f"half-pixel grid", oracle="exact", metric="quadtree.renders_differing",
      criterion=Exact(0),
      # surrounding quadrants reached (measured: 284 over the 80 renders), so that the case
      # with a depth comparison is among those compared
      expect={"quadtree.surrounding": AtLeast(1)},
      covers=("image-sizes", "exact-corners"),
      description="HSR-04 Warnock's quadrants per case (empty, single, surrounding, one pixel, "
                  "subdivided) and per level against the course's recursion decided exactly "
                  "(oracles.exact_arithmetic.warnock_statistics): which polygons each "
                  "quadrant keeps, not only the pixels it leaves.")
def warnock_quadrant_cases(oracle) -> Measurement:
    from reference_impl.visibility.warnock import warnock
    rng = np.random.default_rng(WARNOCK_SEED)
    differing, surrounding = 0, 0
    first: list[dict] = []
    for grid in (1, 2):
        for k, (screen, depth, width, height) in enumerate(_warnock_sets(rng, grid)):
            ours = warnock(screen, np.ones((len(screen), 3)), depth, width, height).statistics
            exact = oracle.warnock_statistics(screen, depth, width, height)
            surrounding += exact["surrounding"]
            if ours != exact:
                differing += 1
                if len(first) < 5:
                    first.append({"grid": grid, "set": k, "ours": ours, "exact": exact})
    return Measurement({"quadtree.renders_differing": differing,
                        "quadtree.surrounding": surrounding}, {},
                       {"seed": WARNOCK_SEED, "first_differing": first}, {},
                       f"Warnock's quadrant counts differ from the exact recursion's on "
                       f"{differing} of {4 * WARNOCK_SETS} renders")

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
      # measured: 430 hits among the 3,596 pairs judged (4 on a boundary left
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


# The nearest hit of each ray among triangles that tie: every triangle drawn twice (its copy
# later in the list) and pairs sharing a plane, coordinates multiples of 1/8 as above. The
# nearest t is solved in rationals (exact_hit, cull 'none') over every triangle; the expected
# triangle is one at that t, never a copy (the lowest index wins a tie, the rule the Z-buffer's
# first drawn sets: raycast.py). Rays with a boundary hit are left out.
TIE_SEED, TIE_SETS, TIE_TRIANGLES, TIE_RAYS = 94, 12, 4, 24


def _tie_set(rng) -> np.ndarray:
    """TIE_TRIANGLES triangles, then a second triangle in each one's plane (its corners moved
    within the plane), then the copies of all of them: (3 TIE_TRIANGLES, 3, 3)."""
    base = rng.integers(-16, 17, (TIE_TRIANGLES, 3, 3)) / 8
    along = rng.integers(-4, 5, (TIE_TRIANGLES, 3, 2)) / 8
    e1, e2 = base[:, 1] - base[:, 0], base[:, 2] - base[:, 0]
    coplanar = base + along[..., :1] * e1[:, None] + along[..., 1:] * e2[:, None]
    return np.concatenate([base, coplanar, base, coplanar])


@case("HSR-08", scene=f"{TIE_SETS} sets of {TIE_TRIANGLES} random triangles, each with a "
      f"coplanar one and both drawn twice (seed {TIE_SEED}), {TIE_RAYS} rays a set",
      oracle="exact", metric="nearest.differing", criterion=Exact(0),
      # the draw must reach hits and ties: measured: 171 rays judged, each on a
      # tie between a triangle and its copy, 67 of them between coplanar triangles too
      expect={"nearest_simple.differing": Exact(0), "ties.judged": AtLeast(1),
              "ties.coplanar": AtLeast(1)},
      covers=("tie-rule",),
      description="HSR-08 the nearest hit among triangles at the same t (each drawn twice, "
                  "coplanar pairs): one at the exact nearest t, never the later copy, in both "
                  "searches (the BVH's nearest_hits and the course's nearest_hits_simple), "
                  "against the hits solved in exact rationals.")
def nearest_hit_tie_rule_exact(oracle) -> Measurement:
    from reference_impl.visibility.raycast import nearest_hits, nearest_hits_simple
    rng = np.random.default_rng(TIE_SEED)
    differing = {"nearest": 0, "nearest_simple": 0}
    ties = coplanar = judged = 0
    for _ in range(TIE_SETS):
        triangles = _tie_set(rng)
        origins = rng.integers(-16, 17, (TIE_RAYS, 3)) / 8 + [0, 0, 4]
        aims = rng.integers(-8, 9, (TIE_RAYS, 3)) / 8
        directions = aims - origins
        found = {"nearest": nearest_hits(origins, directions, triangles, cull="none"),
                 "nearest_simple": nearest_hits_simple(origins, directions, triangles,
                                                       cull="none")}
        exact_triangles = [[[Fraction(x) for x in corner] for corner in t] for t in triangles]
        for i in range(TIE_RAYS):
            o, d = ([Fraction(x) for x in v] for v in (origins[i], directions[i]))
            answers = [exact_hit(o, d, a, b, c, "none") for a, b, c in exact_triangles]
            hit_t = [a[0][0] for a in answers if a[0] is not None]
            if not hit_t:
                continue
            nearest = min(hit_t)
            at = [k for k, a in enumerate(answers) if a[0] is not None and a[0][0] == nearest]
            # a boundary hit at that t (an edge shared by coplanar triangles) is left to rounding
            if any(answers[k][1] for k in range(len(answers))
                   if answers[k][0] is not None and answers[k][0][0] == nearest) or \
                    any(a[1] and a[0] is None for a in answers):
                continue
            judged += 1
            ties += len(at) > 1
            coplanar += len({k % (2 * TIE_TRIANGLES) for k in at}) > 1
            for name, hits in found.items():
                # Coplanar triangles reach the same exact t through different roundings, so
                # either may be nearer in floats; a copy's t is its original's bit for bit, so
                # a copy must never win: the winner is at the exact t, and an original.
                won = int(hits.triangle[i])
                differing[name] += won not in at or won >= 2 * TIE_TRIANGLES
    return Measurement({"nearest.differing": differing["nearest"],
                        "nearest_simple.differing": differing["nearest_simple"],
                        "rays.judged": judged, "ties.judged": ties, "ties.coplanar": coplanar},
                       {}, {"seed": TIE_SEED}, {},
                       f"of {judged} rays hitting a tie set, nearest_hits gives a triangle not "
                       f"at the exact nearest t, or a copy, on {differing['nearest']}, "
                       f"nearest_hits_simple on {differing['nearest_simple']} ({ties} ties, "
                       f"{coplanar} between coplanar triangles)")


# Backface culling's test, the sign of (eye - w a) . ((b - a) x (c - a)): integer corners to
# +-2^9 (every product exact in float64), scaled by 2^-30 (exact: tiny faces, whose products
# are far below 1) or 2^20; eyes at finite points (w = 1) and at infinity (w = 0, a parallel
# view), and one eye in each triangle's own plane (edge-on: the product is exactly 0, culled).
CULL_SEED, CULL_TRIANGLES, CULL_SCALES = 95, 400, (2.0 ** -30, 1.0, 2.0 ** 20)


def exact_front(triangle, eye) -> bool:
    """Whether ``eye`` (homogeneous) sees the triangle's front, in rationals."""
    a, b, c = ([Fraction(x) for x in corner] for corner in triangle)
    e1, e2 = [b[i] - a[i] for i in range(3)], [c[i] - a[i] for i in range(3)]
    normal = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
              e1[0] * e2[1] - e1[1] * e2[0]]
    w = Fraction(eye[3])
    return sum((Fraction(eye[i]) - w * a[i]) * normal[i] for i in range(3)) > 0


@case("HSR-01", scene=f"{CULL_TRIANGLES} random triangles (seed {CULL_SEED}) at scales "
      f"2^-30, 1 and 2^20, eyes finite, at infinity and edge-on", oracle="exact",
      metric="front_facing.differing", criterion=Exact(0),
      # measured: of 4,800 (triangle, eye) pairs 1,816 see the front and 2,984
      # the back, 1,200 of those edge-on
      expect={"front_facing_mesh.differing": Exact(0), "edge_on": AtLeast(1),
              "front": AtLeast(1), "back": AtLeast(1)},
      covers=("edge-on", "scale-extremes", "eye-at-infinity"),
      description="HSR-01 the back-face test of front_facing and front_facing_mesh against the "
                  "sign of the eye vector's dot product with the normal in exact rationals, "
                  "tiny and large faces, eyes at a point, at infinity and in the face's plane.")
def backface_test_exact(oracle) -> Measurement:
    from reference_impl.visibility.backface import front_facing, front_facing_mesh
    rng = np.random.default_rng(CULL_SEED)
    differing = {"front_facing": 0, "front_facing_mesh": 0}
    counts = {"edge_on": 0, "front": 0, "back": 0}
    for scale in CULL_SCALES:
        triangles = rng.integers(-512, 513, (CULL_TRIANGLES, 3, 3)) * scale
        eyes = [np.append(rng.integers(-512, 513, 3) * scale, 1.0),
                np.append(rng.integers(-512, 513, 3), 0.0),                 # a direction
                np.append(-rng.integers(-512, 513, 3), 0.0)]
        for triangle in triangles:
            a, b, c = triangle
            # an eye in the triangle's plane: a + i (b - a) + j (c - a), exact in floats
            i, j = rng.integers(-3, 4, 2)
            edge_on = np.append(a + i * (b - a) + j * (c - a), 1.0)
            for eye in (*eyes, edge_on):
                expected = exact_front(triangle, eye)
                counts["front" if expected else "back"] += 1
                counts["edge_on"] += eye is edge_on and not expected
                vertices, faces = triangle, np.array([[0, 1, 2]])
                differing["front_facing"] += bool(front_facing(triangle[None], eye)[0]) != expected
                differing["front_facing_mesh"] += bool(
                    front_facing_mesh(vertices, faces, eye)[0]) != expected
    return Measurement({"front_facing.differing": differing["front_facing"],
                        "front_facing_mesh.differing": differing["front_facing_mesh"],
                        **counts}, {}, {"seed": CULL_SEED}, {},
                       f"front_facing differs from the exact sign on "
                       f"{differing['front_facing']} of {counts['front'] + counts['back']} "
                       f"(triangle, eye) pairs, front_facing_mesh on "
                       f"{differing['front_facing_mesh']}")


# The Z-buffer's coverage against the top-left rule in exact integers: triangles with corners
# at multiples of 1/2 px in [0, 16]^2 (edges through pixel centres, vertices on them, every
# small slope, horizontal and vertical edges), each drawn alone on a 16x16 grid by both forms.
# The rule, derived here and not read from the rasteriser: a centre is covered when, for each
# edge, it lies strictly on the third corner's side, or on the edge and the edge is a left edge
# (the inside towards +x) or a top edge (horizontal, the inside towards +y, y pointing down).
COVER_SEED, COVER_TRIANGLES, COVER_SIZE = 96, 300, 16


def exact_coverage(corners2: np.ndarray, size: int) -> np.ndarray:
    """(size, size) coverage of a triangle whose corners are given doubled (integers), by the
    top-left rule at the centres (2c + 1, 2r + 1) in the same doubled units."""
    covered = np.zeros((size, size), bool)
    (ax, ay), (bx, by), (cx, cy) = corners2.tolist()
    area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    if area == 0:
        return covered
    for r in range(size):
        for c in range(size):
            px, py = 2 * c + 1, 2 * r + 1
            inside = True
            for (x0, y0), (x1, y1), (ox, oy) in (((ax, ay), (bx, by), (cx, cy)),
                                                 ((bx, by), (cx, cy), (ax, ay)),
                                                 ((cx, cy), (ax, ay), (bx, by))):
                dx, dy = x1 - x0, y1 - y0
                side = dx * (oy - y0) - dy * (ox - x0)          # the third corner's sign
                here = dx * (py - y0) - dy * (px - x0)
                if here * side > 0:
                    continue
                # on the edge: moving +x changes the edge function by -dy, moving +y by dx
                left = dy != 0 and -dy * side > 0
                top = dy == 0 and dx * side > 0
                if here != 0 or not (left or top):
                    inside = False
                    break
            covered[r, c] = inside
    return covered


@case("HSR-07", scene=f"{COVER_TRIANGLES} random triangles (seed {COVER_SEED}), corners at "
      f"multiples of 1/2 px in [0, {COVER_SIZE}]^2, each alone on {COVER_SIZE}x{COVER_SIZE}",
      oracle="exact", metric="zbuffer.pixels_differing", criterion=Exact(0),
      # measured: 6,351 covered pixels, 1,809 centres exactly on an edge's line
      expect={"zbuffer_simple.pixels_differing": Exact(0), "centres_on_edges": AtLeast(1)},
      covers=("edges-through-centres", "half-pixel-corners"),
      description="HSR-07 the Z-buffer's coverage (the vectorised and the course's form) of "
                  "triangles whose edges pass through pixel centres, against the top-left "
                  "rule evaluated in exact integers.")
def zbuffer_coverage_exact(oracle) -> Measurement:
    from reference_impl.visibility.zbuffer import zbuffer, zbuffer_simple
    rng = np.random.default_rng(COVER_SEED)
    differing = {"zbuffer": 0, "zbuffer_simple": 0}
    covered = on_edges = 0
    first: list = []
    for k in range(COVER_TRIANGLES):
        corners2 = rng.integers(0, 2 * COVER_SIZE + 1, (3, 2))
        expected = exact_coverage(corners2, COVER_SIZE)
        covered += int(expected.sum())
        screen = corners2[None] / 2.0
        ones = np.ones((1, 3))
        for name, stage in (("zbuffer", zbuffer), ("zbuffer_simple", zbuffer_simple)):
            seen = stage(screen, ones, ones, COVER_SIZE, COVER_SIZE).triangle == 0
            wrong = int((seen != expected).sum())
            differing[name] += wrong
            if wrong and len(first) < 5:
                first.append(k)
        centres = 2 * np.arange(COVER_SIZE) + 1
        px, py = np.meshgrid(centres, centres)
        for i in range(3):
            (x0, y0), (x1, y1) = corners2[i], corners2[(i + 1) % 3]
            on_edges += int(np.sum(((x1 - x0) * (py - y0) - (y1 - y0) * (px - x0)) == 0))
    return Measurement({"zbuffer.pixels_differing": differing["zbuffer"],
                        "zbuffer_simple.pixels_differing": differing["zbuffer_simple"],
                        "pixels_covered": covered, "centres_on_edges": on_edges}, {},
                       {"seed": COVER_SEED, "first_differing_triangles": first}, {},
                       f"the Z-buffer's coverage differs from the exact top-left rule at "
                       f"{differing['zbuffer']} pixels, the course's form at "
                       f"{differing['zbuffer_simple']} ({covered} covered; {on_edges} centres "
                       f"on an edge line)")


# The search's t range is closed, [t_min, t_max]: axis-aligned triangles (z = k/8, the rays
# along -z from z = 4, so that every t is exact and the BVH's boxes are flat, their entry t the
# hit's own) hit at exactly t_max or t_min must be found, and one ulp inside the range's other
# side must not.
RANGE_SEED, RANGE_TRIANGLES, RANGE_RAYS = 97, 24, 40


@case("HSR-08", scene=f"{RANGE_TRIANGLES} axis-aligned triangles (seed {RANGE_SEED}), "
      f"{RANGE_RAYS} rays along -z, t_max and t_min exactly at the nearest hit and one ulp "
      "beyond", oracle="exact", metric="range.wrong", criterion=Exact(0),
      expect={"rays.hitting": AtLeast(1)}, covers=("t-range-closed",),
      description="HSR-08 the nearest hit with t_max or t_min exactly at its t (the range is "
                  "closed) and one ulp past it (excluded), in both searches, on flat triangles "
                  "whose BVH boxes start at the hit; and no hit among no triangle.")
def hit_range_closed_exact(oracle) -> Measurement:
    from reference_impl.visibility.raycast import nearest_hits, nearest_hits_simple
    rng = np.random.default_rng(RANGE_SEED)
    corners = rng.integers(-16, 17, (RANGE_TRIANGLES, 3, 2)) / 8
    depth = rng.integers(-16, 17, RANGE_TRIANGLES) / 8
    triangles = np.concatenate([corners, np.repeat(depth[:, None, None], 3, axis=1)], axis=2)
    origins = np.column_stack([rng.integers(-16, 17, (RANGE_RAYS, 2)) / 8,
                               np.full(RANGE_RAYS, 4.0)])
    directions = np.tile([0.0, 0.0, -1.0], (RANGE_RAYS, 1))
    wrong = hitting = 0
    for search in (nearest_hits, nearest_hits_simple):
        free = search(origins, directions, triangles, cull="none")
        hit = free.triangle >= 0
        hitting = int(hit.sum())
        t = np.where(hit, free.t, 1.0)
        for t_min, t_max, found in ((0.0, t, True), (t, np.inf, True),
                                    (0.0, np.nextafter(t, 0), False),
                                    (np.nextafter(t, np.inf), np.inf, None)):
            hits = search(origins, directions, triangles, t_min=t_min, t_max=t_max, cull="none")
            if found is None:        # past the nearest: another, farther hit may remain
                wrong += int(np.sum(hit & (hits.triangle >= 0) & (hits.t <= t)))
            else:
                wrong += int(np.sum(hit & ((hits.triangle == free.triangle) != found)))
    # No triangle at all: every ray misses, in both searches (the BVH of nothing included).
    for search in (nearest_hits, nearest_hits_simple):
        empty = search(origins, directions, np.zeros((0, 3, 3)), cull="none")
        wrong += int(np.sum(empty.triangle != -1)) + int(np.sum(np.isfinite(empty.t)))
    return Measurement({"range.wrong": wrong, "rays.hitting": hitting}, {},
                       {"seed": RANGE_SEED}, {},
                       f"{wrong} answers wrong at the ends of the t range over {hitting} rays "
                       f"hitting (both searches)")
