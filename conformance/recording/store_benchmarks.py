"""Benchmarks in the history store: pytest-benchmark's saved JSON files imported once each (by
content), with every round (``stats.data``), and benchmark rounds measured outside pytest
(the per-scene render timings of a run, the false-alarm measurement, the tests).

Both write the ``benchmarks`` and ``benchmark_rounds`` tables of schema version 2
(:mod:`conformance.recording.store_schema`); the store itself is opened by
:func:`conformance.recording.store.open_store`.
"""
from __future__ import annotations

import json
import sqlite3
from pathlib import Path

from conformance.recording.store_schema import already_imported, content_digest, inserted_id


def import_benchmark_json(connection: sqlite3.Connection, path: Path) -> int | None:
    """Import one pytest-benchmark saved JSON file once; return its run id (None if skipped).

    Every round (``stats.data``, saved with ``--benchmark-save-data``) goes into
    ``benchmark_rounds``; a file saved without them keeps only its median, as one round.
    """
    path = Path(path)
    data = path.read_bytes()
    # by content: the same file copied is one import
    source = f"benchmark:{content_digest(data)}"
    if already_imported(connection, source):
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
                           (source, content_digest(data), json.dumps([run_id])))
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
        run_id = inserted_id(connection.execute(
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
