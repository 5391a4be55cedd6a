"""The results contract: a case result, a run and a run's results as typed, frozen records.

``results.json`` (:mod:`conformance.recording.records`) is what a run leaves behind, and every
part that reads or writes it (the runner, the SQLite store, JUnit, the merge of shards, the
changes since the previous run, a resume, the report) goes through these three classes:

- :class:`CaseResult`, one entry of ``cases``: the case declared (key, algorithm, scene, oracle,
  metric, criterion, expectations, description, module), its verdict (status, value, reason),
  its measurement (metrics, rule counts, details, notes, images), its time and its seal
  (``checksum``), and the optional fields a run may add (``oracle_cache``, ``fault``);
- :class:`Run`, the ``run`` object: commit, date, duration, machine, each oracle's
  availability, and what a run may add (``changes``, ``shard``, ``shards``, ``resumed``,
  ``subject``);
- :class:`Results`, the whole file: ``schema``, ``run``, ``cases`` and the optional
  ``agreement``.

Each is read by ``from_json`` (the shape checked once, by :mod:`conformance.recording.records`'
checks: a wrong field is a one-line :class:`conformance.recording.records.ResultsError`, a
``ValueError``, naming the case's key and the field) and written back by ``to_json``, which
gives exactly the dict it was read from: the same keys in the same order, so that a file read
and written again is the same bytes and each record's checksum still holds. A key the classes do
not name (the ``<name>_note`` beside a non-finite value, a field of a newer version) is kept in
``extra`` and written back in its place.

The records are frozen: a change is a new record (:meth:`CaseResult.updated`). Their nested
objects (metrics, details, the criterion) are the JSON objects as read, shared, not copied.

>>> record = CaseResult.from_json({"key": "k", "status": "pass", "value": 0.5})
>>> record.status, record.value, record.algorithm
('pass', 0.5, None)
>>> record.updated(fault="crash").to_json()
{'key': 'k', 'status': 'pass', 'value': 0.5, 'fault': 'crash'}
"""
from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, TypeVar

from conformance.recording import records

_Record = TypeVar("_Record", bound="_JsonRecord")


class _JsonRecord:
    """What the three records share: the JSON object's keys in their order (``fields``), the
    keys no attribute names (``extra``), and the way back to that object (``to_json``)."""

    NAMED: ClassVar[tuple[str, ...]] = ()
    """The keys an attribute of the record holds, in the order the runner writes them."""
    REQUIRED: ClassVar[tuple[str, ...]] = ()
    """The keys written even when the record was built in code and they are None."""

    extra: dict[str, Any]
    fields: tuple[str, ...]

    def _set_fields(self) -> None:
        if not self.fields:         # built in code: its own keys, in the runner's order
            present = tuple(name for name in self.NAMED
                            if name in self.REQUIRED or getattr(self, name) is not None)
            object.__setattr__(self, "fields", present + tuple(self.extra))

    @classmethod
    def _from_mapping(cls: type[_Record], data: dict, **converted) -> _Record:
        named = {name: data[name] for name in cls.NAMED if name in data}
        named.update(converted)
        extra = {name: value for name, value in data.items() if name not in cls.NAMED}
        return cls(**named, extra=extra, fields=tuple(data))  # type: ignore[call-arg]

    def _json_value(self, name: str):
        if name not in self.NAMED:
            return self.extra[name]
        value = getattr(self, name)
        return value.to_json() if isinstance(value, _JsonRecord) else value

    def to_json(self) -> dict:
        """The JSON object of this record: its keys in the order it was read (or written by
        the runner), the nested records written too."""
        return {name: self._json_value(name) for name in self.fields}

    def updated(self: _Record, **changes) -> _Record:
        """This record with ``changes``, as ``dict.update`` would make its JSON: a key it has
        keeps its place, a new one comes last."""
        named = {name: value for name, value in changes.items() if name in self.NAMED}
        extra = {**self.extra, **{name: value for name, value in changes.items()
                                  if name not in self.NAMED}}
        order = self.fields + tuple(name for name in changes if name not in self.fields)
        return dataclasses.replace(self, **named, extra=extra,  # type: ignore[type-var]
                                   fields=order)

    def without(self: _Record, name: str) -> _Record:
        """This record without the key ``name`` (as ``dict.pop`` would make its JSON)."""
        extra = {key: value for key, value in self.extra.items() if key != name}
        reset = {name: None} if name in self.NAMED else {}
        return dataclasses.replace(self, **reset, extra=extra,  # type: ignore[type-var]
                                   fields=tuple(key for key in self.fields if key != name))


