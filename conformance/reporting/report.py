"""The HTML conformance report: one index page with the algorithm x oracle matrix, one page a
case, an algorithm ID, an oracle and a scene's agreement, and the trends and mutation pages.

Input is the content of ``results.json`` as the runner writes it (``schema`` 1: ``run`` with the
commit, date, machine and oracle availability; ``cases`` with one entry a case, its images
already written under the output folder). The pages are self-contained: inline CSS, inline SVG
charts, one small inline script (the index's filters), no network, so that a report artefact
opens straight from disk or from a CI download. With a history store beside it
(``history.sqlite``) each case page gets a sparkline of its value across runs and
``trends.html`` a chart a benchmark.

The results are read as :class:`conformance.recording.results.Results`: the page modules compute
from the records' attributes, and hand the templates each record's JSON (``to_json``), which
they read as ``results.json`` holds it.

The pages are Jinja2 templates (``templates/``, :mod:`conformance.reporting.templating`), which
escape every value they print; the modules a page kind compute what the templates lay out.
"""
from __future__ import annotations

import json
import pathlib

from conformance.recording.records import case_slug
from conformance.recording.results import CaseResult, Results, as_results
from conformance.reporting import operator_report
from conformance.reporting.accuracy_pages import write_accuracy_pages
from conformance.reporting.agreement_pages import agreement_page
from conformance.reporting.case_page import case_page
from conformance.reporting.index_page import FILTER_SCRIPT, index_page
from conformance.reporting.templating import (
    COLOURS,
    format_number,
    generated,
    page_name,
    render,
)

__all__ = ["COLOURS", "FILTER_SCRIPT", "format_number", "write_report"]


def write_report(results: Results | dict, out_dir: pathlib.Path) -> pathlib.Path:
    """Write ``index.html``, ``cases/<key>.html``, ``algorithms/<ID>.html``,
    ``oracles/<name>.html`` and ``where.html`` under ``out_dir``; return the index's path.

    Parameters
    ----------
    results : conformance.recording.results.Results or dict
        A run's results, or the content of ``results.json`` (schema 1; checked and read).
        Image paths in it are relative to ``out_dir``, where the runner has already written
        the files.
    out_dir : pathlib.Path
        The report folder; created if needed.

    Returns
    -------
    pathlib.Path
        ``out_dir / "index.html"``.

    Examples
    --------
    >>> import tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> write_report({"run": {}, "cases": [{"key": "k", "algorithm": "MATH-01",
    ...               "oracle": "numpy", "status": "pass"}]}, folder).name
    'index.html'
    >>> (folder / "cases" / "k.html").is_file()
    True
    """
    from conformance.reporting.scaling import scaling_section
    from conformance.reporting.trends import benchmark_charts, case_trends
    from conformance.reporting.where_page import where_page
    from conformance.where import places
    results = as_results(results)
    out_dir = pathlib.Path(out_dir)
    (out_dir / "cases").mkdir(parents=True, exist_ok=True)
    cases = sorted(results.cases, key=_case_order)
    # The sparklines are SVG that conformance.reporting.charts writes.
    trends = {key: generated(svg) for key, svg in case_trends(out_dir).items()}
    for entry in cases:
        page = out_dir / "cases" / page_name(entry)
        page.write_text(case_page(entry, out_dir, trends.get(entry.key, "")),
                        encoding="utf-8")
    charts = benchmark_charts(out_dir) + scaling_section(out_dir / "benchmarks")
    (out_dir / "trends.html").write_text(
        render("trends.html", heading="Benchmarks across commits", charts=generated(charts)),
        encoding="utf-8")
    mutation = _read_mutants(out_dir)
    if mutation:
        (out_dir / "mutants.html").write_text(_mutants_page(mutation), encoding="utf-8")
    operators = operator_report.read(out_dir)
    if operators:
        (out_dir / "operator_mutants.html").write_text(
            render("operator_mutants.html", heading="Operator mutants",
                   body=operator_report.body(operators)), encoding="utf-8")
    # One scan of the registry, the operator mutants and tests/ for every ID's page.
    where = places()
    write_accuracy_pages(results, out_dir, mutation, operators, trends, where)
    (out_dir / "where.html").write_text(
        where_page(where, {str(e.algorithm or "") for e in cases}), encoding="utf-8")
    agreement = results.agreement or {}
    if agreement:
        (out_dir / "agreement").mkdir(exist_ok=True)
    for scene, entry in agreement.items():
        (out_dir / "agreement" / f"{case_slug(scene)}.html").write_text(
            agreement_page(scene, entry, cases), encoding="utf-8")
    index = out_dir / "index.html"
    index.write_text(index_page(results.run, cases, mutation, operators, agreement,
                                _hsr_costs(out_dir)), encoding="utf-8")
    return index


def _hsr_costs(out_dir: pathlib.Path) -> str:
    """The HSR-09 cost chart for the index's end, when the benchmark's data is there."""
    from conformance.reporting import hsr_costs
    path = hsr_costs.find_saved(out_dir)
    data = hsr_costs.load(path) if path else None
    return hsr_costs.report_section(data) if data else ""


def _read_mutants(out_dir: pathlib.Path) -> dict | None:
    """``mutants.json`` of a mutation run in the same folder, if there is one."""
    try:
        return json.loads((out_dir / "mutants.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _case_order(entry: CaseResult):
    return (entry.algorithm or "", entry.oracle or "", entry.key)


def _mutants_page(mutation: dict) -> str:
    """Every mutant: what it breaks, the case that killed it, or why it survives; the first
    mutant of each algorithm carries the anchor the matrix links to."""
    first: dict[str, str] = {}
    for mutant in mutation["mutants"]:
        first.setdefault(mutant["algorithm"], mutant["id"])
    return render("mutants.html", heading="Mutation score", mutation=mutation,
                  summary=mutation["summary"],
                  survivors=[m for m in mutation["mutants"] if m["status"] != "killed"],
                  anchored=set(first.items()))
