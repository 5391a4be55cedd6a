"""The Dask back-end of the executor: a run's cases and the mutants on a Dask cluster.

``conformance run --scheduler tcp://HOST:8786`` and ``conformance mutants --scheduler ...``
hand their work to the Dask scheduler at that address (``local:N`` starts a
:class:`distributed.LocalCluster` of N worker processes here). Dask places the work, re-runs
what a lost worker held and reports progress; what stays this project's is what the local
executor guarantees, now on each Dask worker:

- **Cases in groups.** The cases of one oracle and one scene are one Dask task, so a worker
  keeps its renderer and the scene's cached comparison for the group. On the worker the group
  runs through a :class:`conformance.running.executor.LocalExecutor` kept for the whole run (one per
  run and worker process): each oracle's cases in a worker process of its own, with the same
  timeouts, crash containment and circuit breaker as a local run. The case's images and the
  renders it compared come back with its records, as bytes.
- **The client writes.** ``results.json``, the SQLite store and the report are written by the
  client alone, as each group's records arrive, so ``--resume`` works after the client itself
  is killed. The client's own :class:`conformance.running.executor.CircuitBreaker` watches the
  records as they arrive: once an oracle's circuit opens, its groups not yet started are
  cancelled and their cases skipped with the reason.
- **Lost workers.** A group whose worker is lost is re-run elsewhere by the scheduler, at most
  ``distributed.scheduler.allowed-failures`` times (3 by default; ``local:N`` sets
  :data:`ALLOWED_FAILURES`); then its cases are a ``crash`` with that reason.
- **Same code, same oracles.** Before any work, every worker reports its commit, its
  uncommitted changes and the versions of the oracles' packages (:func:`identity`); a worker
  that differs from the client is refused in one line naming it, and nothing is placed on it.
  A worker must not be a daemonic process (its oracle workers are child processes): start
  ``dask worker`` with ``DASK_DISTRIBUTED__WORKER__DAEMON=False``.
- **Mutants** are each one task, applied in a temporary copy of the worker's own project
  (which :func:`identity` has checked is the client's).
"""
from __future__ import annotations

import contextlib
import hashlib
import importlib.metadata
import multiprocessing
import subprocess
import tempfile
import threading
import uuid
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NamedTuple

from conformance.judging.statuses import CRASH, SKIPPED
from conformance.judging.verdict import Verdict
from conformance.recording.results import CaseResult, as_case
from conformance.registry import Case, find_case, import_case_modules
from conformance.running.execution import case_record
from conformance.running.executor import CaseOutcome, CircuitBreaker, LocalExecutor, check_timeout
from conformance.running.scheduling import case_order
from reference_impl.errors import one_line

ROOT = Path(__file__).resolve().parents[2]
# The packages whose versions decide an oracle's answers (and the reference's numbers): a
# worker with another version of one of them would measure something else.
VERSIONED = ("numpy", "scipy", "scikit-image", "shapely", "trimesh", "pyrender", "PyOpenGL",
             "vtk", "pyvista", "mitsuba", "drjit")
# How many times the scheduler of a ``local:N`` cluster re-runs a task whose worker died: one
# lost worker, and a second, is bad luck; a task that kills three is the task's fault.
ALLOWED_FAILURES = 3
LOCAL = "local:"
# How long the client tries to reach a scheduler: distributed's own default, said here because
# a wrong address costs that long before its one line.
CONNECT_TIMEOUT_S = 30


class SchedulerError(RuntimeError):
    """The Dask cluster cannot be used: no dask here, no scheduler at the address, a malformed
    address, or no worker that may run this client's work; the message is the one line."""


def identity() -> dict:
    """What a worker must share with the client: the project's commit, a digest of its
    uncommitted changes, the oracles' package versions, and whether it may start processes.

    >>> sorted(identity())
    ['changes', 'commit', 'daemon', 'versions']
    """
    def git(*arguments: str) -> bytes:
        with contextlib.suppress(OSError, subprocess.SubprocessError):
            return subprocess.run(["git", *arguments], cwd=ROOT, capture_output=True,
                                  timeout=30).stdout
        return b""
    versions = {}
    for name in VERSIONED:
        with contextlib.suppress(importlib.metadata.PackageNotFoundError):
            versions[name] = importlib.metadata.version(name)
    changes = git("diff", "HEAD", "--binary", "--", "reference_impl", "oracles", "conformance",
                  "scenes")
    return {"commit": git("rev-parse", "HEAD").decode().strip() or "unknown",
            "changes": hashlib.sha256(changes).hexdigest()[:12] if changes else "",
            "versions": versions, "daemon": multiprocessing.current_process().daemon}


