"""VIEW-03..05: perspective, orthographic and oblique projection matrices, and the centre of
projection that backface culling uses."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.camera.projection import (
    centre_of_projection,
    oblique,
    orthographic,
    perspective,
)
from reference_impl.camera.viewing import look_at
from reference_impl.errors import InvalidInputError
from reference_impl.geometry.transforms import transform_points
from tests.properties import examples

CABINET_DEG = np.degrees(np.arctan(2.0))      # 63.43 degrees: 1 / tan = 1/2 exactly


def ndc(matrix, points):
    return transform_points(matrix, points)


# -------------------------------------------------------------------------------- perspective
def test_perspective_literal_matrix():
    # yfov 90: f = 1; near 1, far 3: A = (3 + 1) / (1 - 3) = -2, B = 2 * 3 * 1 / (1 - 3) = -3
    np.testing.assert_allclose(perspective(90, 2, 1, 3),
                               [[0.5, 0, 0, 0], [0, 1, 0, 0], [0, 0, -2, -3], [0, 0, -1, 0]],
                               atol=1e-15)


@pytest.mark.parametrize("near, far", [(0.1, 100), (1, 10), (2, 2.5)])
def test_perspective_near_and_far_planes(near, far):
    projection = perspective(60, 1.5, near, far)
    z_ndc = ndc(projection, [[0.3, -0.2, -near], [5, 4, -far]])[:, 2]
    np.testing.assert_allclose(z_ndc, [-1, 1], atol=1e-12)


def test_perspective_top_of_near_plane_is_ndc_top():
    # the frustum's edge: y = near tan(yfov / 2) gives y_ndc = 1, x = aspect times that x_ndc = 1
    near = 0.5
    top = near * np.tan(np.radians(30))
    np.testing.assert_allclose(ndc(perspective(60, 2, near, 10), [[2 * top, top, -near]]),
                               [[1, 1, -1]], atol=1e-12)


def test_perspective_size_inversely_proportional_to_depth():
    # the course: a segment twice as far looks half as long
    projection = perspective(50, 1, 0.1, 100)
    near_pair = ndc(projection, [[0, 0, -2], [1, 0, -2]])
    far_pair = ndc(projection, [[0, 0, -4], [1, 0, -4]])
    assert (far_pair[1, 0] - far_pair[0, 0]) == pytest.approx((near_pair[1, 0] -
                                                               near_pair[0, 0]) / 2)


def test_perspective_vanishing_point_of_parallel_lines():
    # parallel lines of direction D meet at the image of the point at infinity (D, 0)
    projection = perspective(70, 1.3, 0.1, 1e6)
    direction = np.array([1.0, 0.5, -2.0])
    vanishing = projection @ np.append(direction, 0)
    vanishing = vanishing[:2] / vanishing[3]
    for start in ([0, 0, -1], [3, -2, -1], [-5, 1, -3]):
        far_away = ndc(projection, [np.asarray(start) + 1e5 * direction])[0, :2]
        np.testing.assert_allclose(far_away, vanishing, atol=1e-4)
    # lines parallel to the projection plane have no vanishing point (w = 0 stays 0)
    assert (projection @ [1.0, 2.0, 0.0, 0.0])[3] == 0


def test_perspective_one_point_vanishing_at_the_centre():
    # lines along the view axis vanish at the centre of the image (one-point perspective)
    vanishing = perspective(45, 1, 0.1, 10) @ [0.0, 0.0, -1.0, 0.0]
    np.testing.assert_allclose(vanishing[:2] / vanishing[3], [0, 0], atol=1e-15)


def test_perspective_focal_length_zooms():
    # a narrower field of view (longer focal length) magnifies by tan ratio
    wide = ndc(perspective(90, 1, 0.1, 10), [[1, 0, -3]])[0, 0]
    narrow = ndc(perspective(60, 1, 0.1, 10), [[1, 0, -3]])[0, 0]
    assert narrow / wide == pytest.approx(np.tan(np.radians(45)) / np.tan(np.radians(30)))


@settings(max_examples=examples(50), deadline=None)
@given(st.floats(1, 170), st.floats(0.2, 5), st.floats(0.01, 10), st.floats(1.01, 1000),
       st.floats(0, 1))
def test_perspective_depth_is_monotonic_in_range(yfov, aspect, near, ratio, s):
    far = near * ratio
    depth = near + s * (far - near)
    z_ndc = ndc(perspective(yfov, aspect, near, far), [[0, 0, -depth]])[0, 2]
    assert -1 - 1e-9 <= z_ndc <= 1 + 1e-9
    closer = ndc(perspective(yfov, aspect, near, far), [[0, 0, -(near + s * 0.5 * (far - near))]])
    assert closer[0, 2] <= z_ndc + 1e-12


# -------------------------------------------------------------------------------- orthographic
def test_orthographic_literal_matrix():
    np.testing.assert_allclose(orthographic(2, 1.5, 1, 5),
                               [[1 / 3, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, -0.5, -1.5],
                                [0, 0, 0, 1]], atol=1e-15)


def test_orthographic_near_far_and_sizes_kept():
    projection = orthographic(2, 1, 1, 5)
    np.testing.assert_allclose(ndc(projection, [[0, 0, -1], [0, 0, -5]])[:, 2], [-1, 1])
    near_pair = ndc(projection, [[0, 0, -1.5], [1, 0, -1.5]])
    far_pair = ndc(projection, [[0, 0, -4.5], [1, 0, -4.5]])
    np.testing.assert_allclose(far_pair[:, :2], near_pair[:, :2], atol=1e-15)
    assert near_pair[1, 0] - near_pair[0, 0] == pytest.approx(0.5)      # 1 / ymag


def test_orthographic_front_view_drops_depth():
    # the front view: x and y kept (scaled), z only goes to the depth buffer
    xy = ndc(orthographic(1, 1, 0.1, 10), [[0.25, -0.5, -2], [0.25, -0.5, -7]])[:, :2]
    np.testing.assert_allclose(xy, [[0.25, -0.5], [0.25, -0.5]])


# -------------------------------------------------------------------------------- oblique
@pytest.mark.parametrize("angle, receding", [(45, 1.0), (CABINET_DEG, 0.5), (63.4, 0.5),
                                             (90, 0.0)])
def test_oblique_receding_length(angle, receding):
    # cavalier keeps receding lengths (1), cabinet halves them; 90 degrees is orthographic
    ymag, focus = 2.0, 3.0
    projection = oblique(ymag, 1, 0.1, 10, angle_deg=angle, direction_deg=30, focus_depth=focus)
    on_plane, behind = ndc(projection, [[0, 0, -focus], [0, 0, -focus - 1]])
    shift = (behind[:2] - on_plane[:2]) * ymag         # back to eye units
    assert np.hypot(*shift) == pytest.approx(receding, abs=1e-3 if angle == 63.4 else 1e-12)
    assert np.hypot(*shift) == pytest.approx(1 / np.tan(np.radians(angle)), abs=1e-12)
    if receding:
        np.testing.assert_allclose(shift / np.hypot(*shift),
                                   [np.cos(np.radians(30)), np.sin(np.radians(30))], atol=1e-12)


def test_oblique_cavalier_literal_shift():
    # one unit behind the plane z = 0, at 45 degrees on screen: shift (cos 45, sin 45)
    projection = oblique(1, 1, 0.1, 10, angle_deg=45, direction_deg=45)
    np.testing.assert_allclose(ndc(projection, [[0, 0, -1]])[0, :2], [0.5 ** 0.5, 0.5 ** 0.5],
                               atol=1e-15)


def test_oblique_keeps_the_focus_plane_and_depth():
    ortho = orthographic(1.5, 1.2, 0.5, 8)
    projection = oblique(1.5, 1.2, 0.5, 8, angle_deg=CABINET_DEG, direction_deg=-20,
                         focus_depth=2)
    on_plane = [[0.3, -0.4, -2], [1, 1, -2]]
    np.testing.assert_allclose(ndc(projection, on_plane), ndc(ortho, on_plane), atol=1e-15)
    anywhere = [[0.3, -0.4, -6], [1, 1, -0.7]]
    np.testing.assert_allclose(ndc(projection, anywhere)[:, 2], ndc(ortho, anywhere)[:, 2])


def test_oblique_parallel_lines_stay_parallel():
    projection = oblique(1, 1, 0.1, 10, angle_deg=CABINET_DEG)
    a = ndc(projection, [[0, 0, -1], [0, 0, -3]])
    b = ndc(projection, [[1, 0.5, -1], [1, 0.5, -3]])
    np.testing.assert_allclose(a[1] - a[0], b[1] - b[0], atol=1e-15)


# -------------------------------------------------------------------------------- centre
def test_centre_of_projection_perspective_is_the_eye():
    eye = np.array([1.0, 2.0, 3.0])
    ndc_from_world = perspective(60, 1.2, 0.1, 50) @ look_at(eye, [0, 0, 0])
    centre = centre_of_projection(ndc_from_world)
    assert centre[3] == 1.0
    np.testing.assert_allclose(centre[:3], eye, atol=1e-9)


def test_centre_of_projection_orthographic_is_towards_the_viewer():
    eye, target = np.array([4.0, 0.0, 3.0]), np.array([0.0, 0.0, 0.0])
    centre = centre_of_projection(orthographic(2, 1, 0.1, 50) @ look_at(eye, target))
    assert centre[3] == 0.0
    towards_viewer = (eye - target) / np.linalg.norm(eye - target)
    np.testing.assert_allclose(centre[:3] / np.linalg.norm(centre[:3]), towards_viewer,
                               atol=1e-12)


def test_centre_of_projection_canonical_orthographic_literal():
    np.testing.assert_allclose(centre_of_projection(orthographic(1, 1, 1, 3)), [0, 0, 1, 0],
                               atol=1e-15)


def test_centre_of_projection_oblique_is_the_projector_direction():
    projection = oblique(1, 1, 0.1, 10, angle_deg=45, direction_deg=45)
    centre = centre_of_projection(projection)
    assert centre[3] == 0.0
    # moving along a projector does not change the image; it goes towards the viewer (+z)
    assert centre[2] > 0
    image = ndc(projection, [[0.2, 0.1, -2], [0.2, 0.1, -2] + 0.7 * centre[:3]])
    np.testing.assert_allclose(image[0, :2], image[1, :2], atol=1e-12)


@settings(max_examples=examples(40), deadline=None)
@given(st.lists(st.floats(-20, 20), min_size=3, max_size=3), st.floats(10, 120),
       st.floats(-3, 3))
def test_centre_of_projection_points_on_a_ray_share_an_image(eye, yfov, s):
    eye = np.array(eye)
    assume(np.linalg.norm(eye[[0, 2]]) > 1)
    ndc_from_world = perspective(yfov, 1, 0.1, 1000) @ look_at(eye, [0, 0, 0])
    centre = centre_of_projection(ndc_from_world)
    np.testing.assert_allclose(centre, np.append(eye, 1), atol=1e-8)
    # points on a line through the eye project to one point
    point = np.array([0.5, -0.25, 0.3])
    farther = eye + (2 + abs(s)) * (point - eye)
    images = ndc(ndc_from_world, [point, farther])
    np.testing.assert_allclose(images[0, :2], images[1, :2], atol=1e-8)


# -------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("function, args", [
    (perspective, (0, 1, 1, 10)), (perspective, (180, 1, 1, 10)), (perspective, (-5, 1, 1, 10)),
    (perspective, (np.nan, 1, 1, 10)), (perspective, (60, 0, 1, 10)),
    (perspective, (60, -1, 1, 10)), (perspective, (60, 1, 0, 10)), (perspective, (60, 1, -1, 10)),
    (perspective, (60, 1, 10, 10)), (perspective, (60, 1, 10, 1)),
    (perspective, (60, 1, 1, np.inf)), (perspective, (60, np.nan, 1, 10)),
    (orthographic, (0, 1, 1, 10)), (orthographic, (np.inf, 1, 1, 10)),
    (orthographic, (1, 1, 5, 5)), (orthographic, (1, 1, np.nan, 5)),
    (oblique, (1, 1, 1, 10, 0)), (oblique, (1, 1, 1, 10, 91)), (oblique, (1, 1, 1, 10, np.nan)),
    (oblique, (1, 1, 1, 10, 45, np.inf)), (oblique, (1, 1, 1, 10, 45, 45, np.nan)),
    (oblique, (-1, 1, 1, 10)), (oblique, (1, 1, 3, 2)),
])
def test_projection_bad_input(function, args):
    with pytest.raises(InvalidInputError):
        function(*args)


@pytest.mark.parametrize("function, args, name", [
    (perspective, (200, 1, 1, 10), "yfov_deg"),
    (perspective, (60, 1, 0, 10), "near"),
    (perspective, (60, 1, 10, 1), "near, far"),
    (perspective, (60, 1, np.nan, 10), "near"),
    (perspective, (60, 1, 1, np.inf), "far"),
    (perspective, (60, np.nan, 1, 10), "aspect"),
    (perspective, (60, -1, 1, 10), "aspect"),
    (oblique, (1, 1, 1, 10, 0), "angle_deg"),
    (oblique, (1, 1, 1, 10, 45, np.inf), "direction_deg"),
    (oblique, (1, 1, 1, 10, 45, 45, np.nan), "focus_depth"),
])
def test_projection_bad_input_names_the_argument(function, args, name):
    with pytest.raises(InvalidInputError, match=f"^{name}"):
        function(*args)


@pytest.mark.parametrize("function, args, name", [
    (perspective, (np.nan, 1, 1, 10), "yfov_deg"),
    (perspective, (-5, 1, 1, 10), "yfov_deg"),
    (orthographic, (0, 1, 1, 10), "ymag"),
    (oblique, (np.inf, 1, 1, 10), "ymag"),
])
def test_projection_size_error_names_the_argument(function, args, name):
    with pytest.raises(InvalidInputError, match=f"^{name}"):
        function(*args)


@pytest.mark.parametrize("matrix", [np.full((4, 4), np.nan), np.zeros((4, 4)), np.eye(3)])
def test_centre_of_projection_bad_input(matrix):
    with pytest.raises(InvalidInputError, match="^ndc_from_world"):
        centre_of_projection(matrix)
