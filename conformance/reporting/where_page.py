"""The report's index from an algorithm ID to where it lives: ``where.html``, every catalogue ID
with the number of its functions, cases, tests and mutants, and the "Where it is" section of
each ID's page (``algorithms/<ID>.html``), its four lists.

Both read :func:`conformance.where.places`, the data ``conformance where ID --json`` prints,
computed once a report (the registry's cases, the operator mutants' functions, a parse of
``tests/``); the templates ``where.html`` and ``where_macros.html`` lay it out.
"""
from __future__ import annotations

import os
import pathlib
from urllib.parse import quote

from conformance.catalogue import NO_ORACLE
from conformance.reporting.templating import named_page, page_name, render
from conformance.where import ROOT, Place, function_line


def _href(path: str, from_dir: pathlib.Path, line: int | None = None) -> str:
    """The link from a page in ``from_dir`` to the checkout's file ``path`` (relative to the
    project's root), at ``line`` when given, as a case page links its declaring module."""
    href = quote(pathlib.Path(os.path.relpath(ROOT / path, from_dir)).as_posix(), safe="/.")
    return f"{href}#L{line}" if line else href


def where_section(place: Place, out_dir: pathlib.Path, reported: set[str]) -> dict:
    """The "Where it is" section of ``place``'s ID page: its functions (each linked to its
    file and line), its cases (each linked to its page where the report has it, and to the
    module that declares it), its tests (``path::name``, linked to their file) and its mutants.

    Parameters
    ----------
    place : Place
        The ID's :class:`conformance.where.Place`.
    out_dir : pathlib.Path
        The report folder; the page lies in its ``algorithms/``.
    reported : set of str
        The keys of the report's cases: the cases with a page.

    Returns
    -------
    dict
        ``functions``, ``cases``, ``tests`` (lists of dicts) and ``catalogue_mutants``,
        ``operator_mutants`` and ``no_oracle`` (the reason, or "").

    Examples
    --------
    >>> import tempfile
    >>> from conformance.where import places
    >>> section = where_section(places(["LINE-02"])["LINE-02"],
    ...                         pathlib.Path(tempfile.mkdtemp()), set())
    >>> function = next(f for f in section["functions"] if f["name"] == "bresenham_integer")
    >>> function["href"].endswith(f"reference_impl/raster/lines.py#L{function['line']}")
    True
    """
    page_dir = pathlib.Path(out_dir).resolve() / "algorithms"
    functions = []
    for function in place.functions:
        path, name = function.rsplit(":", 1)
        line = function_line(function)
        functions.append({"path": path, "name": name, "line": line,
                          "href": _href(path, page_dir, line)})
    cases = [{"key": key, "oracle": oracle, "declared_in": declared,
              "declared_href": _href(declared, page_dir),
              "page": f"../cases/{page_name({'key': key})}" if key in reported else ""}
             for key, oracle, declared in place.cases]
    tests = [{"test": test, "href": _href(test.split("::", 1)[0], page_dir)}
             for test in place.tests]
    return {"functions": functions, "cases": cases, "tests": tests,
            "catalogue_mutants": list(place.catalogue_mutants),
            "operator_mutants": place.operator_mutants,
            "no_oracle": NO_ORACLE.get(place.algorithm, "")}


def count_rows(found: dict[str, Place], with_page: set[str]) -> list[dict]:
    """One row of ``where.html`` an ID: its title, the reason where no oracle judges it, its
    counts, and its page's name where the report has one (the IDs in ``with_page``).

    >>> from conformance.where import places
    >>> row = count_rows(places(["HSR-09"]), set())[0]
    >>> row["cases"], row["page"], bool(row["no_oracle"])
    (0, '', True)
    """
    return [{"algorithm": algorithm, "title": place.title,
             "no_oracle": NO_ORACLE.get(algorithm, ""),
             "functions": len(place.functions), "cases": len(place.cases),
             "tests": len(place.tests), "catalogue_mutants": len(place.catalogue_mutants),
             "operator_mutants": place.operator_mutants,
             "page": named_page(algorithm) if algorithm in with_page else ""}
            for algorithm, place in found.items()]


def where_page(found: dict[str, Place], with_page: set[str]) -> str:
    """``where.html``: every ID of ``found`` with its counts, linking to its page's "Where it
    is" section where the report has the page.

    >>> from conformance.where import places
    >>> page = where_page(places(["HSR-09"]), set())
    >>> 'id="HSR-09"' in page and "no oracle:" in page
    True
    """
    return render("where.html", heading="Where each algorithm ID lives",
                  rows=count_rows(found, with_page))