def _where(data) -> str:
    """How a case's messages name it: by its key when it has a string one.

    >>> _where({"key": "HSR-07/vtk/cube"}), _where({"key": 3})
    ("cases['HSR-07/vtk/cube']", 'cases[?]')
    """
    key = data.get("key") if isinstance(data, dict) else None
    return f"cases[{key!r}]" if isinstance(key, str) else "cases[?]"


@dataclass(frozen=True, kw_only=True)
class CaseResult(_JsonRecord):
    """One case's result, as ``results.json``'s ``cases`` holds it.

    Every field but ``key`` and ``status`` may be missing from a record written by hand or by
    another program (None here; absent again from :meth:`to_json`).

    >>> record = CaseResult.from_json({"key": "HSR-07/vtk/cube", "status": "fail",
    ...                                "value": None, "value_note": "nan: no pixel to compare"})
    >>> record.extra["value_note"], record.failing
    ('nan: no pixel to compare', True)
    >>> CaseResult.from_json({"key": "HSR-07/vtk/cube", "status": "pass", "metrics": []})
    Traceback (most recent call last):
    ...
    conformance.recording.records.ResultsError: a case result: cases['HSR-07/vtk/cube'].metrics: \
expected an object, got []
    """

    NAMED: ClassVar[tuple[str, ...]] = (
        "key", "algorithm", "scene", "oracle", "metric", "value", "threshold", "criterion",
        "expect", "status", "reason", "notes", "description", "module", "metrics", "rules",
        "details", "images", "seconds", "oracle_cache", "fault", records.CHECKSUM)
    REQUIRED: ClassVar[tuple[str, ...]] = ("key", "status")

    key: str
    """The case's unique key (``HSR-07/vtk/cube``)."""
    status: str
    """The verdict (:mod:`conformance.judging.statuses`)."""
    algorithm: str | None = None
    """The algorithm ID of the course catalogue (``HSR-07``)."""
    scene: str | None = None
    oracle: str | None = None
    metric: str | None = None
    """The judged metric's name."""
    value: float | None = None
    """The judged metric's value; None when unmeasured or not finite (``extra`` then holds
    ``value_note``, saying which value it was)."""
    threshold: Any = None
    criterion: dict | None = None
    """The criterion's JSON (``text`` says it in words)."""
    expect: list | None = None
    """The case's further conditions, each judged."""
    reason: str | None = None
    notes: str | None = None
    description: str | None = None
    module: str | None = None
    """The module that declares the case."""
    metrics: dict | None = None
    rules: dict | None = None
    details: dict | None = None
    images: dict | None = None
    """Each picture's path, relative to the results' folder."""
    seconds: float | None = None
    oracle_cache: str | None = None
    """``hit``, ``miss`` or ``partial``: where the oracle's answers came from."""
    fault: str | None = None
    """What the worker did not survive (``timeout``, ``crash``, ``measurement``)."""
    checksum: str | None = None
    """The SHA-256 of the record's canonical JSON (:func:`conformance.recording.records.seal`)."""
    extra: dict[str, Any] = field(default_factory=dict)
    """The record's keys no attribute names (the ``value_note``), by name."""
    fields: tuple[str, ...] = field(default=(), compare=False, repr=False)
    """The record's keys in their order, which :meth:`to_json` keeps."""

    def __post_init__(self):
        self._set_fields()

    @classmethod
    def from_json(cls, data, source: str = "a case result") -> CaseResult:
        """The case result of ``data`` (one entry of ``cases``), its shape checked: a wrong
        field raises :class:`conformance.recording.records.ResultsError` naming ``source``,
        the case's key and the field.

        >>> CaseResult.from_json({"key": "k", "status": "pass", "seconds": "1"})
        Traceback (most recent call last):
        ...
        conformance.recording.records.ResultsError: a case result: cases['k'].seconds: \
expected a finite number or null, got '1'
        """
        records.check_case(source, _where(data), data)
        return cls._from_mapping(data)

    @property
    def failing(self) -> bool:
        """Whether the status is a failure (fail, crash, timeout).

        >>> CaseResult(key="k", status="crash").failing
        True
        """
        from conformance.judging.statuses import FAILING
        return self.status in FAILING

    @property
    def criterion_text(self) -> str | None:
        """The criterion in words, or None.

        >>> CaseResult(key="k", status="pass", criterion={"text": "<= 0.1"}).criterion_text
        '<= 0.1'
        """
        return (self.criterion or {}).get("text")

    def note(self, name: str) -> str | None:
        """The note beside the non-finite value ``name`` (``value``: the judged one), or None.

        >>> CaseResult.from_json({"key": "k", "status": "pass", "value": None,
        ...                       "value_note": "+inf"}).note("value")
        '+inf'
        """
        return self.extra.get(f"{name}_note")

    def sealed(self) -> CaseResult:
        """This record with its ``checksum`` set (:func:`conformance.recording.records.seal`).

        >>> record = CaseResult(key="k", status="pass").sealed()
        >>> records.seal_problem(record.to_json()) is None
        True
        """
        return self.updated(checksum=records.checksum(self.to_json()))

    def seal_problem(self) -> str | None:
        """Why this record's seal does not hold, or None
        (:func:`conformance.recording.records.seal_problem`).

        >>> CaseResult(key="k", status="pass").sealed().updated(value=3).seal_problem()
        'its checksum does not match its content (edited since it was written)'
        """
        return records.seal_problem(self.to_json())


