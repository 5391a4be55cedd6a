"""The HTML conformance report: one index page with the algorithm x oracle matrix, one page a case.

Input is the content of ``results.json`` as the runner writes it (``schema`` 1: ``run`` with the
commit, date, machine and oracle availability; ``cases`` with one entry a case, its images
already written under the output folder). The pages are self-contained: inline CSS, inline SVG
charts, one small inline script (the index's filters: status, family, oracle, search by ID;
without it every row shows), no network, so that a report artefact opens straight from disk or
from a CI download. With a history store beside it (``history.sqlite``) each case page gets a
sparkline of its value across runs and ``trends.html`` a chart a benchmark.

Every text that comes from the results goes through :func:`html.escape`: case reasons hold
exception messages and oracle versions, which may contain anything.
"""
from __future__ import annotations

import html
import json
import math
import pathlib
from urllib.parse import quote

from conformance.catalogue import FAMILIES, NO_ORACLE, by_family, title
from conformance.judging.statuses import (
    CRASH,
    FAIL,
    FAILING,
    KNOWN_DIVERGENCE,
    NOT_SUPPORTED,
    PASS,
    QUALITY_WARNING,
    SKIPPED,
    STATUSES,
    TIMEOUT,
    status_counts,
)
from conformance.recording.records import case_slug, slug
from conformance.reporting import operator_report

# Background and text colour of each status badge.
COLOURS = {
    PASS: ("#2e7d32", "#fff"),
    QUALITY_WARNING: ("#f9a825", "#000"),
    KNOWN_DIVERGENCE: ("#1565c0", "#fff"),
    NOT_SUPPORTED: ("#757575", "#fff"),
    SKIPPED: ("#d6d6d6", "#000"),
    FAIL: ("#e53935", "#fff"),
    CRASH: ("#7f0000", "#fff"),
    TIMEOUT: ("#6a1b9a", "#fff"),
}
UNKNOWN_COLOUR = ("#000", "#fff")

MEANINGS = {
    PASS: "agrees with the oracle within the threshold",
    FAIL: "outside the threshold: a bug in the reference, the oracle adapter or the case",
    QUALITY_WARNING: "fails the strict bound but passes the looser one",
    KNOWN_DIVERGENCE: "the two algorithms disagree by design; the case measures by how much",
    NOT_SUPPORTED: "the oracle lacks the feature, so there is nothing to compare",
    SKIPPED: "the oracle is not installed on this machine (see its reason)",
    CRASH: "the case raised an exception (the reason holds it)",
    TIMEOUT: "the case ran past its time limit",
}

# The matrix cells' names of the statuses, short so that a cell's counts fit a narrow column.
SHORT = {PASS: "pass", FAIL: "fail", QUALITY_WARNING: "warn", KNOWN_DIVERGENCE: "div",
         NOT_SUPPORTED: "n/s", SKIPPED: "skip", CRASH: "crash", TIMEOUT: "timeout"}
FIRST_IMAGES = ("reference", "oracle", "difference")
# Captions that state what a picture's colours mean (the scale of conformance/reporting/images.py).
CAPTIONS = {
    "difference": "difference: oracle &minus; reference (mean of R, G, B); bar below: blue "
                  "&minus;8/255, white 0, red +8/255, saturated beyond",
    "coverage": "coverage: grey both, red reference only, cyan oracle only, yellow other "
                "instance",
    "flip": "FLIP error (color.flip_mean is its mean; LDR sRGB, 67 pixels per degree: 0.7 m "
            "from a 0.7 m wide 3840-pixel screen); bar below: magma, black 0 to pale 1. "
            "SSIM beside it: Gaussian window &sigma; 1.5, data range 1",
}

CSS = """
body { font-family: system-ui, sans-serif; margin: 1.5em; color: #222; }
h1 { margin-bottom: .2em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: .5em 0; }
th, td { border: 1px solid #ccc; padding: .25em .5em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.family th { background: #e4e8f0; font-size: 1.05em; }
tr.uncovered td { color: #999; }
td.cell { text-align: center; white-space: nowrap; }
td.cell a, .badge { display: inline-block; padding: .1em .5em; border-radius: .3em;
  text-decoration: none; font-weight: 600; font-size: .9em; }
div.matrix { overflow-x: auto; max-width: 100%; }
div.matrix table { margin: 0; }
div.matrix th, div.matrix td { padding: .25em .3em; }
div.matrix td:first-child, div.matrix tr:first-child th:first-child { position: sticky; left: 0;
  background: #fff; z-index: 1; white-space: nowrap; }
div.matrix tr:first-child th:first-child { background: #f3f3f3; }
div.matrix td.title { min-width: 9em; }
div.matrix td.cell { white-space: normal; }
td.cell.counts a { display: block; padding: .15em .25em; line-height: 1.25; font-size: .8em; }
.bar { display: flex; gap: 1px; height: .5em; margin: .1em 0 .2em; border: 1px solid #fff;
  background: #fff; } .bar span { min-width: 3px; }
.count { white-space: nowrap; }
.verdict { display: inline-block; padding: .2em .8em; border-radius: .3em; font-size: 1.4em;
  font-weight: 700; color: #fff; }
.verdict.passed { background: #2e7d32; } .verdict.failed { background: #c62828; }
.zero { color: #aaa; }
.edited { color: #b71c1c; font-weight: 700; } p.edited { border-left: 4px solid #b71c1c;
  padding-left: .5em; }
pre { background: #f6f6f6; padding: .6em; overflow-x: auto; }
p.description { white-space: pre-wrap; }
.images { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; } figcaption { text-align: center; font-size: .9em; }
#filters { position: sticky; top: 0; background: #fff; padding: .4em 0; z-index: 1;
  border-bottom: 1px solid #ccc; } #filters label { margin-right: 1em; }
svg.sparkline { vertical-align: middle; } svg.chart { display: block; margin: .4em 0; }
code.command { display: block; background: #f6f6f6; padding: .4em; user-select: all; }
img { image-rendering: pixelated; image-rendering: crisp-edges; width: 320px; height: auto;
  border: 1px solid #999; background: #888; }
img.thumb { width: 160px; } div.wide { overflow-x: auto; max-width: 100%; }
div.wide table { width: 100%; } td.reason { min-width: 18em; }
"""


def write_report(results: dict, out_dir: pathlib.Path) -> pathlib.Path:
    """Write ``index.html``, ``cases/<key>.html``, ``algorithms/<ID>.html`` and
    ``oracles/<name>.html`` under ``out_dir``; return the index's path.

    Parameters
    ----------
    results : dict
        The content of ``results.json`` (schema 1). Image paths in it are relative to
        ``out_dir``, where the runner has already written the files.
    out_dir : pathlib.Path
        The report folder; created if needed.

    Returns
    -------
    pathlib.Path
        ``out_dir / "index.html"``.
    """
    from conformance.reporting.scaling import scaling_section
    from conformance.reporting.trends import benchmark_charts, case_trends
    out_dir = pathlib.Path(out_dir)
    (out_dir / "cases").mkdir(parents=True, exist_ok=True)
    cases = sorted(results.get("cases", []), key=_case_order)
    trends = case_trends(out_dir)
    for entry in cases:
        page = out_dir / "cases" / _page_name(entry)
        page.write_text(_case_page(entry, out_dir, trends.get(entry.get("key", ""), "")),
                        encoding="utf-8")
    charts = benchmark_charts(out_dir) + scaling_section(out_dir / "benchmarks")
    (out_dir / "trends.html").write_text(_trends_page(charts), encoding="utf-8")
    mutation = _read_mutants(out_dir)
    if mutation:
        (out_dir / "mutants.html").write_text(_mutants_page(mutation), encoding="utf-8")
    operators = operator_report.read(out_dir)
    if operators:
        (out_dir / "operator_mutants.html").write_text(
            _page("Operator mutants", operator_report.body(operators)), encoding="utf-8")
    _write_algorithm_pages(results, out_dir, mutation, operators, trends)
    agreement = results.get("agreement") or {}
    if agreement:
        (out_dir / "agreement").mkdir(exist_ok=True)
    for scene, entry in agreement.items():
        (out_dir / "agreement" / f"{case_slug(scene)}.html").write_text(
            _agreement_page(scene, entry, cases), encoding="utf-8")
    index = out_dir / "index.html"
    index.write_text(_with_hsr_costs(_index_page(results.get("run", {}), cases, mutation,
                                                 operators, agreement), out_dir),
                     encoding="utf-8")
    return index


