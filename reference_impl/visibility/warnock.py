"""HSR-04: Warnock's recursive subdivision of the image (1969), a quadtree.

The course, for each quadrant: find the polygons that may be visible in it, and draw it
directly in the simple cases:

- EMPTY: no polygon: the background;
- SINGLE: one polygon: its pixels in the quadrant, with its colour;
- SURROUNDING: a polygon covers the whole quadrant and is in front of all the others "sans test
  complexe": the quadrant is filled with it;

otherwise subdivide into four and start again; a quadrant of one pixel (PIXEL) with several
polygons shows the one nearest at the pixel centre.

With pixel-centre sampling a quadrant is a block of pixels and what it must show are its pixel
centres, so the tests use the rectangle R spanned by the block's centres:

- a polygon is left out of the list when its screen box misses R or one of its edges has every
  corner of R outside (a convex polygon then misses every centre of R);
- it surrounds the quadrant when it covers the four corners of R (convex: then every centre);
- it is in front of another when its pseudo-depth z_s (``polygons``), an affine function, is
  smaller at the four corners of R than the other's smallest value at them (the planes compared
  over the whole quadrant, without clipping them to the polygons);
- at a pixel the nearest polygon is decided as the Z-buffer does (interpolated eye depth at the
  centre, the first drawn wins a tie).

Coverage and depth are the Z-buffer's own functions, so the result equals the Z-buffer's except
where two surfaces meet at the same depth. ``warnock`` plugs into the pipeline as its visibility
stage (``render(scene, rasterize=warnock)``); its ``statistics`` count the quadrants of each
case and the subdivision depth.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from reference_impl.raster.triangles import Edges
from reference_impl.visibility.buffers import block_pixels, centre_weights, show, stage_inputs
from reference_impl.visibility.polygons import triangle_planes
from reference_impl.visibility.stage import DepthBuffers
from reference_impl.visibility.zbuffer import empty_buffers, interpolate_depth

CASES = ("empty", "single", "surrounding", "pixel", "subdivided")


@dataclass
class WarnockBuffers(DepthBuffers):
    """Warnock's buffers and statistics: quadrants per case, per level, the deepest level."""
    statistics: dict = field(default_factory=dict)


class _Scene:
    """The triangles as Warnock's tests need them."""

    def __init__(self, screen, inv_w, depth_over_w):
        self.screen, self.inv_w, self.depth_over_w = screen, inv_w, depth_over_w
        self.edges = e = Edges.of(screen)
        # Per triangle and edge (x, y, dx, dy) side by side, and its box (x_hi, x_lo, y_hi,
        # y_lo): every quadrant gathers rows of them, in one fancy index each rather than four
        # (the corner-first layout of Edges makes a gather slow, and there are 10^5 quadrants).
        self.edge_table = np.ascontiguousarray(np.stack([e.x, e.y, e.dx, e.dy], axis=-1))
        self.top_left = np.ascontiguousarray(e.top_left)
        lo, hi = screen.min(axis=1), screen.max(axis=1)
        self.box = np.ascontiguousarray(np.stack([hi[:, 0], lo[:, 0], hi[:, 1], lo[:, 1]], 1))
        planes = triangle_planes(screen, inv_w, depth_over_w)
        self.a, self.b, self.c = planes.a, planes.b, planes.c

    def corners(self, r0, r1, c0, c1):
        """The four corner centres of the block rows [r0, r1) x columns [c0, c1)."""
        return (np.array([c0, c1 - 1, c0, c1 - 1]) + 0.5, np.array([r0, r0, r1 - 1, r1 - 1]) + 0.5)

    def covers(self, triangles, px, py):
        """(len(triangles), len(px)) coverage of points by triangles, and the (.., .., 3) edge
        values: the Z-buffer's rule (``Edges.covers``), broadcast over triangles x points."""
        edge = self._edge_values(triangles, px, py)
        inside = np.all((edge > 0) | ((edge == 0) & self.top_left[triangles][:, None, :]), axis=2)
        inside &= (self.edges.area[triangles] > 0)[:, None]
        return inside, edge

    def _edge_values(self, triangles, px, py):
        """The (len(triangles), len(px), 3) edge functions, the products of ``Edges.covers``."""
        table = self.edge_table[triangles][:, None]             # (n, 1, 3, 4)
        x, y, dx, dy = table[..., 0], table[..., 1], table[..., 2], table[..., 3]
        return dx * (py[None, :, None] - y) - dy * (px[None, :, None] - x)

    def potentially_visible(self, triangles, px, py):
        """The triangles that may cover a centre of the rectangle with corners (px, py)."""
        box = self.box[triangles]
        t = triangles[(box[:, 0] >= px[0]) & (box[:, 1] <= px[1])
                      & (box[:, 2] >= py[0]) & (box[:, 3] <= py[2])]
        edge = self._edge_values(t, px, py)
        outside = (edge < 0) | ((edge == 0) & ~self.top_left[t][:, None, :])
        return t[~np.any(np.all(outside, axis=1), axis=1)]

    def depth_at(self, triangles, px, py):
        """Pseudo-depth of each triangle's plane at the points: (len(triangles), len(px))."""
        return (self.a[triangles, None] * px + self.b[triangles, None] * py
                + self.c[triangles, None])


