"""Every registered conformance case, run through pytest with the same registry as the CLI, and
the case contract itself: declarations judged by the harness, measurements that never judge.

A failing case leaves its images in tests/_failures/<case key>/ to look at.
"""
from __future__ import annotations

import ast
import functools
import shutil
from pathlib import Path

import pytest

from conformance.judging import criteria
from conformance.judging.metrics import judged_only
from conformance.judging.statuses import FAILING, NEEDS_REASON, STATUSES
from conformance.pytest_plugin import available_oracle, oracle_version
from conformance.registry import all_cases
from conformance.running.execution import execute
from conformance.running.oracle_cache import CachedOracle, OracleCache, cache_dir
from tests.conftest import FAILURES_DIR, shares_renders

CASES = all_cases()
CASES_DIR = Path(__file__).resolve().parents[2] / "conformance" / "cases"


# Under pytest-xdist (``make test``) the cases of one oracle and one scene run in one worker, one
# after the other, as ``conformance run`` schedules them: they share that worker's renders of the
# scene (``conformance.scenes``' caches), so each render is made once per test run.
@pytest.mark.parametrize("case", [pytest.param(c, id=c.key, marks=shares_renders(c.oracle, c.scene))
                                  for c in CASES])
def test_case(case):
    oracle = _cached_oracle(case.oracle)
    folder = FAILURES_DIR / "images"
    shutil.rmtree(folder / case.key, ignore_errors=True)
    if isinstance(oracle, CachedOracle):
        oracle.begin(case.key)
    # No report is made here: the metrics that judge nothing (FLIP) are left to the run.
    with judged_only():
        record = execute(case, oracle, folder, images_of=FAILING)
    if isinstance(oracle, CachedOracle):
        oracle.end()
    summary = (f"{case.algorithm} {case.scene} vs {case.oracle}: {record.status} "
               f"{case.metric}={record.value} ({case.criterion.text()}) {record.reason}")
    if record.status in FAILING:
        pytest.fail(summary + f"; images in {folder / case.key}")
    if record.status in NEEDS_REASON:
        assert record.reason, f"status {record.status} needs a reason: {summary}"
    assert record.criterion == case.criterion.to_json()
    if record.status != "not-supported":
        assert case.metric in record.metrics or case.metric.startswith("rules."), summary


@functools.cache
def _cached_oracle(name: str):
    """The oracle's adapter behind the work tree's oracle cache, as ``conformance run`` sees it
    (``conformance.running.oracle_cache``): the answers of an earlier run or test run are read
    there, under keys of everything they depend on."""
    adapter, folder = available_oracle(name), cache_dir()
    # The version the fixture's check read: checking again would start the renderer again.
    return adapter if folder is None else CachedOracle(adapter, OracleCache(folder),
                                                       version=oracle_version(name))


def test_case_module_is_the_one_that_declares_it():
    """The report's "Declared in" names ``Case.module``: the module whose call to ``case()``
    declared it (a table of cases in one module may be measured by another's function)."""
    import importlib.util
    for declared in CASES:
        spec = importlib.util.find_spec(declared.module)
        source = Path(spec.origin).read_text()
        assert "case(" in source, f"{declared.key}: {declared.module} declares no case"
    pyrender = [c for c in CASES if c.key.startswith("view-01-pyrender-unlit-color")]
    assert pyrender and {c.module for c in pyrender} == {"conformance.cases.pipeline_pyrender"}


def test_registry_keys_are_unique_and_ids_known():
    from conformance.catalogue import ALGORITHMS, BEYOND_COURSE
    known = set(ALGORITHMS) | set(BEYOND_COURSE)
    assert len({c.key for c in CASES}) == len(CASES)
    assert {c.algorithm for c in CASES} <= known


def test_every_case_declares_a_criterion_object():
    kinds = (criteria.AtMost, criteria.AtLeast, criteria.Within, criteria.Exact,
             criteria.KnownDivergence, criteria.PredictedDivergence)
    for declared in CASES:
        assert isinstance(declared.criterion, kinds), declared.key
        for key, condition in declared.expect:
            assert isinstance(condition, kinds), (declared.key, key)


def test_case_modules_never_judge():
    """No case module imports a status or computes a verdict: only the harness judges."""
    forbidden = set(STATUSES) | {"PASS", "FAIL", "QUALITY_WARNING", "KNOWN_DIVERGENCE",
                                 "NOT_SUPPORTED", "SKIPPED", "CRASH", "TIMEOUT", "judge",
                                 "judge_case", "Verdict"}
    for path in sorted(CASES_DIR.glob("*.py")):
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module in (
                    "conformance.judging.statuses", "conformance.judging.verdict"):
                pytest.fail(f"{path.name}:{node.lineno} imports {node.module}")
            if isinstance(node, ast.ImportFrom):
                names = {alias.name for alias in node.names}
                assert not names & forbidden, (f"{path.name}:{node.lineno} imports "
                                               f"{names & forbidden}")
            if isinstance(node, ast.Constant) and node.value in STATUSES and \
                    node.value not in ("pass", "fail"):
                pytest.fail(f"{path.name}:{node.lineno} spells the status {node.value!r}")


def test_known_divergences_carry_reason_and_band():
    for declared in CASES:
        for criterion in [declared.criterion, *(c for _, c in declared.expect)]:
            if isinstance(criterion, criteria.KnownDivergence):
                assert criterion.reason and criterion.low <= criterion.high, declared.key
            if isinstance(criterion, criteria.PredictedDivergence):
                # A predicted band holds only while the renderer agrees with the model that
                # predicts it: the case must expect that agreement too.
                assert criterion.reason and criterion.slack > 0, declared.key
                assert any(key.startswith("per_pixel.") for key, _ in declared.expect), \
                    declared.key
