"""CLIP-05: Sutherland-Hodgman, its bridge-edge detector, and the area measures of the shapely
conformance case (conformance/cases/clipping.py)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.clip import boundary_bridges, point_in_window, sutherland_hodgman
from reference_impl.errors import InvalidInputError
from reference_impl.geometry.polygon import polygon_area_simple
from tests.properties import examples

WINDOW = (0, 0, 2, 2)


def signed_area(v):
    v = np.asarray(v, float)
    return (np.dot(v[:, 0], np.roll(v[:, 1], -1)) - np.dot(np.roll(v[:, 0], -1), v[:, 1])) / 2


# -------------------------------------------------------------------------------- literals
def test_sutherland_hodgman_triangle_corner():
    # x + y = 4 passes through the corner (2, 2): the square [1, 2] x [1, 2] remains
    result = sutherland_hodgman([[1, 1], [3, 1], [1, 3]], WINDOW)
    assert result.tolist() == [[1, 2], [1, 1], [2, 1], [2, 2]]


def test_sutherland_hodgman_triangle_crossing_three_sides():
    # Edges: y = 0.5 (bottom), B-C meets x = 2 at y = 1.75 and y = 2 at x = 1.8,
    # C-A meets y = 2 at x = 0.2 and x = 0 at y = 1.75.
    result = sutherland_hodgman([[-1, 0.5], [3, 0.5], [1, 3]], WINDOW)
    np.testing.assert_allclose(result, [[0.2, 2], [0, 1.75], [0, 0.5], [2, 0.5], [2, 1.75],
                                        [1.8, 2]], rtol=0, atol=1e-15)
    assert polygon_area_simple(result) == pytest.approx(2 * 1.25 + 2 * 0.25 - 2 * 0.5 * 0.2 * 0.25)


def test_sutherland_hodgman_inside_unchanged():
    subject = np.array([[0.5, 0.5], [1.5, 0.25], [2, 1], [1, 2], [0, 1]])
    np.testing.assert_array_equal(sutherland_hodgman(subject, WINDOW), subject)


def test_sutherland_hodgman_outside_is_empty():
    assert sutherland_hodgman([[3, 3], [4, 3], [4, 4]], WINDOW).shape == (0, 2)
    # left of the window and above it, its bounding box overlapping the window
    assert sutherland_hodgman([[-1, 3], [-0.5, -1], [-0.1, 3]], WINDOW).shape == (0, 2)


def test_sutherland_hodgman_window_inside_subject():
    result = sutherland_hodgman([[-1, -1], [3, -1], [3, 3], [-1, 3]], WINDOW)
    assert result.tolist() == [[0, 2], [0, 0], [2, 0], [2, 2]]


def test_sutherland_hodgman_vertex_on_boundary_not_doubled():
    # (0, 0.5) is on the left edge: it is its own crossing, output once
    result = sutherland_hodgman([[-1, 1], [0, 0.5], [1, 1], [0, 1.5]], WINDOW)
    assert result.tolist() == [[0, 0.5], [1, 1], [0, 1.5]]


def test_sutherland_hodgman_touching_along_an_edge_is_degenerate():
    result = sutherland_hodgman([[2, 0], [3, 0], [3, 2], [2, 2]], WINDOW)
    assert result.tolist() == [[2, 0], [2, 2]] and polygon_area_simple(result) == 0


def test_sutherland_hodgman_keeps_orientation():
    counter_clockwise = [[-1, 0.5], [3, 0.5], [1, 3]]
    assert signed_area(sutherland_hodgman(counter_clockwise, WINDOW)) > 0
    assert signed_area(sutherland_hodgman(counter_clockwise[::-1], WINDOW)) < 0


def test_sutherland_hodgman_concave_gives_a_bridge():
    # An arch whose top lies above the window: two pieces joined along y = 2
    arch = [[0, 0], [1, 0], [1, 3], [3, 3], [3, 0], [4, 0], [4, 4], [0, 4]]
    window = (-1, -1, 5, 2)
    result = sutherland_hodgman(arch, window)
    assert result.tolist() == [[0, 2], [0, 0], [1, 0], [1, 2], [3, 2], [3, 0], [4, 0], [4, 2]]
    assert boundary_bridges(result, window).tolist() == [[3, 7]]   # (1,2)-(3,2) and (4,2)-(0,2)
    assert polygon_area_simple(result) == 4                               # the two 1 x 2 pieces


def test_sutherland_hodgman_corner_spike():
    # The subject winds round the window's corner (0, 0) outside; one piece, plus a spike
    # down the left edge to the corner and back.
    subject = [[1, 0.75], [-1, 1], [-1, -1], [0.5, -1], [-0.5, 0.5]]
    result = sutherland_hodgman(subject, WINDOW)
    np.testing.assert_allclose(result, [[0, 0], [0, 7 / 12], [1, 0.75], [0, 0.875], [0, 0]],
                               rtol=0, atol=1e-15)
    assert boundary_bridges(result, WINDOW).tolist() == [[0, 3]]
    assert polygon_area_simple(result) == pytest.approx(0.5 * (0.875 - 7 / 12))


def test_sutherland_hodgman_huge_coordinates():
    # Axis-parallel edges stay exact; other crossings are accurate to a few ulps of 1e300.
    square = [[-1e300, -1e300], [1e300, -1e300], [1e300, 1e300], [-1e300, 1e300]]
    assert sutherland_hodgman(square, WINDOW).tolist() == [[0, 2], [0, 0], [2, 0], [2, 2]]
    result = sutherland_hodgman([[-1e300, -1e300], [1e300, -1e300], [1e300, 1e300]], WINDOW)
    assert point_in_window(result, WINDOW).all()
    with pytest.raises(InvalidInputError, match="subject_vertices: coordinates must not exceed"):
        sutherland_hodgman([[0, 0], [1e305, 0], [0, 1]], WINDOW)


@pytest.mark.parametrize("subject, name", [
    (np.empty((0, 2)), "subject_vertices: expected at least 3"),
    ([[0, 0], [1, 1]], "subject_vertices: expected at least 3"),
    ([[0, 0], [1, np.nan], [1, 1]], "subject_vertices: expected finite"),
    ([[0, 0], [1, np.inf], [1, 1]], "subject_vertices: expected finite"),
    ([[0, 0, 0], [1, 0, 0], [1, 1, 0]], "subject_vertices: expected shape"),
    ([0, 1, 2], "subject_vertices: expected shape"),
    ([[0, 0], [1], [1, 1]], "subject_vertices: expected numbers")])
def test_sutherland_hodgman_bad_subject(subject, name):
    with pytest.raises(InvalidInputError, match=name):
        sutherland_hodgman(subject, WINDOW)


@pytest.mark.parametrize("window", [(2, 0, 0, 2), (0, 0, 2, np.nan), (0, 0, 2)])
def test_sutherland_hodgman_bad_window(window):
    with pytest.raises(InvalidInputError, match="window"):
        sutherland_hodgman([[0, 0], [1, 0], [1, 1]], window)


# -------------------------------------------------------------------------- boundary_bridges
def test_boundary_bridges_none_for_convex_result():
    assert boundary_bridges(sutherland_hodgman([[-1, 0.5], [3, 0.5], [1, 3]], WINDOW),
                            WINDOW).shape == (0, 2)


def test_boundary_bridges_empty_and_touching():
    assert boundary_bridges(np.empty((0, 2)), WINDOW).shape == (0, 2)
    # edges meeting end to end along a boundary only touch: no overlap, no bridge
    assert boundary_bridges([[0, 0], [1, 0], [2, 0], [2, 2]], WINDOW).shape == (0, 2)
    # overlapping edges not on a window boundary are not reported
    assert boundary_bridges([[0, 1], [1.5, 1], [0.5, 1], [1, 1.5]], WINDOW).shape == (0, 2)


def test_boundary_bridges_same_direction_overlap():
    assert boundary_bridges([[0, 0], [1.5, 0], [1, 1], [0.5, 0], [2, 0], [2, 2]],
                            WINDOW).tolist() == [[0, 3]]


def test_boundary_bridges_bad_input():
    with pytest.raises(InvalidInputError, match="vertices"):
        boundary_bridges([[0, np.nan]], WINDOW)
    with pytest.raises(InvalidInputError, match="window"):
        boundary_bridges([[0, 0]], (1, 1, 0, 0))


# ------------------------------------------------------------------------------ properties
def convex_polygon(centre, radius, count, phase):
    angles = phase + np.linspace(0, 2 * np.pi, count, endpoint=False)
    return np.asarray(centre) + radius * np.column_stack([np.cos(angles), np.sin(angles)])


polygon_args = (st.tuples(st.floats(-3, 5), st.floats(-3, 5)), st.floats(0.05, 3),
                st.integers(3, 12), st.floats(0, 6.3))


@settings(max_examples=examples(150), deadline=None)
@given(st.tuples(st.floats(0.5, 1.5), st.floats(0.5, 1.5)), st.floats(0.01, 0.49),
       st.integers(3, 12), st.floats(0, 6.3))
def test_sutherland_hodgman_fully_inside_unchanged(centre, radius, count, phase):
    subject = convex_polygon(centre, radius, count, phase)
    np.testing.assert_array_equal(sutherland_hodgman(subject, WINDOW), subject)


@settings(max_examples=examples(200), deadline=None)
@given(*polygon_args)
def test_sutherland_hodgman_convex_result(centre, radius, count, phase):
    subject = convex_polygon(centre, radius, count, phase)
    result = sutherland_hodgman(subject, WINDOW)
    assert point_in_window(result, WINDOW).all()
    assert polygon_area_simple(result) <= polygon_area_simple(subject) * (1 + 1e-12) + 1e-15
    assert polygon_area_simple(result) <= 4 * (1 + 1e-12)
    assert boundary_bridges(result, WINDOW).shape == (0, 2)     # convex: one piece
    if len(result) >= 3:                                        # clipping again changes nothing
        np.testing.assert_array_equal(sutherland_hodgman(result, WINDOW), result)


# ------------------------------------------------------------- measures of the conformance case
def test_shoelace_area_literal():
    assert polygon_area_simple([[0, 0], [2, 0], [2, 1], [0, 1]]) == 2
    assert polygon_area_simple([[0, 0], [0, 1], [2, 1], [2, 0]]) == 2     # either orientation
    assert polygon_area_simple([[1e6, 1e6], [1e6 + 1e-3, 1e6], [1e6, 1e6 + 1e-3]]) == pytest.approx(
        5e-7, rel=1e-9)                                             # small and far away
    assert polygon_area_simple(np.empty((0, 2))) == 0 and polygon_area_simple([[0, 0], [1, 1]]) == 0
