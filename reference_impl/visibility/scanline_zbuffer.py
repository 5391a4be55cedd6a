"""HSR-06: the scan-line Z-buffer, a depth buffer one scan line long.

The course: for each scan line, a depth buffer and an image memory for that line only; each
polygon's segment on the line (its span) is taken in turn, the depth of each of its pixels
interpolated as in the Z-buffer, and the nearer one kept. Memory is O(width) instead of
O(width x height).

A span is the run of pixel centres of the scan line that the triangle covers under the
Z-buffer's rule (centres, top-left rule). :func:`row_spans` finds its ends where the scan line
crosses the triangle's edges, then checks the pixels at each end with the Z-buffer's own edge
functions, so that a span holds exactly the Z-buffer's pixels (rounding of the crossing point
cannot move a centre that lies on an edge). Depth and the first-drawn-wins tie are the
Z-buffer's: the result equals ``zbuffer``'s, buffer for buffer (tested).

Pluggable as the pipeline's visibility stage: ``render(scene, rasterize=scanline_zbuffer)``.
"""
from __future__ import annotations

import numpy as np

from reference_impl.raster.triangles import Edges
from reference_impl.visibility.buffers import block_pixels, centre_weights, show, stage_inputs
from reference_impl.visibility.stage import DepthBuffers
from reference_impl.visibility.zbuffer import empty_buffers, interpolate_depth


def row_spans(edges: Edges, screen, row: int, width: int, triangles=None):
    """The spans of the triangles on scan line ``row`` (y = row + 0.5).

    Returns (triangle, first column, end column) arrays, columns half-open, empty spans left
    out, in triangle order.

    Examples
    --------
    >>> screen = np.array([[[0, 0], [4, 0], [0, 4]]], float)
    >>> [a.tolist() for a in row_spans(Edges.of(screen), screen, 1, 8)]
    [[0], [0], [2]]
    """
    y = row + 0.5
    t = np.flatnonzero(edges.area > 0) if triangles is None else np.asarray(triangles)
    ys = screen[t, :, 1]
    t = t[(ys.min(axis=1) <= y) & (ys.max(axis=1) >= y)]
    if not len(t):
        return t, t, t
    a, b = screen[t], np.roll(screen[t], -1, axis=1)       # edges a -> b
    crosses = ((a[..., 1] - y) * (b[..., 1] - y) <= 0) & (a[..., 1] != b[..., 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        x = a[..., 0] + (y - a[..., 1]) * (b[..., 0] - a[..., 0]) / (b[..., 1] - a[..., 1])
    x_lo = np.where(crosses, x, np.inf).min(axis=1)
    x_hi = np.where(crosses, x, -np.inf).max(axis=1)
    keep = np.isfinite(x_lo)
    t, x_lo, x_hi = t[keep], x_lo[keep], x_hi[keep]
    first = np.clip(np.ceil(x_lo - 0.5), -1, width).astype(np.int64)    # first centre >= x_lo
    last = np.clip(np.floor(x_hi - 0.5), -1, width).astype(np.int64)    # last centre <= x_hi
    # The exact ends: the first and last covered of the pixels next to each estimate.
    start = np.full(len(t), width + 2, np.int64)
    end = np.full(len(t), -2, np.int64)
    for offset in (1, 0, -1):
        for estimate, pick, better in ((first, start, np.less), (last, end, np.greater)):
            column = estimate + offset
            inside = (column >= 0) & (column < width)
            covered = inside & edges.covers(t, column + 0.5, np.full(len(t), y))[1]
            pick[:] = np.where(covered & better(column, pick), column, pick)
    keep = end >= start
    return t[keep], start[keep], end[keep] + 1


def scanline_zbuffer(screen, inv_w, depth_over_w, width: int, height: int) -> DepthBuffers:
    """The scan-line Z-buffer: same inputs and result as ``zbuffer``, those of every visibility
    stage (:mod:`reference_impl.visibility.buffers`).

    Examples
    --------
    >>> from reference_impl.visibility.zbuffer import zbuffer
    >>> screen = np.array([[[0, 0], [6, 0], [0, 6]], [[1, 1], [6, 1], [6, 6]]], float)
    >>> inputs = (screen, np.ones((2, 3)), np.array([[1.0] * 3, [2.0] * 3]), 6, 6)
    >>> line, whole = scanline_zbuffer(*inputs), zbuffer(*inputs)
    >>> line.triangle[1].tolist(), bool((line.depth == whole.depth).all())
    ([0, 0, 0, 0, 1, 1], True)
    """
    screen, inv_w, depth_over_w = stage_inputs(screen, inv_w, depth_over_w)
    buffers = empty_buffers(width, height)
    edges = Edges.of(screen)
    shown = []          # per scan line: the fragments its line buffer holds at the end
    for row in range(height):
        line_depth = np.full(width, np.inf)       # the depth buffer, one scan line long
        line_fragment = np.full(width, -1)        # which fragment it holds
        t, c0, c1 = row_spans(edges, screen, row, width)
        # The fragments of every span of the line, span after span: their weights and depths
        # in one pass (the same numbers, element by element, as span by span).
        _, line_cols, span = block_pixels(np.full(len(t), row), np.full(len(t), row + 1), c0, c1)
        line_triangle = t[span]
        line_lam, _ = centre_weights(edges, line_triangle, row, line_cols)
        line_fragment_depth = interpolate_depth(line_lam, inv_w[line_triangle],
                                                depth_over_w[line_triangle])
        ends = np.cumsum(c1 - c0)
        for first, end in zip(ends - (c1 - c0), ends):          # the spans in drawing order
            cols, depth = line_cols[first:end], line_fragment_depth[first:end]
            nearer = depth < line_depth[cols]       # strict: the first drawn wins a tie
            cols = cols[nearer]
            line_depth[cols] = depth[nearer]
            line_fragment[cols] = first + np.flatnonzero(nearer)
        held = np.flatnonzero(line_fragment >= 0)
        fragment = line_fragment[held]
        shown.append((np.full(len(held), row), held, line_triangle[fragment], line_lam[fragment],
                      line_fragment_depth[fragment]))
    # The image takes the fragments the line buffers hold: its depth rows end equal to them.
    if shown:
        rows, cols, triangle, lam, depth = (np.concatenate(a) for a in zip(*shown))
        show(buffers, rows, cols, triangle, lam, inv_w, depth_over_w, depth)
    return buffers
