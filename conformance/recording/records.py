"""``results.json`` as data: written whole, read back checked, each case's record sealed.

A results file is read back by ``conformance report``, ``merge`` and ``run --resume``, and may
have been edited by hand, truncated or produced by something else. :func:`check_results` says
in one line which field is wrong (``results.json: cases[3].criterion: expected an object, got
'x'``) before anything reads it.

Each case's record carries ``checksum``, the SHA-256 of its canonical JSON (sorted keys, no
spaces, the checksum itself left out), written by :func:`seal` as the record is made. It is not
a signature: anyone may recompute it. What it makes visible is an edit that did not: the report
marks a record whose checksum is missing or does not match (:func:`seal_problem`), and a resume
runs such a record again.

>>> record = seal({"key": "k", "status": "pass", "value": 0.5})
>>> seal_problem(record) is None
True
>>> seal_problem(dict(record, value=12345))
'its checksum does not match its content (edited since it was written)'
"""
from __future__ import annotations

import hashlib
import json
import math
import re
from pathlib import Path

from conformance.recording import jsonsafe

CHECKSUM = "checksum"
RESULTS_NAME = "results.json"


def slug(text: str) -> str:
    """``text`` as a file or anchor name: every run of other characters than letters, digits,
    ``.``, ``_`` and ``-`` made one ``-`` (not unique: :func:`case_slug` is).

    >>> slug("HSR-07 / vtk")
    'HSR-07-vtk'
    """
    return re.sub(r"[^A-Za-z0-9._-]+", "-", str(text)).strip("-") or "case"


def case_slug(key) -> str:
    """The file and anchor name of a case key, unique for distinct keys: a key that slugging
    changes gets the start of its SHA-256 appended, so ``a b`` and ``a-b`` get two pages.

    >>> case_slug("a-b"), case_slug("a b")
    ('a-b', 'a-b-c8687a08')
    """
    text = str(key)
    slugged = slug(text)
    if slugged == text:
        return slugged
    return f"{slugged}-{hashlib.sha256(text.encode('utf-8', 'surrogatepass')).hexdigest()[:8]}"


def checksum(record: dict) -> str:
    """The SHA-256 (hex) of ``record``'s canonical strict JSON, its ``checksum`` left out.

    >>> checksum({"b": 1, "a": [1.5, None]}) == checksum({"a": [1.5, None], "b": 1})
    True
    """
    body = {k: v for k, v in record.items() if k != CHECKSUM}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False,
                      ensure_ascii=True)
    return hashlib.sha256(text.encode("ascii")).hexdigest()


def seal(record: dict) -> dict:
    """``record`` with its ``checksum`` set (in place; returned for convenience).

    >>> seal({"key": "k"})["checksum"] == checksum({"key": "k"})
    True
    """
    record[CHECKSUM] = checksum(record)
    return record


def seal_problem(record: dict) -> str | None:
    """Why ``record``'s seal does not hold (no checksum, or one that does not match), or None.

    >>> seal_problem({"key": "k", "status": "pass"})
    'it has no checksum (written by hand, by another program or by an older version)'
    """
    given = record.get(CHECKSUM)
    if not isinstance(given, str):
        return "it has no checksum (written by hand, by another program or by an older version)"
    try:
        if checksum(record) == given:
            return None
    except (TypeError, ValueError):        # not strict JSON: it cannot have been sealed
        pass
    return "its checksum does not match its content (edited since it was written)"


def write_results(results: dict, path: Path):
    """Write ``results`` as strict JSON to ``path`` atomically
    (:func:`conformance.recording.healing.write_atomically`); the run has sealed each record with
    its checksum (:func:`seal`) as it came."""
    from conformance.recording.healing import write_atomically
    write_atomically(jsonsafe.dumps(results, indent=1), Path(path))


class ResultsError(ValueError):
    """A results file that is not a run's results; the message names the file and the field."""


_RUN_FIELDS = {"commit": str, "date": str, "duration_s": (int, float), "machine": dict,
               "oracles": dict, "changes": list, "resumed": list, "shards": list, "shard": str}
