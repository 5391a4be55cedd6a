"""Metrics: silhouette with edge classification, ids, depth, colour, on literal arrays."""
from __future__ import annotations

import numpy as np
import pytest

from conformance.judging import metrics


def test_silhouette_splits_edge_and_outside_mismatches():
    reference = np.zeros((4, 4), bool)
    reference[1:3, 1:3] = True
    oracle = reference.copy()
    oracle[0, 0] = True            # its centre (0.5, 0.5) lies on the edge below
    oracle[3, 3] = True            # far from any edge
    edges = np.array([[[0.0, 0.5], [1.0, 0.5]]])
    result = metrics.silhouette(reference, oracle, edges)
    assert result == {"silhouette.mismatch": 2, "silhouette.mismatch_on_edge": 1,
                      "silhouette.mismatch_outside_edge": 1, "silhouette.iou": 4 / 6}


def test_silhouette_epsilon_boundary():
    reference, oracle = np.zeros((1, 1), bool), np.ones((1, 1), bool)
    just_in = np.array([[[0.0, 0.5 + metrics.EDGE_EPSILON_PX],
                         [1.0, 0.5 + metrics.EDGE_EPSILON_PX]]])
    just_out = just_in + [0.0, 1e-6]
    assert metrics.silhouette(reference, oracle, just_in)["silhouette.mismatch_on_edge"] == 1
    assert metrics.silhouette(reference, oracle, just_out)["silhouette.mismatch_outside_edge"] == 1


def test_ids_depth_tie_is_explained():
    ref_ids, ora_ids = np.array([[0, 1]]), np.array([[1, 0]])
    ref_depth = np.array([[2.0, 2.0]])
    ora_depth = np.array([[2.0 * (1 + 5e-5), 3.0]])
    result = metrics.ids(ref_ids, ora_ids, ref_depth, ora_depth)
    assert result["ids.mismatch"] == 2
    assert result["ids.mismatch_depth_tie"] == 1 and result["ids.mismatch_unexplained"] == 1


def test_depth_errors_over_common_pixels():
    ref = np.array([[1.0, 2.0, np.inf]])
    ora = np.array([[1.1, 2.0, 5.0]])
    result = metrics.depth(ref, ora)
    assert result["depth.pixels"] == 2
    assert result["depth.max_abs"] == pytest.approx(0.1)
    assert result["depth.max_rel"] == pytest.approx(0.1)
    assert result["depth.rmse"] == pytest.approx(np.sqrt(0.01 / 2))
    assert np.isnan(metrics.depth(ref[:, 2:], ora[:, 2:])["depth.max_rel"])


def test_color_identical_and_different():
    image = np.random.default_rng(0).random((16, 16, 3))
    same = metrics.color(image, image)
    assert same["color.ssim"] == pytest.approx(1.0) and same["color.psnr"] == float("inf")
    darker = metrics.color(image, image * 0.5)
    assert darker["color.ssim"] < 0.9 and darker["color.max_abs"] == pytest.approx(
        (image * 0.5).max())


def test_explained_pixels_edge_and_depth_tie_only():
    ref_ids = np.array([[0, 0, 1, -1]])
    ora_ids = np.array([[0, -1, 0, 1]])
    ref_depth = np.array([[2.0, 2.0, 2.0, np.inf]])
    ora_depth = np.array([[2.0, np.inf, 2.0 * (1 + 1e-5), 3.0]])
    edges = np.array([[[1.5, 0.0], [1.5, 1.0]]])        # through the centre of column 1
    explained = metrics.explained_pixels(ref_ids, ora_ids, ref_depth, ora_depth, edges)
    # column 1: on an edge; column 2: both see something at the same depth; column 3: the
    # oracle sees an object the reference does not, far from any edge: not explained.
    np.testing.assert_array_equal(explained, [[False, True, True, False]])


def test_ids_relabelled_object_is_not_a_depth_tie():
    # Two objects drawn under each other's ids: the same depth at every pixel, but neither
    # renderer shows the other's id next to the pixel, so nothing crosses there.
    ref_ids = np.repeat([[0, 0, 0, 1, 1, 1]], 3, axis=0)
    depth = np.full(ref_ids.shape, 2.0)
    measured = metrics.ids(ref_ids, 1 - ref_ids, depth, depth)
    assert measured["ids.mismatch_depth_tie"] == 6      # only along the shared border
    assert measured["ids.mismatch_unexplained"] == 12


def test_single_window_ssim_matches_skimage_on_one_window():
    # An 11 x 11 image with an 11-pixel uniform window has one valid window: the whole image.
    from skimage.metrics import structural_similarity

    from conformance.judging.metrics import single_window_ssim
    rng = np.random.default_rng(7)
    a, b = rng.random((11, 11)), rng.random((11, 11))
    expected = structural_similarity(a, b, win_size=11, gaussian_weights=False, data_range=1.0,
                                     use_sample_covariance=False)
    assert single_window_ssim(a, b) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("side", [1, 2, 6, 10])
def test_ssim_small_images_do_not_fail(side):
    from conformance.judging.metrics import ssim
    rng = np.random.default_rng(side)
    image = rng.random((side, side + 1, 3))
    assert ssim(image, image) == 1.0
    assert ssim(image, 1 - image) < 1.0
