"""What every page of the HTML report shares: the Jinja2 environment, the status colours and
words, the number formats and the page names.

The templates live in ``templates/`` beside this module (package data). The environment
escapes every value a template prints (``autoescape``): case reasons hold exception messages
and oracle versions, which may contain anything. Only the SVG charts that
:mod:`conformance.reporting.charts` writes are marked safe, with :func:`generated`. A fragment
that one page's module computes for another page's template (the operator mutants' matrix
cells, the HSR-09 section, the benchmark sections) is a macro of ``templates/`` called through
:func:`macro`, which escapes every value as a page does. An undefined name in a template raises
(``StrictUndefined``).
"""
from __future__ import annotations

import math
from urllib.parse import quote

import jinja2
from markupsafe import Markup

from conformance.catalogue import title
from conformance.judging.statuses import (
    CRASH,
    FAIL,
    KNOWN_DIVERGENCE,
    NOT_SUPPORTED,
    PASS,
    QUALITY_WARNING,
    SKIPPED,
    STATUSES,
    TIMEOUT,
)
from conformance.recording.records import case_slug, slug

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

# What a case record's ``oracle_cache`` says (conformance.running.runner.cache_outcome), for a
# reader.
CACHE_WORDS = {"hit": "every oracle answer read from the oracle cache",
               "partial": "some oracle answers read from the oracle cache, the rest computed",
               "miss": "every oracle answer computed (and kept in the oracle cache)"}

FIRST_IMAGES = ("reference", "oracle", "difference")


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


def generated(fragment: str) -> Markup:
    """HTML that this package's own code wrote (an SVG chart of
    :mod:`conformance.reporting.charts`, the index's filter script), marked so that the
    templates print it as it is. Those writers escape every text of the results they hold;
    nothing else may go through here.

    >>> generated('<svg class="chart"></svg>')
    Markup('<svg class="chart"></svg>')
    """
    return Markup(fragment)


def macro(template: str, name: str):
    """The macro ``name`` of ``template`` (of ``templates/``): called, it returns its HTML as
    ``Markup``, every value it prints escaped, for a page's template to print as it is.

    >>> macro("macros.html", "heading_line")("<x>")
    Markup('<h1>&lt;x&gt;</h1>')
    """
    return getattr(ENVIRONMENT.get_template(template).module, name)


def page_name(entry) -> str:
    """A case's page under ``cases/``: of a :class:`conformance.recording.results.CaseResult`,
    or of its JSON (as the templates hold it).

    >>> page_name({"key": "hsr-07-pyrender-zbuffer"})
    'hsr-07-pyrender-zbuffer.html'
    """
    key = entry.get("key", "case") if isinstance(entry, dict) else entry.key
    return f"{case_slug(key)}.html"


def named_page(name: str) -> str:
    """The page of an algorithm ID under ``algorithms/`` or of an oracle under ``oracles/``.

    >>> named_page("HSR-07")
    'HSR-07.html'
    """
    return f"{case_slug(name)}.html"


def family(algorithm: str) -> str:
    """An algorithm ID's family, the part before its first dash.

    >>> family("HSR-07")
    'HSR'
    """
    return str(algorithm).split("-")[0]


def image_order(images: dict) -> list[str]:
    """reference, oracle, difference first when present, then the others alphabetically.

    >>> image_order({"flip": 1, "oracle": 2, "coverage": 3, "reference": 4})
    ['reference', 'oracle', 'coverage', 'flip']
    """
    first = [name for name in FIRST_IMAGES if name in images]
    return first + sorted(name for name in images if name not in FIRST_IMAGES)


def _url(path: str, safe: str = "/.") -> str:
    """A path quoted for an ``href``: the filter ``url`` of the templates."""
    return quote(str(path), safe=safe)


def _figure(value) -> str:
    from conformance.reporting.accuracy import figure
    return figure(value)


ENVIRONMENT = jinja2.Environment(
    loader=jinja2.PackageLoader("conformance.reporting", "templates"),
    autoescape=True, undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
    extensions=["jinja2.ext.do"],
    # The templates are the package's files, which do not change while a report is written:
    # no check of their modification time at every page (11,000 calls of os.stat a full report).
    auto_reload=False)
ENVIRONMENT.filters.update(format_number=format_number, figure=_figure, repr=repr, url=_url,
                           slug=slug, case_slug=case_slug, page_name=page_name,
                           named_page=named_page, family=family, algorithm_title=title)
ENVIRONMENT.globals.update(colours=COLOURS, unknown_colour=UNKNOWN_COLOUR, short=SHORT,
                           statuses=STATUSES, PASS=PASS, FAIL=FAIL, SKIPPED=SKIPPED,
                           TIMEOUT=TIMEOUT)


def render(template: str, **data: object) -> str:
    """The page or fragment ``template`` of ``templates/`` filled with ``data``.

    >>> render("base.html", heading="<x>").splitlines()[0]
    '<!DOCTYPE html>'
    >>> "<title>&lt;x&gt;</title>" in render("base.html", heading="<x>")
    True
    """
    return ENVIRONMENT.get_template(template).render(**data)
