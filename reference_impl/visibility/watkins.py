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

from reference_impl.visibility.polygons import pseudo_depth
from reference_impl.visibility.scanline_zbuffer import row_spans
from reference_impl.visibility.zbuffer import (
    DepthBuffers,
    Edges,
    correct_weights,
    empty_buffers,
    interpolate_depth,
)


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
    """Watkins' scan-line hidden-surface removal.

    Parameters
    ----------
    screen : (T, 3, 2) array
        Screen-space corners (x right, y down, pixel centres at +0.5).
    inv_w, depth_over_w : (T, 3) arrays
        1/w and eye depth / w of each corner.
    width, height : int
    crossings : bool
        Add the points where overlapping segments cross in depth (the complete algorithm).

    Examples
    --------
    >>> screen = np.array([[[0, 0], [6, 0], [0, 6]], [[1, 1], [6, 1], [6, 6]]], float)
    >>> depth = np.array([[1.0] * 3, [2.0] * 3])
    >>> watkins(screen, np.ones((2, 3)), depth, 6, 6).triangle[1].tolist()
    [0, 0, 0, 0, 1, 1]
    """
    screen, inv_w, depth_over_w = (np.asarray(a, float) for a in (screen, inv_w, depth_over_w))
    buffers = empty_buffers(width, height)
    edges = Edges.of(screen)
    z = pseudo_depth(inv_w, depth_over_w)
    p = np.concatenate([screen, z[..., None]], axis=-1)
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b = -normal[:, 0] / normal[:, 2], -normal[:, 1] / normal[:, 2]
    c = z[:, 0] - a * screen[:, 0, 0] - b * screen[:, 0, 1]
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
        for k in np.flatnonzero((visible >= 0) & (last > first)):
            cols = np.arange(first[k], last[k])
            s = t[visible[k]]
            edge, _ = edges.covers(np.full(len(cols), s), cols + 0.5, np.full(len(cols), y))
            lam = edge / edges.area[s]
            buffers.depth[row, cols] = interpolate_depth(lam, inv_w[s], depth_over_w[s])
            buffers.triangle[row, cols] = s
            buffers.weights[row, cols] = correct_weights(lam, inv_w[s])
    return buffers
