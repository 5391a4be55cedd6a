"""Judging two stochastic renders: a per-pixel Welch t-test with a Sidak correction.

Each render gives, per pixel and channel, the mean of n independent samples and their sample
variance. The null hypothesis is that both estimate the same value. Welch's t statistic
``(m_a - m_b) / sqrt(v_a / n_a + v_b / n_b)`` with the Welch-Satterthwaite degrees of freedom
gives a two-sided p-value per pixel; with m tests, the family-wise level ``alpha`` (the chance
that a correct pair of renders fails anywhere) needs each test at ``1 - (1 - alpha)^(1/m)``
(Sidak), as Mitsuba's own render tests do. A resolution floor (RESOLUTION) keeps
float rounding from counting as a difference.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Float32 arithmetic moves a constant value by a few units of 2**-24 = 6e-8 (measured: Mitsuba's
# mean of 0.2 over 2,048 samples came out 0.20000003, 1.6e-7 off), and a float64 mean of equal
# values keeps a variance of 1e-31 from rounding, which alone would give t = 1e8. A difference
# under 1e-6 relative is the renderers' rounding, not a difference between the estimates.
RESOLUTION = 1e-6


@dataclass
class WelchResult:
    passed: bool
    p_min: float          # smallest p-value over the tested pixels
    threshold: float      # the per-test level after the Sidak correction
    tests: int            # pixel-channels tested
    failures: int         # pixel-channels with p < threshold
    p_values: np.ndarray  # same shape as the means (1 where untested)

    def summary(self) -> dict[str, float]:
        return {"stats.p_min": self.p_min, "stats.threshold": self.threshold,
                "stats.tests": self.tests, "stats.failures": self.failures}


def sample_moments(samples: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Mean, unbiased sample variance and count of ``samples`` along ``axis``."""
    samples = np.asarray(samples, np.float64)
    n = samples.shape[axis]
    return samples.mean(axis=axis), samples.var(axis=axis, ddof=1), n


def welch_test(mean_a, var_a, n_a, mean_b, var_b, n_b, alpha: float = 0.01,
               mask=None, resolution: float = RESOLUTION) -> WelchResult:
    """Welch's t-test per element, Sidak-corrected over the elements tested (``mask``: which).

    ``resolution`` (relative to max(1, |mean|)) is added in quadrature to the standard error:
    the arithmetic's own noise, under which no difference is meaningful (see RESOLUTION).

    >>> r = welch_test([1.0, 2.0], [0.04, 0.04], 100, [1.01, 2.0], [0.04, 0.04], 100)
    >>> r.passed, r.tests
    (True, 2)
    >>> welch_test([1.0], [0.04], 100, [1.2], [0.04], 100).passed
    False
    """
    from scipy import stats
    mean_a, var_a, mean_b, var_b = (np.asarray(x, np.float64) for x in
                                    (mean_a, var_a, mean_b, var_b))
    mask = np.ones(mean_a.shape, bool) if mask is None else np.broadcast_to(mask, mean_a.shape)
    se2_a, se2_b = var_a / n_a, var_b / n_b
    floor2 = (resolution * np.maximum(1.0, np.abs(mean_b))) ** 2
    se2 = se2_a + se2_b
    p = np.ones(mean_a.shape)
    random = mask & (se2 + floor2 > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (mean_a - mean_b) / np.sqrt(se2 + floor2)
        # Welch-Satterthwaite; with no sample variance at all, the floor is a known (normal) error.
        dof = np.where(se2 > 0, se2 ** 2 / (np.where(n_a > 1, se2_a ** 2 / (n_a - 1), 0.0)
                                            + np.where(n_b > 1, se2_b ** 2 / (n_b - 1), 0.0)),
                       np.inf)
    p[random] = 2.0 * stats.t.sf(np.abs(t[random]), dof[random])
    exact = mask & (se2 + floor2 == 0)
    p[exact] = np.where(mean_a[exact] == mean_b[exact], 1.0, 0.0)
    tests = int(mask.sum())
    threshold = 1.0 - (1.0 - alpha) ** (1.0 / max(tests, 1))
    failures = int((p[mask] < threshold).sum())
    return WelchResult(failures == 0, float(p[mask].min()) if tests else 1.0, threshold, tests,
                       failures, p)
