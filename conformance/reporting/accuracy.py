"""Accuracy reports: every case of a selection with its value, criterion, band and status, and
the counts of each algorithm x oracle, from ``results.json`` (read as
:class:`conformance.recording.results.Results`).

One table builder (:func:`build`) feeds the text formats of ``conformance report --format``
(Markdown for a CI job summary or a pull-request comment, CSV for a spreadsheet, JSON for a
program) and the HTML report's page of each algorithm ID, so that the page and the text never
disagree on a number.
"""
from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field

from conformance.judging.statuses import status_counts
from conformance.recording.results import CaseResult, Results, as_case, as_results

# The columns of a case row, in the order every format writes them.
COLUMNS = ("algorithm", "oracle", "key", "scene", "metric", "value", "criterion", "band",
           "status", "reason")
HEADINGS = {"algorithm": "Algorithm", "oracle": "Oracle", "key": "Case", "scene": "Scene",
            "metric": "Metric", "value": "Value", "criterion": "Criterion",
            "band": "Band", "status": "Status", "reason": "Reason"}
FORMATS = ("markdown", "csv", "json")


@dataclass
class Table:
    """The rows of one selection of a run: its cases, and the counts of its cells.

    ``cases`` holds one dict a case with the keys of :data:`COLUMNS`; ``summary`` one dict an
    algorithm x oracle cell: ``algorithm``, ``oracle``, ``counts`` (status -> cases, worst
    first) and ``total``; ``statuses`` the statuses that occur, worst first.
    """
    run: dict
    cases: list[dict] = field(default_factory=list)
    summary: list[dict] = field(default_factory=list)
    statuses: list[str] = field(default_factory=list)


def selected(entry: CaseResult | dict, algorithms=None, oracles=None) -> bool:
    """Whether a case (a :class:`CaseResult`, or its JSON) is of one of ``algorithms`` (IDs or
    families, as ``conformance run --algorithm`` takes them) and of one of ``oracles``; None or
    empty selects all.

    >>> entry = CaseResult(key="k", status="pass", algorithm="SHADE-02", oracle="vtk")
    >>> selected(entry, ["SHADE"], ["vtk", "opengl"])
    True
    >>> selected(entry, ["SHADE-01"])
    False
    """
    entry = as_case(entry)
    algorithm = str(entry.algorithm or "")
    return ((not algorithms or algorithm in algorithms or algorithm.split("-")[0] in algorithms)
            and (not oracles or entry.oracle in oracles))


def band(entry: CaseResult | dict) -> list[float] | None:
    """The band ``[low, high]`` a known divergence was judged against, else None: as declared,
    or, for a predicted divergence, bound from the record's own measured prediction by the
    criterion's own rule (:meth:`conformance.judging.criteria.PredictedDivergence.bind`). A bound
    that is not a finite number (no prediction measured) is None, so that JSON stays strict.

    >>> def judged(criterion, metrics=None):
    ...     return CaseResult(key="k", status="pass", criterion=criterion, metrics=metrics)
    >>> band(judged({"kind": "known_divergence", "low": 2, "high": 4}))
    [2, 4]
    >>> band(judged({"kind": "predicted_divergence", "prediction": "p", "slack": 1.0,
    ...              "reason": "r"}, {"p": 40.0}))
    [39.0, 41.0]
    >>> band(judged({"kind": "at_most", "bound": 1.0})) is None
    True
    """
    from conformance.judging.criteria import PredictedDivergence
    from conformance.judging.measurement import Measurement
    entry = as_case(entry)
    criterion = entry.criterion or {}
    try:
        if criterion.get("kind") == "known_divergence":
            bounds = [criterion["low"], criterion["high"]]
        elif criterion.get("kind") == "predicted_divergence":
            bound = PredictedDivergence(criterion["prediction"], criterion["slack"],
                                        criterion["reason"])
            known = bound.bind(Measurement(dict(entry.metrics or {})))
            bounds = [known.low, known.high]
        else:
            return None
    except (KeyError, TypeError, ValueError):
        return None     # a record too damaged to say its band: the criterion's text still shows
    finite = all(isinstance(b, (int, float)) and math.isfinite(b) for b in bounds)
    return bounds if finite else None


