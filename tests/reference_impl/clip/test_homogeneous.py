"""Clipping triangles in homogeneous clip space against one plane (near / far), before the divide
by w: the cases by number of corners kept, winding, attribute interpolation, the eye plane."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.camera.projection import perspective
from reference_impl.clip.homogeneous import FAR_PLANE, NEAR_PLANE, clip_triangles
from reference_impl.errors import InvalidInputError
from tests.properties import examples

X_AT_LEAST_ONE = np.array([1.0, 0.0, 0.0, -1.0])     # x - w >= 0: x >= 1 where w = 1
X_AT_MOST_ONE = np.array([-1.0, 0.0, 0.0, 1.0])      # w - x >= 0: x <= 1 where w = 1


def flat(*corners_xy):
    """One triangle in the plane z = 0 with w = 1, from 2D corners."""
    return np.array([[[x, y, 0.0, 1.0] for x, y in corners_xy]])


def signed_areas(triangles):
    """Signed area of each triangle's projection (x / w, y / w); positive counter-clockwise."""
    xy = triangles[..., :2] / triangles[..., 3:]
    u, v = xy[:, 1] - xy[:, 0], xy[:, 2] - xy[:, 0]
    return (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]) / 2


RIGHT_TRIANGLE = flat((0, 0), (2, 0), (0, 2))           # area 2, counter-clockwise


# -------------------------------------------------------------------------------- literals
def test_clip_triangles_wholly_inside_unchanged():
    out, attributes, source = clip_triangles(RIGHT_TRIANGLE, [1.0, 0.0, 0.0, 0.0])   # x >= 0
    np.testing.assert_array_equal(out, RIGHT_TRIANGLE)
    assert source.tolist() == [0] and attributes.shape[:2] == (1, 3)


def test_clip_triangles_wholly_outside_removed():
    out, attributes, source = clip_triangles(RIGHT_TRIANGLE, [0.0, 1.0, 0.0, -3.0])  # y >= 3
    assert out.shape == (0, 3, 4) and source.shape == (0,) and len(attributes) == 0


def test_clip_triangles_one_corner_inside_gives_one_triangle():
    # only (2, 0) has x >= 1: the triangle (2, 0), (1, 1), (1, 0), counter-clockwise
    out, _, source = clip_triangles(RIGHT_TRIANGLE, X_AT_LEAST_ONE)
    np.testing.assert_allclose(out[..., :2], [[[2, 0], [1, 1], [1, 0]]], atol=1e-15)
    assert source.tolist() == [0]
    np.testing.assert_allclose(signed_areas(out), [0.5])


def test_clip_triangles_two_corners_inside_give_two_triangles():
    # x <= 1 keeps (0, 0) and (0, 2): the quad (1, 1), (0, 2), (0, 0), (1, 0) in two triangles
    out, _, source = clip_triangles(RIGHT_TRIANGLE, X_AT_MOST_ONE)
    np.testing.assert_allclose(out[..., :2], [[[1, 1], [0, 2], [0, 0]],
                                              [[1, 1], [0, 0], [1, 0]]], atol=1e-15)
    assert source.tolist() == [0, 0]
    np.testing.assert_allclose(signed_areas(out), [1.0, 0.5])     # 2 - 0.5 cut off


def test_clip_triangles_winding_kept_for_clockwise_input():
    clockwise = RIGHT_TRIANGLE[:, ::-1]
    for plane in (X_AT_LEAST_ONE, X_AT_MOST_ONE):
        out, _, _ = clip_triangles(clockwise, plane)
        assert np.all(signed_areas(out) < 0)


def test_clip_triangles_attributes_literal():
    # one attribute equal to x: the new corners on x = 1 carry 1
    attributes = RIGHT_TRIANGLE[..., :1].copy()
    out, out_attributes, _ = clip_triangles(RIGHT_TRIANGLE, X_AT_LEAST_ONE, attributes)
    np.testing.assert_allclose(out_attributes[..., 0], [[2, 1, 1]], atol=1e-15)


