"""Every registered conformance case, run through pytest with the same registry as the CLI.

A failing case leaves its images in tests/_failures/<case key>/ to look at.
"""
from __future__ import annotations

import shutil

import pytest

from conformance.outcome import FAILING, KNOWN_DIVERGENCE, NEEDS_REASON, PASS, QUALITY_WARNING
from conformance.registry import all_cases
from conformance.runner import execute
from tests.conftest import FAILURES_DIR, get_available_oracle

CASES = all_cases()


@pytest.mark.parametrize("case", CASES, ids=[c.key for c in CASES])
def test_case(case):
    oracle = get_available_oracle(case.oracle)
    folder = FAILURES_DIR / "images"
    shutil.rmtree(folder / case.key, ignore_errors=True)
    record = execute(case, oracle, folder)
    summary = (f"{case.algorithm} {case.scene} vs {case.oracle}: {record['status']} "
               f"{case.metric}={record['value']} (threshold {case.threshold}) {record['reason']}")
    if record["status"] in FAILING:
        pytest.fail(summary + f"; images in {folder / case.key}")
    shutil.rmtree(folder / case.key, ignore_errors=True)
    if record["status"] in NEEDS_REASON:
        assert record["reason"], f"status {record['status']} needs a reason: {summary}"
    if record["status"] in (PASS, QUALITY_WARNING, KNOWN_DIVERGENCE) and record["value"] is not None:
        assert isinstance(record["value"], (int, float)), summary


def test_registry_keys_are_unique_and_ids_known():
    from conformance.catalogue import ALGORITHMS, BEYOND_COURSE
    known = set(ALGORITHMS) | set(BEYOND_COURSE)
    assert len({c.key for c in CASES}) == len(CASES)
    assert {c.algorithm for c in CASES} <= known
