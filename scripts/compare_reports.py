"""Compare two HTML report folders page by page, apart from timings, dates and entity spelling.

A restructuring of the report must not change what it shows: the two folders must hold the same
set of ``.html`` pages, and each page must be the same, line by line, once these are masked on
both sides:

* what differs between two runs of one commit whatever the code does: the index's date,
  duration and oracle-cache line, each case's seconds (the cases table's last column, a case
  page's "ran in", a ``*seconds`` field of its details), the oracle-cache line of a case page,
  the date of the accuracy pages, the mutants' seconds, and the benchmark charts of
  ``trends.html`` (times measured);
* the run's own commit and date, read from each folder's ``results.json``, wherever a page
  shows them (two runs compared are of two commits);
* links from a case page to the checkout's files (its module, its scene file), and from an ID
  page's "Where it is" (its functions, its cases' modules, its tests), whose relative path
  depends on where each checkout is;
* the spelling of an escaped quote: ``&quot;``, ``&#34;`` and, in text between tags, a bare
  ``"`` are one character to a browser, as are ``&#x27;``, ``&#39;`` and ``'`` (Python's
  ``html.escape`` writes the first, Jinja2's escape the second).

Usage::

    python scripts/compare_reports.py BEFORE_DIR AFTER_DIR

prints the first differing page with its line in each folder (lines split at ``><`` too, for
the line only: the pages are compared whole) and exits 1; prints ``identical: N pages (B byte
for byte, ...)`` and exits 0 when there is none.
"""
from __future__ import annotations

import pathlib
import re
import sys

MASK = "\N{HORIZONTAL ELLIPSIS}"

# (pages the pattern applies to: a name, a folder with "/", or "" for every page, pattern).
# Each pattern's first group is kept and the rest of its match masked.
TIMINGS = (
    ("index.html", r"(<th>(?:Date|Duration|Oracle cache)</th><td>)[^<]*"),
    # The cases table's last cell holds the case's seconds.
    ("index.html", r'(<td class="num">)<span title="[^"]*">[^<]*</span>(?=</td></tr>)'),
    ("cases/", r"( \(ran in )<span title=\"[^\"]*\">[^<]*</span>"),
    ("cases/", r"(<p><strong>Oracle:</strong> )[^<]*"),
    ("cases/", r'("render_seconds": )\{[^}]*\}'),       # the two sides' render times
    ("cases/", r'("[^"\n]*seconds": )[^,\n]*'),
    ("algorithms/", r"(<p>Commit [^,<]*, )[^:<]*"),
    ("oracles/", r"(<p>Commit [^,<]*, )[^:<]*"),
    ("mutants.html", r"(killed by the conformance cases in )[^ <]*"),
    ("mutants.html", r'(<td class="num">)<span title="[^"]*">[^<]*</span>(?=</td></tr>)'),
    ("trends.html", r"(<svg)[\s\S]*?</svg>"),
    # A link out of the report folder to the checkout: its module or its scene file.
    ("cases/", r'(href=")(?:\.\./)+[^"]*?/(?=(?:conformance|scenes)/)'),
    # From an ID's "Where it is" to the checkout: its functions, declaring modules and tests.
    ("algorithms/", r'(href=")(?:\.\./)+[^"]*?/(?=(?:conformance|reference_impl|tests)/)'),
)
QUOTES = {"&#34;": "&quot;", "&#39;": "&#x27;"}
TEXT_QUOTES = {"&quot;": '"', "&#x27;": "'"}


def _applies(scope: str, name: str) -> bool:
    return not scope or name == scope or (scope.endswith("/") and name.startswith(scope))


