"""A conformance run: the selection, the folder, the results as they come, the history.

:func:`run_all` chooses the cases, locks the output folder, hands the cases to an executor
(:mod:`conformance.running.executor`: one worker process per oracle, the timeouts, the circuit
breaker) and writes what comes back. Runs survive faults:

- **Results as it goes.** The results so far are written to ``results.json`` through a
  temporary file of its own in the same folder and :func:`os.replace`, so a reader (or a killed
  run) only ever sees a whole file. Everything written is strict JSON
  (:mod:`conformance.recording.jsonsafe`: a non-finite number is ``null`` with a ``_note`` beside
  it).
- **One run a folder.** A run holds an advisory lock (:func:`fcntl.flock`) on
  ``<out>/.conformance.lock`` for its whole life; a second run into the same folder *refuses at
  once* (:class:`FolderBusy`, naming the folder and the other run's pid) rather than waiting:
  a run lasts minutes, a silent wait looks like a hang, and whoever wants runs queued can
  choose another ``--out`` or wait for the first. The kernel drops the lock when its holder
  dies, SIGKILL included, so no stale lock is ever left to clear by hand.
- **Resume.** ``resume=True`` keeps the records of the previous ``results.json`` that
  :mod:`conformance.running.resume` trusts and runs the rest. Kept and new cases are in the order of
  an uninterrupted run, which they reproduce apart from timings.
- **History as each case ends** (``history=True``): the run is begun in the SQLite store
  (:mod:`conformance.recording.store`) before its first case and each case recorded when it ends; a
  run killed half-way stays there, incomplete, with what it measured, and a resumed run completes
  it.

Triangulation across oracles (:mod:`conformance.recording.agreement`): no process holds every
oracle's render of a scene, so each worker saves the renders its cases compared (their primitive
ids) under ``<out>/agreement/``, and the run ends by reading them back into ``results.json``'s
``agreement``: per scene the renderer x renderer matrix and which renderers side with which.
A fresh run clears that folder first (a resume keeps it, with the records it keeps).
"""
from __future__ import annotations

import contextlib
import os
import platform
import shutil
import socket
import subprocess
import time
from datetime import datetime, timezone
from pathlib import Path
from types import ModuleType

from conformance.recording.records import RESULTS_NAME
from conformance.recording.results import CaseResult, Results, as_case, as_run
from conformance.registry import all_cases, import_case_modules
from conformance.running.executor import Executor, LocalExecutor
from reference_impl.errors import one_line

fcntl: ModuleType | None
try:
    import fcntl
except ImportError:                     # not POSIX: runs are not locked
    fcntl = None

LOCK_NAME = ".conformance.lock"


class FolderBusy(RuntimeError):
    """Another run holds the output folder's lock."""


@contextlib.contextmanager
def folder_lock(folder: Path):
    """Hold the output folder's advisory lock, or raise :class:`FolderBusy` at once.

    Re-entrant within a process (the command line holds it around the run and its report,
    :func:`run_all` takes it again). The lock file holds the holder's pid and start date. A
    folder that cannot be written is refused first
    (:class:`conformance.recording.healing.FolderNotWritable`, naming it and what to do).
    """
    from conformance.recording.healing import check_writable, not_writable
    folder = Path(folder)
    check_writable(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        key = str(folder.resolve())
        fd = None if key in _HELD or fcntl is None else \
            os.open(folder / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise not_writable(folder, exc) from None
    if fd is None or fcntl is None:
        yield
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 200, 0).decode("utf-8", "replace").split()
        os.close(fd)
        pid = f"pid {holder[0]}" if holder else "pid unknown"
        since = f", started {holder[1]}" if len(holder) > 1 else ""
        raise FolderBusy(f"{folder}: another conformance run ({pid}{since}) is writing into "
                         f"this folder; wait for it to end or choose another output folder"
                         ) from None
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()} {_now()}\n".encode(), 0)
        _HELD.add(key)
        yield
    finally:
        _HELD.discard(key)
        os.close(fd)            # closing the descriptor releases the lock


