"""Edges tested against their nearby pixels only: the same answer as against every pixel."""
from __future__ import annotations

import numpy as np
import pytest

from conformance.judging.edge_bins import MAX_PAIRS, near_segments
from conformance.judging.metrics import EDGE_EPSILON_PX
from reference_impl.geometry.polygon import distance_to_segments


def _brute(mask, starts, ends, epsilon):
    rows, cols = np.nonzero(mask)
    centres = np.stack([cols + 0.5, rows + 0.5], axis=1).astype(np.float64)
    return distance_to_segments(centres, starts, ends) <= epsilon


@pytest.mark.parametrize("seed", range(6))
def test_near_segments_equals_every_pixel_against_every_edge(seed):
    rng = np.random.default_rng(seed)
    size = 48
    mask = rng.random((size, size)) < 0.5
    # Short edges of a fine mesh, edges through pixel centres (distance 0), point segments,
    # long edges across and outside the image, and edges at exactly epsilon from centres.
    starts = rng.uniform(-5, size + 5, (300, 2))
    ends = starts + rng.normal(0, 2, (300, 2))
    ends[:40] = starts[:40]
    ends[40:50] = rng.uniform(-20, size + 20, (10, 2))
    centre = np.floor(rng.uniform(0, size, (50, 2))) + 0.5
    starts[50:100], ends[50:100] = centre - (3.0, 0), centre + (3.0, 0)
    starts[100:150] = centre + (0.0, EDGE_EPSILON_PX)
    ends[100:150] = starts[100:150] + (4.0, 0)
    found = near_segments(mask, starts, ends, EDGE_EPSILON_PX)
    assert found is not None
    assert np.array_equal(found, _brute(mask, starts, ends, EDGE_EPSILON_PX))
    assert found.any() and not found.all()


def test_near_segments_refuses_more_pairs_than_its_limit():
    side = int(np.sqrt(MAX_PAIRS)) + 2
    mask = np.ones((side, side), bool)
    assert near_segments(mask, np.array([[0.0, 0.0]]), np.array([[side, side]]), 0.01) is None
