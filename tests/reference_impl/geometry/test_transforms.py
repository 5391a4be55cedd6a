"""MATH-02..05: homogeneous 4x4 transforms, the course's rotation rule, composition order."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.geometry.transforms import (
    about_point,
    compose,
    identity,
    inverse,
    reflection,
    rotation,
    rotation_about_axis,
    scaling,
    shear_x,
    to_homogeneous,
    transform_normals,
    transform_points,
    transform_vectors,
    translation,
)
from tests.properties import examples

UNIT_SQUARE = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
entry = st.floats(-3, 3, allow_nan=False, allow_infinity=False)


@st.composite
def invertible_matrices(draw):
    """Well-conditioned 4x4 matrices, projective ones included (a free bottom row)."""
    matrix = np.array(draw(st.lists(entry, min_size=16, max_size=16))).reshape(4, 4)
    assume(abs(np.linalg.det(matrix)) > 0.1 and np.linalg.cond(matrix) < 1e4)
    return matrix


# -------------------------------------------------------------------------------- MATH-03
def test_identity_is_eye():
    np.testing.assert_array_equal(identity(), np.eye(4))


def test_translation_fills_the_translation_block():
    expected = [[1, 0, 0, 3], [0, 1, 0, 1], [0, 0, 1, -2], [0, 0, 0, 1]]
    np.testing.assert_array_equal(translation([3, 1, -2]), expected)


def test_transform_points_divides_by_w():
    # a non-zero perspective block (row 4 = (0, 0, 1, 0)) makes w = z
    matrix = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 0]], float)
    np.testing.assert_array_equal(transform_points(matrix, [[2, 4, 2], [3, 6, 3]]),
                                  [[1, 2, 1], [1, 2, 1]])


def test_transform_points_scale_block_divides():
    # the 1x1 block acts as a global inverse scale after the divide
    matrix = np.diag([1.0, 1.0, 1.0, 2.0])
    np.testing.assert_array_equal(transform_points(matrix, [[2, 4, 6]]), [[1, 2, 3]])


def test_transform_vectors_ignore_translation():
    matrix = compose(translation([5, 6, 7]), scaling(2))
    np.testing.assert_array_equal(transform_vectors(matrix, [[1, 0, 0]]), [[2, 0, 0]])


def test_transform_normals_use_inverse_transpose():
    # the plane x + y = 0 stretched by 2 along x becomes x/2 + y = 0, normal (1, 2, 0)
    matrix = scaling([2, 1, 1])
    normal = transform_normals(matrix, [[1, 1, 0]])
    np.testing.assert_allclose(normal, [[1, 2, 0]] / np.sqrt(5), rtol=0, atol=1e-15)
    tangent = transform_vectors(matrix, [[1, -1, 0]])
    assert abs(float(normal[0] @ tangent[0])) < 1e-15


def test_to_homogeneous_appends_w_one():
    np.testing.assert_array_equal(to_homogeneous([[1, 2, 3], [4, 5, 6]]),
                                  [[1, 2, 3, 1], [4, 5, 6, 1]])


# -------------------------------------------------------------------------------- MATH-04
@pytest.mark.parametrize("axis, expected", [
    # course, "Règles pour la construction de la matrice de rotation": row 1 x, row 2 y, row 3 z;
    # 1 for the axis and w; cos for the two others; the row following the axis's row has -sin
    ("x", [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]]),
    ("y", [[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]]),
    ("z", [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
])
def test_rotation_course_rule_at_90_degrees(axis, expected):
    np.testing.assert_allclose(rotation(axis, 90), expected, rtol=0, atol=1e-15)


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_rotation_minus_sign_on_the_row_after_the_axis(axis):
    k = "xyz".index(axis)
    matrix = rotation(axis, 30)
    following = (k + 1) % 3
    other = (k + 2) % 3
    assert matrix[k, k] == 1 and matrix[3, 3] == 1
    assert matrix[following, other] == pytest.approx(-0.5)
    assert matrix[other, following] == pytest.approx(0.5)
    assert matrix[following, following] == matrix[other, other] == pytest.approx(3 ** 0.5 / 2)


def test_rotation_accepts_upper_case_axis():
    np.testing.assert_array_equal(rotation("Z", 40), rotation("z", 40))


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_rotation_about_axis_matches_coordinate_rotation(axis):
    direction = np.eye(3)["xyz".index(axis)] * 3.0      # the axis length does not matter
    np.testing.assert_allclose(rotation_about_axis(direction, 37), rotation(axis, 37),
                               rtol=0, atol=1e-15)


def test_rotation_about_diagonal_cycles_the_axes():
    # 120 degrees about (1, 1, 1) sends x to y, y to z, z to x
    matrix = rotation_about_axis([1, 1, 1], 120)
    np.testing.assert_allclose(matrix[:3, :3], [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)


def test_scaling_isotropic_and_anisotropic():
    np.testing.assert_array_equal(scaling(2), np.diag([2, 2, 2, 1]))
    np.testing.assert_array_equal(scaling([2, 3, 0.5]), np.diag([2, 3, 0.5, 1]))


@pytest.mark.parametrize("axis, expected", [("x", [-1, 2, 3]), ("y", [1, -2, 3]),
                                            ("z", [1, 2, -3])])
def test_reflection_flips_one_coordinate(axis, expected):
    assert transform_points(reflection(axis), [[1, 2, 3]]).tolist() == [expected]


def test_shear_x_course_formula():
    # x' = x + k (y - y_ref): with k = 2 and y_ref = 1, (0, 3) -> (4, 3)
    assert (shear_x(2, y_ref=1) @ [0, 3, 0, 1]).tolist() == [4, 3, 0, 1]
    np.testing.assert_array_equal(shear_x(2, y_ref=1), [[1, 2, 0, -2], [0, 1, 0, 0],
                                                        [0, 0, 1, 0], [0, 0, 0, 1]])


def test_shear_x_keeps_the_base_line_and_area():
    square = transform_points(shear_x(0.5), UNIT_SQUARE)
    np.testing.assert_array_equal(square, [[0, 0, 0], [1, 0, 0], [1.5, 1, 0], [0.5, 1, 0]])
    base = transform_points(shear_x(3, y_ref=-2), [[7, -2, 1], [-4, -2, 0]])
    np.testing.assert_array_equal(base, [[7, -2, 1], [-4, -2, 0]])
    assert np.linalg.det(shear_x(3, y_ref=-2)) == 1.0


# -------------------------------------------------------------------------------- MATH-05
def test_compose_course_example_scale_then_translate():
    # course, "Composition de Transformations": Scale(2, 2) then Translate(3, 1), p' = T.S.p
    ts = compose(translation([3, 1, 0]), scaling([2, 2, 1]))
    np.testing.assert_array_equal(ts, [[2, 0, 0, 3], [0, 2, 0, 1], [0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_array_equal(transform_points(ts, UNIT_SQUARE)[:, :2],
                                  [[3, 1], [5, 1], [5, 3], [3, 3]])


def test_compose_course_example_translate_then_scale():
    # the other order, p' = S.T.p: (0,0) -> (3,1) -> (6,2) and (1,1) -> (4,2) -> (8,4)
    st_ = compose(scaling([2, 2, 1]), translation([3, 1, 0]))
    np.testing.assert_array_equal(st_, [[2, 0, 0, 6], [0, 2, 0, 2], [0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_array_equal(transform_points(st_, UNIT_SQUARE)[:, :2],
                                  [[6, 2], [8, 2], [8, 4], [6, 4]])
    np.testing.assert_array_equal(transform_points(translation([3, 1, 0]), [[1, 1, 0]]),
                                  [[4, 2, 0]])      # the course's intermediate point


def test_compose_is_not_commutative():
    s, t = scaling([2, 2, 1]), translation([3, 1, 0])
    assert not np.array_equal(compose(t, s), compose(s, t))


def test_compose_reads_right_to_left():
    # p'' = M' M p applies M first
    m, m2 = rotation("z", 90), translation([1, 0, 0])
    np.testing.assert_allclose(compose(m2, m) @ [1, 0, 0, 1], m2 @ (m @ [1, 0, 0, 1]))
    np.testing.assert_allclose(compose(m2, m) @ [1, 0, 0, 1], [1, 1, 0, 1], atol=1e-15)


def test_compose_empty_is_identity():
    np.testing.assert_array_equal(compose(), np.eye(4))


def test_about_point_course_rotation_about_p():
    # course, "Exemple 1": p' = T(x,y,z) . R(z) . T(-x,-y,-z) . p, here about P = (2, 3, 0)
    matrix = about_point([2, 3, 0], rotation("z", 90))
    np.testing.assert_allclose(matrix, [[0, -1, 0, 5], [1, 0, 0, 1], [0, 0, 1, 0],
                                        [0, 0, 0, 1]], rtol=0, atol=1e-15)
    np.testing.assert_allclose(compose(translation([2, 3, 0]), rotation("z", 90),
                                       translation([-2, -3, 0])), matrix, atol=1e-15)
    # P is fixed; (3, 3, 5), one unit to the right of P, goes one unit above it
    np.testing.assert_allclose(transform_points(matrix, [[2, 3, 0], [3, 3, 5]]),
                               [[2, 3, 0], [2, 4, 5]], rtol=0, atol=1e-15)


def test_about_point_scaling_keeps_the_point():
    matrix = about_point([1, 1, 1], scaling(3))
    np.testing.assert_allclose(transform_points(matrix, [[1, 1, 1], [2, 1, 1]]),
                               [[1, 1, 1], [4, 1, 1]])


# -------------------------------------------------------------------------------- MATH-02
def test_inverse_literals():
    np.testing.assert_allclose(inverse(translation([3, 1, -2])), translation([-3, -1, 2]))
    np.testing.assert_allclose(inverse(rotation("y", 33)), rotation("y", 33).T, atol=1e-15)
    np.testing.assert_allclose(inverse(scaling([2, 4, 0.5])), scaling([0.5, 0.25, 2]))


@settings(max_examples=examples(50), deadline=None)
@given(invertible_matrices())
def test_inverse_times_matrix_is_identity(matrix):
    np.testing.assert_allclose(inverse(matrix) @ matrix, np.eye(4), rtol=0, atol=1e-9)
    np.testing.assert_allclose(matrix @ inverse(matrix), np.eye(4), rtol=0, atol=1e-9)


@settings(max_examples=examples(50), deadline=None)
@given(st.sampled_from("xyz"), st.floats(-720, 720))
def test_rotation_is_orthonormal_with_det_one(axis, degrees):
    linear = rotation(axis, degrees)[:3, :3]
    np.testing.assert_allclose(linear.T @ linear, np.eye(3), atol=1e-12)
    assert np.linalg.det(linear) == pytest.approx(1.0)


@settings(max_examples=examples(50), deadline=None)
@given(st.lists(entry, min_size=3, max_size=3), st.floats(-360, 360),
       st.lists(entry, min_size=3, max_size=3))
def test_about_point_fixes_the_point(axis, degrees, point):
    assume(np.linalg.norm(axis) > 1e-3)
    matrix = about_point(point, rotation_about_axis(axis, degrees))
    np.testing.assert_allclose(transform_points(matrix, [point]), [point], atol=1e-12)


# -------------------------------------------------------------------------------- bad input
NAN_MATRIX = np.full((4, 4), np.nan)


@pytest.mark.parametrize("function, args, name", [
    (translation, ([np.nan, 0, 0],), "offset"),
    (translation, ([1, 2],), "offset"),
    (scaling, (np.inf,), "factors"),
    (scaling, ([1, np.nan, 1],), "factors"),
    (reflection, ("w",), "axis"),
    (rotation, ("q", 30), "axis"),
    (rotation, (None, 30), "axis"),
    (rotation, ("x", np.nan), "degrees"),
    (rotation, ("x", "ninety"), "degrees"),
    (rotation_about_axis, ([0, 0, 0], 30), "axis"),
    (rotation_about_axis, ([0, np.nan, 1], 30), "axis"),
    (rotation_about_axis, ([0, 1], 30), "axis"),
    (rotation_about_axis, ([0, 0, 1], np.inf), "degrees"),
    (shear_x, (np.nan,), "k"),
    (shear_x, (1, np.inf), "y_ref"),
    (compose, (np.eye(3),), r"matrices\[0\]"),
    (compose, (np.eye(4), NAN_MATRIX), r"matrices\[1\]"),
    (about_point, ([np.nan, 0, 0], np.eye(4)), "point"),
    (about_point, ([0, 0, 0], np.eye(3)), "matrix"),
    (inverse, (np.diag([1.0, 1.0, 0.0, 1.0]),), "matrix"),     # projection onto a plane
    (inverse, (np.zeros((4, 4)),), "matrix"),
    (inverse, (NAN_MATRIX,), "matrix"),
    (inverse, (np.eye(3),), "matrix"),
    (transform_points, (np.eye(4), [1, 2, 3]), "points"),
    (transform_points, (np.eye(4), [[1, np.nan, 3]]), "points"),
    (transform_points, (np.eye(3), [[1, 2, 3]]), "target_from_source"),
    (transform_points, (np.diag([1.0, 1, 1, 0]), [[1, 2, 3]]), "points"),   # w = 0
    (transform_vectors, (NAN_MATRIX, [[1, 0, 0]]), "target_from_source"),
    (transform_vectors, (np.eye(4), [[1, 0, np.inf]]), "vectors"),
    (transform_normals, (np.eye(4), [[np.nan, 0, 1]]), "normals"),
    (transform_normals, (np.eye(2), [[0, 0, 1]]), "target_from_source"),
])
def test_transforms_bad_input(function, args, name):
    with pytest.raises(InvalidInputError, match=rf"^{name}"):
        function(*args)


def test_scaling_two_factors():
    with pytest.raises(InvalidInputError, match="^factors"):
        scaling([1, 2])


def test_inverse_numerically_singular():
    rank_two = np.eye(4)
    rank_two[:3, :3] = [[0.1, 0.2, 0.3], [0.4, 0.5, 0.6], [0.7, 0.8, 0.9]]
    with pytest.raises(InvalidInputError, match="^matrix"):
        inverse(rank_two)


def test_transform_normals_singular():
    with pytest.raises(InvalidInputError, match="^target_from_source"):
        transform_normals(np.diag([1.0, 1.0, 0.0, 1.0]), [[0, 0, 1]])


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_transform_normals_zero_normal():
    with pytest.raises(InvalidInputError, match="^normals"):
        transform_normals(np.eye(4), [[0, 0, 0]])


@pytest.mark.parametrize("points", [[[np.nan, 0, 0]], [[1, 2]]])
def test_to_homogeneous_bad_input(points):
    with pytest.raises(InvalidInputError, match="^points"):
        to_homogeneous(points)
