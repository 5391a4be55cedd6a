"""HSR-03: the BSP tree (Schumacker 1969, Fuchs 1980).

The course: choose a reference plane, share space into its two half-spaces, put each polygon in
the half-space it occupies, cut the polygons that straddle the plane by it, and start again in
each half-space. To draw, from the root: find the half-space of the observer at the current
node; draw the subtree of the half-space where the observer is NOT (far), then the node's
polygons, then the subtree where the observer is (near) (``renderBSP``). Front to back, the
option, is the reverse order (near, node, far) with each pixel written only once.

Partition-plane choice (the course leaves it open): among the first five (CANDIDATES) polygons of a
node's list, the first whose plane cuts none of the others, else the one that cuts the fewest
(ties: the most even split). Cutting fewer polygons keeps the tree small; looking at a few
candidates only keeps the build at O(n) planes per node.

The tree is built in window coordinates (x, y, z_s) with the pseudo-depth of ``polygons``: the
planes of the scene stay planes there, and the eye is at z_s = -inf, the homogeneous point
EYE = (0, 0, -1, 0). :func:`build` and :func:`traverse` also take any polygons and eye, as in
the course's figures (viewpoints A and B).

Two versions, pluggable as the pipeline's visibility stage (``render(scene, rasterize=bsp)``):
``bsp_simple`` paints piece after piece, pixel after pixel; ``bsp`` paints with scatter
operations. The tree and its traversal are the same in both.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from reference_impl.visibility.buffers import stage_inputs
from reference_impl.visibility.painting import paint, paint_simple
from reference_impl.visibility.polygons import (
    PieceTable,
    Planes,
    all_vertices,
    any_vertex,
    split,
    triangle_pieces,
)
from reference_impl.visibility.stage import DepthBuffers

CANDIDATES = 5
EYE = np.array([0.0, 0.0, -1.0, 0.0])     # the viewer of window coordinates: z_s = -inf


@dataclass
class Node:
    """One partition plane (that of triangle ``plane``) and the pieces lying in it."""
    plane: int
    pieces: list
    front: "Node | None" = None            # the half-space z_s < plane (towards -z_s)
    back: "Node | None" = None


@dataclass
class BSPBuffers(DepthBuffers):
    """The BSP tree's buffers, the tree, and its statistics."""
    tree: Node | None = None
    statistics: dict = field(default_factory=dict)


def build(pieces: list, planes: Planes):
    """Build the BSP tree of ``pieces``; returns (root, statistics).

    Examples
    --------
    >>> screen = np.tile(np.array([[[0, 0], [4, 0], [0, 4]]], float), (3, 1, 1))
    >>> depth = np.array([[1.0] * 3, [3.0] * 3, [2.0] * 3])     # three parallel planes
    >>> root, stats = build(*triangle_pieces(screen, np.ones((3, 3)), depth))
    >>> root.plane, root.back.plane, root.back.front.plane, stats["splits"]
    (0, 1, 2, 0)
    """
    table = PieceTable(list(pieces))
    statistics = {"nodes": 0, "splits": 0, "depth": 0}
    root_holder: list = [None]
    # An explicit stack: a convex object makes a tree as deep as its number of faces.
    stack: list[tuple[np.ndarray, list | _Slot, int, int]] = [
        (np.arange(len(pieces)), root_holder, 0, 1)]
    while stack:
        members, holder, slot, level = stack.pop()
        if not len(members):
            continue
        chosen, sides = _choose(members, table, planes)
        node = Node(int(table.source[members[chosen]]), [])
        statistics["nodes"] += 1
        statistics["depth"] = max(statistics["depth"], level)
        holder[slot] = node
        on = all_vertices(sides == 0)
        ahead = all_vertices(sides <= 0) & ~on
        behind = all_vertices(sides >= 0) & ~on
        node.pieces = [table.pieces[number] for number in members[on]]
        front, back = [members[ahead]], [members[behind]]
        for number in members[~(on | ahead | behind)]:     # straddling: cut by the plane
            back_part, front_part = split(table.pieces[number], planes, node.plane)
            statistics["splits"] += 1
            back.append(table.renumber([back_part]))
            front.append(table.renumber([front_part]))
        for name, part in (("front", front), ("back", back)):
            stack.append((np.concatenate(part), _Slot(node, name), 0, level + 1))
    return root_holder[0], statistics


class _Slot:
    """Where a child node goes: ``slot[0] = node`` sets the parent's attribute."""

    def __init__(self, parent: Node, name: str):
        self.parent, self.name = parent, name

    def __setitem__(self, _, node):
        setattr(self.parent, self.name, node)


def _choose(members, table: PieceTable, planes: Planes):
    """The partition polygon (index into ``members``) and every member's vertex sides.

    A piece cut from the candidate's own triangle lies on its plane by definition: its sides
    are 0, not the rounding of the cut's vertices (a cut vertex can be off its own plane by
    ulps, beyond SIDE_TOLERANCE where every term is near 0, and the piece would then go to one
    side and be chosen again there, for ever).
    """
    best: tuple[tuple[int, int], int, np.ndarray] | None = None
    sources = table.source[members]
    x, y, z = np.moveaxis(table.points[members], -1, 0).copy()     # gathered once, contiguous
    for k in range(min(CANDIDATES, len(members))):
        sides = planes.side_of(sources[k], x, y, z)
        sides[sources == sources[k]] = 0.0
        in_front = any_vertex(sides < 0)
        cuts = int(np.count_nonzero(in_front & any_vertex(sides > 0)))
        ahead = int(np.count_nonzero(all_vertices(sides <= 0) & in_front))
        score = (cuts, abs(2 * ahead - len(members)))
        if best is None or score < best[0]:
            best = (score, k, sides)
        if cuts == 0:
            break
    assert best is not None, "build never partitions an empty list"
    return best[1], best[2]