_HELD: set[str] = set()


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def run_metadata(started: float, oracles: dict) -> dict:
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, cwd=Path(__file__).parent, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    return {"commit": commit or "unknown", "date": _now(),
            "duration_s": round(time.perf_counter() - started, 2),
            "machine": {"hostname": socket.gethostname(), "platform": platform.platform(),
                        "python": platform.python_version(), "cpu_count": os.cpu_count()},
            "oracles": oracles}


def run_all(out_dir: Path, oracle_names=None, timeout: float | None = None,
            progress=print, case_keys=None, case_modules=(), algorithms=None,
            stop_on_failure: bool = False, resume: bool = False, history: bool = False,
            parallel_oracles: int = 1, shard=None, oracle_cache: Path | None = None,
            in_process: bool = False, subject: str | None = None,
            scheduler: str | None = None) -> dict:
    """Run every registered case (of the chosen oracles); write results.json as it goes.

    ``case_keys`` restricts the run to those cases, ``algorithms`` to the cases of those
    algorithm IDs or families (``"HSR-01"``, ``"HSR"``); ``case_modules`` names extra modules
    that register cases (imported here and in every worker), for cases kept outside the
    package. ``stop_on_failure`` ends the run at the first failing case (the mutation run
    needs only one). ``resume`` keeps what the folder's results.json measured at this commit;
    ``history`` records each case in ``out_dir/history.sqlite`` as it ends. The folder is
    locked for the run (:class:`FolderBusy` if another run holds it). ``shard`` = (i, n) runs
    the i-th of n parts of the selection; ``parallel_oracles`` runs up to that many oracles'
    queues at once, each in its own worker (:class:`conformance.running.executor.LocalExecutor`).
    ``timeout`` (seconds) bounds each case's time inside its oracle's calls and, apart, the
    rest of the case (its measurement); None gives each oracle its default
    (:func:`conformance.running.executor.default_timeout`) and the measurement
    :data:`conformance.running.executor.DEFAULT_TIMEOUT_S`. With ``oracle_cache`` (a folder), the
    oracles' answers are read from and kept in that cache (``conformance.running.oracle_cache``),
    trimmed at the end of the run. ``in_process`` runs the cases in this process
    (:class:`conformance.running.workers.InProcessOracle`, one oracle's queue at a time), for a run
    contained by a process of its own. The results end with ``agreement``
    (:func:`conformance.recording.agreement.run_agreement`), from the renders the workers saved.
    ``subject`` (an oracle's name) runs the 3D scene cases with that renderer's render in the
    reference's place (:mod:`conformance.running.subject`), and only those; the run's ``subject``
    says so, and a resume keeps only the records of a run of the same subject. ``scheduler`` (a Dask
    scheduler's address, or ``local:N``) runs the cases on that cluster
    (:mod:`conformance.running.dask_executor`) instead of this machine's workers.
    """
    from conformance.running.subject import subject_cases, subject_environment, subject_name
    if subject_name() != subject:
        # The workers are spawned with this environment: that is how they learn the subject.
        with subject_environment(subject):
            return run_all(out_dir, oracle_names, timeout, progress=progress,
                           case_keys=case_keys, case_modules=case_modules,
                           algorithms=algorithms, stop_on_failure=stop_on_failure,
                           resume=resume, history=history, parallel_oracles=parallel_oracles,
                           shard=shard, oracle_cache=oracle_cache, in_process=in_process,
                           subject=subject, scheduler=scheduler)
    from conformance.recording import agreement
    from conformance.running.progress import call_if_any, finished_callback
    from conformance.running.resume import kept_records
    from conformance.running.scheduling import insert_record, shard_cases
    out_dir = Path(out_dir)
    renders_dir = out_dir / agreement.FOLDER
    executor: Executor
    if scheduler is None:
        executor = LocalExecutor(workers=parallel_oracles, in_process=in_process,
                                 images_dir=out_dir / "images", renders_dir=renders_dir,
                                 cache_folder=oracle_cache, case_modules=case_modules,
                                 timeout=timeout)
    elif in_process:
        raise ValueError("an in-process run runs in this process, not on a Dask scheduler")
    else:
        from conformance.running.dask_executor import DaskExecutor
        executor = DaskExecutor(scheduler, out_dir=out_dir, cache_folder=oracle_cache,
                                case_modules=case_modules, timeout=timeout, subject=subject,
                                progress=progress)
    started = time.perf_counter()
    import_case_modules(case_modules)
    cases = sorted((c for c in all_cases() if (not oracle_names or c.oracle in oracle_names)
                    and (case_keys is None or c.key in case_keys)
                    and (not algorithms or c.algorithm in algorithms
                         or c.family in algorithms)),
                   key=lambda c: (c.oracle, c.algorithm, c.key))
    if subject is not None:
        from conformance.cases.geometry_3d import SUBJECT_MEASURES
        cases = subject_cases(cases, subject, SUBJECT_MEASURES)
    if shard:
        cases = shard_cases(cases, *shard)
    call_if_any(progress, "begin", len(cases))
    finished = finished_callback(progress)
    with executor, folder_lock(out_dir):
        _remove_temporaries(out_dir)
        run = run_metadata(started, {})
        if shard:
            run["shard"] = f"{shard[0]}/{shard[1]}"
        if subject:
            run["subject"] = subject
        kept = kept_records(out_dir / RESULTS_NAME, run, cases, progress) if resume else {}
        if not kept:
            # The renders saved by an earlier run (another commit, another selection) must not
            # stand in for this run's; a resume keeps them with the records measured beside them.
            shutil.rmtree(renders_dir, ignore_errors=True)
        # The run going on is its JSON (run_metadata's, updated as cases end), written as a
        # Run with the records so far each time results.json is written.
        records: list[CaseResult] = []

        def results_now(agreement: dict | None = None) -> Results:
            return Results(schema=1, run=as_run(run), cases=tuple(records), agreement=agreement)
        store = _Store(out_dir, run, resumed="resumed" in run) if history else None
        earlier = run.pop("earlier_s", 0.0)     # the interrupted runs' time, on a resume
        # When results.json was last rewritten (never yet: the first record is written at
        # once, so that the file exists while a long case runs), and how long that took.
        written: list[float | None] = [None, 0.0]

        def record_case(case, outcome):  # one at a time, whichever queue finished it
            record = as_case(outcome.record)
            if case.key not in kept:
                record = record.sealed()    # its checksum: an edit of results.json is seen
            learned = {case.oracle: outcome.oracle} if outcome.oracle else {}
            # By name, not by which queue answered first: the report's columns stay put.
            run["oracles"] = dict(sorted({**run["oracles"], **learned}.items()))
            if outcome.opened:
                run["oracles"].setdefault(case.oracle, {})["circuit"] = outcome.opened
            insert_record(records, record)
            run["duration_s"] = round(earlier + time.perf_counter() - started, 2)
            if store is not None:       # first: a resume replaces what results.json lacks
                store.record(record, run["oracles"])
            if case.key not in kept:
                # Rewriting the whole file after every case costs O(cases^2) in all; at most
                # once a RESULTS_WRITE_INTERVAL_S, or WRITE_SHARE times the last write's own
                # time once the file is large (and after any fault), loses at most that much
                # of an interrupted run, which --resume then measures again.
                last, took = written
                if last is None or record.fault or time.perf_counter() - last >= max(
                        RESULTS_WRITE_INTERVAL_S, (took or 0.0) * WRITE_SHARE):
                    began = time.perf_counter()
                    results_now().write(out_dir / RESULTS_NAME)
                    written[:] = [time.perf_counter(), time.perf_counter() - began]
                finished(case, progress_line(len(records), len(cases), record))
            if outcome.opened:
                progress(f"{outcome.opened}: the remaining {case.oracle} cases are skipped")
        try:
            executor.run_cases(cases, record_case, kept=kept,
                               on_start=getattr(progress, "started", None),
                               stop=lambda record: stop_on_failure and
                               as_case(record).failing)
            results = results_now(agreement.run_agreement(renders_dir, records))
            results.write(out_dir / RESULTS_NAME)
            if store is not None:
                store.finish(run, records)
            if oracle_cache is not None:
                from conformance.running.oracle_cache import OracleCache
                OracleCache(oracle_cache).trim()
        finally:
            if store is not None:
                store.close()
    # The JSON of the results: the command line, the mutation run and the tests read it as
    # results.json reads.
    return results.to_json()


