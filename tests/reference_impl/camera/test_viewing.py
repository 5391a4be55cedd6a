"""VIEW-02: the viewing transform (look-at), world to eye with the camera looking along -Z."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.camera.viewing import look_at, world_from_camera
from reference_impl.errors import InvalidInputError
from reference_impl.geometry.classes import classify
from reference_impl.geometry.transforms import transform_points, transform_vectors
from tests.properties import examples

coordinate = st.floats(-50, 50, allow_nan=False, allow_infinity=False)
vector3 = st.lists(coordinate, min_size=3, max_size=3).map(np.array)


def test_look_at_literal_down_minus_z():
    # already the canonical camera, moved back to z = 5: only a translation
    np.testing.assert_allclose(look_at([0, 0, 5], [0, 0, 0]),
                               [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -5], [0, 0, 0, 1]],
                               atol=1e-15)


def test_look_at_literal_from_the_side():
    # at +x looking at the origin: world -x is the view direction, world -z is eye +x (right)
    camera_from_world = look_at([3, 0, 0], [0, 0, 0])
    np.testing.assert_allclose(camera_from_world,
                               [[0, 0, -1, 0], [0, 1, 0, 0], [1, 0, 0, -3], [0, 0, 0, 1]],
                               atol=1e-15)


def test_look_at_top_view_with_z_up_hint():
    # looking straight down needs an up hint not parallel to -y
    camera_from_world = look_at([0, 10, 0], [0, 0, 0], up=[0, 0, -1])
    np.testing.assert_allclose(transform_points(camera_from_world, [[0, 0, 0], [0, 0, -1]]),
                               [[0, 0, -10], [0, 1, -10]], atol=1e-15)


def test_world_from_camera_is_the_inverse():
    pose = world_from_camera([1, 2, 3], [4, -1, 0], up=[0, 0, 1])
    np.testing.assert_allclose(pose @ look_at([1, 2, 3], [4, -1, 0], up=[0, 0, 1]), np.eye(4),
                               atol=1e-12)
    np.testing.assert_array_equal(pose[:3, 3], [1, 2, 3])
    assert pose[3].tolist() == [0, 0, 0, 1]


@settings(max_examples=examples(60), deadline=None)
@given(vector3, vector3, vector3)
def test_look_at_maps_position_to_origin_and_target_onto_minus_z(position, target, up):
    forward = target - position
    assume(np.linalg.norm(forward) > 1e-2 and np.linalg.norm(up) > 1e-2)
    assume(np.linalg.norm(np.cross(forward, up)) > 1e-2 * np.linalg.norm(forward) *
           np.linalg.norm(up))
    camera_from_world = look_at(position, target, up)
    eye, aim = transform_points(camera_from_world, [position, target])
    np.testing.assert_allclose(eye, [0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(aim, [0, 0, -np.linalg.norm(forward)], atol=1e-9)
    # a rigid motion whose up hint lands in the upper half of the eye's y-z plane
    assert classify(camera_from_world, tolerance=1e-9) == "rigid"
    up_eye = transform_vectors(camera_from_world, [up])[0]
    assert abs(up_eye[0]) <= 1e-9 * np.linalg.norm(up) and up_eye[1] > 0


@pytest.mark.parametrize("args, name", [
    (([np.nan, 0, 0], [0, 0, 0]), "position"),
    (([0, 0, 5], [0, np.inf, 0]), "target"),
    (([0, 0, 5], [0, 0, 0], [0, np.nan, 0]), "up"),
    (([0, 0], [0, 0, 0]), "position"),
    (([0, 0, 5], [0, 0, 0, 1]), "target"),
    (([0, 0, 5], [0, 0, 0], "up"), "up"),
    (([1, 2, 3], [1, 2, 3]), "target"),                  # target == position
    (([0, 0, 5], [0, 0, 0], [0, 0, 1]), "up"),           # up parallel to the view
    (([0, 5, 0], [0, 0, 0], [0, 2, 0]), "up"),           # anti-parallel to it
])
@pytest.mark.parametrize("function", [look_at, world_from_camera])
def test_look_at_bad_input(function, args, name):
    with pytest.raises(InvalidInputError, match=f"^{name}"):
        function(*args)


@pytest.mark.parametrize("function", [look_at, world_from_camera])
@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_look_at_zero_up(function):
    with pytest.raises(InvalidInputError, match="^up"):
        function([0, 0, 5], [0, 0, 0], [0, 0, 0])
