"""HSR-06: the scan-line Z-buffer: spans with the Z-buffer's pixels, one line of depth."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings

from reference_impl.raster.triangles import Edges
from reference_impl.visibility.scanline_zbuffer import row_spans, scanline_zbuffer
from reference_impl.visibility.zbuffer import zbuffer
from tests.properties import examples
from tests.reference_impl.visibility.hsr_cases import (
    TWO,
    TWO_FRONT_0,
    orthographic,
    tied_triangle_sets,
    triangle_sets,
)


def test_row_spans_right_triangle_literal():
    # (0,0)-(4,0)-(0,4): row r covers the columns c with c + r + 1 < 4 (hypotenuse excluded)
    screen = np.array([[[0, 0], [4, 0], [0, 4]]], float)
    spans = [tuple(int(a[0]) for a in row_spans(Edges.of(screen), screen, r, 6)) for r in range(3)]
    assert spans == [(0, 0, 3), (0, 0, 2), (0, 0, 1)]
    assert len(row_spans(Edges.of(screen), screen, 3, 6)[0]) == 0


def test_row_spans_left_edge_on_centres_included():
    # the left edge x = 1.5 passes through column 1's centres: included; right edge x = 3.5 not
    screen = np.array([[[1.5, 0], [3.5, 0], [3.5, 4]], [[1.5, 0], [3.5, 4], [1.5, 4]]])
    t, c0, c1 = row_spans(Edges.of(screen), screen, 2, 6)
    covered = np.zeros(6, int)
    for a, b in zip(c0, c1):
        covered[a:b] += 1
    assert covered.tolist() == [0, 1, 1, 0, 0, 0]


def test_row_spans_at_the_image_sides_literal():
    # Spans that start in the last column, or that reach past both sides, are cut to the image.
    screen = np.array([[[4.8, 0], [9, 0], [9, 4]], [[-3, 0], [9, 0], [-3, 4]]])
    t, c0, c1 = row_spans(Edges.of(screen), screen, 0, 6)
    assert (t.tolist(), c0.tolist(), c1.tolist()) == ([0, 1], [5, 0], [6, 6])


def test_scanline_zbuffer_literal():
    np.testing.assert_array_equal(
        scanline_zbuffer(TWO, *orthographic([[1.0] * 3, [2.0] * 3]), 6, 6).triangle, TWO_FRONT_0)


@settings(max_examples=examples(60), deadline=None)
@given(triangle_sets())
def test_scanline_zbuffer_equals_zbuffer(case):
    a, b = scanline_zbuffer(*case), zbuffer(*case)
    np.testing.assert_array_equal(a.triangle, b.triangle)
    np.testing.assert_array_equal(a.depth, b.depth)
    np.testing.assert_array_equal(a.weights, b.weights)


@settings(max_examples=examples(30), deadline=None)
@given(tied_triangle_sets())
def test_scanline_zbuffer_ties_like_zbuffer(case):
    # a tie goes to the first triangle drawn, as in the Z-buffer
    np.testing.assert_array_equal(scanline_zbuffer(*case).triangle, zbuffer(*case).triangle)
