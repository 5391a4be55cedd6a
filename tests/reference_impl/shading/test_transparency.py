"""LIGHT-08: I = t I(P) + (1 - t) I(behind P), drawn back to front."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.shading.transparency import composite, composite_simple, over
from tests.properties import examples


def test_over_literal():
    assert over(0.75, [1, 0, 0], [0, 1, 0]).tolist() == [0.75, 0.25, 0.0]


def test_over_opaque_and_invisible():
    assert over(1.0, [0.3, 0.2, 0.1], [1, 1, 1]).tolist() == [0.3, 0.2, 0.1]
    assert over(0.0, [0.3, 0.2, 0.1], [1, 1, 1]).tolist() == [1, 1, 1]


def test_composite_simple_order_is_by_depth_not_by_list():
    near, far = (1.0, 0.5, [1, 0, 0]), (3.0, 0.5, [0, 1, 0])
    assert composite_simple([0, 0, 0], [near, far]).tolist() == [0.5, 0.25, 0.0]
    assert composite_simple([0, 0, 0], [far, near]).tolist() == [0.5, 0.25, 0.0]


def test_composite_pixels_without_fragments_keep_their_colour():
    base = np.array([[0.1, 0.2, 0.3], [0.4, 0.5, 0.6]])
    out = composite(base, np.array([1]), np.array([2.0]), np.array([[1.0, 1.0, 1.0]]),
                    np.array([0.5]))
    np.testing.assert_allclose(out, [[0.1, 0.2, 0.3], [0.7, 0.75, 0.8]])


@settings(max_examples=examples(40))
@given(st.lists(st.tuples(st.integers(0, 3), st.floats(0.5, 10), st.floats(0, 1),
                          st.floats(0, 1)), max_size=12))
def test_composite_equals_composite_simple(fragments):
    base = np.tile([[0.2, 0.4, 0.6]], (4, 1))
    pixel = np.array([f[0] for f in fragments], np.int64)
    depth = np.array([f[1] for f in fragments])
    colours = np.array([[f[3], 1 - f[3], 0.5] for f in fragments]).reshape(-1, 3)
    t = np.array([f[2] for f in fragments])
    fast = composite(base, pixel, depth, colours, t)
    for p in range(4):
        mine = [(depth[k], t[k], colours[k]) for k in range(len(pixel)) if pixel[k] == p]
        # equal depths: the order between them is not defined, skip those pixels
        if len({d for d, _, _ in mine}) == len(mine):
            np.testing.assert_allclose(fast[p], composite_simple(base[p], mine), atol=1e-12)
