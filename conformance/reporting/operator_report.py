"""The report's operator-mutant section: a matrix column per ID and ``operator_mutants.html``.

Read from ``operator_mutants.json`` (:mod:`conformance.mutation.operator_run`) in the report folder:
the column shows each ID's killed / judged share of the drawn mutants with its 95 % interval, and
the page lists the survivors with the line each changes, the equivalent mutants with their
reasons, and every drawn mutant.
"""
from __future__ import annotations

import html
import json
import pathlib

from conformance.mutation.operator_mutants import load_data
from conformance.mutation.operator_run import RESULTS, with_known_equivalents

HEAD = ('<th title="operator mutants (generated, drawn at random) killed by the conformance '
        'cases / judged, with the 95% Wilson interval"><a href="operator_mutants.html">'
        "operator mutants</a></th>")


def read(out_dir: pathlib.Path) -> dict | None:
    """``operator_mutants.json`` of a sample run in ``out_dir``, if there is one, with the
    survivors that ``operator_mutants.toml`` lists as equivalent since shown as such.

    >>> read(pathlib.Path("/nonexistent")) is None
    True
    """
    try:
        data = json.loads((pathlib.Path(out_dir) / RESULTS).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return with_known_equivalents(data, load_data()["equivalent"])


def _esc(text) -> str:
    return html.escape(str(text))


def share(tally: dict | None) -> str:
    """``killed/total (low-high %)``, or ``""`` with nothing judged.

    >>> share({"killed": 27, "total": 30, "interval": [0.744, 0.966]})
    '27/30 (74-97%)'
    """
    if not tally or not tally.get("total"):
        return ""
    low, high = tally["interval"]
    return f"{tally['killed']}/{tally['total']} ({low:.0%}-{high:.0%})".replace("%-", "-")


def matrix_cell(algorithm: str, tally: dict | None) -> str:
    """The matrix cell of one ID: its share, green when every judged mutant was killed.

    >>> matrix_cell("LINE-02", None)
    '<td class="cell" title="no operator mutant of this algorithm drawn">&mdash;</td>'
    """
    if not tally or not tally.get("total"):
        return '<td class="cell" title="no operator mutant of this algorithm drawn">&mdash;</td>'
    colour = "#c8e6c9" if tally["killed"] == tally["total"] else "#ffcdd2"
    return (f'<td class="cell" style="background:{colour}" title="killed / judged (95% '
            f'interval); {tally["equivalent"]} equivalent"><a href="operator_mutants.html#'
            f'{_esc(algorithm)}">{_esc(share(tally))}</a></td>')


def _row(m: dict) -> str:
    return (f"<tr><td>{_esc(', '.join(m['algorithms']))}</td><td><code>{_esc(m['id'])}</code>"
            f"</td><td><code>{_esc(m['where'])}</code> {_esc(m['function'])}</td>"
            f"<td>{_esc(m['operator'])}</td><td><code>{_esc(m['before'])}</code> &rarr; "
            f"<code>{_esc(m['after'])}</code></td><td><code>{_esc(m['source'])}</code></td>"
            f"<td>{_esc(m['status'])}</td>"
            f"<td>{_esc(m.get('killed_by') or m.get('reason') or 'no case sees it')}</td>"
            f"<td class=\"num\">{_esc(m.get('seconds', ''))}</td></tr>")


HEADS = ("<tr><th>IDs</th><th>Mutant</th><th>Where</th><th>Family</th><th>Change</th>"
         "<th>Line it changes</th><th>Status</th><th>Killed by / reason</th><th>s</th></tr>")


def body(data: dict) -> str:
    """The page's HTML body: how the sample was drawn, the score per ID, the survivors, the
    equivalent mutants and every drawn mutant.

    >>> "None." in body({"sample": 1, "seed": 1, "population": 1, "mutants": [],
    ...                  "summary": {"all": {"killed": 0, "total": 0, "interval": None},
    ...                              "algorithms": {}}})
    True
    """
    summary, mutants = data["summary"], data["mutants"]
    ids = "".join(f'<tr id="{_esc(a)}"><td>{_esc(a)}</td><td class="num">{_esc(share(t))}</td>'
                  f'<td class="num">{t["equivalent"]}</td></tr>'
                  for a, t in summary["algorithms"].items())
    survivors = [m for m in mutants if m["status"] not in ("killed", "equivalent")]
    equivalent = [m for m in mutants if m["status"] == "equivalent"]

    def table(rows: list[dict]) -> str:
        return f"<table>{HEADS}{''.join(_row(m) for m in rows)}</table>" if rows else \
            "<p>None.</p>"
    where = f" of {_esc(data['module'])}" if data.get("module") else ""
    marked = (f" {len(data['marked'])} survivors of the run are listed as equivalent since "
              "(conformance/mutation/operator_mutants.toml) and counted so." if data.get("marked")
              else "")
    if data.get("updated"):
        marked += (f" Run again since the draw: {len(data['updated'])} (--mutant); dropped as no "
                   f"longer in the population: {len(data.get('dropped', []))}.")
    return (
        '<p><a href="index.html">&larr; back to the report</a></p><h1>Operator mutants</h1>'
        f"<p>{len(mutants)} mutants drawn at random (seed {_esc(data['seed'])}) from the "
        f"{_esc(data['population'])} operator mutants{where} of <code>reference_impl/</code>: "
        f"<strong>{_esc(share(summary['all']) or '0/0')}</strong> killed by the conformance "
        f"cases (95% Wilson interval), in {_esc(data.get('duration_s', ''))} s. Each is one "
        "operator, number, loop keyword or slice bound changed (the families of mutmut and "
        "cosmic-ray), run against the cases of its function's IDs, then of their families."
        f"{marked}</p>"
        "<h2>By ID</h2><table><tr><th>ID</th><th>Killed (95%)</th><th>Equivalent</th></tr>"
        f"{ids}</table><h2>Survivors</h2>{table(survivors)}"
        f"<h2>Equivalent</h2>{table(equivalent)}<h2>Every drawn mutant</h2>{table(mutants)}")
