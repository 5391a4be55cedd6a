"""HSR-02: the painter's algorithm, or depth sort (Newell, Newell and Sancha 1972).

The course: paint the polygons from the farthest to the nearest. Sort them by their farthest z;
when two polygons' z extents overlap, test whether the farther one P may be painted before Q
(that is, P hides no part of Q), in this order, the cheapest first:

1. their x extents on the screen are disjoint;
2. their y extents are disjoint;
3. P lies entirely behind Q's plane (on the side away from the eye);
4. Q lies entirely in front of P's plane (on the eye's side);
5. their projections do not overlap (the course intersects their edges: for convex polygons
   this is the same as finding an edge whose line separates them, which is what is computed).

If every test fails, P may hide Q: if Q may be painted first (tests 3 and 4 with P and Q
exchanged), Q moves to the head of the list and is marked. A marked polygon that would move
again reveals a cyclic overlap; then, and when neither order works (interpenetration), "on coupe
l'un des polygones par le plan de l'autre": Q by P's plane if it crosses it, else P by Q's; the
pieces take its place in the list.

Everything happens in window coordinates with the pseudo-depth z_s of ``polygons`` (affine on
the screen, larger is farther; the view is along +z_s). Two versions: ``painter_simple`` follows
the course pair after pair and pixel after pixel; ``painter`` runs the tests of the head polygon
against the whole list at once with numpy and paints with scatter operations. Both take
``split=False`` to show what the painter does without splitting: a cycle or an interpenetration
is then broken by painting the head polygon as it is, and the image is wrong there.

Both plug into the pipeline as its visibility stage::

    render(scene, rasterize=painter)
    render(scene, rasterize=functools.partial(painter, split=False))
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from reference_impl.errors import InvalidInputError
from reference_impl.visibility.buffers import stage_inputs
from reference_impl.visibility.painting import paint, paint_simple
from reference_impl.visibility.polygons import (
    Piece,
    PieceTable,
    Planes,
    split,
    triangle_pieces,
)
from reference_impl.visibility.stage import DepthBuffers

TESTS = ("x extents disjoint", "y extents disjoint", "P behind Q's plane",
         "Q in front of P's plane", "projections disjoint")


@dataclass
class PainterBuffers(DepthBuffers):
    """The painter's buffers, and what the depth sort did."""
    statistics: dict = field(default_factory=dict)
    order: list = field(default_factory=list)      # the pieces, in painting order


def newell_test(p: Piece, q: Piece, planes: Planes) -> int:
    """The number (1..5) of the first of the course's tests proving that P hides no part of Q,
    or 0 when all fail (P may hide Q).

    Examples
    --------
    >>> screen = np.array([[[0, 0], [2, 0], [0, 2]], [[4, 0], [6, 0], [4, 2]],
    ...                    [[0, 0], [6, 0], [0, 6]]], float)
    >>> pieces, planes = triangle_pieces(screen, np.ones((3, 3)),
    ...                                  np.array([[3.0] * 3, [2.0] * 3, [1.0] * 3]))
    >>> newell_test(pieces[0], pieces[1], planes)     # side by side
    1
    >>> newell_test(pieces[0], pieces[2], planes)     # behind the other's plane
    3
    >>> newell_test(pieces[2], pieces[0], planes)     # the near one over the far one
    0
    """
    if p.hi[0] <= q.lo[0] or q.hi[0] <= p.lo[0]:
        return 1
    if p.hi[1] <= q.lo[1] or q.hi[1] <= p.lo[1]:
        return 2
    if behind_plane(p, q, planes):
        return 3
    if in_front_of_plane(q, p, planes):
        return 4
    if projections_disjoint(p.points[:, :2], q.points[:, :2]):
        return 5
    return 0


def behind_plane(p: Piece, q: Piece, planes: Planes) -> bool:
    """Is every vertex of P behind or on the plane of Q?"""
    return bool(np.all(planes.side(q.source, p.points) >= 0))


def in_front_of_plane(p: Piece, q: Piece, planes: Planes) -> bool:
    """Is every vertex of P in front of or on the plane of Q?"""
    return bool(np.all(planes.side(q.source, p.points) <= 0))


def projections_disjoint(a: np.ndarray, b: np.ndarray) -> bool:
    """Do two convex polygons (k, 2) have disjoint interiors (touching is disjoint)?

    Examples
    --------
    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> projections_disjoint(square, square + [1, 0]), projections_disjoint(square, square + 0.5)
    (True, False)
    """
    for poly in (a, b):
        edge = np.roll(poly, -1, axis=0) - poly
        normal = np.stack([-edge[:, 1], edge[:, 0]], axis=1)
        pa, pb = normal @ a.T, normal @ b.T            # (edges, vertices)
        if np.any((pa.max(axis=1) <= pb.min(axis=1)) | (pb.max(axis=1) <= pa.min(axis=1))):
            return True
    return False


