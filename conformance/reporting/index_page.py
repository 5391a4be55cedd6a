"""The report's index: the verdict, the algorithm x oracle matrix and every case in one table.

The matrix's cells, the grades of a subject run and the agreement list are computed here; the
template ``index.html`` lays them out. The page's one script (``filter_script.html``) filters
the matrix and the cases table by status, family, oracle and ID; without it every row shows.
The page is computed from the run's :class:`conformance.recording.results.Run` and
:class:`conformance.recording.results.CaseResult` records; the template gets their JSON.
"""
from __future__ import annotations

from markupsafe import Markup

from conformance.catalogue import FAMILIES, NO_ORACLE, by_family
from conformance.judging.statuses import FAIL, PASS, STATUSES, status_counts
from conformance.recording.records import slug
from conformance.recording.results import CaseResult, Run, as_case, as_run
from conformance.reporting import operator_report
from conformance.reporting.agreement_pages import AGREEMENT_MEANING, agreement_rows
from conformance.reporting.templating import (
    CACHE_WORDS,
    MEANINGS,
    family,
    format_number,
    generated,
    page_name,
    render,
)

# Filters the matrix (rows by family, ID and status, columns by oracle) and the cases table.
# Plain DOM calls, no library: it runs from file:// in any browser.
FILTER_SCRIPT = render("filter_script.html")


# A subject run's grade of an ID -> the status whose colour shows it.
GRADE_COLOURS = {"pass": PASS, "fail": FAIL, "not provided": "not-supported",
                 "skipped": "skipped"}


def index_page(run: Run | dict, cases: list[CaseResult] | list[dict],
               mutation: dict | None = None,
               operators: dict | None = None, agreement: dict | None = None,
               hsr_costs: Markup | str = "") -> str:
    """The index page's HTML.

    Parameters
    ----------
    run : conformance.recording.results.Run or dict
        The run (or ``results.json``'s ``run``): commit, date, machine, oracles, changes,
        subject.
    cases : list of conformance.recording.results.CaseResult, or of dict
        The case records (or their JSON), in the report's order.
    mutation, operators : dict, optional
        ``mutants.json`` and ``operator_mutants.json`` of the folder, for the matrix's columns.
    agreement : dict, optional
        ``results.json``'s ``agreement``: one entry a scene.
    hsr_costs : markupsafe.Markup or str
        The HSR-09 cost section (``hsr_costs.report_section``, escaped by its template), put at
        the page's end; "" for none.

    Returns
    -------
    str
        The page.

    Examples
    --------
    >>> page = index_page({}, [{"key": "k", "algorithm": "MATH-01", "oracle": "numpy",
    ...                         "status": "crash"}])
    >>> "FAILED" in page and 'data-col="numpy"' in page
    True
    """
    agreement = agreement or {}
    run = as_run(run)
    records = [as_case(entry) for entry in cases]
    oracles = oracle_columns(run, records)
    scores = (mutation or {}).get("summary", {}).get("algorithms") if mutation else None
    operator_scores = operators["summary"]["algorithms"] if operators else None
    return render(
        "index.html", heading="Conformance report", run=run.to_json(),
        cases=[entry.to_json() for entry in records],
        failed=any(entry.failing for entry in records),
        facts=_facts(run, records), totals=_totals(records),
        grades=_grades(run, records, scores),
        changes=sorted(run.changes or [],
                       key=lambda c: (not c.get("regression"), c["key"])),
        meanings=MEANINGS, agreement=agreement,
        filter_statuses=[s for s in STATUSES if any(e.status == s for e in records)],
        families=sorted({family(e.algorithm or "") for e in records}), oracles=oracles,
        mutation=mutation,
        survivors=sum(m["status"] != "killed" for m in (mutation or {}).get("mutants", [])),
        scores=scores, matrix_rows=_matrix(records, oracles, scores, operator_scores),
        operator_head=operator_report.HEAD if operator_scores is not None else "",
        several=[{"algorithm": algorithm, "oracle": oracle,
                  "entries": [entry.to_json() for entry in entries]}
                 for (algorithm, oracle), entries in cells(records).items() if len(entries) > 1],
        agreement_meaning=AGREEMENT_MEANING, agreement_rows=agreement_rows(agreement),
        seal_problems=[entry.seal_problem() for entry in records],
        filter_script=generated(FILTER_SCRIPT), hsr_costs=hsr_costs)


def _facts(run: Run, cases: list[CaseResult]) -> list[tuple[str, object]]:
    """The header's table: commit, date, machine, duration, cases, the oracle cache's use."""
    machine = run.machine or {}
    machine_text = ", ".join(f"{key} {value}" for key, value in machine.items()) or "unknown"
    duration = run.duration_s
    facts: list[tuple[str, object]] = [
        ("Commit", run.commit if "commit" in run.fields else "unknown"),
        ("Date", run.date if "date" in run.fields else "unknown"),
        ("Machine", machine_text),
        ("Duration", "unknown" if duration is None else f"{format_number(duration)} s"),
        ("Cases", len(cases))]
    cache = cache_use(cases)
    if cache:
        facts.append(("Oracle cache", cache))
    return facts


