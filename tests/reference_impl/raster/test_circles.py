"""CIRC-01: the midpoint circle, both of the course's forms, eight-way symmetry (and the CIRC
conformance rules of conformance/cases/lines_circles.py)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conformance.cases import lines_circles as cases
from reference_impl.errors import InvalidInputError
from reference_impl.raster import circles
from reference_impl.raster.circles import (
    circle_octant,
    circle_octant_float,
    circle_perimeter,
    eight_way_symmetry,
)
from tests.properties import examples
from tests.reference_impl.raster.pixels import pixel_set


# ---------------------------------------------------------------------------------------------
# The course's octant
# ---------------------------------------------------------------------------------------------
def test_circle_octant_literal_radius_5():
    # h: -4 (E) -1 (E) 4 (SE) 3 (SE): (0,5) (1,5) (2,5) (3,4) (4,3)
    x, y = circle_octant(5)
    assert list(zip(x.tolist(), y.tolist())) == [(0, 5), (1, 5), (2, 5), (3, 4), (4, 3)]


def test_circle_octant_literal_radius_10():
    x, y = circle_octant(10)
    np.testing.assert_array_equal(x, np.arange(8))
    np.testing.assert_array_equal(y, [10, 10, 10, 10, 9, 9, 8, 7])


def test_circle_octant_radius_0_and_1():
    assert [a.tolist() for a in circle_octant(0)] == [[0], [0]]
    assert [a.tolist() for a in circle_octant(1)] == [[0, 1], [1, 0]]


def test_circle_octant_float_equals_integer_form():
    # e = h + 1/4 exactly, so the two forms decide alike at every step
    for radius in range(0, 400):
        for a, b in zip(circle_octant_float(radius), circle_octant(radius)):
            np.testing.assert_array_equal(a, b)


def test_circle_octant_second_octant_shape():
    for radius in range(1, 200):
        x, y = circle_octant(radius)
        assert (x[0], y[0]) == (0, radius)
        assert np.all(np.diff(x) == 1) and np.all(np.isin(np.diff(y), (0, -1)))
        assert np.all(y[:-1] > x[:-1]) and y[-1] >= x[-1] - 1     # stops at the diagonal


# ---------------------------------------------------------------------------------------------
# Eight-way symmetry and the perimeter
# ---------------------------------------------------------------------------------------------
def test_eight_way_symmetry_course_order():
    x8, y8 = eight_way_symmetry([1], [3])
    assert list(zip(x8.tolist(), y8.tolist())) == [(1, 3), (1, -3), (-1, 3), (-1, -3),
                                                   (3, 1), (3, -1), (-3, 1), (-3, -1)]


def test_eight_way_symmetry_drops_duplicates():
    x8, y8 = eight_way_symmetry([0, 2], [2, 2])
    assert len(pixel_set(x8, y8)) == len(x8) == 8


def test_circle_perimeter_literal_radius_2():
    img = np.zeros((5, 5), int)
    img[circle_perimeter(2, 2, 2)] = 1
    np.testing.assert_array_equal(img, [[0, 1, 1, 1, 0],
                                        [1, 0, 0, 0, 1],
                                        [1, 0, 0, 0, 1],
                                        [1, 0, 0, 0, 1],
                                        [0, 1, 1, 1, 0]])


def test_circle_perimeter_radius_0_one_pixel():
    rr, cc = circle_perimeter(4, -7, 0)
    assert pixel_set(rr, cc) == {(4, -7)} and len(rr) == 1
    assert rr.dtype == np.intp


def test_circle_perimeter_radius_1():
    assert pixel_set(*circle_perimeter(0, 0, 1)) == {(1, 0), (-1, 0), (0, 1), (0, -1)}


@settings(max_examples=examples(60), deadline=None)
@given(st.integers(-50, 50), st.integers(-50, 50), st.integers(0, 120))
def test_circle_perimeter_properties(r, c, radius):
    rr, cc = circle_perimeter(r, c, radius)
    pixels = pixel_set(rr, cc)
    assert len(pixels) == len(rr)                                  # each pixel once
    dr, dc = rr - r, cc - c
    # the midpoint circle keeps every pixel within half a pixel of the circle (measured 0.4987)
    assert np.all(np.abs(np.hypot(dr, dc) - radius) < 0.5)
    # the eight symmetries of the square map the set onto itself
    assert pixel_set(dc, dr) == pixel_set(dr, dc) == pixel_set(-dr, dc) == pixel_set(dr, -dc)
    if radius >= 1:                                                # a closed 8-connected curve
        for p, q in pixels:
            near = sum((p + i, q + j) in pixels for i in (-1, 0, 1) for j in (-1, 0, 1))
            assert near >= 3                                       # itself and two neighbours


def test_circle_perimeter_accepts_integral_floats():
    assert pixel_set(*circle_perimeter(1.0, 2.0, 3.0)) == pixel_set(*circle_perimeter(1, 2, 3))


# ---------------------------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("function", [circle_octant, circle_octant_float])
def test_circle_octant_negative_radius(function):
    with pytest.raises(InvalidInputError, match="radius.*>= 0"):
        function(-1)


@pytest.mark.parametrize("args, name", [((float("nan"), 0, 3), "r"), ((0, float("inf"), 3), "c"),
                                        ((0, 0, float("nan")), "radius"), ((0.5, 0, 3), "r"),
                                        ((0, 0, 2.5), "radius"), ((0, 0, "x"), "radius")])
def test_circle_perimeter_bad_input_names_argument(args, name):
    with pytest.raises(InvalidInputError, match=f"^{name}:"):
        circle_perimeter(*args)


def test_circle_perimeter_negative_radius():
    with pytest.raises(InvalidInputError, match="radius: expected a radius >= 0, got -3"):
        circle_perimeter(0, 0, -3)


def test_circle_perimeter_huge_radius_refused():
    with pytest.raises(InvalidInputError, match="limit"):
        circle_perimeter(0, 0, circles.MAX_RADIUS + 1)
    with pytest.raises(InvalidInputError, match="2\\*\\*53"):
        circle_perimeter(2 ** 60, 0, 3)


# ---------------------------------------------------------------------------------------------
# The CIRC conformance rules (conformance/cases/lines_circles.py)
# ---------------------------------------------------------------------------------------------
def test_skimage_bresenham_circle_pinned():
    # skimage 0.26's d = 3 - 2r is 2h + 1: same decisions, same pixels
    skimage_draw = pytest.importorskip("skimage.draw")
    for radius in (0, 1, 4, 17):
        assert pixel_set(*skimage_draw.circle_perimeter(0, 0, radius)) == pixel_set(
            *circle_perimeter(0, 0, radius))


def test_skimage_andres_circle_pinned():
    # Andres' circle of radius 1 is all eight neighbours: the count ratio 2 of ANDRES_COUNT_RATIO
    skimage_draw = pytest.importorskip("skimage.draw")
    andres = pixel_set(*skimage_draw.circle_perimeter(0, 0, 1, method="andres"))
    assert len(andres) == 8 == cases.ANDRES_COUNT_RATIO[1] * len(
        pixel_set(*circle_perimeter(0, 0, 1)))


def test_eight_way_symmetry_bad_input():
    for x, y, name in (("a", "b", "x"), ([np.nan], [1], "x"), ([0.5], [1], "x"),
                       ([1, 2], [1], "x, y"), ([1], [[1]], "y")):
        with pytest.raises(InvalidInputError, match=name):
            eight_way_symmetry(x, y)