def _resolve(work: list, j: int, planes: Planes, statistics: dict, allow_split: bool) -> bool:
    """P = work[0] may hide Q = work[j]: move Q ahead or split. False: nothing can be done."""
    p, q = work[0], work[j]
    q_first = behind_plane(q, p, planes) or in_front_of_plane(p, q, planes)   # 3', 4'
    if q_first and q.moved == 0:
        q.moved += 1
        work.insert(0, work.pop(j))
        statistics["moves"] += 1
        return True
    if not allow_split:
        return False
    statistics["cycles" if q_first else "no_order"] += 1
    for index, (piece, other) in ((j, (q, p)), (0, (p, q))):
        behind, front = split(piece, planes, other.source)
        if behind is not None and front is not None:
            work[index:index + 1] = [behind, front]
            statistics["splits"] += 1
            return True
    if q_first and q.moved < len(work):    # a cycle with no polygon crossing another's plane
        q.moved += 1
        work.insert(0, work.pop(j))
        statistics["moves"] += 1
        return True
    return False


# The depth sort's moves and splits, per polygon given, beyond which it is refused as not
# settling. The course's sort moves each polygon once (marked) and splits only in a cycle or an
# interpenetration; the suite's scenes need at most 3.7 per polygon (warnock_deep: 49 moves and
# 39 splits for 24 polygons). A sort whose tests are inconsistent (a wrong test that keeps
# sending the same polygons ahead) would otherwise run for hours.
MAX_STEPS_PER_POLYGON = 32


def _within_budget(statistics: dict, polygons: int):
    """Refuse a depth sort that has made more than MAX_STEPS_PER_POLYGON moves and splits per
    polygon (and 64 in all, for the smallest scenes)."""
    steps = statistics["moves"] + statistics["splits"]
    if steps > MAX_STEPS_PER_POLYGON * polygons + 64:
        raise InvalidInputError(
            f"painter: the depth sort has not settled after {steps:,} moves and splits for "
            f"{polygons:,} polygons (MAX_STEPS_PER_POLYGON = {MAX_STEPS_PER_POLYGON})")


def _sort_statistics() -> dict[str, Any]:
    """The depth sort's counters, all zero; ``tests[k]``: the pairs that test k decided."""
    return {"moves": 0, "splits": 0, "cycles": 0, "no_order": 0, "unresolved": 0,
            "tests": [0] * 6}


def newell_order_simple(pieces: list, planes: Planes, split: bool = True):
    """The course's depth sort, pair after pair: the pieces in painting order, and statistics."""
    work = sorted(pieces, key=lambda piece: -piece.hi[2])       # farthest z first
    statistics = _sort_statistics()
    order: list[Piece] = []
    while work:
        p = work[0]
        for j in range(1, len(work)):
            q = work[j]
            if q.hi[2] <= p.lo[2]:             # z extents do not overlap: Q is nearer
                continue
            test = newell_test(p, q, planes)
            statistics["tests"][test] += 1
            if test == 0:
                if _resolve(work, j, planes, statistics, split):
                    _within_budget(statistics, len(pieces))
                    break
                statistics["unresolved"] += 1
        else:
            order.append(work.pop(0))
    return order, statistics


def newell_order(pieces: list, planes: Planes, split: bool = True):
    """Vectorised depth sort: the same decisions as :func:`newell_order_simple`, the head polygon
    tested against the whole list at once (tests 1 to 4 with numpy, test 5 where they all fail).

    The list is an array of piece numbers; the pieces' extents, sources and vertices (padded by
    repeating the first one) are arrays indexed by number.
    """
    everything = sorted(pieces, key=lambda piece: -piece.hi[2])
    statistics = _sort_statistics()
    table = PieceTable(everything)
    work = np.arange(len(everything))
    order: list[Piece] = []
    while len(work):
        p = everything[work[0]]
        rest = work[1:]
        overlapping = np.flatnonzero(table.hi[rest, 2] > table.lo[work[0], 2])
        test = _vector_tests(p, rest[overlapping], table, planes)
        restart, decided = False, len(test)
        # Only the pairs that tests 1 to 4 leave open are looked at one by one, in list order;
        # every pair before a move counts for the test that decided it.
        for at in np.flatnonzero(test == 0):
            j = overlapping[at]
            if projections_disjoint(p.points[:, :2], everything[rest[j]].points[:, :2]):
                test[at] = 5
                continue
            listed = [everything[i] for i in work]
            if _resolve(listed, int(j) + 1, planes, statistics, split):
                restart, decided = True, int(at) + 1
                break
            statistics["unresolved"] += 1
        for number, count in enumerate(np.bincount(test[:decided], minlength=6).tolist()):
            statistics["tests"][number] += count
        if restart:
            _within_budget(statistics, len(pieces))
            work = table.renumber(listed)
        else:
            order.append(p)
            work = work[1:]
    return order, statistics


