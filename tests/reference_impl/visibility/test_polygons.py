"""The window-space planes of the triangles, shared by the painter, the BSP tree, Warnock and
Watkins."""
from __future__ import annotations

import numpy as np

from reference_impl.visibility.polygons import triangle_pieces, triangle_planes
from tests.reference_impl.visibility.hsr_cases import orthographic, perspective


def test_triangle_planes_parallel_projection_literal():
    # eye depths 2, 4, 6 at (0,0), (4,0), (0,4): z_s = d - 1 = 1 + x / 2 + y
    screen = np.array([[[0, 0], [4, 0], [0, 4]]], float)
    planes = triangle_planes(screen, *orthographic([[2.0, 4.0, 6.0]]))
    assert (planes.a.tolist(), planes.b.tolist(), planes.c.tolist()) == ([0.5], [1.0], [1.0])
    assert planes.z.tolist() == [[1.0, 3.0, 5.0]]


def test_triangle_planes_perspective_through_the_corners():
    # w = d = 1, 2, 4: z_s = 1 - 1/d is 0, 0.5, 0.75 at the corners
    screen = np.array([[[0, 0], [8, 0], [0, 8]]], float)
    planes = triangle_planes(screen, *perspective([[1.0, 2.0, 4.0]]))
    x, y = screen[0, :, 0], screen[0, :, 1]
    np.testing.assert_array_equal(planes.a[0] * x + planes.b[0] * y + planes.c[0],
                                  [0.0, 0.5, 0.75])


def test_triangle_planes_degenerate_triangle_has_none():
    screen = np.array([[[1, 1], [2, 2], [3, 3]]], float)        # on a line: no area
    planes = triangle_planes(screen, *orthographic([[1.0, 2.0, 3.0]]))
    assert not np.isfinite([planes.a[0], planes.b[0], planes.c[0]]).any()


def test_triangle_pieces_are_the_planes_corners():
    screen = np.array([[[0, 0], [4, 0], [0, 4]], [[1, 1], [1, 1], [1, 1]]], float)
    pieces, planes = triangle_pieces(screen, *orthographic([[2.0, 4.0, 6.0], [1.0, 1.0, 1.0]]))
    assert [piece.source for piece in pieces] == [0]
    assert pieces[0].points.tolist() == [[0.0, 0.0, 1.0], [4.0, 0.0, 3.0], [0.0, 4.0, 5.0]]
