"""What one conformance case reports: a status, the measured value, the reason, and evidence."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

PASS = "pass"
FAIL = "fail"
QUALITY_WARNING = "quality-warning"      # fails the strict bound, passes a looser one
KNOWN_DIVERGENCE = "known-divergence"    # a documented convention difference, with its reason
NOT_SUPPORTED = "not-supported"          # the oracle lacks the feature
SKIPPED = "skipped"                      # the oracle is not installed here
CRASH = "crash"
TIMEOUT = "timeout"

STATUSES = (PASS, FAIL, QUALITY_WARNING, KNOWN_DIVERGENCE, NOT_SUPPORTED, SKIPPED, CRASH, TIMEOUT)
FAILING = frozenset({FAIL, CRASH, TIMEOUT})
NEEDS_REASON = frozenset({QUALITY_WARNING, KNOWN_DIVERGENCE, NOT_SUPPORTED, SKIPPED, CRASH,
                          TIMEOUT, FAIL})


@dataclass
class Outcome:
    """The result of running one case.

    ``metrics`` holds every number measured (flat names such as ``"silhouette.iou"``);
    ``value`` is the one the threshold judges. ``details`` holds anything else worth showing
    (seeds, counts per divergence rule, small tables). ``images`` holds named arrays for the case
    page: float images in [0, 1] (HxW or HxWx3), boolean masks, or depth maps (float with inf).
    """

    status: str
    value: float | None = None
    reason: str = ""
    metrics: dict[str, float] = field(default_factory=dict)
    details: dict[str, Any] = field(default_factory=dict)
    images: dict[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"unknown status {self.status!r}; expected one of {STATUSES}")

    @property
    def failed(self) -> bool:
        return self.status in FAILING


def judge(value: float, threshold: float, *, higher_is_better: bool = False,
          loose: float | None = None) -> str:
    """Status for a measured value against a strict bound and an optional looser one."""
    def within(bound):
        return value >= bound if higher_is_better else value <= bound
    if within(threshold):
        return PASS
    if loose is not None and within(loose):
        return QUALITY_WARNING
    return FAIL
