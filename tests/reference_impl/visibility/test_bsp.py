"""HSR-03: the BSP tree: partition, splitting of straddling polygons, traversal from the eye."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

from reference_impl.visibility.bsp import EYE, bsp, bsp_simple, build, eye_in_front, traverse
from reference_impl.visibility.polygons import triangle_pieces
from tests.properties import examples
from tests.reference_impl.visibility.hsr_cases import (
    CROSS,
    CROSS_DEPTH,
    CROSS_IDS,
    assert_like_zbuffer,
    orthographic,
    perspective,
    triangle_sets,
)

PARALLEL = np.tile(np.array([[[0, 0], [4, 0], [0, 4]]], float), (3, 1, 1))


@pytest.mark.parametrize("function", [bsp, bsp_simple])
def test_bsp_straddling_polygon_split(function):
    result = function(CROSS, *orthographic(CROSS_DEPTH), 8, 8)
    np.testing.assert_array_equal(result.triangle, CROSS_IDS)
    assert result.statistics["splits"] == 1 and result.statistics["pieces"] == 3


@pytest.mark.parametrize("projection", [orthographic, perspective])
def test_bsp_traversal_far_node_near(projection):
    # three parallel planes at depths 1, 3, 2: root 0; 1 and 2 behind it
    pieces, planes = triangle_pieces(PARALLEL, *projection([[1.0] * 3, [3.0] * 3, [2.0] * 3]))
    root, statistics = build(pieces, planes)
    assert (root.plane, root.front, root.back.plane) == (0, None, 1)
    assert statistics == {"nodes": 3, "splits": 0, "depth": 3}
    assert [p.source for p in traverse(root, planes)] == [1, 2, 0]
    assert [p.source for p in traverse(root, planes, front_to_back=True)] == [0, 2, 1]


def test_bsp_traversal_from_the_other_side():
    # an eye beyond the farthest plane sees them in the reverse order (viewpoint B)
    pieces, planes = triangle_pieces(PARALLEL, *orthographic([[1.0] * 3, [3.0] * 3, [2.0] * 3]))
    root, _ = build(pieces, planes)
    behind = [1.0, 1.0, 10.0, 1.0]
    assert eye_in_front(root, planes, EYE) and not eye_in_front(root, planes, behind)
    assert [p.source for p in traverse(root, planes, eye=behind)] == [0, 2, 1]
    between = [1.0, 1.0, 1.5, 1.0]     # z_s = d - 1: between planes 0 (z_s 0) and 2 (z_s 1)
    assert [p.source for p in traverse(root, planes, eye=between)] == [0, 1, 2]


def test_bsp_partition_prefers_a_plane_cutting_nothing():
    # 0 leans from depth 1 to 3.5 and crosses 1's plane (depth 3); 2 (depth 4) is behind both:
    # the planes of 0 and 1 each cut one polygon, 2's cuts none and is chosen for the root
    screen = np.tile(np.array([[[0, 0], [6, 0], [0, 6]]], float), (3, 1, 1))
    pieces, planes = triangle_pieces(screen, *orthographic([[1.0, 3.5, 1.0], [3.0] * 3,
                                                            [4.0] * 3]))
    root, statistics = build(pieces, planes)
    assert root.plane == 2 and root.back is None
    assert statistics["splits"] == 1


# A set whose build never returned: triangle 4 has a corner at (0, 0) with z_s = 0, where
# every term of the side test is near 0, and a piece cut from it was off its own plane by
# -8.9e-16, beyond SIDE_TOLERANCE of that scale, so it never landed in its own node.
OFF_OWN_PLANE = np.array([[[10, 12], [1, 6], [1, 4]], [[7, 3], [9, 8], [1, 0]],
                          [[11, 2], [7, 4], [2, 4]], [[1, 5], [11, 0], [9, 10]],
                          [[3, 1], [10, 9], [0, 0]], [[0, 10], [11, 2], [12, 8]]], float)
OFF_OWN_PLANE_DEPTH = [[9, 6, 2], [8, 4, 1], [7, 7, 2], [1, 5, 7], [7, 8, 1], [8, 4, 2]]


@pytest.mark.timeout(60)     # (it returns in milliseconds; a regression would never return)
@pytest.mark.parametrize("function", [bsp, bsp_simple])
def test_bsp_piece_is_on_its_own_plane(function):
    case = (OFF_OWN_PLANE, *orthographic(OFF_OWN_PLANE_DEPTH), 13, 13)
    assert_like_zbuffer(function(*case), *case)


@settings(max_examples=examples(40), deadline=None)
@given(triangle_sets())
def test_bsp_like_zbuffer(case):
    back_to_front = bsp(*case)
    assert_like_zbuffer(back_to_front, *case)
    np.testing.assert_array_equal(bsp(*case, front_to_back=True).triangle, back_to_front.triangle)


@settings(max_examples=examples(25), deadline=None)
@given(triangle_sets(max_triangles=4, size=8))
def test_bsp_vectorised_equals_simple(case):
    for front_to_back in (False, True):
        a = bsp_simple(*case, front_to_back=front_to_back)
        b = bsp(*case, front_to_back=front_to_back)
        np.testing.assert_array_equal(a.triangle, b.triangle)
        np.testing.assert_array_equal(a.depth, b.depth)
