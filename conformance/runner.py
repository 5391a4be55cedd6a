"""Running cases in worker processes, so that a crashing or hanging oracle loses nothing.

Each oracle gets its own worker process (spawned, so no OpenGL or LLVM state is inherited). The
worker imports its oracle and the case modules, checks the oracle's availability and reports
*ready* with that availability: start-up is never charged to a case, and no separate
availability pass is needed. The parent then sends case keys one at a time and waits with a
timeout: a worker that dies is a ``crash``, one that does not answer in time is killed and its
case is a ``timeout``; either way a fresh worker takes the next case.

Runs survive faults:

- **Results as it goes.** After every case the results so far are written to ``results.json``
  through a temporary file of its own in the same folder and :func:`os.replace`, so a reader
  (or a killed run) only ever sees a whole file. Everything written is strict JSON
  (:mod:`conformance.jsonsafe`: a non-finite number is ``null`` with a ``_note`` beside it).
- **One run a folder.** A run holds an advisory lock (:func:`fcntl.flock`) on
  ``<out>/.conformance.lock`` for its whole life; a second run into the same folder *refuses at
  once* (:class:`FolderBusy`, naming the folder and the other run's pid) rather than waiting:
  a run lasts minutes, a silent wait looks like a hang, and whoever wants runs queued can
  choose another ``--out`` or wait for the first. The kernel drops the lock when its holder
  dies, SIGKILL included, so no stale lock is ever left to clear by hand.
- **Workers die with their parent.** Each worker asks Linux for SIGKILL when its parent dies
  (``prctl(PR_SET_PDEATHSIG)``) and leads a process group of its own, which the parent kills as
  a whole on a timeout (a renderer's helper processes go with it); Ctrl-C at the terminal
  reaches the parent only, which stops its workers in order.
- **Resume.** ``resume=True`` keeps the cases of the previous ``results.json`` of the same
  commit whose key, criterion and expectations are unchanged, and runs the rest (skipped cases
  are run again: an oracle may have been installed since). Kept and new cases are in the order
  of an uninterrupted run, which they reproduce apart from timings.
- **History as each case ends** (``history=True``): the run is begun in the SQLite store
  (:mod:`conformance.store`) before its first case and each case recorded when it ends; a run
  killed half-way stays there, incomplete, with what it measured, and a resumed run completes it.
- **Circuit breaker.** An oracle whose worker times out or dies on
  :data:`CIRCUIT_BREAKER_AFTER` cases in a row is marked unavailable for the rest of the run:
  its remaining cases are ``skipped`` with the reason (``"vtk: 2 consecutive timeouts; circuit
  open"``), which the report's oracle table shows too. A case that raises is not a fault of
  the oracle (the worker answered): it is that case's crash and does not count.

Triangulation across oracles (:mod:`conformance.agreement`): no process holds every oracle's
render of a scene, so each worker saves the renders its cases compared (their primitive ids)
under ``<out>/agreement/``, and the run ends by reading them back into ``results.json``'s
``agreement``: per scene the renderer x renderer matrix and which renderers side with which.
A fresh run clears that folder first (a resume keeps it, with the records it keeps).
"""
from __future__ import annotations

import contextlib
import json
import math
import multiprocessing
import os
import platform
import shutil
import signal
import socket
import subprocess
import time
import traceback
from collections.abc import Collection
from datetime import datetime, timezone
from multiprocessing.process import BaseProcess
from pathlib import Path
from types import ModuleType

from conformance import jsonsafe
from conformance.images import encode_png, magnify, to_rgb8
from conformance.measurement import Measurement
from conformance.oracle_clock import OracleClock
from conformance.records import seal
from conformance.registry import Case, all_cases, find_case, import_case_modules
from conformance.statuses import CRASH, FAILING, NOT_SUPPORTED, SKIPPED, TIMEOUT
from conformance.verdict import Verdict, judge_case
from reference_impl.errors import one_line

fcntl: ModuleType | None
try:
    import fcntl
except ImportError:                     # not POSIX: runs are not locked
    fcntl = None

# Each oracle's default limit on the time inside its calls in one case (--timeout overrides it
# for every oracle): ten times its slowest render of a suite scene (3D) or its slowest case (2D),
# rounded up to 10 s and at least 60 s. Measured by scripts/oracle_times.py on this shared
# 2-core machine at load average 7 (docs/oracles.md has the table): pyrender 15.7 s (many_small:
# 2,500 nodes), VTK 0.60 s, GL 0.27 s, Mitsuba 0.84 s, skimage 0.62 s, shapely 2.3 s, trimesh
# 0.28 s. Ten times leaves room for a case that renders its scene several times (lit and unlit,
# a sweep) and for the load, which moved single renders by x3 here; the floor, for an oracle
# whose slowest render is under a second, keeps a loaded machine's first-use set-up (a JIT
# compile, a context) from being taken for a hang.
DEFAULT_TIMEOUTS = {"pyrender": 60.0, "vtk": 60.0, "opengl": 60.0, "mitsuba": 60.0,
                    "skimage": 60.0, "shapely": 60.0, "trimesh": 60.0}