def case_row(entry: CaseResult | dict) -> dict:
    """One case (a :class:`CaseResult`, or its JSON in ``results.json``) as a row of
    :data:`COLUMNS`: the criterion as its text.

    >>> row = case_row({"algorithm": "LINE-02", "oracle": "skimage", "key": "k", "value": 3,
    ...                 "criterion": {"kind": "at_most", "bound": 4, "text": "<= 4"},
    ...                 "status": "pass"})
    >>> row["criterion"], row["band"], row["scene"]
    ('<= 4', None, '')
    """
    entry = as_case(entry)
    criterion = entry.criterion or {}
    return {"algorithm": str(entry.algorithm or ""), "oracle": str(entry.oracle or ""),
            "key": entry.key, "scene": str(entry.scene or ""),
            "metric": str(entry.metric or ""), "value": entry.value,
            "criterion": str(criterion.get("text") or f"threshold {entry.threshold}"),
            "band": band(entry), "status": entry.status, "reason": str(entry.reason or "")}


def build(results: Results | dict, algorithms=None, oracles=None) -> Table:
    """The table of the cases of ``results`` (:class:`Results`, or the content of
    ``results.json``) that :func:`selected` keeps, in the report's order (algorithm, oracle,
    key), and the counts of each algorithm x oracle among them.

    >>> table = build({"run": {}, "cases": [
    ...     {"algorithm": "HSR-07", "oracle": "vtk", "key": "b", "status": "not-supported"},
    ...     {"algorithm": "HSR-07", "oracle": "vtk", "key": "a", "status": "pass"},
    ...     {"algorithm": "LINE-01", "oracle": "skimage", "key": "c", "status": "pass"}]},
    ...     algorithms=["HSR"])
    >>> [row["key"] for row in table.cases], table.summary, table.statuses
    (['a', 'b'], [{'algorithm': 'HSR-07', 'oracle': 'vtk', 'counts': {'pass': 1, \
'not-supported': 1}, 'total': 2}], ['pass', 'not-supported'])
    """
    results = as_results(results)
    rows = sorted((case_row(entry) for entry in results.cases
                   if selected(entry, algorithms, oracles)),
                  key=lambda row: (row["algorithm"], row["oracle"], row["key"]))
    cells: dict[tuple[str, str], list[str]] = {}
    for row in rows:
        cells.setdefault((row["algorithm"], row["oracle"]), []).append(row["status"])
    summary = [{"algorithm": algorithm, "oracle": oracle, "counts": status_counts(statuses),
                "total": len(statuses)} for (algorithm, oracle), statuses in cells.items()]
    return Table(results.run.to_json(), rows, summary,
                 list(status_counts(row["status"] for row in rows)))


def figure(value) -> str:
    """A value with six significant digits, as the criteria's texts give their bounds
    (``conformance.judging.criteria``), so that a value reads against its band digit for digit:
    three digits would put 15.5 in a band printed [15.3, 15.8] that is [15.254, 15.754].

    >>> [figure(v) for v in (15.504792772847608, 0, 2.5e-07, None)]
    ['15.5048', '0', '2.5e-07', '—']
    """
    if value is None:
        return "—"
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _band_text(bounds: list[float] | None) -> str:
    return "" if bounds is None else f"[{figure(bounds[0])}, {figure(bounds[1])}]"


def _markdown_cell(text: str) -> str:
    # A pipe would end the cell and a line break the row; GitHub's tables take both escaped.
    return " ".join(str(text).split()).replace("\\", "\\\\").replace("|", "\\|")


def _markdown_table(heads: list[str], rows: list[list[str]], numeric: set[int]) -> str:
    rule = ["---:" if i in numeric else "---" for i in range(len(heads))]
    lines = [heads, rule] + [[_markdown_cell(cell) for cell in row] for row in rows]
    return "\n".join("| " + " | ".join(line) + " |" for line in lines)


def _run_line(table: Table) -> str:
    run = table.run
    return (f"Commit {run.get('commit', 'unknown')}, {run.get('date', 'unknown')}: "
            f"{len(table.cases)} cases.")


