"""What every hidden-surface algorithm shares as a visibility stage: its inputs, and how the
visible triangle it finds at a pixel is written into the Z-buffer's contract.

A visibility stage (``pipeline.render``'s ``rasterize`` argument, an entry of
``algorithms.VISIBILITY``; its Protocol is ``visibility.stage.VisibilityStage``) is called as
``stage(screen, inv_w, depth_over_w, width, height)``, with

- ``screen``: (T, 3, 2) screen-space corners (x right, y down, pixel centres at +0.5);
- ``inv_w``, ``depth_over_w``: (T, 3) 1/w and eye depth / w of each corner, the two quantities
  affine in screen space;
- ``width``, ``height``: the image, in pixels;

and returns ``DepthBuffers`` (depth, triangle, weights). The algorithms differ in how they find
the visible triangle at each pixel centre (a depth buffer, a depth sort, a tree, a subdivision,
scan-line segments, rays); what the pixel then holds is the same for all of them
(:func:`show`): the triangle's eye depth and perspective-correct weights computed as the
Z-buffer computes them, so that two algorithms that pick the same triangle leave the same
numbers, bit for bit.
"""
from __future__ import annotations

import numpy as np

from reference_impl.raster.triangles import Edges
from reference_impl.visibility.stage import DepthBuffers
from reference_impl.visibility.zbuffer import correct_weights, interpolate_depth


def stage_inputs(screen, inv_w, depth_over_w):
    """A visibility stage's corners as float arrays: (screen, inv_w, depth_over_w).

    Examples
    --------
    >>> screen, inv_w, depth_over_w = stage_inputs([[[0, 0], [4, 0], [0, 4]]], [[1, 1, 1]],
    ...                                            [[2, 2, 2]])
    >>> screen.shape, inv_w.dtype.name, depth_over_w.tolist()
    ((1, 3, 2), 'float64', [[2.0, 2.0, 2.0]])
    """
    return tuple(np.asarray(a, float) for a in (screen, inv_w, depth_over_w))


def centre_weights(edges: Edges, triangle, rows, cols):
    """Screen barycentrics of ``triangle`` at the centres of pixels (rows, cols), and whether the
    triangle covers each centre (the Z-buffer's rule: centres, top-left edges).

    Each of ``triangle``, ``rows`` and ``cols`` is an int or an array of one length N: one
    triangle at many pixels, or many triangles at one pixel.

    Examples
    --------
    >>> edges = Edges.of(np.array([[[0, 0], [4, 0], [0, 4]]], float))
    >>> lam, inside = centre_weights(edges, 0, 1, np.array([0, 3]))
    >>> lam.tolist(), inside.tolist()
    ([[0.5, 0.125, 0.375], [-0.25, 0.875, 0.375]], [True, False])
    """
    # One triangle stays an int (the edge arrays broadcast over the pixels); only the pixel
    # centres need one entry each. Not np.broadcast_arrays: on the few pixels of a span it would
    # take a third of the call's time.
    px, py = np.asarray(cols) + 0.5, np.asarray(rows) + 0.5
    count = max(np.size(triangle), px.size, py.size)
    px, py = (np.full(count, p) if p.ndim == 0 else p for p in (px, py))
    edge, inside = edges.covers(triangle, px, py)
    return edge / edges.area[triangle][..., None], inside


def show(buffers: DepthBuffers, rows, cols, triangle, screen_weights, inv_w, depth_over_w,
         depth=None):
    """Pixels (rows, cols) show ``triangle``, hit at ``screen_weights``: write its eye depth, its
    index and its perspective-correct weights there, as the Z-buffer writes them.

    Parameters
    ----------
    buffers : DepthBuffers
        Written in place.
    rows, cols : int arrays (or ints)
        The pixels, as an index of the (H, W) buffers.
    triangle : int or int array
        The visible triangle at each pixel.
    screen_weights : (N, 3) or (3,) array
        Its screen barycentrics at the pixel centres (:func:`centre_weights`).
    inv_w, depth_over_w : (T, 3) arrays
        The stage's inputs, for every triangle.
    depth : array, optional
        The eye depth there, where a depth test has just computed it from the same weights
        (``interpolate_depth``: the same numbers); computed here otherwise.

    Examples
    --------
    >>> from reference_impl.visibility.zbuffer import empty_buffers
    >>> buffers = empty_buffers(3, 1)
    >>> show(buffers, 0, np.array([1, 2]), 0, np.array([[0.5, 0.5, 0.0], [0.0, 0.0, 1.0]]),
    ...      np.array([[1.0, 1 / 3, 1.0]]), np.array([[1.0, 1.0, 1.0]]))
    >>> buffers.depth.tolist(), buffers.triangle.tolist(), buffers.weights[0, 1].tolist()
    ([[inf, 1.5, 1.0]], [[-1, 0, 0]], [0.75, 0.25, 0.0])
    """
    if depth is None:
        depth = interpolate_depth(screen_weights, inv_w[triangle], depth_over_w[triangle])
    buffers.depth[rows, cols] = depth
    buffers.triangle[rows, cols] = triangle
    buffers.weights[rows, cols] = correct_weights(screen_weights, inv_w[triangle])


def block_pixels(r0, r1, c0, c1):
    """Every pixel of the blocks rows [r0, r1) x columns [c0, c1), row by row, and its block:
    what a stage that decides whole blocks (a Warnock quadrant, a Watkins interval) writes.

    Returns (rows, cols, block) index arrays, the blocks one after the other.

    >>> [a.tolist() for a in block_pixels(np.array([0, 5]), np.array([1, 7]), np.array([0, 3]),
    ...                                   np.array([2, 4]))]
    [[0, 0, 5, 6], [0, 1, 3, 3], [0, 0, 1, 1]]
    """
    width = c1 - c0
    count = (r1 - r0) * width
    block = np.repeat(np.arange(len(count)), count)
    within = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    return r0[block] + within // width[block], c0[block] + within % width[block], block
