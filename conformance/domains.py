"""The input domain of every algorithm ID (``docs/input-domains.md``) and the cases covering it.

The document has a section ``## ID title`` for each ID of the catalogue, and in it a table whose
rows begin with a region's short name in backquotes (``| `octant-all` | ... |``): the parameter
ranges and the degenerate inputs the course or the textbooks name; a row marked :data:`GAP`
names a region no case reaches yet. Its last section, :data:`FEATURES`, is the vocabulary of
the suite scenes' features (``conformance.scenes.features``). A case declares the regions
its inputs reach with ``covers=`` (``conformance.registry.case``); :func:`uncovered` lists the
regions no case of their ID names, and :func:`unknown` the names a case gives that its ID's
section does not list. :func:`divergence_only` lists the IDs judged by known divergences alone
(every ID needs a case that can fail on the reference's own algorithm).
"""
from __future__ import annotations

import re
from pathlib import Path

from conformance.judging.criteria import KnownDivergence

DOCUMENT = Path(__file__).resolve().parent.parent / "docs" / "input-domains.md"
FEATURES = "Scene features"
_SECTION = re.compile(r"^## ([A-Z]+-\d{2}\b|Scene features$)")
_REGION = re.compile(r"^\|\s*`([a-z0-9][a-z0-9-]*)`\s*\|")
GAP = "**gap**"


def read_regions(text: str, gaps: bool = False) -> dict[str, list[str]]:
    """ID (or :data:`FEATURES`) -> its regions' names, in the order of the document; with
    ``gaps``, only the regions marked :data:`GAP` (no case reaches them yet).

    >>> text = "## LINE-02 Bresenham\\n| `octant-all` | x |\\n| `tie` | y **gap** |\\n## AA-01 S\\n"
    >>> read_regions(text)
    {'LINE-02': ['octant-all', 'tie'], 'AA-01': []}
    >>> read_regions(text, gaps=True)
    {'LINE-02': ['tie'], 'AA-01': []}
    """
    regions: dict[str, list[str]] = {}
    current = None
    for line in text.splitlines():
        section = _SECTION.match(line)
        if section:
            current = section.group(1)
            regions.setdefault(current, [])
            continue
        region = _REGION.match(line)
        if region and current is not None and (GAP in line or not gaps):
            regions[current].append(region.group(1))
    return regions


def covered(cases) -> dict[str, set[str]]:
    """ID -> the regions its cases name.

    >>> from types import SimpleNamespace as Case
    >>> found = covered([Case(algorithm="A-01", covers=("x",)),
    ...                  Case(algorithm="A-01", covers=("y",))])
    >>> sorted(found["A-01"])
    ['x', 'y']
    """
    names: dict[str, set[str]] = {}
    for declared in cases:
        names.setdefault(declared.algorithm, set()).update(declared.covers)
    return names


def uncovered(regions: dict[str, list[str]], cases) -> dict[str, list[str]]:
    """ID -> its regions that no case of the ID names (IDs with none left out; the scene
    features are a vocabulary, not an ID's domain).

    >>> from types import SimpleNamespace as Case
    >>> uncovered({"A-01": ["x", "y"]}, [Case(algorithm="A-01", covers=("x",))])
    {'A-01': ['y']}
    """
    names = covered(cases)
    missing = {algorithm: [r for r in listed if r not in names.get(algorithm, set())]
               for algorithm, listed in regions.items() if algorithm != FEATURES}
    return {algorithm: left for algorithm, left in missing.items() if left}


def unknown(regions: dict[str, list[str]], cases) -> dict[str, list[str]]:
    """ID -> the names its cases give that neither its section nor :data:`FEATURES` lists.

    >>> from types import SimpleNamespace as Case
    >>> unknown({"A-01": ["x"], FEATURES: ["y"]}, [Case(algorithm="A-01", covers=("x", "y", "z"))])
    {'A-01': ['z']}
    """
    names = covered(cases)
    features = set(regions.get(FEATURES, []))
    extra = {algorithm: sorted(given - set(regions.get(algorithm, [])) - features)
             for algorithm, given in names.items()}
    return {algorithm: left for algorithm, left in extra.items() if left}


def divergence_only(cases) -> list[str]:
    """The IDs whose every case is a known divergence, sorted.

    >>> from types import SimpleNamespace as Case
    >>> from conformance.judging.criteria import Exact
    >>> divergence_only([Case(algorithm="A-01", criterion=KnownDivergence(0, 1, "r")),
    ...                  Case(algorithm="B-01", criterion=KnownDivergence(0, 1, "r")),
    ...                  Case(algorithm="B-01", criterion=Exact(0))])
    ['A-01']
    """
    judged: dict[str, bool] = {}
    for declared in cases:
        exact = not isinstance(declared.criterion, KnownDivergence)
        judged[declared.algorithm] = judged.get(declared.algorithm, False) or exact
    return sorted(algorithm for algorithm, any_exact in judged.items() if not any_exact)