def to_markdown(table: Table) -> str:
    """The cases and the summary as two GitHub-flavoured Markdown tables, values and bands
    with six significant digits (:func:`figure`).

    >>> table = build({"run": {"commit": "abc", "date": "d"}, "cases": [
    ...     {"algorithm": "LINE-02", "oracle": "skimage", "key": "k", "scene": "a|b",
    ...      "metric": "m", "value": 0.25, "status": "pass",
    ...      "criterion": {"kind": "at_most", "bound": 1, "text": "<= 1"}}]})
    >>> print(to_markdown(table))
    Commit abc, d: 1 cases.
    <BLANKLINE>
    ## Cases
    <BLANKLINE>
    | Algorithm | Oracle | Case | Scene | Metric | Value | Criterion | Band | Status | Reason |
    | --- | --- | --- | --- | --- | ---: | --- | --- | --- | --- |
    | LINE-02 | skimage | k | a\\|b | m | 0.25 | <= 1 |  | pass |  |
    <BLANKLINE>
    ## Summary
    <BLANKLINE>
    | Algorithm | Oracle | pass | Cases |
    | --- | --- | ---: | ---: |
    | LINE-02 | skimage | 1 | 1 |
    """
    cases = [[figure(row[c]) if c == "value" else _band_text(row[c]) if c == "band"
              else row[c] for c in COLUMNS] for row in table.cases]
    summary = [[cell["algorithm"], cell["oracle"]]
               + [str(cell["counts"].get(status, 0)) for status in table.statuses]
               + [str(cell["total"])] for cell in table.summary]
    width = len(table.statuses) + 3
    return "\n\n".join([
        _run_line(table), "## Cases",
        _markdown_table([HEADINGS[c] for c in COLUMNS], cases, {COLUMNS.index("value")}),
        "## Summary",
        _markdown_table(["Algorithm", "Oracle", *table.statuses, "Cases"], summary,
                        set(range(2, width)))])


def to_csv(table: Table) -> str:
    """The cases as CSV, one row a case, full-precision values and the band as its two ends;
    then a blank line and the summary, one row a cell, one column a status.

    >>> table = build({"run": {}, "cases": [
    ...     {"algorithm": "LINE-02", "oracle": "skimage", "key": "k", "value": 0.1 + 0.2,
    ...      "status": "pass", "criterion": {"kind": "at_most", "text": "<= 1"}}]})
    >>> print(to_csv(table), end="")
    algorithm,oracle,key,scene,metric,value,criterion,band_low,band_high,status,reason
    LINE-02,skimage,k,,,0.30000000000000004,<= 1,,,pass,
    <BLANKLINE>
    algorithm,oracle,pass,total
    LINE-02,skimage,1,1
    """
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    heads = [c for c in COLUMNS if c != "band"]
    at = heads.index("criterion") + 1
    writer.writerow(heads[:at] + ["band_low", "band_high"] + heads[at:])
    for row in table.cases:
        low, high = row["band"] or ("", "")
        cells = ["" if row[c] is None else row[c] for c in heads]
        writer.writerow(cells[:at] + [low, high] + cells[at:])
    text.write("\n")
    writer.writerow(["algorithm", "oracle", *table.statuses, "total"])
    for cell in table.summary:
        writer.writerow([cell["algorithm"], cell["oracle"],
                         *(cell["counts"].get(status, 0) for status in table.statuses),
                         cell["total"]])
    return text.getvalue()


def to_json(table: Table) -> str:
    """One JSON object: ``run`` (commit, date), ``cases`` (rows of :data:`COLUMNS`) and
    ``summary`` (one object a cell, its counts worst first).

    >>> table = build({"run": {"commit": "abc"}, "cases": [
    ...     {"algorithm": "LINE-02", "oracle": "skimage", "key": "k", "status": "pass"}]})
    >>> json.loads(to_json(table))["summary"]
    [{'algorithm': 'LINE-02', 'oracle': 'skimage', 'counts': {'pass': 1}, 'total': 1}]
    """
    run = {key: table.run[key] for key in ("commit", "date") if key in table.run}
    return json.dumps({"run": run, "cases": table.cases, "summary": table.summary},
                      indent=1, allow_nan=False) + "\n"


def render(table: Table, form: str) -> str:
    """``table`` in one of :data:`FORMATS`.

    >>> render(build({"run": {}, "cases": []}), "csv").splitlines()[0].split(",")[:2]
    ['algorithm', 'oracle']
    """
    return {"markdown": to_markdown, "csv": to_csv, "json": to_json}[form](table)


__all__ = ["COLUMNS", "FORMATS", "Table", "band", "build", "case_row", "render",
           "selected", "to_csv", "to_json", "to_markdown"]
