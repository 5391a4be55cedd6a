"""HSR-02: the painter's algorithm, Newell's tests in the course's order, moves and splitting."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

from conformance.scenes import scene
from reference_impl.errors import InvalidInputError
from reference_impl.visibility.algorithms import compare_buffers, render_buffers
from reference_impl.visibility.painter import (
    newell_test,
    painter,
    painter_simple,
    projections_disjoint,
)
from reference_impl.visibility.polygons import triangle_pieces
from reference_impl.visibility.zbuffer import zbuffer
from tests.properties import examples
from tests.reference_impl.visibility.hsr_cases import (
    CROSS,
    CROSS_DEPTH,
    CROSS_IDS,
    orthographic,
    triangle_sets,
)


@pytest.mark.parametrize("function", [painter, painter_simple])
def test_painter_interpenetration_split(function):
    result = function(CROSS, *orthographic(CROSS_DEPTH), 8, 8)
    np.testing.assert_array_equal(result.triangle, CROSS_IDS)
    assert result.statistics["splits"] == 1 and result.statistics["no_order"] == 1
    unsplit = function(CROSS, *orthographic(CROSS_DEPTH), 8, 8, split=False)
    assert (unsplit.triangle != CROSS_IDS).sum() > 0
    assert unsplit.statistics["splits"] == 0 and unsplit.statistics["unresolved"] > 0


def _pieces(screen, depth):
    return triangle_pieces(np.array(screen, float), *orthographic(depth))


@pytest.mark.parametrize("screen, depth, expected", [
    ([[[0, 0], [2, 0], [0, 2]], [[4, 0], [6, 0], [4, 2]]], [[3.0] * 3, [2.0] * 3], 1),
    ([[[0, 0], [6, 0], [0, 2]], [[0, 4], [6, 4], [0, 6]]], [[3.0] * 3, [2.0] * 3], 2),
    ([[[0, 0], [6, 0], [0, 6]], [[0, 0], [6, 0], [0, 6]]], [[3.0] * 3, [2.0] * 3], 3),
    # P (z = 1 + x) crosses Q's plane z = 2, but Q lies in front of P's plane: test 4
    ([[[0, 0], [8, 0], [0, 8]], [[1, 1], [2, 1], [1, 2]]], [[1.0, 9.0, 1.0], [2.0] * 3], 4),
    # on either side of the line x + y = 4, boxes overlapping, planes crossing: test 5
    ([[[0, 0], [4, 0], [0, 4]], [[4, 4], [4, 1], [1, 4]]], [[1.0, 5.0, 1.0], [2.0, 2.0, 5.0]], 5),
    # the near one over the far one: all fail
    ([[[0, 0], [6, 0], [0, 6]], [[0, 0], [6, 0], [0, 6]]], [[2.0] * 3, [3.0] * 3], 0),
])
def test_newell_test_in_the_course_order(screen, depth, expected):
    pieces, planes = _pieces(screen, depth)
    assert newell_test(pieces[0], pieces[1], planes) == expected


def test_newell_test_first_passing_test_wins():
    # side by side in x AND behind: the cheaper x test decides
    pieces, planes = _pieces([[[0, 0], [2, 0], [0, 6]], [[4, 0], [6, 0], [4, 6]]],
                             [[3.0] * 3, [2.0] * 3])
    assert newell_test(pieces[0], pieces[1], planes) == 1


def test_projections_disjoint_touching_and_containing():
    triangle = np.array([[0, 0], [4, 0], [0, 4]], float)
    assert projections_disjoint(triangle, np.array([[4, 4], [4, 0], [0, 4]], float))  # an edge
    assert not projections_disjoint(triangle, triangle * 0.25 + 0.5)                  # inside
    assert not projections_disjoint(triangle * 0.25 + 0.5, triangle)


def test_painter_cyclic_overlap_scene():
    # three polygons each over the next: no order of whole polygons is right
    cyclic = scene("cyclic_overlap")
    _, reference, _ = render_buffers(cyclic, zbuffer)
    _, whole, _ = render_buffers(cyclic, lambda *a: painter(*a, split=False))
    _, pieces, _ = render_buffers(cyclic, painter)
    assert compare_buffers(whole, reference)["unexplained"] > 100
    assert compare_buffers(pieces, reference)["mismatch"] == 0
    assert pieces.statistics["splits"] >= 1 and pieces.statistics["unresolved"] == 0
    assert whole.statistics["unresolved"] >= 1


@settings(max_examples=examples(25), deadline=None)
@given(triangle_sets(max_triangles=4, size=8))
def test_painter_vectorised_equals_simple(case):
    a, b = painter_simple(*case), painter(*case)
    np.testing.assert_array_equal(a.triangle, b.triangle)
    np.testing.assert_array_equal(a.depth, b.depth)
    assert a.statistics == b.statistics


def test_newell_order_refuses_a_sort_that_does_not_settle(monkeypatch):
    # A test that always fails (no pair ever decided) with splitting off: every pair is resolved
    # by moving Q ahead, again and again in the cycle branch; the budget ends it in one line.
    import reference_impl.visibility.painter as painter_module
    monkeypatch.setattr(painter_module, "newell_test", lambda p, q, planes: 0)
    monkeypatch.setattr(painter_module, "MAX_STEPS_PER_POLYGON", 1)
    screen = np.array([[[0, 0], [8, 0], [0, 8]], [[1, 1], [9, 1], [1, 9]],
                       [[2, 2], [10, 2], [2, 10]]], float)
    depth = np.array([[1.0, 2.0, 3.0], [3.0, 1.0, 2.0], [2.0, 3.0, 1.0]])
    with pytest.raises(InvalidInputError, match="^painter: the depth sort has not settled"):
        painter_module.painter_simple(screen, 1.0 / depth, np.ones((3, 3)), 12, 12)
