"""HSR-04: Warnock's subdivision: the course's cases, the subdivision depth, the result."""
from __future__ import annotations

import numpy as np

from conformance.scenes import scene
from reference_impl.visibility.algorithms import render_buffers
from reference_impl.visibility.warnock import warnock
from tests.reference_impl.visibility.hsr_cases import (
    CROSS,
    CROSS_DEPTH,
    CROSS_IDS,
    TWO,
    TWO_FRONT_0,
    orthographic,
)


def test_warnock_empty_image_is_one_empty_quadrant():
    result = warnock(np.zeros((0, 3, 2)), np.zeros((0, 3)), np.zeros((0, 3)), 8, 8)
    assert result.statistics["empty"] == 1 and result.statistics["depth"] == 0
    assert (result.triangle == -1).all()


def test_warnock_single_polygon_drawn_at_once():
    result = warnock(TWO[:1], *orthographic([[1.0] * 3]), 6, 6)
    assert result.statistics["single"] == 1 and result.statistics["levels"] == [1]
    np.testing.assert_array_equal(result.triangle, np.where(TWO_FRONT_0 == 0, 0, -1))


def test_warnock_surrounding_polygon_in_front():
    # a triangle covering the whole 8 x 8 image, in front of a small one: filled at level 0
    screen = np.array([[[-1, -1], [30, -1], [-1, 30]], [[2, 2], [5, 2], [2, 5]]], float)
    result = warnock(screen, *orthographic([[1.0] * 3, [2.0] * 3]), 8, 8)
    assert result.statistics["surrounding"] == 1 and result.statistics["depth"] == 0
    assert (result.triangle == 0).all()
    # behind the small one, it no longer hides everything: subdivide
    behind = warnock(screen, *orthographic([[3.0] * 3, [2.0] * 3]), 8, 8)
    assert behind.statistics["subdivided"] >= 1 and behind.statistics["depth"] > 0


def test_warnock_interpenetration_down_to_pixels():
    result = warnock(CROSS, *orthographic(CROSS_DEPTH), 8, 8)
    np.testing.assert_array_equal(result.triangle, CROSS_IDS)
    assert result.statistics["pixel"] > 0 and result.statistics["depth"] == 3   # 8 = 2^3
    assert result.statistics["levels"][0] == 1 and result.statistics["levels"][1] == 4


def test_warnock_deep_scene_reaches_single_pixels():
    _, buffers, _ = render_buffers(scene("warnock_deep"), warnock)
    assert buffers.statistics["depth"] == 8 and buffers.statistics["pixel"] > 1000
