"""Plane polygon geometry shared by the reference and the harness: areas and distances."""
from __future__ import annotations

import numpy as np
import pytest

from reference_impl.errors import InvalidInputError
from reference_impl.geometry.polygon import (
    distance_to_boundary,
    distance_to_segments,
    polygon_area_simple,
)

SQUARE = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])


def test_distance_to_segments_literal():
    starts = np.array([[0.0, 0.0], [0.0, 1.0]])
    ends = np.array([[4.0, 0.0], [0.0, 3.0]])
    points = np.array([[2.0, 1.0], [5.0, 0.0], [-1.0, 2.0], [0.0, 0.0]])
    np.testing.assert_allclose(distance_to_segments(points, starts, ends), [1, 1, 1, 0])


def test_distance_to_segments_no_segment_is_infinitely_far():
    assert np.isinf(distance_to_segments([[0.0, 0.0], [1.0, 2.0]], np.zeros((0, 2)),
                                         np.zeros((0, 2)))).all()


def test_distance_to_segments_point_segment():
    np.testing.assert_allclose(distance_to_segments([[3, 4]], [(0, 0)], [(0, 0)]), [5])


def test_distance_to_segments_clamped_to_the_ends():
    # beyond either end the nearest point is that end, not the line's foot
    np.testing.assert_allclose(distance_to_segments([[1, 1], [3, 0], [-1, 0], [0.5, 0]],
                                                    [(0, 0)], [(2, 0)]), [1, 1, 1, 0])


def test_distance_to_segments_3d():
    np.testing.assert_allclose(distance_to_segments([[0, 0, 2], [0, 3, -4]], [(0, 0, 0)],
                                                    [(1, 0, 0)]), [2, 5])


def test_distance_to_segments_chunk_does_not_change_the_result():
    rng = np.random.default_rng(0)
    points, starts, ends = (rng.normal(size=shape) for shape in ((50, 2), (7, 2), (7, 2)))
    np.testing.assert_array_equal(distance_to_segments(points, starts, ends, chunk=3),
                                  distance_to_segments(points, starts, ends))


def test_distance_to_segments_bad_input():
    with pytest.raises(InvalidInputError, match="ends"):
        distance_to_segments([[0, 0]], [(0, 0)], [(0, 0, 1)])
    with pytest.raises(InvalidInputError, match="points"):
        distance_to_segments([[np.nan, 0]], [(0, 0)], [(1, 0)])


def test_distance_to_boundary_literal():
    np.testing.assert_allclose(distance_to_boundary([[2, 2], [2, -1], [5, 5], [0, 0]], SQUARE),
                               [2, 1, np.sqrt(2), 0])


def test_distance_to_boundary_empty_polygon():
    assert np.isinf(distance_to_boundary([[1.0, 1.0]], np.zeros((0, 2)))).all()


def test_polygon_area_literal():
    assert polygon_area_simple(SQUARE) == 16.0
    assert polygon_area_simple(SQUARE[::-1]) == 16.0                  # either orientation
    assert polygon_area_simple(SQUARE[:2]) == 0.0


def test_polygon_area_far_from_the_origin_keeps_its_digits():
    # about the mean vertex: a unit triangle 1e8 away keeps its area exactly
    assert polygon_area_simple(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]) + 1e8) == 0.5


def test_polygon_area_bridge_edges_add_nothing():
    # two 1 x 1 squares joined by a zero-area bridge along y = 0
    joined = [(0, 0), (1, 0), (1, 1), (0, 1), (0, 0), (3, 0), (3, 1), (2, 1), (2, 0)]
    assert polygon_area_simple(joined) == 2.0
