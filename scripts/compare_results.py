"""Compare two conformance runs' ``results.json`` case by case, apart from timings.

A restructuring must not change behaviour: every case's status and value (and every other
recorded field: metrics, rule counts, expectations, details, notes) must be identical before and
after. Only the fields that measure time (``seconds``) may differ, with what depends on them or
on the runs before: ``oracle_cache`` (whether an earlier run had the oracle's answer) and
``checksum`` (the seal over the whole record, timings included).

Usage::

    python scripts/compare_results.py BEFORE/results.json AFTER/results.json

prints one line per difference and ``identical: N cases`` when there is none; exit status 0 when
identical, 1 otherwise.
"""
from __future__ import annotations

import json
import math
import sys

# Fields that measure time, which differ from run to run whatever the code does: ``seconds``
# and, at any depth (a case's details), every key ending in ``seconds``.
TIMING_SUFFIX = "seconds"


# A case's fields that differ between two runs of one commit: see the module docstring.
RUN_DEPENDENT = ("oracle_cache", "checksum")


def _untimed(value, top: bool = True):
    """``value`` without the keys that measure time, at every depth (and at the top of a
    case's record, without RUN_DEPENDENT)."""
    if isinstance(value, dict):
        return {k: _untimed(v, False) for k, v in value.items()
                if not str(k).endswith(TIMING_SUFFIX) and not (top and k in RUN_DEPENDENT)}
    if isinstance(value, list):
        return [_untimed(v, False) for v in value]
    return value


def _same(a, b) -> bool:
    """Equality of two JSON values, with NaN equal to NaN (a recorded NaN is a value too)."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return type(a) is type(b) and a == b


def differences(before: dict, after: dict) -> list[str]:
    """Every difference between two results documents, case by case, timings left out.

    Parameters
    ----------
    before, after : dict
        Contents of two ``results.json`` files (``{"cases": [{"key": ..., ...}, ...]}``).

    Returns
    -------
    list of str
        One line per case missing on one side and per field that differs; empty when the two
        runs agree.

    Examples
    --------
    >>> a = {"cases": [{"key": "k", "status": "pass", "value": 1.0, "seconds": 0.5}]}
    >>> b = {"cases": [{"key": "k", "status": "pass", "value": 1.0, "seconds": 0.9}]}
    >>> differences(a, b)
    []
    >>> c = {"cases": [{"key": "k", "status": "fail", "value": 2.0, "seconds": 0.5}]}
    >>> differences(a, c)
    ["k: status 'pass' -> 'fail'", 'k: value 1.0 -> 2.0']
    >>> e = {"cases": [{"key": "k", "details": {"zbuffer_seconds": 0.1, "splits": 2}}]}
    >>> f = {"cases": [{"key": "k", "details": {"zbuffer_seconds": 0.3, "splits": 2}}]}
    >>> differences(e, f)
    []
    >>> g = {"cases": [{"key": "k", "oracle_cache": "hit", "checksum": "9f"}]}
    >>> differences(g, {"cases": [{"key": "k", "oracle_cache": "miss", "checksum": "e6"}]})
    []
    >>> differences(a, {"cases": []})
    ['k: only in before']
    """
    old = {case["key"]: _untimed(case) for case in before["cases"]}
    new = {case["key"]: _untimed(case) for case in after["cases"]}
    lines = [f"{key}: only in before" for key in old if key not in new]
    lines += [f"{key}: only in after" for key in new if key not in old]
    for key in old.keys() & new.keys():
        a, b = old[key], new[key]
        for field in sorted(a.keys() | b.keys()):
            if not _same(a.get(field), b.get(field)):
                lines.append(f"{key}: {field} {a.get(field)!r} -> {b.get(field)!r}")
    return sorted(lines)


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print("usage: compare_results.py BEFORE/results.json AFTER/results.json", file=sys.stderr)
        return 2
    documents = []
    for path in args:
        with open(path, encoding="utf-8") as handle:
            documents.append(json.load(handle))
    lines = differences(*documents)
    for line in lines:
        print(line)
    if not lines:
        print(f"identical: {len(documents[0]['cases'])} cases (timings aside)")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