_CASE_TEXT = ("key", "status", "algorithm", "oracle", "scene", "metric", "reason", "notes",
              "description", "module")
_CASE_OBJECTS = ("metrics", "rules", "details", "images")
_KINDS = {str: "a string", dict: "an object", list: "a list", (int, float): "a number"}


def _shown(value) -> str:
    return repr(value)[:60]


def _expect(source: str, where: str, value, kind, optional: bool = True):
    if value is None and optional:
        return
    if isinstance(value, bool) or not isinstance(value, kind):
        raise ResultsError(f"{source}: {where}: expected {_KINDS[kind]}, got {_shown(value)}")


def check_results(results, source: str = "results.json", unique_keys: bool = True) -> None:
    """Raise :class:`ResultsError` (one line, naming ``source`` and the field) unless
    ``results`` has the shape of a run's results: an object with ``run`` (an object) and
    ``cases`` (a list of objects, each with a unique string ``key`` and a ``status``, every
    other field of the type the runner writes). ``unique_keys=False`` lets a key appear twice
    (a resume runs such cases again rather than refuse the whole file).

    >>> check_results({"run": {}, "cases": [{"key": "a", "status": "pass", "criterion": "x"}]})
    Traceback (most recent call last):
    ...
    conformance.recording.records.ResultsError: results.json: cases[0].criterion: expected \
an object, got 'x'
    """
    _expect(source, "the file", results, dict, optional=False)
    _expect(source, "run", results.get("run"), dict, optional=False)
    _expect(source, "cases", results.get("cases"), list, optional=False)
    check_run(source, results["run"])
    _check_agreement(source, results.get("agreement"))
    seen: dict[str, int] = {}
    for i, record in enumerate(results["cases"]):
        check_case(source, f"cases[{i}]", record)
        if record["key"] in seen and unique_keys:
            raise ResultsError(f"{source}: cases[{i}].key: {_shown(record['key'])} appears "
                               f"twice (first in cases[{seen[record['key']]}])")
        seen.setdefault(record["key"], i)


def check_run(source: str, run) -> None:
    """Raise :class:`ResultsError` (one line, naming ``source`` and the field) unless ``run``
    has the shape of a results file's ``run``: an object, each field of the type the runner
    writes.

    >>> check_run("results.json", {"oracles": {"vtk": "9.3"}})
    Traceback (most recent call last):
    ...
    conformance.recording.records.ResultsError: results.json: run.oracles.vtk: expected an \
object, got '9.3'
    """
    _expect(source, "run", run, dict, optional=False)
    for name, kind in _RUN_FIELDS.items():
        _expect(source, f"run.{name}", run.get(name), kind)
    for name, info in (run.get("oracles") or {}).items():
        _expect(source, f"run.oracles.{name}", info, dict, optional=False)
    for i, change in enumerate(run.get("changes") or []):
        _expect(source, f"run.changes[{i}]", change, dict, optional=False)
        for field in ("key", "before", "after"):
            _expect(source, f"run.changes[{i}].{field}", change.get(field), str, optional=False)


def check_case(source: str, where: str, record) -> None:
    """Raise :class:`ResultsError` (one line, naming ``source``, the case as ``where`` and the
    field) unless ``record`` has the shape of one entry of ``cases``: an object with a string
    ``key`` and ``status``, every other field of the type the runner writes.

    >>> check_case("results.json", "cases['k']", {"key": "k", "status": "pass", "value": "1"})
    Traceback (most recent call last):
    ...
    conformance.recording.records.ResultsError: results.json: cases['k'].value: expected a \
finite number or null, got '1'
    """
    _expect(source, where, record, dict, optional=False)
    for field in _CASE_TEXT:
        _expect(source, f"{where}.{field}", record.get(field), str,
                optional=field not in ("key", "status"))
    for field in _CASE_OBJECTS:
        _expect(source, f"{where}.{field}", record.get(field), dict)
    for name, path in (record.get("images") or {}).items():
        _expect(source, f"{where}.images.{name}", path, str, optional=False)
    for field in ("value", "seconds"):
        value = record.get(field)
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                                  or not math.isfinite(value)):
            raise ResultsError(f"{source}: {where}.{field}: expected a finite number or null, "
                               f"got {_shown(value)}")
    _expect(source, f"{where}.criterion", record.get("criterion"), dict)
    _expect(source, f"{where}.criterion.text", (record.get("criterion") or {}).get("text"), str)
    _expect(source, f"{where}.expect", record.get("expect"), list)
    for j, condition in enumerate(record.get("expect") or []):
        _expect(source, f"{where}.expect[{j}]", condition, dict, optional=False)


