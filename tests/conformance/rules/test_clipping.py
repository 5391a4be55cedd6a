"""The clipping cases' divergence rules (conformance/rules/clipping.py) on literal segments."""
from __future__ import annotations

import numpy as np
import pytest

from conformance.rules import clipping as rules
from conformance.rules.clipping import (
    distance_to_window_boundary,
    exact_clip,
    segment_divergence_rule,
)

WINDOW = (0, 0, 2, 2)


def test_segment_divergence_rule_zero_length_in_window():
    p = np.array([1.0, 1.0])
    assert segment_divergence_rule(p, p, (p, p), None, True, WINDOW) == "zero_length_in_window"


def test_segment_divergence_rule_single_point_touch():
    corner = np.array([0.0, 2.0])
    rule = segment_divergence_rule(np.array([-1.0, 1]), np.array([1.0, 3]), (corner, corner), None,
                                   True, WINDOW)
    assert rule == "single_point_touch"


def test_segment_divergence_rule_sub_tolerance_piece():
    graze = (np.array([-1e-16, 2.0]), np.array([0.0, 2.0]))
    assert segment_divergence_rule(np.array([-1.0, 1]), np.array([1.0, 3]), graze, None, True,
                                   WINDOW) == "sub_tolerance_piece"
    # the oracle keeping a tiny piece that the reference dropped
    piece = (np.array([0.0, 2.0]), np.array([1e-12, 2.0]))
    assert segment_divergence_rule(np.array([-1.0, 2]), np.array([1e-12, 2]), None, piece, False,
                                   WINDOW) == "sub_tolerance_piece"


def test_segment_divergence_rule_piece_off_the_segment():
    # A point or tiny piece that the segment does not pass through is a wrong result, whatever
    # its length: the rules must not explain it (they used to, for any covered point).
    corner = np.array([0.0, 2.0])
    assert segment_divergence_rule(np.array([-1.0, 0.5]), np.array([1.0, 0.5]), (corner, corner),
                                   None, True, WINDOW) is None
    p = np.array([1.0, 1.0])
    assert segment_divergence_rule(p, p, (p + 0.5, p + 0.5), None, True, WINDOW) is None
    piece = (np.array([0.0, 2.0]), np.array([1e-12, 2.0]))
    assert segment_divergence_rule(np.zeros(2), np.ones(2), None, piece, False, WINDOW) is None


def test_exact_clip_kinds():
    window = (0.0, 0.0, 2.0, 2.0)
    assert exact_clip((-1, 1), (3, 1), window) == ("piece", 2.0)
    assert exact_clip((-1, 3), (3, 3), window) == ("miss", 0.0)
    assert exact_clip((-1, 1), (1, 3), window) == ("point", 0.0)          # touches (0, 2)
    assert exact_clip((1, 1), (1, 1), window) == ("point", 0.0)           # zero-length, inside
    assert exact_clip((2, 2), (2, 2), window) == ("point", 0.0)           # on a corner
    assert exact_clip((3, 3), (3, 3), window) == ("miss", 0.0)
    assert exact_clip((-1, 2), (3, 2), window) == ("piece", 2.0)          # along the top edge


def test_exact_clip_sees_one_ulp():
    # One ulp beyond the corner the segment misses; exactly through it, a single point.
    window = (0.0, 0.0, 2.0, 2.0)
    assert exact_clip((-1.0, 3.0), (3.0, -1.0), window)[0] == "piece"
    assert exact_clip((1.0, 3.0), (3.0, 1.0), window)[0] == "point"
    assert exact_clip((1.0, 3.0), (3.0, np.nextafter(1.0, 2.0)), window)[0] == "miss"


def test_segment_divergence_rule_unexplained():
    point = np.array([1.0, 1.0])
    inner = (point, point + 1e-12)                   # tiny, but far from the boundary
    assert segment_divergence_rule(point, point, inner, None, True, WINDOW) is None
    long_piece = (np.array([0.0, 1.0]), np.array([2.0, 1.0]))
    assert segment_divergence_rule(point, point, long_piece, None, True, WINDOW) is None
    assert segment_divergence_rule(point, point, None, long_piece, True, WINDOW) is None
    assert segment_divergence_rule(point, point, (point, point), None, False, WINDOW) is None
    assert segment_divergence_rule(point, point, None, None, True, WINDOW) is None


def test_distance_to_window_boundary():
    np.testing.assert_allclose(distance_to_window_boundary([[1, 1], [0, 1], [0.5, 1.9]], WINDOW),
                               [1, 0, 0.1])


def test_exact_clip_3d_kinds():
    box = (0.0, 0.0, 0.0, 2.0, 2.0, 2.0)
    assert rules.exact_clip_3d((1, 1, -1), (1, 1, 3), box) == ("piece", 2.0)
    assert rules.exact_clip_3d((3, 1, 1), (4, 1, 1), box) == ("miss", 0.0)
    assert rules.exact_clip_3d((2, 2, 2), (3, 3, 3), box) == ("point", 0.0)     # touches a corner
    assert rules.exact_clip_3d((1, 1, 1), (1, 1, 1), box) == ("point", 0.0)


def test_segment_divergence_rule_3d_literal():
    box = (0.0, 0.0, 0.0, 2.0, 2.0, 2.0)
    corner = np.array([2.0, 2.0, 2.0])
    a, b = np.array([3.0, 1.0, 1.0]), corner                # touches the box at its corner
    assert rules.segment_divergence_rule_3d(a, b, (corner, corner), None, box) == "single_point"
    tiny = (corner, corner - 1e-12)
    assert rules.segment_divergence_rule_3d(a, b, None, tiny, box) == "sub_tolerance_piece"
    off = (np.array([1.0, 1.0, 1.0]),) * 2                  # a point, but not on the segment
    assert rules.segment_divergence_rule_3d(a, b, off, None, box) is None
    assert rules.segment_divergence_rule_3d(a, b, None, None, box) is None
    long_piece = (np.array([2.0, 1.5, 1.5]), corner)          # on the segment, but not tiny
    assert rules.segment_divergence_rule_3d(a, b, long_piece, None, box) is None


def test_distance_to_box_surface_inside_and_outside():
    box = (0, 0, 0, 2, 2, 2)
    np.testing.assert_allclose(rules.distance_to_box_surface([[1, 1, 1], [1, 1, 0], [1, 1, 5],
                                                        [3, 3, 1]], box), [1, 0, 3, np.sqrt(2)])


def test_kept_outside_counts_ends_an_ulp_out():
    inside = (np.array([0.0, 0.0]), np.array([2.0, 1.0]))
    ulp_out = (np.array([0.0, 0.0]), np.array([np.nextafter(2.0, 3.0), 1.0]))
    assert rules.kept_outside([inside, None], WINDOW) == 0
    assert rules.kept_outside([inside, ulp_out, ulp_out], WINDOW) == 2


def test_kept_outside_nothing_kept():
    assert rules.kept_outside([None, None], WINDOW) == 0


def test_relative_area_error_either_order():
    assert rules.relative_area_error(4.0, 3.0) == 0.25
    assert rules.relative_area_error(3.0, 4.0) == 0.25
    assert rules.relative_area_error(0.0, 0.0) == 0.0
    assert rules.relative_area_error(0.0, 1.0) == 1.0


def test_relative_area_error_literal():
    assert rules.relative_area_error(0.0, 0.0) == 0
    assert rules.relative_area_error(1.0, 1.0 + 1e-10) == pytest.approx(1e-10 / (1 + 1e-10))
    assert rules.relative_area_error(1e-3, 0.0) == 1

