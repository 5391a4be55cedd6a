"""The definitions the antialiasing estimators are checked against
(conformance/rules/antialiasing.py)."""
from __future__ import annotations

import numpy as np

from conformance.cases.antialiasing import TIE_SEGMENTS
from conformance.rules import antialiasing as rules
from conformance.rules.antialiasing import jitter_statistics, min_sample_distance, opencv_sigma
from reference_impl.raster.antialias import (
    PixelSamples,
    gaussian_sigma,
    jittered_pattern,
    poisson_disk_pattern,
    uniform_pattern,
)
from reference_impl.raster.gupta_sproull import line_gupta_sproull

SHAPE = (32, 32)


def test_opencv_sigma_documented_values():
    assert [opencv_sigma(s) for s in (3, 5, 7)] == [gaussian_sigma(s) for s in (3, 5, 7)]
    np.testing.assert_allclose([opencv_sigma(s) for s in (3, 5, 7)], [0.8, 1.1, 1.4])


def test_jitter_statistics_of_the_jittered_and_a_shared_jitter():
    samples = jittered_pattern(SHAPE, 16, 0)
    stats = jitter_statistics(samples, 4, SHAPE)
    assert stats["strata_violations"] == 0 and stats["jitter_correlation"] < 0.05
    fx = samples.x - np.floor(samples.x * 4) / 4                  # x's jitter reused for y
    shared = samples._replace(y=np.floor(samples.y * 4) / 4 + fx)
    assert jitter_statistics(shared, 4, SHAPE)["jitter_correlation"] > 0.99
    assert jitter_statistics(uniform_pattern(SHAPE, 16, 0), 4, SHAPE)["strata_violations"] > 0


def test_min_sample_distance_across_pixels():
    samples = PixelSamples(np.array([0, 0, 5]), np.array([0, 1, 5]), np.array([0.95, 1.05, 5.5]),
                           np.array([0.5, 0.5, 5.5]), np.ones(3))
    np.testing.assert_allclose(min_sample_distance(samples, (6, 6)), 0.1)
    assert min_sample_distance(poisson_disk_pattern((8, 8), 0.25, 1), (8, 8)) >= 0.25


def test_gupta_sproull_tie_violations_literal(monkeypatch):
    # (0,0)-(1,4): the tie at k = 2 keeps row 0 (course: e > 0), so rows -1, 0, 1 are lit there
    assert rules.gupta_sproull_tie_violations([(0, 0, 1, 4), (0, 0, 3, 9)]) == (1, 0)
    assert rules.gupta_sproull_tie_violations(TIE_SEGMENTS)[1] == 0

    def stepping_at_ties(r0, c0, r1, c1, filter="gaussian"):    # the lit triple one row lower
        rr, cc, val = line_gupta_sproull(r0, c0, r1, c1, filter)
        return rr + (cc == 2), cc, val
    monkeypatch.setattr(rules, "line_gupta_sproull", stepping_at_ties)
    assert rules.gupta_sproull_tie_violations([(0, 0, 1, 4)]) == (1, 1)
