"""The per-pixel Welch test with the Sidak correction."""
from __future__ import annotations

import numpy as np

from conformance.judging.stats import welch_test


def test_welch_test_literal_values():
    # t = 0.2 / sqrt(0.04/100 + 0.04/100) = 7.07: p ~ 1e-10, far under 0.01
    r = welch_test([1.0], [0.04], 100, [1.2], [0.04], 100)
    assert not r.passed and r.failures == 1 and r.p_min < 1e-9
    assert welch_test([1.0], [0.04], 100, [1.02], [0.04], 100).passed     # t = 0.71


def test_welch_test_sidak_threshold_and_mask():
    r = welch_test(np.zeros(100), np.ones(100), 10, np.zeros(100), np.ones(100), 10, alpha=0.01)
    assert r.threshold == 1 - 0.99 ** (1 / 100) and r.tests == 100
    masked = welch_test([0.0, 5.0], [1.0, 1.0], 50, [0.0, 0.0], [1.0, 1.0], 50,
                        mask=[True, False])
    assert masked.passed and masked.tests == 1


def test_welch_test_false_alarm_rate_is_at_most_alpha():
    rng = np.random.default_rng(0)
    fails = 0
    for _ in range(200):
        a, b = rng.normal(size=(2, 30, 400))
        fails += not welch_test(a.mean(0), a.var(0, ddof=1), 30, b.mean(0), b.var(0, ddof=1),
                                30, alpha=0.05).passed
    assert fails <= 0.05 * 200 + 3 * np.sqrt(0.05 * 200)


def test_welch_test_rounding_is_not_a_difference():
    assert welch_test([0.20000003], [0.0], 8, [0.2], [1e-31], 64).passed
    assert not welch_test([0.2001], [0.0], 8, [0.2], [0.0], 64).passed
