"""CLIP-02 and CLIP-03: Cohen-Sutherland in 2D and 3D, plus the segment divergence rule of the
shapely conformance case (conformance/cases/clipping.py)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conformance.rules.clipping import distance_to_window_boundary
from reference_impl.clip import (
    cohen_sutherland_3d,
    cohen_sutherland_simple,
    liang_barsky_simple,
    outcode,
    outcode_3d,
)
from reference_impl.clip.cohen_sutherland import ABOVE, BELOW, LEFT, RIGHT, Z_ABOVE, Z_BELOW
from reference_impl.errors import InvalidInputError
from tests.properties import examples
from tests.reference_impl.clip.segment_checks import WINDOW, as_lists, coordinate, point


# ---------------------------------------------------------------------------------- outcodes
def test_outcode_bit_values_follow_the_course():
    # bit 1 (value 1) left, bit 2 (2) right, bit 3 (4) below, bit 4 (8) above
    assert (LEFT, RIGHT, BELOW, ABOVE) == (1, 2, 4, 8)
    assert (Z_ABOVE, Z_BELOW) == (16, 32)


def test_outcode_course_layout():
    # 1001 1000 1010 / 0001 0000 0010 / 0101 0100 0110, top row above the window
    rows = [[(x, y) for x in (-1, 1, 3)] for y in (3, 1, -1)]
    codes = outcode(np.reshape(rows, (-1, 2)), WINDOW).reshape(3, 3)
    np.testing.assert_array_equal(codes, [[0b1001, 0b1000, 0b1010],
                                          [0b0001, 0b0000, 0b0010],
                                          [0b0101, 0b0100, 0b0110]])


def test_outcode_boundary_is_inside():
    np.testing.assert_array_equal(outcode([[0, 0], [2, 2], [0, 1], [1, 2]], WINDOW), [0, 0, 0, 0])


def test_outcode_single_point_is_int():
    assert outcode((-1, 3), WINDOW) == LEFT | ABOVE


@pytest.mark.parametrize("points, window, name", [([[np.nan, 0]], WINDOW, "points"),
                                                  ([[0, 0, 0]], WINDOW, "points"),
                                                  ([[0, 0]], (2, 0, 0, 2), "window")])
def test_outcode_bad_input(points, window, name):
    with pytest.raises(InvalidInputError, match=name):
        outcode(points, window)


# ---------------------------------------------------------------------------- 2D, literals
@pytest.mark.parametrize("p0, p1, expected", [
    ((-1, 0.5), (3, 0.5), [[0, 0.5], [2, 0.5]]),          # horizontal, through
    ((3, 0.5), (-1, 0.5), [[2, 0.5], [0, 0.5]]),          # direction kept
    ((1, -1), (1, 3), [[1, 0], [1, 2]]),                  # vertical, through
    ((-1, -1), (3, 3), [[0, 0], [2, 2]]),                 # diagonal through two corners
    ((0.5, -1), (2.5, 1), [[1.5, 0], [2, 0.5]]),          # bottom then right
    ((0.5, 0.5), (1.5, 1), [[0.5, 0.5], [1.5, 1]]),       # trivial accept
    ((-1, 0), (3, 0), [[0, 0], [2, 0]]),                  # along the bottom edge
    ((-1, 1), (1, 3), [[0, 2], [0, 2]]),                  # touches the corner (0, 2) only
    ((-1, 1), (0, 1), [[0, 1], [0, 1]]),                  # ends on the left edge
    ((1, 1), (1, 1), [[1, 1], [1, 1]]),                   # zero length, inside
    ((0, 1), (0, 1), [[0, 1], [0, 1]]),                   # zero length, on an edge
    ((3, 0), (4, 2), None),                               # trivial reject (both right)
    ((-1, 1.5), (1.5, 4), None),                          # left & above: rejected after a cut
    ((3, 3), (3, 3), None),                               # zero length, outside
    ((3, 1.5), (1.5, 3), None),                           # misses the corner (2, 2)
    ((3, 1), (1, 3), [[2, 2], [2, 2]]),                   # touches the corner (2, 2) only
])
def test_cohen_sutherland_simple_literal(p0, p1, expected):
    assert as_lists(cohen_sutherland_simple(p0, p1, WINDOW)) == expected


def test_cohen_sutherland_simple_returns_new_arrays():
    p0, p1 = np.array([0.5, 0.5]), np.array([1.0, 1.0])
    q0, q1 = cohen_sutherland_simple(p0, p1, WINDOW)
    q0[0] = 9
    assert p0[0] == 0.5


def test_cohen_sutherland_simple_huge_coordinates():
    # Axis-parallel segments are exact (test_segment_clippers); others are accurate to a few
    # ulps of 1e300.
    q0, q1 = cohen_sutherland_simple((-1e300, -1e300), (1e300, 1e300), WINDOW)
    assert np.max(np.abs(np.array([q0, q1]) - [[0, 0], [2, 2]])) <= 4 * np.finfo(float).eps * 1e300
    with pytest.raises(InvalidInputError, match="p1: coordinates must not exceed"):
        cohen_sutherland_simple((0, 0), (1e308, 0), WINDOW)


# ------------------------------------------------------------------------------ properties
@settings(max_examples=examples(300), deadline=None)
@given(point, point)
def test_cohen_sutherland_simple_equals_liang_barsky_simple(p0, p1):
    cs, lb = cohen_sutherland_simple(p0, p1, WINDOW), liang_barsky_simple(p0, p1, WINDOW)
    if (cs is None) != (lb is None):      # only a graze of the window may be decided by rounding
        piece = cs if cs is not None else lb
        assert np.hypot(*(piece[1] - piece[0])) <= 1e-9
        assert np.all(distance_to_window_boundary(piece, WINDOW) <= 1e-9)
    elif cs is not None:
        np.testing.assert_allclose(np.array(cs), np.array(lb), rtol=0, atol=1e-9)


@settings(max_examples=examples(200), deadline=None)
@given(point, point)
def test_cohen_sutherland_simple_is_idempotent(p0, p1):
    first = cohen_sutherland_simple(p0, p1, WINDOW)
    if first is not None:
        np.testing.assert_array_equal(np.array(cohen_sutherland_simple(*first, WINDOW)),
                                      np.array(first))


# -------------------------------------------------------------------------------------- 3D
BOX = (0, 0, 0, 1, 1, 1)


def test_outcode_3d_bits():
    points = [[0.5, 0.5, 0.5], [0.5, 0.5, 2], [0.5, 0.5, -1], [-1, 2, 3], [2, -1, -1], [1, 1, 1]]
    assert outcode_3d(points, BOX).tolist() == [0, 16, 32, 1 | 8 | 16, 2 | 4 | 32, 0]
    assert outcode_3d((0.5, 0.5, 2), BOX) == Z_ABOVE


@pytest.mark.parametrize("p0, p1, expected", [
    ((0.5, 0.5, -1), (0.5, 0.5, 3), [[0.5, 0.5, 0], [0.5, 0.5, 1]]),
    ((-1, -1, -1), (2, 2, 2), [[0, 0, 0], [1, 1, 1]]),
    ((0.25, 0.25, 0.25), (0.75, 0.5, 0.5), [[0.25, 0.25, 0.25], [0.75, 0.5, 0.5]]),
    ((0.5, 0.5, 2), (0.5, 0.5, 3), None),
    ((0.5, 2, 0.5), (0.5, 0.5, 2), None),           # above, then beyond zmax: misses the edge
    ((0.5, -1, 0.5), (0.5, 0.5, 2), None),          # y enters after z has left
    ((0.5, -1, 0), (0.5, 1, 2), [[0.5, 0, 1], [0.5, 0, 1]]),            # touches an edge
    ((0.5, -0.5, 0), (0.5, 1, 1.5), [[0.5, 0, 0.5], [0.5, 0.5, 1]]),
])
def test_cohen_sutherland_3d_literal(p0, p1, expected):
    result = cohen_sutherland_3d(p0, p1, BOX)
    if expected is None:
        assert result is None
    else:
        np.testing.assert_allclose(np.array(result), expected, rtol=0, atol=1e-15)


@pytest.mark.parametrize("p0, p1, box, name", [((0, 0, np.nan), (1, 1, 1), BOX, "p0"),
                                               ((0, 0), (1, 1, 1), BOX, "p0"),
                                               ((0, 0, 0), (1, 1, 1), (0, 0, 2, 1, 1, 1), "box"),
                                               ((0, 0, 0), (1, 1, 1), (0, 0, 0, 1, 1), "box")])
def test_cohen_sutherland_3d_bad_input(p0, p1, box, name):
    with pytest.raises(InvalidInputError, match=name):
        cohen_sutherland_3d(p0, p1, box)


@settings(max_examples=examples(200), deadline=None)
@given(point, point, st.floats(0, 1), st.floats(0, 1))
def test_cohen_sutherland_3d_reduces_to_2d(p0, p1, z0, z1):
    # With both z inside the box no z bit is ever set: the same cuts as in 2D, bit for bit.
    result = cohen_sutherland_3d((*p0, z0), (*p1, z1), (0, 0, 0, 2, 2, 1))
    flat = cohen_sutherland_simple(p0, p1, WINDOW)
    assert (result is None) == (flat is None)
    if flat is not None:
        np.testing.assert_array_equal(np.array(result)[:, :2], np.array(flat))


@settings(max_examples=examples(200), deadline=None)
@given(st.tuples(coordinate, coordinate, coordinate), st.tuples(coordinate, coordinate, coordinate))
def test_cohen_sutherland_3d_inside_box(p0, p1):
    result = cohen_sutherland_3d(p0, p1, BOX)
    if result is not None:
        ends = np.array(result)
        assert np.all(ends >= 0) and np.all(ends <= 1)


def test_shapely_clip_3d_against_the_reference():
    pytest.importorskip("shapely")
    from conformance.cases.clipping import shapely_clip_3d
    from oracles.shapely2d import ShapelyOracle
    box = (0.0, 0.0, 0.0, 2.0, 2.0, 2.0)
    oracle = ShapelyOracle()
    q0, q1 = shapely_clip_3d(oracle, (1, 1, -1), (1, 1, 3), box)        # parallel to z
    np.testing.assert_allclose([q0, q1], [[1, 1, 0], [1, 1, 2]])
    q0, q1 = shapely_clip_3d(oracle, (-1, 1, 1), (3, 1.5, 0.5), box)
    ref = cohen_sutherland_3d((-1, 1, 1), (3, 1.5, 0.5), box)
    np.testing.assert_allclose([q0, q1], ref, atol=1e-12)
    assert shapely_clip_3d(oracle, (1, 1, 3), (1, 1, 4), box) is None
    assert shapely_clip_3d(oracle, (-1, 1, 3), (3, 1, 3), box) is None    # above the box
    q0, q1 = shapely_clip_3d(oracle, (1, 1, 1), (1, 1, 1), box)           # zero-length inside
    np.testing.assert_array_equal(q0, [1, 1, 1])
