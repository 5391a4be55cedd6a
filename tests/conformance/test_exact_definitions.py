"""The exact cases beside the known divergences (conformance/cases/exact_definitions.py): each
planted bug below survives every known-divergence case of its ID and is caught by the exact
case, and no ID is left with known divergences alone.

A planted bug is a catalogue mutant applied to its module's source in this process (the module
is compiled afresh with the mutant's text and the case module's names bound to it), so the
check takes seconds where a project copy a mutant takes minutes.
"""
from __future__ import annotations

import importlib
import types

import pytest

from conformance.domains import divergence_only
from conformance.judging.criteria import KnownDivergence
from conformance.judging.statuses import FAILING
from conformance.mutation.mutants import ROOT, catalogue
from conformance.pytest_plugin import available_oracle
from conformance.registry import all_cases
from conformance.running.execution import execute

MUTANTS = {m.id: m for m in catalogue()}
# (mutant, the exact case that must kill it): bugs that every known divergence lets through.
PLANTED = [("CIRC-02-direct-region2-midpoint",
            "circ-02-exact-midpoint-ellipse-against-exact-walk"),
           ("AA-06-cone-support-short", "aa-06-exact-gupta-sproull-against-definition"),
           ("AA-06-sigma-ignored", "aa-06-exact-gupta-sproull-against-definition")]
# (mutant, the case of a region that no case reached before, the case it survives): bugs in
# the part of an input domain that the older cases leave out.
DOMAIN_PLANTED = [("MATH-06-rigid-inverse",
                   "math-06-trimesh-change-of-frame-affine-against-trimesh",
                   "math-06-trimesh-change-of-frame-against-trimesh"),
                  ("SHADE-04-clamp-to-size", "shade-04-exact-texture-lookup-against-definition",
                   None),
                  *((mutant, "aa-02-shapely-adaptive-options-against-geometry",
                     "aa-02-shapely-adaptive-pattern-against-exact-coverage")
                    for mutant in ("AA-02-adaptive-tolerance-ignored",
                                   "AA-02-adaptive-child-from-pixel")),
                  ("MATH-02-singular-by-determinant",
                   "math-02-trimesh-singular-matrices-against-trimesh",
                   "math-02-trimesh-matrices-against-trimesh"),
                  ("CIRC-01-tie-to-east",
                   "circ-01-exact-midpoint-circle-octant-against-definition", None),
                  ("VIEW-02-parallel-test-absolute",
                   "view-02-exact-look-at-near-parallel-against-decimals", None),
                  ("MATH-01-angle-unclipped", "math-01-trimesh-parallel-vectors-against-trimesh",
                   "math-01-trimesh-vectors-against-trimesh"),
                  ("AA-04-candidates-width-one",
                   "aa-04-shapely-area-sampling-widths-against-shapely",
                   "aa-04-shapely-area-sampling-against-shapely")]


def mutated(mutant) -> tuple[types.ModuleType, types.ModuleType]:
    """(the original module of ``mutant.file``, a fresh module compiled from its mutated text)."""
    name = mutant.file.removesuffix(".py").replace("/", ".")
    original = importlib.import_module(name)
    text = (ROOT / mutant.file).read_text()
    assert text.count(mutant.find) == 1, mutant.id
    module = types.ModuleType(name)
    module.__file__ = str(ROOT / mutant.file)
    exec(compile(text.replace(mutant.find, mutant.replace), module.__file__, "exec"),
         module.__dict__)
    return original, module


def run_with(mutant, case, monkeypatch, tmp_path) -> dict:
    """``case``'s record with ``mutant`` planted: the mutated module itself, and every name the
    case's module took from it, are bound to the mutated module's."""
    original, module = mutated(mutant)
    case_module = importlib.import_module(case.module)
    for attribute, value in vars(case_module).items():
        if value is original:
            monkeypatch.setattr(case_module, attribute, module)
        elif getattr(original, attribute, None) is value and hasattr(module, attribute):
            monkeypatch.setattr(case_module, attribute, getattr(module, attribute))
    return execute(case, available_oracle(case.oracle), tmp_path)


@pytest.mark.parametrize("mutant_id, key", PLANTED, ids=[m for m, _ in PLANTED])
def test_exact_case_kills_planted_bug(mutant_id, key, monkeypatch, tmp_path):
    cases = {c.key: c for c in all_cases()}
    mutant = MUTANTS[mutant_id]
    record = run_with(mutant, cases[key], monkeypatch, tmp_path)
    assert record.status in FAILING, (mutant_id, record.status, record.reason)


@pytest.mark.parametrize("mutant_id, key", PLANTED, ids=[m for m, _ in PLANTED])
def test_known_divergence_cases_miss_planted_bug(mutant_id, key, monkeypatch, tmp_path):
    """Why the exact case is needed: the bug stays inside every band of its ID's divergences."""
    mutant = MUTANTS[mutant_id]
    divergences = [c for c in all_cases() if c.algorithm == mutant.algorithm
                   and isinstance(c.criterion, KnownDivergence)]
    assert divergences
    for declared in divergences:
        record = run_with(mutant, declared, monkeypatch, tmp_path / declared.key)
        assert record.status == "known-divergence", (declared.key, record.reason)


@pytest.mark.parametrize("mutant_id, key, survived", DOMAIN_PLANTED,
                         ids=[m for m, _, _ in DOMAIN_PLANTED])
def test_domain_case_kills_planted_bug(mutant_id, key, survived, monkeypatch, tmp_path):
    cases = {c.key: c for c in all_cases()}
    mutant = MUTANTS[mutant_id]
    record = run_with(mutant, cases[key], monkeypatch, tmp_path / "new")
    assert record.status in FAILING, (mutant_id, record.status, record.reason)
    if survived:
        record = run_with(mutant, cases[survived], monkeypatch, tmp_path / "old")
        assert record.status == "pass", (survived, record.reason)


def test_divergence_only_lists_no_id():
    assert divergence_only(all_cases()) == []
