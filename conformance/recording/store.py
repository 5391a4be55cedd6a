"""The history store: every run's cases and benchmark rounds in one SQLite file.

``<out>/history.sqlite`` (stdlib :mod:`sqlite3`) keeps, for every run, its commit, date, machine,
Python and each oracle's version string (the ``reason`` of its availability check, which names
the renderer's version); every case result (status, judged value, every metric and rule count,
seconds); and every benchmark of pytest-benchmark's saved JSON (``reports/benchmarks/``) with
every round, not only its median, so that a later test can compare distributions.

The schema, its migrations and the rows' shared conventions are
:mod:`conformance.recording.store_schema`'s; the benchmark files and rounds
:mod:`conformance.recording.store_benchmarks`'. Every write is a transaction (``with
connection:``): a run killed half-way leaves the store readable, with that run marked
incomplete (``runs.complete = 0``) and holding the cases it recorded.

The JSON-lines history (``history.jsonl``, one line a run: status, value, seconds of each case)
is imported once: the ``imports`` table remembers each file imported and its digest, and a
benchmark file is imported once too.

A store that cannot be read heals (:func:`open_store`): on open SQLite's own ``PRAGMA
integrity_check`` must answer ``ok``; a file that is not a database, is malformed, fails the
check or cannot be read at all (a link to ``/dev/zero``) is moved aside with the time
(:func:`conformance.recording.healing.move_aside`, one line on stderr), and a fresh store is
started, rebuilt by :func:`open_folder_store` from the folder's ``results.json`` and
``history.jsonl`` as far as they can be read. A folder that cannot be written is refused before
the store is opened (:class:`conformance.recording.healing.FolderNotWritable`).

>>> from conformance.recording.store_schema import schema_version
>>> connection = open_store(":memory:")
>>> schema_version(connection) == SCHEMA_VERSION
True
>>> run = begin_run(connection, {"commit": "abc1234", "date": "2024-01-01T00:00:00+00:00",
...                              "machine": {"hostname": "ci"}, "oracles": {}})
>>> record_case(connection, run, {"key": "k", "status": "pass", "value": 0.5, "seconds": 0.1})
>>> finish_run(connection, run)
>>> connection.execute("SELECT status, value FROM case_results").fetchall()
[('pass', 0.5)]
"""
from __future__ import annotations

import json
import os
import sqlite3
from pathlib import Path

from conformance.recording.records import ResultsError
from conformance.recording.results import (
    CaseResult,
    Results,
    Run,
    as_case,
    as_results,
    as_run,
)
from conformance.recording.store_benchmarks import import_benchmarks
from conformance.recording.store_schema import (
    SCHEMA_VERSION,
    StoreError,
    already_imported,
    content_digest,
    inserted_id,
    json_number,
    migrate,
)

STORE_NAME = "history.sqlite"


def open_store(path, upto: int = SCHEMA_VERSION, report=None, rebuild=None
               ) -> sqlite3.Connection:
    """Open (creating if needed) the store at ``path`` and migrate it to schema ``upto``.

    A damaged store is moved aside and a fresh one started (``report`` is told in one line;
    :func:`conformance.recording.healing.warn` by default), then handed to ``rebuild``, when given.

    Parameters
    ----------
    path : str or pathlib.Path
        The SQLite file (``":memory:"`` for a throwaway store).
    upto : int
        The schema version to migrate to (tests migrate an old store step by step).
    report : callable, optional
        Told, in one line, that a damaged store was moved aside.
    rebuild : callable, optional
        Called with the fresh connection after a damaged store was moved aside.

    Returns
    -------
    sqlite3.Connection

    >>> from conformance.recording.store_schema import schema_version
    >>> schema_version(open_store(":memory:", upto=1))
    1
    """
    if str(path) == ":memory:":
        connection = sqlite3.connect(":memory:")
        connection.execute("PRAGMA foreign_keys = ON")
        migrate(connection, upto)
        return connection
    from conformance.recording.healing import check_writable, move_aside, warn
    path = Path(path)
    check_writable(path.parent)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        return _open_checked(path, upto)
    except _Damaged as exc:
        _CHECKED.discard(str(path.resolve()))
        move_aside(path, f"damaged history store ({exc})", report or warn,
                   siblings=("-wal", "-shm"))
    connection = _open_checked(path, upto)
    if rebuild is not None:
        rebuild(connection)
    return connection


class _Damaged(Exception):
    """What SQLite said of a store it cannot read."""


_CHECKED: set[str] = set()      # the stores this process has checked, by resolved path