def read_results(path, unique_keys: bool = True) -> dict:
    """The results file at ``path``, checked (:func:`check_results`); :class:`ResultsError`
    names the file and what is wrong with it.

    >>> read_results("no-such-folder/results.json")
    Traceback (most recent call last):
    ...
    conformance.recording.records.ResultsError: no-such-folder/results.json: cannot read the \
results (No such file or directory)
    """
    from pathlib import Path
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
        results = json.loads(text, parse_constant=_refuse)
    except OSError as exc:
        raise ResultsError(f"{path}: cannot read the results ({exc.strerror or exc})") from None
    except UnicodeDecodeError as exc:
        raise ResultsError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except ValueError as exc:
        raise ResultsError(f"{path}: not strict JSON ({exc})") from None
    except RecursionError:
        raise ResultsError(f"{path}: not a run's results (nested too deeply)") from None
    check_results(results, str(path), unique_keys)
    return results


def _check_agreement(source: str, agreement) -> None:
    """The optional ``agreement`` of a run (``conformance.recording.agreement.run_agreement``):
    scene -> an object with ``names`` (strings), ``counts`` (one list of numbers a name) and
    ``splits`` (objects with ``camps``, ``pixels`` and ``line``), each of the type the runner
    writes.

    >>> _check_agreement("r.json", {"cube": {"names": ["reference"], "counts": [[0]],
    ...                                      "splits": [{"camps": [], "pixels": 1, "line": 3}]}})
    Traceback (most recent call last):
    ...
    conformance.recording.records.ResultsError: r.json: agreement.cube.splits[0].line: \
expected a string, got 3
    """
    _expect(source, "agreement", agreement, dict)
    for scene, entry in (agreement or {}).items():
        where = f"agreement.{_shown(scene)[1:-1]}"
        _expect(source, where, entry, dict, optional=False)
        for field in ("names", "counts", "splits"):
            _expect(source, f"{where}.{field}", entry.get(field), list, optional=False)
        for i, name in enumerate(entry["names"]):
            _expect(source, f"{where}.names[{i}]", name, str, optional=False)
        if len(entry["counts"]) != len(entry["names"]):
            raise ResultsError(f"{source}: {where}.counts: expected {len(entry['names'])} rows, "
                               f"one a name, got {len(entry['counts'])}")
        for i, row in enumerate(entry["counts"]):
            _expect(source, f"{where}.counts[{i}]", row, list, optional=False)
            if len(row) != len(entry["names"]):
                raise ResultsError(f"{source}: {where}.counts[{i}]: expected "
                                   f"{len(entry['names'])} numbers, got {len(row)}")
            for j, count in enumerate(row):
                _expect(source, f"{where}.counts[{i}][{j}]", count, (int, float), optional=False)
        for i, split in enumerate(entry["splits"]):
            _expect(source, f"{where}.splits[{i}]", split, dict, optional=False)
            _expect(source, f"{where}.splits[{i}].camps", split.get("camps"), list,
                    optional=False)
            _expect(source, f"{where}.splits[{i}].pixels", split.get("pixels"), (int, float),
                    optional=False)
            _expect(source, f"{where}.splits[{i}].line", split.get("line"), str, optional=False)


def _refuse(constant: str):
    raise ValueError(f"the non-standard constant {constant}")
