"""The runner: isolated workers, crash and timeout statuses, results written as it goes, and
runs that survive faults (kills, concurrent runs, hanging oracles, resumes)."""
from __future__ import annotations

import json
import math
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from conformance.recording.records import write_results
from conformance.registry import all_cases
from conformance.reporting.report import write_report
from conformance.running.executor import CIRCUIT_BREAKER_AFTER
from conformance.running.runner import folder_lock, run_all
from tests.conftest import ROOT, SHARES_CLI_SERVER

# Under pytest-xdist the tests of each module-scoped fixture share one worker, so that the
# fixture (a run) is made once per test run; the other tests go to either worker. The steady
# run's tests also run command lines through the shared command server: they are in its group.
RUN_GROUP = pytest.mark.xdist_group(f"{__name__}:run")
STEADY_GROUP = SHARES_CLI_SERVER

MODULE = "tests.conformance.misbehaving_cases"
CASES = "tests.conformance.runner_cases"
SLOW_START = "tests.conformance.slow_start_cases"
# The per-case timeout of the fixture's run: its cases end at once or never (the hang), so a
# short one only shortens the wait for the hang; the reason names it.
RUN_TIMEOUT_S = 2


@pytest.fixture(scope="module")
def run(tmp_path_factory, request):
    import importlib
    importlib.import_module(MODULE)
    keys = [c.key for c in all_cases() if c.scene == "runner test"]
    out = tmp_path_factory.mktemp("run")
    lines = []
    results = run_all(out, ["skimage"], timeout=RUN_TIMEOUT_S, progress=lines.append,
                      case_keys=keys, case_modules=[MODULE])
    return out, results, lines


def _status(results, name):
    return next(c for c in results["cases"] if c["key"].endswith(name.replace("_", "-")))


@RUN_GROUP
def test_run_all_crashing_worker_is_a_crash(run):
    record = _status(run[1], "dies_like_a_segfault")
    assert record["status"] == "crash" and "exit code 139" in record["reason"]


@RUN_GROUP
def test_run_all_hanging_case_times_out(run):
    record = _status(run[1], "hangs_forever")
    assert record["status"] == "timeout" and f"over {RUN_TIMEOUT_S} s" in record["reason"]


@RUN_GROUP
def test_run_all_exception_is_a_crash_with_its_cause(run):
    record = _status(run[1], "raises_an_error")
    assert record["status"] == "crash" and "IndexError" in record["reason"]


@RUN_GROUP
def test_run_all_goes_on_after_crashes(run):
    out, results, lines = run
    record = _status(results, "passes_after_the_others")
    assert record["status"] == "pass" and record["value"] == 0.5
    assert (out / record["images"]["reference"]).read_bytes().startswith(b"\x89PNG")
    assert len(lines) == 4 and lines[0].startswith("[1/4]")


@RUN_GROUP
def test_run_all_results_json_holds_every_case_and_the_run(run):
    out, results, _ = run
    saved = json.loads((out / "results.json").read_text())
    assert len(saved["cases"]) == 4
    assert {"commit", "date", "machine", "oracles"} <= set(saved["run"])
    assert saved["run"]["oracles"]["skimage"]["available"] is True
    for record in saved["cases"]:
        assert {"algorithm", "scene", "oracle", "metric", "value", "threshold", "criterion",
                "status", "reason"} <= set(record)
        assert record["criterion"] == {"kind": "at_most", "bound": 1, "loose": None,
                                       "text": "<= 1"}


# --- Runs that survive faults: results never torn, one run a folder, workers that die with
# their parent, resume, start-up not charged, circuit breaker.


def _keys(scene, module=CASES):
    import importlib
    importlib.import_module(module)
    return [c.key for c in all_cases() if c.scene == scene]


def _strict(text: str):
    """json.loads refusing NaN and Infinity, as JavaScript's JSON.parse does."""
    def refuse(constant):
        raise ValueError(f"non-standard JSON constant {constant}")
    return json.loads(text, parse_constant=refuse)