def refusal(mine: dict, theirs: dict | BaseException) -> str | None:
    """Why a worker of identity ``theirs`` may not run the work of a client of identity
    ``mine``, or None.

    >>> me = {"commit": "a1", "changes": "", "versions": {"vtk": "9.7.2"}, "daemon": False}
    >>> refusal(me, dict(me, commit="b2"))
    'at commit b2, not a1'
    >>> refusal(me, dict(me, versions={"vtk": "9.6.0"}))
    'vtk 9.6.0, not 9.7.2'
    >>> refusal(me, me) is None
    True
    """
    if isinstance(theirs, BaseException):
        return f"it cannot run this project's code ({type(theirs).__name__}: {theirs})"
    if theirs["commit"] != mine["commit"]:
        return f"at commit {theirs['commit']}, not {mine['commit']}"
    if theirs["changes"] != mine["changes"]:
        return (f"its uncommitted changes ({theirs['changes'] or 'none'}) are not the "
                f"client's ({mine['changes'] or 'none'})")
    for name in sorted(set(mine["versions"]) | set(theirs["versions"])):
        ours, its = mine["versions"].get(name), theirs["versions"].get(name)
        if ours != its:
            return f"{name} {its or 'missing'}, not {ours or 'missing'}"
    if theirs["daemon"]:
        return ("it is a daemonic process, which cannot start oracle workers; start it with "
                "DASK_DISTRIBUTED__WORKER__DAEMON=False")
    return None


class GroupResult(NamedTuple):
    """What a group of cases sends back from its Dask worker."""

    records: list[CaseResult]
    oracles: dict[str, dict]
    files: dict[str, bytes]         # path under the run's folder -> content (images, renders)


class _WorkerRun:
    """One run's state in a Dask worker process: its executor (the oracle workers, the
    breaker) and the scratch folder its images and renders are written to."""

    def __init__(self, token: str, options: dict):
        base = _dask_temporary_directory()
        self.token, self.scratch = token, Path(tempfile.mkdtemp(prefix="conformance-", dir=base))
        self.subject = options.get("subject")
        self.executor = LocalExecutor(images_dir=self.scratch / "images",
                                      renders_dir=self.scratch / "agreement",
                                      **{k: v for k, v in options.items() if k != "subject"})

    def close(self) -> None:
        import shutil
        self.executor.close()
        shutil.rmtree(self.scratch, ignore_errors=True)


_RUN: list[_WorkerRun] = []          # the worker process's current run (at most one)
_RUN_LOCK = threading.Lock()        # one group at a time: the executor's workers are not shared


def run_group(token: str, keys: list[tuple[str, str]], options: dict) -> GroupResult:
    """On a Dask worker: the cases ``keys`` (key, declaring module) of one oracle and scene,
    run by the run ``token``'s executor, with the files they wrote."""
    with _RUN_LOCK:
        if not _RUN or _RUN[0].token != token:
            while _RUN:
                _RUN.pop().close()      # a later run: the earlier one's workers are done
            _RUN.append(_WorkerRun(token, options))
        run = _RUN[0]
        import_case_modules(options.get("case_modules", ()))
        cases = [find_case(key, module) for key, module in keys]
        outcomes: list[CaseOutcome] = []
        from conformance.running.subject import subject_environment
        with subject_environment(run.subject):    # what the oracle workers started now inherit
            run.executor.run_cases(cases, lambda case, outcome: outcomes.append(outcome))
        return GroupResult([as_case(outcome.record) for outcome in outcomes],
                           dict(run.executor.oracles), _taken(run.scratch))


