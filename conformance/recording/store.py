"""The history store: every run's cases and benchmark rounds in one SQLite file.

``<out>/history.sqlite`` (stdlib :mod:`sqlite3`) keeps, for every run, its commit, date, machine,
Python and each oracle's version string (the ``reason`` of its availability check, which names
the renderer's version); every case result (status, judged value, every metric and rule count,
seconds); and every benchmark of pytest-benchmark's saved JSON (``reports/benchmarks/``) with
every round, not only its median, so that a later test can compare distributions.

The schema is versioned with SQLite's ``PRAGMA user_version`` and migrated forward by the
scripts of :data:`MIGRATIONS`, one a version, each applied in its own transaction. Every write
is a transaction (``with connection:``): a run killed half-way leaves the store readable, with
that run marked incomplete (``runs.complete = 0``) and holding the cases it recorded.

The JSON-lines history (``history.jsonl``, one line a run: status, value, seconds of each case)
is imported once: the ``imports`` table remembers each file imported and its digest, and a
benchmark file is imported once too.

A store that cannot be read heals (:func:`open_store`): on open SQLite's own ``PRAGMA
integrity_check`` must answer ``ok``; a file that is not a database, is malformed, fails the
check or cannot be read at all (a link to ``/dev/zero``) is moved aside with the time
(:func:`conformance.recording.healing.move_aside`, one line on stderr), and a fresh store is
started, rebuilt by :func:`open_folder_store` from the folder's ``results.json`` and
``history.jsonl`` as far as they can be read. A folder that cannot be written is refused before the
store is opened (:class:`conformance.recording.healing.FolderNotWritable`).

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

import hashlib
import json
import math
import os
import sqlite3
from pathlib import Path

STORE_NAME = "history.sqlite"

# One script a schema version; version N is reached by applying scripts 1..N in order. A script
# is never edited once released: a change of schema is a new script.
MIGRATIONS = {
    1: """
    CREATE TABLE runs (
        id INTEGER PRIMARY KEY,
        kind TEXT NOT NULL,              -- 'conformance' | 'benchmark' | 'history.jsonl'
        commit_id TEXT NOT NULL,
        date TEXT NOT NULL,
        hostname TEXT, platform TEXT, python TEXT, cpu_count INTEGER,
        duration_s REAL,
        complete INTEGER NOT NULL DEFAULT 0
    );
    CREATE TABLE run_oracles (
        run_id INTEGER NOT NULL REFERENCES runs(id),
        oracle TEXT NOT NULL, available INTEGER, version TEXT,
        PRIMARY KEY (run_id, oracle)
    );
    CREATE TABLE case_results (
        run_id INTEGER NOT NULL REFERENCES runs(id),
        key TEXT NOT NULL, algorithm TEXT, oracle TEXT, scene TEXT, metric TEXT,
        status TEXT NOT NULL,
        value REAL,                      -- NULL when not a finite number (then value_text)
        value_text TEXT,
        criterion TEXT,                  -- the criterion's JSON
        seconds REAL, reason TEXT,
        PRIMARY KEY (run_id, key)
    );
    CREATE TABLE case_metrics (
        run_id INTEGER NOT NULL, key TEXT NOT NULL,
        kind TEXT NOT NULL,              -- 'metric' | 'rule'
        name TEXT NOT NULL, value REAL, value_text TEXT,
        PRIMARY KEY (run_id, key, kind, name)
    );
    CREATE INDEX case_results_key ON case_results(key);
    """,
    2: """
    CREATE TABLE benchmarks (
        id INTEGER PRIMARY KEY,
        run_id INTEGER NOT NULL REFERENCES runs(id),
        group_name TEXT, name TEXT NOT NULL, fullname TEXT NOT NULL,
        side TEXT,                       -- 'reference' | 'oracle:NAME' (extra_info["side"])
        version TEXT,                    -- the oracle package's version, when the run saved it
        rounds INTEGER, median REAL,
        UNIQUE (run_id, fullname)
    );
    CREATE TABLE benchmark_rounds (
        benchmark_id INTEGER NOT NULL REFERENCES benchmarks(id),
        round INTEGER NOT NULL, seconds REAL NOT NULL,
        PRIMARY KEY (benchmark_id, round)
    );
    CREATE TABLE imports (
        source TEXT PRIMARY KEY, digest TEXT NOT NULL, run_ids TEXT NOT NULL
    );
    """,
}
SCHEMA_VERSION = max(MIGRATIONS)


class StoreError(RuntimeError):
    """The store cannot be used for a reason other than damage (a read-only file, a schema
    newer than this program's); the message names the file and what to do."""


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
    # A second process (a shard, the other engineer's per-case writes) may hold the write lock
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


def _readable_results(path: Path) -> dict | None:
    """``path``'s content when it is a run's results whose cases can be recorded, else None."""
    try:
        results = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not (isinstance(results, dict) and isinstance(results.get("run"), dict)
            and isinstance(results.get("cases"), list)):
        return None
    cases = [c for c in results["cases"] if isinstance(c, dict) and isinstance(c.get("key"), str)
             and isinstance(c.get("status"), str)]
    return {**results, "cases": cases}


def schema_version(connection: sqlite3.Connection) -> int:
    """The store's schema version (0 for an empty file).

    >>> schema_version(sqlite3.connect(":memory:"))
    0
    """
    return connection.execute("PRAGMA user_version").fetchone()[0]


def migrate(connection: sqlite3.Connection, upto: int = SCHEMA_VERSION):
    """Apply the migration scripts after the store's version, each in one transaction.

    >>> connection = open_store(":memory:", upto=1)
    >>> migrate(connection); schema_version(connection)
    2
    """
    current = schema_version(connection)
    if current > SCHEMA_VERSION:
        raise StoreError(f"history store schema {current} is newer than this program's "
                         f"{SCHEMA_VERSION}; upgrade the project to read it")
    for version in range(current + 1, upto + 1):
        # executescript commits first, so the script runs in an explicit transaction of its own
        # with the version bump: a migration is applied whole or not at all.
        connection.executescript(f"BEGIN;\n{MIGRATIONS[version]}\n"
                                 f"PRAGMA user_version = {version};\nCOMMIT;")


def _number(value) -> tuple[float | None, str | None]:
    """A JSON value as (finite float or None, text when it is not a finite number)."""
    if isinstance(value, bool):
        return float(value), None
    if isinstance(value, (int, float)) and math.isfinite(value):
        return float(value), None
    return None, None if value is None else str(value)


def _row_id(cursor: sqlite3.Cursor) -> int:
    """The id of the row an INSERT just made (sqlite3's lastrowid is None only before one)."""
    assert cursor.lastrowid is not None, "called after an INSERT"
    return cursor.lastrowid


def begin_run(connection: sqlite3.Connection, run: dict, kind: str = "conformance") -> int:
    """Record a run's metadata (``results["run"]``) and return its id; the run is incomplete.

    ``run["oracles"]`` maps each oracle to ``{"available", "reason"}``; the reason of an
    available oracle is its version string, kept as such.
    """
    machine = run.get("machine") or {}
    with connection:
        cursor = connection.execute(
            "INSERT INTO runs (kind, commit_id, date, hostname, platform, python, cpu_count, "
            "duration_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            (kind, run.get("commit") or "unknown", run.get("date") or "", machine.get("hostname"),
             machine.get("platform"), machine.get("python"), machine.get("cpu_count"),
             run.get("duration_s")))
        run_id = _row_id(cursor)
        connection.executemany(
            "INSERT INTO run_oracles (run_id, oracle, available, version) VALUES (?, ?, ?, ?)",
            [(run_id, name, int(bool(status.get("available"))), status.get("reason"))
             for name, status in (run.get("oracles") or {}).items()])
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


