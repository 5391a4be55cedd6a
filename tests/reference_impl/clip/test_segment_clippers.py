"""The contract both segment clippers keep, CLIP-02 (Cohen-Sutherland) and CLIP-04
(Liang-Barsky), written once and run on each: the vectorised form decides and cuts every
segment as the scalar one, the kept piece lies on the segment and in the window, a segment
inside is kept as it is, bad input is refused naming the argument."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.clip import (
    cohen_sutherland,
    cohen_sutherland_simple,
    liang_barsky,
    liang_barsky_simple,
    point_in_window,
)
from reference_impl.errors import InvalidInputError
from tests.properties import examples
from tests.reference_impl.clip.segment_checks import WINDOW, as_lists, point

CLIPPERS = [pytest.param(cohen_sutherland, cohen_sutherland_simple, id="cohen_sutherland"),
            pytest.param(liang_barsky, liang_barsky_simple, id="liang_barsky")]
point_in_the_window = st.tuples(st.floats(0, 2), st.floats(0, 2))


def assert_batch_equals_simple(batch, simple, p0, p1) -> None:
    accepted, q0, q1 = batch(p0, p1, WINDOW)
    for i in range(len(p0)):
        scalar = simple(p0[i], p1[i], WINDOW)
        assert accepted[i] == (scalar is not None)
        if scalar is None:
            assert np.isnan(q0[i]).all() and np.isnan(q1[i]).all()
        else:
            np.testing.assert_array_equal([q0[i], q1[i]], scalar)


@pytest.mark.parametrize("batch, simple", CLIPPERS)
def test_segment_clipper_batch_equals_simple(batch, simple):
    rng = np.random.default_rng(4)
    p0, p1 = rng.uniform(-3, 5, (2000, 2)), rng.uniform(-3, 5, (2000, 2))
    p1[:100] = p0[:100]                                                # zero-length ones too
    p1[100:200, 1] = p0[100:200, 1]                                    # horizontal
    p0[200:300] = np.round(p0[200:300])                                # ties between boundaries
    p1[200:300] = 2 * np.round(p1[200:300] / 2)
    assert_batch_equals_simple(batch, simple, p0, p1)


@pytest.mark.parametrize("batch, simple", CLIPPERS)
@settings(max_examples=examples(100), deadline=None)
@given(segments=st.lists(st.tuples(point, point), min_size=1, max_size=30))
def test_segment_clipper_batch_equals_simple_random(batch, simple, segments):
    p0 = np.array([s[0] for s in segments])
    p1 = np.array([s[1] for s in segments])
    assert_batch_equals_simple(batch, simple, p0, p1)


@pytest.mark.parametrize("batch, simple", CLIPPERS)
def test_segment_clipper_batch_empty(batch, simple):
    accepted, q0, q1 = batch(np.empty((0, 2)), np.empty((0, 2)), WINDOW)
    assert accepted.shape == (0,) and q0.shape == q1.shape == (0, 2)


@pytest.mark.parametrize("batch, simple", CLIPPERS)
@pytest.mark.parametrize("p0, p1, window, match", [
    ([[0, 0]], [[1, 1], [2, 2]], WINDOW, "p0, p1: expected the same number"),
    ([[0, 0], [1, 1]], [[1, 1]], WINDOW, "p0, p1: expected the same number"),
    ([[0, 0]], [[1, np.nan]], WINDOW, "p1"), ([[np.inf, 0]], [[1, 1]], WINDOW, "p0"),
    ([0, 0], [[1, 1]], WINDOW, "p0"), ([[0, 0]], [[1, 1]], (0, 0, -1, 2), "window")])
def test_segment_clipper_batch_bad_input(batch, simple, p0, p1, window, match):
    with pytest.raises(InvalidInputError, match=match):
        batch(p0, p1, window)


@pytest.mark.parametrize("batch, simple", CLIPPERS)
@pytest.mark.parametrize("p0, p1, window, name", [
    ((np.nan, 0), (1, 1), WINDOW, "p0"), ((0, 0), (np.inf, 1), WINDOW, "p1"),
    ((0, 0), (1, -np.inf), WINDOW, "p1"), (("a", 0), (1, 1), WINDOW, "p0"),
    ((0, 0, 0), (1, 1), WINDOW, "p0"), ((0,), (1, 1), WINDOW, "p0"),
    ((0, 0), [[1, 1]], WINDOW, "p1"), ((0, 0), (1, 1, 1), WINDOW, "p1"),
    ((0, 0), (1, 1), (2, 0, 0, 2), "window"), ((0, 0), (1, 1), (0, 2, 2, 0), "window"),
    ((0, 0), (1, 1), (0, 0, 2), "window"), ((0, 0), (1, 1), [[0, 0], [2, 2]], "window")])
def test_segment_clipper_simple_bad_input(batch, simple, p0, p1, window, name):
    with pytest.raises(InvalidInputError, match=name):
        simple(p0, p1, window)


@pytest.mark.parametrize("batch, simple", CLIPPERS)
@settings(max_examples=examples(300), deadline=None)
@given(p0=point, p1=point)
def test_segment_clipper_simple_inside_and_on_the_segment(batch, simple, p0, p1):
    result = simple(p0, p1, WINDOW)
    if result is None:
        return
    q0, q1 = result
    assert point_in_window([q0, q1], WINDOW).all()
    a, d = np.asarray(p0), np.subtract(p1, p0)
    for q in (q0, q1):   # on the line, and between the end points
        assert abs(d[0] * (q - a)[1] - d[1] * (q - a)[0]) <= 1e-12 * (1 + np.dot(d, d))
        assert np.all(q >= np.minimum(p0, p1) - 1e-12) and np.all(q <= np.maximum(p0, p1) + 1e-12)
    assert np.dot(q1 - q0, d) >= -1e-12 * np.dot(d, d)       # direction p0 -> p1 kept


@pytest.mark.parametrize("batch, simple", CLIPPERS)
@settings(max_examples=examples(100), deadline=None)
@given(p0=point_in_the_window, p1=point_in_the_window)
def test_segment_clipper_simple_inside_unchanged(batch, simple, p0, p1):
    assert as_lists(simple(p0, p1, WINDOW)) == [list(p0), list(p1)]


@pytest.mark.parametrize("batch, simple", CLIPPERS)
def test_segment_clipper_simple_huge_coordinates(batch, simple):
    # Axis-parallel segments are exact; a diagonal one is cut inside the window (to a few ulps
    # of 1e300, which each clipper's own test bounds where it can).
    assert as_lists(simple((-1e300, 0.5), (1e300, 0.5), WINDOW)) == [[0, 0.5], [2, 0.5]]
    assert as_lists(simple((0.5, 1e300), (0.5, -1e300), WINDOW)) == [[0.5, 2], [0.5, 0]]
    q0, q1 = simple((-1e300, -1e300), (1e300, 1e300), WINDOW)
    assert point_in_window([q0, q1], WINDOW).all()