# An oracle without a measured default, and the limit on a case's own measurement (the
# reference's render, the comparison: the harness's work, not the oracle's), which has no
# per-oracle measure: the former limit on the whole case, which no case of the suite's full
# runs ever reached.
DEFAULT_TIMEOUT_S = 300.0
# How long a worker may take to import its oracle and the case modules and check availability.
# Measured here (2 cores, load average 7.5): 0.7-3.7 s an oracle, pyrender and VTK the
# slowest; 120 s is what the former availability pass allowed, kept so that a cold disk cache
# or a first drjit JIT start is not mistaken for a missing oracle.
STARTUP_TIMEOUT_S = 120.0
# Worker faults (timeouts, worker deaths) in a row that open an oracle's circuit. Full runs on
# this machine (six of 164 to 363 cases) had no worker fault at all, so one fault is already
# exceptional and a second on the next, different case points at the oracle (a hung driver, a
# lost context) rather than at a case. One would give up a whole oracle for one pathological
# case; two bounds what a dead oracle costs at two timeouts (10 minutes at the default) instead
# of one timeout a case (hours); three would cost half as much again with nothing gained.
CIRCUIT_BREAKER_AFTER = 2
# How often the parent reads a running case's clocks: a timeout is seen this much late at most,
# an answer at once (poll returns as it comes).
_POLL_S = 0.25
LOCK_NAME = ".conformance.lock"
RESULTS_NAME = "results.json"


class FolderBusy(RuntimeError):
    """Another run holds the output folder's lock."""


def execute(case: Case, oracle, images_dir: Path | None,
            images_of: Collection[str] | None = None, renders_dir: Path | None = None) -> dict:
    """Measure one case in this process, judge it, and return its JSON record.

    The measurement returns numbers; the verdict comes from the case's declared criterion
    (``conformance.verdict``). An oracle that refuses the input makes it ``not-supported``; any
    other exception, or a measurement that is not a :class:`Measurement`, is a ``crash``.
    The measurement's images are written under ``images_dir`` (if given) for every status, or
    only for the statuses in ``images_of`` (the tests keep a failure's images alone). The
    renders it compared (``Measurement.renders``) are saved under ``renders_dir`` (if given)
    for the agreement across oracles (:mod:`conformance.agreement`).
    """
    from oracles.base import NotSupported
    started = time.perf_counter()
    measurement = None
    try:
        measurement = case.run(oracle)
        if not isinstance(measurement, Measurement):
            raise TypeError(f"the measurement returned {type(measurement).__name__}, "
                            f"not a Measurement")
        verdict = judge_case(case, measurement)
    except NotSupported as exc:
        verdict = Verdict(NOT_SUPPORTED, None, str(exc))
    except Exception as exc:  # a case that raises is a crash of that case, reported with its cause
        frames = traceback.extract_tb(exc.__traceback__)
        where = f" at {Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else ""
        verdict = Verdict(CRASH, None, f"{type(exc).__name__}: {exc}{where}")
        if not isinstance(measurement, Measurement):
            measurement = None
    record = case_record(case, verdict, measurement, time.perf_counter() - started)
    if images_dir is not None and measurement is not None and (
            measurement.images or measurement.later_images) and (
            images_of is None or verdict.status in images_of):
        record["images"] = write_images(measurement.all_images(), images_dir / case.key,
                                        images_dir.name + "/" + case.key)
    if renders_dir is not None and measurement is not None and measurement.renders:
        from conformance.agreement import save_renders
        save_renders(renders_dir, measurement.renders)
    return record


def case_record(case: Case, verdict: Verdict, measurement: Measurement | None = None,
                seconds: float = 0.0) -> dict:
    """The JSON record of one judged case (``results.json``'s ``cases`` entries).

    The record is strict JSON already (:func:`conformance.jsonsafe.finite`): a non-finite
    value is ``None`` with a ``<name>_note`` beside it, so what the runner holds in memory and
    what it wrote are the same.
    """
    measured = measurement or Measurement({})
    record = {"key": case.key, "algorithm": case.algorithm, "scene": case.scene,
              "oracle": case.oracle, "metric": case.metric,
              "value": _json_number(verdict.value), "threshold": case.criterion.threshold,
              "criterion": case.criterion.to_json(),
              "expect": [dict(c, value=_json_number(c["value"])) for c in verdict.conditions]
              or [{"metric": key, "criterion": criterion.to_json()}
                  for key, criterion in case.expect],
              "status": verdict.status, "reason": verdict.reason, "notes": measured.notes,
              "description": case.description, "module": case.module,
              "metrics": {k: _json_number(v) for k, v in measured.metrics.items()},
              "rules": {k: _json_number(v) for k, v in measured.rules.items()},
              "details": _jsonable(measured.details), "images": {},
              "seconds": round(seconds, 4)}
    strict = jsonsafe.finite(record)
    if strict.get("value_note"):        # say why in the judged metric's own words
        strict["value_note"] = jsonsafe.finite({case.metric: verdict.value})[f"{case.metric}_note"]
    return strict


def write_images(images: dict, folder: Path, relative: str) -> dict[str, str]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, image in images.items():
        (folder / f"{name}.png").write_bytes(encode_png(magnify(to_rgb8(image))))
        paths[name] = f"{relative}/{name}.png"
    return paths


def _json_number(value):
    """A finite number as JSON writes it best (12.0 as 12); non-finite ones are left for
    :func:`conformance.jsonsafe.finite` to replace by ``null`` and a note."""
    if value is None:
        return None
    value = float(value)
    if not math.isfinite(value):
        return value
    return int(value) if value.is_integer() and abs(value) < 2 ** 53 else value


