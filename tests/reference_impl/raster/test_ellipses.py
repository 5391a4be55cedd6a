"""CIRC-02: the midpoint ellipse (Foley et al.'s two regions), incremental against direct."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conformance.cases import lines_circles as cases
from conformance.inputs.lines import radii_pairs
from conformance.rules.lines import pixels_far_from
from reference_impl.errors import InvalidInputError
from reference_impl.raster import ellipses
from reference_impl.raster.ellipses import (
    ellipse_perimeter,
    ellipse_quadrant,
    ellipse_quadrant_direct,
)
from tests.properties import examples
from tests.reference_impl.raster.pixels import pixel_set


def test_ellipse_quadrant_literal_4_2():
    # by hand (decisions times 4): region 1 d1 = -96 (E), -48 (E), 32 (SE), then the gradient
    # test 16 * 1 > 8 * 4 fails; region 2 d2 = 4 * 49 - 256 = -60 (SE) reaches y = 0
    x, y = ellipse_quadrant(4, 2)
    assert list(zip(x.tolist(), y.tolist())) == [(0, 2), (1, 2), (2, 2), (3, 1), (4, 0)]


def test_ellipse_quadrant_literal_tall():
    # a = 2, b = 6: no region 1 (4 * 11 > 72 * 1 fails); region 2 d2 = -140 (SE), 4 (S),
    # -108 (SE), 388, 340, 324 (S); x = 2 sqrt(1 - y^2 / 36) is 1.1, 1.5, 1.7 at y = 5, 4, 3
    x, y = ellipse_quadrant(2, 6)
    assert list(zip(x.tolist(), y.tolist())) == [(0, 6), (1, 5), (1, 4), (2, 3), (2, 2),
                                                 (2, 1), (2, 0)]


def test_ellipse_quadrant_flat_tip_completed():
    # a = 10, b = 1: region 1 reaches y = 0 at x = 9; the tip (10, 0) is added along y = 0
    x, y = ellipse_quadrant(10, 1)
    np.testing.assert_array_equal(x, np.arange(11))
    np.testing.assert_array_equal(y, [1] * 9 + [0, 0])


def test_ellipse_quadrant_degenerate():
    assert [a.tolist() for a in ellipse_quadrant(0, 0)] == [[0], [0]]
    assert [a.tolist() for a in ellipse_quadrant(0, 3)] == [[0, 0, 0, 0], [3, 2, 1, 0]]
    assert [a.tolist() for a in ellipse_quadrant(3, 0)] == [[0, 1, 2, 3], [0, 0, 0, 0]]


def test_ellipse_quadrant_incremental_equals_direct():
    for a in range(0, 45):
        for b in range(0, 45):
            for got, expected in zip(ellipse_quadrant(a, b), ellipse_quadrant_direct(a, b)):
                np.testing.assert_array_equal(got, expected)


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(0, 3000), st.integers(0, 3000))
def test_ellipse_quadrant_incremental_equals_direct_large(a, b):
    for got, expected in zip(ellipse_quadrant(a, b), ellipse_quadrant_direct(a, b)):
        np.testing.assert_array_equal(got, expected)


@settings(max_examples=examples(100), deadline=None)
@given(st.integers(0, 80), st.integers(0, 80))
def test_ellipse_quadrant_is_a_monotone_8_path(a, b):
    x, y = ellipse_quadrant(a, b)
    assert (x[0], y[0], x[-1], y[-1]) == (0, b, a, 0)
    step_x, step_y = np.diff(x), np.diff(y)
    assert np.all(np.isin(step_x, (0, 1))) and np.all(np.isin(step_y, (0, -1)))
    assert np.all(step_x - step_y >= 1)                  # every step moves, 8-adjacent


@settings(max_examples=examples(100), deadline=None)
@given(st.integers(1, 60), st.integers(1, 60))
def test_ellipse_quadrant_near_the_ellipse(a, b):
    # every pixel within one pixel of the ideal ellipse (measured at most 0.94 for radii 1..40)
    x, y = ellipse_quadrant(a, b)
    t = np.linspace(0, np.pi / 2, 4001)
    distance = np.min(np.hypot(x[:, None] - a * np.cos(t), y[:, None] - b * np.sin(t)), axis=1)
    assert distance.max() < 1.0


def test_ellipse_perimeter_literal():
    img = np.zeros((5, 9), int)
    img[ellipse_perimeter(2, 4, 2, 4)] = 1
    np.testing.assert_array_equal(img, [[0, 0, 1, 1, 1, 1, 1, 0, 0],
                                        [0, 1, 0, 0, 0, 0, 0, 1, 0],
                                        [1, 0, 0, 0, 0, 0, 0, 0, 1],
                                        [0, 1, 0, 0, 0, 0, 0, 1, 0],
                                        [0, 0, 1, 1, 1, 1, 1, 0, 0]])


def test_ellipse_perimeter_axes_follow_skimage():
    # r_radius along rows, c_radius along columns
    rr, cc = ellipse_perimeter(0, 0, 2, 7)
    assert (rr.min(), rr.max(), cc.min(), cc.max()) == (-2, 2, -7, 7)


def test_ellipse_perimeter_zero_radii():
    rr, cc = ellipse_perimeter(3, 4, 0, 0)
    assert pixel_set(rr, cc) == {(3, 4)} and len(rr) == 1
    assert pixel_set(*ellipse_perimeter(0, 0, 2, 0)) == {(-2, 0), (-1, 0), (0, 0), (1, 0), (2, 0)}


@settings(max_examples=examples(60), deadline=None)
@given(st.integers(-30, 30), st.integers(-30, 30), st.integers(0, 60), st.integers(0, 60))
def test_ellipse_perimeter_symmetric_unique(r, c, r_radius, c_radius):
    rr, cc = ellipse_perimeter(r, c, r_radius, c_radius)
    assert rr.dtype == cc.dtype == np.intp
    pixels = pixel_set(rr - r, cc - c)
    assert len(pixels) == len(rr)
    assert pixels == {(-p, q) for p, q in pixels} == {(p, -q) for p, q in pixels}


def test_ellipse_perimeter_equal_radii_near_circle():
    # not the midpoint circle (region 1 and 2 tie differently near the diagonal) but within 1 px
    from reference_impl.raster.circles import circle_perimeter
    for radius in range(0, 40):
        ellipse = ellipse_perimeter(0, 0, radius, radius)
        circle = circle_perimeter(0, 0, radius)
        assert pixels_far_from(ellipse, circle) == pixels_far_from(circle, ellipse) == 0
    assert pixel_set(*ellipse_perimeter(0, 0, 4, 4)) != pixel_set(*circle_perimeter(0, 0, 4))


@pytest.mark.parametrize("args, name", [((float("nan"), 0, 2, 3), "r"), ((0, 0.5, 2, 3), "c"),
                                        ((0, 0, float("inf"), 3), "r_radius"),
                                        ((0, 0, 2, 1.5), "c_radius")])
def test_ellipse_perimeter_bad_input_names_argument(args, name):
    with pytest.raises(InvalidInputError, match=f"^{name}:"):
        ellipse_perimeter(*args)


@pytest.mark.parametrize("args, name", [((0, 0, -1, 3), "r_radius"), ((0, 0, 2, -5), "c_radius")])
def test_ellipse_perimeter_negative_radius(args, name):
    with pytest.raises(InvalidInputError, match=f"^{name}: expected a radius >= 0"):
        ellipse_perimeter(*args)


def test_ellipse_quadrant_negative_radius():
    with pytest.raises(InvalidInputError, match="^a:"):
        ellipse_quadrant(-1, 2)
    with pytest.raises(InvalidInputError, match="^b:"):
        ellipse_quadrant_direct(1, -2)


def test_ellipse_perimeter_huge_radius_refused():
    with pytest.raises(InvalidInputError, match="limit"):
        ellipse_perimeter(0, 0, ellipses.MAX_RADIUS + 1, 3)


def test_radii_pairs_kinds():
    pairs = radii_pairs(11, 100, cases.MAX_ELLIPSE_RADIUS)
    kind = np.arange(100) % 10
    assert np.all(pairs[kind == 7, 0] == pairs[kind == 7, 1])
    assert np.all(pairs[kind == 8, 0] <= 3) and np.all(pairs[kind == 9, 1] <= 3)
    assert np.all(pairs[kind == 6] <= 6) and pairs.min() >= 0
    assert pairs.max() <= cases.MAX_ELLIPSE_RADIUS


def test_skimage_ellipse_is_not_the_midpoint_ellipse():
    # pins the fact the CIRC-02 case relies on: skimage's ellipse differs, within one pixel
    skimage_draw = pytest.importorskip("skimage.draw")
    theirs = skimage_draw.ellipse_perimeter(0, 0, 1, 6)
    ours = ellipse_perimeter(0, 0, 1, 6)
    assert pixel_set(*theirs) != pixel_set(*ours)
    assert pixels_far_from(ours, theirs) == pixels_far_from(theirs, ours) == 0
