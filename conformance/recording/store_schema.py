"""The history store's schema: the migration scripts, one a version, and the conventions its
rows share (a JSON value as a number and a text column, the id of an inserted row, the digest
the ``imports`` table keeps), for :mod:`conformance.recording.store` (runs and cases) and
:mod:`conformance.recording.store_benchmarks` (benchmark files and rounds).

The schema is versioned with SQLite's ``PRAGMA user_version`` and migrated forward by the
scripts of :data:`MIGRATIONS`, each applied in its own transaction with its version bump.
"""
from __future__ import annotations

import hashlib
import math
import sqlite3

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


def schema_version(connection: sqlite3.Connection) -> int:
    """The store's schema version (0 for an empty file).

    >>> schema_version(sqlite3.connect(":memory:"))
    0
    """
    return connection.execute("PRAGMA user_version").fetchone()[0]


def migrate(connection: sqlite3.Connection, upto: int = SCHEMA_VERSION):
    """Apply the migration scripts after the store's version, each in one transaction.

    >>> connection = sqlite3.connect(":memory:")
    >>> migrate(connection, upto=1); schema_version(connection)
    1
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


def json_number(value) -> tuple[float | None, str | None]:
    """A JSON value as the store's pair of columns: (finite float or None, text when it is not a
    finite number), e.g. ``value`` and ``value_text``.

    >>> json_number(0.5), json_number(True), json_number(float("inf")), json_number(None)
    ((0.5, None), (1.0, None), (None, 'inf'), (None, None))
    """
    if isinstance(value, bool):
        return float(value), None
    if isinstance(value, (int, float)) and math.isfinite(value):
        return float(value), None
    return None, None if value is None else str(value)


def inserted_id(cursor: sqlite3.Cursor) -> int:
    """The id of the row an INSERT just made (sqlite3's lastrowid is None only before one)."""
    assert cursor.lastrowid is not None, "called after an INSERT"
    return cursor.lastrowid


def content_digest(data: bytes) -> str:
    """The SHA-256 hex digest of a file's bytes, as the ``imports`` table keeps it.

    >>> content_digest(b"")[:12]
    'e3b0c44298fc'
    """
    return hashlib.sha256(data).hexdigest()


def already_imported(connection: sqlite3.Connection, source: str) -> bool:
    """Whether the ``imports`` table holds ``source`` (a file, or a benchmark file's content,
    is imported once)."""
    return connection.execute("SELECT 1 FROM imports WHERE source = ?",
                              (source,)).fetchone() is not None
