"""LINE-01..03: cartesian-equation lines, Bresenham's forms, the segment requirements (and the
LINE conformance rules of conformance/cases/lines_circles.py)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conformance.cases import lines_circles as cases
from conformance.inputs.lines import line_segments
from conformance.rules.lines import is_midpoint_tie, tie_step_rule
from reference_impl.errors import InvalidInputError
from reference_impl.raster import lines as lines_module
from reference_impl.raster.line_equation import line_equation, line_equation_x
from reference_impl.raster.line_requirements import (
    is_connected,
    is_minimal,
    is_within_half_pixel,
    meets_segment_requirements,
)
from reference_impl.raster.lines import (
    BRESENHAM_FORMS,
    bresenham_float,
    bresenham_integer,
    bresenham_no_division,
    bresenham_no_half,
    bresenham_sign_test,
    bresenham_single_update,
    line,
    line_simple,
)
from tests.properties import examples

EXACT_FORMS = BRESENHAM_FORMS[1:]                    # every form but the float one
coordinate = st.integers(-60, 60)
segment = st.tuples(coordinate, coordinate, coordinate, coordinate)


@st.composite
def first_octant(draw, max_dx=80):
    x1, y1 = draw(st.integers(-40, 40)), draw(st.integers(-40, 40))
    dx = draw(st.integers(0, max_dx))
    return x1, y1, x1 + dx, y1 + draw(st.integers(0, dx))


def pixels(xx, yy):
    return list(zip(np.asarray(xx).tolist(), np.asarray(yy).tolist()))


def is_tie(k, dx, dy):
    return dx > 0 and (2 * k * dy) % (2 * dx) == dx


# ---------------------------------------------------------------------------------------------
# LINE-01: the course's (1,1)-(5,6) example, both versions
# ---------------------------------------------------------------------------------------------
def test_line_equation_x_course_example():
    # "Incrémentation suivant l'axe x": a = 1.25, b = -0.25; the slide's pixels, with the gap.
    assert pixels(*line_equation_x(1, 1, 5, 6)) == [(1, 1), (2, 2), (3, 3), (4, 4), (5, 6)]


def test_line_equation_course_example():
    # "Incrémentation suivant l'axe y": x = (int)((y - b) / a), the slide's six pixels.
    assert pixels(*line_equation(1, 1, 5, 6)) == [(1, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6)]


def test_line_equation_x_course_example_is_not_connected():
    assert not is_connected(*line_equation_x(1, 1, 5, 6))
    assert is_connected(*line_equation(1, 1, 5, 6))


def test_line_equation_nearest_rounds_half_up():
    # y = x / 4: 0.5 at x = 2 rounds up; truncation keeps 0 until x = 4
    np.testing.assert_array_equal(line_equation(0, 0, 4, 1, "nearest")[1], [0, 0, 1, 1, 1])
    np.testing.assert_array_equal(line_equation(0, 0, 4, 1)[1], [0, 0, 0, 0, 1])


def test_line_equation_truncate_goes_towards_zero():
    # y = -0.75 x: -0.75, -1.5, -2.25 truncate to 0, -1, -2 (C's cast), not to -1, -2, -3
    np.testing.assert_array_equal(line_equation(0, 0, 4, -3)[1], [0, 0, -1, -2, -3])


def test_line_equation_backwards_same_pixels():
    forward, backward = line_equation(1, 1, 5, 6), line_equation(5, 6, 1, 1)
    assert pixels(*forward) == pixels(*backward)[::-1]


def test_line_equation_zero_length_one_pixel():
    assert pixels(*line_equation(3, -2, 3, -2)) == [(3, -2)]
    assert pixels(*line_equation_x(3, -2, 3, -2)) == [(3, -2)]


def test_line_equation_x_vertical_rejected():
    with pytest.raises(InvalidInputError, match="vertical"):
        line_equation_x(2, 0, 2, 5)


def test_line_equation_vertical_steps_y():
    assert pixels(*line_equation(2, 0, 2, 3)) == [(2, 0), (2, 1), (2, 2), (2, 3)]


def test_line_equation_rounding_rejected():
    with pytest.raises(InvalidInputError, match="rounding"):
        line_equation(0, 0, 3, 1, rounding="floor")


@settings(max_examples=examples(150), deadline=None)
@given(segment)
def test_line_equation_nearest_meets_requirements(s):
    x1, y1, x2, y2 = s
    xx, yy = line_equation(x1, y1, x2, y2, "nearest")
    # (x, y) = (column, row): the checks take rows first
    assert meets_segment_requirements(yy, xx, y1, x1, y2, x2) == {
        "connected": True, "minimal": True, "within_half_pixel": True}


@settings(max_examples=examples(150), deadline=None)
@given(segment)
def test_line_equation_truncate_connected_minimal_with_end_points(s):
    x1, y1, x2, y2 = s
    xx, yy = line_equation(x1, y1, x2, y2)
    assert pixels(xx, yy)[0] == (x1, y1) and pixels(xx, yy)[-1] == (x2, y2)
    assert is_connected(yy, xx) and is_minimal(yy, xx, y1, x1, y2, x2)


@settings(max_examples=examples(150), deadline=None)
@given(first_octant())
def test_line_equation_nearest_is_bresenham_but_at_ties(s):
    x1, y1, x2, y2 = s
    equation = line_equation(x1, y1, x2, y2, "nearest")[1]
    bresenham = bresenham_integer(x1, y1, x2, y2)[1]
    for k, (a, b) in enumerate(zip(equation, bresenham)):
        assert a == b or (is_tie(k, x2 - x1, y2 - y1) and a == b + 1)


# ---------------------------------------------------------------------------------------------
# LINE-02: the course's successive first-octant forms
# ---------------------------------------------------------------------------------------------
def test_bresenham_integer_literal():
    # y = 3x/8 rounded, the tie at x = 4 (1.5) staying at 1 (e > 0 is strict)
    xx, yy = bresenham_integer(0, 0, 8, 3)
    np.testing.assert_array_equal(xx, np.arange(9))
    np.testing.assert_array_equal(yy, [0, 0, 1, 1, 1, 2, 2, 3, 3])


@pytest.mark.parametrize("form", BRESENHAM_FORMS)
def test_bresenham_forms_literal_with_offset(form):
    xx, yy = form(10, 20, 15, 22)
    assert pixels(xx, yy) == [(10, 20), (11, 20), (12, 21), (13, 21), (14, 22), (15, 22)]


@pytest.mark.parametrize("form", BRESENHAM_FORMS)
def test_bresenham_forms_zero_length_one_pixel(form):
    assert pixels(*form(4, 5, 4, 5)) == [(4, 5)]


@pytest.mark.parametrize("form", BRESENHAM_FORMS)
def test_bresenham_forms_horizontal_and_diagonal(form):
    np.testing.assert_array_equal(form(0, 0, 5, 0)[1], [0] * 6)
    np.testing.assert_array_equal(form(0, 0, 5, 5)[1], np.arange(6))


@pytest.mark.parametrize("form", BRESENHAM_FORMS)
@pytest.mark.parametrize("end", [(5, 6), (-5, 1), (5, -1), (-1, -1)])
def test_bresenham_forms_reject_other_octants(form, end):
    with pytest.raises(InvalidInputError, match="first octant"):
        form(0, 0, *end)


@settings(max_examples=examples(200), deadline=None)
@given(first_octant())
def test_bresenham_exact_forms_same_pixels(s):
    expected = bresenham_integer(*s)
    for form in EXACT_FORMS:
        got = form(*s)
        np.testing.assert_array_equal(got[0], expected[0])
        np.testing.assert_array_equal(got[1], expected[1])


@settings(max_examples=examples(100), deadline=None)
@given(st.integers(0, 7), st.data())
def test_bresenham_float_same_pixels_when_dy_over_dx_is_exact(log_dx, data):
    # dx a power of two: dy/dx and every sum of it are exact binary fractions
    dx = 2 ** log_dx
    dy = data.draw(st.integers(0, dx))
    np.testing.assert_array_equal(bresenham_float(0, 0, dx, dy)[1],
                                  bresenham_integer(0, 0, dx, dy)[1])


@settings(max_examples=examples(200), deadline=None)
@given(first_octant())
def test_bresenham_float_differs_only_at_ties(s):
    x1, y1, x2, y2 = s
    got, expected = bresenham_float(*s)[1], bresenham_integer(*s)[1]
    for k in np.flatnonzero(got != expected):
        # float error put e just above 0.5 at an exact tie: one step early, never more
        assert is_tie(int(k), x2 - x1, y2 - y1) and got[k] == expected[k] + 1


def test_bresenham_float_tie_float_error_literal():
    # (0,0)-(6,5): e = 5/6 - 1 + 5/6 - 1 + 5/6 should be exactly 0.5 at x = 3; in floats it
    # is 0.5000000000000001, so the float form steps there, the integer forms do not
    np.testing.assert_array_equal(bresenham_float(0, 0, 6, 5)[1], [0, 1, 2, 3, 3, 4, 5])
    np.testing.assert_array_equal(bresenham_integer(0, 0, 6, 5)[1], [0, 1, 2, 2, 3, 4, 5])


def test_bresenham_each_form_listed():
    assert BRESENHAM_FORMS == (bresenham_float, bresenham_no_division, bresenham_no_half,
                               bresenham_sign_test, bresenham_single_update, bresenham_integer)


# ---------------------------------------------------------------------------------------------
# LINE-02: eight octants, scalar and batch
# ---------------------------------------------------------------------------------------------
def test_line_simple_literal_first_octant():
    rr, cc = line_simple(0, 0, 2, 6)
    np.testing.assert_array_equal(rr, [0, 0, 1, 1, 1, 2, 2])
    np.testing.assert_array_equal(cc, np.arange(7))
    assert rr.dtype == np.intp and cc.dtype == np.intp


def test_line_simple_literal_steep_negative():
    rr, cc = line_simple(0, 0, -6, -2)
    np.testing.assert_array_equal(rr, -np.arange(7))
    np.testing.assert_array_equal(cc, [0, 0, -1, -1, -1, -2, -2])


def test_line_simple_zero_length_one_pixel():
    rr, cc = line_simple(7, -3, 7, -3)
    assert pixels(rr, cc) == [(7, -3)]


def test_line_simple_accepts_integral_floats():
    assert pixels(*line_simple(0.0, 0.0, 1.0, 3.0)) == pixels(*line_simple(0, 0, 1, 3))


def test_line_simple_tie_not_symmetric():
    # tie at c = 2 (r = 0.5): the pixel nearer the start wins, in both directions
    assert pixels(*line_simple(0, 0, 1, 4)) == [(0, 0), (0, 1), (0, 2), (1, 3), (1, 4)]
    assert pixels(*line_simple(1, 4, 0, 0)) == [(1, 4), (1, 3), (1, 2), (0, 1), (0, 0)]


@settings(max_examples=examples(200), deadline=None)
@given(first_octant())
def test_line_simple_first_octant_is_bresenham_integer(s):
    x1, y1, x2, y2 = s
    rr, cc = line_simple(y1, x1, y2, x2)                   # x is the column, y the row
    xx, yy = bresenham_integer(x1, y1, x2, y2)
    np.testing.assert_array_equal(cc, xx)
    np.testing.assert_array_equal(rr, yy)


@settings(max_examples=examples(200), deadline=None)
@given(segment)
def test_line_simple_octant_symmetry(s):
    r0, c0, r1, c1 = s
    rr, cc = line_simple(r0, c0, r1, c1)
    for sr, sc in ((-1, 1), (1, -1), (-1, -1)):
        mirrored = line_simple(sr * r0, sc * c0, sr * r1, sc * c1)
        np.testing.assert_array_equal(mirrored[0], sr * rr)
        np.testing.assert_array_equal(mirrored[1], sc * cc)
    swapped = line_simple(c0, r0, c1, r1)                  # transposing keeps the pixels (ties too)
    np.testing.assert_array_equal(swapped[0], cc)
    np.testing.assert_array_equal(swapped[1], rr)


@settings(max_examples=examples(200), deadline=None)
@given(segment)
def test_line_simple_meets_requirements(s):
    assert all(meets_segment_requirements(*line_simple(*s), *s).values())


@settings(max_examples=examples(100), deadline=None)
@given(st.lists(segment, min_size=1, max_size=30))
def test_line_equals_line_simple(segments):
    rr, cc, index = line(segments)
    assert rr.dtype == cc.dtype == index.dtype == np.intp
    for i, s in enumerate(segments):
        expected = line_simple(*s)
        np.testing.assert_array_equal(rr[index == i], expected[0])
        np.testing.assert_array_equal(cc[index == i], expected[1])
    assert np.all(np.diff(index) >= 0)


def test_line_equals_line_simple_many_runs():
    # enough pixels for several internal runs, each a different stretch of segments
    segments = np.random.default_rng(3).integers(-400, 400, (600, 4))
    rr, cc, index = line(segments)
    assert rr.size > 2 * lines_module.RUN_PIXELS
    starts = np.searchsorted(index, np.arange(len(segments) + 1))
    for i in range(len(segments)):
        expected = line_simple(*segments[i])
        np.testing.assert_array_equal(rr[starts[i]:starts[i + 1]], expected[0])
        np.testing.assert_array_equal(cc[starts[i]:starts[i + 1]], expected[1])


def test_line_zero_length_and_empty():
    rr, cc, index = line([[2, 3, 2, 3], [0, 0, 0, 2]])
    assert pixels(rr, cc) == [(2, 3), (0, 0), (0, 1), (0, 2)]
    np.testing.assert_array_equal(index, [0, 1, 1, 1])
    empty = line(np.zeros((0, 4), int))
    assert all(a.size == 0 for a in empty)


def test_line_huge_coordinates_exact():
    big = 2 ** 53 - 10
    rr, cc, _ = line([[big, -big, big - 7, -big + 3]])
    expected = line_simple(big, -big, big - 7, -big + 3)
    np.testing.assert_array_equal(rr, expected[0])
    np.testing.assert_array_equal(cc, expected[1])
    assert rr[0] == big and rr[-1] == big - 7


# ---------------------------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("position, name", [(0, "r0"), (1, "c0"), (2, "r1"), (3, "c1")])
@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf"), 1.5, "a"])
def test_line_simple_bad_coordinate_names_argument(position, name, bad):
    args = [0, 0, 3, 4]
    args[position] = bad
    with pytest.raises(InvalidInputError, match=name):
        line_simple(*args)


@pytest.mark.parametrize("function", [line_equation, line_equation_x, bresenham_integer,
                                      bresenham_float])
@pytest.mark.parametrize("position, name", [(0, "x1"), (1, "y1"), (2, "x2"), (3, "y2")])
def test_course_forms_bad_coordinate_names_argument(function, position, name):
    args = [0, 0, 5, 2]
    args[position] = float("nan")
    with pytest.raises(InvalidInputError, match=name):
        function(*args)
    args[position] = 0.5
    with pytest.raises(InvalidInputError, match=name):
        function(*args)


def test_line_simple_too_long_refused():
    with pytest.raises(InvalidInputError, match="limit"):
        line_simple(0, 0, 0, lines_module.MAX_LINE_PIXELS)
    assert len(line_simple(0, 0, 0, 1000)[0]) == 1001


@pytest.mark.parametrize("function", [line_equation, line_equation_x, bresenham_integer])
def test_course_forms_too_long_refused(function):
    with pytest.raises(InvalidInputError, match="limit"):
        function(0, 0, 10 ** 12, 0)


def test_line_simple_coordinate_beyond_2_53_refused():
    with pytest.raises(InvalidInputError, match="2\\*\\*53"):
        line_simple(2 ** 60, 0, 2 ** 60, 1)
    with pytest.raises(InvalidInputError, match="2\\*\\*53"):
        line([[2 ** 60, 0, 2 ** 60, 1]])


def test_line_extreme_integer_dtypes_refused():
    for bad in (np.array([[-2 ** 63, 0, 0, 0]]), np.array([[2 ** 64 - 1, 0, 0, 0]], np.uint64)):
        with pytest.raises(InvalidInputError, match="2\\*\\*53"):
            line(bad)
    rr, cc, _ = line(np.array([[1, 2, 3, 4]], np.uint8))
    assert pixels(rr, cc) == [(1, 2), (2, 3), (3, 4)]


def test_line_too_long_segment_refused():
    with pytest.raises(InvalidInputError, match="segment 1"):
        line([[0, 0, 1, 1], [0, 0, 10 ** 9, 0]])


def test_line_batch_total_refused(monkeypatch):
    monkeypatch.setattr(lines_module, "MAX_BATCH_PIXELS", 100)
    with pytest.raises(InvalidInputError, match="batch"):
        line([[0, 0, 0, 60], [0, 0, 60, 0]])


@pytest.mark.parametrize("bad, match", [
    ([[0, 0, float("nan"), 1]], "finite"), ([[0, 0, float("inf"), 1]], "finite"),
    ([[0, 0, 1.5, 1]], "integer"), ([[0, 0, 1]], "shape"), ([0, 0, 1, 1], "shape"),
    ([["a", 0, 1, 1]], "numbers")])
def test_line_bad_segments(bad, match):
    with pytest.raises(InvalidInputError, match=f"segments.*{match}|{match}"):
        line(bad)


# ---------------------------------------------------------------------------------------------
# LINE-03: the three requirements
# ---------------------------------------------------------------------------------------------
def test_is_connected_8_and_4():
    assert is_connected([0, 1, 2], [0, 1, 2], 8) and not is_connected([0, 1, 2], [0, 1, 2], 4)
    staircase = ([0, 0, 1, 1, 2], [0, 1, 1, 2, 2])
    assert is_connected(*staircase, 4) and is_connected(*staircase, 8)
    assert not is_connected([0, 2], [0, 0], 8)              # a gap
    assert not is_connected([0, 0], [0, 0], 8)              # a repeated pixel is no step
    assert is_connected([5], [5], 4)


def test_is_minimal_8_and_4():
    staircase = ([0, 0, 1, 1, 2], [0, 1, 1, 2, 2])
    assert is_minimal(*staircase, 0, 0, 2, 2, connectivity=4)
    assert not is_minimal(*staircase, 0, 0, 2, 2, connectivity=8)
    assert is_minimal([0, 1, 2], [0, 1, 2], 0, 0, 2, 2)
    assert not is_minimal([0, 1, 1], [0, 1, 1], 0, 0, 1, 2)  # right count, a duplicate


def test_is_within_half_pixel_ties_allowed():
    # (0,0)-(1,4): at c = 2 the ideal row is 0.5, both candidates allowed
    assert is_within_half_pixel([0, 0, 0, 1, 1], [0, 1, 2, 3, 4], 0, 0, 1, 4)
    assert is_within_half_pixel([0, 0, 1, 1, 1], [0, 1, 2, 3, 4], 0, 0, 1, 4)
    assert not is_within_half_pixel([0, 0, 1, 1, 1], [0, 1, 1, 3, 4], 0, 0, 1, 4)


def test_is_within_half_pixel_outside_range_and_zero_length():
    assert not is_within_half_pixel([0, 0], [0, 5], 0, 0, 0, 4)   # beyond the end point
    assert is_within_half_pixel([3], [3], 3, 3, 3, 3)
    assert not is_within_half_pixel([3], [4], 3, 3, 3, 3)


def test_requirements_detect_line_equation_x_gap():
    # the course's x version of (1,1)-(5,6), as (row, col) = (y, x): a gap, one pixel short,
    # and (4, 4) is 0.6 from the ideal x = 3.4 on row 4
    xx, yy = line_equation_x(1, 1, 5, 6)
    assert meets_segment_requirements(yy, xx, 1, 1, 6, 5) == {
        "connected": False, "minimal": False, "within_half_pixel": False}


@pytest.mark.parametrize("function", [is_connected, is_minimal])
def test_requirements_bad_connectivity(function):
    args = ([0, 1], [0, 1]) if function is is_connected else ([0, 1], [0, 1], 0, 0, 1, 1)
    with pytest.raises(InvalidInputError, match="connectivity"):
        function(*args, connectivity=6)


@pytest.mark.parametrize("rr, cc, match", [([], [], "at least one"), ([0, 1], [0], "same length"),
                                           ([0, float("nan")], [0, 1], "finite"),
                                           ([0, 0.5], [0, 1], "integer")])
def test_requirements_bad_pixels(rr, cc, match):
    with pytest.raises(InvalidInputError, match=match):
        is_connected(rr, cc)
    with pytest.raises(InvalidInputError, match=match):
        is_within_half_pixel(rr, cc, 0, 0, 1, 1)


# ---------------------------------------------------------------------------------------------
# The LINE conformance rules (conformance/cases/lines_circles.py)
# ---------------------------------------------------------------------------------------------
def test_skimage_line_steps_at_ties():
    # pins the oracle behaviour the midpoint-tie rule describes (skimage 0.26: d >= 0)
    skimage_draw = pytest.importorskip("skimage.draw")
    rr, _ = skimage_draw.line(0, 0, 1, 4)
    np.testing.assert_array_equal(rr, [0, 0, 1, 1, 1])
    np.testing.assert_array_equal(line_simple(0, 0, 1, 4)[0], [0, 0, 0, 1, 1])


def _tie_rule(k, n, m, sign, ref, ora):
    return tie_step_rule(k, n, m, ref, ora)


def test_compare_lines_counts_a_wrong_pixel_unclassified():
    segments = np.array([[0, 0, 1, 4], [0, 0, 3, 9]])
    reference = line(segments)
    tie_shifted = (np.array([0, 0, 1, 1, 1]), np.arange(5), np.zeros(5, int))
    oracle = tuple(np.concatenate([a, b[index == 1]]) for a, b, index in
                   zip(tie_shifted, reference, [reference[2]] * 3))
    assert cases.compare_lines(segments, reference, oracle, _tie_rule) == (2, 0, 1)
    wrong = (oracle[0].copy(), oracle[1], oracle[2])
    wrong[0][-1] += 1                                       # the last pixel of segment 1 moved
    assert cases.compare_lines(segments, reference, wrong, _tie_rule) == (2, 2, 2)


def test_line_segments_kinds():
    segments, kinds = line_segments(7, 700, 256)
    dr, dc = (np.abs(segments[:, 2] - segments[:, 0]), np.abs(segments[:, 3] - segments[:, 1]))
    assert np.all(dr[kinds == "diagonal"] == dc[kinds == "diagonal"])
    assert np.all((dr == 0)[kinds == "zero-length"] & (dc == 0)[kinds == "zero-length"])
    tie = kinds == "forced-tie"
    major, minor = np.maximum(dr, dc)[tie], np.minimum(dr, dc)[tie]
    assert np.all(is_midpoint_tie(major // 2, major, minor))
    assert np.all(dr[kinds == "steep"] > dc[kinds == "steep"])


# ------------------------------------------------- review fixes: huge coordinates, bad batches
def test_line_equation_huge_coordinates_no_overflow():
    # y1 dx and dy x overflowed int64 (OverflowError) near 2**53; the pixels are those of the
    # same segment drawn near the origin, shifted.
    big = 2 ** 53 - 10 ** 6
    xx, yy = line_equation(0, big, 10 ** 6, big - 10 ** 6 + 3, rounding="nearest")
    near_x, near_y = line_equation(0, 0, 10 ** 6, -10 ** 6 + 3, rounding="nearest")
    np.testing.assert_array_equal(xx, near_x)
    np.testing.assert_array_equal(yy - big, near_y)
    xx, yy = line_equation_x(2 ** 53 - 7, 0, 2 ** 53, 5)
    np.testing.assert_array_equal(xx - (2 ** 53 - 7), np.arange(8))
    np.testing.assert_array_equal(yy, line_equation_x(0, 0, 7, 5)[1])


def test_line_equation_truncates_towards_zero_for_negative_ordinates():
    # -1, -4/3, -5/3, -2: the (int) cast gives -1, -1, -1, -2; rounding half up -1, -1, -2, -2
    assert line_equation(0, -1, 3, -2)[1].tolist() == [-1, -1, -1, -2]
    assert line_equation(0, -1, 3, -2, "nearest")[1].tolist() == [-1, -1, -2, -2]


def test_line_ragged_segments_error():
    with pytest.raises(InvalidInputError, match="segments"):
        lines_module.line([[1, 2, 3, 4], [1, 2]])


def test_line_empty_batch():
    for empty in ([], np.zeros((0, 4), int)):
        rr, cc, index = lines_module.line(empty)
        assert rr.size == cc.size == index.size == 0
    with pytest.raises(InvalidInputError, match="segments"):
        lines_module.line([[]])


def test_is_within_half_pixel_huge_coordinates_exact():
    # 2 (minor - minor0) dmajor overflowed int64 and the garbage said True
    assert not is_within_half_pixel([0, 2 ** 40], [0, 2 ** 52], 0, 0, 2 ** 52, 2 ** 53)
    assert is_within_half_pixel([0, 2 ** 51], [0, 2 ** 52], 0, 0, 2 ** 52, 2 ** 53)
    with pytest.raises(InvalidInputError, match="rr, cc"):
        is_within_half_pixel([0, 2.0 ** 60], [0, 1], 0, 0, 1, 1)


def test_is_minimal_huge_ranges():
    # the sort keys (row offset * column range) overflowed int64 here
    assert is_minimal([0, 2 ** 52, 3], [0, -2 ** 52, 0], 0, 0, 2, 2)
    assert not is_minimal([0, 2 ** 52, 0], [0, -2 ** 52, 0], 0, 0, 2, 2)


# ---------------------------------------------------------------------------------------------
# The LINE conformance checks of the reference against itself and of the requirement tests
# ---------------------------------------------------------------------------------------------
def test_scalar_mismatches_counts_a_changed_segment():
    segments = np.array([[0, 0, 1, 4], [0, 0, -3, 9], [2, 2, 2, 2]])
    batch = line(segments)
    assert cases.scalar_mismatches(segments, batch) == 0
    moved = (batch[0].copy(), batch[1], batch[2])
    moved[0][2] += 1                                        # the tie pixel of segment 0 stepped
    assert cases.scalar_mismatches(segments, moved) == 1


def test_course_form_mismatches_none_on_the_course_forms():
    # (0,0)-(6,5) has a tie at x = 3 where the float form may step early: allowed there only
    segments = np.array([[0, 0, 5, 6], [0, 0, 4, 1], [0, 0, -2, 7], [1, 1, 1, 1]])
    assert cases.course_form_mismatches(segments) == 0


def test_requirement_control_misses_none_for_the_real_tests():
    segments = np.array([[0, 0, 1, 4], [0, 0, -3, 9], [0, 0, 7, 7], [0, 0, 5, 0], [1, 1, 1, 1]])
    assert cases.requirement_control_misses(segments, *line(segments)) == {
        "connected": 0, "minimal": 0, "within_half_pixel": 0, "connected4": 0, "minimal4": 0}


def test_requirement_control_misses_a_connection_test_blind_to_connectivity(monkeypatch):
    # a 4-connection test that takes diagonal steps (the 8-connected rule) is caught
    segments = np.array([[0, 0, 1, 4], [0, 0, -3, 9], [0, 0, 7, 7]])
    blind = cases.is_connected
    monkeypatch.setattr(cases, "is_connected", lambda rr, cc, connectivity: blind(rr, cc, 8))
    assert cases.requirement_control_misses(segments, *line(segments))["connected4"] == 3


def test_requirement_control_misses_counts_a_lax_test(monkeypatch):
    # a connectivity test that accepts everything misses both broken copies of each segment
    segments = np.array([[0, 0, 1, 4], [0, 0, -3, 9]])
    monkeypatch.setattr(cases, "is_connected", lambda rr, cc, connectivity=8: True)
    assert cases.requirement_control_misses(segments, *line(segments))["connected"] == 4


def test_compare_lines_missing_pixel_is_unclassified_not_an_error():
    segments = np.array([[0, 0, 1, 4], [0, 0, 3, 9]])
    reference = line(segments)
    short = tuple(a[1:] for a in reference)                 # the first pixel left out
    rules, unclassified, differing = cases.compare_lines(segments, short, reference, _tie_rule)
    assert rules == 0 and unclassified == 1 and differing == 1
