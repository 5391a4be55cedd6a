"""CLIP-01: point against a closed window."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.clip import outcode, point_in_window
from reference_impl.clip.point import as_window
from reference_impl.errors import InvalidInputError
from reference_impl.limits import MAX_CLIP_COORDINATE
from tests.properties import examples

WINDOW = (0, 0, 2, 2)


def test_point_in_window_literal():
    points = [[1, 1], [0, 0], [2, 2], [0, 1.5], [2.5, 1], [-0.1, 1], [1, 2.0001], [1, -3]]
    np.testing.assert_array_equal(point_in_window(points, WINDOW),
                                  [True, True, True, True, False, False, False, False])


def test_point_in_window_boundary_is_inside():
    edges = [[0, 0.7], [2, 0.7], [0.7, 0], [0.7, 2], [0, 0], [2, 0], [2, 2], [0, 2]]
    assert point_in_window(edges, WINDOW).all()


def test_point_in_window_one_ulp_outside():
    points = [[np.nextafter(0.0, -1), 1], [np.nextafter(2.0, 3), 1], [1, np.nextafter(0.0, -1)],
              [1, np.nextafter(2.0, 3)], [np.nextafter(0.0, 1), 1]]
    np.testing.assert_array_equal(point_in_window(points, WINDOW), [False] * 4 + [True])


def test_point_in_window_single_point():
    result = point_in_window((1, 1), WINDOW)
    assert result.shape == (1,) and result[0]


def test_point_in_window_empty():
    assert point_in_window(np.empty((0, 2)), WINDOW).shape == (0,)


def test_point_in_window_degenerate_window_is_a_segment():
    np.testing.assert_array_equal(point_in_window([[1, 0.5], [1.1, 0.5]], (1, 0, 1, 2)),
                                  [True, False])


def test_point_in_window_huge_coordinates():
    points = [[MAX_CLIP_COORDINATE, 0], [1, 1]]
    np.testing.assert_array_equal(point_in_window(points, (-1e300, -1, 1e300, 2)), [True, True])
    np.testing.assert_array_equal(point_in_window(points, WINDOW), [False, True])


@pytest.mark.parametrize("points", [[[np.nan, 1]], [[1, np.inf]], [[1, 2, 3]], [[[1, 2]]],
                                    [[1, 2], [3]], "ab", [[1e301, 0]]])
def test_point_in_window_bad_points(points):
    with pytest.raises(InvalidInputError, match="points"):
        point_in_window(points, WINDOW)


@pytest.mark.parametrize("window", [(2, 0, 0, 2), (0, 2, 2, 0), (0, 0, 2), (0, 0, np.nan, 2),
                                    (0, 0, np.inf, 2), (0, 0, 2, 2, 3), (0, -1e301, 2, 2)])
def test_point_in_window_bad_window(window):
    with pytest.raises(InvalidInputError, match="window"):
        point_in_window([[1, 1]], window)


def test_as_window_names_the_argument():
    with pytest.raises(InvalidInputError, match="box: expected .*xmin <= xmax"):
        as_window((3, 0, 1, 1), "box")


@settings(max_examples=examples(200), deadline=None)
@given(st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), min_size=1, max_size=20))
def test_point_in_window_is_outcode_zero(points):
    np.testing.assert_array_equal(point_in_window(points, WINDOW), outcode(points, WINDOW) == 0)