def eye_in_front(node: Node, planes: Planes, eye) -> bool:
    """Is the (homogeneous) eye on the front side (z_s smaller) of the node's plane?

    Examples
    --------
    >>> screen = np.array([[[0, 0], [4, 0], [0, 4]]], float)
    >>> planes = triangle_pieces(screen, np.ones((1, 3)), np.full((1, 3), 2.0))[1]
    >>> node = Node(0, [])
    >>> eye_in_front(node, planes, EYE), eye_in_front(node, planes, [0, 0, 5.0, 1])
    (True, False)
    """
    ex, ey, ez, ew = np.asarray(eye, float)
    t = node.plane
    return bool(ez - planes.a[t] * ex - planes.b[t] * ey - planes.c[t] * ew < 0)


def traverse(root: Node | None, planes: Planes, eye=EYE, front_to_back: bool = False) -> list:
    """The pieces in drawing order: the course's renderBSP (far subtree, node, near subtree),
    or its reverse (near, node, far) with ``front_to_back``.

    Examples
    --------
    >>> screen = np.tile(np.array([[[0, 0], [4, 0], [0, 4]]], float), (3, 1, 1))
    >>> depth = np.array([[1.0] * 3, [3.0] * 3, [2.0] * 3])
    >>> pieces, planes = triangle_pieces(screen, np.ones((3, 3)), depth)
    >>> root, _ = build(pieces, planes)
    >>> [p.source for p in traverse(root, planes)]                  # seen from z_s = -inf
    [1, 2, 0]
    >>> [p.source for p in traverse(root, planes, eye=[0, 0, 9.0, 1])]   # from behind
    [0, 2, 1]
    """
    order: list = []
    stack: list[Node | list | None] = [root]   # a node to expand, or a list of pieces to emit
    while stack:
        item = stack.pop()
        if item is None:
            continue
        if isinstance(item, list):
            order.extend(item)
            continue
        near, far = ((item.front, item.back) if eye_in_front(item, planes, eye)
                     else (item.back, item.front))
        first, last = (near, far) if front_to_back else (far, near)
        stack.extend([last, item.pieces, first])      # popped in reverse: first, node, last
    return order


def _bsp(paint_function, screen, inv_w, depth_over_w, width, height, front_to_back):
    screen, inv_w, depth_over_w = stage_inputs(screen, inv_w, depth_over_w)
    pieces, planes = triangle_pieces(screen, inv_w, depth_over_w)
    root, statistics = build(pieces, planes)
    order = traverse(root, planes, EYE, front_to_back)
    if paint_function is paint_simple:
        buffers = paint_simple(order, planes, inv_w, depth_over_w, width, height, front_to_back)
    else:   # the vectorised painting keeps the last piece drawn: give it back to front
        buffers = paint(order[::-1] if front_to_back else order, planes, inv_w, depth_over_w,
                        width, height)
    statistics["pieces"] = len(order)
    return BSPBuffers(buffers.depth, buffers.triangle, buffers.weights, root, statistics)


def bsp_simple(screen, inv_w, depth_over_w, width: int, height: int,
               front_to_back: bool = False) -> BSPBuffers:
    """The course's BSP tree, painted piece after piece (reference for :func:`bsp`): a
    visibility stage, whose inputs and result :mod:`reference_impl.visibility.buffers` describes.

    Parameters
    ----------
    front_to_back : bool
        Draw nearest first, writing each pixel once, instead of the painter's back to front.

    Returns
    -------
    BSPBuffers
        The Z-buffer's contract (depth, triangle, weights), plus the ``tree`` and
        ``statistics`` (nodes, splits, depth of the tree, pieces drawn).

    Examples
    --------
    >>> screen = np.array([[[0, 0], [6, 0], [0, 6]], [[1, 1], [6, 1], [6, 6]]], float)
    >>> depth = np.array([[1.0] * 3, [2.0] * 3])
    >>> result = bsp_simple(screen, np.ones((2, 3)), depth, 6, 6)
    >>> result.triangle[1].tolist(), result.statistics["nodes"], result.statistics["splits"]
    ([0, 0, 0, 0, 1, 1], 2, 0)
    """
    return _bsp(paint_simple, screen, inv_w, depth_over_w, width, height, front_to_back)


def bsp(screen, inv_w, depth_over_w, width: int, height: int,
        front_to_back: bool = False) -> BSPBuffers:
    """Vectorised BSP tree: same inputs and result as :func:`bsp_simple`.

    Examples
    --------
    >>> screen = np.array([[[0, 0], [6, 0], [0, 6]], [[1, 1], [6, 1], [6, 6]]], float)
    >>> depth = np.array([[1.0] * 3, [2.0] * 3])
    >>> bsp(screen, np.ones((2, 3)), depth, 6, 6, front_to_back=True).triangle[1].tolist()
    [0, 0, 0, 0, 1, 1]
    """
    return _bsp(paint, screen, inv_w, depth_over_w, width, height, front_to_back)