def _jsonable(value):
    return json.loads(json.dumps(value, default=lambda o: o.tolist() if hasattr(o, "tolist")
                                 else str(o)))


def die_with_parent(parent_pid: int | None = None):
    """Ask Linux to SIGKILL this process when its parent dies; exit now if it already has.

    The check against ``parent_pid`` closes the window between the fork and the ``prctl``:
    a parent killed in it has already been replaced by init, and no signal would come.
    """
    from conformance.compare import die_with_parent
    die_with_parent()
    if parent_pid is not None and os.getppid() != parent_pid:
        os._exit(1)


class _Served:
    """An oracle made ready to serve cases, in whichever process runs them: the case modules
    imported, the adapter loaded and checked (``ok``, ``why``), seen through the cache (with a
    ``cache_folder``: :class:`conformance.oracle_cache.CachedOracle`, each record then saying
    whether its oracle answers came from the cache) and through ``clock``
    (:class:`conformance.oracle_clock.TimedOracle`, the time inside the oracle's calls)."""

    def __init__(self, oracle_name: str, case_modules, clock: OracleClock,
                 cache_folder: str | Path | None):
        from oracles import get_oracle
        self.clock, self.cache = clock, None
        try:
            # The case modules named are imported now; each of the package's is imported with
            # its first case (find_case): a worker for two cases need not declare 1,000.
            import_case_modules(case_modules)
            oracle = get_oracle(oracle_name)
            ok, why = oracle.available()
        except Exception as exc:    # an oracle that fails to load is unavailable, with why
            ok, why, oracle = False, f"failed to load: {type(exc).__name__}: {exc}", None
        self.ok, self.why = bool(ok), str(why)
        if ok and cache_folder is not None:
            from conformance.oracle_cache import CachedOracle, OracleCache, Uncacheable
            with contextlib.suppress(Uncacheable):      # an adapter without a source file
                oracle = self.cache = CachedOracle(oracle, OracleCache(Path(cache_folder)),
                                                   version=why)
        from conformance.oracle_clock import TimedOracle
        self.oracle = TimedOracle(oracle, clock)

    def run(self, key: str, module: str, images_dir: str | Path | None,
            renders_dir: str | Path | None) -> dict:
        """The record of the case ``key``, declared in ``module`` (:func:`execute`)."""
        declared = find_case(key, module)
        if self.cache is not None:
            self.cache.begin(key)
        record = execute(declared, self.oracle, Path(images_dir) if images_dir else None,
                         renders_dir=Path(renders_dir) if renders_dir else None)
        if self.cache is not None:
            self.cache.end()
            record.update(cache_outcome(self.cache.counts()))
        return record


def _worker(connection, oracle_name: str, images_dir: str | None, case_modules=(),
            parent_pid: int | None = None, clock_cells=None, renders_dir: str | None = None,
            cache_folder: str | None = None):
    """Worker process: load the oracle and the cases, report ready, run the cases it is sent.

    The first message is ``("ready", available, reason)``; then one record a case (its key and
    declaring module), until ``None``. An unavailable oracle's worker ends after its ready
    message. The cases see the oracle as :class:`_Served` shows it, the clock in
    ``clock_cells`` (shared with the parent, which reads it to bound the oracle's time); the
    renders they compare are saved under ``renders_dir`` (:func:`execute`).
    """
    die_with_parent(parent_pid)
    with contextlib.suppress(OSError):
        os.setpgid(0, 0)            # a group of its own: killed whole, out of the terminal's Ctrl-C
    clock = OracleClock(clock_cells) if clock_cells is not None else OracleClock.local()
    served = _Served(oracle_name, case_modules, clock, cache_folder)
    connection.send(("ready", served.ok, served.why))
    if not served.ok:
        return
    while True:
        request = connection.recv()
        if request is None:
            return
        key, module = request
        connection.send(served.run(key, module, images_dir, renders_dir))


def cache_outcome(counts: dict[str, int]) -> dict[str, str]:
    """The record's ``oracle_cache`` field for a case's cache counts: ``hit`` (every oracle
    answer read from the cache), ``miss`` (every one computed), ``partial``; none without calls.

    >>> cache_outcome({"hits": 2, "misses": 0}), cache_outcome({"hits": 0, "misses": 0})
    ({'oracle_cache': 'hit'}, {})
    """
    hits, misses = counts["hits"], counts["misses"]
    if not hits + misses:
        return {}
    return {"oracle_cache": "miss" if not hits else "hit" if not misses else "partial"}


class _Executor:
    """What both executors of an oracle's cases hold: the oracle, where a case's images and
    renders go, the extra case modules, the oracle cache's folder (None: no cache)."""

    def __init__(self, oracle_name: str, images_dir: Path | None, case_modules=(),
                 renders_dir: Path | None = None, cache_folder: Path | None = None):
        self.oracle_name, self.images_dir = oracle_name, images_dir
        self.case_modules, self.renders_dir = tuple(case_modules), renders_dir
        self.cache_folder = cache_folder
        self.startup_s: float | None = None     # seconds the latest start took, until ready


