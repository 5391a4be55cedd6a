"""The line and circle cases' divergence rules (conformance/rules/lines.py) on literal
segments and pixel sets."""
from __future__ import annotations

import numpy as np

from conformance.rules.lines import (
    half_up_rule,
    is_midpoint_tie,
    pixels_far_from,
    predicted_tie_pixels,
    tie_step_rule,
)


def test_is_midpoint_tie_literal():
    # major 4, minor 1: ideal offsets 0, .25, .5, .75, 1
    np.testing.assert_array_equal(is_midpoint_tie(np.arange(5), 4, 1),
                                  [False, False, True, False, False])
    # odd major: never a tie; zero-length: never a tie
    assert not is_midpoint_tie(np.arange(8), 7, 3).any()
    assert not is_midpoint_tie(0, 0, 0)


def test_tie_step_rule_literal():
    # at the tie of (0,0)-(1,4) the reference keeps offset 0, skimage takes 1
    assert tie_step_rule(2, 4, 1, 0, 1)
    assert not tie_step_rule(2, 4, 1, 1, 0)           # the other way round
    assert not tie_step_rule(1, 4, 1, 0, 1)           # not a tie
    assert not tie_step_rule(2, 4, 1, 0, 2)           # not the two candidates


def test_half_up_rule_only_negative_minor_axis():
    assert half_up_rule(2, 4, 1, -1, 0, 1)
    assert not half_up_rule(2, 4, 1, 1, 0, 1)


def test_predicted_tie_pixels_literal():
    # (0,0)-(1,4): one tie at k = 2 (two differing pixels); (0,0)-(3,9): odd major, none;
    # (0,0)-(-1,4): the minor axis runs negative; zero-length: none
    segments = np.array([[0, 0, 1, 4], [0, 0, 3, 9], [0, 0, -1, 4], [5, 5, 5, 5]])
    assert predicted_tie_pixels(segments) == 4
    assert predicted_tie_pixels(segments, minor_sign=-1) == 2
    assert predicted_tie_pixels(segments, minor_sign=1) == 2


def test_predicted_tie_pixels_counts_every_tie_of_a_steep_segment():
    # (0,0)-(6,1) steep: minor 1, major 6, tie at k = 3 only; (0,0)-(8,2): ties at k = 2, 6
    assert predicted_tie_pixels(np.array([[0, 0, 6, 1]])) == 2
    assert predicted_tie_pixels(np.array([[0, 0, 8, 2]])) == 4


def test_pixels_far_from_literal():
    square = (np.array([0, 0, 1, 1]), np.array([0, 1, 0, 1]))
    assert pixels_far_from(square, square) == 0
    assert pixels_far_from((np.array([2, 3, 3]), np.array([2, 0, 3])), square) == 2
    assert pixels_far_from((np.array([5]), np.array([5])), (np.array([]), np.array([]))) == 1
    assert pixels_far_from((np.array([]), np.array([])), square) == 0


def test_pixels_far_from_counts_distinct_pixels():
    twice = (np.array([4, 4]), np.array([4, 4]))
    assert pixels_far_from(twice, (np.array([0]), np.array([0]))) == 1


def test_tie_step_rule_every_tie_of_a_segment():
    # (0,0)-(2,8): ties at k = 2 and 6 (near offsets 0 and 1), each excused only as near/near+1
    k = np.array([2, 6, 2, 6])
    assert tie_step_rule(k, 8, 2, [0, 1, 1, 2], [1, 2, 2, 3]).tolist() == [True, True, False,
                                                                             False]


def test_half_up_rule_needs_a_tie():
    assert not half_up_rule(1, 4, 1, -1, 0, 1)