def test_clip_triangles_mixed_batch_sources():
    batch = np.concatenate([flat((5, 5), (6, 5), (5, 6)),          # inside x >= 1
                            flat((-5, 0), (-4, 0), (-5, 1)),       # outside
                            RIGHT_TRIANGLE,                        # one corner in
                            flat((0, 0), (3, 0), (3, 3))])         # two corners in
    out, _, source = clip_triangles(batch, X_AT_LEAST_ONE)
    assert sorted(source.tolist()) == [0, 2, 3, 3]
    assert np.all(signed_areas(out) > 0)
    np.testing.assert_allclose(sum(signed_areas(out)), 0.5 + 0.5 + (4.5 - 0.5))


def test_clip_triangles_empty_input():
    out, attributes, source = clip_triangles(np.zeros((0, 3, 4)), NEAR_PLANE)
    assert out.shape == (0, 3, 4) and source.shape == (0,)


def test_clip_triangles_without_attributes():
    _, attributes, _ = clip_triangles(RIGHT_TRIANGLE, X_AT_MOST_ONE)
    assert attributes is None or attributes.shape[-1] == 0


# -------------------------------------------------------------------------------- near / far
def test_clip_triangles_near_plane_crossing_the_eye_plane():
    # one corner behind the eye (eye z > 0): its clip w is negative; after near clipping every
    # w is positive (at least the near distance) and the cut lies on z_ndc = -1
    near, far = 0.5, 10.0
    projection = perspective(60, 1, near, far)
    eye_space = np.array([[-1.0, -1.0, -3.0, 1.0], [1.0, -1.0, -3.0, 1.0], [0.0, 1.0, 2.0, 1.0]])
    clip = (eye_space @ projection.T)[None]
    assert clip[0, 2, 3] < 0
    out, _, source = clip_triangles(clip, NEAR_PLANE)
    assert len(out) == 2 and source.tolist() == [0, 0]
    assert np.all(out[..., 3] >= near - 1e-12)
    on_plane = np.isclose(out[..., 2] / out[..., 3], -1.0, atol=1e-12)
    assert on_plane.sum() >= 2
    # and the projected triangles keep the original (front-facing) winding
    assert np.all(signed_areas(out) > 0)


def test_clip_triangles_near_plane_corner_only_in_front():
    projection = perspective(90, 1, 1.0, 10.0)
    eye_space = np.array([[0.0, 0.0, -2.0, 1.0], [1.0, 0.0, 3.0, 1.0], [0.0, 1.0, 3.0, 1.0]])
    out, _, _ = clip_triangles((eye_space @ projection.T)[None], NEAR_PLANE)
    assert len(out) == 1
    np.testing.assert_allclose(out[0, 0], projection @ eye_space[0])   # the kept corner first
    assert np.all(out[..., 3] > 0)


def test_clip_triangles_far_plane():
    projection = perspective(60, 1, 1.0, 10.0)
    eye_space = np.array([[0.0, 0.0, -5.0, 1.0], [1.0, 0.0, -20.0, 1.0], [0.0, 1.0, -20.0, 1.0]])
    out, _, _ = clip_triangles((eye_space @ projection.T)[None], FAR_PLANE)
    assert len(out) == 1
    assert np.all(out[..., 2] <= out[..., 3] * (1 + 1e-12))
    np.testing.assert_allclose(out[0, 1:, 2] / out[0, 1:, 3], [1.0, 1.0], atol=1e-12)


def test_clip_triangles_planes_literal():
    assert NEAR_PLANE.tolist() == [0, 0, 1, 1] and FAR_PLANE.tolist() == [0, 0, -1, 1]


# -------------------------------------------------------------------------------- properties
corner_value = st.floats(-5, 5, allow_nan=False, allow_infinity=False)
triangles_2d = st.lists(st.tuples(corner_value, corner_value), min_size=3, max_size=3)
planes = st.tuples(corner_value, corner_value, corner_value).filter(
    lambda p: abs(p[0]) + abs(p[1]) > 0.1).map(lambda p: np.array([p[0], p[1], 0.0, p[2]]))