class _Worker(_Executor):
    """The parent's handle on one oracle's worker process, restarted after a fault."""

    def __init__(self, *arguments, **options):
        super().__init__(*arguments, **options)
        self.process: BaseProcess | None = None
        self.clock: OracleClock | None = None   # the oracle's time in the worker, shared

    @property
    def alive(self) -> bool:
        return self.process is not None and self.process.is_alive()

    def start(self) -> tuple[bool, str]:
        """Start a worker and wait until it is ready: (available, reason). Not charged to a case."""
        self.stop()
        started = time.perf_counter()
        context = multiprocessing.get_context("spawn")
        self.connection, child = context.Pipe()
        self.clock = OracleClock.shared(context)
        self.process = process = context.Process(
            target=_worker, args=(child, self.oracle_name,
                                  str(self.images_dir) if self.images_dir else None,
                                  self.case_modules, os.getpid(), self.clock.cells,
                                  str(self.renders_dir) if self.renders_dir else None,
                                  str(self.cache_folder) if self.cache_folder else None),
            daemon=True)
        process.start()
        child.close()               # the worker's end: its death must read as end of file here
        try:
            if self.connection.poll(STARTUP_TIMEOUT_S):
                _, ok, why = self.connection.recv()
            else:
                ok, why = False, (f"the {self.oracle_name} worker was not ready within "
                                  f"{STARTUP_TIMEOUT_S:g} s")
        except (EOFError, ConnectionError):
            process.join(5)
            ok, why = False, (f"the {self.oracle_name} worker died while starting (exit code "
                              f"{process.exitcode})")
        self.startup_s = round(time.perf_counter() - started, 3)
        if not ok:
            self.stop()
        return ok, why

    def run(self, case: Case, timeout: float, measurement_timeout: float | None = None) -> dict:
        """Run ``case`` in the started worker; a timeout or a death is a record with a ``fault``.

        ``timeout`` bounds the time inside the oracle's calls, ``measurement_timeout`` (by
        default the same) the rest of the case, the harness's own measurement: each part is
        timed apart (:mod:`conformance.oracle_clock`), so a slow measurement is never charged
        to the oracle. A measurement out of time is a timeout whose ``fault`` is
        ``"measurement"``, which the circuit breaker does not count against the oracle.
        """
        started = time.monotonic()
        limit = timeout if measurement_timeout is None else measurement_timeout
        assert self.clock is not None, "a case runs in a started worker"
        self.clock.reset()
        self.connection.send((case.key, case.module))
        fault = TIMEOUT
        try:
            while not self.connection.poll(_POLL_S):
                inside = self.clock.oracle_seconds()
                if inside > timeout:
                    reason = (f"the oracle's calls took over {timeout:g} s; the worker was "
                              f"killed")
                    break
                if time.monotonic() - started - inside > limit:
                    reason = (f"the measurement (the case's own work, outside the oracle's "
                              f"{inside:.3g} s) took over {limit:g} s; not charged to the "
                              f"oracle; the worker was killed")
                    fault = "measurement"
                    break
            else:
                return self.connection.recv()
            status = TIMEOUT
        except (EOFError, ConnectionError):
            assert self.process is not None, "a case runs in a started worker"
            self.process.join(5)
            status, reason = CRASH, (f"the {self.oracle_name} worker died (exit code "
                                     f"{self.process.exitcode}) while running this case")
            fault = CRASH
        seconds = time.monotonic() - started
        self.stop(politely=False)       # a stuck worker would not read the request to end
        record = case_record(case, Verdict(status, None, reason), None, seconds)
        record["fault"] = fault
        return record

    def stop(self, politely: bool = True):
        """Ask the worker to end (or not, after a fault); kill it, and its process group, if
        it has not ended within 2 s."""
        if self.process is None:
            return
        if politely and self.process.is_alive():
            try:
                self.connection.send(None)
                self.process.join(2)
            except (BrokenPipeError, OSError):
                pass
        self._kill_group()
        if self.process.is_alive():
            self.process.kill()
        self.process.join()
        self.connection.close()
        self.process = None

    def _kill_group(self):
        pid = self.process.pid
        try:
            # Only a group the worker leads: before its setpgid it is still in ours.
            if os.getpgid(pid) == pid != os.getpgrp():
                os.killpg(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


class CaseTimedOut(BaseException):
    """Raised by the alarm in a case run in this process (not an ``Exception``: the case's own
    handlers must not take it for a crash)."""


def _alarm(signum, frame):
    raise CaseTimedOut


class _InProcessWorker(_Executor):
    """An oracle's cases run in this process, with the records a :class:`_Worker` gives: for a
    run that is contained already (each mutant's run is a process of its own, killed whole
    past its limit), which then pays no worker start-up. A case out of time is stopped by an
    alarm after its oracle and measurement limits together (the alarm interrupts Python code
    only, so a call inside a renderer ends first); its oracle is then loaded again.
    """

    def __init__(self, *arguments, **options):
        super().__init__(*arguments, **options)
        self.served: _Served | None = None

    @property
    def alive(self) -> bool:
        return self.served is not None

    def start(self) -> tuple[bool, str]:
        started = time.perf_counter()
        served = _Served(self.oracle_name, self.case_modules, OracleClock.local(),
                         self.cache_folder)
        self.startup_s = round(time.perf_counter() - started, 3)
        self.served = served if served.ok else None
        return served.ok, served.why

    def run(self, case: Case, timeout: float, measurement_timeout: float | None = None) -> dict:
        assert self.served is not None, "a case runs in a started worker"
        limit = timeout if measurement_timeout is None else measurement_timeout
        clock = self.served.clock
        clock.reset()
        started = time.monotonic()
        previous = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, timeout + limit)
        try:
            return self.served.run(case.key, case.module, self.images_dir, self.renders_dir)
        except CaseTimedOut:
            inside = clock.oracle_seconds()
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
        self.served = None              # interrupted anywhere: its state is not to be trusted
        fault = TIMEOUT if inside > timeout else "measurement"
        reason = (f"the oracle's calls took over {timeout:g} s" if fault == TIMEOUT else
                  f"the measurement (the case's own work, outside the oracle's {inside:.3g} s) "
                  f"took over {limit:g} s; not charged to the oracle")
        record = case_record(case, Verdict(TIMEOUT, None, f"{reason}; the case was stopped"),
                             None, time.monotonic() - started)
        record["fault"] = fault
        return record

    def stop(self, politely: bool = True):
        self.served = None


