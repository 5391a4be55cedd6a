"""VIEW-06: the viewport transform from NDC (y up) to screen pixels (row 0 at the top, y down)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.camera.viewport import screen_from_ndc
from reference_impl.errors import InvalidInputError
from tests.properties import examples


def to_screen(width, height, x_ndc, y_ndc, z_ndc=0.0):
    return screen_from_ndc(width, height) @ [x_ndc, y_ndc, z_ndc, 1.0]


def test_screen_from_ndc_literal_matrix():
    np.testing.assert_array_equal(screen_from_ndc(640, 480),
                                  [[320, 0, 0, 320], [0, -240, 0, 240], [0, 0, 1, 0],
                                   [0, 0, 0, 1]])


@pytest.mark.parametrize("x_ndc, y_ndc, expected", [
    (-1, 1, [0, 0]),          # NDC top-left is the screen origin
    (1, -1, [8, 6]),          # NDC bottom-right is (W, H)
    (-1, -1, [0, 6]),         # y flipped
    (1, 1, [8, 0]),
    (0, 0, [4, 3]),           # the centre
])
def test_screen_from_ndc_corners(x_ndc, y_ndc, expected):
    assert to_screen(8, 6, x_ndc, y_ndc)[:2].tolist() == expected


def test_screen_from_ndc_pixel_centres():
    # pixel (row r, col c) has its centre at x = c + 0.5, y = r + 0.5: NDC of pixel (0, 0)'s
    # centre in a 4x2 image is (-1 + 0.5 * 2 / 4, 1 - 0.5 * 2 / 2) = (-0.75, 0.5)
    np.testing.assert_array_equal(to_screen(4, 2, -0.75, 0.5)[:2], [0.5, 0.5])


def test_screen_from_ndc_keeps_depth_and_w():
    np.testing.assert_array_equal(to_screen(10, 10, 0.2, 0.4, -0.7)[2:], [-0.7, 1.0])


@settings(max_examples=examples(50), deadline=None)
@given(st.integers(1, 4096), st.integers(1, 4096), st.floats(-1, 1), st.floats(-1, 1))
def test_screen_from_ndc_inside_ndc_is_inside_the_image(width, height, x_ndc, y_ndc):
    x, y = to_screen(width, height, x_ndc, y_ndc)[:2]
    assert 0 <= x <= width and 0 <= y <= height
    assert x == pytest.approx((x_ndc + 1) * width / 2)
    assert y == pytest.approx((1 - y_ndc) * height / 2)


@pytest.mark.parametrize("width, height, name", [(np.nan, 4, "width"), (0, 4, "width"),
                                                 (-3, 4, "width"), (2.5, 4, "width"),
                                                 (4, np.inf, "height"), (4, 0, "height")])
def test_screen_from_ndc_bad_input(width, height, name):
    with pytest.raises(InvalidInputError, match=f"^{name}"):
        screen_from_ndc(width, height)