def normalised(name: str, text: str) -> str:
    """``text``, the page ``name`` of a report folder, with timings, dates, links to the
    checkout and the spelling of escaped quotes made the same for every run.

    Parameters
    ----------
    name : str
        The page's path in its folder, with ``/`` (``index.html``, ``cases/k.html``).
    text : str
        The page.

    Returns
    -------
    str
        The page as compared.

    Examples
    --------
    >>> normalised("index.html", "<tr><th>Date</th><td>2026-12-25</td></tr>")
    '<tr><th>Date</th><td>…</td></tr>'
    >>> normalised("cases/k.html", '<pre>"a": 1</pre><p title="&#34;">&#39;</p>')
    '<pre>"a": 1</pre><p title="&quot;">\\'</p>'
    """
    for spelling, canonical in QUOTES.items():
        text = text.replace(spelling, canonical)

    def between_tags(match: re.Match) -> str:
        part = match.group(0)
        for entity, character in TEXT_QUOTES.items():
            part = part.replace(entity, character)
        return part
    text = re.sub(r"(?<=>)[^<>]+(?=<)", between_tags, text)
    for scope, pattern in TIMINGS:
        if _applies(scope, name):
            text = re.sub(pattern, lambda match: match.group(1) + MASK, text)
    return text


def _first_line(old: str, new: str) -> str:
    """Where two different pages part: the line (lines split at ``><`` too, for a page may be
    one long line) of each around their first differing character."""
    at = next((i for i, (a, b) in enumerate(zip(old, new)) if a != b), min(len(old), len(new)))
    number = old.count("\n", 0, at) + old.count("><", 0, at) + 1

    def line(text: str) -> str:
        start = max(text.rfind("\n", 0, at) + 1, text.rfind("><", 0, at) + 1)
        ends = [end for end in (text.find("\n", at), text.find("><", at) + 1) if end > 0]
        return text[start:min(ends, default=len(text))]
    return f"line {number}: {line(old)!r} -> {line(new)!r}"


def _run_marks(folder: pathlib.Path) -> list[str]:
    """The run's commit and date as the folder's ``results.json`` states them (none without
    one), the longest first so that a date is masked whole before a part of it."""
    import json
    try:
        run = json.loads((folder / "results.json").read_text(encoding="utf-8"))["run"]
    except (OSError, ValueError, KeyError, TypeError):
        return []
    return sorted((str(run[k]) for k in ("commit", "date") if run.get(k)), key=len,
                  reverse=True)


def _pages(folder: pathlib.Path) -> set[str]:
    return {path.relative_to(folder).as_posix() for path in folder.rglob("*.html")}


def first_difference(before: pathlib.Path, after: pathlib.Path) -> tuple[str | None, int, int]:
    """The first difference between two report folders, with how many pages they hold and how
    many of those are byte for byte the same.

    Parameters
    ----------
    before, after : pathlib.Path
        Two report folders.

    Returns
    -------
    tuple
        ``(difference, pages, identical)``: ``difference`` is ``None`` when every page is the
        same after :func:`normalised`, else one line naming the page and the line.

    Examples
    --------
    >>> import tempfile
    >>> a, b = (pathlib.Path(tempfile.mkdtemp()) for _ in range(2))
    >>> _ = (a / "index.html").write_text("<p>x</p>"), (b / "index.html").write_text("<p>y</p>")
    >>> first_difference(a, b)[0]
    "index.html line 1: '<p>x</p>' -> '<p>y</p>'"
    """
    names = _pages(before) | _pages(after)
    only = sorted(names - _pages(after)) + sorted(names - _pages(before))
    if only:
        side = "before" if only[0] in _pages(before) else "after"
        return f"{only[0]}: only in {side}", len(names), 0
    identical = 0
    marks = _run_marks(before), _run_marks(after)
    for name in sorted(names):
        old = (before / name).read_text(encoding="utf-8")
        new = (after / name).read_text(encoding="utf-8")
        if old == new:
            identical += 1
            continue
        for mark in marks[0]:
            old = old.replace(mark, MASK)
        for mark in marks[1]:
            new = new.replace(mark, MASK)
        old, new = normalised(name, old), normalised(name, new)
        if old != new:
            return f"{name} {_first_line(old, new)}", len(names), identical
    return None, len(names), identical


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2 or not all(pathlib.Path(arg).is_dir() for arg in args):
        print("usage: compare_reports.py BEFORE_DIR AFTER_DIR", file=sys.stderr)
        return 2
    difference, pages, identical = first_difference(*map(pathlib.Path, args))
    if difference:
        print(difference)
        return 1
    print(f"identical: {pages} pages ({identical} byte for byte; the others once timings, "
          f"dates, checkout links and quote entities are masked)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
