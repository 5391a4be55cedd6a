"""The report's accuracy pages: ``algorithms/<ID>.html`` for every ID with a case and
``oracles/<name>.html`` for every oracle (``algorithm.html``, ``oracle.html``).

Each page is the accuracy report of the ID or the oracle, from the table that ``conformance
report --format`` prints (:func:`conformance.reporting.accuracy.build`), so that the pages and
the text never disagree.
"""
from __future__ import annotations

import pathlib
from collections.abc import Iterable
from urllib.parse import quote

from markupsafe import Markup

from conformance.catalogue import title
from conformance.recording.results import CaseResult, Results, as_results
from conformance.reporting import operator_report
from conformance.reporting.templating import (
    FIRST_IMAGES,
    generated,
    image_order,
    named_page,
    render,
)

# The columns of the table of every case, in the order of the text report's.
COLUMNS = ("algorithm", "oracle", "key", "scene", "metric", "value", "criterion", "band",
           "status", "reason")


def write_accuracy_pages(results: Results | dict, out_dir: pathlib.Path, mutation: dict | None,
                         operators: dict | None, trends: dict | None = None,
                         where: dict | None = None) -> None:
    """Write ``algorithms/<ID>.html`` and ``oracles/<name>.html`` under ``out_dir``.

    Parameters
    ----------
    results : conformance.recording.results.Results or dict
        A run's results (or the content of ``results.json``).
    out_dir : pathlib.Path
        The report folder.
    mutation, operators : dict, optional
        ``mutants.json`` and ``operator_mutants.json`` of the folder: the IDs' scores.
    trends : dict, optional
        Each case's sparkline (``trends.case_trends``) by key, marked safe.
    where : dict, optional
        Each ID's :class:`conformance.where.Place` (``conformance.where.places``): the ID
        page's "Where it is" section; the section is left out without it.

    Examples
    --------
    >>> import tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> write_accuracy_pages({"run": {}, "cases": [{"key": "k", "algorithm": "MATH-01",
    ...     "oracle": "numpy", "status": "pass"}]}, folder, None, None)
    >>> sorted(p.name for p in folder.rglob("*.html"))
    ['MATH-01.html', 'numpy.html']
    """
    from conformance.reporting.accuracy import build
    results = as_results(results)
    entries = results.cases
    images = {entry.key: entry.images or {} for entry in entries}
    histograms = {entry.key: (entry.details or {}).get("error_histograms") for entry in entries}
    scores = (mutation or {}).get("summary", {}).get("algorithms") or {}
    operator_scores = (operators or {}).get("summary", {}).get("algorithms") or {}
    folder = pathlib.Path(out_dir) / "algorithms"
    folder.mkdir(parents=True, exist_ok=True)
    for algorithm in sorted({str(e.algorithm or "") for e in entries} - {""}):
        table = build(results, [algorithm])
        # build takes a family too: an ID without a dash is its own family, and its page must
        # not take the cases of that family's other IDs.
        table.cases = [row for row in table.cases if row["algorithm"] == algorithm]
        table.summary = [cell for cell in table.summary if cell["algorithm"] == algorithm]
        name = f"{algorithm} {title(algorithm)}".strip()
        page = render(
            "algorithm.html", heading=f"{name}: accuracy", name=name, algorithm=algorithm,
            table=table, headings=_headings(), trends=trends or {}, mutants=scores.get(algorithm),
            operator_share=_operator_share(operator_scores.get(algorithm)),
            histogram_groups=_histogram_groups(table.cases, histograms, "oracle"),
            pictures_rows=_pictures(table.cases, images),
            where_it_is=_where_it_is(where, algorithm, out_dir, entries))
        (folder / named_page(algorithm)).write_text(page, encoding="utf-8")
    folder = pathlib.Path(out_dir) / "oracles"
    folder.mkdir(parents=True, exist_ok=True)
    for oracle in sorted({str(e.oracle or "") for e in entries} - {""}):
        table = build(results, None, [oracle])
        page = render(
            "oracle.html", heading=f"Oracle {oracle}: accuracy", oracle=oracle, table=table,
            info=(results.run.oracles or {}).get(oracle) or {},
            headings=_headings(), trends=trends or {},
            histogram_groups=_histogram_groups(table.cases, histograms, "algorithm"))
        (folder / named_page(oracle)).write_text(page, encoding="utf-8")


def _where_it_is(where: dict | None, algorithm: str, out_dir: pathlib.Path,
                 entries: Iterable[CaseResult]) -> dict | None:
    """The "Where it is" section of ``algorithm``'s page, or None without its place."""
    from conformance.reporting.where_page import where_section
    place = (where or {}).get(algorithm)
    if place is None:
        return None
    return where_section(place, out_dir, {entry.key for entry in entries})


def _headings() -> list[str]:
    from conformance.reporting.accuracy import HEADINGS
    return [HEADINGS[column] for column in COLUMNS]


def _operator_share(tally: dict | None) -> str:
    """The ID's operator-mutant share, or empty where none was judged."""
    return operator_report.share(tally) if tally and tally.get("total") else ""


def summed_histograms(rows: list[dict], histograms: dict) -> dict:
    """The histograms of ``rows``' cases added up, each comparison once: the cases of one scene
    and oracle (coverage, ids, depth, colour) judge the same one.

    >>> summed_histograms([{"key": "k", "oracle": "o", "scene": "s"}], {"k": None})
    {}
    """
    from conformance.judging.error_histograms import KINDS, summed
    seen, chosen = set(), []
    for row in rows:
        if histograms.get(row["key"]) and (row["oracle"], row["scene"]) not in seen:
            seen.add((row["oracle"], row["scene"]))
            chosen.append(histograms[row["key"]])
    return {kind: summed(h.get(kind) for h in chosen) for kind in KINDS} if chosen else {}


def _histogram_groups(rows: list[dict], histograms: dict, by: str) -> list[tuple[str, Markup]]:
    """One pair of histograms (SVG) for each value of ``rows``' field ``by`` (an oracle, an
    ID) that has any."""
    from conformance.judging.error_histograms import KINDS
    from conformance.reporting.charts import histogram_svg as svg
    groups: list[tuple[str, Markup]] = []
    for name in sorted({row[by] for row in rows}):
        total = summed_histograms([row for row in rows if row[by] == name], histograms)
        charts = "".join(svg(total[kind], f"{name}: {label}") for kind, label in KINDS.items()
                         if total.get(kind))
        if charts:
            groups.append((name, generated(charts)))
    return groups


def _pictures(rows: list[dict], images: dict) -> list[tuple[dict, list[tuple[str, str]]]]:
    """Each case's first pictures (reference, oracle, difference), each with its link from
    the page; the cases without any left out."""
    shown = []
    for row in rows:
        pictures = images.get(row["key"]) or {}
        figures = [(name, quote("../" + str(pictures[name]).replace("\\", "/"), safe="/."))
                   for name in image_order(pictures) if name in FIRST_IMAGES]
        if figures:
            shown.append((row, figures))
    return shown
