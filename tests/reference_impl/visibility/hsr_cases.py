"""Tiny scenes and random triangle sets shared by the tests of the hidden-surface algorithms."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from reference_impl.visibility.algorithms import compare_buffers
from reference_impl.visibility.zbuffer import zbuffer

# Two triangles on 6 x 6 at constant depths (orthographic: w = 1). Triangle 0 covers the centres
# with c + r <= 4 (its hypotenuse is a bottom-right edge), triangle 1 those with r >= 1 and
# c >= r (its diagonal is a left edge, included).
TWO = np.array([[[0, 0], [6, 0], [0, 6]], [[1, 1], [6, 1], [6, 6]]], float)
TWO_FRONT_0 = np.array([[0, 0, 0, 0, 0, -1],
                        [0, 0, 0, 0, 1, 1],
                        [0, 0, 0, 1, 1, 1],
                        [0, 0, -1, 1, 1, 1],
                        [0, -1, -1, -1, 1, 1],
                        [-1, -1, -1, -1, -1, 1]])
# Triangle 1 in front: the same, but for the four centres both cover (rows, columns), which it
# now shows.
TWO_BOTH = (np.array([1, 1, 1, 2]), np.array([1, 2, 3, 2]))
TWO_FRONT_1 = TWO_FRONT_0.copy()
TWO_FRONT_1[TWO_BOTH] = 1

# Two triangles passing through each other on 8 x 8 (orthographic): triangle 0 leans from depth
# 1 (left) to 3 (right), triangle 1 from 3 to 1, both the same shape; they cross at x = 4, where
# the centres of column 4 (x = 4.5) already belong to triangle 1.
CROSS = np.array([[[0, 0], [8, 0], [8, 8]], [[0, 0], [8, 0], [8, 8]]], float)
CROSS_DEPTH = np.array([[1.0, 3.0, 3.0], [3.0, 1.0, 1.0]])
CROSS_IDS = np.array([[0, 0, 0, 0, 1, 1, 1, 1],
                      [-1, 0, 0, 0, 1, 1, 1, 1],
                      [-1, -1, 0, 0, 1, 1, 1, 1],
                      [-1, -1, -1, 0, 1, 1, 1, 1],
                      [-1, -1, -1, -1, 1, 1, 1, 1],
                      [-1, -1, -1, -1, -1, 1, 1, 1],
                      [-1, -1, -1, -1, -1, -1, 1, 1],
                      [-1, -1, -1, -1, -1, -1, -1, 1]])


def orthographic(depth):
    """inv_w and depth_over_w of corners at these eye depths, for a parallel projection."""
    depth = np.asarray(depth, float)
    return np.ones_like(depth), depth


def perspective(depth):
    """inv_w and depth_over_w of corners at these eye depths, for a perspective (w = d)."""
    depth = np.asarray(depth, float)
    return 1.0 / depth, np.ones_like(depth)


@st.composite
def triangle_sets(draw, max_triangles=5, size=12):
    """Random small triangle sets: screen corners, some snapped to the half-pixel grid (where
    the top-left rule decides), and depths of a parallel or a perspective projection."""
    count = draw(st.integers(1, max_triangles))
    seed = draw(st.integers(0, 2 ** 31))
    rng = np.random.default_rng(seed)
    screen = rng.uniform(-2, size + 2, (count, 3, 2))
    screen = np.where(rng.random(screen.shape) < 0.3, np.round(screen * 2) / 2, screen)
    depth = rng.uniform(1.0, 4.0, (count, 3))
    projection = draw(st.sampled_from([orthographic, perspective]))
    return (screen, *projection(depth), size, size)


def assert_like_zbuffer(buffers, screen, inv_w, depth_over_w, width, height):
    """The triangle buffer equals the Z-buffer's except at depth ties, and so do the depth and
    the weights wherever the triangles agree."""
    reference = zbuffer(screen, inv_w, depth_over_w, width, height)
    counts = compare_buffers(buffers, reference)
    assert counts["coverage"] == 0 and counts["unexplained"] == 0, counts
    same = buffers.triangle == reference.triangle
    np.testing.assert_array_equal(buffers.depth[same], reference.depth[same])
    np.testing.assert_allclose(buffers.weights[same], reference.weights[same], rtol=0,
                               atol=1e-12)
    return counts


@st.composite
def tied_triangle_sets(draw, max_triangles=5, size=10):
    """Random triangles at two constant depths (orthographic): overlapping triangles at the same
    depth tie exactly, where the Z-buffer keeps the first drawn."""
    screen, _, _, width, height = draw(triangle_sets(max_triangles, size))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 31)))
    depth = np.repeat(rng.integers(1, 3, (len(screen), 1)).astype(float), 3, axis=1)
    return (screen, *orthographic(depth), width, height)