def _open_checked(path: Path, upto: int) -> sqlite3.Connection:
    """The connection to a store that passed ``PRAGMA integrity_check``, migrated; raises
    :class:`_Damaged` for a damaged one, :class:`StoreError` for one that cannot be used."""
    if os.path.lexists(path) and not path.is_file():
        raise _Damaged("not a regular file")
    # A second process (a shard, the runner's per-case writes) may hold the write lock
    # for the length of one transaction: wait for it rather than fail.
    connection = sqlite3.connect(str(path), timeout=30)
    try:
        # The check reads every page and index: measured here, 2.1 s on a store of 100 runs
        # of 800 cases with 15 metrics each (117 MB; quick_check, which skips the indexes'
        # content, 0.4 s). A command opens its store up to five times (the run, the report's
        # charts, the regressions), so each store is checked once a process: after that the
        # process has itself been reading and writing it through SQLite.
        key = str(path.resolve())
        if key not in _CHECKED:
            verdict = [row[0] for row in connection.execute("PRAGMA integrity_check(5)")]
            if verdict != ["ok"]:
                raise _Damaged("integrity check: " + "; ".join(map(str, verdict)))
            _CHECKED.add(key)
        connection.execute("PRAGMA foreign_keys = ON")
        # A write-ahead log keeps a killed writer's store readable (its transaction is simply
        # not there), and NORMAL sync skips the fsync per transaction that a case-by-case
        # record would otherwise pay (measured: ~10 ms a case here); a crash of the machine
        # itself may lose the last cases, which --resume runs again.
        connection.execute("PRAGMA journal_mode = WAL")
        connection.execute("PRAGMA synchronous = NORMAL")
        migrate(connection, upto)
    except sqlite3.OperationalError as exc:
        connection.close()
        if str(exc) == "disk I/O error":        # e.g. a link to /dev/zero: nothing to read
            raise _Damaged(str(exc)) from None
        raise StoreError(f"{path}: cannot use the history store ({exc}); make it writable or "
                         f"move it away") from None
    except sqlite3.DatabaseError as exc:        # not a database, malformed
        connection.close()
        raise _Damaged(str(exc)) from None
    except BaseException:
        connection.close()
        raise
    return connection


def open_folder_store(out_dir: Path, report=None) -> sqlite3.Connection:
    """The store of the output folder ``out_dir``; a damaged one is replaced by a fresh store
    rebuilt from the folder's ``results.json`` (when it is a run's results) and
    ``history.jsonl`` (the lines that can be read).

    >>> open_folder_store(Path(__file__) / "out")   # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    conformance.recording.healing.FolderNotWritable: .../store.py/out: .../store.py is not \
a folder; choose another --out
    """
    out_dir = Path(out_dir)
    return open_store(out_dir / STORE_NAME, report=report,
                      rebuild=lambda connection: _rebuild(connection, out_dir, report))


def _rebuild(connection: sqlite3.Connection, out_dir: Path, report=None):
    results = _readable_results(out_dir / "results.json")
    if results is not None:
        record_results(connection, results)
    import_history_jsonl(connection, out_dir / "history.jsonl", report)


def _readable_results(path: Path) -> Results | None:
    """``path``'s content when it is a run's results, with those of its cases that can be
    read (:class:`conformance.recording.results.CaseResult`), else None."""
    try:
        results = json.loads(path.read_text(encoding="utf-8"))
        run = as_run(results["run"])
        cases = results["cases"]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if not isinstance(cases, list):
        return None
    readable = []
    for case in cases:
        try:
            readable.append(as_case(case))
        except ResultsError:        # a damaged case is left out, the others rebuilt
            continue
    return Results(run=run, cases=tuple(readable))


def begin_run(connection: sqlite3.Connection, run: Run | dict, kind: str = "conformance"
              ) -> int:
    """Record a run's metadata (:class:`conformance.recording.results.Run`, or its JSON) and
    return its id; the run is incomplete.

    ``run.oracles`` maps each oracle to ``{"available", "reason"}``; the reason of an
    available oracle is its version string, kept as such.
    """
    run = as_run(run)
    machine = run.machine or {}
    with connection:
        cursor = connection.execute(
            "INSERT INTO runs (kind, commit_id, date, hostname, platform, python, cpu_count, "
            "duration_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            (kind, run.commit or "unknown", run.date or "", machine.get("hostname"),
             machine.get("platform"), machine.get("python"), machine.get("cpu_count"),
             run.duration_s))
        run_id = inserted_id(cursor)
        connection.executemany(
            "INSERT INTO run_oracles (run_id, oracle, available, version) VALUES (?, ?, ?, ?)",
            [(run_id, name, int(bool(status.get("available"))), status.get("reason"))
             for name, status in (run.oracles or {}).items()])
    return run_id


def record_oracle(connection: sqlite3.Connection, run_id: int, name: str, status: dict):
    """Record (or replace) one oracle's availability in a run: the runner learns it when the
    oracle's worker is ready, after :func:`begin_run`.

    >>> connection = open_store(":memory:")
    >>> run = begin_run(connection, {"commit": "abc", "date": "d", "oracles": {}})
    >>> record_oracle(connection, run, "vtk", {"available": True, "reason": "VTK 9.3"})
    >>> connection.execute("SELECT oracle, available, version FROM run_oracles").fetchall()
    [('vtk', 1, 'VTK 9.3')]
    """
    with connection:
        connection.execute(
            "INSERT OR REPLACE INTO run_oracles (run_id, oracle, available, version) "
            "VALUES (?, ?, ?, ?)",
            (run_id, name, int(bool(status.get("available"))), status.get("reason")))


