"""The triangle rasteriser (reference_impl/raster/triangles.py): edge functions, the top-left
rule, pixel boxes and fragments, literal on small triangles; the Z-buffer's tests
(tests/reference_impl/visibility/test_zbuffer.py) judge the same code through the depth test."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.raster.triangles import (
    Edges,
    fragment_chunks,
    fragments,
    fragments_by_size,
    pixel_bounds,
)
from tests.properties import examples

RIGHT = np.array([[[0, 0], [4, 0], [0, 4.]]])       # y points down: the hypotenuse is bottom-right


def test_edges_of_literal():
    edges = Edges.of(RIGHT)
    assert edges.top_left.tolist() == [[False, True, True]]     # the hypotenuse is not
    assert edges.area.tolist() == [16.0]
    assert edges.dx.tolist() == [[-4.0, 0.0, 4.0]] and edges.dy.tolist() == [[4.0, -4.0, 0.0]]


def test_edges_shared_edge_functions_are_exact_negations():
    pair = np.array([[[0.1, 0.3], [3.7, 0.9], [1.3, 2.9]], [[3.7, 0.9], [0.1, 0.3], [2.9, -1.7]]])
    edges = Edges.of(pair)
    points = np.random.default_rng(1).uniform(-1, 4, (50, 2))
    first, _ = edges.covers(np.zeros(50, int), points[:, 0], points[:, 1])
    second, _ = edges.covers(np.ones(50, int), points[:, 0], points[:, 1])
    np.testing.assert_array_equal(first[:, 2], -second[:, 2])    # the shared edge faces 2 in both


def test_pixel_bounds_half_open_ranges():
    c0, c1, r0, r1 = pixel_bounds(np.array([[[0.5, 0.5], [2.5, 0.5], [0.5, 3.49]]]), 10, 10)
    assert (c0[0], c1[0], r0[0], r1[0]) == (0, 3, 0, 3)


def test_fragments_literal_centres_on_the_hypotenuse_left_out():
    pixel, triangle, lam = fragments(np.array([[[0, 0], [2, 0], [0, 2.]]]), 2, 2)
    assert pixel.tolist() == [0] and triangle.tolist() == [0]
    assert lam.tolist() == [[0.5, 0.25, 0.25]]


def test_fragments_mask_drops_the_fragments_outside():
    mask = np.array([[False, True, True, True]] * 4)
    pixel, _, _ = fragments(RIGHT, 4, 4, mask)
    assert pixel.tolist() == [1, 2, 5]      # of 0, 1, 2, 4, 5, 8 unmasked: column 0 is out


def test_fragments_empty_input():
    pixel, triangle, lam = fragments(np.zeros((0, 3, 2)), 3, 3)
    assert pixel.shape == triangle.shape == (0,) and lam.shape == (0, 3)


triangles = st.lists(st.tuples(*[st.floats(-3, 14, allow_nan=False)] * 6), min_size=1,
                     max_size=10)


@settings(max_examples=examples(40), deadline=None)
@given(triangles)
def test_fragments_by_size_and_chunks_find_the_same_fragments(corners):
    """The three ways of finding fragments (all at once, in chunks, the small triangles apart)
    find the same (pixel, triangle) pairs with the same barycentrics."""
    screen = np.round(np.array(corners).reshape(-1, 3, 2) * 2) / 2       # many on half-pixels
    pixel, triangle, lam = fragments(screen, 12, 12)
    chunks = list(fragment_chunks(screen, 12, 12))
    assert np.array_equal(np.concatenate([c[0] for c in chunks] or [np.zeros(0, int)]), pixel)
    found = [(int(p), int(t), tuple(w)) for chunk in fragments_by_size(screen, 12, 12)
             for p, t, w in zip(chunk[0], chunk[1], chunk[2].T)]
    assert sorted(found) == sorted(zip(pixel.tolist(), triangle.tolist(), map(tuple, lam)))