@dataclass(frozen=True, kw_only=True)
class Run(_JsonRecord):
    """The ``run`` object of ``results.json``: where, when and against what a run ran.

    >>> run = Run.from_json({"commit": "abc1234", "date": "2024-01-01T00:00:00+00:00",
    ...                      "oracles": {"vtk": {"available": True, "reason": "VTK 9.3"}}})
    >>> run.commit, run.oracle_version("vtk"), run.shards
    ('abc1234', 'VTK 9.3', None)
    >>> Run.from_json({"duration_s": "long"})
    Traceback (most recent call last):
    ...
    conformance.recording.records.ResultsError: results.json: run.duration_s: expected a \
number, got 'long'
    """

    NAMED: ClassVar[tuple[str, ...]] = (
        "commit", "date", "duration_s", "machine", "oracles", "shard", "subject", "resumed",
        "shards", "changes")

    commit: str | None = None
    """The short commit the run measured (``unknown`` outside a git checkout)."""
    date: str | None = None
    """When it started, ISO 8601 in UTC."""
    duration_s: float | None = None
    machine: dict | None = None
    """``hostname``, ``platform``, ``python``, ``cpu_count``."""
    oracles: dict | None = None
    """Each oracle's availability: ``available``, ``reason`` (its version when available), and
    ``circuit`` when its circuit opened."""
    shard: str | None = None
    """``i/n`` for the i-th of n shards."""
    subject: str | None = None
    """The renderer judged in the reference's place."""
    resumed: list | None = None
    """Each resume: its ``date`` and how many records it ``kept``."""
    shards: list | None = None
    """A merged run's shards: ``folder``, ``shard``, ``duration_s``, ``machine``."""
    changes: list | None = None
    """The cases whose status changed since the previous run (``key``, ``before``,
    ``after``, ``regression``)."""
    extra: dict[str, Any] = field(default_factory=dict)
    fields: tuple[str, ...] = field(default=(), compare=False, repr=False)

    def __post_init__(self):
        self._set_fields()

    @classmethod
    def from_json(cls, data, source: str = "results.json") -> Run:
        """The run of ``data`` (``results.json``'s ``run``), its shape checked."""
        records.check_run(source, data)
        return cls._from_mapping(data)

    def oracle_version(self, name: str) -> str | None:
        """The ``reason`` of oracle ``name``'s availability (its version), or None."""
        return (self.oracles or {}).get(name, {}).get("reason")