def record_case(connection: sqlite3.Connection, run_id: int, record: CaseResult | dict):
    """Record one case of a run (:class:`conformance.recording.results.CaseResult`, or a
    ``results.json`` case entry), in one transaction.

    Called once a case (the runner may call it as each case ends) or by :func:`record_results`;
    recording the same key twice replaces the first record.
    """
    record = as_case(record)
    value, text = json_number(record.value)
    criterion = record.criterion
    rows = [(run_id, record.key, kind, name, *json_number(v))
            for kind, values in (("metric", record.metrics), ("rule", record.rules))
            for name, v in (values or {}).items()]
    with connection:
        connection.execute("DELETE FROM case_metrics WHERE run_id = ? AND key = ?",
                           (run_id, record.key))
        connection.execute(
            "INSERT OR REPLACE INTO case_results (run_id, key, algorithm, oracle, scene, metric, "
            "status, value, value_text, criterion, seconds, reason) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            (run_id, record.key, record.algorithm, record.oracle, record.scene, record.metric,
             record.status, value, text,
             json.dumps(criterion) if criterion is not None else None, record.seconds,
             record.reason))
        connection.executemany(
            "INSERT INTO case_metrics (run_id, key, kind, name, value, value_text) "
            "VALUES (?, ?, ?, ?, ?, ?)", rows)


def finish_run(connection: sqlite3.Connection, run_id: int, duration_s: float | None = None):
    """Mark a run complete (its duration too, when given)."""
    with connection:
        connection.execute("UPDATE runs SET complete = 1, duration_s = COALESCE(?, duration_s) "
                           "WHERE id = ?", (duration_s, run_id))


def record_results(connection: sqlite3.Connection, results: Results | dict) -> int:
    """Record a whole run (:class:`conformance.recording.results.Results`, or the content of
    ``results.json``); return the run's id."""
    results = as_results(results)
    run_id = begin_run(connection, results.run)
    for record in results.cases:
        record_case(connection, run_id, record)
    finish_run(connection, run_id, results.run.duration_s)
    return run_id


def import_history_jsonl(connection: sqlite3.Connection, path: Path, report=None) -> int:
    """Import ``history.jsonl`` once (its runs become complete runs of kind ``history.jsonl``).

    Returns the number of runs imported (0 when the file is missing or already imported).
    Lines the runs appended after the import are not imported again: those runs are in the
    store already, recorded by the run itself. A file missing at the first import counts as
    imported (empty): every line written after it comes from a run that recorded itself, and
    importing it later would count those runs twice. A line whose run is in the store already
    (a conformance run of the same commit and date: the store was rebuilt from its
    results.json) is not imported again. A damaged file is healed first
    (:func:`conformance.recording.history.read_history`).
    """
    path = Path(path)
    source = f"history.jsonl:{path.resolve()}"
    if already_imported(connection, source):
        return 0
    if not path.exists():
        with connection:
            connection.execute("INSERT INTO imports (source, digest, run_ids) VALUES (?, ?, ?)",
                               (source, content_digest(b""), "[]"))
        return 0
    from conformance.recording.history import read_history
    entries = read_history(path, report)
    data = path.read_bytes() if path.is_file() else b""
    recorded = set(connection.execute(
        "SELECT commit_id, date FROM runs WHERE kind = 'conformance'").fetchall())
    run_ids = []
    with connection:   # one transaction: a killed import imports nothing and is retried
        for entry in entries:
            if (entry.get("commit") or "unknown", entry.get("date") or "") in recorded:
                continue
            cursor = connection.execute(
                "INSERT INTO runs (kind, commit_id, date, duration_s, complete) "
                "VALUES ('history.jsonl', ?, ?, ?, 1)",
                (entry.get("commit") or "unknown", entry.get("date") or "",
                 entry.get("duration_s")))
            run_ids.append(cursor.lastrowid)
            for key, (status, value, seconds) in entry.get("cases", {}).items():
                number, text = json_number(value)
                connection.execute(
                    "INSERT INTO case_results (run_id, key, status, value, value_text, seconds) "
                    "VALUES (?, ?, ?, ?, ?, ?)", (cursor.lastrowid, key, status, number, text,
                                                  seconds))
        connection.execute("INSERT INTO imports (source, digest, run_ids) VALUES (?, ?, ?)",
                           (source, content_digest(data), json.dumps(run_ids)))
    return len(run_ids)


def record_run(out_dir: Path, results: Results | dict, benchmarks_dir: Path | None = None) -> int:
    """What ``conformance run`` does once its cases are done: the store under ``out_dir`` gets
    the folder's ``history.jsonl`` of before the store (once), this run, and every saved
    benchmark file not imported yet. Returns this run's id."""
    out_dir = Path(out_dir)
    connection = open_folder_store(out_dir)
    try:
        import_history_jsonl(connection, out_dir / "history.jsonl")
        run_id = record_results(connection, results)
        import_benchmarks(connection, benchmarks_dir or out_dir / "benchmarks")
        return run_id
    finally:
        connection.close()
