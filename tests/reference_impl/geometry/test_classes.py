"""MATH-07: the classes of transforms and the invariants of each (properties over generated
transforms of each class), classify() and the cross-ratio."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.camera.projection import perspective
from reference_impl.errors import InvalidInputError
from reference_impl.geometry.classes import DEGREES_OF_FREEDOM, classify, cross_ratio
from reference_impl.geometry.transforms import (
    compose,
    reflection,
    rotation,
    rotation_about_axis,
    scaling,
    shear_x,
    transform_points,
    translation,
)
from tests.properties import examples
from tests.reference_impl.geometry.strategies import vectors3

vector3 = vectors3(10)
points = st.lists(vector3, min_size=4, max_size=4).map(np.array)
# Similarity scales stay clear of 1 so that they are not (numerically) rigid.
scale_factor = st.one_of(st.floats(0.2, 0.8), st.floats(1.25, 5))


@st.composite
def rotations(draw):
    axis = draw(vector3)
    if np.linalg.norm(axis) < 1e-2:        # constructive, not assume(): keeps filtering low
        axis = np.array([0.0, 0.0, 1.0])
    return rotation_about_axis(axis, draw(st.floats(-360, 360)))


@st.composite
def rigid(draw):
    return compose(translation(draw(vector3)), draw(rotations()))


@st.composite
def similarity(draw):
    flip = draw(st.booleans())      # a reflection keeps angles but is not a proper motion
    return compose(draw(rigid()), scaling(draw(scale_factor)),
                   reflection("y") if flip else np.eye(4))


@st.composite
def affine(draw):
    """R1 diag(s) R2 plus a translation, singular values unequal (ratio >= 1.2): clearly not a
    similarity, and well-conditioned."""
    singular_values = [draw(st.floats(0.3, 1.0)), draw(st.floats(1.2, 3.0)),
                       draw(st.floats(0.3, 3.0))]
    flip = reflection("x") if draw(st.booleans()) else np.eye(4)
    matrix = compose(translation(draw(vector3)), draw(rotations()), scaling(singular_values),
                     flip, draw(rotations()))
    return matrix


@st.composite
def projective(draw):
    matrix = draw(affine())
    matrix[3, :3] = draw(st.lists(st.floats(-0.3, 0.3), min_size=3, max_size=3))
    assume(np.abs(matrix[3, :3]).max() > 0.05 and abs(np.linalg.det(matrix)) > 1e-2)
    return matrix


def homogeneous_w(matrix, p):
    return (np.c_[p, np.ones(len(p))] @ matrix.T)[:, 3]


def distances(p):
    return np.linalg.norm(p[:, None] - p[None], axis=-1)[np.triu_indices(len(p), 1)]


def angles(p):
    """The three angles of triangle p[0], p[1], p[2] (radians)."""
    result = []
    for i in range(3):
        u, v = p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]
        result.append(np.arccos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v), -1, 1)))
    return np.array(result)


def non_degenerate_triangle(p):
    return np.linalg.norm(np.cross(p[1] - p[0], p[2] - p[0])) > 1.0


# -------------------------------------------------------------------------------- literals
def test_degrees_of_freedom():
    assert DEGREES_OF_FREEDOM == {"rigid": 6, "similarity": 7, "affine": 12, "projective": 15}


@pytest.mark.parametrize("matrix, expected", [
    (np.eye(4), "rigid"),
    (compose(translation([1, 2, 3]), rotation("x", 30), rotation("z", -70)), "rigid"),
    (np.diag([2.0, 2, 2, 2]), "rigid"),          # a homogeneous multiple of the identity
    (scaling(2), "similarity"),
    (compose(translation([1, 0, 0]), scaling(0.5), rotation("y", 10)), "similarity"),
    (reflection("x"), "similarity"),             # proper motions only are rigid
    (scaling([1, 2, 3]), "affine"),
    (shear_x(0.5, 2), "affine"),
    (perspective(60, 1.5, 0.1, 10), "projective"),
    (np.diag([1.0, 1, 1, -1]), "similarity"),    # w = -1: the point reflection x -> -x
])
def test_classify_literals(matrix, expected):
    assert classify(matrix) == expected


@pytest.mark.parametrize("matrix, expected", [(scaling(1 + 1e-6), "similarity"),
                                              (scaling([1, 1 + 1e-6, 1]), "affine")])
def test_classify_respects_the_tolerance(matrix, expected):
    assert classify(matrix) == expected


def test_cross_ratio_literal():
    # A, B, C, D at 0, 1, 2, 3: (AC / BC) / (AD / BD) = (2 / 1) / (3 / 2) = 4 / 3
    assert cross_ratio([0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]) == pytest.approx(4 / 3)
    # along any line, in any units
    direction = np.array([1.0, 2.0, -2.0])
    on_line = [np.array([5.0, 1, 1]) + t * direction for t in (0, 1, 2, 3)]
    assert cross_ratio(*on_line) == pytest.approx(4 / 3)


def test_cross_ratio_harmonic():
    # C = 1/3 and D = -1 divide A = 0, B = 1 harmonically: cross-ratio -1
    assert cross_ratio([0], [1], [1 / 3], [-1]) == pytest.approx(-1.0)


def test_cross_ratio_bad_input():
    with pytest.raises(InvalidInputError, match="^a"):
        cross_ratio([np.nan, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0])
    with pytest.raises(InvalidInputError, match="^d"):
        cross_ratio([0, 0, 0], [1, 0, 0], [2, 0, 0], [np.inf, 0, 0])
    with pytest.raises(InvalidInputError, match="B distinct"):
        cross_ratio([0, 0, 0], [1, 0, 0], [1, 0, 0], [3, 0, 0])


@pytest.mark.parametrize("matrix", [np.diag([1.0, 1, 0, 1]), np.zeros((4, 4))])
def test_classify_singular(matrix):
    with pytest.raises(InvalidInputError, match="^matrix: singular"):
        classify(matrix)


@pytest.mark.parametrize("matrix", [np.eye(3), np.full((4, 4), np.nan), "rigid"])
def test_classify_bad_input(matrix):
    with pytest.raises(InvalidInputError, match="^matrix"):
        classify(matrix)


# -------------------------------------------------------------------------------- rigid
@settings(max_examples=examples(40), deadline=None)
@given(rigid(), points)
def test_classify_rigid_preserves_distances_and_angles(matrix, p):
    q = transform_points(matrix, p)
    np.testing.assert_allclose(distances(q), distances(p), rtol=0, atol=1e-9)
    assume(non_degenerate_triangle(p))
    np.testing.assert_allclose(angles(q), angles(p), rtol=0, atol=1e-7)
    assert classify(matrix) == "rigid"


# -------------------------------------------------------------------------------- similarity
@settings(max_examples=examples(40), deadline=None)
@given(similarity(), points)
def test_classify_similarity_preserves_angles_and_distance_ratios(matrix, p):
    q = transform_points(matrix, p)
    assume(distances(p).min() > 0.5 and non_degenerate_triangle(p))
    ratios_before = distances(p) / distances(p)[0]
    np.testing.assert_allclose(distances(q) / distances(q)[0], ratios_before, rtol=1e-9)
    np.testing.assert_allclose(angles(q), angles(p), rtol=0, atol=1e-7)
    assert classify(matrix) == "similarity"


# -------------------------------------------------------------------------------- affine
@settings(max_examples=examples(40), deadline=None)
@given(affine(), points, st.floats(-3, 3))
def test_classify_affine_preserves_parallelism(matrix, p, k):
    # the line p2 p3 is parallel to p0 p1 by construction
    p = p.copy()
    p[3] = p[2] + k * (p[1] - p[0])
    q = transform_points(matrix, p)
    u, v = q[1] - q[0], q[3] - q[2]
    assert np.linalg.norm(np.cross(u, v)) <= 1e-9 * max(1.0, np.linalg.norm(u) * np.linalg.norm(v))


@settings(max_examples=examples(40), deadline=None)
@given(affine(), points, st.floats(-2, 2))
def test_classify_affine_preserves_ratios_along_a_line(matrix, p, t):
    on_line = p[0] + t * (p[1] - p[0])
    q = transform_points(matrix, np.vstack([p[:2], on_line]))
    np.testing.assert_allclose(q[2], q[0] + t * (q[1] - q[0]), rtol=0, atol=1e-9)


@settings(max_examples=examples(40), deadline=None)
@given(affine(), points, st.lists(st.floats(0.01, 1), min_size=4, max_size=4))
def test_classify_affine_preserves_barycentres(matrix, p, weights):
    weights = np.array(weights) / np.sum(weights)
    centre = weights @ p
    q = transform_points(matrix, np.vstack([p, centre]))
    np.testing.assert_allclose(q[4], weights @ q[:4], rtol=0, atol=1e-9)


@settings(max_examples=examples(40), deadline=None)
@given(affine(), vector3, vector3, vector3,
       st.lists(st.lists(st.floats(-5, 5), min_size=2, max_size=2), min_size=6, max_size=6))
def test_classify_affine_preserves_area_ratios_in_a_plane(matrix, origin, u, v, uv):
    # two triangles in one plane (origin + a u + b v): the ratio of their areas is kept
    assume(np.linalg.norm(np.cross(u, v)) > 1.0)
    p = origin + np.array(uv) @ np.stack([u, v])

    def area(t):
        return np.linalg.norm(np.cross(t[1] - t[0], t[2] - t[0])) / 2

    assume(area(p[:3]) > 0.5 and area(p[3:]) > 0.5)
    q = transform_points(matrix, p)
    assert area(q[:3]) / area(q[3:]) == pytest.approx(area(p[:3]) / area(p[3:]), rel=1e-8)
    assert classify(matrix) == "affine"


@settings(max_examples=examples(40), deadline=None)
@given(affine(), points)
def test_classify_affine_scales_volumes_by_the_determinant(matrix, p):
    def volume(t):
        return np.linalg.det(np.stack([t[1] - t[0], t[2] - t[0], t[3] - t[0]])) / 6

    assume(abs(volume(p)) > 0.5)
    q = transform_points(matrix, p)
    assert volume(q) == pytest.approx(np.linalg.det(matrix) * volume(p), rel=1e-8)


# -------------------------------------------------------------------------------- projective
@settings(max_examples=examples(40), deadline=None)
@given(projective(), vector3, vector3, st.floats(-3, 0),
       st.lists(st.floats(0.3, 2), min_size=3, max_size=3))
def test_classify_projective_preserves_collinearity_and_cross_ratio(matrix, start, direction,
                                                                    t0, gaps):
    if np.linalg.norm(direction) < 0.5:
        direction = np.array([1.0, 0.5, -0.25])
    p = start + (t0 + np.cumsum([0.0, *gaps]))[:, None] * direction
    # keep every image away from infinity: shift w (m33) so that w >= 0.5 on these points
    matrix = matrix.copy()
    matrix[3, 3] = 1.0 + max(0.0, 0.5 - homogeneous_w(matrix, p).min())
    assume(abs(np.linalg.det(matrix)) > 1e-2)
    q = transform_points(matrix, p)
    for i in (2, 3):
        u, v = q[1] - q[0], q[i] - q[0]
        assert np.linalg.norm(np.cross(u, v)) <= 1e-7 * np.linalg.norm(u) * np.linalg.norm(v)
    assert cross_ratio(*q) == pytest.approx(cross_ratio(*p), rel=1e-6)
    assert classify(matrix) == "projective"


@settings(max_examples=examples(30), deadline=None)
@given(projective(), st.lists(vector3, min_size=4, max_size=4).map(np.array))
def test_classify_projective_does_not_keep_ratios_in_general(matrix, p):
    # the midpoint of a segment is generally not the midpoint of its image (affine only)
    w = homogeneous_w(matrix, np.vstack([p[:2], (p[0] + p[1]) / 2]))
    assume(np.all(np.abs(w) > 0.1) and abs(w[0] - w[1]) > 0.05 and
           np.linalg.norm(p[1] - p[0]) > 1)
    q = transform_points(matrix, np.vstack([p[:2], (p[0] + p[1]) / 2]))
    assert not np.allclose(q[2], (q[0] + q[1]) / 2, atol=1e-9)
