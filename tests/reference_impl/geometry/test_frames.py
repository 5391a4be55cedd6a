"""MATH-06: change of frame, p1 = M p2 with M = r1_from_r2, and back with its inverse."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.geometry.frames import change_of_frame, frame_matrix
from reference_impl.geometry.transforms import rotation_about_axis, transform_points
from tests.properties import examples

coordinate = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vector3 = st.lists(coordinate, min_size=3, max_size=3).map(np.array)


def test_frame_matrix_columns_are_axes_and_origin():
    matrix = frame_matrix([1, 2, 3], [0, 1, 0], [-1, 0, 0], [0, 0, 1])
    np.testing.assert_array_equal(matrix, [[0, -1, 0, 1], [1, 0, 0, 2], [0, 0, 1, 3],
                                           [0, 0, 0, 1]])


def test_frame_matrix_maps_frame_coordinates_to_parent():
    # R2 is R1 turned 90 degrees about z and moved to (1, 2, 3): x2 = (1, 0, 0) is at (1, 3, 3)
    matrix = frame_matrix([1, 2, 3], [0, 1, 0], [-1, 0, 0], [0, 0, 1])
    np.testing.assert_array_equal(matrix @ [1, 0, 0, 1], [1, 3, 3, 1])
    np.testing.assert_array_equal(matrix @ [0, 0, 0, 1], [1, 2, 3, 1])   # its origin
    np.testing.assert_array_equal(matrix @ [0, 1, 0, 0], [-1, 0, 0, 0])  # a direction: no shift


def test_change_of_frame_goes_back():
    matrix = frame_matrix([1, 2, 3], [0, 1, 0], [-1, 0, 0], [0, 0, 1])
    np.testing.assert_allclose(change_of_frame(matrix) @ [1, 3, 3, 1], [1, 0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(change_of_frame(matrix) @ matrix, np.eye(4), atol=1e-15)


def test_frame_matrix_non_orthonormal_axes():
    # a frame need not be orthonormal: stretched axes give an affine change of frame
    matrix = frame_matrix([0, 0, 0], [2, 0, 0], [1, 1, 0], [0, 0, 3])
    np.testing.assert_array_equal(matrix @ [1, 1, 1, 1], [3, 1, 3, 1])


@settings(max_examples=examples(50), deadline=None)
@given(vector3, st.floats(-360, 360), vector3, st.lists(vector3, min_size=1, max_size=5))
def test_change_of_frame_round_trip_orthonormal(axis, degrees, origin, points):
    assume(np.linalg.norm(axis) > 1e-2)
    x, y, z = rotation_about_axis(axis, degrees)[:3, :3].T
    parent_from_frame = frame_matrix(origin, x, y, z)
    in_parent = transform_points(parent_from_frame, points)
    back = transform_points(change_of_frame(parent_from_frame), in_parent)
    np.testing.assert_allclose(back, points, rtol=0, atol=1e-9)
    # an orthonormal change of frame keeps distances
    np.testing.assert_allclose(np.linalg.norm(in_parent - origin, axis=1),
                               np.linalg.norm(np.asarray(points), axis=1), atol=1e-9)


@settings(max_examples=examples(50), deadline=None)
@given(vector3, vector3, vector3, vector3, st.lists(vector3, min_size=1, max_size=5))
def test_change_of_frame_round_trip_affine(origin, x, y, z, points):
    axes = np.stack([x, y, z], axis=1)
    assume(abs(np.linalg.det(axes)) > 0.1 and np.linalg.cond(axes) < 1e3)
    parent_from_frame = frame_matrix(origin, x, y, z)
    back = transform_points(change_of_frame(parent_from_frame),
                            transform_points(parent_from_frame, points))
    np.testing.assert_allclose(back, points, rtol=0, atol=1e-8)


@pytest.mark.parametrize("args, name", [
    (([np.nan, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]), "origin"),
    (([0, 0, 0], [1, 0], [0, 1, 0], [0, 0, 1]), "x_axis"),
    (([0, 0, 0], [1, 0, 0], [0, np.inf, 0], [0, 0, 1]), "y_axis"),
    (([0, 0, 0], [1, 0, 0], [0, 1, 0], "z"), "z_axis"),
    (([0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 0, 1]), "x_axis, y_axis, z_axis"),
    (([0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0]), "x_axis, y_axis, z_axis"),
    (([0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]), "x_axis, y_axis, z_axis"),   # coplanar
])
def test_frame_matrix_bad_input(args, name):
    with pytest.raises(InvalidInputError, match=f"^{name}"):
        frame_matrix(*args)


@pytest.mark.parametrize("matrix", [np.zeros((4, 4)), np.full((4, 4), np.nan), np.eye(3)])
def test_change_of_frame_bad_input(matrix):
    with pytest.raises(InvalidInputError):
        change_of_frame(matrix)


def test_change_of_frame_bad_input_names_the_argument():
    with pytest.raises(InvalidInputError, match="^parent_from_frame"):
        change_of_frame(np.zeros((4, 4)))