class CircuitBreaker:
    """Counts each oracle's worker faults in a row; ``after`` of them open its circuit.

    >>> breaker = CircuitBreaker(2)
    >>> breaker.observe({"oracle": "vtk", "fault": "timeout"}) is None
    True
    >>> breaker.observe({"oracle": "vtk", "fault": "timeout"})
    'vtk: 2 consecutive timeouts; circuit open'
    >>> breaker.observe({"oracle": "pyrender", "fault": "crash"}), breaker.is_open("pyrender")
    (None, False)
    """

    def __init__(self, after: int = CIRCUIT_BREAKER_AFTER):
        self.after = after
        self.open: dict[str, str] = {}          # oracle -> why its circuit is open
        self._streak: dict[str, list[str]] = {}

    def is_open(self, oracle: str) -> bool:
        return oracle in self.open

    def observe(self, record: dict) -> str | None:
        """Count one case's record; return the reason when it opens its oracle's circuit."""
        oracle, fault = record["oracle"], record.get("fault")
        if oracle in self.open or fault == "measurement":    # the harness's fault, not its
            return None
        if not fault:
            self._streak.pop(oracle, None)
            return None
        streak = self._streak.setdefault(oracle, [])
        streak.append(fault)
        if len(streak) < self.after:
            return None
        kinds = {"timeout": "timeouts", "crash": "crashes"}
        what = kinds.get(fault, "faults") if len(set(streak)) == 1 else "timeouts or crashes"
        self.open[oracle] = f"{oracle}: {len(streak)} consecutive {what}; circuit open"
        return self.open[oracle]


@contextlib.contextmanager
def folder_lock(folder: Path):
    """Hold the output folder's advisory lock, or raise :class:`FolderBusy` at once.

    Re-entrant within a process (the command line holds it around the run and its report,
    :func:`run_all` takes it again). The lock file holds the holder's pid and start date. A
    folder that cannot be written is refused first
    (:class:`conformance.healing.FolderNotWritable`, naming it and what to do).
    """
    from conformance.healing import check_writable, not_writable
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


def oracle_status(names) -> dict[str, dict]:
    """Availability of each oracle, each checked in a throwaway process (it may crash)."""
    context = multiprocessing.get_context("spawn")
    status = {}
    with context.Pool(1) as pool:
        for name in names:
            try:
                ok, why = pool.apply_async(_availability, (name,)).get(120)
            except Exception as exc:  # the check itself failing is an answer: unavailable
                ok, why = False, f"availability check failed: {type(exc).__name__}: {exc}"
            status[name] = {"available": ok, "reason": why}
    return status


def _availability(name: str):
    from oracles import OracleEntryPointError, get_oracle
    try:
        return get_oracle(name).available()
    except OracleEntryPointError as exc:    # a broken entry point: unavailable, and why
        return False, str(exc)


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


def check_timeout(timeout) -> float:
    """``timeout`` as a float, or ValueError unless it is a finite number of seconds > 0.

    >>> check_timeout(2)
    2.0
    >>> check_timeout(float("nan"))
    Traceback (most recent call last):
    ...
    ValueError: timeout: expected a finite number of seconds > 0, got nan
    """
    if (isinstance(timeout, bool) or not isinstance(timeout, (int, float))
            or not math.isfinite(timeout) or timeout <= 0):
        raise ValueError(f"timeout: expected a finite number of seconds > 0, got {timeout!r}")
    return float(timeout)


def default_timeout(oracle: str) -> float:
    """The default limit on ``oracle``'s own time in one case (:data:`DEFAULT_TIMEOUTS`).

    >>> default_timeout("pyrender"), default_timeout("an oracle added later")
    (60.0, 300.0)
    """
    return DEFAULT_TIMEOUTS.get(oracle, DEFAULT_TIMEOUT_S)


