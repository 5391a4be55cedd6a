"""The report's operator-mutant section: a matrix column per ID and ``operator_mutants.html``.

Read from ``operator_mutants.json`` (:mod:`conformance.mutation.operator_run`) in the report folder:
the column shows each ID's killed / judged share of the drawn mutants with its 95 % interval, and
the page lists the survivors with the line each changes, the equivalent mutants with their
reasons, and every drawn mutant.
"""
from __future__ import annotations

import json
import pathlib

from markupsafe import Markup

from conformance.mutation.operator_mutants import load_data
from conformance.mutation.operator_run import RESULTS, with_known_equivalents
from conformance.reporting.templating import macro

TEMPLATE = "operator_macros.html"

# The matrix's column heading, linking to the page.
HEAD = macro(TEMPLATE, "head")()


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


def share(tally: dict | None) -> str:
    """``killed/total (low-high %)``, or ``""`` with nothing judged.

    >>> share({"killed": 27, "total": 30, "interval": [0.744, 0.966]})
    '27/30 (74-97%)'
    """
    if not tally or not tally.get("total"):
        return ""
    low, high = tally["interval"]
    return f"{tally['killed']}/{tally['total']} ({low:.0%}-{high:.0%})".replace("%-", "-")


def matrix_cell(algorithm: str, tally: dict | None) -> Markup:
    """The matrix cell of one ID: its share, green when every judged mutant was killed.

    >>> matrix_cell("LINE-02", None)
    Markup('<td class="cell" title="no operator mutant of this algorithm drawn">&mdash;</td>')
    >>> "#c8e6c9" in matrix_cell("LINE-02", {"killed": 2, "total": 2, "equivalent": 0,
    ...                                       "interval": [0.34, 1.0]})
    True
    """
    return macro(TEMPLATE, "matrix_cell")(algorithm, tally, share(tally))


def body(data: dict) -> Markup:
    """The page's HTML body: how the sample was drawn, the score per ID, the survivors, the
    equivalent mutants and every drawn mutant.

    >>> "None." in body({"sample": 1, "seed": 1, "population": 1, "mutants": [],
    ...                  "summary": {"all": {"killed": 0, "total": 0, "interval": None},
    ...                              "algorithms": {}}})
    True
    """
    summary, mutants = data["summary"], data["mutants"]
    by_id = [(algorithm, share(tally), tally["equivalent"])
             for algorithm, tally in summary["algorithms"].items()]
    return macro(TEMPLATE, "body")(
        data, share(summary["all"]), by_id,
        [m for m in mutants if m["status"] not in ("killed", "equivalent")],
        [m for m in mutants if m["status"] == "equivalent"])
