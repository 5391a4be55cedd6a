"""The antialiasing case modules' own helpers (conformance/cases/antialiasing.py): what a
measurement reports when the reference misbehaves."""
from __future__ import annotations

import numpy as np

from conformance.cases import antialiasing as cases
from conformance.judging.statuses import FAILING
from conformance.pytest_plugin import available_oracle
from conformance.registry import all_cases
from conformance.running.execution import execute


def test_last_worst_ties_and_nan():
    assert cases._last_worst([0.5, 2.0, 1.0, 2.0]) == 3           # the last of equal maxima
    assert cases._last_worst([0.5, np.nan, 3.0, np.nan]) == 3     # a NaN beats any number
    assert cases._last_worst([4.0]) == 0


def test_area_sampling_against_shapely_nan_coverage_fails(monkeypatch, tmp_path):
    """A coverage that is NaN on the vertical segments (20 of the 200) must fail AA-04: the
    worst segment was once kept by ``error.max() >= worst``, which NaN makes False, so the
    NaN segments were skipped and the case passed at 8e-15."""
    area = cases.line_aa_area

    def nan_on_vertical(r0, c0, r1, c1):
        rr, cc, val = area(r0, c0, r1, c1)
        return rr, cc, np.full_like(val, np.nan) if c0 == c1 else val
    monkeypatch.setattr(cases, "line_aa_area", nan_on_vertical)
    declared = next(c for c in all_cases()
                    if c.algorithm == "AA-04" and c.oracle == "shapely")
    record = execute(declared, available_oracle("shapely"), tmp_path)
    assert record.status in FAILING, record.reason
