"""The filling cases' divergence rules (conformance/rules/fill.py) on literal polygons."""
from __future__ import annotations

import numpy as np

from conformance.rules.fill import (
    NEAR_BOUNDARY,
    OFF_BOUNDARY,
    ON_BOUNDARY,
    boundary_rule,
    classify_differences,
    exactly_on_boundary,
    near_collinear_rule,
    on_half_integer_grid,
    predicted_boundary_inside,
    unexplained_differences,
)
from reference_impl.raster.point_in_polygon import point_in_polygon_crossings

SQUARE = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)


def test_exactly_on_boundary_literal():
    np.testing.assert_array_equal(exactly_on_boundary([[2, 0], [4, 4], [2, 0.5], [5, 0]], SQUARE),
                                  [True, True, False, False])


def test_boundary_rule_exact_near_and_off():
    labels = boundary_rule([[2, 0], [2, 1e-12], [2, 0.5], [2, 2]], SQUARE)
    # On the half-integer grid "on" is exact: 1e-12 away is not on (and not exactly decidable,
    # so within the tolerance it is "near").
    np.testing.assert_array_equal(labels, [ON_BOUNDARY, NEAR_BOUNDARY, OFF_BOUNDARY, OFF_BOUNDARY])
    triangle = np.array([[0.1, 0.3], [3.7, 0.9], [1.3, 2.9]])
    midpoint = (triangle[0] + triangle[1]) / 2
    labels = boundary_rule([midpoint, triangle[2], midpoint + [0, 1e-3]], triangle)
    np.testing.assert_array_equal(labels, [NEAR_BOUNDARY, ON_BOUNDARY, OFF_BOUNDARY])


def test_classify_differences_literal():
    reference = np.array([True, False, True, False, True, True])
    oracle = np.array([False, True, False, True, True, False])
    labels = np.array([ON_BOUNDARY, ON_BOUNDARY, NEAR_BOUNDARY, NEAR_BOUNDARY, OFF_BOUNDARY,
                       OFF_BOUNDARY])
    rules, unclassified = classify_differences(reference, oracle, labels)
    assert rules == {"boundary_oracle_inside": 1, "boundary_reference_inside": 1,
                     "near_boundary_rounding": 2}
    assert unclassified == 1


def test_classify_differences_wrong_side_is_unclassified():
    # A closed oracle may say inside on the boundary where the reference does not; the reference
    # saying inside there against it is a real difference, counted (it used to be explained).
    reference = np.array([True, False, True])
    oracle = np.array([False, True, False])
    labels = np.array([ON_BOUNDARY, ON_BOUNDARY, NEAR_BOUNDARY])
    rules, unclassified = classify_differences(reference, oracle, labels,
                                               ("boundary_oracle_inside",))
    assert rules["boundary_reference_inside"] == 1 and unclassified == 1
    np.testing.assert_array_equal(
        unexplained_differences(reference, oracle, labels, ("boundary_oracle_inside",)),
        [True, False, False])
    assert classify_differences(reference, oracle, labels, ())[1] == 2


def test_near_collinear_rule_float_only():
    float_square = np.array([[0.1, 0.1], [2.1, 0.1], [4.1, 0.1 + 1e-12], [4.1, 4.1], [0.1, 4.1]])
    assert near_collinear_rule(float_square)
    assert not near_collinear_rule([[0, 0], [2, 0], [4, 0], [4, 4], [0, 4]])   # integer: exact
    assert not near_collinear_rule([[0.1, 0.1], [4.1, 0.1], [4.1, 4.1], [0.1, 4.1]])


def test_predicted_boundary_inside_half_open_and_strict():
    # The half-open rule on SQUARE (0..4): left and lower edges in, right and upper out; the
    # vertex (0, 0) in (interior towards +y then +x), (4, 0) and (0, 4) and (4, 4) out.
    points = np.array([[0, 2], [4, 2], [2, 0], [2, 4], [0, 0], [4, 0], [0, 4], [4, 4]], float)

    def inside(p):
        return np.all((p > 0) & (p < 4), axis=1)
    np.testing.assert_array_equal(predicted_boundary_inside(inside, points, "half-open"),
                                  [True, False, True, False, True, False, False, False])
    np.testing.assert_array_equal(predicted_boundary_inside(inside, points, "strict"),
                                  np.zeros(8, bool))
    # and it is the reference's FILL-03 rule
    np.testing.assert_array_equal(point_in_polygon_crossings(points, SQUARE),
                                  predicted_boundary_inside(inside, points, "half-open"))


def test_on_half_integer_grid_literal():
    assert on_half_integer_grid([[0, 0.5], [-3, 2]])
    assert not on_half_integer_grid([[0, 0.25]])
    assert on_half_integer_grid(np.zeros((0, 2)))                 # nothing off the grid


def test_boundary_rule_float_polygon_is_near_not_on():
    # off the half-integer grid the float predicate is not trusted: an edge midpoint of a float
    # triangle is "near" (either side's answer is right), never exactly "on"
    triangle = np.array([[0.1, 0.1], [0.3, 0.3], [0.3, 0.1]])
    assert boundary_rule([[0.2, 0.2], [0.2, 0.3]], triangle).tolist() == [NEAR_BOUNDARY,
                                                                          OFF_BOUNDARY]


def test_boundary_rule_vertex_is_on():
    assert boundary_rule(SQUARE, SQUARE).tolist() == [ON_BOUNDARY] * 4


def test_unexplained_differences_off_boundary_always():
    labels = np.array([OFF_BOUNDARY, OFF_BOUNDARY])
    np.testing.assert_array_equal(unexplained_differences([True, False], [False, True], labels),
                                  [True, True])