def record_case(connection: sqlite3.Connection, run_id: int, record: dict):
    """Record one case of a run (a ``results.json`` case entry), in one transaction.

    Called once a case (the runner may call it as each case ends) or by :func:`record_results`;
    recording the same key twice replaces the first record.
    """
    value, text = _number(record.get("value"))
    criterion = record.get("criterion")
    rows = [(run_id, record["key"], kind, name, *_number(v))
            for kind, field in (("metric", "metrics"), ("rule", "rules"))
            for name, v in (record.get(field) or {}).items()]
    with connection:
        connection.execute("DELETE FROM case_metrics WHERE run_id = ? AND key = ?",
                           (run_id, record["key"]))
        connection.execute(
            "INSERT OR REPLACE INTO case_results (run_id, key, algorithm, oracle, scene, metric, "
            "status, value, value_text, criterion, seconds, reason) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            (run_id, record["key"], record.get("algorithm"), record.get("oracle"),
             record.get("scene"), record.get("metric"), record["status"], value, text,
             json.dumps(criterion) if criterion is not None else None, record.get("seconds"),
             record.get("reason")))
        connection.executemany(
            "INSERT INTO case_metrics (run_id, key, kind, name, value, value_text) "
            "VALUES (?, ?, ?, ?, ?, ?)", rows)


def finish_run(connection: sqlite3.Connection, run_id: int, duration_s: float | None = None):
    """Mark a run complete (its duration too, when given)."""
    with connection:
        connection.execute("UPDATE runs SET complete = 1, duration_s = COALESCE(?, duration_s) "
                           "WHERE id = ?", (duration_s, run_id))


