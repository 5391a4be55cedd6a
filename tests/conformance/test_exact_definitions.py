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

from conformance.criteria import KnownDivergence
from conformance.domains import divergence_only
from conformance.mutants import ROOT, catalogue
from conformance.pytest_plugin import available_oracle
from conformance.registry import all_cases
from conformance.runner import execute
from conformance.statuses import FAILING

MUTANTS = {m.id: m for m in catalogue()}
# (mutant, the exact case that must kill it): bugs that every known divergence lets through.
PLANTED = [("CIRC-02-direct-region2-midpoint", "circ-02-exact-midpoint-ellipse-against-exact-walk"),
           ("AA-06-cone-support-short", "aa-06-exact-gupta-sproull-against-definition"),
           ("AA-06-sigma-ignored", "aa-06-exact-gupta-sproull-against-definition")]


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
    """``case``'s record with ``mutant`` planted: every name the case's module took from the
    mutated module is bound to the mutated one's."""
    original, module = mutated(mutant)
    case_module = importlib.import_module(case.module)
    for attribute, value in vars(case_module).items():
        if getattr(original, attribute, None) is value and hasattr(module, attribute):
            monkeypatch.setattr(case_module, attribute, getattr(module, attribute))
    return execute(case, available_oracle(case.oracle), tmp_path)


@pytest.mark.parametrize("mutant_id, key", PLANTED, ids=[m for m, _ in PLANTED])
def test_exact_case_kills_planted_bug(mutant_id, key, monkeypatch, tmp_path):
    cases = {c.key: c for c in all_cases()}
    mutant = MUTANTS[mutant_id]
    record = run_with(mutant, cases[key], monkeypatch, tmp_path)
    assert record["status"] in FAILING, (mutant_id, record["status"], record["reason"])


@pytest.mark.parametrize("mutant_id, key", PLANTED, ids=[m for m, _ in PLANTED])
def test_known_divergence_cases_miss_planted_bug(mutant_id, key, monkeypatch, tmp_path):
    """Why the exact case is needed: the bug stays inside every band of its ID's divergences."""
    mutant = MUTANTS[mutant_id]
    divergences = [c for c in all_cases() if c.algorithm == mutant.algorithm
                   and isinstance(c.criterion, KnownDivergence)]
    assert divergences
    for declared in divergences:
        record = run_with(mutant, declared, monkeypatch, tmp_path / declared.key)
        assert record["status"] == "known-divergence", (declared.key, record["reason"])


def test_divergence_only_lists_no_id():
    assert divergence_only(all_cases()) == []