class _Store:
    """The run in the SQLite history store, written as each case ends."""

    def __init__(self, out_dir: Path, run: dict, resumed: bool):
        from conformance.recording.store import begin_run, import_history_jsonl, open_folder_store
        self.connection = open_folder_store(out_dir)
        # A history.jsonl of before the store, once.
        import_history_jsonl(self.connection, out_dir / "history.jsonl")
        # A resumed run goes on in the store's record of the run it resumes (the same commit
        # and start date), complete or not: resuming twice records one run, not three.
        row = self.connection.execute(
            "SELECT id FROM runs WHERE kind = 'conformance' AND commit_id = ? AND date = ? "
            "ORDER BY id DESC LIMIT 1", (run["commit"], run["date"])).fetchone()
        self.run_id = row[0] if resumed and row else begin_run(self.connection, run)
        self.oracles: dict[str, dict] = {}

    def record(self, record: CaseResult, oracles: dict):
        from conformance.recording.store import record_case, record_oracle
        for name, info in oracles.items():
            if self.oracles.get(name) != info:
                record_oracle(self.connection, self.run_id, name, info)
                self.oracles[name] = dict(info)
        record_case(self.connection, self.run_id, record)

    def finish(self, run: dict, cases: list[CaseResult]):
        """The run complete, and its render times as benchmark rounds (once a run: a resumed
        run's are not recorded twice), which ``trends.html`` and ``--fail-on-regression``
        read with pytest-benchmark's."""
        from conformance.recording.render_timing import render_rounds
        from conformance.recording.store import finish_run
        from conformance.recording.store_benchmarks import record_benchmark_rounds
        finish_run(self.connection, self.run_id, run["duration_s"])
        rounds = render_rounds(cases)
        recorded = self.connection.execute(
            "SELECT 1 FROM runs WHERE kind = 'benchmark' AND commit_id = ? AND date = ?",
            (run["commit"], run["date"])).fetchone()
        if rounds and not recorded:
            versions = {f"oracle:{name}": info.get("reason")
                        for name, info in run.get("oracles", {}).items()}
            record_benchmark_rounds(self.connection, {**run, "versions": versions}, rounds)

    def close(self):
        self.connection.close()