def _surrounding_in_front(scene: _Scene, triangles, px, py):
    """The polygon that covers the four corners and is in front of all the others, or None."""
    covered, _ = scene.covers(triangles, px, py)
    z = scene.depth_at(triangles, px, py)
    for k in np.flatnonzero(covered.all(axis=1)):
        others = np.delete(np.arange(len(triangles)), k)
        if np.all(z[k].max() < z[others].min(axis=1)):
            return int(triangles[k])
    return None


class _Quadrants:
    """The drawn quadrants, kept until the recursion ends and then written in one pass.

    The quadrants drawn are leaves of the quadtree, hence disjoint: each pixel is written by one
    of them, so the order of the writes does not matter, and one vectorised pass over all their
    pixels computes the same numbers as a pass per quadrant (the same operations, element by
    element) without numpy's overhead on the few pixels of each.
    """

    def __init__(self, width: int, height: int):
        self.buffers = empty_buffers(width, height)
        self.blocks: list[tuple[int, int, int, int, int, bool]] = []

    def write(self, scene: _Scene) -> DepthBuffers:
        """Every drawn quadrant's pixels into the buffers; returns them."""
        if self.blocks:
            r0, r1, c0, c1, triangle, only_covered = (np.array(a) for a in zip(*self.blocks))
            rows, cols, block = block_pixels(r0, r1, c0, c1)
            lam, inside = centre_weights(scene.edges, triangle[block], rows, cols)
            keep = inside | ~only_covered[block]
            show(self.buffers, rows[keep], cols[keep], triangle[block][keep], lam[keep],
                 scene.inv_w, scene.depth_over_w)
        return self.buffers


def _draw(scene: _Scene, buffers: _Quadrants, triangle: int, r0, r1, c0, c1, only_covered):
    """Draw triangle ``triangle`` in the block (its covered pixels, or all of them)."""
    buffers.blocks.append((r0, r1, c0, c1, triangle, only_covered))


def _pixel(scene: _Scene, quadrants: _Quadrants, triangles, r: int, c: int):
    """A one-pixel quadrant: the nearest polygon at its centre, as the Z-buffer decides."""
    lam, inside = centre_weights(scene.edges, triangles, r, c)
    if not inside.any():
        return
    t, lam = triangles[inside], lam[inside]
    depth = interpolate_depth(lam, scene.inv_w[t], scene.depth_over_w[t])
    best = np.flatnonzero(depth == depth.min())
    k = best[np.argmin(t[best])]                   # a tie: the first triangle drawn wins
    show(quadrants.buffers, r, c, t[k], lam[k], scene.inv_w, scene.depth_over_w, depth[k])


def warnock(screen, inv_w, depth_over_w, width: int, height: int) -> WarnockBuffers:
    """Warnock's area subdivision, the course's recursion over quadrants; a visibility stage
    (its inputs: :mod:`reference_impl.visibility.buffers`).

    Returns
    -------
    WarnockBuffers
        The Z-buffer's contract (depth, triangle, weights), plus ``statistics``: quadrants drawn
        in each case of CASES, ``levels`` (quadrants visited at each depth) and ``depth`` (the
        deepest level; the whole image is level 0).

    Examples
    --------
    >>> screen = np.array([[[0, 0], [8, 0], [0, 8]], [[0, 0], [8, 0], [8, 8]]], float)
    >>> depth = np.array([[1.0] * 3, [2.0] * 3])
    >>> result = warnock(screen, np.ones((2, 3)), depth, 8, 8)
    >>> result.triangle[0].tolist()
    [0, 0, 0, 0, 0, 0, 0, 1]
    >>> result.statistics["surrounding"] > 0, result.statistics["depth"]
    (True, 3)
    """
    scene = _Scene(*stage_inputs(screen, inv_w, depth_over_w))
    buffers = _Quadrants(width, height)
    statistics: dict[str, Any] = {name: 0 for name in CASES}
    statistics.update(levels=[], depth=0)
    stack = [(0, height, 0, width, np.flatnonzero(scene.edges.area > 0), 0)]
    while stack:
        r0, r1, c0, c1, triangles, level = stack.pop()
        if level == len(statistics["levels"]):
            statistics["levels"].append(0)
        statistics["levels"][level] += 1
        statistics["depth"] = max(statistics["depth"], level)
        px, py = scene.corners(r0, r1, c0, c1)
        triangles = scene.potentially_visible(triangles, px, py)
        if not len(triangles):
            statistics["empty"] += 1
        elif len(triangles) == 1:
            statistics["single"] += 1
            _draw(scene, buffers, int(triangles[0]), r0, r1, c0, c1, only_covered=True)
        elif r1 - r0 == 1 and c1 - c0 == 1:
            statistics["pixel"] += 1
            _pixel(scene, buffers, triangles, r0, c0)
        elif (front := _surrounding_in_front(scene, triangles, px, py)) is not None:
            statistics["surrounding"] += 1
            _draw(scene, buffers, front, r0, r1, c0, c1, only_covered=False)
        else:
            statistics["subdivided"] += 1
            rm, cm = (r0 + r1 + 1) // 2, (c0 + c1 + 1) // 2
            for rows in ((r0, rm), (rm, r1)):
                for cols in ((c0, cm), (cm, c1)):
                    if rows[1] > rows[0] and cols[1] > cols[0]:
                        stack.append((*rows, *cols, triangles, level + 1))
    drawn = buffers.write(scene)
    return WarnockBuffers(drawn.depth, drawn.triangle, drawn.weights, statistics)
