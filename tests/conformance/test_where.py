"""``conformance where ID``: every catalogue ID resolves to its functions, cases, tests and
mutants, read from the registry, the mutant catalogue and the operator mutants' mapping."""
from __future__ import annotations

import json

import pytest

from conformance.catalogue import NO_ORACLE
from conformance.cli import main
from conformance.where import format_place, known_ids, places

# One worker runs the module: the operator mutants' mapping is generated once a process.
pytestmark = pytest.mark.xdist_group(__name__)


@pytest.fixture(scope="module")
def every_place():
    return places()


def test_places_every_catalogue_id_resolves(every_place):
    assert list(every_place) == known_ids()
    for algorithm, place in every_place.items():
        assert place.tests, algorithm
        if algorithm in NO_ORACLE:      # a measurement no oracle judges: no case, no mutant
            assert not place.cases and algorithm in format_place(place)
            continue
        assert place.functions and place.cases, algorithm
        assert place.catalogue_mutants and place.operator_mutants, algorithm
        assert all(case[0].startswith(algorithm.lower() + "-") for case in place.cases)


def test_places_light_07_literal(every_place):
    place = every_place["LIGHT-07"]
    assert "reference_impl/shading/extended.py:illuminate_attenuated" in place.functions
    assert {(oracle, declared) for _, oracle, declared in place.cases} == {
        ("exact", "conformance/cases/pipeline_invariants.py"),
        ("mitsuba", "conformance/cases/mitsuba_lighting.py"),
        ("opengl", "conformance/cases/opengl_fixed.py")}
    assert ("tests/reference_impl/shading/test_lighting_complete.py::"
            "test_attenuation_literal_terms") in place.tests
    assert "LIGHT-07-attenuation-without-square" in place.catalogue_mutants


def test_places_declaring_module_holds_the_case_call(every_place):
    """The declaring module of every case is a file that calls ``case(`` (the report's
    "Declared in" link)."""
    from conformance.where import ROOT
    for place in every_place.values():
        for key, _, declared in place.cases:
            assert "case(" in (ROOT / declared).read_text(), (key, declared)


def test_where_cli_prints_and_refuses(capsys):
    assert main(["where", "CLIP-06", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["algorithm"] == "CLIP-06" and printed["functions"]
    assert main(["where", "LINE-99"]) == 2
    error = capsys.readouterr().err.strip()
    assert error == ("conformance: error: 'LINE-99' is not an ID of the catalogue "
                     "(ALGORITHMS.md, conformance/catalogue.py), such as LINE-02 or LIGHT-07")
