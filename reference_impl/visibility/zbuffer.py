"""HSR-07: the Z-buffer (Catmull 1974), with triangles sampled at pixel centres.

The colour buffer starts as the background and the depth buffer at the far value (inf); each
fragment's depth is interpolated and the nearest one is kept. The fragments are the pixel
centres each triangle covers, under the top-left rule (``reference_impl.raster.triangles``).

Depth is perspective-correct: 1/w and d/w are affine in screen space, so the eye depth of a
fragment is ``sum(l_k d_k / w_k) / sum(l_k / w_k)`` with screen barycentrics l_k. For parallel
projections w = 1 and this is the plain affine interpolation.

Two versions: ``zbuffer_simple`` follows the course (triangle after triangle, fragment after
fragment compared with the buffer); ``zbuffer`` computes every fragment of many triangles at once
with numpy. They give identical buffers (tested).
"""
from __future__ import annotations

import numpy as np

from reference_impl.raster.triangles import (
    FRAGMENTS_PER_CHUNK,
    Edges,
    fragments_by_size,
    pixel_bounds,
)
from reference_impl.visibility.stage import DepthBuffers, fragment_stage

UNDRAWN = np.iinfo(np.int64).max  # above every triangle index, for the scatter-minimum of ties


class LazyWeights(DepthBuffers):
    """Depth buffers whose weights are computed from the triangles when first asked for.

    Flat and unlit shading never use the weights: computing and writing three of them for every
    fragment that wins a depth test was a third of the vectorised Z-buffer's time. They are
    recomputed exactly as the rasteriser computed them (the same edge-function products, see
    :func:`pixel_weights`), so they are the same numbers, bit for bit (tested).
    """

    def __init__(self, depth, triangle, screen, inv_w):
        self.depth, self.triangle = depth, triangle
        self._screen, self._inv_w, self._weights = screen, inv_w, None

    @property
    def weights(self) -> np.ndarray:
        if self._weights is None:
            hit = np.flatnonzero(self.triangle.reshape(-1) >= 0)
            weights = np.zeros(self.triangle.shape + (3,))
            weights.reshape(-1, 3)[hit] = self.weights_at(hit)
            self._weights = weights
        return self._weights

    @weights.setter
    def weights(self, value):
        self._weights = value

    def weights_at(self, pixels) -> np.ndarray:
        if self._weights is not None:
            return super().weights_at(pixels)
        triangle = self.triangle.reshape(-1)[pixels]
        return pixel_weights(self._screen, self._inv_w, triangle, pixels, self.triangle.shape[1])


def interpolate_depth(screen_weights, inv_w, depth_over_w):
    """Eye depth from screen barycentrics: d/w and 1/w are affine in screen space.

    >>> float(interpolate_depth(np.array([0.5, 0.5, 0.0]), np.array([1.0, 1 / 3, 1.0]),
    ...                         np.array([1.0, 1.0, 1.0])))    # depths 1 and 3: harmonic mean
    1.5
    """
    return _depth(*_corners_first(screen_weights, inv_w, depth_over_w))


def correct_weights(screen_weights, inv_w):
    """Perspective-correct barycentrics from screen ones: ``l_k / w_k`` renormalised.

    >>> correct_weights(np.array([0.5, 0.5, 0.0]), np.array([1.0, 1 / 3, 1.0])).tolist()
    [0.75, 0.25, 0.0]
    """
    weights = _weights(*_corners_first(screen_weights, inv_w))
    return weights.transpose((*range(1, weights.ndim), 0))


def _corners_first(*arrays):
    """Views with the corner axis first: (3, ...) arrays whose rows numpy runs through fast.

    The arrays broadcast together first. Written with ``transpose`` rather than
    ``np.moveaxis`` and ``np.broadcast_arrays``, whose argument checks cost more than the
    arithmetic on the few pixels of one Warnock quadrant or one span.
    """
    arrays = [np.asarray(a, np.float64) for a in arrays]
    shape = arrays[0].shape
    if any(a.shape != shape for a in arrays):
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
        arrays = [a if a.shape == shape else np.broadcast_to(a, shape) for a in arrays]
    corner_axis_first = (len(shape) - 1, *range(len(shape) - 1))
    return [a.transpose(corner_axis_first) for a in arrays]


