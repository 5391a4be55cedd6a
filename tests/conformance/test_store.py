"""The SQLite history store: schema migrations, runs, cases, benchmark rounds, imports once,
and a run killed in the middle of a write leaving the store readable."""
from __future__ import annotations

import json
import sqlite3
import subprocess
import sys

from conformance.recording.store import (
    begin_run,
    finish_run,
    import_history_jsonl,
    open_store,
    record_case,
    record_results,
)
from conformance.recording.store_benchmarks import import_benchmark_json, import_benchmarks
from conformance.recording.store_schema import SCHEMA_VERSION, schema_version
from tests.conftest import ROOT

RUN = {"commit": "abc1234", "date": "2024-05-01T10:00:00+00:00", "duration_s": 3.5,
       "machine": {"hostname": "ci-1", "platform": "Linux-6", "python": "3.11.2",
                   "cpu_count": 2},
       "oracles": {"pyrender": {"available": True, "reason": "pyrender 0.1.45 on osmesa"},
                   "vtk": {"available": False, "reason": "no module named vtk"}}}
CASE = {"key": "HSR-07/pyrender/cube", "algorithm": "HSR-07", "oracle": "pyrender",
        "scene": "cube", "metric": "depth.max_rel", "status": "pass", "value": 2e-5,
        "criterion": {"kind": "at_most", "bound": 1e-4, "loose": None, "text": "<= 0.0001"},
        "metrics": {"depth.max_rel": 2e-5, "color.ssim": 0.999, "depth.max_abs": "inf"},
        "rules": {"top-left tie": 3}, "seconds": 0.42, "reason": ""}


