"""FILL-05: scan-line polygon fill (edge table SI, active edge list LCA, parity, half-open)."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.raster.point_in_polygon import point_in_polygon_crossings
from reference_impl.raster.scanline_fill import (
    MAX_CROSSINGS,
    MAX_PIXELS,
    EdgeEntry,
    edge_table,
    polygon,
    polygon_simple,
)
from tests.properties import examples
from tests.reference_impl.raster.pixels import pixel_mask, same_pixels

FILLS = (polygon, polygon_simple)


def random_vertices(rng, n, size, integer):
    v = rng.uniform(-0.2 * size, 1.2 * size, (n, 2))
    return np.round(v) if integer else v


# ---------------------------------------------------------------------------------------------
# The edge table SI and the course's edge A-B
# ---------------------------------------------------------------------------------------------
def test_edge_table_course_edge_ab():
    # The course: edge A-B has ymax = 10, xmin = 1, dx/dy = 3/6, so A = (x 1, y 4), B = (4, 10).
    table = edge_table([4, 10, 10], [1, 4, 0])
    assert table[4][0] == EdgeEntry(ymax=10.0, xmin=1.0, dxdy=0.5, ymin=4.0, dx=3.0, dy=6.0)
    assert table[4][0].x_at(7) == 2.5


def test_edge_table_leaves_out_horizontal_edges():
    table = edge_table([0, 0, 4, 4], [0, 4, 4, 0])            # a square: two horizontal edges
    assert list(table) == [0] and len(table[0]) == 2
    assert sorted(entry.xmin for entry in table[0]) == [0.0, 4.0]


def test_edge_table_xmin_is_x_of_lower_end():
    (entry,) = edge_table([0, 6, 6.5], [8, 2, 8])[0][:1]       # edge from (r 0, c 8) down-left
    assert (entry.ymax, entry.xmin, entry.dxdy) == (6.0, 8.0, -1.0)


def test_edge_table_first_row_clips_and_fractional_ymin():
    table = edge_table([-3.5, 2.25, 5], [0, 4, 1], first_row=0)
    assert sorted(table) == [0, 3]                            # y = 2.25 enters at line 3


def test_edge_table_skips_edges_between_scan_lines():
    assert edge_table([0.2, 0.7, 0.7], [0, 1, 2]) == {}


# ---------------------------------------------------------------------------------------------
# Literal fills and the boundary rule
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fill", FILLS)
def test_polygon_square_half_open(fill):
    # Integer square 1..4: the centres on its top and left edges are filled, bottom and right not.
    expected = np.zeros((6, 6), int)
    expected[1:4, 1:4] = 1
    np.testing.assert_array_equal(pixel_mask(*fill([1, 1, 4, 4], [1, 4, 4, 1]), (6, 6)), expected)


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_skimage_docstring_triangle(fill):
    # skimage.draw.polygon's example. skimage also fills (1, 1), (2, 7), (4, 6), (6, 5)
    # and (8, 4): centres on the boundary (top vertex, right edge, bottom vertex) that the
    # half-open rule leaves. E.g. (4, 6): the right edge (2, 7)-(8, 4) is at col 7 - 2/2 = 6.
    expected = np.array([[0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                         [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                         [0, 0, 1, 1, 1, 1, 1, 0, 0, 0],
                         [0, 0, 1, 1, 1, 1, 1, 0, 0, 0],
                         [0, 0, 0, 1, 1, 1, 0, 0, 0, 0],
                         [0, 0, 0, 1, 1, 1, 0, 0, 0, 0],
                         [0, 0, 0, 0, 1, 0, 0, 0, 0, 0],
                         [0, 0, 0, 0, 1, 0, 0, 0, 0, 0],
                         [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                         [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]])
    np.testing.assert_array_equal(pixel_mask(*fill([1, 2, 8], [1, 7, 4]), (10, 10)), expected)


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_concave_parity_spans(fill):
    # A U shape: two spans on the rows crossing both arms (four intersections, P1P2 and P3P4).
    rows, cols = [0, 0, 5, 5, 2, 2, 5, 5], [0, 6, 6, 4, 4, 2, 2, 0]
    expected = np.array([[1, 1, 1, 1, 1, 1, 0],
                         [1, 1, 1, 1, 1, 1, 0],
                         [1, 1, 0, 0, 1, 1, 0],
                         [1, 1, 0, 0, 1, 1, 0],
                         [1, 1, 0, 0, 1, 1, 0],
                         [0, 0, 0, 0, 0, 0, 0]])
    np.testing.assert_array_equal(pixel_mask(*fill(rows, cols), (6, 7)), expected)


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_self_intersecting_parity_hole(fill):
    # A pentagram: the centre is wound twice, so the parity rule leaves it empty.
    angles = np.pi / 2 + np.arange(5) * 4 * np.pi / 5
    rows, cols = 10 - 9.5 * np.sin(angles), 10 + 9.5 * np.cos(angles)
    filled = pixel_mask(*fill(rows, cols), (21, 21))
    assert filled[10, 10] == 0 and filled[3, 10] == 1 and filled[8, 3] == 1


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_fractional_vertices(fill):
    rr, cc = fill([0.5, 0.5, 2.5], [0.5, 3.5, 0.5])
    assert list(zip(rr.tolist(), cc.tolist())) == [(1, 1), (1, 2), (2, 1)]


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_degenerate_gives_nothing(fill):
    for rows, cols in (([], []), ([1], [1]), ([0, 5], [0, 5]), ([0, 2, 4], [0, 2, 4]),
                       ([3, 3, 3, 3], [0, 2, 5, 1])):
        rr, cc = fill(rows, cols)
        assert rr.size == 0 and cc.size == 0 and rr.dtype == np.intp


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_output_dtype_and_order(fill):
    rr, cc = fill([0, 0, 3, 3], [0, 3, 3, 0])
    assert rr.dtype == np.intp and cc.dtype == np.intp
    assert np.all(np.diff(rr * 100 + cc) > 0)                 # row by row, left to right


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_clipped_to_shape(fill):
    rr, cc = fill([-5, -5, 20, 20], [-5, 20, 20, -5], shape=(4, 3))
    np.testing.assert_array_equal(pixel_mask(rr, cc, (4, 3)), np.ones((4, 3), int))
    rr, cc = fill([-5, -5, 20, 20], [-5, 20, 20, -5], shape=(4, 3, 3))   # colour image shape
    assert rr.size == 12


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_negative_pixels_dropped_without_shape(fill):
    rr, cc = fill([-3, -3, 2, 2], [-3, 2, 2, -3])
    assert rr.min() == 0 and cc.min() == 0
    assert rr.size == 4


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_outside_shape_is_empty(fill):
    assert fill([10, 10, 12], [10, 12, 10], shape=(5, 5))[0].size == 0
    assert fill([1, 1, 3], [1, 3, 1], shape=(0, 5))[0].size == 0


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_huge_coordinates_clipped(fill):
    # Vertices 1e15 away; the hypotenuse r + c = 7.5 crosses the 8 x 8 image.
    big = 1e15
    rr, cc = fill([-big, -big, big + 7.5], [-big, big + 7.5, -big], shape=(8, 8))
    expected = (np.add.outer(np.arange(8), np.arange(8)) < 7.5).astype(int)
    np.testing.assert_array_equal(pixel_mask(rr, cc, (8, 8)), expected)


@pytest.mark.parametrize("fill", FILLS)
def test_polygon_huge_without_shape_is_refused(fill):
    with pytest.raises(InvalidInputError, match="MAX_PIXELS"):
        fill([0, 0, 1e6], [0, 1e6, 0])
    with pytest.raises(InvalidInputError, match="MAX_PIXELS"):
        fill([0, 0, 1e6], [0, 1e6, 0], shape=(10 ** 6, 10 ** 6))
    side = int(np.sqrt(MAX_PIXELS))                           # a bounding box at the limit
    rr, cc = fill([0, side, side], [0, side, side - 100])     # a thin sliver inside it
    assert 0 < rr.size < 60 * side


def test_polygon_too_many_crossings_is_refused():
    # A zigzag of 2**15 + 2 vertices spanning 2**11 rows: ~2**26 crossings in a small box.
    n = 2 ** 15
    cols = np.concatenate([np.arange(n) * (2000 / n), [2000, 0]])
    rows = np.concatenate([np.where(np.arange(n) % 2, 2048.0, 0.0), [3000, 3000]])
    assert len(rows) * 2048 > MAX_CROSSINGS
    with pytest.raises(InvalidInputError, match="MAX_CROSSINGS"):
        polygon(rows, cols, shape=(3000, 2001))


# ---------------------------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fill", FILLS)
def test_polygon_bad_input(fill):
    with pytest.raises(InvalidInputError, match="rows"):
        fill([0, np.nan, 3], [0, 1, 2])
    with pytest.raises(InvalidInputError, match="cols"):
        fill([0, 1, 3], [0, np.inf, 2])
    with pytest.raises(InvalidInputError, match="same length"):
        fill([0, 1, 3], [0, 1])
    with pytest.raises(InvalidInputError, match="1-D"):
        fill([[0, 1, 3]], [[0, 1, 2]])
    with pytest.raises(InvalidInputError, match="rows"):
        fill(["a", "b", "c"], [0, 1, 2])
    with pytest.raises(InvalidInputError, match=r"2\*\*52"):
        fill([0, 1e17, 3], [0, 1, 2], shape=(4, 4))
    with pytest.raises(InvalidInputError, match="shape"):
        fill([0, 1, 3], [0, 1, 2], shape=(4,))
    with pytest.raises(InvalidInputError, match="shape"):
        fill([0, 1, 3], [0, 1, 2], shape=(4, -1))
    with pytest.raises(InvalidInputError, match="shape"):
        fill([0, 1, 3], [0, 1, 2], shape=(4, 2.5))
    with pytest.raises(InvalidInputError, match="shape"):
        fill([0, 1, 3], [0, 1, 2], shape=5)


# ---------------------------------------------------------------------------------------------
# Properties
# ---------------------------------------------------------------------------------------------
@settings(max_examples=examples(80), deadline=None)
@given(st.integers(3, 14), st.integers(0, 2 ** 31), st.booleans(), st.booleans())
def test_polygon_simple_and_vectorised_identical(n, seed, integer, clip):
    rng = np.random.default_rng(seed)
    v = random_vertices(rng, n, 40, integer)
    shape = (30, 35) if clip else None
    assert same_pixels(polygon(v[:, 0], v[:, 1], shape), polygon_simple(v[:, 0], v[:, 1], shape))


@settings(max_examples=examples(60), deadline=None)
@given(st.integers(3, 14), st.integers(0, 2 ** 31), st.booleans())
def test_polygon_equals_crossing_test_on_pixel_centres(n, seed, integer):
    rng = np.random.default_rng(seed)
    v = random_vertices(rng, n, 30, integer)
    rr, cc = np.mgrid[:40, :40]
    inside = point_in_polygon_crossings(np.column_stack([cc.ravel(), rr.ravel()]), v[:, ::-1])
    filled = pixel_mask(*polygon(v[:, 0], v[:, 1], (40, 40)), (40, 40))
    np.testing.assert_array_equal(filled.ravel(), inside.astype(int))


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(4, 12), st.integers(0, 2 ** 31), st.booleans())
def test_polygon_shared_edges_partition(n, seed, integer):
    # A fan of triangles around an interior point: no pixel twice, none lost.
    rng = np.random.default_rng(seed)
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    ring = 15 + rng.uniform(4, 14, n)[:, None] * np.column_stack([np.sin(angles), np.cos(angles)])
    centre = np.array([15.0, 15.0]) + rng.uniform(-1, 1, 2)
    if integer:
        ring, centre = np.round(ring), np.round(centre)
    a, b = ring - centre, np.roll(ring, -1, axis=0) - centre
    turns = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    assume(np.all(turns > 0) or np.all(turns < 0))          # the fan covers the ring once
    counts = np.zeros((32, 32), int)
    for i in range(n):
        tri = np.array([centre, ring[i], ring[(i + 1) % n]])
        counts += pixel_mask(*polygon(tri[:, 0], tri[:, 1], (32, 32)), (32, 32))
    whole = pixel_mask(*polygon(ring[:, 0], ring[:, 1], (32, 32)), (32, 32))
    np.testing.assert_array_equal(counts, whole)


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(3, 10), st.integers(0, 2 ** 31), st.integers(0, 20), st.integers(0, 20))
def test_polygon_integer_translation(n, seed, dr, dc):
    rng = np.random.default_rng(seed)
    v = np.round(rng.uniform(0, 30, (n, 2)) * 4) / 4            # quarter pixels: exact shifts
    rr, cc = polygon(v[:, 0], v[:, 1])
    moved = polygon(v[:, 0] + dr, v[:, 1] + dc)
    assert same_pixels((rr + dr, cc + dc), moved)


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(3, 10), st.integers(0, 2 ** 31))
def test_polygon_vertex_order_and_start_irrelevant(n, seed):
    rng = np.random.default_rng(seed)
    v = random_vertices(rng, n, 30, bool(seed % 2))
    reference = polygon(v[:, 0], v[:, 1])
    k = int(rng.integers(n))
    assert same_pixels(reference, polygon(v[::-1, 0], v[::-1, 1]))
    assert same_pixels(reference, polygon(np.roll(v[:, 0], k), np.roll(v[:, 1], k)))


def test_polygon_closing_vertex_repeated_is_the_same():
    rows, cols = [1, 2, 8], [1, 7, 4]
    assert same_pixels(polygon(rows, cols), polygon(rows + rows[:1], cols + cols[:1]))


# ---------------------------------------------------------------------------------------------
# Against skimage on a few polygons (the conformance case does hundreds)
# ---------------------------------------------------------------------------------------------
def test_polygon_matches_skimage_off_the_boundary():
    draw = pytest.importorskip("skimage.draw")
    from conformance.rules.fill import OFF_BOUNDARY, boundary_rule
    rng = np.random.default_rng(11)
    for integer in (False, True):
        for _ in range(20):
            v = random_vertices(rng, int(rng.integers(3, 9)), 30, integer)
            ours = pixel_mask(*polygon(v[:, 0], v[:, 1], (32, 32)), (32, 32))
            theirs = pixel_mask(*draw.polygon(v[:, 0], v[:, 1], shape=(32, 32)), (32, 32))
            r, c = np.nonzero(ours != theirs)
            assert np.all(boundary_rule(np.column_stack([c, r]), v[:, ::-1]) != OFF_BOUNDARY)
            assert np.all(theirs[r, c] == 1)        # only skimage's closed boundary is extra


def test_skimage_polygon_fills_the_closed_polygon():
    # The oracle fact the FILL-05 case relies on (skimage 0.26, _shared/geometry.pyx): pixel
    # centres on edges and vertices are filled, so an integer square 1..4 gives 4 x 4 pixels
    # where the half-open rule gives 3 x 3.
    draw = pytest.importorskip("skimage.draw")
    assert draw.polygon([1, 1, 4, 4], [1, 4, 4, 1])[0].size == 16
    assert polygon([1, 1, 4, 4], [1, 4, 4, 1])[0].size == 9


@settings(max_examples=examples(60), deadline=None)
@given(st.integers(3, 10), st.integers(0, 2 ** 31))
def test_polygon_boundary_rule_is_inside_test_just_below_right(n, seed):
    # The documented rule: (r, c) is filled when (r + e, c + e') is inside, 0 < e << e'.
    # Integer vertices within 40: an edge misses a centre on its row by at least 1/40, slopes
    # stay within 40, so e' = 1e-4 and e = 1e-8 stand in for the infinitesimals.
    rng = np.random.default_rng(seed)
    v = np.round(rng.uniform(0, 40, (n, 2)))
    rr, cc = np.mgrid[:42, :42]
    shifted = np.column_stack([cc.ravel() + 1e-4, rr.ravel() + 1e-8])
    inside = point_in_polygon_crossings(shifted, v[:, ::-1])
    filled = pixel_mask(*polygon(v[:, 0], v[:, 1], (42, 42)), (42, 42))
    np.testing.assert_array_equal(filled.ravel(), inside.astype(int))


def test_edge_table_first_row_bad_input():
    for first_row in ("a", np.nan, 1.5):
        with pytest.raises(InvalidInputError, match="first_row"):
            edge_table([0, 3, 3], [0, 1, 2], first_row)
