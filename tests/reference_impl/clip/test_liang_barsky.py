"""CLIP-04: Liang-Barsky parametric clipping."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.clip import liang_barsky, liang_barsky_simple, point_in_window
from reference_impl.errors import InvalidInputError

WINDOW = (0, 0, 2, 2)
coordinate = st.floats(-5, 5, allow_nan=False)
point = st.tuples(coordinate, coordinate)


def as_lists(result):
    return None if result is None else [q.tolist() for q in result]


@pytest.mark.parametrize("p0, p1, expected", [
    ((-1, 0.5), (3, 0.5), [[0, 0.5], [2, 0.5]]),          # horizontal: left then right
    ((3, 0.5), (-1, 0.5), [[2, 0.5], [0, 0.5]]),          # direction kept
    ((1, -1), (1, 3), [[1, 0], [1, 2]]),                  # vertical: bottom then top
    ((-1, -1), (3, 3), [[0, 0], [2, 2]]),                 # bottom = left = 1/4, top = right = 3/4
    ((0.5, -1), (2.5, 1), [[1.5, 0], [2, 0.5]]),          # bottom (t = 1/2), right (t = 3/4)
    ((0.5, 0.5), (1.5, 1), [[0.5, 0.5], [1.5, 1]]),       # no cut
    ((-1, 0), (3, 0), [[0, 0], [2, 0]]),                  # along the bottom edge (p = 0, q = 0)
    ((-1, 1), (1, 3), [[0, 2], [0, 2]]),                  # t_enter == t_exit: a corner, kept
    ((-1, 1), (0, 1), [[0, 1], [0, 1]]),                  # ends on the left edge
    ((1, 1), (1, 1), [[1, 1], [1, 1]]),                   # zero length inside: all p = 0
    ((3, 3), (3, 3), None),                               # zero length outside: some q < 0
    ((-1, 3), (3, 3), None),                              # parallel to the top, above it
    ((-1, 1.5), (1.5, 4), None),                          # t_enter (left, 0.4) > t_exit (top, 0.2)
    ((3, 1.5), (1.5, 3), None),                           # misses the corner (2, 2)
    ((0.5, 0.5), (0.5, -3), [[0.5, 0.5], [0.5, 0]]),      # starts inside
])
def test_liang_barsky_simple_literal(p0, p1, expected):
    assert as_lists(liang_barsky_simple(p0, p1, WINDOW)) == expected


def test_liang_barsky_simple_ends_exactly_on_the_boundary():
    # 0.1 is not a binary fraction: p0 + t d misses x = 0.3 by an ulp without the snap.
    q0, q1 = liang_barsky_simple((0.0, 0.1), (1.0, 0.7), (0.3, 0.0, 0.7, 1.0))
    assert q0[0] == 0.3 and q1[0] == 0.7


def test_liang_barsky_simple_huge_coordinates():
    assert (as_lists(liang_barsky_simple((-1e300, 0.5), (1e300, 0.5), WINDOW))
            == [[0, 0.5], [2, 0.5]])
    assert (as_lists(liang_barsky_simple((0.5, 1e300), (0.5, -1e300), WINDOW))
            == [[0.5, 2], [0.5, 0]])
    q0, q1 = liang_barsky_simple((-1e300, -1e300), (1e300, 1e300), WINDOW)
    assert point_in_window([q0, q1], WINDOW).all()   # accurate to a few ulps of 1e300 only
    with pytest.raises(InvalidInputError, match="p0: coordinates must not exceed"):
        liang_barsky_simple((-1e301, 0), (1, 0), WINDOW)


def test_liang_barsky_simple_nearly_parallel_no_overflow():
    with np.errstate(all="raise"):
        assert liang_barsky_simple((-1, 3), (3, 3 + 5e-324), WINDOW) is None
        assert (as_lists(liang_barsky_simple((-1, 1), (3, 1 + 5e-324), WINDOW))
                == [[0, 1], [2, 1]])


@pytest.mark.parametrize("p0, p1, window, name", [
    ((np.nan, 0), (1, 1), WINDOW, "p0"), ((0, 0), (1, -np.inf), WINDOW, "p1"),
    ((0,), (1, 1), WINDOW, "p0"), ((0, 0), (1, 1, 1), WINDOW, "p1"),
    ((0, 0), (1, 1), (0, 2, 2, 0), "window"), ((0, 0), (1, 1), [[0, 0], [2, 2]], "window")])
def test_liang_barsky_simple_bad_input(p0, p1, window, name):
    with pytest.raises(InvalidInputError, match=name):
        liang_barsky_simple(p0, p1, window)


def test_liang_barsky_matches_liang_barsky_simple():
    rng = np.random.default_rng(4)
    p0, p1 = rng.uniform(-3, 5, (2000, 2)), rng.uniform(-3, 5, (2000, 2))
    p1[:100] = p0[:100]
    p1[100:200, 1] = p0[100:200, 1]                                    # horizontal
    p0[200:300] = np.round(p0[200:300])                                # ties between boundaries
    p1[200:300] = 2 * np.round(p1[200:300] / 2)
    accepted, q0, q1 = liang_barsky(p0, p1, WINDOW)
    for i in range(len(p0)):
        scalar = liang_barsky_simple(p0[i], p1[i], WINDOW)
        assert accepted[i] == (scalar is not None)
        if scalar is None:
            assert np.isnan(q0[i]).all() and np.isnan(q1[i]).all()
        else:
            np.testing.assert_array_equal([q0[i], q1[i]], scalar)


def test_liang_barsky_empty():
    accepted, q0, q1 = liang_barsky(np.empty((0, 2)), np.empty((0, 2)), WINDOW)
    assert accepted.shape == (0,) and q0.shape == q1.shape == (0, 2)


def test_liang_barsky_bad_input():
    with pytest.raises(InvalidInputError, match="p0, p1: expected the same number"):
        liang_barsky([[0, 0], [1, 1]], [[1, 1]], WINDOW)
    with pytest.raises(InvalidInputError, match="p0"):
        liang_barsky([[np.inf, 0]], [[1, 1]], WINDOW)
    with pytest.raises(InvalidInputError, match="window"):
        liang_barsky([[0, 0]], [[1, 1]], (0, 0, -1, 2))


@settings(max_examples=300, deadline=None)
@given(point, point)
def test_liang_barsky_simple_inside_and_on_the_segment(p0, p1):
    result = liang_barsky_simple(p0, p1, WINDOW)
    if result is None:
        return
    q0, q1 = result
    assert point_in_window([q0, q1], WINDOW).all()
    a, d = np.asarray(p0), np.subtract(p1, p0)
    for q in (q0, q1):
        assert abs(d[0] * (q - a)[1] - d[1] * (q - a)[0]) <= 1e-12 * (1 + np.dot(d, d))
        assert np.all(q >= np.minimum(p0, p1) - 1e-12) and np.all(q <= np.maximum(p0, p1) + 1e-12)
    assert np.dot(q1 - q0, d) >= -1e-12 * np.dot(d, d)


@settings(max_examples=100, deadline=None)
@given(st.tuples(st.floats(0, 2), st.floats(0, 2)), st.tuples(st.floats(0, 2), st.floats(0, 2)))
def test_liang_barsky_simple_inside_unchanged(p0, p1):
    assert as_lists(liang_barsky_simple(p0, p1, WINDOW)) == [list(p0), list(p1)]


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(point, point), min_size=1, max_size=30))
def test_liang_barsky_equals_liang_barsky_simple(segments):
    p0 = np.array([s[0] for s in segments])
    p1 = np.array([s[1] for s in segments])
    accepted, q0, q1 = liang_barsky(p0, p1, WINDOW)
    for i, (a, b) in enumerate(segments):
        scalar = liang_barsky_simple(a, b, WINDOW)
        assert accepted[i] == (scalar is not None)
        if scalar is not None:
            np.testing.assert_array_equal([q0[i], q1[i]], scalar)
