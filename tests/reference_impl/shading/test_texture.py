"""SHADE-04: checkerboards, wrap modes, nearest and bilinear lookups, affine weights, images."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.scene.image_files import read_image
from reference_impl.scene.model import Texture
from reference_impl.shading.texture import (
    checkerboard,
    sample,
    sample_bilinear,
    sample_nearest,
    screen_weights,
    wrap_index,
)
from tests.properties import examples

RAMP = np.array([[[0.0] * 3, [1.0] * 3, [2.0] * 3, [3.0] * 3]]) / 3      # 1 x 4, grey ramp


def test_checkerboard_literal():
    board = checkerboard(4, 4, squares=(2, 2), colors=((1, 0, 0), (0, 0, 1)))
    np.testing.assert_array_equal(board[..., 0], [[1, 1, 0, 0], [1, 1, 0, 0], [0, 0, 1, 1],
                                                  [0, 0, 1, 1]])


def test_checkerboard_rejects_empty():
    with pytest.raises(InvalidInputError):
        checkerboard(0, 4)


@pytest.mark.parametrize("mode, expected", [
    ("repeat", [2, 3, 0, 1, 2, 3, 0, 1]),
    ("clamp", [0, 0, 0, 1, 2, 3, 3, 3]),
    ("mirror", [1, 0, 0, 1, 2, 3, 3, 2]),
])
def test_wrap_index_literal(mode, expected):
    assert wrap_index(np.arange(-2, 6), 4, mode).tolist() == expected


def test_wrap_index_unknown_mode():
    with pytest.raises(InvalidInputError, match="wrap"):
        wrap_index(np.array([0]), 4, "border")


def test_sample_nearest_texel_squares():
    uv = np.array([[0.0, 0.5], [0.249, 0.5], [0.25, 0.5], [0.99, 0.5], [1.01, 0.5]])
    assert (sample_nearest(RAMP, uv)[:, 0] * 3).round(9).tolist() == [0, 0, 1, 3, 0]


def test_sample_nearest_v_counts_from_the_bottom():
    image = np.array([[[1.0] * 3], [[0.0] * 3]])          # 2 rows: top white, bottom black
    assert sample_nearest(image, np.array([[0.5, 0.25], [0.5, 0.75]]))[:, 0].tolist() == [0, 1]


def test_sample_bilinear_between_centres():
    # texel centres at u = 1/8, 3/8, 5/8, 7/8; u = 1/4 lies halfway between the first two
    uv = np.array([[0.125, 0.5], [0.25, 0.5], [0.3125, 0.5]])
    np.testing.assert_allclose(sample_bilinear(RAMP, uv, "clamp")[:, 0] * 3, [0.0, 0.5, 0.75])


def test_sample_bilinear_repeat_blends_across_the_seam():
    # u = 0 lies halfway between the last texel (3) and the first (0) when repeated
    np.testing.assert_allclose(sample_bilinear(RAMP, np.array([[0.0, 0.5]]), "repeat")[:, 0] * 3,
                               [1.5])
    np.testing.assert_allclose(sample_bilinear(RAMP, np.array([[0.0, 0.5]]), "clamp")[:, 0] * 3,
                               [0.0])


@settings(max_examples=examples(50))
@given(st.integers(0, 3), st.integers(-3, 3))
def test_sample_bilinear_at_a_texel_centre_is_nearest(column, tile):
    uv = np.array([[(column + 0.5) / 4 + tile, 0.5]])
    np.testing.assert_allclose(sample_bilinear(RAMP, uv), sample_nearest(RAMP, uv), atol=1e-12)


def test_sample_uses_the_textures_filter():
    uv = np.array([[0.25, 0.5]])
    assert sample(Texture(RAMP, "nearest"), uv)[0, 0] * 3 == pytest.approx(1.0)
    assert sample(Texture(RAMP, "bilinear"), uv)[0, 0] * 3 == pytest.approx(0.5)
    with pytest.raises(InvalidInputError, match="filter"):
        sample(Texture(RAMP, "cubic"), uv)


def test_screen_weights_undo_the_perspective_correction():
    lam = np.array([[0.2, 0.3, 0.5]])
    inv_w = np.array([[1.0, 0.5, 0.25]])
    correct = lam * inv_w / (lam * inv_w).sum()
    np.testing.assert_allclose(screen_weights(correct, inv_w), lam)


def test_read_image_ppm_binary_and_text(tmp_path):
    binary = tmp_path / "a.ppm"
    binary.write_bytes(b"P6\n# comment\n2 1\n255\n" + bytes([255, 0, 0, 0, 0, 51]))
    np.testing.assert_allclose(read_image(binary), [[[1, 0, 0], [0, 0, 0.2]]])
    text = tmp_path / "b.pgm"
    text.write_text("P2 2 1 4\n0 4\n")
    np.testing.assert_allclose(read_image(text), [[[0, 0, 0], [1, 1, 1]]])


def test_read_image_truncated_ppm(tmp_path):
    path = tmp_path / "bad.ppm"
    path.write_bytes(b"P6 2 2 255\n" + bytes(5))
    with pytest.raises(InvalidInputError, match="expected 12 pixel values"):
        read_image(path)
