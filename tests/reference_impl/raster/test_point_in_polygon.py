"""FILL-01..FILL-04: point in polygon, orientation, convexity (and the FILL conformance rules)."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.raster.point_in_polygon import (
    crossing_count,
    on_polygon_boundary,
    point_in_convex_polygon,
    point_in_polygon_crossings,
    point_in_polygon_winding,
    winding_number,
)
from reference_impl.raster.polygon_shape import (
    distinct_vertices,
    is_convex,
    polygon_orientation,
    reentrant_vertices,
    vertex_turns,
)
from tests.properties import examples

# The course's figures ("Identification d'un polygone"), vertices read back from its vectors:
# S4S1 = [0 -3], S1S2 = [2 1], S2S3 = [0 2], S3S4 = [-2 0] from S1 = (0, 0).
COURSE_CONVEX = np.array([[0, 0], [2, 1], [2, 3], [0, 3]], float)
# Concave: S2S3 = [-1 1], S3S4 = [1 1], S4S5 = [-2 0], S5S1 = [0 -3].
COURSE_CONCAVE = np.array([[0, 0], [2, 1], [1, 2], [2, 3], [0, 3]], float)
SQUARE = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
PENTAGRAM = np.array([[0, 10], [6, -8], [-9.5, 3], [9.5, 3], [-6, -8]])
ALL_TESTS = (point_in_convex_polygon, point_in_polygon_winding, point_in_polygon_crossings)


# ---------------------------------------------------------------------------------------------
# FILL-04: the course's tables, literally
# ---------------------------------------------------------------------------------------------
def test_vertex_turns_course_convex_table():
    # S1: +6, S2: +4, S3: +4, S4: +6, all positive: convex and counter-clockwise.
    np.testing.assert_array_equal(vertex_turns(COURSE_CONVEX), [6, 4, 4, 6])


def test_vertex_turns_course_concave_table():
    # The course prints S1 +6, S2 +4, S3 -2, S4 +2, S5 +6. Its S2 row reuses the convex table's
    # S2S3 = [0 2]; with the S2S3 = [-1 1] of its own S3 row the product is [2 1] x [-1 1] = +3.
    # Same sign, so the course's conclusion stands: only S3 is re-entrant.
    np.testing.assert_array_equal(vertex_turns(COURSE_CONCAVE), [6, 3, -2, 2, 6])


def test_vertex_turns_course_rows_as_printed():
    incoming = COURSE_CONCAVE - np.roll(COURSE_CONCAVE, 1, axis=0)
    np.testing.assert_array_equal(incoming, [[0, -3], [2, 1], [-1, 1], [1, 1], [-2, 0]])


def test_polygon_orientation_course_polygons():
    assert polygon_orientation(COURSE_CONVEX) == 1
    assert polygon_orientation(COURSE_CONCAVE) == 1
    assert polygon_orientation(COURSE_CONVEX[::-1]) == -1
    assert polygon_orientation(COURSE_CONCAVE[::-1]) == -1


def test_is_convex_course_polygons():
    assert is_convex(COURSE_CONVEX) and is_convex(COURSE_CONVEX[::-1])
    assert not is_convex(COURSE_CONCAVE) and not is_convex(COURSE_CONCAVE[::-1])


def test_reentrant_vertices_course_s3():
    np.testing.assert_array_equal(reentrant_vertices(COURSE_CONCAVE), [2])
    np.testing.assert_array_equal(reentrant_vertices(COURSE_CONCAVE[::-1]), [2])
    assert reentrant_vertices(COURSE_CONVEX).size == 0


def test_is_convex_pentagram_turns_one_way_twice():
    turns = vertex_turns(PENTAGRAM)
    assert np.all(turns < 0) or np.all(turns > 0)
    assert not is_convex(PENTAGRAM)


def test_is_convex_collinear_vertices_allowed():
    assert is_convex([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2]])


def test_is_convex_spike_is_not():
    assert not is_convex([[0, 0], [2, 0], [3, 0], [2, 0.0001], [2, 2], [0, 2]])
    assert not is_convex([[0, 0], [4, 0], [2, 0], [2, 2]])   # turns back along an edge


def test_polygon_orientation_repeated_vertices_ignored():
    assert polygon_orientation([[0, 0], [0, 0], [4, 0], [4, 4], [4, 4], [0, 4], [0, 0]]) == 1


def test_polygon_orientation_degenerate_is_zero():
    assert polygon_orientation([]) == 0
    assert polygon_orientation([[1, 1]]) == 0
    assert polygon_orientation([[0, 0], [1, 1]]) == 0
    assert polygon_orientation([[0, 0], [1, 1], [2, 2]]) == 0
    assert not is_convex([[0, 0], [1, 1], [2, 2]])


def test_polygon_orientation_spike_at_extreme_vertex_uses_area():
    # The leftmost vertex is a zero-width spike tip (turn 0): the signed area decides.
    assert polygon_orientation([[0, 1], [2, 1], [2, 0], [4, 0], [4, 2], [2, 2], [2, 1]]) == 1


@settings(max_examples=examples(60), deadline=None)
@given(st.integers(3, 12), st.integers(0, 2 ** 31), st.booleans())
def test_polygon_orientation_matches_signed_area_for_star_polygons(n, seed, reverse):
    rng = np.random.default_rng(seed)
    angles = (np.arange(n) + rng.uniform(0, 0.9, n)) * 2 * np.pi / n
    v = rng.uniform(0.3, 1, n)[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])
    v = v[::-1] if reverse else v
    area2 = np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    assert polygon_orientation(v) == np.sign(area2)
    assert set(reentrant_vertices(v).tolist()) == set(
        np.flatnonzero(np.sign(vertex_turns(v)) == -np.sign(area2)).tolist())


def test_distinct_vertices_drops_closing_and_repeated():
    kept, index = distinct_vertices(np.array([[0, 0], [1, 0], [1, 0], [1, 1], [0, 0]], float))
    np.testing.assert_array_equal(kept, [[1, 0], [1, 1], [0, 0]])
    np.testing.assert_array_equal(index, [1, 3, 4])


# ---------------------------------------------------------------------------------------------
# FILL-01..03 on fixed cases
# ---------------------------------------------------------------------------------------------
def test_point_in_convex_polygon_square():
    points = [[2, 2], [0.5, 3.9], [5, 2], [-1, -1], [4, 2], [2, 0], [0, 0]]
    np.testing.assert_array_equal(point_in_convex_polygon(points, SQUARE),
                                  [True, True, False, False, False, False, False])
    np.testing.assert_array_equal(point_in_convex_polygon(points, SQUARE[::-1]),
                                  point_in_convex_polygon(points, SQUARE))


def test_point_in_convex_polygon_rejects_concave():
    with pytest.raises(InvalidInputError, match="vertex 2 is re-entrant"):
        point_in_convex_polygon([[0, 0]], COURSE_CONCAVE)
    with pytest.raises(InvalidInputError, match="winds more than once"):
        point_in_convex_polygon([[0, 0]], PENTAGRAM)


def test_winding_number_square_both_orientations():
    np.testing.assert_array_equal(winding_number([[2, 2], [5, 5]], SQUARE), [1, 0])
    np.testing.assert_array_equal(winding_number([[2, 2], [5, 5]], SQUARE[::-1]), [-1, 0])


def test_winding_number_pentagram_centre_is_two():
    np.testing.assert_array_equal(winding_number([[0, 0], [0, 5], [0, 20]], PENTAGRAM), [-2, -1, 0])


def test_winding_number_doubled_square():
    np.testing.assert_array_equal(winding_number([[2, 2]], np.concatenate([SQUARE, SQUARE])), [2])
    assert not point_in_polygon_winding([[2, 2]], np.concatenate([SQUARE, SQUARE]), "evenodd")[0]


def test_point_in_polygon_winding_bad_rule():
    with pytest.raises(InvalidInputError, match="rule"):
        point_in_polygon_winding([[0, 0]], SQUARE, rule="positive")


def test_crossing_count_course_four_and_three():
    # The course's figure: a ray crossing 4 edges (outside) and 3 (inside). A comb polygon.
    comb = np.array([[0, 0], [10, 0], [10, 4], [8, 4], [8, 1], [6, 1], [6, 4], [4, 4], [4, 1],
                     [2, 1], [2, 4], [0, 4]], float)
    np.testing.assert_array_equal(crossing_count([[-1, 2], [1, 2], [3, 2]], comb), [6, 5, 4])
    np.testing.assert_array_equal(point_in_polygon_crossings([[-1, 2], [1, 2], [3, 2]], comb),
                                  [False, True, False])


def test_crossing_count_ray_through_vertex_counted_once():
    diamond = [[0, -2], [2, 0], [0, 2], [-2, 0]]
    # The ray from (-3, 0) passes through the vertices (-2, 0) and (2, 0): one crossing each.
    np.testing.assert_array_equal(crossing_count([[-3, 0], [0, 0]], diamond), [2, 1])


def test_crossing_count_tangent_vertex_and_horizontal_edge():
    peak = [[0, 0], [4, 0], [2, 2]]                 # ray y = 2 from (-1, 2) touches the apex
    valley = [[0, 0], [2, 2], [4, 0], [4, 4], [0, 4]]   # ray y = 2 touches the valley vertex
    assert crossing_count([[-1, 2]], peak)[0] == 0
    assert crossing_count([[-1, 2]], valley)[0] == 2
    # A horizontal edge on the ray is never counted: y = 0 along the bottom of the square.
    assert crossing_count([[-1, 0]], SQUARE)[0] == 2


def test_point_in_polygon_crossings_half_open_boundary():
    points = [[0, 2], [4, 2], [2, 0], [2, 4], [0, 0], [4, 0], [4, 4], [0, 4]]
    # Left and lower edges in, right and upper out; only the lower-left corner is in.
    np.testing.assert_array_equal(point_in_polygon_crossings(points, SQUARE),
                                  [True, False, True, False, True, False, False, False])


def test_strict_tests_report_boundary_outside():
    boundary = [[0, 2], [4, 2], [2, 0], [2, 4], [0, 0], [4, 4], [1, 0]]
    assert on_polygon_boundary(boundary, SQUARE).all()
    assert not point_in_convex_polygon(boundary, SQUARE).any()
    assert not point_in_polygon_winding(boundary, SQUARE).any()


def test_on_polygon_boundary_tolerates_closing_vertex():
    closed = np.concatenate([SQUARE, SQUARE[:1]])
    np.testing.assert_array_equal(on_polygon_boundary([[2, 0], [2, 2]], closed), [True, False])


@pytest.mark.parametrize("test", ALL_TESTS)
def test_point_tests_degenerate_polygons_give_outside(test):
    for vertices in ([], [[1, 1]], [[0, 0], [3, 3]], [[0, 0], [1, 1], [2, 2]]):
        assert not test([[1, 1], [0.5, 0.5], [5, 5]], vertices).any()


@pytest.mark.parametrize("test", ALL_TESTS)
def test_point_tests_no_points(test):
    assert test(np.zeros((0, 2)), SQUARE).shape == (0,)


@pytest.mark.parametrize("test", ALL_TESTS)
def test_point_tests_single_point(test):
    np.testing.assert_array_equal(test([2, 2], SQUARE), [True])


# ---------------------------------------------------------------------------------------------
# Properties: the three tests agree off the boundary; crossing = winding parity
# ---------------------------------------------------------------------------------------------
@settings(max_examples=examples(50), deadline=None)
@given(st.integers(3, 12), st.integers(0, 2 ** 31), st.booleans())
def test_point_tests_agree_on_random_convex_polygons(n, seed, integer):
    rng = np.random.default_rng(seed)
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    v = 10 * np.column_stack([np.cos(angles), np.sin(angles)])
    if integer:
        v = np.round(v)
    if not is_convex(v):
        return
    points = rng.uniform(-11, 11, (600, 2))
    points[300:] = np.round(points[300:])
    off = ~on_polygon_boundary(points, v)
    convex = point_in_convex_polygon(points, v)
    assert np.array_equal(convex[off], point_in_polygon_winding(points, v)[off])
    assert np.array_equal(convex[off], point_in_polygon_crossings(points, v)[off])


@settings(max_examples=examples(50), deadline=None)
@given(st.integers(3, 10), st.integers(0, 2 ** 31))
def test_crossing_parity_equals_winding_parity_self_intersecting(n, seed):
    rng = np.random.default_rng(seed)
    v = np.round(rng.uniform(-10, 10, (n, 2)))
    points = rng.uniform(-11, 11, (400, 2))
    off = ~on_polygon_boundary(points, v)
    np.testing.assert_array_equal((crossing_count(points, v) % 2 == 1)[off],
                                  point_in_polygon_winding(points, v, "evenodd")[off])


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(3, 10), st.integers(0, 2 ** 31))
def test_crossing_half_open_partition_of_fan(n, seed):
    # Triangles of a fan share edges: the half-open rule gives every point to exactly one.
    rng = np.random.default_rng(seed)
    angles = np.sort(rng.choice(np.arange(64), n, replace=False)) * 2 * np.pi / 64
    v = np.round(8 * np.column_stack([np.cos(angles), np.sin(angles)]))
    v, _ = distinct_vertices(v)
    assume(is_convex(v))                        # rounding can make a vertex re-entrant
    grid = np.stack(np.meshgrid(np.arange(-9, 10), np.arange(-9, 10)), -1).reshape(-1, 2)
    owners = sum(point_in_polygon_crossings(grid, [v[0], v[i], v[i + 1]]).astype(int)
                 for i in range(1, len(v) - 1))
    assert owners.max() <= 1
    np.testing.assert_array_equal(owners == 1, point_in_polygon_crossings(grid, v))


def test_point_tests_many_points_chunked():
    rng = np.random.default_rng(3)
    points = rng.uniform(-1, 5, (300_000, 2))       # above one chunk of points x edges
    inside = point_in_polygon_crossings(points, SQUARE)
    np.testing.assert_array_equal(inside, np.all((points >= 0) & (points < 4), axis=1))
    np.testing.assert_array_equal(point_in_polygon_winding(points, SQUARE),
                                  np.all((points > 0) & (points < 4), axis=1))


# ---------------------------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("test", ALL_TESTS + (crossing_count, winding_number, on_polygon_boundary))
def test_point_tests_bad_input(test):
    with pytest.raises(InvalidInputError, match="points"):
        test([[np.nan, 0]], SQUARE)
    with pytest.raises(InvalidInputError, match="points"):
        test([[1, 2, 3]], SQUARE)
    with pytest.raises(InvalidInputError, match="vertices"):
        test([[0, 0]], [[0, 0], [1, np.inf], [1, 1]])
    with pytest.raises(InvalidInputError, match="vertices"):
        test([[0, 0]], [[0, 0, 0], [1, 1, 1], [1, 0, 0]])
    with pytest.raises(InvalidInputError, match="vertices"):
        test([[0, 0]], [["a", "b"], [1, 1], [1, 0]])
    with pytest.raises(InvalidInputError, match=r"2\*\*52"):
        test([[0, 0]], [[0, 0], [1e17, 0], [0, 1]])
    with pytest.raises(InvalidInputError, match=r"2\*\*52"):
        test([[1e300, 0]], SQUARE)


@pytest.mark.parametrize("function", (vertex_turns, polygon_orientation, is_convex,
                                      reentrant_vertices))
def test_orientation_functions_bad_input(function):
    with pytest.raises(InvalidInputError, match="vertices"):
        function([[0, 0], [1, np.nan], [1, 1]])
    with pytest.raises(InvalidInputError, match="vertices"):
        function([0, 1, 2])


def test_huge_but_allowed_coordinates_exact():
    big = 2.0 ** 40
    square = SQUARE * big
    points = [[2 * big, 2 * big], [0, 2 * big], [4 * big, 2 * big], [5 * big, 0]]
    np.testing.assert_array_equal(point_in_polygon_crossings(points, square),
                                  [True, True, False, False])
    np.testing.assert_array_equal(point_in_polygon_winding(points, square),
                                  [True, False, False, False])
    np.testing.assert_array_equal(on_polygon_boundary(points, square), [False, True, True, False])