def record_results(connection: sqlite3.Connection, results: dict) -> int:
    """Record a whole run (the content of ``results.json``); return the run's id."""
    run_id = begin_run(connection, results["run"])
    for record in results.get("cases", []):
        record_case(connection, run_id, record)
    finish_run(connection, run_id, results["run"].get("duration_s"))
    return run_id


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _imported(connection: sqlite3.Connection, source: str) -> bool:
    return connection.execute("SELECT 1 FROM imports WHERE source = ?",
                              (source,)).fetchone() is not None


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
    if _imported(connection, source):
        return 0
    if not path.exists():
        with connection:
            connection.execute("INSERT INTO imports (source, digest, run_ids) VALUES (?, ?, ?)",
                               (source, _digest(b""), "[]"))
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
                number, text = _number(value)
                connection.execute(
                    "INSERT INTO case_results (run_id, key, status, value, value_text, seconds) "
                    "VALUES (?, ?, ?, ?, ?, ?)", (cursor.lastrowid, key, status, number, text,
                                                  seconds))
        connection.execute("INSERT INTO imports (source, digest, run_ids) VALUES (?, ?, ?)",
                           (source, _digest(data), json.dumps(run_ids)))
    return len(run_ids)


def import_benchmark_json(connection: sqlite3.Connection, path: Path) -> int | None:
    """Import one pytest-benchmark saved JSON file once; return its run id (None if skipped).

    Every round (``stats.data``, saved with ``--benchmark-save-data``) goes into
    ``benchmark_rounds``; a file saved without them keeps only its median, as one round.
    """
    path = Path(path)
    data = path.read_bytes()
    source = f"benchmark:{_digest(data)}"     # by content: the same file copied is one import
    if _imported(connection, source):
        return None
    saved = json.loads(data)
    commit, machine = saved.get("commit_info") or {}, saved.get("machine_info") or {}
    versions = saved.get("oracle_versions") or {}
    with connection:
        cursor = connection.execute(
            "INSERT INTO runs (kind, commit_id, date, hostname, platform, python, complete) "
            "VALUES ('benchmark', ?, ?, ?, ?, ?, 1)",
            (commit.get("id") or "unknown", saved.get("datetime") or "", machine.get("node"),
             f"{machine.get('system', '')} {machine.get('release', '')}".strip() or None,
             machine.get("python_version")))
        run_id = cursor.lastrowid
        for bench in saved.get("benchmarks", []):
            side = (bench.get("extra_info") or {}).get("side")
            stats = bench.get("stats") or {}
            rounds = stats.get("data") or ([stats["median"]] if "median" in stats else [])
            oracle = side.split(":", 1)[1] if side and side.startswith("oracle:") else None
            row = connection.execute(
                "INSERT INTO benchmarks (run_id, group_name, name, fullname, side, version, "
                "rounds, median) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                (run_id, bench.get("group"), bench["name"], bench.get("fullname", bench["name"]),
                 side, versions.get(oracle) if oracle else None, len(rounds),
                 stats.get("median")))
            connection.executemany(
                "INSERT INTO benchmark_rounds (benchmark_id, round, seconds) VALUES (?, ?, ?)",
                [(row.lastrowid, i, float(s)) for i, s in enumerate(rounds)])
        connection.execute("INSERT INTO imports (source, digest, run_ids) VALUES (?, ?, ?)",
                           (source, _digest(data), json.dumps([run_id])))
    return run_id


def import_benchmarks(connection: sqlite3.Connection, folder: Path) -> list[int]:
    """Import every saved benchmark JSON under ``folder`` not imported yet, oldest first."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    files = sorted(folder.rglob("*.json"), key=lambda p: (p.name, str(p)))
    return [run for run in (import_benchmark_json(connection, f) for f in files) if run]


def record_benchmark_rounds(connection: sqlite3.Connection, run: dict, rounds: dict) -> int:
    """Record benchmark rounds measured outside pytest; return the run's id.

    ``rounds`` maps ``(group, side)`` to a list of seconds (the false-alarm measurement and the
    tests inject rounds this way; pytest-benchmark's own files go through
    :func:`import_benchmark_json`).
    """
    machine = run.get("machine") or {}
    with connection:
        run_id = _row_id(connection.execute(
            "INSERT INTO runs (kind, commit_id, date, hostname, python, complete) "
            "VALUES ('benchmark', ?, ?, ?, ?, 1)",
            (run["commit"], run.get("date") or "", machine.get("hostname"),
             machine.get("python"))))
        for (group, side), seconds in rounds.items():
            bench = connection.execute(
                "INSERT INTO benchmarks (run_id, group_name, name, fullname, side, version, "
                "rounds, median) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                (run_id, group, f"{group}:{side}", f"{group}:{side}", side,
                 (run.get("versions") or {}).get(side), len(seconds),
                 float(sorted(seconds)[len(seconds) // 2]))).lastrowid
            connection.executemany(
                "INSERT INTO benchmark_rounds (benchmark_id, round, seconds) VALUES (?, ?, ?)",
                [(bench, i, float(s)) for i, s in enumerate(seconds)])
    return run_id


def record_run(out_dir: Path, results: dict, benchmarks_dir: Path | None = None) -> int:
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
