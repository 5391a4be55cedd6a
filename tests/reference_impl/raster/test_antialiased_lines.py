"""AA-04..AA-06: antialiased lines (unweighted and weighted area sampling, Gupta-Sproull)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.raster.antialias import polygon_scene
from reference_impl.raster.antialiased_lines import (
    MAX_PIXELS,
    cone_weighted_coverage,
    line_aa_area,
    line_aa_area_simple,
    line_aa_weighted,
)
from reference_impl.raster.gupta_sproull import (
    GAUSSIAN_SIGMA,
    distance_filter,
    line_gupta_sproull,
    line_gupta_sproull_simple,
)
from tests.properties import examples

coordinate = st.floats(-20, 20, allow_nan=False).map(lambda v: round(v, 3))
integer = st.integers(-15, 15)


def as_dict(rr, cc, val):
    return {(int(r), int(c)): float(v) for r, c, v in zip(rr, cc, val)}


def as_image(rr, cc, val, shape, offset=0):
    image = np.zeros(shape)
    image[rr + offset, cc + offset] = val
    return image


# ------------------------------------------------------------------ AA-04
def test_line_aa_area_horizontal_centred_on_a_row():
    rr, cc, val = line_aa_area(2, 1, 2, 5)
    assert as_dict(rr, cc, val) == {(2, 1): 0.5, (2, 2): 1.0, (2, 3): 1.0, (2, 4): 1.0,
                                    (2, 5): 0.5}


def test_line_aa_area_horizontal_between_two_rows():
    rr, cc, val = line_aa_area(2.5, 0, 2.5, 2)
    assert as_dict(rr, cc, val) == pytest.approx({(2, 0): 0.25, (3, 0): 0.25, (2, 1): 0.5,
                                                  (3, 1): 0.5, (2, 2): 0.25, (3, 2): 0.25})


def test_line_aa_area_vertical_literal():
    np.testing.assert_allclose(as_image(*line_aa_area(0, 1, 3, 1), (4, 3)),
                               [[0, 0.5, 0], [0, 1, 0], [0, 1, 0], [0, 0.5, 0]])


def test_line_aa_area_diagonal_by_hand():
    # The band |y - x| <= sqrt(2)/2 leaves two corner triangles of legs 1 - sqrt(2)/2 out of
    # the central pixel: sqrt(2) - 1/2. Its edge passes through the centres of (0, 1) and
    # (1, 0), so each keeps half its square minus the cap beyond (0, 0)'s centre.
    got = as_dict(*line_aa_area(0, 0, 2, 2))
    assert got[(1, 1)] == pytest.approx(np.sqrt(2) - 0.5, abs=1e-15)
    assert got[(0, 0)] == pytest.approx(got[(2, 2)], abs=1e-15)
    assert got[(0, 1)] == pytest.approx(got[(1, 0)], abs=1e-15)
    assert sum(got.values()) == pytest.approx(2 * np.sqrt(2), abs=1e-13)


def test_line_aa_area_wider_band():
    got = as_dict(*line_aa_area(1, 0, 1, 3, width=3))
    assert got[(0, 1)] == pytest.approx(1.0) and got[(2, 2)] == pytest.approx(1.0)
    assert sum(got.values()) == pytest.approx(9.0)


def test_line_aa_area_zero_length_is_empty():
    rr, cc, val = line_aa_area(3.5, 2.0, 3.5, 2.0)
    assert len(rr) == len(cc) == len(val) == 0
    assert rr.dtype == np.intp and val.dtype == np.float64


@pytest.mark.parametrize("bad", ["r0", "c0", "r1", "c1"])
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_line_aa_area_rejects_non_finite(bad, value):
    args = dict(r0=0.0, c0=0.0, r1=3.0, c1=4.0)
    args[bad] = value
    with pytest.raises(InvalidInputError, match=bad):
        line_aa_area(**args)
    with pytest.raises(InvalidInputError, match=bad):
        line_aa_weighted(**args)


def test_line_aa_area_rejects_bad_width_and_huge_segments():
    with pytest.raises(InvalidInputError, match="width"):
        line_aa_area(0, 0, 1, 1, width=0)
    with pytest.raises(InvalidInputError, match="width"):
        line_aa_area(0, 0, 1, 1, width=np.nan)
    with pytest.raises(InvalidInputError, match="MAX_PIXELS"):
        line_aa_area(0, 0, 1e12, 3e12)
    with pytest.raises(InvalidInputError, match="c1"):
        line_aa_weighted(0, 0, 0, 1e300)


def test_line_aa_area_far_from_the_origin_keeps_its_precision():
    near = as_dict(*line_aa_area(0.25, 0.5, 3.75, 2.0))
    far = as_dict(*line_aa_area(0.25 + 2**40, 0.5 - 2**41, 3.75 + 2**40, 2.0 - 2**41))
    shifted = {(r - 2**40, c + 2**41): v for (r, c), v in far.items()}
    assert set(shifted) == set(near) and shifted == pytest.approx(near, abs=1e-14)


@settings(max_examples=examples(60), deadline=None)
@given(r0=coordinate, c0=coordinate, r1=coordinate, c1=coordinate,
       width=st.sampled_from([1.0, 0.5, 2.3]))
def test_line_aa_area_conserves_the_band_area(r0, c0, r1, c1, width):
    rr, cc, val = line_aa_area(r0, c0, r1, c1, width)
    length = np.hypot(r1 - r0, c1 - c0)
    assert val.sum() == pytest.approx(length * width, abs=1e-10)
    assert np.all((val > 0) & (val <= 1 + 1e-12))
    assert len(set(zip(rr.tolist(), cc.tolist()))) == len(rr)          # each pixel once


@settings(max_examples=examples(30), deadline=None)
@given(r0=coordinate, c0=coordinate, r1=coordinate, c1=coordinate)
def test_line_aa_area_matches_simple_and_reversed(r0, c0, r1, c1):
    fast = as_dict(*line_aa_area(r0, c0, r1, c1))
    # the simple loop clips in absolute coordinates (rounding ~ p^2 eps), the fast one per pixel
    assert fast == pytest.approx(as_dict(*line_aa_area_simple(r0, c0, r1, c1)), abs=1e-12)
    back = as_dict(*line_aa_area(r1, c1, r0, c0))
    assert set(fast) == set(back) and fast == pytest.approx(back, abs=1e-13)


# ------------------------------------------------------------------ AA-05
def test_cone_weighted_coverage_literal():
    big = [(-5, -5), (5, -5), (5, 5), (-5, 5)]
    np.testing.assert_allclose(cone_weighted_coverage(big, [(0, 0), (5, 0), (5, 5), (7, 0)]),
                               [1.0, 0.5, 0.25, 0.0], atol=1e-12)
    np.testing.assert_allclose(cone_weighted_coverage(big[::-1], [(5, 0)]), [0.5], atol=1e-12)


def test_line_aa_weighted_long_horizontal_line():
    got = as_dict(*line_aa_weighted(0, 0, 0, 40))
    # far from the caps, each column is the infinite band's profile
    assert got[(0, 20)] == pytest.approx(0.7798620491853798, abs=1e-12)
    assert got[(1, 20)] == pytest.approx(got[(-1, 20)], abs=1e-14)
    assert got[(1, 20)] == pytest.approx(0.11006897540731007, abs=1e-12)
    assert (2, 20) not in got                       # the band is 1.5 away: outside the disk
    assert (0, -1) not in got                       # the cap at c = 0 is 1 away from its centre
    assert got[(0, 0)] == pytest.approx(got[(0, 20)] / 2)   # half the disk sees the band
    assert got[(0, 0)] < got[(0, 1)] < got[(0, 20)]


def test_line_aa_weighted_zero_length_is_empty():
    assert len(line_aa_weighted(1.2, 1.2, 1.2, 1.2)[0]) == 0


@settings(max_examples=examples(8), deadline=None)
@given(r0=st.floats(-1.5, 1.5), c0=st.floats(-1.5, 1.5), r1=st.floats(-1.5, 1.5),
       c1=st.floats(-1.5, 1.5))
def test_line_aa_weighted_matches_dense_grid_integral(r0, c0, r1, c1):
    if np.hypot(r1 - r0, c1 - c0) < 1e-3:
        return
    got = as_dict(*line_aa_weighted(r0, c0, r1, c1))
    g = (np.arange(800) + 0.5) / 800 * 2 - 1                 # disk of pixel (0, 0)
    x, y = np.meshgrid(g, g)
    direction = np.array([c1 - c0, r1 - r0]) / np.hypot(c1 - c0, r1 - r0)
    normal = np.array([-direction[1], direction[0]]) / 2
    band = [np.array([c0, r0]) - normal, np.array([c1, r1]) - normal,
            np.array([c1, r1]) + normal, np.array([c0, r0]) + normal]
    inside = polygon_scene(np.array(band))(x, y)
    expected = np.sum(np.maximum(1 - np.hypot(x, y), 0) * inside) * (2 / 800) ** 2 / (np.pi / 3)
    assert got.get((0, 0), 0.0) == pytest.approx(expected, abs=2e-3)


# ------------------------------------------------------------------ AA-06
def test_distance_filter_literal():
    np.testing.assert_allclose(distance_filter([0.0, 0.5, 1.0]),
                               np.exp(-np.array([0, 0.25, 1.0]) / (2 * GAUSSIAN_SIGMA ** 2)))
    np.testing.assert_allclose(distance_filter([0.0, 0.5, 1.0, 1.5, 2.0], "cone"),
                               [0.7798620491853798, 0.5, 0.11006897540731007, 0.0, 0.0],
                               atol=1e-12)
    with pytest.raises(InvalidInputError, match="filter"):
        distance_filter([0.0], "box")
    with pytest.raises(InvalidInputError, match="sigma"):
        distance_filter([0.0], sigma=0)
    with pytest.raises(InvalidInputError, match="distance"):
        distance_filter([np.nan])


def test_line_gupta_sproull_horizontal_literal():
    rr, cc, val = line_gupta_sproull(1, 0, 1, 2)
    side = np.exp(-1 / (2 * GAUSSIAN_SIGMA ** 2))
    np.testing.assert_allclose(as_image(rr, cc, val, (3, 3)),
                               [[side] * 3, [1.0] * 3, [side] * 3])


def test_line_gupta_sproull_diagonal_literal():
    # neighbours across the minor axis are 1/sqrt(2) from the 45-degree line
    got = as_dict(*line_gupta_sproull(0, 0, 2, 2, filter="cone"))
    assert got[(0, 0)] == got[(1, 1)] == got[(2, 2)] == pytest.approx(0.7798620491853798)
    assert got[(1, 0)] == pytest.approx(distance_filter([np.sqrt(0.5)], "cone")[0])
    assert set(got) == {(-1, 0), (0, 0), (1, 0), (0, 1), (1, 1), (2, 1), (1, 2), (2, 2), (3, 2)}


def test_line_gupta_sproull_follows_the_course_tie_break():
    # dy/dx = 1/2: e = 2 dy - dx = 0 at the first step, not > 0: horizontal step first
    rr, cc, val = line_gupta_sproull(0, 0, 1, 2)
    centre = np.arange(len(rr)) % 3 == 1
    assert list(zip(rr[centre].tolist(), cc[centre].tolist())) == [(0, 0), (0, 1), (1, 2)]
    # pixel (0, 1) is at vertical distance 1/2 from the line: D = (1/2) * 2 / sqrt(5)
    assert val[centre][1] == pytest.approx(distance_filter([1 / np.sqrt(5)])[0])


def test_line_gupta_sproull_zero_length_is_one_pixel():
    rr, cc, val = line_gupta_sproull(4, 5, 4, 5)
    assert rr.tolist() == [4] and cc.tolist() == [5] and val.tolist() == [1.0]
    assert line_gupta_sproull(4, 5, 4, 5, filter="cone")[2][0] == pytest.approx(0.77986, abs=1e-5)


def test_line_gupta_sproull_bad_input():
    with pytest.raises(InvalidInputError, match="c0"):
        line_gupta_sproull(0, 0.5, 3, 3)
    with pytest.raises(InvalidInputError, match="r1"):
        line_gupta_sproull(0, 0, np.nan, 3)
    with pytest.raises(InvalidInputError, match="c1"):
        line_gupta_sproull_simple(0, 0, 3, np.inf)
    with pytest.raises(InvalidInputError, match="filter"):
        line_gupta_sproull(0, 0, 3, 3, filter="lanczos")
    with pytest.raises(InvalidInputError, match="MAX_PIXELS"):
        line_gupta_sproull(0, 0, 0, MAX_PIXELS)


@settings(max_examples=examples(80), deadline=None)
@given(r0=integer, c0=integer, r1=integer, c1=integer, filter=st.sampled_from(["gaussian", "cone"]))
def test_line_gupta_sproull_matches_the_course_loop(r0, c0, r1, c1, filter):
    fast = line_gupta_sproull(r0, c0, r1, c1, filter)
    slow = line_gupta_sproull_simple(r0, c0, r1, c1, filter)
    for a, b in zip(fast, slow):
        np.testing.assert_allclose(a, b, atol=1e-15)


@settings(max_examples=examples(60), deadline=None)
@given(r0=integer, c0=integer, r1=integer, c1=integer)
def test_line_gupta_sproull_distances_and_path(r0, c0, r1, c1):
    rr, cc, val = line_gupta_sproull(r0, c0, r1, c1)
    if (r0, c0) == (r1, c1):
        return
    # D from the line equation a x + b y + c = 0 through the end points (x = col, y = row)
    a, b = r1 - r0, -(c1 - c0)
    c = -(a * c0 + b * r0)
    distance = np.abs(a * cc + b * rr + c) / np.hypot(a, b)
    np.testing.assert_allclose(val, distance_filter(distance), atol=1e-12)
    # the centre pixels form the Bresenham path: both end points, one per major step, 8-connected
    centre = np.arange(len(rr)) % 3 == 1
    path = np.stack([rr[centre], cc[centre]], axis=1)
    assert tuple(path[0]) == (r0, c0) and tuple(path[-1]) == (r1, c1)
    assert len(path) == max(abs(r1 - r0), abs(c1 - c0)) + 1
    assert np.all(np.abs(np.diff(path, axis=0)).max(axis=1) == 1)
    assert np.all(distance[centre] <= np.sqrt(0.5) + 1e-12)


@settings(max_examples=examples(25), deadline=None)
@given(r0=coordinate, c0=coordinate, r1=coordinate, c1=coordinate,
       width=st.sampled_from([1.0, 0.3, 2.5]))
def test_line_aa_weighted_finds_every_pixel_of_a_brute_force_scan(r0, c0, r1, c1, width):
    if (r0, c0) == (r1, c1):
        return
    got = as_dict(*line_aa_weighted(r0, c0, r1, c1, width))
    rows = np.arange(np.floor(min(r0, r1)) - 4, np.ceil(max(r0, r1)) + 5)
    cols = np.arange(np.floor(min(c0, c1)) - 4, np.ceil(max(c0, c1)) + 5)
    rr, cc = (a.ravel() for a in np.meshgrid(rows, cols, indexing="ij"))
    p0, p1 = np.array([c0, r0]), np.array([c1, r1])
    direction = (p1 - p0) / np.hypot(*(p1 - p0))
    half = width / 2 * np.array([-direction[1], direction[0]])
    band = [p0 - half, p1 - half, p1 + half, p0 + half]
    everywhere = cone_weighted_coverage(band, np.stack([cc, rr], axis=1))
    expected = {(int(r), int(c)): v for r, c, v in zip(rr, cc, everywhere) if v > 1e-12}
    assert set(got) == set(expected)
    assert got == pytest.approx(expected, abs=1e-13)


# ------------------------------------------------- review fixes: bad input
@pytest.mark.parametrize("draw", [line_gupta_sproull, line_gupta_sproull_simple])
def test_line_gupta_sproull_huge_coordinates_error(draw):
    # 2**63 or 1e300 used to escape as an OverflowError from numpy
    for value in (2 ** 63, 1e300):
        with pytest.raises(InvalidInputError, match="r0"):
            draw(value, 0, value, 5)
    rr, cc, val = draw(2 ** 53 - 3, 0, 2 ** 53, 2)
    assert rr.max() == 2 ** 53 and len(rr) == len(val)


def test_cone_weighted_coverage_bad_input():
    for polygon, centres, name in (([[np.nan, 0], [1, 0], [0, 1]], [(0, 0)], "polygon"),
                                   ("abc", [(0, 0)], "polygon"), ([1, 2, 3], [(0, 0)], "polygon"),
                                   ([[0, 0], [1, 0], [0, 1]], [(0, 0, 0)], "centres"),
                                   ([[0, 0], [1, 0], [0, 1]], [(np.inf, 0)], "centres")):
        with pytest.raises(InvalidInputError, match=name):
            cone_weighted_coverage(polygon, centres)
    big = [(-5, -5), (5, -5), (5, 5), (-5, 5)]
    np.testing.assert_allclose(cone_weighted_coverage(big, (0, 0)), [1.0])


@pytest.mark.parametrize("draw", [line_aa_area, line_aa_weighted])
def test_line_aa_huge_width_error(draw):
    for width in (1e300, 1.7e308):
        with pytest.raises(InvalidInputError, match="width"):
            draw(0, 0, 3, 3, width)