def run_all(out_dir: Path, oracle_names=None, timeout: float | None = None,
            progress=print, case_keys=None, case_modules=(), algorithms=None,
            stop_on_failure: bool = False, resume: bool = False, history: bool = False,
            parallel_oracles: int = 1, shard=None, oracle_cache: Path | None = None,
            in_process: bool = False, subject: str | None = None) -> dict:
    """Run every registered case (of the chosen oracles); write results.json as it goes.

    ``case_keys`` restricts the run to those cases, ``algorithms`` to the cases of those
    algorithm IDs or families (``"HSR-01"``, ``"HSR"``); ``case_modules`` names extra modules
    that register cases (imported here and in every worker), for cases kept outside the
    package. ``stop_on_failure`` ends the run at the first failing case (the mutation run
    needs only one). ``resume`` keeps what the folder's results.json measured at this commit;
    ``history`` records each case in ``out_dir/history.sqlite`` as it ends. The folder is
    locked for the run (:class:`FolderBusy` if another run holds it). ``shard`` = (i, n) runs
    the i-th of n parts of the selection; ``parallel_oracles`` runs up to that many oracles'
    queues at once, each in its own worker (``conformance.scheduling``). ``timeout`` (seconds)
    bounds each case's time inside its oracle's calls and, apart, the rest of the case (its
    measurement); None gives each oracle its default (:func:`default_timeout`) and the
    measurement :data:`DEFAULT_TIMEOUT_S`. With ``oracle_cache`` (a folder), the oracles'
    answers are read from and kept in that cache (``conformance.oracle_cache``), trimmed at
    the end of the run. ``in_process`` runs the cases in this process
    (:class:`_InProcessWorker`, one oracle's queue at a time), for a run contained by a
    process of its own. The results end with ``agreement``
    (:func:`conformance.agreement.run_agreement`), from the renders the workers saved.
    ``subject`` (an oracle's name) runs the 3D scene cases with that renderer's render in the
    reference's place (:mod:`conformance.subject`), and only those; the run's ``subject`` says
    so, and a resume keeps only the records of a run of the same subject.
    """
    from conformance.subject import subject_cases, subject_environment, subject_name
    if subject_name() != subject:
        # The workers are spawned with this environment: that is how they learn the subject.
        with subject_environment(subject):
            return run_all(out_dir, oracle_names, timeout, progress=progress,
                           case_keys=case_keys, case_modules=case_modules,
                           algorithms=algorithms, stop_on_failure=stop_on_failure,
                           resume=resume, history=history, parallel_oracles=parallel_oracles,
                           shard=shard, oracle_cache=oracle_cache, in_process=in_process,
                           subject=subject)
    from conformance.progress import call_if_any, finished_callback
    from conformance.scheduling import insert_record, run_queues, shard_cases
    if in_process and parallel_oracles > 1:
        raise ValueError("an in-process run runs one oracle's queue at a time")
    timeout = None if timeout is None else check_timeout(timeout)
    started = time.perf_counter()
    import_case_modules(case_modules)
    cases = sorted((c for c in all_cases() if (not oracle_names or c.oracle in oracle_names)
                    and (case_keys is None or c.key in case_keys)
                    and (not algorithms or c.algorithm in algorithms
                         or c.family in algorithms)),
                   key=lambda c: (c.oracle, c.algorithm, c.key))
    if subject is not None:
        cases = subject_cases(cases, subject)
    if shard:
        cases = shard_cases(cases, *shard)
    call_if_any(progress, "begin", len(cases))
    finished = finished_callback(progress)
    out_dir = Path(out_dir)
    with folder_lock(out_dir):
        _remove_temporaries(out_dir)
        run = run_metadata(started, {})
        if shard:
            run["shard"] = f"{shard[0]}/{shard[1]}"
        if subject:
            run["subject"] = subject
        kept = _resume(out_dir / RESULTS_NAME, run, cases, progress) if resume else {}
        from conformance import agreement
        renders_dir = out_dir / agreement.FOLDER
        if not kept:
            # The renders saved by an earlier run (another commit, another selection) must not
            # stand in for this run's; a resume keeps them with the records measured beside them.
            shutil.rmtree(renders_dir, ignore_errors=True)
        records: list[dict] = []
        results = {"schema": 1, "run": run, "cases": records}
        store = _Store(out_dir, run, resumed="resumed" in run) if history else None
        kind: type[_Worker] | type[_InProcessWorker] = _InProcessWorker if in_process else \
            _Worker
        workers = {name: kind(name, out_dir / "images", case_modules, renders_dir, oracle_cache)
                   for name in sorted({c.oracle for c in cases})}
        breaker, checked = CircuitBreaker(), set[str]()
        earlier = run.pop("earlier_s", 0.0)     # the interrupted runs' time, on a resume

        def run_case(case):          # in the case's oracle queue, which alone uses its worker
            # What the oracle's start-up learns goes into a copy of its entry, put into
            # run["oracles"] by record_case: the other queues' threads may be writing the run.
            if case.key in kept:
                return kept[case.key], {}
            own = {k: dict(v) for k, v in run["oracles"].items() if k == case.oracle}
            return _run_case(case, workers[case.oracle], breaker, own, checked,
                             timeout or default_timeout(case.oracle),
                             timeout or DEFAULT_TIMEOUT_S), own

        # When results.json was last rewritten (never yet: the first record is written at
        # once, so that the file exists while a long case runs), and how long that took.
        written: list[float | None] = [None, 0.0]

        def record_case(case, outcome):  # one at a time, whichever queue finished it
            record, own = outcome
            if case.key not in kept:
                seal(record)            # its checksum: an edit of results.json is seen
            # By name, not by which queue answered first: the report's columns stay put.
            run["oracles"] = dict(sorted({**run["oracles"], **own}.items()))
            opened = breaker.observe(record)
            if opened:
                run["oracles"].setdefault(case.oracle, {})["circuit"] = opened
            insert_record(results["cases"], record)
            run["duration_s"] = round(earlier + time.perf_counter() - started, 2)
            if store is not None:       # first: a resume replaces what results.json lacks
                store.record(record, run["oracles"])
            if case.key not in kept:
                # Rewriting the whole file after every case costs O(cases^2) in all; at most
                # once a RESULTS_WRITE_INTERVAL_S, or WRITE_SHARE times the last write's own
                # time once the file is large (and after any fault), loses at most that much
                # of an interrupted run, which --resume then measures again.
                last, took = written
                if last is None or record.get("fault") or time.perf_counter() - last >= max(
                        RESULTS_WRITE_INTERVAL_S, (took or 0.0) * WRITE_SHARE):
                    began = time.perf_counter()
                    write_results(results, out_dir / RESULTS_NAME)
                    written[:] = [time.perf_counter(), time.perf_counter() - began]
                finished(case, progress_line(len(results["cases"]), len(cases), record))
            if opened:
                progress(f"{opened}: the remaining {case.oracle} cases are skipped")
        try:
            run_queues(cases, run_case, parallel_oracles, record_case,
                       on_start=getattr(progress, "started", None),
                       stop=lambda outcome: stop_on_failure and outcome[0]["status"] in FAILING)
            results["agreement"] = agreement.run_agreement(renders_dir, records)
            write_results(results, out_dir / RESULTS_NAME)
            if store is not None:
                store.finish(run, records)
            if oracle_cache is not None:
                from conformance.oracle_cache import OracleCache
                OracleCache(oracle_cache).trim()
        finally:
            for worker in workers.values():
                worker.stop()
            if store is not None:
                store.close()
    return results