@settings(max_examples=examples(80), deadline=None)
@given(triangles_2d, planes)
def test_clip_triangles_keeps_winding_area_and_half_space(corners, plane):
    triangle = flat(*corners)
    area = signed_areas(triangle)[0]
    assume(abs(area) > 1e-3)
    kept, _, _ = clip_triangles(triangle, plane)
    cut, _, _ = clip_triangles(triangle, -plane)
    # every output vertex is in the kept half-space (to rounding)
    assert np.all(kept @ plane >= -1e-12) and np.all(cut @ -plane >= -1e-12)
    # winding kept: no output triangle has the opposite orientation
    assert np.all(signed_areas(kept) * np.sign(area) >= -1e-12)
    assert np.all(signed_areas(cut) * np.sign(area) >= -1e-12)
    # the two sides of the plane add up to the whole triangle
    total = signed_areas(kept).sum() + signed_areas(cut).sum()
    assert total == pytest.approx(area, abs=1e-9)


@settings(max_examples=examples(60), deadline=None)
@given(st.lists(st.lists(corner_value, min_size=4, max_size=4), min_size=3, max_size=3),
       st.lists(corner_value, min_size=4, max_size=4),
       st.lists(corner_value, min_size=8, max_size=8))
def test_clip_triangles_interpolates_attributes_linearly(corners, plane, linear):
    # attributes that are a linear function of the clip coordinates stay that function
    vertices = np.array([corners])
    plane = np.array(plane)
    assume(np.abs(plane).sum() > 0.1)
    to_attributes = np.array(linear).reshape(4, 2)
    out, out_attributes, source = clip_triangles(vertices, plane, vertices @ to_attributes)
    np.testing.assert_allclose(out_attributes, out @ to_attributes, rtol=0, atol=1e-9)
    assert np.all(out @ plane >= -1e-12)
    assert np.all(source == 0)


@settings(max_examples=examples(60), deadline=None)
@given(st.lists(st.lists(st.floats(-10, 10), min_size=3, max_size=3), min_size=3, max_size=3))
def test_clip_triangles_near_clip_makes_every_w_positive(eye_corners):
    near = 0.1
    projection = perspective(70, 1.2, near, 100)
    eye_space = np.c_[np.array(eye_corners), np.ones(3)]
    out, _, _ = clip_triangles((eye_space @ projection.T)[None], NEAR_PLANE)
    assert np.all(out[..., 3] >= near * (1 - 1e-9))


# -------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("vertices, plane, attributes, name", [
    (np.full((1, 3, 4), np.nan), NEAR_PLANE, None, "vertices"),
    (np.zeros((1, 3, 3)), NEAR_PLANE, None, "vertices"),
    (RIGHT_TRIANGLE, [0.0, 0.0, 1.0], None, "plane"),
    (RIGHT_TRIANGLE, [0.0, np.nan, 1.0, 1.0], None, "plane"),
    (RIGHT_TRIANGLE, NEAR_PLANE, np.zeros((2, 3, 1)), "attributes"),
    (RIGHT_TRIANGLE, NEAR_PLANE, np.full((1, 3, 1), np.inf), "attributes"),
])
def test_clip_triangles_bad_input(vertices, plane, attributes, name):
    with pytest.raises(InvalidInputError, match=f"^{name}"):
        clip_triangles(vertices, plane, attributes)


def test_clip_to_view_volume_equals_plane_by_plane():
    from reference_impl.clip.homogeneous import (
        VIEW_VOLUME_PLANES,
        clip_to_view_volume,
        clip_triangles,
    )
    rng = np.random.default_rng(5)
    vertices = np.concatenate([rng.uniform(-3, 3, (200, 3, 3)), rng.uniform(0.5, 2, (200, 3, 1))],
                              axis=2)
    vertices[:50] *= 1e-3          # some wholly inside: set aside untouched
    attributes = rng.random((200, 3, 2))
    fast = clip_to_view_volume(vertices, attributes)
    slow_v, slow_a, slow_s = vertices, attributes, np.arange(200)
    for plane in VIEW_VOLUME_PLANES:
        slow_v, slow_a, kept = clip_triangles(slow_v, plane, slow_a)
        slow_s = slow_s[kept]
    order_fast, order_slow = np.lexsort(fast[0].reshape(len(fast[0]), -1).T), \
        np.lexsort(slow_v.reshape(len(slow_v), -1).T)
    np.testing.assert_array_equal(fast[0][order_fast], slow_v[order_slow])
    np.testing.assert_array_equal(fast[1][order_fast], slow_a[order_slow])
    np.testing.assert_array_equal(fast[2][order_fast], slow_s[order_slow])