def _depth(lam, i, d):
    """interpolate_depth on (3, ...) arrays. The terms are summed one after the other, as
    ``sum(axis=-1)`` does (bit for bit), but ten times faster than a reduction over 3."""
    return (lam[0] * d[0] + lam[1] * d[1] + lam[2] * d[2]) / (
        lam[0] * i[0] + lam[1] * i[1] + lam[2] * i[2])


def _perspective_depth(lam, i):
    """:func:`_depth` where every d is 1."""
    return (lam[0] + lam[1] + lam[2]) / (lam[0] * i[0] + lam[1] * i[1] + lam[2] * i[2])


def _parallel_depth(lam, d):
    """:func:`_depth` where every i is 1."""
    return (lam[0] * d[0] + lam[1] * d[1] + lam[2] * d[2]) / (lam[0] + lam[1] + lam[2])


def _weights(lam, i):
    """correct_weights on (3, ...) arrays."""
    scaled = lam * i
    return scaled / (scaled[0] + scaled[1] + scaled[2])


@fragment_stage
def zbuffer_simple(screen, inv_w, depth_over_w, width: int, height: int,
                   mask=None, bounds=None) -> DepthBuffers:
    """The course's Z-buffer, one triangle at a time (reference for ``zbuffer``).

    Parameters
    ----------
    screen : (T, 3, 2) array
        Screen-space corners (x right, y down, pixel centres at +0.5).
    inv_w, depth_over_w : (T, 3) arrays
        1/w and eye depth / w of each corner, the two quantities affine in screen space.
    mask : (H, W) bool array, optional
        CLIP-06 during conversion: a fragment is written only where the mask is set.
    bounds : optional
        Not read: the course's form computes each triangle's pixel box itself.
    """
    buffers = empty_buffers(width, height)
    edges = Edges.of(screen)
    c0, c1, r0, r1 = pixel_bounds(screen, width, height)
    for t in range(len(screen)):
        rows, cols = (grid.ravel() for grid in np.mgrid[r0[t]:r1[t], c0[t]:c1[t]])
        edge, inside = edges.covers(np.full(len(rows), t), cols + 0.5, rows + 0.5)
        for r, c, e in zip(rows[inside], cols[inside], edge[inside]):
            if mask is not None and not mask[r, c]:
                continue
            lam = e / edges.area[t]
            depth = interpolate_depth(lam, inv_w[t], depth_over_w[t])
            if depth < buffers.depth[r, c]:            # strict: the first drawn wins a tie
                buffers.depth[r, c], buffers.triangle[r, c] = depth, t
                buffers.weights[r, c] = correct_weights(lam, inv_w[t])
    return buffers