def _run_case(case: Case, worker: _Worker | _InProcessWorker, breaker: CircuitBreaker,
              oracles: dict, checked: set, timeout: float, measurement_timeout: float) -> dict:
    """One case's record: skipped (circuit open, oracle unavailable) or run in its worker.

    The worker is started (or restarted after a fault) before the case's clock starts; the
    availability its first start reports goes into ``oracles``.
    """
    name = case.oracle
    if breaker.is_open(name):
        return case_record(case, Verdict(SKIPPED, None, breaker.open[name]))
    if name in checked and not oracles[name]["available"]:
        return case_record(case, Verdict(SKIPPED, None, oracles[name]["reason"]))
    if not worker.alive:
        ok, why = worker.start()
        if name not in checked:
            checked.add(name)
            oracles[name] = {"available": ok, "reason": why, "startup_s": worker.startup_s}
        elif not ok:
            oracles[name].update(available=False, reason=f"restart after a fault: {why}")
        if not ok:
            return case_record(case, Verdict(SKIPPED, None, oracles[name]["reason"]))
    return worker.run(case, timeout, measurement_timeout)


def _resume(path: Path, run: dict, cases: list[Case], progress) -> dict[str, dict]:
    """The records of ``path`` worth keeping, by key; ``run`` takes over its date and oracles.

    Kept: a case of this selection, measured at this commit, whose metric, criterion and
    expectations are those declared now, which was not skipped, and whose record holds
    (:func:`_doubt`): its checksum matches, its key appears once, and judged again from its
    own values by the case's current criterion it gets the status and value it says. Every
    other record is run again, and each doubt is said in one line.
    """
    from conformance.records import ResultsError, read_results
    if not os.path.lexists(path):
        progress(f"resume: no {path} yet; running every case")
        return {}
    try:
        previous = read_results(path, unique_keys=False)
    except ResultsError as exc:
        progress(f"resume: {exc}; running every case")
        return {}
    before, records = previous["run"], previous["cases"]
    if run["commit"] == "unknown" or before.get("commit") != run["commit"]:
        progress(f"resume: {path} is from commit {before.get('commit')}, not {run['commit']}; "
                 f"running every case")
        return {}
    if before.get("subject") != run.get("subject"):
        progress(f"resume: {path} judged {before.get('subject') or 'the reference'}, not "
                 f"{run.get('subject') or 'the reference'}; running every case")
        return {}
    declared = {c.key: c for c in cases}
    counts: dict[str, int] = {}
    for record in records:
        counts[record["key"]] = counts.get(record["key"], 0) + 1
    kept = {}
    for record in records:
        key = record["key"]
        if key not in declared or record.get("status") == SKIPPED \
                or not _same_declaration(declared[key], record):
            continue
        doubt = "its key appears twice" if counts[key] > 1 else _doubt(declared[key], record)
        if doubt:
            progress(f"resume: {key}: {doubt}; running it again")
        else:
            kept[key] = record
    run["date"] = before.get("date", run["date"])
    run["earlier_s"] = float(before.get("duration_s") or 0)
    # The circuits are opened again by the kept records themselves, replayed in order.
    run["oracles"] = {name: {k: v for k, v in info.items() if k != "circuit"}
                      for name, info in (before.get("oracles") or {}).items()}
    run["resumed"] = [*(before.get("resumed") or []), {"date": _now(), "kept": len(kept)}]
    progress(f"resume: keeping {len(kept)} of {len(cases)} cases measured at {run['commit']} "
             f"since {run['date']}")
    return kept


def _doubt(case: Case, record: dict) -> str | None:
    """Why ``record`` cannot be kept on a resume, or None: its seal is broken, or the case's
    criterion, judging the values it holds, gives another status or value."""
    from conformance.records import seal_problem
    from conformance.statuses import JUDGED
    problem = seal_problem(record)
    if problem:
        return problem
    if record["status"] not in JUDGED:     # a crash, a refusal: no value to judge again
        return None
    measurement = Measurement(_restored(record.get("metrics") or {}),
                              rules=_restored(record.get("rules") or {}))
    try:
        verdict = judge_case(case, measurement)
    except (KeyError, TypeError, ValueError) as exc:
        return f"its values cannot be judged again ({type(exc).__name__}: {exc})"
    if verdict.status != record["status"]:
        return (f"judged again from its values it is {verdict.status}, not "
                f"{record['status']}")
    written = _restored({"v": record.get("value"), "v_note": record.get("value_note")})["v"]
    if not _same_number(verdict.value, written):
        return (f"its value {record.get('value')!r} is not that of its metric "
                f"{case.metric} ({verdict.value!r})")
    return None