def end_run(token: str) -> None:
    """On a Dask worker: stop the run ``token``'s oracle workers and remove its scratch."""
    with _RUN_LOCK:
        if _RUN and _RUN[0].token == token:
            _RUN.pop().close()


def _taken(folder: Path) -> dict[str, bytes]:
    """Every file the group wrote under ``folder`` (images, renders), read and removed: the
    next group finds only its own, and the client has these. A render removed here is not
    written again (the oracle worker remembers what it saved, ``agreement.save_renders``)."""
    files = {}
    for path in sorted(folder.rglob("*")):
        if path.is_file() and not path.name.endswith(".tmp"):
            files[path.relative_to(folder).as_posix()] = path.read_bytes()
            path.unlink()
    return files


def _dask_temporary_directory() -> str | None:
    import dask
    return dask.config.get("temporary-directory", None)


class DaskExecutor:
    """The executor on a Dask cluster (the module's rules); ``address`` is a scheduler's
    (``tcp://HOST:8786``) or ``local:N``. ``out_dir`` receives the files the cases write;
    the other options are :class:`conformance.running.executor.LocalExecutor`'s, applied on the
    workers, and ``subject`` the renderer in the reference's place
    (:mod:`conformance.running.subject`), which the workers' oracle workers are started with.
    ``progress`` is told each refused worker."""

    def __init__(self, address: str, *, out_dir: Path | None = None,
                 cache_folder: Path | None = None, case_modules: Sequence[str] = (),
                 timeout: float | None = None, subject: str | None = None,
                 progress: Callable[[str], Any] = print):
        try:
            from distributed import Client
        except ImportError:
            raise SchedulerError(f"--scheduler {address}: Dask is not installed (the dask "
                                 f"extra: pip install .[dask])") from None
        self.out_dir = out_dir
        self.options = {"cache_folder": cache_folder, "case_modules": tuple(case_modules),
                        "timeout": None if timeout is None else check_timeout(timeout),
                        "subject": subject}
        self.cluster = None
        try:
            if address.startswith(LOCAL):
                self.cluster = _local_cluster(address)
                self.client = Client(self.cluster)
            else:
                self.client = Client(address, timeout=f"{CONNECT_TIMEOUT_S}s")
        except (OSError, TimeoutError, ValueError) as exc:
            if self.cluster is not None:
                self.cluster.close()
            raise SchedulerError(f"--scheduler {address}: {one_line(str(exc), 200)}") from None
        self.breaker = CircuitBreaker()
        self.oracles: dict[str, dict] = {}
        try:
            self.workers = self._accepted(progress)
        except BaseException:
            self.close()
            raise

    def _accepted(self, progress) -> list[str]:
        mine = identity()
        theirs = self.client.run(identity, on_error="return")
        accepted = []
        for address, found in sorted(theirs.items()):
            why = refusal(mine, found)
            if why:
                progress(f"dask worker {address} refused: {why}")
            else:
                accepted.append(address)
        if not accepted:
            raise SchedulerError(f"no Dask worker of {self.client.scheduler.address} can run "
                                 f"this work ({len(theirs)} refused)")
        return accepted

    def _submit(self, function, *arguments, key: str):
        return self.client.submit(function, *arguments, key=key, pure=False,
                                  workers=self.workers, allow_other_workers=False)

    def run_cases(self, cases, on_outcome, *, kept=None, stop=lambda record: False,
                  on_start=None) -> None:
        from distributed import as_completed
        kept = kept or {}
        ordered = sorted(cases, key=case_order)
        for case in ordered:                # the kept first: the breaker counts them in order
            if case.key in kept:
                record = kept[case.key]
                on_outcome(case, CaseOutcome(record, None, self.breaker.observe(record)))
        groups: dict[tuple[str, str], list[Case]] = {}
        for case in ordered:
            if case.key not in kept:
                groups.setdefault((case.oracle, case.scene), []).append(case)
        token = uuid.uuid4().hex
        pending = {}
        for index, ((oracle, _), members) in enumerate(groups.items()):
            future = self._submit(run_group, token, [(c.key, c.module) for c in members],
                                  self.options, key=f"conformance-cases-{index}-{token}")
            pending[future] = (oracle, members)
        try:
            for future in as_completed(list(pending)):
                if future not in pending:       # cancelled: its cases are skipped already
                    continue
                oracle, members = pending.pop(future)
                if self._handle(future, oracle, members, on_outcome, stop):
                    return
                if self.breaker.is_open(oracle):
                    self._skip_cancelled(oracle, pending, on_outcome)
        finally:
            self.client.cancel(list(pending))
            # On the workers still there: a lost one would be waited for, to its connect timeout.
            alive = set(self.client.scheduler_info()["workers"])
            self.client.run(end_run, token, workers=[w for w in self.workers if w in alive],
                            on_error="ignore")

    def _handle(self, future, oracle, members, on_outcome, stop) -> bool:
        """Hand a finished group's records to ``on_outcome``; True once ``stop`` says so."""
        try:
            result = future.result()
        except Exception as exc:    # the group could not be run: every case a crash, why
            reason = f"the Dask task was lost ({type(exc).__name__}: {exc})"
            result = GroupResult([case_record(case, Verdict(CRASH, None, reason)).updated(
                fault=CRASH) for case in members], {}, {})
        self._write(result.files)
        for case, record in zip(members, result.records):
            learned = None
            if oracle not in self.oracles and oracle in result.oracles:
                learned = self.oracles[oracle] = dict(result.oracles[oracle])
            on_outcome(case, CaseOutcome(record, learned, self.breaker.observe(record)))
            if stop(record):
                return True
        return False

    def _skip_cancelled(self, oracle, pending, on_outcome) -> None:
        """The groups of ``oracle`` not yet started, cancelled: their cases skipped."""
        for future, (name, members) in list(pending.items()):
            if name == oracle and future.status == "pending":
                future.cancel()
                del pending[future]
                for case in members:
                    record = case_record(case, Verdict(SKIPPED, None, self.breaker.open[oracle]))
                    on_outcome(case, CaseOutcome(record, None, None))

    def _write(self, files: dict[str, bytes]) -> None:
        if self.out_dir is None:
            return
        from conformance.recording.healing import write_bytes_atomically
        for relative, data in files.items():
            path = self.out_dir / relative
            path.parent.mkdir(parents=True, exist_ok=True)
            write_bytes_atomically(data, path)

    def run_mutants(self, mutants, run_one, on_outcome, *, on_start=None, lost=None) -> None:
        futures = []
        for index, mutant in enumerate(mutants):
            if on_start is not None:
                on_start(mutant)
            futures.append(self._submit(run_one, mutant,
                                        key=f"conformance-mutant-{index}-{uuid.uuid4().hex}"))
        try:
            for mutant, future in zip(mutants, futures):
                try:
                    outcome = future.result()
                except Exception as exc:
                    if lost is None:
                        raise
                    outcome = lost(mutant, f"the Dask task was lost ({type(exc).__name__}: "
                                           f"{exc})")
                on_outcome(mutant, outcome)
        finally:
            self.client.cancel(futures)

    def render(self, oracle: str, scene, timeout: float) -> tuple[str, Any]:
        """``compare``'s one render runs here, in a worker process of its own."""
        from conformance.running.workers import render
        return render(oracle, scene, timeout)

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def __enter__(self) -> DaskExecutor:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()


def _local_cluster(address: str):
    """A LocalCluster of N worker processes for ``local:N``: one thread each (a worker runs
    one group at a time), not daemonic (they start oracle workers), its HTTP server on a free
    port (a second cluster here would find 8787 taken)."""
    count = address[len(LOCAL):]
    if not count.isdigit() or int(count) < 1:
        raise ValueError(f"expected local:N with N >= 1 workers, got {address!r}")
    import logging

    import dask
    from distributed import LocalCluster
    # Set for the process, not for a block: the nanny reads it again when it restarts a worker.
    dask.config.set({"distributed.worker.daemon": False,
                     "distributed.scheduler.allowed-failures": ALLOWED_FAILURES})
    return LocalCluster(n_workers=int(count), threads_per_worker=1, processes=True,
                        dashboard_address=":0", silence_logs=logging.ERROR,
                        local_directory=_dask_temporary_directory())