def cache_use(cases: list[CaseResult]) -> str:
    """The header's line on the oracle cache: how many cases read their oracle's answers from
    it; empty for a run without it.

    >>> cache_use([CaseResult(key="a", status="pass", oracle_cache="hit"),
    ...            CaseResult(key="b", status="pass", oracle_cache="miss"),
    ...            CaseResult(key="c", status="pass")])[:57]
    '1 case read its oracle answers from .cache/oracle, 1 comp'
    """
    counts = {kind: sum(entry.oracle_cache == kind for entry in cases)
              for kind in CACHE_WORDS}
    if not any(counts.values()):
        return ""
    hit = counts["hit"]
    return (f"{hit} case{'' if hit == 1 else 's'} read {'its' if hit == 1 else 'their'} oracle "
            f"answers from .cache/oracle, {counts['miss']} computed them "
            f"({counts['partial']} in part); conformance run --no-cache computes every one")


def _totals(cases: list[CaseResult]) -> dict[str, int]:
    """The number of cases of each status, every status listed."""
    counts = {status: 0 for status in STATUSES}
    for entry in cases:
        counts[entry.status] = counts.get(entry.status, 0) + 1
    return counts


def _grades(run: Run, cases: list[CaseResult], scores: dict | None) -> list[dict]:
    """A subject run's grade per algorithm ID (``conformance.running.subject.grades``, of the
    records' JSON, which the template shows) with the reference's mutation score of the ID;
    empty for a run of the reference."""
    if not run.subject:
        return []
    from conformance.running.subject import grades
    rows = []
    for algorithm, entry in grades([case.to_json() for case in cases]).items():
        tally = (scores or {}).get(algorithm)
        rows.append({
            "algorithm": algorithm, "grade": entry["grade"],
            "colour": GRADE_COLOURS[entry["grade"]],
            "counts": ", ".join(f"{number} {status}" for status, number in entry["counts"].items()),
            "score": f"{tally['killed']}/{tally['total']}" if tally else "",
            "failures": entry["failures"]})
    return rows


def oracle_columns(run: Run, cases: list[CaseResult]) -> list[str]:
    """Oracles of the run first (its order), then any other oracle that a case names.

    >>> oracle_columns(Run(oracles={"vtk": {}}), [CaseResult(key="a", status="pass",
    ...                oracle="numpy"), CaseResult(key="b", status="pass", oracle="vtk")])
    ['vtk', 'numpy']
    """
    columns = list(run.oracles or {})
    columns += sorted({entry.oracle or "" for entry in cases} - set(columns))
    return columns


def cells(cases: list[CaseResult]) -> dict[tuple[str, str], list[CaseResult]]:
    """The cases of each (algorithm, oracle) cell of the matrix, in the cases' order.

    >>> list(cells([CaseResult(key="k", status="pass", algorithm="A-1", oracle="o")]))
    [('A-1', 'o')]
    """
    grouped: dict[tuple[str, str], list[CaseResult]] = {}
    for entry in cases:
        grouped.setdefault((entry.algorithm or "", entry.oracle or ""), []).append(entry)
    return grouped


def _matrix(cases: list[CaseResult], oracles: list[str], scores: dict | None,
            operator_scores: dict | None) -> dict:
    """The matrix's rows by family: each ID's label and one cell an oracle."""
    grouped = cells(cases)
    covered = {algorithm for algorithm, _ in grouped}
    families = by_family(covered)
    groups = []
    for prefix, algorithms in families.items():
        if not algorithms:
            continue
        rows = [{
            "algorithm": algorithm, "covered": algorithm in covered,
            "uncovered_why": (f"no oracle: {NO_ORACLE[algorithm]}" if algorithm in NO_ORACLE
                              else "no case yet"),
            "cells": [_cell(algorithm, oracle, grouped.get((algorithm, oracle), []))
                      for oracle in oracles],
            "operator_cell": operator_report.matrix_cell(
                algorithm, operator_scores.get(algorithm)) if operator_scores is not None
            else ""} for algorithm in algorithms]
        groups.append({"prefix": prefix, "name": FAMILIES.get(prefix, "Other"), "rows": rows})
    return {"groups": groups, "covered": len(covered),
            "total": sum(len(ids) for ids in families.values()),
            "span": len(oracles) + 2 + (scores is not None) + (operator_scores is not None)}


def _cell(algorithm: str, oracle: str, entries: list[CaseResult]) -> dict:
    """One matrix cell: its counts worst first, the worst status (the cell's colour), the case
    or the list of cases it links to (the template gets their JSON), and the tooltip naming
    every case."""
    counts = status_counts(entry.status for entry in entries)
    target = (f"cases/{page_name(entries[0])}" if len(entries) == 1
              else f"#cell-{slug(algorithm)}-{slug(oracle)}")
    return {"oracle": oracle, "entries": [entry.to_json() for entry in entries],
            "counts": counts,
            "status": next(iter(counts), ""), "statuses": " ".join(sorted(counts)),
            "target": target,
            "breakdown": ", ".join(f"{entry.status}: {entry.key}" for entry in entries)}