def _same_number(a, b) -> bool:
    """Equal as JSON writes them, NaN equal to NaN (an unmeasured value is the same twice).

    >>> _same_number(float("nan"), float("nan")), _same_number(12.0, 12), _same_number(1, 2)
    (True, True, False)
    """
    a, b = _json_number(a), _json_number(b)
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def _restored(values: dict) -> dict:
    """``values`` as measured: a ``null`` whose ``<name>_note`` spells a non-finite number
    (``"+inf: ..."``) is that number again, and the notes are dropped.

    >>> _restored({"psnr": None, "psnr_note": "+inf: identical", "ssim": 1})
    {'psnr': inf, 'ssim': 1}
    """
    spelled = {"nan": math.nan, "+inf": math.inf, "-inf": -math.inf}
    out = {}
    for name, value in values.items():
        if name.endswith("_note") and name[:-len("_note")] in values:
            continue
        note = values.get(f"{name}_note")
        if value is None and isinstance(note, str):
            value = spelled.get(note.split(":", 1)[0], None)
        out[name] = value
    return out


def _same_declaration(case: Case, record: dict) -> bool:
    def strict(value):
        return json.loads(jsonsafe.dumps(value))
    expect = record.get("expect") or []
    return (record.get("metric") == case.metric
            and record.get("criterion") == strict(case.criterion.to_json())
            and [(c.get("metric"), c.get("criterion")) for c in expect]
            == [(key, strict(criterion.to_json())) for key, criterion in case.expect])


class _Store:
    """The run in the SQLite history store, written as each case ends."""

    def __init__(self, out_dir: Path, run: dict, resumed: bool):
        from conformance.store import begin_run, import_history_jsonl, open_folder_store
        self.connection = open_folder_store(out_dir)
        # history.jsonl first, once, before this run appends its own line to it.
        import_history_jsonl(self.connection, out_dir / "history.jsonl")
        # A resumed run goes on in the store's record of the run it resumes (the same commit
        # and start date), complete or not: resuming twice records one run, not three.
        row = self.connection.execute(
            "SELECT id FROM runs WHERE kind = 'conformance' AND commit_id = ? AND date = ? "
            "ORDER BY id DESC LIMIT 1", (run["commit"], run["date"])).fetchone()
        self.run_id = row[0] if resumed and row else begin_run(self.connection, run)
        self.oracles: dict[str, dict] = {}

    def record(self, record: dict, oracles: dict):
        from conformance.store import record_case, record_oracle
        for name, info in oracles.items():
            if self.oracles.get(name) != info:
                record_oracle(self.connection, self.run_id, name, info)
                self.oracles[name] = dict(info)
        record_case(self.connection, self.run_id, record)

    def finish(self, run: dict, cases: list[dict]):
        """The run complete, and its render times as benchmark rounds (once a run: a resumed
        run's are not recorded twice), which ``trends.html`` and ``--fail-on-regression``
        read with pytest-benchmark's."""
        from conformance.render_timing import render_rounds
        from conformance.store import finish_run, record_benchmark_rounds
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


def progress_line(done: int, total: int, record: dict) -> str:
    value = record["value"]
    if value is None:
        shown = ""
    elif isinstance(value, float):
        shown = f"{record['metric']} = {value:.4g}"
    else:
        shown = f"{record['metric']} = {value}"
    bound = f" ({record['criterion']['text']})" if shown else ""
    # Control characters escaped first, so that the cut never splits an escape's meaning.
    reason = f"  [{one_line(record['reason'], 90)}]" if record["reason"] else ""
    return (f"[{done:>{len(str(total))}}/{total}] {record['status']:<16} {record['algorithm']:<8} "
            f"{record['oracle']:<9} {one_line(record['scene'], 28):<28} {shown}{bound} "
            f"{record['seconds']:.2f}s{reason}")


# Seconds between two rewrites of results.json during a run (see run_all): measured, a
# 750-case file takes 15-30 ms to write, so a rewrite after each case cost about 10 s a run.
RESULTS_WRITE_INTERVAL_S = 1.0
# The run spends at most about 1/WRITE_SHARE of its time rewriting results.json: at one write a
# second, the 240 records of VTK's cases took 0.3 s a write on a loaded machine (profiled: 73
# rewrites, 16 % of the run).
WRITE_SHARE = 20


def write_results(results: dict, path: Path):
    """Write ``results`` as strict JSON to ``path`` atomically
    (:func:`conformance.healing.write_atomically`); :func:`run_all` has sealed each record
    with its checksum (:func:`conformance.records.seal`) as it came.
    """
    from conformance.healing import write_atomically
    write_atomically(jsonsafe.dumps(results, indent=1), Path(path))


def _remove_temporaries(folder: Path):
    """Temporary results files left by a killed run (the lock is held: none is being written)."""
    for stale in folder.glob(f".{RESULTS_NAME}.*.tmp"):
        with contextlib.suppress(OSError):
            stale.unlink()
