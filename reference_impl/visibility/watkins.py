"""HSR-05: Watkins' scan-line algorithm (1970).

The course, for each scan line: one segment per polygon (its span [in, out] on the line);
where spans overlap, the line is cut into intervals at every in and out, and at every point
where two overlapping segments cross in depth ("si intersection -> ajout d'un point sur la ligne
de balayage"); in each interval one segment is in front throughout: a depth test tells which,
and the interval takes its colour.

Spans are :func:`scanline_zbuffer.row_spans` (exactly the Z-buffer's pixel centres); depth along
a span is the pseudo-depth z_s of ``polygons``, affine along the line, so two segments cross at
most once, where their z_s are equal. The test is made at the middle of each interval, away from
its ends. A pixel centre exactly at a crossing is a depth tie: it goes to the interval on its
right.

Pluggable as the pipeline's visibility stage: ``render(scene, rasterize=watkins)``. With
``crossings=False`` the intersection points are not added (the interval between two ends takes
one segment even where the segments cross): the image is then wrong on interpenetrating
polygons, as the course warns.
"""
from __future__ import annotations

import numpy as np

from reference_impl.raster.triangles import Edges
from reference_impl.visibility.buffers import block_pixels, centre_weights, show, stage_inputs
from reference_impl.visibility.polygons import triangle_planes
from reference_impl.visibility.scanline_zbuffer import row_spans
from reference_impl.visibility.stage import DepthBuffers
from reference_impl.visibility.zbuffer import empty_buffers


def span_intervals(z_lo, z_hi, start, end, crossings: bool = True):
    """Cut a scan line into intervals: (interval ends, index of the visible span in each).

    ``z_lo``, ``z_hi`` are each span's depth at x = 0 and its slope (z = z_lo + z_hi x); spans
    are [start, end) in x. The visible span of an interval is the one with the smallest depth
    at its middle (-1 where none is active).

    Examples
    --------
    Two spans crossing at x = 4 (the course's figure: "2,1" then "1"):

    >>> ends, visible = span_intervals(np.array([0.0, 8.0]), np.array([1.0, -1.0]),
    ...                                np.array([0, 2]), np.array([8, 10]))
    >>> ends.tolist(), visible.tolist()
    ([0.0, 2.0, 4.0, 8.0, 10.0], [0, 0, 1, 1])
    >>> span_intervals(np.array([0.0, 8.0]), np.array([1.0, -1.0]), np.array([0, 2]),
    ...                np.array([8, 10]), crossings=False)[1].tolist()
    [0, 1, 1]
    """
    points = [start.astype(float), end.astype(float)]
    if crossings and len(start) > 1:
        i, j = np.triu_indices(len(start), 1)
        lo, hi = np.maximum(start[i], start[j]), np.minimum(end[i], end[j])
        slope = z_hi[i] - z_hi[j]
        with np.errstate(divide="ignore", invalid="ignore"):
            x = (z_lo[j] - z_lo[i]) / slope
        points.append(x[(hi > lo) & (slope != 0) & (x > lo) & (x < hi)])
    ends = np.unique(np.concatenate(points))
    middle = (ends[:-1] + ends[1:]) / 2
    active = (start[None, :] <= middle[:, None]) & (end[None, :] >= middle[:, None])
    depth = np.where(active, z_lo[None, :] + z_hi[None, :] * middle[:, None], np.inf)
    visible = np.where(active.any(axis=1), np.argmin(depth, axis=1), -1)
    return ends, visible


def watkins(screen, inv_w, depth_over_w, width: int, height: int,
            crossings: bool = True) -> DepthBuffers:
    """Watkins' scan-line hidden-surface removal, a visibility stage: for its inputs and
    result, see :mod:`reference_impl.visibility.buffers`.

    Parameters
    ----------
    crossings : bool
        Add the points where overlapping segments cross in depth (the complete algorithm).

    Examples
    --------
    One triangle twice, leaning opposite ways: they cross in depth at x = 4.

    >>> screen = np.array([[[0, 0], [8, 0], [8, 8]]] * 2, float)
    >>> depth = np.array([[1.0, 3.0, 3.0], [3.0, 1.0, 1.0]])
    >>> watkins(screen, np.ones((2, 3)), depth, 8, 8).triangle[0].tolist()
    [0, 0, 0, 0, 1, 1, 1, 1]
    >>> watkins(screen, np.ones((2, 3)), depth, 8, 8, crossings=False).triangle[0].tolist()
    [1, 1, 1, 1, 1, 1, 1, 1]
    """
    screen, inv_w, depth_over_w = stage_inputs(screen, inv_w, depth_over_w)
    buffers = empty_buffers(width, height)
    edges = Edges.of(screen)
    planes = triangle_planes(screen, inv_w, depth_over_w)
    a, b, c = planes.a, planes.b, planes.c
    drawn = []          # per scan line: (row, first column, end column, visible triangle)
    for row in range(height):
        t, start, end = row_spans(edges, screen, row, width)
        if not len(t):
            continue
        y = row + 0.5
        # A span's column c has its centre at c + 0.5: depth along the line in column units.
        ends, visible = span_intervals(a[t] * 0.5 + b[t] * y + c[t], a[t], start, end,
                                       crossings)
        first = np.ceil(ends[:-1]).astype(np.int64)     # the columns c in [ends[k], ends[k+1])
        last = np.ceil(ends[1:]).astype(np.int64)
        k = np.flatnonzero((visible >= 0) & (last > first))
        drawn.append((np.full(len(k), row), first[k], last[k], t[visible[k]]))
    if drawn:
        # The intervals drawn are disjoint (one scan line each, apart on it): the pixels of all
        # of them written in one pass get the numbers a pass per interval would.
        on_row, starts, stops, shown = (np.concatenate(a) for a in zip(*drawn))
        rows, cols, interval = block_pixels(on_row, on_row + 1, starts, stops)
        lam, _ = centre_weights(edges, shown[interval], rows, cols)
        show(buffers, rows, cols, shown[interval], lam, inv_w, depth_over_w)
    return buffers