def _launch(*args, out: Path, **extra_environment: str) -> subprocess.Popen:
    environment = {**os.environ, "MESA_SHADER_CACHE_DISABLE": "true", **extra_environment}
    return subprocess.Popen([sys.executable, "-m", "conformance.cli", "run", "--out", str(out),
                             "--case-module", CASES, "--oracle", "skimage", *args],
                            cwd=ROOT, env=environment, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _served(server, *args, out: Path) -> subprocess.CompletedProcess:
    """``_launch``'s command line run to its end through the command server, for a run whose
    process is neither watched nor killed."""
    return server.run(["run", "--out", str(out), "--case-module", CASES, "--oracle", "skimage",
                       *args])


def _children() -> dict[int, int]:
    """Every live (not zombie) process's parent, from /proc."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if fields[0] != "Z":
                parents[int(entry.name)] = int(fields[1])
    return parents


def _descendants(pid: int) -> set[int]:
    parents, found, frontier = _children(), set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def _wait_for(condition, limit: float, step: float = 0.02):
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(step)
    raise AssertionError(f"not within {limit} s")


def _survivors(pids: set[int], limit: float = 5.0) -> set[int]:
    """Those of ``pids`` still alive after at most ``limit`` s."""
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        alive = pids & set(_children())
        if not alive:
            return set()
        time.sleep(0.05)
    return alive


def _workers_of(pid: int) -> set[int]:
    return {p for p in _descendants(pid) if "spawn_main" in _cmdline(p)}


def test_write_results_concurrent_writers_never_tear(tmp_path):
    path = tmp_path / "results.json"
    write_results({"cases": []}, path)
    reads, torn, errors, done = [0], [], [], threading.Event()

    def read():
        while not done.is_set():
            try:
                _strict(path.read_text())
                reads[0] += 1
            except ValueError as exc:
                torn.append(exc)

    def write(writer):
        try:
            for n in range(150):
                write_results({"writer": writer, "n": n, "cases": [{"key": "k" * 2000}] * 20},
                              path)
        except Exception as exc:        # the former fixed results.json.tmp raced here
            errors.append(exc)
    reader = threading.Thread(target=read)
    reader.start()
    writers = [threading.Thread(target=write, args=(w,)) for w in range(2)]
    for thread in writers:
        thread.start()
    for thread in writers:
        thread.join()
    done.set()
    reader.join()
    assert errors == [] and torn == [] and reads[0] > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]
    assert oct(path.stat().st_mode & 0o777) == "0o644"


@pytest.fixture(scope="module")
def steady(tmp_path_factory, cli_server):
    """One uninterrupted run of the steady cases, and a second run into the same folder
    launched while it runs (through the command server); a reader reads results.json all
    along. The first run's results.json is also what a killed and resumed run must end
    with."""
    out = tmp_path_factory.mktemp("steady") / "reports"
    hold = out.parent / "hold"          # steady_2 waits for it: the first run is still going
    first = _launch("--algorithm", "MATH-02", "--timeout", "60", out=out,
                    RUNNER_CASES_HOLD=str(hold))
    results = out / "results.json"
    reads, torn, done = [0], [], threading.Event()

    def read():
        while not done.is_set():
            try:
                _strict(results.read_text())
                reads[0] += 1
            except FileNotFoundError:
                pass
            except ValueError as exc:
                torn.append(exc)
            time.sleep(0.001)       # thousands of reads a second, not a core spinning
    reader = threading.Thread(target=read)
    reader.start()
    try:
        _wait_for(results.exists, 120)
        started = time.monotonic()
        second = _served(cli_server, "--algorithm", "MATH-02", "--no-report", out=out)
        error = second.stderr
        refused_in = time.monotonic() - started
        first_running = first.poll() is None
        hold.touch()
        _, first_error = first.communicate(timeout=120)
    finally:
        hold.touch()
        done.set()
        reader.join()
        first.kill()
    return {"out": out, "first": first, "first_error": first_error,
            "first_running": first_running, "second": second, "error": error,
            "refused_in": refused_in, "reads": reads[0], "torn": torn,
            "results": _strict(results.read_text())}


@STEADY_GROUP
def test_run_second_run_into_the_same_folder_refuses_at_once(steady):
    out, first, error = steady["out"], steady["first"], steady["error"]
    assert steady["first_running"], "the first run must still be running"
    assert steady["second"].returncode == 2 and steady["refused_in"] < 30
    assert error.splitlines() == [
        f"conformance: error: {out}: another conformance run (pid {first.pid}, started "
        f"{error.split('started ')[1].split(')')[0]}) is writing into this folder; wait for it "
        f"to end or choose another output folder"]
    assert first.returncode == 1 and "Traceback" not in steady["first_error"]  # steady_5 crashes
    assert steady["torn"] == [] and steady["reads"] > 0
    assert len(steady["results"]["cases"]) == 8
    # results.json is written at the first record, not a second later: steady_2, holding the
    # run until the second one was refused, ended well within its timeout
    assert "timeout" not in {c["status"] for c in steady["results"]["cases"]}


def _comparable(results: dict) -> dict:
    """results.json without what differs from run to run: dates, timings, cache hits."""
    run = {k: v for k, v in results["run"].items()
           if k not in ("date", "duration_s", "resumed")}
    run["oracles"] = {name: {k: v for k, v in info.items() if k != "startup_s"}
                      for name, info in run["oracles"].items()}
    return {"schema": results["schema"], "run": run,
            # the checksum is a digest of the record, its seconds included; whether the
            # oracle's answer came from the cache depends on the runs before this one
            "cases": [{k: v for k, v in c.items()
                       if k not in ("seconds", "checksum", "oracle_cache")}
                      for c in results["cases"]]}


@STEADY_GROUP
def test_run_killed_then_resumed_matches_an_uninterrupted_run(tmp_path, steady, cli_server):
    broken = tmp_path / "broken"
    assert steady["first"].returncode == 1              # steady_5 crashes, on purpose
    expected = steady["results"]

    killed = _launch("--algorithm", "MATH-02", "--timeout", "60", out=broken)
    _wait_for(lambda: (broken / "results.json").exists()
              and len(_strict((broken / "results.json").read_text())["cases"]) >= 3, 120)
    workers = _workers_of(killed.pid)
    os.kill(killed.pid, signal.SIGKILL)
    killed.communicate(timeout=30)
    assert workers and _survivors(workers) == set()
    partial = _strict((broken / "results.json").read_text())
    done = len(partial["cases"])
    assert 3 <= done < 8
    store = sqlite3.connect(broken / "history.sqlite")     # the store is written first
    [(complete, recorded)] = store.execute("SELECT complete, (SELECT COUNT(*) FROM "
                                           "case_results) FROM runs WHERE kind = 'conformance'")
    store.close()
    assert complete == 0 and recorded in (done, done + 1)

    resumed = _served(cli_server, "--algorithm", "MATH-02", "--timeout", "60", "--resume",
                      out=broken)
    output = resumed.stdout
    assert resumed.returncode == 1
    assert f"resume: keeping {done} of 8 cases" in output
    assert sum(line.startswith("[") for line in output.splitlines()) == 8 - done
    final = _strict((broken / "results.json").read_text())
    assert _comparable(final) == _comparable(expected)
    assert final["run"]["resumed"][0]["kept"] == done
    assert final["cases"][0]["metrics"] == {"value": 0, "color.psnr": None, "color.psnr_note":
                                            "+inf: the colours are identical (no error to "
                                            "measure)"}
    store = sqlite3.connect(broken / "history.sqlite")
    assert store.execute("SELECT complete, (SELECT COUNT(*) FROM case_results) FROM runs "
                         "WHERE kind = 'conformance'").fetchall() == [(1, 8)]
    store.close()
    assert not (broken / "history.jsonl").exists()       # the store is the one history

    _served(cli_server, "--algorithm", "MATH-02", "--resume", "--quiet",
            out=broken)                             # a complete run resumed: still one run
    store = sqlite3.connect(broken / "history.sqlite")
    assert store.execute("SELECT kind, COUNT(*) FROM runs GROUP BY kind").fetchall() == [
        ("conformance", 1)]
    store.close()
    assert not (broken / "history.jsonl").exists()       # the store is the one history


def test_run_all_resume_keeps_only_the_same_commit_and_declaration(tmp_path):
    keys = _keys("steady run")[:2]
    lines = []
    run_all(tmp_path, ["skimage"], timeout=30, progress=lines.append, case_keys=keys,
            case_modules=[CASES])
    path = tmp_path / "results.json"
    saved = _strict(path.read_text())
    saved["cases"][0]["criterion"]["bound"] = 2         # as if the case's bound had changed
    path.write_text(json.dumps(saved))
    lines.clear()
    again = run_all(tmp_path, ["skimage"], timeout=30, progress=lines.append, case_keys=keys,
                    case_modules=[CASES], resume=True)
    assert lines[0].startswith("resume: keeping 1 of 2 cases")
    assert [line.split()[0] for line in lines[1:]] == ["[1/2]"]
    assert again["cases"][0]["criterion"]["bound"] == 1
    saved = _strict(path.read_text())
    saved["run"]["commit"] = "0000000"
    path.write_text(json.dumps(saved))
    lines.clear()
    run_all(tmp_path, ["skimage"], timeout=30, progress=lines.append, case_keys=keys,
            case_modules=[CASES], resume=True)
    assert lines[0].startswith("resume: ") and "is from commit 0000000" in lines[0]
    assert len(lines) == 3


def test_run_killed_parent_leaves_no_worker(tmp_path):
    out = tmp_path / "reports"
    parent = _launch("--algorithm", "MATH-03", "--no-report", "--timeout", "600", out=out)
    workers = _wait_for(lambda: _workers_of(parent.pid), 120)
    time.sleep(1.0)                                     # the worker is inside its hanging case
    everything = _descendants(parent.pid)
    os.kill(parent.pid, signal.SIGKILL)
    parent.communicate(timeout=30)
    assert workers <= everything and _survivors(everything) == set()
    with folder_lock(out):                              # the kernel released the dead run's lock
        pass


def test_run_all_hanging_oracle_opens_the_circuit(tmp_path):
    timeout, lines = 3.0, []
    results = run_all(tmp_path, ["skimage", "shapely"], timeout=timeout, progress=lines.append,
                      case_keys=_keys("oracle that hangs"), case_modules=[CASES])
    hanging = [c for c in results["cases"] if c["oracle"] == "skimage"]
    reason = f"skimage: {CIRCUIT_BREAKER_AFTER} consecutive timeouts; circuit open"
    assert [c["status"] for c in hanging] == ["timeout"] * 2 + ["skipped"] * 4
    assert {c["reason"] for c in hanging[2:]} == {reason}
    assert [c["status"] for c in results["cases"] if c["oracle"] == "shapely"] == ["pass"] * 2
    assert results["run"]["oracles"]["skimage"]["circuit"] == reason
    assert f"{reason}: the remaining skimage cases are skipped" in lines
    # Two timeouts, not six: the statuses above, and what the cases cost (the whole run's wall
    # time is not asserted: its worker start-ups take tens of seconds on a loaded machine).
    assert sum(c["seconds"] for c in hanging) < 3 * timeout
    page = write_report(results, tmp_path).read_text()
    assert "circuit open" in page and reason in page


def test_run_all_worker_start_up_is_not_charged_to_the_first_case(tmp_path):
    from tests.conformance.slow_start_cases import IMPORT_S
    results = run_all(tmp_path, ["skimage"], timeout=2, progress=lambda line: None,
                      case_keys=_keys("slow start", SLOW_START), case_modules=[SLOW_START])
    assert [c["status"] for c in results["cases"]] == ["pass"]
    assert results["run"]["oracles"]["skimage"]["startup_s"] >= IMPORT_S
    assert results["run"]["oracles"]["skimage"]["available"] is True


def test_run_all_measurement_time_is_not_charged_to_the_oracle(tmp_path):
    """Each side of a case has the whole timeout: a case 0.6 of it in the oracle and 0.6 in
    its measurement passes; a measurement that never ends is a timeout that says it is not
    the oracle's, and as many of them in a row as open the circuit when they are the oracle's
    (CIRCUIT_BREAKER_AFTER) leave it closed: the case after them runs and passes."""
    from tests.conformance.runner_cases import SPLIT
    results = run_all(tmp_path, ["skimage"], timeout=2, progress=lambda line: None,
                      case_keys=_keys(SPLIT), case_modules=[CASES])
    statuses = [c["status"] for c in sorted(results["cases"], key=lambda c: c["key"])]
    assert statuses == ["pass", *["timeout"] * CIRCUIT_BREAKER_AFTER, "pass"], statuses
    slow = [c for c in results["cases"] if "b-slow-measurement" in c["key"]]
    assert all("not charged to the oracle" in c["reason"] and c["fault"] == "measurement"
               for c in slow), [c["reason"] for c in slow]
    assert "circuit" not in results["run"]["oracles"]["skimage"]


@pytest.mark.parametrize("timeout", [math.nan, math.inf, 0, -1, "5"])
def test_run_all_rejects_a_bad_timeout(tmp_path, timeout):
    with pytest.raises(ValueError, match="timeout: expected a finite number of seconds > 0"):
        run_all(tmp_path / "out", ["skimage"], timeout=timeout)
    assert not (tmp_path / "out").exists()


def test_mutants_killed_leaves_no_run_and_no_worker(tmp_path):
    scratch = ROOT / ".cache" / "mutants"
    before = set(scratch.iterdir()) if scratch.exists() else set()
    environment = {**os.environ, "MESA_SHADER_CACHE_DISABLE": "true"}
    mutants = subprocess.Popen([sys.executable, "-m", "conformance.cli", "mutants", "--only",
                                "LINE-01", "--out", str(tmp_path), "--jobs", "1"], cwd=ROOT,
                               env=environment, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    try:
        # Each mutant's run holds its cases in its own process (--in-process): no workers.
        runs = _wait_for(lambda: {p for p in _descendants(mutants.pid)
                                  if " conformance.cli run " in _cmdline(p)
                                  and "--in-process" in _cmdline(p)}, 180)
        everything = _descendants(mutants.pid)
        commands = [_cmdline(run).split() for run in runs]
        os.kill(mutants.pid, signal.SIGKILL)
        mutants.wait(30)
        assert runs <= everything and _survivors(everything) == set()
        for command in commands:            # each mutant's run writes into its own copy
            assert Path(command[command.index("--out") + 1]).is_relative_to(scratch)
    finally:
        mutants.kill()
        for copy in (set(scratch.iterdir()) if scratch.exists() else set()) - before:
            shutil.rmtree(copy, ignore_errors=True)


def test_run_all_in_process_gives_the_workers_records(run, tmp_path):
    """The in-process executor (each mutant's run): the same statuses as the workers' run for
    the cases that do not kill their process, a hang stopped by the alarm and charged to the
    oracle, and the cases after it run with the oracle loaded again."""
    keys = [c["key"] for c in run[1]["cases"] if "segfault" not in c["key"]]
    results = run_all(tmp_path, ["skimage"], timeout=1, progress=lambda *a: None,
                      case_keys=keys, case_modules=[MODULE], in_process=True)
    statuses = {c["key"]: c["status"] for c in results["cases"]}
    assert statuses == {c["key"]: c["status"] for c in run[1]["cases"] if c["key"] in keys}
    hang = _status(results, "hangs_forever")
    assert hang["fault"] == "timeout" and "oracle's calls took over 1 s" in hang["reason"]


def test_run_all_in_process_refuses_parallel_queues(tmp_path):
    with pytest.raises(ValueError, match="one oracle's queue at a time"):
        run_all(tmp_path, ["skimage"], in_process=True, parallel_oracles=2, case_keys=[])
