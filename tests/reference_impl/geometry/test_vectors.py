"""MATH-01: dot and cross products, norm, normalisation, angle, projection, plane normal."""
import numpy as np
import pytest
from hypothesis import given, settings

from reference_impl.errors import InvalidInputError
from reference_impl.geometry.vectors import (
    angle_between,
    cross,
    dot,
    norm,
    normalize,
    plane_normal,
    project_onto,
)
from tests.properties import examples
from tests.reference_impl.geometry.strategies import vectors3

vector3 = vectors3(100)


# -------------------------------------------------------------------------------- literals
def test_dot_literal():
    assert dot([1, 2, 3], [4, 5, 6]) == 32.0


def test_dot_sign_tells_the_side():
    # the sign test of the course: positive in front of the direction, zero at right angles
    assert dot([1, 0, 0], [2, 1, 0]) > 0
    assert dot([1, 0, 0], [0, 3, 0]) == 0
    assert dot([1, 0, 0], [-2, 1, 0]) < 0


def test_dot_batched_over_leading_axes():
    u = np.array([[1, 0, 0], [0, 2, 0]])
    np.testing.assert_array_equal(dot(u, [3, 4, 5]), [3, 8])


def test_cross_right_hand_rule():
    assert cross([1, 0, 0], [0, 1, 0]).tolist() == [0, 0, 1]
    assert cross([0, 1, 0], [0, 0, 1]).tolist() == [1, 0, 0]
    assert cross([0, 0, 1], [1, 0, 0]).tolist() == [0, 1, 0]
    assert cross([0, 1, 0], [1, 0, 0]).tolist() == [0, 0, -1]      # anticommutative


def test_cross_norm_is_parallelogram_area():
    assert norm(cross([2, 0, 0], [1, 3, 0])) == 6.0


def test_norm_literal():
    assert norm([3, 4, 0]) == 5.0
    assert norm([0, 0, 0]) == 0.0


def test_normalize_literal():
    np.testing.assert_allclose(normalize([3, 0, 4]), [0.6, 0, 0.8], rtol=0, atol=1e-15)


def test_normalize_batched():
    np.testing.assert_allclose(normalize([[0, 0, 2], [0, -5, 0]]), [[0, 0, 1], [0, -1, 0]])


@pytest.mark.parametrize("u, v, degrees", [([1, 0, 0], [1, 1, 0], 45), ([1, 0, 0], [0, 0, 7], 90),
                                           ([1, 0, 0], [-3, 0, 0], 180),
                                           ([1, 0, 0], [1, 3 ** 0.5, 0], 60),
                                           ([2, 2, 2], [1, 1, 1], 0)])
def test_angle_between_literal(u, v, degrees):
    assert np.degrees(angle_between(u, v)) == pytest.approx(degrees, abs=1e-6)


def test_project_onto_literal():
    np.testing.assert_allclose(project_onto([2, 3, 4], [0, 2, 0]), [0, 3, 0])
    np.testing.assert_allclose(project_onto([1, 1, 0], [1, 1, 1]), [2 / 3, 2 / 3, 2 / 3])


def test_plane_normal_orientation():
    # counter-clockwise seen from +z: normal +z; the other winding gives -z
    assert plane_normal([0, 0, 0], [1, 0, 0], [0, 1, 0]).tolist() == [0, 0, 1]
    assert plane_normal([0, 0, 0], [0, 1, 0], [1, 0, 0]).tolist() == [0, 0, -1]
    np.testing.assert_allclose(plane_normal([1, 0, 0], [0, 1, 0], [0, 0, 1]),
                               np.ones(3) / 3 ** 0.5)


# -------------------------------------------------------------------------------- properties
@settings(max_examples=examples(60), deadline=None)
@given(vector3, vector3)
def test_dot_is_norms_times_cosine(u, v):
    if norm(u) < 1e-3 or norm(v) < 1e-3:
        return
    expected = norm(u) * norm(v) * np.cos(angle_between(u, v))
    assert dot(u, v) == pytest.approx(expected, abs=1e-9 * norm(u) * norm(v))


@settings(max_examples=examples(60), deadline=None)
@given(vector3, vector3)
def test_cross_is_orthogonal_to_both(u, v):
    w = cross(u, v)
    scale = max(1.0, norm(u) * norm(v))
    assert abs(dot(w, u)) <= 1e-9 * scale * max(1.0, norm(u))
    assert abs(dot(w, v)) <= 1e-9 * scale * max(1.0, norm(v))


@settings(max_examples=examples(60), deadline=None)
@given(vector3)
def test_normalize_has_unit_length(u):
    if norm(u) < 1e-6:
        return
    assert norm(normalize(u)) == pytest.approx(1.0, abs=1e-12)


@settings(max_examples=examples(60), deadline=None)
@given(vector3, vector3)
def test_project_onto_leaves_an_orthogonal_residual(u, axis):
    if norm(axis) < 1e-3:
        return
    residual = u - project_onto(u, axis)
    assert abs(dot(residual, axis)) <= 1e-9 * max(1.0, norm(u)) * norm(axis)


# -------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("function, args, name", [
    (dot, ([np.nan, 0, 0], [1, 0, 0]), "u"),
    (dot, ([1, 0, 0], [0, np.inf, 0]), "v"),
    (cross, ([1, 0, 0], [0, -np.inf, 0]), "v"),
    (cross, ([np.nan, 0, 0], [1, 0, 0]), "u"),
    (norm, ([np.nan, 0, 0],), "u"),
    (normalize, ([0, np.inf, 0],), "u"),
    (normalize, ([0, 0, 0],), "u"),
    (normalize, ([[1, 0, 0], [0, 0, 0]],), "u"),
    (angle_between, ([0, 0, 0], [1, 0, 0]), "u"),
    (project_onto, ([1, 2, 3], [0, 0, 0]), "axis"),
    (project_onto, ([1, 2, 3], [0, np.nan, 0]), "axis"),
    (project_onto, ([np.nan, 2, 3], [0, 1, 0]), "u"),
    (plane_normal, ([0, 0, 0], [1, 0, 0], [0, np.nan, 0]), "c"),
    (plane_normal, ([np.inf, 0, 0], [1, 0, 0], [0, 1, 0]), "a"),
    (dot, ("abc", [1, 0, 0]), "u"),
])
def test_vectors_bad_input(function, args, name):
    with pytest.raises(InvalidInputError, match=rf"^{name}\b"):
        function(*args)


def test_plane_normal_collinear_refused():
    with pytest.raises(InvalidInputError):
        plane_normal([0, 0, 0], [1, 0, 0], [2, 0, 0])


@pytest.mark.parametrize("function, args", [
    (dot, ([1, 2], [1, 2, 3])),
    (cross, ([1, 2, 3, 4], [1, 2, 3, 4])),
    (cross, ([1, 2], [3, 4])),
])
@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_vectors_wrong_shape(function, args):
    with pytest.raises(InvalidInputError, match=r"^(u|v)\b"):
        function(*args)


@pytest.mark.parametrize("v", [[np.nan, 0, 0], [0, 0, 0]])
def test_angle_between_bad_v_names_v(v):
    with pytest.raises(InvalidInputError, match=r"^v\b"):
        angle_between([1, 0, 0], v)


def test_plane_normal_collinear_names_the_corners():
    with pytest.raises(InvalidInputError, match=r"^a, b, c"):
        plane_normal([0, 0, 0], [1, 0, 0], [2, 0, 0])
