"""What the visibility stages share: their inputs, the Z-buffer's coverage and its numbers."""
from __future__ import annotations

import numpy as np

from reference_impl.raster.triangles import Edges
from reference_impl.visibility.buffers import centre_weights, show, stage_inputs
from reference_impl.visibility.zbuffer import empty_buffers, zbuffer

# A 4 x 2 band cut along its diagonal: triangle 0 above it (its top edge y = 0.5 through the
# centres of row 0), triangle 1 below (its bottom edge y = 2.5 through the centres of row 2).
BAND = np.array([[[0, 0.5], [4, 0.5], [4, 2.5]], [[0, 0.5], [4, 2.5], [0, 2.5]]])


def test_stage_inputs_lists_become_float_arrays():
    screen, inv_w, depth_over_w = stage_inputs([[[0, 0], [1, 0], [0, 1]]], [[1, 1, 1]],
                                               [[2, 3, 4]])
    assert [a.dtype.name for a in (screen, inv_w, depth_over_w)] == ["float64"] * 3
    assert screen.shape == (1, 3, 2) and depth_over_w.tolist() == [[2.0, 3.0, 4.0]]


def test_centre_weights_one_triangle_along_a_row():
    lam, inside = centre_weights(Edges.of(BAND), 0, 1, np.array([0, 1, 2, 3]))
    np.testing.assert_array_equal(lam, [[0.875, -0.375, 0.5], [0.625, -0.125, 0.5],
                                        [0.375, 0.125, 0.5], [0.125, 0.375, 0.5]])
    assert inside.tolist() == [False, False, True, True]


def test_centre_weights_top_edge_covers_bottom_edge_does_not():
    # one pixel centre of each triangle on its horizontal edge: the top-left rule decides
    lam, inside = centre_weights(Edges.of(BAND), np.array([0, 1]), np.array([0, 2]), 1)
    np.testing.assert_array_equal(lam, [[0.625, 0.375, 0.0], [0.0, 0.375, 0.625]])
    assert inside.tolist() == [True, False]


def test_show_writes_the_zbuffers_numbers():
    # a perspective triangle (w = 1, 2, 4): written where the Z-buffer shows it, every buffer
    # equals the Z-buffer's, bit for bit
    screen = np.array([[[0, 0], [4, 0], [0, 4]]], float)
    inv_w, depth_over_w = np.array([[1, 0.5, 0.25]]), np.ones((1, 3))
    reference = zbuffer(screen, inv_w, depth_over_w, 4, 4)
    rows, cols = np.nonzero(reference.triangle >= 0)
    lam, _ = centre_weights(Edges.of(screen), 0, rows, cols)
    buffers = empty_buffers(4, 4)
    show(buffers, rows, cols, 0, lam, inv_w, depth_over_w)
    np.testing.assert_array_equal(buffers.triangle, reference.triangle)
    np.testing.assert_array_equal(buffers.depth, reference.depth)
    np.testing.assert_array_equal(buffers.weights, reference.weights)


def test_show_one_pixel_leaves_the_others():
    buffers = empty_buffers(2, 2)
    show(buffers, 1, 0, 0, np.array([0.0, 1.0, 0.0]), np.array([[1.0, 0.5, 1.0]]),
         np.ones((1, 3)))
    assert buffers.triangle.tolist() == [[-1, -1], [0, -1]]
    assert buffers.depth.tolist() == [[np.inf, np.inf], [2.0, np.inf]]
    assert buffers.weights[1, 0].tolist() == [0.0, 1.0, 0.0]


def test_show_depth_of_the_depth_test_taken_as_given():
    # the scan-line Z-buffer and Warnock pass the depth their depth test computed
    buffers = empty_buffers(1, 1)
    show(buffers, 0, 0, 0, np.array([1.0, 0.0, 0.0]), np.ones((1, 3)), np.ones((1, 3)), 7.0)
    assert buffers.depth.tolist() == [[7.0]] and buffers.triangle.tolist() == [[0]]
