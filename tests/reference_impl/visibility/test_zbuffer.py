"""HSR-07: pixel-centre coverage, the top-left rule, perspective-correct depth, the depth test."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.raster.triangles import Edges
from reference_impl.visibility.zbuffer import (
    correct_weights,
    interpolate_depth,
    zbuffer,
    zbuffer_simple,
)
from tests.properties import examples


def _coverage(triangles, width, height):
    """Which triangle covers each pixel, for triangles at depth 1 (orthographic: w = 1)."""
    triangles = np.asarray(triangles, float)
    ones = np.ones(triangles.shape[:2])
    return zbuffer(triangles, ones, ones, width, height).triangle


def test_zbuffer_pixel_centres_literal():
    # Right triangle (0,0)-(4,0)-(0,4): centres (c+.5, r+.5) strictly inside have c + r + 1 < 4;
    # the hypotenuse passes through the centres with c + r = 3, a bottom-right edge: excluded.
    expected = np.array([[0, 0, 0, -1],
                         [0, 0, -1, -1],
                         [0, -1, -1, -1],
                         [-1, -1, -1, -1]])
    np.testing.assert_array_equal(_coverage([[[0, 0], [4, 0], [0, 4]]], 4, 4), expected)


def test_zbuffer_top_left_rule_left_edge_included():
    # The vertical edge x = 1.5 passes through the centres of column 1: it is the triangle's
    # left edge, so column 1 is covered; the right edge x = 3.5 leaves column 3 out.
    cover = _coverage([[[1.5, 0], [3.5, 0], [3.5, 4]], [[1.5, 0], [3.5, 4], [1.5, 4]]], 5, 4)
    np.testing.assert_array_equal(cover >= 0, np.array([[0, 1, 1, 0, 0]] * 4, bool))


def test_zbuffer_top_left_rule_top_edge_included():
    # The horizontal edge y = 1.5 through row 1's centres is the top edge: row 1 is covered,
    # the bottom edge y = 3.5 leaves row 3 out.
    cover = _coverage([[[0, 1.5], [4, 1.5], [4, 3.5]], [[0, 1.5], [4, 3.5], [0, 3.5]]], 4, 5)
    np.testing.assert_array_equal((cover >= 0).any(axis=1), [False, True, True, False, False])


def test_zbuffer_shared_edge_covered_exactly_once():
    # A quad split along a diagonal through pixel centres: each centre belongs to one triangle.
    quad = [[[0.5, 0.5], [6.5, 0.5], [6.5, 6.5]], [[0.5, 0.5], [6.5, 6.5], [0.5, 6.5]]]
    edges = Edges.of(np.asarray(quad))
    rows, cols = np.mgrid[0:8, 0:8]
    counts = sum(edges.covers(np.full(64, t), cols.ravel() + 0.5, rows.ravel() + 0.5)[1]
                 for t in range(2))
    assert set(np.unique(counts)) == {0, 1}
    assert counts.reshape(8, 8)[1:6, 1:6].min() == 1


# lit_spot's floor on screen (200 x 150): two triangles sharing the diagonal from the first
# corner to (308.92..., 200.35...), which passes (mathematically) through pixel centres. Measured
# from opposite ends, both edge functions rounded below 0 at 19 of those centres: a crack.
LIT_SPOT_FLOOR = np.array([[[26.594857900818056, 30.95691474049083],
                            [-108.92232751305633, 200.3533965078338],
                            [308.9223275130563, 200.3533965078338]],
                           [[26.594857900818056, 30.95691474049083],
                            [308.9223275130563, 200.3533965078338],
                            [173.40514209918194, 30.95691474049083]]])


def _cover_counts(screen, width, height):
    """How many triangles cover each pixel centre (top-left rule, no depth test)."""
    edges = Edges.of(np.asarray(screen, float))
    rows, cols = (g.ravel() for g in np.mgrid[0:height, 0:width])
    return sum(edges.covers(np.full(rows.size, t), cols + 0.5, rows + 0.5)[1].astype(int)
               for t in range(len(screen))).reshape(height, width)


def test_zbuffer_shared_edge_watertight_lit_spot_floor():
    counts = _cover_counts(LIT_SPOT_FLOOR, 200, 150)
    assert counts.max() == 1
    # Inside the (convex) quad, away from its four outer edges (which the top-left rule of one
    # triangle decides), every centre is covered: the outer edges are edges 0 and 2 of the first
    # triangle and 0 and 1 of the second (edge 1 of the first and 2 of the second: the diagonal).
    rows, cols = (g.ravel() for g in np.mgrid[0:150, 0:200])
    values = [Edges.of(LIT_SPOT_FLOOR[t:t + 1]).covers(np.zeros(rows.size, int), cols + 0.5,
                                                       rows + 0.5)[0] for t in range(2)]
    inside = ((values[0][:, [0, 2]] > 1e-6).all(axis=1)
              & (values[1][:, [0, 1]] > 1e-6).all(axis=1)).reshape(150, 200)
    assert inside.sum() > 10_000 and (counts[inside] == 1).all()
    ones = np.ones((2, 3))
    for function in (zbuffer, zbuffer_simple):
        cover = function(LIT_SPOT_FLOOR, ones, ones, 200, 150).triangle
        np.testing.assert_array_equal(cover >= 0, counts == 1)


def _exact_side(a, b, p):
    """The exact sign and size of the cross product (b - a) x (p - a), in rationals."""
    from fractions import Fraction as F
    (ax, ay), (bx, by), (px, py) = ((F(float(x)), F(float(y))) for x, y in (a, b, p))
    cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    return (cross > 0) - (cross < 0), abs(cross)


def _in_closed(triangle, p) -> bool:
    """Whether p lies inside triangle or on its boundary, exactly."""
    orientation = _exact_side(*triangle)[0]
    return all(_exact_side(s, t, p)[0] in (0, orientation)
               for s, t in zip(triangle, np.roll(triangle, -1, axis=0)))


@settings(max_examples=examples(80), deadline=None)
@given(st.integers(2, 13), st.integers(2, 13),
       st.tuples(st.integers(-3, 3), st.integers(-3, 3)).filter(lambda d: d != (0, 0)),
       st.floats(-4, -0.05), st.floats(0.05, 4),
       st.tuples(*[st.floats(-3, 19, allow_nan=False)] * 4))
def test_zbuffer_shared_edge_covered_exactly_once_property(col, row, direction, u, v, others):
    # The shared edge A-B lies (before rounding) on a line through pixel centres, centre + n d;
    # its ends are rounded floats, so those centres sit within rounding of the edge, where two
    # evaluations from opposite ends could disagree. The other corners lie on either side.
    centre, d = np.array([col + 0.5, row + 0.5]), np.array(direction, float)
    a, b = centre + u * d, centre + v * d
    c, e = np.array(others[:2]), np.array(others[2:])
    (side_c, area_c), (side_e, area_e) = _exact_side(a, b, c), _exact_side(a, b, e)
    assume(side_c * side_e < 0 and min(area_c, area_e) > 0.5)
    screen = np.array([[a, b, c], [b, a, e]])
    counts = _cover_counts(screen, 16, 16)
    assert counts.max() <= 1
    # Every centre of the union is covered once, except within rounding of the four outer
    # edges, which one triangle's top-left rule decides alone.
    for r, q in zip(*np.nonzero(counts == 0)):
        p = (q + 0.5, r + 0.5)
        near_outer = min(_exact_side(s, t, p)[1] for s, t in ((b, c), (c, a), (a, e), (e, b)))
        assert near_outer < 1e-9 or not (_in_closed(screen[0], p) or _in_closed(screen[1], p))
    ones = np.ones((2, 3))
    cover = zbuffer(screen, ones, ones, 16, 16).triangle
    np.testing.assert_array_equal(cover >= 0, counts == 1)
    np.testing.assert_array_equal(zbuffer_simple(screen, ones, ones, 16, 16).triangle, cover)


def test_zbuffer_winding_does_not_matter():
    a = _coverage([[[0.3, 0.2], [5.1, 1.7], [2.2, 4.9]]], 6, 6)
    b = _coverage([[[0.3, 0.2], [2.2, 4.9], [5.1, 1.7]]], 6, 6)
    np.testing.assert_array_equal(a, b)


def test_zbuffer_degenerate_triangle_covers_nothing():
    assert (_coverage([[[0, 0], [4, 4], [2, 2]]], 5, 5) == -1).all()
    assert (_coverage([[[1, 1], [1, 1], [1, 1]]], 5, 5) == -1).all()


def test_zbuffer_offscreen_and_huge_triangles_are_clipped_to_the_image():
    cover = _coverage([[[-1e6, -1e6], [1e6, -1e6], [0, 1e6]]], 8, 8)
    assert (cover == 0).all()
    assert (_coverage([[[-50, -50], [-40, -50], [-45, -40]]], 8, 8) == -1).all()


def test_zbuffer_nearest_wins_and_first_wins_ties():
    square = [[0, 0], [4, 0], [4, 4]], [[0, 0], [4, 4], [0, 4]]
    screen = np.array([square[0], square[1], square[0], square[1]], float)
    inv_w = np.ones((4, 3))
    depth = np.array([[2.0] * 3, [2.0] * 3, [1.0] * 3, [2.0] * 3])
    buffers = zbuffer(screen, inv_w, depth, 4, 4)
    lower_right = np.triu(np.ones((4, 4), bool), 1) | np.eye(4, dtype=bool)
    assert set(buffers.triangle[~lower_right].ravel()) == {1}     # tie with 3: the first drawn
    assert set(buffers.triangle[np.triu(np.ones((4, 4), bool), 1)].ravel()) == {2}
    assert np.isinf(zbuffer(screen[:0], inv_w[:0], depth[:0], 4, 4).depth).all()


def test_zbuffer_perspective_correct_depth():
    # Corners at eye depths 1 and 3 (w = depth for a perspective): at the screen midpoint of the
    # edge the true depth is the harmonic mean 2 / (1/1 + 1/3) = 1.5, not the affine 2.
    screen = np.array([[[0, 0], [8, 0], [0, 8]]], float)
    depth_w = np.array([[1.0, 3.0, 1.0]])
    buffers = zbuffer(screen, 1.0 / depth_w, np.ones((1, 3)), 8, 8)
    edge_depth = buffers.depth[0, :7]
    x = np.arange(7) + 0.5
    t = x / 8
    np.testing.assert_allclose(edge_depth, 1.0 / ((1 - t) + t / 3), rtol=1e-12, atol=0)
    np.testing.assert_allclose(buffers.weights.sum(axis=2)[buffers.triangle >= 0], 1.0)


triangles = st.lists(st.tuples(*[st.floats(-4, 20, allow_nan=False)] * 6), min_size=1,
                     max_size=12)


@settings(max_examples=examples(60), deadline=None)
@given(triangles, st.integers(0, 2 ** 31))
def test_zbuffer_vectorised_equals_simple(corners, seed):
    screen = np.array(corners, float).reshape(-1, 3, 2)
    # Snap some corners to the half-pixel grid, where the top-left rule decides.
    screen = np.where(np.random.default_rng(seed).random(screen.shape) < 0.3,
                      np.round(screen * 2) / 2, screen)
    rng = np.random.default_rng(seed)
    inv_w = rng.uniform(0.2, 2.0, (len(screen), 3))
    depth_over_w = rng.uniform(1.0, 4.0, (len(screen), 3)) * inv_w
    a = zbuffer_simple(screen, inv_w, depth_over_w, 16, 12)
    b = zbuffer(screen, inv_w, depth_over_w, 16, 12)
    np.testing.assert_array_equal(a.triangle, b.triangle)
    np.testing.assert_array_equal(a.depth, b.depth)
    np.testing.assert_allclose(a.weights, b.weights, rtol=0, atol=1e-12)


def test_zbuffer_chunks_give_the_same_result(monkeypatch):
    import reference_impl.raster.triangles as module
    rng = np.random.default_rng(3)
    screen = rng.uniform(-2, 34, (200, 3, 2))
    inv_w = rng.uniform(0.5, 1.5, (200, 3))
    whole = zbuffer(screen, inv_w, inv_w * 2, 32, 32)
    monkeypatch.setattr(module, "FRAGMENTS_PER_CHUNK", 97)
    chunked = zbuffer(screen, inv_w, inv_w * 2, 32, 32)
    np.testing.assert_array_equal(whole.triangle, chunked.triangle)
    np.testing.assert_array_equal(whole.depth, chunked.depth)


@pytest.mark.parametrize("spans", [1, 5, 64])
def test_zbuffer_blocks_of_spans_give_the_same_result(monkeypatch, spans):
    # Large triangles (boxes of up to 30 rows) cut into blocks of a few spans: the same
    # buffers, and the fragments still in drawing order.
    import reference_impl.raster.triangles as module
    rng = np.random.default_rng(11)
    screen = rng.uniform(-2, 34, (40, 3, 2))
    inv_w = rng.uniform(0.5, 1.5, (40, 3))
    simple = zbuffer_simple(screen, inv_w, inv_w * 2, 32, 32)
    monkeypatch.setattr(module, "SPANS_PER_BLOCK", spans)
    blocked = zbuffer(screen, inv_w, inv_w * 2, 32, 32)
    np.testing.assert_array_equal(simple.triangle, blocked.triangle)
    np.testing.assert_array_equal(simple.depth, blocked.depth)
    # every centre each triangle covers, triangle after triangle
    rows, cols = (grid.ravel() for grid in np.mgrid[0:32, 0:32])
    edges = Edges.of(screen)
    covered = [np.flatnonzero(edges.covers(np.full(len(rows), t), cols + 0.5, rows + 0.5)[1])
               for t in range(len(screen))]
    pixel, triangle, _ = module.fragments(screen, 32, 32)
    np.testing.assert_array_equal(triangle, np.repeat(np.arange(len(screen)),
                                                      [len(c) for c in covered]))
    np.testing.assert_array_equal(pixel, np.concatenate(covered))


@pytest.mark.parametrize("function", [zbuffer, zbuffer_simple])
def test_zbuffer_empty_input(function):
    buffers = function(np.zeros((0, 3, 2)), np.zeros((0, 3)), np.zeros((0, 3)), 3, 2)
    assert buffers.depth.shape == (2, 3) and (buffers.triangle == -1).all()


def test_interpolate_depth_and_correct_weights_equal_the_sums_bit_for_bit():
    # Column arithmetic in place of sum(axis=-1): the same terms in the same order.
    rng = np.random.default_rng(5)
    lam, inv_w, dw = rng.random((3, 1000, 3)) * 10.0 ** rng.integers(-6, 6, (3, 1000, 3))
    np.testing.assert_array_equal(interpolate_depth(lam, inv_w, dw),
                                  (lam * dw).sum(axis=-1) / (lam * inv_w).sum(axis=-1))
    scaled = lam * inv_w
    np.testing.assert_array_equal(correct_weights(lam, inv_w),
                                  scaled / scaled.sum(axis=-1, keepdims=True))
    # one triangle's corners against many fragments: broadcast as numpy would
    np.testing.assert_array_equal(correct_weights(lam, inv_w[0]),
                                  correct_weights(lam, np.broadcast_to(inv_w[0], lam.shape)))
    assert interpolate_depth(lam[0], inv_w[0], dw[0]) == interpolate_depth(lam, inv_w, dw)[0]


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(0, 2 ** 31), st.integers(1, 300))
def test_zbuffer_ties_across_chunks_equal_simple(seed, chunk):
    # Coincident copies of triangles at equal depths, cut into chunks of any size: the first
    # drawn keeps every tied pixel, as in zbuffer_simple.
    import reference_impl.raster.triangles as module
    rng = np.random.default_rng(seed)
    base = np.round(rng.uniform(-2, 14, (4, 3, 2)) * 2) / 2
    screen = np.concatenate([base, base[::-1], base])
    depth = np.repeat(rng.choice([1.0, 2.0], (len(screen), 1)), 3, axis=1)
    ones = np.ones((len(screen), 3))
    simple = zbuffer_simple(screen, ones, depth, 12, 12)
    original = module.FRAGMENTS_PER_CHUNK
    try:
        module.FRAGMENTS_PER_CHUNK = chunk
        vectorised = zbuffer(screen, ones, depth, 12, 12)
    finally:
        module.FRAGMENTS_PER_CHUNK = original
    np.testing.assert_array_equal(vectorised.triangle, simple.triangle)
    np.testing.assert_array_equal(vectorised.depth, simple.depth)
    np.testing.assert_array_equal(vectorised.weights, simple.weights)


def _tiny_and_large(rng, count):
    """Triangles of every size, from under a pixel to the image, corners often on half-pixels."""
    centres = rng.uniform(-1, 13, (count, 1, 2))
    sizes = rng.choice([0.6, 1.5, 3.0, 5.0, 8.0, 20.0], (count, 1, 1))
    screen = centres + rng.uniform(-1, 1, (count, 3, 2)) * sizes
    return np.where(rng.random(screen.shape) < 0.4, np.round(screen * 2) / 2, screen)


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(0, 2 ** 31), st.booleans())
def test_zbuffer_small_and_large_triangles_equal_simple(seed, masked):
    # Small triangles are rasterised apart from large ones (their boxes tested whole), so their
    # fragments meet the large ones' out of drawing order: coincident copies at equal depths,
    # and a CLIP-06 mask, must still leave what the course's one-at-a-time loop leaves.
    rng = np.random.default_rng(seed)
    base = _tiny_and_large(rng, 12)
    screen = np.concatenate([base, base[::-1], base[:4]])
    depth = np.repeat(rng.choice([1.0, 2.0], (len(screen), 1)), 3, axis=1)
    inv_w = rng.uniform(0.5, 1.5, (len(screen), 3)) if rng.random() < 0.5 else np.ones_like(depth)
    mask = rng.random((12, 14)) < 0.7 if masked else None
    simple = zbuffer_simple(screen, inv_w, depth * inv_w, 14, 12, mask)
    vectorised = zbuffer(screen, inv_w, depth * inv_w, 14, 12, mask)
    np.testing.assert_array_equal(vectorised.triangle, simple.triangle)
    np.testing.assert_array_equal(vectorised.depth, simple.depth)
    np.testing.assert_array_equal(vectorised.weights, simple.weights)


@pytest.mark.parametrize("large_first", [True, False])
def test_zbuffer_tie_between_small_and_large_triangle_goes_to_the_first_drawn(large_first):
    # A 3-pixel triangle (its 3 x 3 box tested whole) on a 15-pixel one (6 x 6: by spans) at
    # the same depth: the three pixels they share go to the one drawn first.
    large, small = [[0, 0], [6, 0], [0, 6]], [[0, 0], [3, 0], [0, 3]]
    screen = np.array([large, small] if large_first else [small, large], float)
    ones = np.ones((2, 3))
    triangle = zbuffer(screen, ones, ones, 6, 6).triangle
    assert triangle[0, 0] == 0 and triangle[0, 1] == 0 and triangle[1, 0] == 0
    assert (triangle == 0).sum() == (15 if large_first else 3)


def test_zbuffer_degenerate_small_triangle_among_live_ones_equals_simple():
    # A zero-area triangle in a group of small boxes is dropped from its chunk, the others kept.
    screen = np.array([[[0.2, 0.2], [2.8, 0.4], [0.4, 2.7]], [[1, 1], [2, 2], [3, 3]],
                       [[1.1, 0.3], [3.9, 0.2], [3.7, 2.9]]], float)
    ones = np.ones((3, 3))
    a, b = zbuffer(screen, ones, ones * 2, 5, 4), zbuffer_simple(screen, ones, ones * 2, 5, 4)
    np.testing.assert_array_equal(a.triangle, b.triangle)
    assert 0 in a.triangle and 2 in a.triangle and 1 not in a.triangle


@pytest.mark.parametrize("projection", ["perspective", "parallel", "general"])
def test_zbuffer_depth_forms_equal_simple(projection):
    # A perspective projection's d/w is exactly 1 and a parallel one's 1/w is 1: the Z-buffer
    # then hands one value a corner along with each fragment; the buffers stay the course's.
    rng = np.random.default_rng(5)
    screen = _tiny_and_large(rng, 40)
    values = rng.uniform(0.5, 1.5, (len(screen), 3))
    ones = np.ones_like(values)
    inv_w, depth_over_w = {"perspective": (values, ones), "parallel": (ones, values),
                           "general": (values, values[::-1] * 2)}[projection]
    simple = zbuffer_simple(screen, inv_w, depth_over_w, 14, 12)
    vectorised = zbuffer(screen, inv_w, depth_over_w, 14, 12)
    np.testing.assert_array_equal(vectorised.triangle, simple.triangle)
    np.testing.assert_array_equal(vectorised.depth, simple.depth)
    np.testing.assert_array_equal(vectorised.weights, simple.weights)
