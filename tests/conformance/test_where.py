"""``conformance where ID``: every catalogue ID resolves to its functions, cases, tests and
mutants, read from the registry, the mutant catalogue and the operator mutants' mapping."""
from __future__ import annotations

import html
import json
import re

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


def test_report_where_page_has_every_id_with_the_counts_of_where_json(tmp_path, capsys):
    """``where.html`` lists every catalogue ID with the counts ``conformance where --json``
    prints, an ID judged by no oracle with its reason, and the index links to it."""
    from markupsafe import escape

    from conformance.reporting.report import write_report
    from tests.conformance.test_report import make_results
    index = write_report(make_results(tmp_path), tmp_path).read_text(encoding="utf-8")
    assert '<a href="where.html">' in index
    page = (tmp_path / "where.html").read_text(encoding="utf-8")
    assert main(["where", *known_ids(), "--json"]) == 0
    printed = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    rows = dict(re.findall(r'<tr id="([^"]+)">(.*?)</tr>', page))
    assert list(rows) == [place["algorithm"] for place in printed] == known_ids()
    for place in printed:
        row = rows[place["algorithm"]]
        assert dict(re.findall(r'data-count="(\w+)">(\d+)<', row)) == {
            "functions": str(len(place["functions"])), "cases": str(len(place["cases"])),
            "tests": str(len(place["tests"])),
            "catalogue_mutants": str(len(place["catalogue_mutants"])),
            "operator_mutants": str(place["operator_mutants"])}, place["algorithm"]
        if place["algorithm"] in NO_ORACLE:
            assert f"no oracle: {escape(NO_ORACLE[place['algorithm']])}" in row
    # Only the IDs with cases in the report have a page to link to.
    assert 'href="algorithms/LINE-02.html#where"' in rows["LINE-02"]
    assert "href=" not in rows["HSR-09"]


def test_report_id_page_lists_its_functions_linked_to_file_and_line(tmp_path, every_place):
    from conformance.reporting.report import write_report
    from conformance.where import ROOT, function_line
    from tests.conformance.test_report import make_results
    write_report(make_results(tmp_path), tmp_path)
    page = (tmp_path / "algorithms" / "LINE-02.html").read_text(encoding="utf-8")
    listed = page.split('<ul class="where-functions">')[1].split("</ul>")[0]
    links = re.findall(r'<li><a href="([^"]+)"><code>([^<]+?)(?::(\d+))?</code></a> '
                       r"<code>([^<]+)</code></li>", listed)
    place = every_place["LINE-02"]
    assert {f"{path}:{html.unescape(name)}" for _, path, _, name in links} == set(
        place.functions)
    assert "reference_impl/raster/lines.py:bresenham_integer" in place.functions
    for href, path, line, name in links:
        function = f"{path}:{html.unescape(name)}"
        assert (int(line) if line else None) == function_line(function), function
        target = (tmp_path / "algorithms" / href.split("#")[0]).resolve()
        assert target == ROOT / path, href
    tests = page.split('<ul class="where-tests">')[1].split("</ul>")[0]
    assert re.findall(r"<code>([^<]+)</code>", tests) == list(place.tests)


def test_test_index_leaves_out_pytest_temporary_folders(tmp_path):
    """tests/_tmp (pytest's --basetemp) holds copies of the project: their tests are not the
    project's."""
    from conformance.where import _test_index
    body = 'def test_names_it():\n    assert "LINE-02"\n'
    for folder in ("tests/reference_impl", "tests/_tmp/copy0/clone/tests", "tests/.hidden"):
        (tmp_path / folder).mkdir(parents=True)
        (tmp_path / folder / "test_lines.py").write_text(body)
    assert [test for test, _, _ in _test_index(tmp_path)] == [
        "tests/reference_impl/test_lines.py::test_names_it"]


def test_test_index_kept_for_the_content_of_the_tests(tmp_path):
    """The index is kept on disk under the digest of the test files: read back while they are
    unchanged, made again when one changes (a stale index would list a test's old IDs)."""
    from conformance.where import _test_index
    tests = tmp_path / "tests"
    tests.mkdir()
    (tests / "test_a.py").write_text('def test_one():\n    assert "LINE-02"\n')
    first = _test_index.__wrapped__(tmp_path)
    assert (tmp_path / ".cache" / "where" / "test_index.json").is_file()
    assert _test_index.__wrapped__(tmp_path) == first
    (tests / "test_a.py").write_text('def test_one():\n    assert "CIRC-01"\n')
    [(test, strings, _)] = _test_index.__wrapped__(tmp_path)
    assert test == "tests/test_a.py::test_one" and strings == "CIRC-01"
    (tmp_path / ".cache" / "where" / "test_index.json").write_text("{")    # damaged: made again
    assert _test_index.__wrapped__(tmp_path)[0][1] == "CIRC-01"