def saved_benchmark(commit: str, date: str, rounds: dict) -> dict:
    """A file as pytest-benchmark saves it with --benchmark-save-data (the fields read)."""
    return {"commit_info": {"id": commit, "dirty": False}, "datetime": date,
            "machine_info": {"node": "ci-1", "system": "Linux", "release": "6",
                             "python_version": "3.11.2"},
            "oracle_versions": {"pyrender": "pyrender 0.1.45"},
            "benchmarks": [{"group": group, "name": f"test_{side}", "fullname": f"t::{side}",
                            "extra_info": {"side": side},
                            "stats": {"median": sorted(data)[len(data) // 2], "data": data}}
                           for (group, side), data in rounds.items()]}


def test_open_store_new_file_at_latest_schema(tmp_path):
    connection = open_store(tmp_path / "h.sqlite")
    assert schema_version(connection) == SCHEMA_VERSION == 2
    tables = {n for (n,) in connection.execute("SELECT name FROM sqlite_master "
                                               "WHERE type = 'table'")}
    assert {"runs", "run_oracles", "case_results", "case_metrics", "benchmarks",
            "benchmark_rounds", "imports"} <= tables


def test_migrate_version_1_store_keeps_its_runs(tmp_path):
    path = tmp_path / "h.sqlite"
    old = open_store(path, upto=1)
    record_results(old, {"run": RUN, "cases": [CASE]})
    old.close()
    connection = open_store(path)
    assert schema_version(connection) == 2
    assert connection.execute("SELECT key, status FROM case_results").fetchall() == [
        (CASE["key"], "pass")]
    assert connection.execute("SELECT count(*) FROM benchmarks").fetchone() == (0,)


def test_open_store_newer_schema_says_so(tmp_path):
    path = tmp_path / "h.sqlite"
    sqlite3.connect(path).execute("PRAGMA user_version = 99")
    try:
        open_store(path)
    except RuntimeError as exc:
        assert "schema 99 is newer" in str(exc)
    else:
        raise AssertionError("a newer schema must be refused")


def test_record_results_every_field(tmp_path):
    connection = open_store(tmp_path / "h.sqlite")
    run_id = record_results(connection, {"run": RUN, "cases": [CASE]})
    assert connection.execute("SELECT commit_id, hostname, python, cpu_count, complete FROM runs "
                              "WHERE id = ?", (run_id,)).fetchone() == (
        "abc1234", "ci-1", "3.11.2", 2, 1)
    assert connection.execute("SELECT oracle, available, version FROM run_oracles "
                              "ORDER BY oracle").fetchall() == [
        ("pyrender", 1, "pyrender 0.1.45 on osmesa"), ("vtk", 0, "no module named vtk")]
    assert connection.execute("SELECT status, value, seconds, metric FROM case_results"
                              ).fetchone() == ("pass", 2e-5, 0.42, "depth.max_rel")
    assert connection.execute("SELECT kind, name, value, value_text FROM case_metrics "
                              "ORDER BY kind, name").fetchall() == [
        ("metric", "color.ssim", 0.999, None), ("metric", "depth.max_abs", None, "inf"),
        ("metric", "depth.max_rel", 2e-5, None), ("rule", "top-left tie", 3.0, None)]


def test_record_case_twice_replaces(tmp_path):
    connection = open_store(tmp_path / "h.sqlite")
    run_id = begin_run(connection, RUN)
    record_case(connection, run_id, CASE)
    record_case(connection, run_id,
                dict(CASE, status="fail", value=0.5, metrics={"a": 1}, rules={}))
    assert connection.execute("SELECT status, value FROM case_results").fetchall() == [
        ("fail", 0.5)]
    assert connection.execute("SELECT name FROM case_metrics").fetchall() == [("a",)]


KILLED = """
import os, signal, sys
from conformance.recording.store import open_store, begin_run, record_case
c = open_store(sys.argv[1])
run = begin_run(c, {"commit": "dead", "date": "2024-05-02", "oracles": {}})
record_case(c, run, {"key": "first", "status": "pass", "value": 1})
c.execute("BEGIN")
c.execute("INSERT INTO case_results (run_id, key, status) VALUES (?, 'second', 'pass')", (run,))
os.kill(os.getpid(), signal.SIGKILL)      # killed inside the transaction of the second case
"""


def test_killed_run_leaves_store_readable(tmp_path):
    path = tmp_path / "h.sqlite"
    completed = subprocess.run([sys.executable, "-c", KILLED, str(path)], cwd=ROOT,
                               capture_output=True, timeout=60)
    assert completed.returncode == -9
    connection = open_store(path)
    assert connection.execute("PRAGMA integrity_check").fetchone() == ("ok",)
    assert connection.execute("SELECT complete FROM runs").fetchall() == [(0,)]
    assert connection.execute("SELECT key FROM case_results").fetchall() == [("first",)]


def test_import_history_jsonl_once(tmp_path):
    history = tmp_path / "history.jsonl"
    history.write_text("".join(json.dumps({"commit": c, "date": d, "duration_s": 1.0,
                                           "cases": {"k": ["pass", v, 0.1]}}) + "\n"
                               for c, d, v in [("a1", "1", 0.5), ("b2", "2", "nan")]))
    connection = open_store(tmp_path / "h.sqlite")
    assert import_history_jsonl(connection, history) == 2
    with history.open("a") as stream:       # a run appends; the store has it already
        stream.write(json.dumps({"commit": "c3", "date": "3", "cases": {}}) + "\n")
    assert import_history_jsonl(connection, history) == 0
    assert connection.execute("SELECT r.commit_id, c.value, c.value_text FROM case_results c "
                              "JOIN runs r ON r.id = c.run_id ORDER BY r.date").fetchall() == [
        ("a1", 0.5, None), ("b2", None, "nan")]


def test_import_benchmark_json_every_round_once(tmp_path):
    folder = tmp_path / "benchmarks" / "Linux-CPython-3.11-64bit"
    folder.mkdir(parents=True)
    saved = saved_benchmark("f" * 40, "2024-05-01T10:00:00", {
        ("g", "reference"): [0.3, 0.1, 0.2], ("g", "oracle:pyrender"): [1.0, 1.1]})
    (folder / "0001_x.json").write_text(json.dumps(saved))
    connection = open_store(tmp_path / "h.sqlite")
    assert len(import_benchmarks(connection, tmp_path / "benchmarks")) == 1
    assert import_benchmarks(connection, tmp_path / "benchmarks") == []
    assert import_benchmark_json(connection, folder / "0001_x.json") is None
    rows = connection.execute(
        "SELECT b.side, b.version, b.rounds, group_concat(r.seconds) FROM benchmarks b "
        "JOIN benchmark_rounds r ON r.benchmark_id = b.id GROUP BY b.id ORDER BY b.side"
    ).fetchall()
    assert rows == [("oracle:pyrender", "pyrender 0.1.45", 2, "1.0,1.1"),
                    ("reference", None, 3, "0.3,0.1,0.2")]


def test_finish_run_marks_complete(tmp_path):
    connection = open_store(tmp_path / "h.sqlite")
    run_id = begin_run(connection, RUN)
    assert connection.execute("SELECT complete FROM runs").fetchone() == (0,)
    finish_run(connection, run_id, 9.0)
    assert connection.execute("SELECT complete, duration_s FROM runs").fetchone() == (1, 9.0)