@fragment_stage
def zbuffer(screen, inv_w, depth_over_w, width: int, height: int, mask=None,
            bounds=None) -> DepthBuffers:
    """Vectorised Z-buffer: same inputs and result as :func:`zbuffer_simple`.

    Drawing triangle after triangle with a strict test leaves at each pixel the nearest
    fragment, and of equally near ones the first drawn: the smallest (depth, triangle). That
    needs no order, so fragments come in chunks in any order (small triangles apart, see
    :func:`fragments_by_size`), many at once; the depth test of a chunk is a scatter-minimum of
    depth per pixel. A fragment wins where it is that minimum and strictly nearer than what
    earlier chunks left, or as near and of an earlier triangle; of two winners at one pixel (an
    exact tie inside the chunk) the pixel keeps the smaller triangle, a scatter-minimum too.
    ``bounds``, when given, are the triangles' ``pixel_bounds`` (which the pipeline computes for
    its limit on fragments).

    >>> screen = np.array([[[0, 0], [4, 0], [0, 4]], [[0, 0], [2, 0], [0, 2]]], float)
    >>> zbuffer(screen, np.ones((2, 3)), np.array([[2.0] * 3, [1.0] * 3]), 3, 3).triangle.tolist()
    [[1, 0, 0], [0, 0, -1], [0, -1, -1]]
    """
    depth_buffer = np.full(width * height, np.inf)
    triangle_buffer = np.full(width * height, -1, np.int64)
    inv_w, depth_over_w = np.asarray(inv_w, np.float64), np.asarray(depth_over_w, np.float64)
    carried, depth_of = _depth_form(inv_w, depth_over_w)
    for pixel, triangle, lam, values in fragments_by_size(screen, width, height, mask, carried,
                                                          bounds):
        # lam, values: (3, N), one row per corner (contiguous rows: the fast layout for numpy)
        depth = depth_of(lam, *values)
        before = depth_buffer[pixel]
        np.minimum.at(depth_buffer, pixel, depth)
        nearest = depth == depth_buffer[pixel]
        win = nearest & (depth < before)
        tie = np.flatnonzero(nearest & (depth == before))
        if len(tie):          # as near as an earlier chunk's: the first drawn of the two
            win[tie] = triangle[tie] < triangle_buffer[pixel[tie]]
        win = np.flatnonzero(win)
        if len(win) < len(pixel):
            pixel, triangle = pixel[win], triangle[win]
        # Two winners at one pixel (an exact tie inside the chunk): the first drawn.
        triangle_buffer[pixel] = UNDRAWN
        np.minimum.at(triangle_buffer, pixel, triangle)
    return LazyWeights(depth_buffer.reshape(height, width), triangle_buffer.reshape(height, width),
                       screen, inv_w)


def _depth_form(inv_w, depth_over_w):
    """The per-corner values a fragment's depth needs, and the function of (lam, *values)
    that computes it as :func:`_depth` does.

    A perspective projection's d/w is w/w, exactly 1, and a parallel one's 1/w is 1: a product
    by 1 is exact, so their sums of ``lam_k`` alone are ``_depth``'s sums bit for bit, with one
    value a corner to hand along with each fragment instead of two.
    """
    if np.all(depth_over_w == 1):
        return (inv_w,), _perspective_depth
    if np.all(inv_w == 1):
        return (depth_over_w,), _parallel_depth
    return (inv_w, depth_over_w), _depth


def pixel_weights(screen, inv_w, triangle, pixels, width: int) -> np.ndarray:
    """Perspective-correct barycentric weights (N, 3) of triangles ``triangle`` (N,) at the
    centres of flat pixels ``pixels`` (N,) ``r * width + c``: the Z-buffer's own arithmetic,
    the same edge-function products as ``raster.triangles.fragment_chunks``, so the same
    numbers bit for bit.

    >>> screen = np.array([[[0, 0], [4, 0], [0, 4.]]])
    >>> pixel_weights(screen, np.ones((1, 3)), np.array([0]), np.array([5]), 4).tolist()
    [[0.25, 0.375, 0.375]]
    """
    edges = Edges.of(screen)
    corner_rows = [a.T for a in (edges.dx, edges.dy, edges.x, edges.y)]
    inv_w = np.asarray(inv_w, np.float64).T
    pixels, triangle = np.asarray(pixels, np.int64), np.asarray(triangle, np.int64)
    out = np.empty((len(pixels), 3))
    for at in range(0, len(pixels), FRAGMENTS_PER_CHUNK):      # (temporaries in the cache)
        mine = triangle[at:at + FRAGMENTS_PER_CHUNK]
        rows, cols = np.divmod(pixels[at:at + FRAGMENTS_PER_CHUNK], width)
        dx, dy, x, y = (a[:, mine] for a in corner_rows)
        edge = dx * ((rows + 0.5) - y) - dy * ((cols + 0.5) - x)
        out[at:at + len(mine)] = _weights(edge / edges.area[mine], inv_w[:, mine]).T
    return out


def empty_buffers(width: int, height: int) -> DepthBuffers:
    """Buffers before any triangle: depth inf (far), triangle -1 (background), weights 0.

    >>> empty_buffers(2, 1).triangle.tolist()
    [[-1, -1]]
    """
    return DepthBuffers(np.full((height, width), np.inf), np.full((height, width), -1, np.int64),
                        np.zeros((height, width, 3)))