def _vector_tests(p: Piece, candidates, table: PieceTable, planes: Planes) -> np.ndarray:
    """Tests 1 to 4 of P against the pieces numbered ``candidates``: the first that passes,
    or 0."""
    lo, hi = table.lo[candidates], table.hi[candidates]
    passes = [(p.hi[0] <= lo[:, 0]) | (hi[:, 0] <= p.lo[0]),
              (p.hi[1] <= lo[:, 1]) | (hi[:, 1] <= p.lo[1]),
              np.all(planes.side(table.source[candidates, None], p.points[None]) >= 0, axis=1),
              np.all(planes.side(p.source, table.points[candidates]) <= 0, axis=1)]
    first = np.zeros(len(candidates), np.int64)
    for number, passed in enumerate(passes, 1):
        first = np.where((first == 0) & passed, number, first)
    return first


def _painter(order_function, paint_function, screen, inv_w, depth_over_w, width, height, split):
    screen, inv_w, depth_over_w = stage_inputs(screen, inv_w, depth_over_w)
    pieces, planes = triangle_pieces(screen, inv_w, depth_over_w)
    order, statistics = order_function(pieces, planes, split=split)
    buffers = paint_function(order, planes, inv_w, depth_over_w, width, height)
    statistics["pieces"] = len(order)
    return PainterBuffers(buffers.depth, buffers.triangle, buffers.weights, statistics, order)


def painter_simple(screen, inv_w, depth_over_w, width: int, height: int,
                   split: bool = True) -> PainterBuffers:
    """The course's painter's algorithm (reference for :func:`painter`), a visibility stage
    (inputs and result as :mod:`reference_impl.visibility.buffers` says).

    Parameters
    ----------
    split : bool
        Split polygons in cyclic overlaps and interpenetrations (the complete algorithm); False
        paints the head polygon as it is instead.

    Returns
    -------
    PainterBuffers
        The Z-buffer's contract (depth, triangle, weights), plus ``statistics`` (moves; splits;
        cycles: a marked polygon to move again; no_order: neither order proved by the plane
        tests, as in an interpenetration or when each crosses the other's plane; unresolved
        pairs; how often each test decided) and ``order``, the pieces painted.

    Examples
    --------
    >>> screen = np.array([[[0, 0], [6, 0], [0, 6]], [[1, 1], [6, 1], [6, 6]]], float)
    >>> depth = np.array([[1.0] * 3, [2.0] * 3])          # triangle 0 is nearer
    >>> result = painter_simple(screen, np.ones((2, 3)), depth, 6, 6)
    >>> [piece.source for piece in result.order], result.triangle[1].tolist()   # farther first
    ([1, 0], [0, 0, 0, 0, 1, 1])
    """
    return _painter(newell_order_simple, paint_simple, screen, inv_w, depth_over_w, width,
                    height, split)


def painter(screen, inv_w, depth_over_w, width: int, height: int,
            split: bool = True) -> PainterBuffers:
    """Vectorised painter's algorithm: same inputs and result as :func:`painter_simple`.

    Examples
    --------
    One triangle twice, leaning opposite ways (they interpenetrate): one is split.

    >>> screen = np.array([[[0, 0], [8, 0], [8, 8]]] * 2, float)
    >>> depth = np.array([[1.0, 3.0, 3.0], [3.0, 1.0, 1.0]])
    >>> result = painter(screen, np.ones((2, 3)), depth, 8, 8)
    >>> result.statistics["splits"], result.triangle[0].tolist()
    (1, [0, 0, 0, 0, 1, 1, 1, 1])
    >>> painter(screen, np.ones((2, 3)), depth, 8, 8, split=False).triangle[0].tolist()
    [1, 1, 1, 1, 1, 1, 1, 1]
    """
    return _painter(newell_order, paint, screen, inv_w, depth_over_w, width, height, split)