@dataclass(frozen=True, kw_only=True)
class Results(_JsonRecord):
    """A run's results, the content of ``results.json``.

    >>> results = Results.from_json({"schema": 1, "run": {"commit": "c"},
    ...                              "cases": [{"key": "k", "status": "pass"}]})
    >>> results.run.commit, [case.key for case in results.cases]
    ('c', ['k'])
    >>> Results.from_json(results.to_json()) == results
    True
    """

    NAMED: ClassVar[tuple[str, ...]] = ("schema", "run", "cases", "agreement")
    REQUIRED: ClassVar[tuple[str, ...]] = ("schema", "run", "cases")

    schema: int | None = 1
    run: Run = field(default_factory=Run)
    cases: tuple[CaseResult, ...] = ()
    agreement: dict | None = None
    """Per scene, the renderer x renderer agreement (:mod:`conformance.recording.agreement`)."""
    extra: dict[str, Any] = field(default_factory=dict)
    fields: tuple[str, ...] = field(default=(), compare=False, repr=False)

    def __post_init__(self):
        self._set_fields()

    def _json_value(self, name: str):
        if name == "cases":
            return [case.to_json() for case in self.cases]
        return super()._json_value(name)

    @classmethod
    def from_json(cls, data, source: str = "results.json", unique_keys: bool = True
                  ) -> Results:
        """The results of ``data``, checked whole first
        (:func:`conformance.recording.records.check_results`; ``unique_keys=False`` lets a key
        appear twice)."""
        records.check_results(data, source, unique_keys)
        return cls._checked(data)

    @classmethod
    def _checked(cls, data: dict) -> Results:
        return cls._from_mapping(data, run=Run._from_mapping(data["run"]),
                                 cases=tuple(CaseResult._from_mapping(case)
                                             for case in data["cases"]))

    @classmethod
    def load(cls, path, unique_keys: bool = True) -> Results:
        """The results file at ``path``, read as strict JSON and checked
        (:func:`conformance.recording.records.read_results`).

        >>> Results.load("no-such-folder/results.json")
        Traceback (most recent call last):
        ...
        conformance.recording.records.ResultsError: no-such-folder/results.json: cannot read \
the results (No such file or directory)
        """
        return cls._checked(records.read_results(path, unique_keys))

    def write(self, path) -> None:
        """Write these results to ``path`` as strict JSON, atomically
        (:func:`conformance.recording.records.write_results`).

        >>> import tempfile
        >>> path = Path(tempfile.mkdtemp()) / "results.json"
        >>> results = Results(run=Run(commit="c"), cases=(CaseResult(key="k", status="pass"),))
        >>> results.write(path)
        >>> Results.load(path) == results
        True
        """
        records.write_results(self.to_json(), Path(path))

    def by_key(self) -> dict[str, CaseResult]:
        """Each case by its key."""
        return {case.key: case for case in self.cases}


def as_results(results: Results | dict, source: str = "results.json") -> Results:
    """``results`` as :class:`Results`: a dict (a run's results built in code or read by
    ``json``) is checked and read.

    >>> as_results({"run": {}, "cases": []}).cases
    ()
    """
    return results if isinstance(results, Results) else Results.from_json(results, source)


def as_case(record: CaseResult | dict, source: str = "a case result") -> CaseResult:
    """``record`` as :class:`CaseResult` (a dict is checked and read).

    >>> as_case({"key": "k", "status": "pass"}).key
    'k'
    """
    return record if isinstance(record, CaseResult) else CaseResult.from_json(record, source)


def as_run(run: Run | dict, source: str = "results.json") -> Run:
    """``run`` as :class:`Run` (a dict is checked and read).

    >>> as_run({"commit": "c"}).commit
    'c'
    """
    return run if isinstance(run, Run) else Run.from_json(run, source)


def cases_of(results: Results | dict) -> tuple[CaseResult, ...]:
    """The case results of ``results``: :class:`Results`, or a dict whose ``cases`` are read
    one by one (a list of cases without a run, as tests and tools build them).

    >>> [case.status for case in cases_of({"cases": [{"key": "k", "status": "fail"}]})]
    ['fail']
    """
    if isinstance(results, Results):
        return results.cases
    return tuple(as_case(case, "results.json") for case in results["cases"])


def cases_json(cases: Iterable[CaseResult]) -> list[dict]:
    """The JSON objects of ``cases``, in their order.

    >>> cases_json([CaseResult(key="k", status="pass")])
    [{'key': 'k', 'status': 'pass'}]
    """
    return [case.to_json() for case in cases]