def progress_line(done: int, total: int, record: CaseResult) -> str:
    """The console's line for one case's record, the ``done``-th of ``total``.

    >>> progress_line(3, 12, CaseResult(key="k", status="pass", algorithm="MATH-01",
    ...               oracle="numpy", scene="identity", metric="max_abs", value=0.0,
    ...               criterion={"text": "<= 1e-12"}, reason="", seconds=0.01)).split()
    ['[', '3/12]', 'pass', 'MATH-01', 'numpy', 'identity', 'max_abs', '=', '0', '(<=', '1e-12)', \
'0.01s']
    """
    value = record.value
    if value is None:
        shown = ""
    elif isinstance(value, float):
        shown = f"{record.metric} = {value:.4g}"
    else:
        shown = f"{record.metric} = {value}"
    bound = f" ({record.criterion_text})" if shown else ""
    # Control characters escaped first, so that the cut never splits an escape's meaning.
    reason = f"  [{one_line(record.reason, 90)}]" if record.reason else ""
    return (f"[{done:>{len(str(total))}}/{total}] {record.status:<16} {record.algorithm:<8} "
            f"{record.oracle:<9} {one_line(str(record.scene), 28):<28} {shown}{bound} "
            f"{record.seconds or 0:.2f}s{reason}")


# Seconds between two rewrites of results.json during a run (see run_all): measured, a
# 750-case file takes 15-30 ms to write, so a rewrite after each case cost about 10 s a run.
RESULTS_WRITE_INTERVAL_S = 1.0
# The run spends at most about 1/WRITE_SHARE of its time rewriting results.json: at one write a
# second, the 240 records of VTK's cases took 0.3 s a write on a loaded machine (profiled: 73
# rewrites, 16 % of the run).
WRITE_SHARE = 20


def _remove_temporaries(folder: Path):
    """Temporary results files left by a killed run (the lock is held: none is being written)."""
    for stale in folder.glob(f".{RESULTS_NAME}.*.tmp"):
        with contextlib.suppress(OSError):
            stale.unlink()