def _with_hsr_costs(page: str, out_dir: pathlib.Path) -> str:
    """The index with the HSR-09 cost chart at its end, when the benchmark's data is there."""
    from conformance.reporting import hsr_costs
    path = hsr_costs.find_saved(out_dir)
    data = hsr_costs.load(path) if path else None
    return page.replace("</body>", hsr_costs.report_section(data) + "</body>") if data else page


def _read_mutants(out_dir: pathlib.Path) -> dict | None:
    """``mutants.json`` of a mutation run in the same folder, if there is one."""
    try:
        return json.loads((out_dir / "mutants.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


# ----------------------------------------------------------------------------- formatting

def format_number(value) -> str:
    """Three significant digits; scientific for tiny or huge values; ints (and 12.0) as ints.

    More digits only where three would round a value below 100 to a whole number.

    >>> [format_number(v) for v in (3.1e-05, 0.99912, 0.99987, 1234.5, 12.0, 7, None)]
    ['3.1e-05', '0.999', '0.9999', '1234', '12', '7', '—']
    """
    if value is None:
        return "—"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return str(value)
    if isinstance(value, int):
        return str(value)
    if not math.isfinite(value):
        return str(value)
    if value.is_integer() and abs(value) < 1e6:
        return str(int(value))
    if 1e-3 <= abs(value) < 1e6:
        decimals = max(0, 2 - math.floor(math.log10(abs(value))))
        # Never let rounding make a fraction look whole: an IoU of 0.99987 is not "1.000".
        while 0 < decimals < 9 and float(f"{value:.{decimals}f}").is_integer():
            decimals += 1
        return f"{value:.{decimals}f}"
    return f"{value:.3g}"


def _number(value) -> str:
    """A formatted number whose tooltip holds the full value, for readers who need the digits."""
    return f'<span title="{_esc(repr(value))}">{_esc(format_number(value))}</span>'


def _esc(text) -> str:
    return html.escape(str(text), quote=True)


def _page_name(entry: dict) -> str:
    return f"{case_slug(entry.get('key', 'case'))}.html"


def _case_order(entry: dict):
    return (entry.get("algorithm", ""), entry.get("oracle", ""), entry.get("key", ""))


def _badge(status: str, text: str | None = None) -> str:
    background, colour = COLOURS.get(status, UNKNOWN_COLOUR)
    return (f'<span class="badge" style="background:{background};color:{colour}">'
            f'{_esc(text if text is not None else status)}</span>')


def _comparison(entry: dict) -> str:
    """The case's criterion as the harness states it (``"<= 0.0001"``, ``"in [70, 90]"``)."""
    criterion = entry.get("criterion") or {}
    return _esc(criterion.get("text", f"threshold {entry.get('threshold')}"))


def _page(heading: str, body: str) -> str:
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{_esc(heading)}</title><style>{CSS}</style></head>\n"
            f"<body>\n{body}\n</body></html>\n")


# ----------------------------------------------------------------------------- index page

def _index_page(run: dict, cases: list[dict], mutation: dict | None = None,
                operators: dict | None = None, agreement: dict | None = None) -> str:
    oracles = _oracle_columns(run, cases)
    scores = (mutation or {}).get("summary", {}).get("algorithms") if mutation else None
    operator_scores = operators["summary"]["algorithms"] if operators else None
    body = "\n".join([
        _header(run, cases), _subject_section(run, cases, scores), _changes(run), _legend(),
        _oracle_table(run),
        '<p><a href="trends.html">Trends: benchmarks across commits</a></p>',
        f'<p><a href="#agreement">Agreement across renderers</a>: {len(agreement)} scenes, '
        "which renderers side with which where they disagree</p>" if agreement else "",
        _filters(cases, oracles),
        "<h2>Matrix: algorithms &times; oracles</h2>", _mutation_summary(mutation),
        _matrix(cases, oracles, scores, operator_scores),
        _cell_lists(cases), _agreement_section(agreement or {}), "<h2>All cases</h2>",
        _cases_table(cases), FILTER_SCRIPT])
    return _page("Conformance report", body)


# A subject run's grade of an ID -> the status whose colour shows it.
GRADE_COLOURS = {"pass": PASS, "fail": FAIL, "not provided": "not-supported",
                 "skipped": "skipped"}


def _subject_section(run: dict, cases: list[dict], scores: dict | None) -> str:
    """A subject run's grade per algorithm ID (``conformance.running.subject.grades``): pass, fail
    with each failing case (its page holds the pictures and the rules' counts), or not provided;
    beside it the reference's mutation score of the ID where ``mutants.json`` is in the folder
    (how strict the ID's cases are). Empty for a run of the reference."""
    subject = run.get("subject")
    if not subject:
        return ""
    from conformance.running.subject import grades
    rows = []
    for algorithm, entry in grades(cases).items():
        counts = ", ".join(f"{number} {status}" for status, number in entry["counts"].items())
        failures = "".join(
            f'<li><a href="cases/{_esc(quote(_page_name(record)))}">{_esc(record["key"])}</a>: '
            f'<code>{_esc(record.get("metric", ""))}</code> {_esc(record.get("reason") or "")}'
            f"</li>" for record in entry["failures"])
        tally = (scores or {}).get(algorithm)
        score = f"{tally['killed']}/{tally['total']}" if tally else "&ndash;"
        rows.append(f"<tr><td>{_esc(algorithm)}</td>"
                    f"<td>{_badge(GRADE_COLOURS[entry['grade']], entry['grade'])}</td>"
                    f"<td>{_esc(counts)}</td><td class=\"num\">{score}</td>"
                    f"<td>{'<ul>' + failures + '</ul>' if failures else ''}</td></tr>")
    return (f"<h2>Subject {_esc(subject)}: grade per algorithm ID</h2>\n<p>Every 3D scene case "
            f"was run with the render of <code>{_esc(subject)}</code> in the reference's place "
            f"(the same oracles and criteria; <code>conformance/running/subject.py</code>); "
            f"&ldquo;reference&rdquo; in the case and agreement pages means that render. An ID "
            f"is not provided when the subject or the oracles refused all its cases. Mutants: "
            f"the reference's mutation score of the ID, how strict its cases are "
            f"(<code>conformance mutants --out</code> this folder).</p>\n"
            f"<table><tr><th>ID</th><th>grade</th><th>cases</th><th>mutants</th>"
            f"<th>failing cases</th></tr>{''.join(rows)}</table>")


def _family(algorithm: str) -> str:
    return str(algorithm).split("-")[0]


def _filters(cases: list[dict], oracles: list[str]) -> str:
    """The filter bar (the inline script makes it work)."""
    def select(name, label, values):
        options = "".join(f'<option value="{_esc(v)}">{_esc(v)}</option>' for v in values)
        return (f'<label>{label} <select id="f-{name}"><option value="">all</option>{options}'
                f"</select></label>")
    statuses = [s for s in STATUSES if any(e.get("status") == s for e in cases)]
    families = sorted({_family(e.get("algorithm", "")) for e in cases})
    return ('<div id="filters">' + select("status", "Status", statuses)
            + select("family", "Family", families) + select("oracle", "Oracle", oracles)
            + '<label>ID <input id="f-search" type="search" placeholder="HSR-07, LINE, ..." '
              'size="18"></label><span id="f-count"></span></div>')


# Filters the matrix (rows by family, ID and status, columns by oracle) and the cases table.
# Plain DOM calls, no library: it runs from file:// in any browser. A backslash at the end of a
# line joins it to the next in the string (source lines stay within 100 characters).
FILTER_SCRIPT = """<script>
(function () {
  function value(id) { var e = document.getElementById(id); return e ? e.value : ""; }
  function apply() {
    var status = value("f-status"), family = value("f-family"), oracle = value("f-oracle");
    var query = value("f-search").trim().toUpperCase(), shown = 0;
    document.querySelectorAll("tr[data-case]").forEach(function (row) {
      var d = row.dataset;
      var ok = (!status || d.status === status) && (!family || d.family === family) &&
               (!oracle || d.oracle === oracle) &&
               (!query || d.id.toUpperCase().indexOf(query) >= 0 ||
                d.case.toUpperCase().indexOf(query) >= 0);
      row.hidden = !ok; if (ok) { shown += 1; }
    });
    document.querySelectorAll("[data-col]").forEach(function (cell) {
      cell.hidden = !!oracle && cell.dataset.col !== oracle;
    });
    document.querySelectorAll("tr[data-algorithm]").forEach(function (row) {
      var d = row.dataset, ok = (!family || d.family === family) &&
        (!query || d.algorithm.toUpperCase().indexOf(query) >= 0);
      if (ok && status) {
        ok = Array.prototype.some.call(row.querySelectorAll("td[data-col]"), function (cell) {
          return !cell.hidden && (" " + cell.dataset.statuses + " ").indexOf(" " + status + \
" ") >= 0;
        });
      }
      row.hidden = !ok;
    });
    document.querySelectorAll("tr.family[data-family]").forEach(function (row) {
      row.hidden = !!family && row.dataset.family !== family;
    });
    var count = document.getElementById("f-count");
    if (count) { count.textContent = shown + " cases shown"; }
  }
  ["f-status", "f-family", "f-oracle", "f-search"].forEach(function (id) {
    var e = document.getElementById(id);
    if (e) { e.addEventListener("input", apply); e.addEventListener("change", apply); }
  });
  apply();
})();
</script>"""


def _trends_page(charts: str) -> str:
    body = ['<p><a href="index.html">&larr; back to the report</a></p>',
            "<h1>Benchmarks across commits</h1>",
            "<p>Per benchmark group and oracle: the median time of each side, and the ratio "
            "reference / oracle on which regressions are judged (a Mann-Whitney U test on the "
            "rounds and a minimum effect; <code>conformance history</code> prints the same). "
            "Every <code>conformance run</code> records the render of each scene its geometry "
            "cases compare (groups <code>render SCENE</code>: the reference's, one round a 3D "
            "oracle's worker, and the oracle's, its time when computed where the oracle cache "
            "answered); <code>make bench</code> adds pytest-benchmark's. "
            "Dashed lines mark the steps: red a regression, green an improvement.</p>",
            charts or "<p>No benchmark recorded yet: a <code>conformance run</code> with its "
                      "report (not <code>--no-report</code>) records the renders of the scenes "
                      "it compares; <code>make bench</code> saves pytest-benchmark's rounds, "
                      "which the next run imports.</p>"]
    return _page("Benchmarks across commits", "\n".join(body))


def _changes(run: dict) -> str:
    """Cases whose status changed since the previous run, regressions first."""
    changes = sorted(run.get("changes") or [], key=lambda c: (not c.get("regression"), c["key"]))
    if not changes:
        return ""
    rows = "".join(
        f"<tr><td>{'<b>regression</b>' if c.get('regression') else 'changed'}</td>"
        f"<td><a href=\"cases/{quote(_page_name(c))}\">{_esc(c['key'])}</a></td>"
        f"<td>{_badge(c['before'])} &rarr; {_badge(c['after'])}</td></tr>" for c in changes)
    return ("<h2>Changes since the previous run</h2><table><tr><th></th><th>Case</th>"
            f"<th>Status</th></tr>{rows}</table>")


def _header(run: dict, cases: list[dict]) -> str:
    failed = any(entry.get("status") in FAILING for entry in cases)
    verdict = ('<span class="verdict failed">FAILED</span>' if failed
               else '<span class="verdict passed">PASSED</span>')
    machine = run.get("machine", {})
    machine_text = ", ".join(f"{key} {value}" for key, value in machine.items()) or "unknown"
    duration = run.get("duration_s")
    facts = [("Commit", run.get("commit", "unknown")), ("Date", run.get("date", "unknown")),
             ("Machine", machine_text),
             ("Duration", "unknown" if duration is None else f"{format_number(duration)} s"),
             ("Cases", len(cases))]
    cache = _cache_use(cases)
    if cache:
        facts.append(("Oracle cache", cache))
    rows = "".join(f"<tr><th>{name}</th><td>{_esc(value)}</td></tr>" for name, value in facts)
    title = (f"Conformance report: subject {_esc(run['subject'])}" if run.get("subject")
             else "Conformance report")
    return (f"<h1>{title}</h1>\n<p>{verdict}</p>\n<table>{rows}</table>\n"
            f"{_totals(cases)}")


# What a case record's ``oracle_cache`` says (conformance.running.runner.cache_outcome), for a
# reader.
CACHE_WORDS = {"hit": "every oracle answer read from the oracle cache",
               "partial": "some oracle answers read from the oracle cache, the rest computed",
               "miss": "every oracle answer computed (and kept in the oracle cache)"}


def _cache_use(cases: list[dict]) -> str:
    """The header's line on the oracle cache: how many cases read their oracle's answers from
    it; empty for a run without it.

    >>> _cache_use([{"oracle_cache": "hit"}, {"oracle_cache": "miss"}, {}])[:57]
    '1 case read its oracle answers from .cache/oracle, 1 comp'
    """
    counts = {kind: sum(entry.get("oracle_cache") == kind for entry in cases)
              for kind in CACHE_WORDS}
    if not any(counts.values()):
        return ""
    hit = counts["hit"]
    return (f"{hit} case{'' if hit == 1 else 's'} read {'its' if hit == 1 else 'their'} oracle "
            f"answers from .cache/oracle, {counts['miss']} computed them "
            f"({counts['partial']} in part); conformance run --no-cache computes every one")


def _totals(cases: list[dict]) -> str:
    counts = {status: 0 for status in STATUSES}
    for entry in cases:
        status = entry.get("status", "")
        counts[status] = counts.get(status, 0) + 1
    cells = "".join(
        f"<td class=\"num{'' if n else ' zero'}\">{_badge(status) if n else _esc(status)}"
        f" {n}</td>" for status, n in counts.items())
    return f"<table><tr><th>Totals</th>{cells}</tr></table>"


def _legend() -> str:
    rows = "".join(f"<tr><td>{_badge(status)}</td><td>{_esc(SHORT[status])}</td>"
                   f"<td>{_esc(MEANINGS[status])}</td></tr>" for status in STATUSES)
    return ("<h2>Legend</h2>\n<p>A matrix cell counts its cases by status, worst first, and "
            "takes the colour of the worst status that judged something (not-supported and "
            "skipped colour a cell only when it holds nothing else).</p>\n<table><tr><th>Status"
            f"</th><th>In the matrix</th><th>Meaning</th></tr>{rows}</table>")


def _oracle_table(run: dict) -> str:
    oracles = run.get("oracles", {})
    if not oracles:
        return "<h2>Oracles</h2>\n<p>The run recorded no oracle availability.</p>"
    rows = "".join(f"<tr><td>{_esc(name)}</td>{_availability_cells(info)}</tr>"
                   for name, info in oracles.items())
    return ("<h2>Oracles</h2>\n<table><tr><th>Oracle</th><th>Available</th><th>Reason</th></tr>"
            f"{rows}</table>")


def _availability_cells(info: dict) -> str:
    """An oracle's badge and reason. One whose circuit opened during the run (the runner's
    breaker) was available at first: the badge says the circuit, the reason says why."""
    circuit = info.get("circuit")
    badge = (_badge(TIMEOUT, "circuit open") if circuit else
             _badge(PASS, "available") if info.get("available") else _badge(SKIPPED, "missing"))
    reason = _esc(info.get("reason", "")) + (f"<br>{_esc(circuit)}" if circuit else "")
    return f"<td>{badge}</td><td>{reason}</td>"


def _oracle_columns(run: dict, cases: list[dict]) -> list[str]:
    """Oracles of the run first (its order), then any other oracle that a case names."""
    columns = list(run.get("oracles", {}))
    columns += sorted({entry.get("oracle", "") for entry in cases} - set(columns))
    return columns


def _cells(cases: list[dict]) -> dict[tuple[str, str], list[dict]]:
    cells: dict[tuple[str, str], list[dict]] = {}
    for entry in cases:
        cells.setdefault((entry.get("algorithm", ""), entry.get("oracle", "")), []).append(entry)
    return cells


def _matrix(cases: list[dict], oracles: list[str], scores: dict | None = None,
            operator_scores: dict | None = None) -> str:
    cells = _cells(cases)
    covered = {algorithm for algorithm, _ in cells}
    heads = "".join(f'<th data-col="{_esc(oracle)}"><a href="oracles/'
                    f'{_esc(quote(_oracle_page_name(oracle)))}" title="every case of '
                    f'{_esc(oracle)}, its figures and bands">{_esc(oracle)}</a></th>'
                    for oracle in oracles)
    if scores is not None:
        heads += MUTATION_HEAD
    if operator_scores is not None:
        heads += operator_report.HEAD
    rows = []
    span = len(oracles) + 2 + (scores is not None) + (operator_scores is not None)
    groups = by_family(covered)
    for prefix, algorithms in groups.items():
        if not algorithms:
            continue
        name = FAMILIES.get(prefix, "Other")
        rows.append(f'<tr class="family" data-family="{_esc(prefix)}">'
                    f'<th colspan="{span}">'
                    f"{_esc(prefix)} &mdash; {_esc(name)}</th></tr>")
        rows += [_matrix_row(algorithm, oracles, cells, algorithm in covered, scores,
                             operator_scores) for algorithm in algorithms]
    total = sum(len(ids) for ids in groups.values())
    coverage = f"<p>{len(covered)} of {total} algorithms have at least one case.</p>"
    # The table scrolls inside its own box, the ID column held in place, so that a narrow
    # window cuts no column off the page; at 1280 px the compact cells fit without scrolling.
    return (f'{coverage}\n<div class="matrix"><table><tr><th>ID</th><th>Algorithm</th>{heads}'
            "</tr>\n" + "\n".join(rows) + "</table></div>")


def _matrix_row(algorithm: str, oracles: list[str], cells: dict, covered: bool,
                scores: dict | None = None, operator_scores: dict | None = None) -> str:
    label = _esc(title(algorithm) or "(not in the catalogue)")
    if not covered:
        label += " &mdash; " + _esc(f"no oracle: {NO_ORACLE[algorithm]}"
                                    if algorithm in NO_ORACLE else "no case yet")
    row_class = "" if covered else ' class="uncovered"'
    tds = "".join(_matrix_cell(algorithm, oracle, cells.get((algorithm, oracle), []))
                  for oracle in oracles)
    if scores is not None:
        tds += _mutation_cell(algorithm, scores.get(algorithm))
    if operator_scores is not None:
        tds += operator_report.matrix_cell(algorithm, operator_scores.get(algorithm))
    head = (f'<a href="algorithms/{_esc(quote(_algorithm_page_name(algorithm)))}" '
            f'title="every case of {_esc(algorithm)}, its figures and bands">{_esc(algorithm)}</a>'
            if covered else _esc(algorithm))
    return (f'<tr id="{_esc(slug(algorithm))}"{row_class} data-algorithm="{_esc(algorithm)}" '
            f'data-family="{_esc(_family(algorithm))}"><td>{head}</td>'
            f'<td class="title">{label}</td>{tds}</tr>')


def _matrix_cell(algorithm: str, oracle: str, entries: list[dict]) -> str:
    column = f' data-col="{_esc(oracle)}"'
    if not entries:
        return f'<td class="cell"{column} data-statuses="" title="no case yet">&mdash;</td>'
    counts = status_counts(entry.get("status", "") for entry in entries)
    status = next(iter(counts))
    background, colour = COLOURS.get(status, UNKNOWN_COLOUR)
    target = (f"cases/{_page_name(entries[0])}" if len(entries) == 1
              else f"#{_cell_anchor(algorithm, oracle)}")
    breakdown = ", ".join(f"{entry.get('status')}: {entry.get('key')}" for entry in entries)
    statuses = " ".join(sorted(counts))
    # The bar's segments in the order of the counts, each as wide as its share of the cases;
    # a cell of one status has none, for its colour says it all.
    segments = "".join(f'<span style="flex-grow:{n};background:'
                       f'{COLOURS.get(s, UNKNOWN_COLOUR)[0]}"></span>' for s, n in counts.items())
    bar = f'<span class="bar">{segments}</span>' if len(counts) > 1 else ""
    numbers = "&nbsp;&middot; ".join(f'<span class="count">{n} {_esc(SHORT.get(s, s))}</span>'
                                for s, n in counts.items())
    return (f'<td class="cell counts"{column} data-status="{_esc(status)}" '
            f'data-statuses="{_esc(statuses)}"><a href="{_esc(quote(target, safe="/#."))}" '
            f'title="{_esc(breakdown)}" style="background:{background};color:{colour}">'
            f"{bar}{numbers}</a></td>")


def _cell_anchor(algorithm: str, oracle: str) -> str:
    return f"cell-{slug(algorithm)}-{slug(oracle)}"


def _cell_lists(cases: list[dict]) -> str:
    """The cases of every matrix cell that holds several, which the cell links to."""
    blocks = []
    for (algorithm, oracle), entries in _cells(cases).items():
        if len(entries) < 2:
            continue
        items = "".join(f"<li>{_badge(entry.get('status', ''))} {_case_link(entry)} "
                        f"({_esc(entry.get('scene', ''))})</li>" for entry in entries)
        blocks.append(f'<h3 id="{_esc(_cell_anchor(algorithm, oracle))}">{_esc(algorithm)} '
                      f"&times; {_esc(oracle)}</h3><ul>{items}</ul>")
    return "<h2>Cells with several cases</h2>\n" + "\n".join(blocks) if blocks else ""


def _case_link(entry: dict, prefix: str = "cases/") -> str:
    href = quote(prefix + _page_name(entry), safe="/.")
    return f'<a href="{_esc(href)}">{_esc(entry.get("key", ""))}</a>'


def _cases_table(cases: list[dict]) -> str:
    head = ("<tr><th>ID</th><th>Case</th><th>Scene</th><th>Oracle</th><th>Metric</th>"
            "<th>Value</th><th>Threshold</th><th>Status</th><th>Reason</th><th>s</th></tr>")
    rows = "".join(
        f'<tr id="case-{_esc(case_slug(entry.get("key", "")))}" '
        f'data-case="{_esc(entry.get("key", ""))}" '
        f'data-id="{_esc(entry.get("algorithm", ""))}" '
        f'data-status="{_esc(entry.get("status", ""))}" '
        f'data-family="{_esc(_family(entry.get("algorithm", "")))}" '
        f'data-oracle="{_esc(entry.get("oracle", ""))}"><td>{_esc(entry.get("algorithm", ""))}'
        f"</td><td>{_case_link(entry)}</td><td>{_esc(entry.get('scene', ''))}</td>"
        f"<td>{_esc(entry.get('oracle', ''))}</td><td>{_esc(entry.get('metric', ''))}</td>"
        f'<td class="num">{_number(entry.get("value"))}</td>'
        f'<td class="num">{_comparison(entry)}</td><td>{_badge(entry.get("status", ""))}'
        f'{_seal_mark(entry)}</td>'
        f"<td>{_esc(entry.get('reason', ''))}</td>"
        f'<td class="num">{_number(entry.get("seconds"))}</td></tr>'
        for entry in cases)
    return f"<table>{head}{rows}</table>" if cases else "<p>No case ran.</p>"


def _seal_mark(entry: dict) -> str:
    """A mark beside the status of a record whose checksum does not hold
    (:func:`conformance.recording.records.seal_problem`): its numbers may not be what was
    measured."""
    from conformance.recording.records import seal_problem
    problem = seal_problem(entry)
    return f' <span class="edited" title="{_esc(problem)}">edited</span>' if problem else ""


def _seal_note(entry: dict) -> str:
    from conformance.recording.records import seal_problem
    problem = seal_problem(entry)
    return (f'<p class="edited"><strong>Not as measured?</strong> This record is not as the '
            f"runner wrote it: {_esc(problem)}. Run the case again to trust it.</p>"
            if problem else "")


# ----------------------------------------------------------------------------- case page

def _case_page(entry: dict, out_dir: pathlib.Path, sparkline: str = "") -> str:
    algorithm = entry.get("algorithm", "")
    heading = " — ".join([f"{algorithm} {title(algorithm)}".strip(),
                                str(entry.get("oracle", "")), str(entry.get("scene", ""))])
    reason = entry.get("reason") or ""
    back = f"../index.html#case-{case_slug(entry.get('key', ''))}"
    body = [
        f'<p><a href="{_esc(quote(back, safe="/.#"))}">&larr; back to the report</a></p>',
        f"<h1>{_esc(heading)}</h1>",
        f"<p>{_badge(entry.get('status', ''))} <code>{_esc(entry.get('key', ''))}</code></p>",
        _seal_note(entry),
        f"<p><strong>Reason:</strong> {_esc(reason)}</p>" if reason else "",
        f"<p><strong>Oracle:</strong> {CACHE_WORDS[entry['oracle_cache']]}</p>"
        if entry.get("oracle_cache") in CACHE_WORDS else "",
        f'<p class="description">{_esc(entry.get("description", ""))}</p>',
        f"<p><strong>Measured:</strong> {_esc(entry['notes'])}</p>" if entry.get("notes") else "",
        _judged_metric(entry),
        f"<h2>Over time</h2>\n<p>{sparkline} <code>{_esc(entry.get('metric', ''))}</code> in "
        f"each recorded run, oldest left (dot colour: status)</p>" if sparkline else "",
        _reproduce(entry, out_dir), _conditions(entry.get("expect") or []),
        _rules(entry.get("rules") or {}), _metrics_table(entry.get("metrics") or {}),
        _details(entry.get("details") or {}), _images(entry.get("images") or {}, out_dir)]
    return _page(heading, "\n".join(part for part in body if part))


ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENE_ORACLES = ("pyrender", "vtk", "mitsuba", "opengl")   # the oracles `compare` can render


def _scene_oracles() -> tuple[str, ...]:
    """:data:`SCENE_ORACLES` and the 3D oracles installed packages declare (entry points); a
    broken declaration only loses its ``compare`` command here (the run said why)."""
    from oracles import OracleEntryPointError, scene_oracles_from_entry_points
    try:
        return (*SCENE_ORACLES, *scene_oracles_from_entry_points())
    except OracleEntryPointError:
        return SCENE_ORACLES


def _reproduce(entry: dict, out_dir: pathlib.Path) -> str:
    """Where the case is declared, its scene file, and the commands that reproduce it."""
    import os
    cases_dir = pathlib.Path(out_dir).resolve() / "cases"

    def link(path: pathlib.Path) -> str:
        relative = path.relative_to(ROOT).as_posix()
        href = quote(pathlib.Path(os.path.relpath(path, cases_dir)).as_posix(), safe="/.")
        return f'<a href="{_esc(href)}"><code>{_esc(relative)}</code></a>'
    items = []
    module = str(entry.get("module") or "")
    source = ROOT / (module.replace(".", "/") + ".py")
    if module and source.is_file():
        items.append(f"<li>Declared in {link(source)} (module <code>{_esc(module)}</code>)</li>")
    scene = str(entry.get("scene") or "")
    scene_file = next((ROOT / "scenes" / f"{scene}{suffix}" for suffix in (".toml", ".json")
                       if scene and (ROOT / "scenes" / f"{scene}{suffix}").is_file()), None)
    if scene_file is not None:
        items.append(f"<li>Scene file {link(scene_file)}</li>")
    oracle, algorithm = str(entry.get("oracle", "")), str(entry.get("algorithm", ""))
    commands = [f"conformance run --algorithm {algorithm} --oracle {oracle} --out /tmp/case"]
    if scene_file is not None and oracle in _scene_oracles():
        commands.append(f"conformance compare {scene} --oracle {oracle} --json")
    shown = "".join(f'<code class="command">{_esc(c)}</code>' for c in commands)
    return (f"<h2>Reproduce</h2>\n<ul>{''.join(items)}</ul>\n"
            f"<p>From the project's root (<code>.venv/bin/</code> first outside the virtual "
            f"environment):</p>{shown}")


def _judged_metric(entry: dict) -> str:
    seconds = entry.get("seconds")
    timing = "" if seconds is None else f" (ran in {_number(seconds)} s)"
    return (f"<h2>Judged metric</h2>\n<p><code>{_esc(entry.get('metric', ''))}</code> = "
            f"{_number(entry.get('value'))} {_comparison(entry)}{timing}</p>")


def _conditions(conditions: list[dict]) -> str:
    """The further conditions of the case's expectation, each with its measured value."""
    if not conditions:
        return ""
    rows = "".join(
        f"<tr><td><code>{_esc(c.get('metric', ''))}</code></td>"
        f'<td class="num">{_number(c.get("value"))}</td>'
        f"<td>{_esc((c.get('criterion') or {}).get('text', ''))}</td>"
        f"<td>{_badge(c['status']) if c.get('status') else ''}</td></tr>" for c in conditions)
    return ("<h2>Also required</h2>\n<table><tr><th>Metric</th><th>Value</th><th>Criterion</th>"
            f"<th></th></tr>{rows}</table>")


def _rules(rules: dict) -> str:
    if not rules:
        return ""
    rows = "".join(f'<tr><td>{_esc(rule)}</td><td class="num">{_number(count)}</td></tr>'
                   for rule, count in rules.items())
    return f"<h2>Divergence rules</h2>\n<table><tr><th>Rule</th><th>Count</th></tr>{rows}</table>"


def _metrics_table(metrics: dict) -> str:
    if not metrics:
        return ""
    rows = "".join(f'<tr><td>{_esc(name)}</td><td class="num">{_number(value)}</td></tr>'
                   for name, value in sorted(metrics.items()))
    return f"<h2>All metrics</h2>\n<table><tr><th>Metric</th><th>Value</th></tr>{rows}</table>"


def _details(details: dict) -> str:
    rules = details.get("divergence_rules")
    rest = {key: value for key, value in details.items()
            if key not in ("divergence_rules", "error_histograms")}
    parts = [_histograms(details.get("error_histograms"), "Per-pixel error")]
    if isinstance(rules, dict):
        rows = "".join(f'<tr><td>{_esc(rule)}</td><td class="num">{_number(count)}</td></tr>'
                       for rule, count in rules.items())
        parts.append("<h2>Divergence rules</h2>\n<table><tr><th>Rule</th><th>Count</th></tr>"
                     f"{rows or '<tr><td colspan=2>no rule applied</td></tr>'}</table>")
    elif rules is not None:
        rest["divergence_rules"] = rules
    if rest:
        text = json.dumps(rest, indent=2, sort_keys=True, default=str)
        # quote=False keeps the JSON readable in the page source; < and & are still escaped.
        parts.append(f"<h2>Details</h2>\n<pre>{html.escape(text, quote=False)}</pre>")
    return "\n".join(part for part in parts if part)


def _histograms(histograms, heading: str, note: str = "") -> str:
    """The per-pixel error's histograms (``conformance.judging.error_histograms``) as SVG charts."""
    from conformance.judging.error_histograms import KINDS
    from conformance.reporting.charts import histogram_svg as svg
    if not isinstance(histograms, dict):
        return ""
    charts = "".join(svg(histograms[kind], label) for kind, label in KINDS.items()
                     if isinstance(histograms.get(kind), dict))
    return (f"<h2>{_esc(heading)}</h2>\n<p>Pixels per bin (heights on a log scale, each bar's "
            f"lower edge under it, its count in its tooltip){_esc(note)}.</p>\n"
            f'<div class="images">{charts}</div>') if charts else ""


def _image_order(images: dict) -> list[str]:
    """reference, oracle, difference first when present, then the others alphabetically."""
    first = [name for name in FIRST_IMAGES if name in images]
    return first + sorted(name for name in images if name not in FIRST_IMAGES)


def _images(images: dict, out_dir: pathlib.Path) -> str:
    figures = []
    for name in _image_order(images):
        path = str(images[name]).replace("\\", "/")
        caption = CAPTIONS.get(name, _esc(name))
        if not (out_dir / path).is_file():
            caption += " (file missing)"
        source = _esc(quote("../" + path, safe="/."))
        # The picture links to itself so that a large image can be seen at full size.
        figures.append(f'<figure><a href="{source}"><img src="{source}" alt="{_esc(name)}"></a>'
                       f"<figcaption>{caption}</figcaption></figure>")
    return f'<h2>Images</h2>\n<div class="images">{"".join(figures)}</div>' if figures else ""


# ----------------------------------------------------------------------------- agreement

AGREEMENT_MEANING = (
    "Where the reference and an oracle see a different primitive at a pixel (another "
    "instance, another triangle, or coverage on one side only), which renderers side with "
    "which: a split shared by every renderer built on one rasteriser (pyrender, VTK and "
    "OpenGL all run on Mesa's llvmpipe) reads as that rasteriser's convention, one renderer "
    "alone against all the others as that renderer's bug.")
# The classification's counts (conformance.judging.pixel_classes) shown above a scene's rules.
PIXEL_CLASSES = ("pixels.differing", "pixels.edge_band", "pixels.depth_tie",
                 "pixels.unexplained")


def _agreement_section(agreement: dict) -> str:
    """The index's list of scenes with an agreement page, most disagreeing pixels first."""
    if not agreement:
        return ""
    rows = []
    for scene, entry in sorted(agreement.items(),
                               key=lambda item: (-_count(item[1].get("pixels")), item[0])):
        splits = entry.get("splits") or []
        shown = _esc(splits[0].get("line", "")) if splits else "all agree"
        if len(splits) > 1:
            shown += f" (and {len(splits) - 1} other split{'s' * (len(splits) > 2)})"
        href = quote(f"agreement/{case_slug(scene)}.html", safe="/.")
        rows.append(f'<tr><td><a href="{_esc(href)}">{_esc(scene)}</a></td>'
                    f"<td>{_esc(', '.join(map(str, entry.get('names') or [])))}</td>"
                    f"<td>{_esc(entry.get('level', ''))}</td>"
                    f'<td class="num">{_number(entry.get("pixels"))}</td><td>{shown}</td></tr>')
    return ('<h2 id="agreement">Agreement across renderers</h2>\n'
            f"<p>{_esc(AGREEMENT_MEANING)} One page a scene: the renderer &times; renderer "
            "matrix, every split, and the pixels each rule explained.</p>\n"
            "<table><tr><th>Scene</th><th>Renderers</th><th>Level</th><th>Pixels</th>"
            f"<th>Largest split</th></tr>{''.join(rows)}</table>")


def _count(value) -> float:
    return value if isinstance(value, (int, float)) and not isinstance(value, bool) else 0


def _agreement_page(scene: str, entry: dict, cases: list[dict]) -> str:
    """A scene's agreement: the matrix, the splits, and each oracle's rule counts and cases."""
    names = [str(name) for name in entry.get("names") or []]
    head = "".join(f"<th>{_esc(name)}</th>" for name in names)
    rows = "".join(
        f"<tr><th>{_esc(name)}</th>" + "".join(
            f'<td class="num{"" if _count(count) else " zero"}">{_number(count)}</td>'
            for count in row) + "</tr>"
        for name, row in zip(names, entry.get("counts") or []))
    splits = entry.get("splits") or []
    lines = "".join(f"<li>{_esc(split.get('line', ''))}</li>" for split in splits)
    oracles = names[1:]
    own = [c for c in cases if c.get("scene") == scene and c.get("oracle") in oracles]
    body = [
        '<p><a href="../index.html#agreement">&larr; back to the report</a></p>',
        f"<h1>Agreement across renderers &mdash; {_esc(scene)}</h1>",
        f"<p>{_esc(AGREEMENT_MEANING)}</p>",
        f"<p>Judged at the <strong>{_esc(entry.get('level', ''))}</strong> level; "
        f"{_number(entry.get('pixels'))} pixels where some renderer differs from the "
        f"reference.</p>",
        "<h2>Renderer &times; renderer</h2>\n<p>Pixels where the row's and the column's "
        "renderer see a different primitive.</p>"
        f"<table><tr><th></th>{head}</tr>{rows}</table>",
        "<h2>Splits</h2>\n" + (f"<ul>{lines}</ul>" if lines else
                                "<p>None: every renderer shows the reference's primitive at "
                                "every pixel.</p>"),
        _agreement_rules(own, oracles), _left_out(entry.get("left_out")),
        "<h2>Cases</h2>\n<ul>" + "".join(
            f"<li>{_badge(c.get('status', ''))} {_esc(c.get('oracle', ''))}: "
            f"{_case_link(c, '../cases/')}</li>" for c in own) + "</ul>"]
    return _page(f"Agreement: {scene}", "\n".join(part for part in body if part))


def _agreement_rules(cases: list[dict], oracles: list[str]) -> str:
    """Per oracle, the classification's pixel counts and every divergence rule's count on the
    scene (its cases measure one comparison, so a count is the largest any of them gives)."""
    table: dict[str, dict[str, float]] = {}
    for entry in cases:
        metrics, rules = entry.get("metrics") or {}, entry.get("rules") or {}
        counts = {**{name: metrics[name] for name in PIXEL_CLASSES if name in metrics},
                  **rules}
        for name, count in counts.items():
            if isinstance(count, (int, float)) and not isinstance(count, bool):
                cell = table.setdefault(str(name), {})
                cell[entry["oracle"]] = max(cell.get(entry["oracle"], count), count)
    if not table:
        return ""
    head = "".join(f"<th>{_esc(oracle)}</th>" for oracle in oracles)
    rows = "".join(
        f"<tr><td>{_esc(name)}</td>" + "".join(
            f'<td class="num">{_number(counts.get(oracle))}</td>' for oracle in oracles)
        + "</tr>" for name, counts in table.items())
    return ("<h2>Pixels each rule explained</h2>\n<table><tr><th>Rule</th>"
            f"{head}</tr>{rows}</table>")


def _left_out(left_out) -> str:
    if not isinstance(left_out, dict) or not left_out:
        return ""
    items = "".join(f"<li>{_esc(name)}: {_esc(why)}</li>" for name, why in left_out.items())
    return (f"<h2>Left out</h2>\n<p>Renders of another size than the reference's:</p>"
            f"<ul>{items}</ul>")


# ----------------------------------------------------------------------------- mutation score

MUTATION_HEAD = ('<th title="mutants killed by the conformance cases / mutants planted '
                 '(equivalent mutants apart)"><a href="mutants.html">mutants</a></th>')


def _mutation_cell(algorithm: str, tally: dict | None) -> str:
    if not tally or not tally.get("total"):
        return '<td class="cell" title="no mutant of this algorithm">&mdash;</td>'
    status = PASS if tally["killed"] == tally["total"] else FAIL
    background, colour = COLOURS[status]
    return (f'<td class="cell"><a href="mutants.html#{_esc(slug(algorithm))}" '
            f'style="background:{background};color:{colour}">'
            f"{tally['killed']}/{tally['total']}</a></td>")


def _mutation_summary(mutation: dict | None) -> str:
    if not mutation:
        return ""
    total = mutation["summary"]["all"]
    survivors = [m for m in mutation["mutants"] if m["status"] != "killed"]
    return (f"<p>Mutation score: <strong>{total['killed']}/{total['total']}</strong> planted bugs "
            f"killed by the conformance cases ({len(survivors)} survivors, each with its reason, "
            f'on the <a href="mutants.html">mutation page</a>).</p>')


def _mutants_page(mutation: dict) -> str:
    """Every mutant: what it breaks, the case that killed it, or why it survives."""
    summary = mutation["summary"]
    families = "".join(
        f"<tr><td>{_esc(family)}</td><td class=\"num\">{t['killed']}/{t['total']}</td>"
        f"<td class=\"num\">{t['equivalent']}</td></tr>"
        for family, t in summary["families"].items())
    survivors = [m for m in mutation["mutants"] if m["status"] != "killed"]
    survivor_rows = "".join(
        f"<tr><td>{_esc(m['algorithm'])}</td><td><code>{_esc(m['id'])}</code></td>"
        f"<td>{_esc(m['description'])}</td><td>{_esc(m['status'])}</td>"
        f"<td>{_esc(m.get('equivalent') or m.get('reason') or 'no case sees it')}</td></tr>"
        for m in survivors)
    first: dict[str, str] = {}
    for m in mutation["mutants"]:
        first.setdefault(m["algorithm"], m["id"])
    rows = "".join(
        f'<tr{_anchor(m, first)}><td>{_esc(m["algorithm"])}</td>'
        f"<td><code>{_esc(m['id'])}</code></td><td>{_esc(m['description'])}</td>"
        f"<td><code>{_esc(m['file'])}</code></td>"
        f"<td>{_badge(PASS if m['status'] == 'killed' else FAIL, m['status'])}</td>"
        f"<td>{_esc(m.get('killed_by') or m.get('equivalent') or m.get('reason', ''))}</td>"
        f'<td class="num">{_number(m.get("seconds"))}</td></tr>' for m in mutation["mutants"])
    body = (
        '<p><a href="index.html">&larr; back to the report</a></p><h1>Mutation score</h1>'
        f"<p>{summary['all']['killed']}/{summary['all']['total']} planted bugs killed by the "
        f"conformance cases in {format_number(mutation.get('duration_s'))} s. Each mutant is one "
        "plausible bug planted in a copy of the reference and run against the cases of its "
        "family; unit tests are not counted.</p>"
        "<h2>By family</h2><table><tr><th>Family</th><th>Killed</th><th>Equivalent</th></tr>"
        f"{families}</table>"
        "<h2>Survivors</h2>"
        + (f"<table><tr><th>ID</th><th>Mutant</th><th>Bug</th><th>Status</th><th>Why it survives"
           f"</th></tr>{survivor_rows}</table>" if survivors else "<p>None.</p>")
        + "<h2>Every mutant</h2><table><tr><th>ID</th><th>Mutant</th><th>Bug</th><th>File</th>"
          f"<th>Status</th><th>Killed by / reason</th><th>s</th></tr>{rows}</table>")
    return _page("Mutation score", body)


def _anchor(mutant: dict, first: dict) -> str:
    """The matrix links to an algorithm's first mutant row."""
    if first.get(mutant["algorithm"]) != mutant["id"]:
        return ""
    return f' id="{_esc(slug(mutant["algorithm"]))}"'



# ----------------------------------------------------------------------------- algorithm pages

def _algorithm_page_name(algorithm: str) -> str:
    return f"{case_slug(algorithm)}.html"


def _write_algorithm_pages(results: dict, out_dir: pathlib.Path, mutation: dict | None,
                           operators: dict | None, trends: dict | None = None) -> None:
    """``algorithms/<ID>.html`` for every ID with a case and ``oracles/<name>.html`` for every
    oracle: the accuracy report of the ID or the oracle, from the table that ``conformance
    report --format`` prints (:func:`conformance.reporting.accuracy.build`), so that the pages and
    the text never disagree."""
    from conformance.reporting.accuracy import build
    entries = results.get("cases", [])
    images = {entry.get("key"): entry.get("images") or {} for entry in entries}
    histograms = {entry.get("key"): (entry.get("details") or {}).get("error_histograms")
                  for entry in entries}
    scores = (mutation or {}).get("summary", {}).get("algorithms") or {}
    operator_scores = (operators or {}).get("summary", {}).get("algorithms") or {}
    folder = pathlib.Path(out_dir) / "algorithms"
    folder.mkdir(parents=True, exist_ok=True)
    for algorithm in sorted({str(e.get("algorithm") or "") for e in entries} - {""}):
        table = build(results, [algorithm])
        # build takes a family too: an ID without a dash is its own family, and its page must
        # not take the cases of that family's other IDs.
        table.cases = [row for row in table.cases if row["algorithm"] == algorithm]
        table.summary = [cell for cell in table.summary if cell["algorithm"] == algorithm]
        page = _algorithm_page(algorithm, table, images, histograms, scores.get(algorithm),
                               operator_scores.get(algorithm), trends or {})
        (folder / _algorithm_page_name(algorithm)).write_text(page, encoding="utf-8")
    folder = pathlib.Path(out_dir) / "oracles"
    folder.mkdir(parents=True, exist_ok=True)
    for oracle in sorted({str(e.get("oracle") or "") for e in entries} - {""}):
        page = _oracle_page(oracle, build(results, None, [oracle]), histograms,
                            (results.get("run", {}).get("oracles") or {}).get(oracle) or {},
                            trends or {})
        (folder / _oracle_page_name(oracle)).write_text(page, encoding="utf-8")


def _oracle_page_name(oracle: str) -> str:
    return f"{case_slug(oracle)}.html"


def _summed_histograms(rows: list[dict], histograms: dict) -> dict:
    """The histograms of ``rows``' cases added up, each comparison once: the cases of one scene
    and oracle (coverage, ids, depth, colour) judge the same one."""
    from conformance.judging.error_histograms import KINDS, summed
    seen, chosen = set(), []
    for row in rows:
        if histograms.get(row["key"]) and (row["oracle"], row["scene"]) not in seen:
            seen.add((row["oracle"], row["scene"]))
            chosen.append(histograms[row["key"]])
    return {kind: summed(h.get(kind) for h in chosen) for kind in KINDS} if chosen else {}


def _histogram_groups(rows: list[dict], histograms: dict, by: str, heading: str) -> str:
    """One pair of histograms for each value of ``rows``' field ``by`` (an oracle, an ID)."""
    from conformance.judging.error_histograms import KINDS
    from conformance.reporting.charts import histogram_svg as svg
    parts = []
    for name in sorted({row[by] for row in rows}):
        total = _summed_histograms([row for row in rows if row[by] == name], histograms)
        charts = "".join(svg(total[kind], f"{name}: {label}") for kind, label in KINDS.items()
                         if total.get(kind))
        if charts:
            parts.append(f'<h3>{_esc(name)}</h3>\n<div class="images">{charts}</div>')
    return (f"<h2>{_esc(heading)}</h2>\n<p>The pixels of every scene comparison (each scene "
            f"once), per bin (heights on a log scale; a bar's count in its tooltip).</p>\n"
            + "\n".join(parts)) if parts else ""


def _divergence_table(rows: list[dict]) -> str:
    divergences = [row for row in rows if row["band"] is not None]
    bands = "".join(
        f"<tr><td>{_esc(row['algorithm'])}</td><td>{_esc(row['oracle'])}</td>"
        f"<td>{_case_link(row, '../cases/')}</td><td><code>{_esc(row['metric'])}</code></td>"
        f'<td class="num">{_figure(row["value"])}</td><td class="num">{_band(row["band"])}</td>'
        f"<td>{_badge(row['status'])}</td><td>{_esc(row['reason'])}</td></tr>"
        for row in divergences)
    return ("<h2>Known divergences</h2>\n<p>The band each was judged against (a predicted band "
            "bound from the case's own measured prediction) and why the two differ.</p>\n<table>"
            "<tr><th>ID</th><th>Oracle</th><th>Case</th><th>Metric</th><th>Value</th><th>Band"
            f"</th><th>Status</th><th>Reason</th></tr>{bands}</table>") if divergences else ""


def _accuracy_rows(rows: list[dict], trends: dict) -> str:
    """Every case's figures, with its value over the recorded runs (a sparkline, where the
    history holds two runs or more of it)."""
    from conformance.reporting.accuracy import HEADINGS
    heads = "".join(f"<th>{_esc(HEADINGS[c])}</th>" for c in (
        "algorithm", "oracle", "key", "scene", "metric", "value", "criterion", "band", "status",
        "reason")) + "<th>Over the runs</th>"
    body = "".join(
        f"<tr><td>{_esc(row['algorithm'])}</td><td>{_esc(row['oracle'])}</td>"
        f"<td>{_case_link(row, '../cases/')}</td>"
        f"<td>{_esc(row['scene'])}</td><td><code>{_esc(row['metric'])}</code></td>"
        f'<td class="num">{_figure(row["value"])}</td><td>{_esc(row["criterion"])}</td>'
        f'<td class="num">{_band(row["band"])}</td><td>{_badge(row["status"])}</td>'
        f"<td class=\"reason\">{_esc(row['reason'])}</td><td>{trends.get(row['key'], '')}</td>"
        "</tr>" for row in rows)
    return (f"<h2>Every case</h2>\n<p>Over the runs: the case's value in each complete run "
            f"recorded in the folder's history, oldest left (dot colour: status).</p>\n"
            f'<div class="wide"><table><tr>{heads}</tr>{body}</table></div>')


def _count_row(head: str, cell: dict) -> str:
    """A summary cell's row: ``head`` (HTML), its cases by status worst first, their number."""
    badges = " ".join(_badge(status, f"{n} {status}") for status, n in cell["counts"].items())
    return f'<tr><td>{head}</td><td>{badges}</td><td class="num">{cell["total"]}</td></tr>'


def _algorithm_page(algorithm: str, table, images: dict, histograms: dict,
                    mutants: dict | None, operators: dict | None, trends: dict) -> str:
    """One ID's cases against every oracle: the counts, the bands of its known divergences,
    every case's figures side by side, the per-pixel error by oracle, its mutation score, and
    its pictures."""
    heading = f"{algorithm} {title(algorithm)}".strip()
    run = table.run
    counts = "".join(_count_row(
        f'<a href="../oracles/{_esc(quote(_oracle_page_name(cell["oracle"])))}">'
        f"{_esc(cell['oracle'])}</a>", cell) for cell in table.summary)
    body = [
        f'<p><a href="../index.html#{_esc(slug(algorithm))}">&larr; back to the report</a></p>',
        f"<h1>{_esc(heading)}</h1>",
        f"<p>Commit {_esc(run.get('commit', 'unknown'))}, {_esc(run.get('date', 'unknown'))}: "
        f"{len(table.cases)} cases against {len(table.summary)} oracles. The same table as "
        f"text: <code>conformance report --format markdown --algorithm "
        f"{_esc(algorithm)}</code>.</p>",
        _algorithm_mutation(algorithm, mutants, operators),
        "<h2>By oracle</h2>\n<table><tr><th>Oracle</th><th>Cases by status, worst first</th>"
        f"<th>Cases</th></tr>{counts}</table>",
        _divergence_table(table.cases), _accuracy_rows(table.cases, trends),
        _histogram_groups(table.cases, histograms, "oracle", "Per-pixel error by oracle"),
        _algorithm_pictures(table.cases, images)]
    return _page(f"{heading}: accuracy", "\n".join(part for part in body if part))


def _oracle_page(oracle: str, table, histograms: dict, info: dict, trends: dict) -> str:
    """One oracle's cases over every ID: its version, the counts per ID, the bands of its known
    divergences and why, every case's figures, and the per-pixel error per ID."""
    run = table.run
    counts = "".join(_count_row(
        f'<a href="../algorithms/{_esc(quote(_algorithm_page_name(cell["algorithm"])))}">'
        f"{_esc(cell['algorithm'])}</a></td><td>{_esc(title(cell['algorithm']))}", cell)
        for cell in table.summary)
    version = info.get("reason") or ""
    body = [
        '<p><a href="../index.html">&larr; back to the report</a></p>',
        f"<h1>Oracle {_esc(oracle)}: accuracy</h1>",
        f"<p>{_esc(version)}</p>" if version else "",
        f"<p>Commit {_esc(run.get('commit', 'unknown'))}, {_esc(run.get('date', 'unknown'))}: "
        f"{len(table.cases)} cases over {len(table.summary)} algorithm IDs. The same table as "
        f"text: <code>conformance report --format markdown --oracle {_esc(oracle)}</code>.</p>",
        "<h2>By algorithm</h2>\n<table><tr><th>ID</th><th>Algorithm</th><th>Cases by status, "
        f"worst first</th><th>Cases</th></tr>{counts}</table>",
        _divergence_table(table.cases), _accuracy_rows(table.cases, trends),
        _histogram_groups(table.cases, histograms, "algorithm", "Per-pixel error by ID")]
    return _page(f"Oracle {oracle}: accuracy", "\n".join(part for part in body if part))


def _figure(value) -> str:
    """A value as the accuracy report prints it (six digits, as the bands it is read against,
    :func:`conformance.reporting.accuracy.figure`), the full value in its tooltip."""
    from conformance.reporting.accuracy import figure
    return f'<span title="{_esc(repr(value))}">{_esc(figure(value))}</span>'


def _band(bounds: list | None) -> str:
    return "" if bounds is None else f"[{_figure(bounds[0])}, {_figure(bounds[1])}]"


def _algorithm_mutation(algorithm: str, mutants: dict | None, operators: dict | None) -> str:
    """The ID's mutation scores, when a mutation run left its results in the folder."""
    parts = []
    if mutants and mutants.get("total"):
        parts.append(f'<a href="../mutants.html#{_esc(slug(algorithm))}">planted bugs</a>: '
                     f"<strong>{mutants['killed']}/{mutants['total']}</strong> killed by the "
                     f"conformance cases ({mutants.get('equivalent', 0)} equivalent apart)")
    if operators and operators.get("total"):
        parts.append(f'<a href="../operator_mutants.html#{_esc(algorithm)}">operator mutants'
                     f"</a>: <strong>{_esc(operator_report.share(operators))}</strong> killed "
                     "(95% Wilson interval)")
    return f"<p>Mutation score: {'; '.join(parts)}.</p>" if parts else ""


def _algorithm_pictures(rows: list[dict], images: dict) -> str:
    """Each case's first pictures (reference, oracle, difference) in a row, small, each
    linking to itself at full size; loaded lazily, for an ID may have hundreds of cases."""
    lines = []
    for row in rows:
        pictures = images.get(row["key"]) or {}
        shown = [name for name in _image_order(pictures) if name in FIRST_IMAGES]
        figures = "".join(
            f'<figure><a href="{source}"><img class="thumb" loading="lazy" src="{source}" '
            f'alt="{_esc(name)}"></a><figcaption>{_esc(name)}</figcaption></figure>'
            for name, source in ((name, _esc(quote("../" + str(pictures[name]).replace(
                "\\", "/"), safe="/."))) for name in shown))
        if figures:
            lines.append(f"<h3>{_case_link(row, '../cases/')} &mdash; {_esc(row['oracle'])}, "
                         f"{_esc(row['scene'])}</h3>\n<div class=\"images\">{figures}</div>")
    return ("<h2>Pictures</h2>\n<p>Reference, oracle and their difference, side by side (the "
            "scale of each case's page).</p>\n" + "\n".join(lines)) if lines else ""
