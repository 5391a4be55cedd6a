"""Worker processes: an oracle's work contained, so that a crash or a hang loses nothing.

Each oracle's cases run in a worker process of its own (:class:`OracleWorker`), spawned, so no
OpenGL or LLVM state is inherited (a forked child of a parent holding llvmpipe's threads would
wait on a lock no thread releases). The worker imports its oracle and the case modules, checks
the oracle's availability and reports *ready* with it: start-up is never charged to a case.
The parent then sends case keys one at a time and waits with a timeout: a worker that dies
is a ``crash``, one that does not answer in time is killed and its case is a ``timeout``;
either way a fresh worker takes the next case. A case's time has two limits, the oracle's own
calls and the harness's measurement around them (:mod:`conformance.running.oracle_clock`).

Every worker dies with its parent (:func:`die_with_parent`: ``prctl(PR_SET_PDEATHSIG)``) and
leads a process group of its own, which the parent kills as a whole on a timeout (a
renderer's helper processes go with it); Ctrl-C at the terminal reaches the parent only,
which stops its workers in order. :class:`InProcessOracle` gives the same records in the
calling process, for a run that is contained already (a mutant's run). :func:`render` is one
oracle render of a scene in a worker of its own (``conformance compare``), and
:func:`oracle_status` checks availability in a throwaway process.
"""
from __future__ import annotations

import contextlib
import dataclasses
import multiprocessing
import os
import signal
import subprocess
import time
from collections.abc import Mapping, Sequence
from multiprocessing.process import BaseProcess
from pathlib import Path
from typing import Any, cast

from conformance.judging.statuses import CRASH, TIMEOUT
from conformance.judging.verdict import Verdict
from conformance.recording.results import CaseResult
from conformance.registry import Case
from conformance.running.execution import ServedOracle, case_record
from conformance.running.oracle_clock import OracleClock
from reference_impl.scene.model import Node, Scene

# How long a worker may take to import its oracle and the case modules and check availability.
# Measured here (2 cores, load average 7.5): 0.7-3.7 s an oracle, pyrender and VTK the
# slowest; 120 s, over thirty times that, so that a cold disk cache or a first drjit JIT start
# is not mistaken for a missing oracle.
STARTUP_TIMEOUT_S = 120.0
# The launcher's pid, for a command of :func:`run_command`.
LAUNCHER_PID = "CONFORMANCE_LAUNCHER_PID"
# How often the parent reads a running case's clocks: a timeout is seen this much late at most,
# an answer at once (poll returns as it comes).
_POLL_S = 0.25


def die_with_parent(parent_pid: int | None = None) -> None:
    """Ask Linux to SIGKILL this process when its parent dies; exit now if it already has.

    Called first thing in a worker process, so that a killed run leaves no orphan holding a
    GL context; elsewhere than Linux it does nothing, and the timeouts still hold. The check
    against ``parent_pid`` closes the window between the start and the ``prctl``: a parent
    killed in it has already been replaced by init, and no signal would come.

    >>> die_with_parent()            # in this process too: it returns, and does nothing visible
    """
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)          # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):                         # not Linux: the timeout still holds
        pass
    if parent_pid is not None and os.getppid() != parent_pid:
        os._exit(1)


def die_with_launcher() -> None:
    """A command started by :func:`run_command` dies with its launcher (the variable
    :data:`LAUNCHER_PID` holds the launcher's pid; it is removed here, so that nothing this
    process starts inherits it).

    >>> os.environ.pop(LAUNCHER_PID, None); die_with_launcher()      # not launched: nothing
    """
    launcher = os.environ.pop(LAUNCHER_PID, None)
    if launcher and launcher.isdigit():
        die_with_parent(int(launcher))


def run_command(command: Sequence[str], *, cwd: Path, environment: Mapping[str, str],
                timeout: float) -> bool:
    """Run ``command`` (a ``conformance`` command line, which calls :func:`die_with_launcher`)
    to its end, its output captured and dropped; False when it ran past ``timeout`` s and was
    killed. The command dies with this process, and its workers with it: a killed mutation
    run leaves nothing behind.

    >>> import sys
    >>> run_command([sys.executable, "-c", "pass"], cwd=Path("."), environment={}, timeout=60)
    True
    """
    try:
        subprocess.run(command, cwd=cwd, env={**environment, LAUNCHER_PID: str(os.getpid())},
                       capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return False
    return True


def spawn(target, *args) -> tuple[BaseProcess, Any]:
    """Start ``target(connection, *args)`` in a spawned daemon process; return the process and
    this side's end of a duplex pipe (the child's end is closed here, so that the child's
    death reads as end of file)."""
    context = multiprocessing.get_context("spawn")
    connection, child = context.Pipe()
    process = context.Process(target=target, args=(child, *args), daemon=True)
    process.start()
    child.close()
    return process, connection


def _serve_cases(connection, oracle_name: str, images_dir: str | None, case_modules=(),
            parent_pid: int | None = None, clock_cells=None, renders_dir: str | None = None,
            cache_folder: str | None = None):
    """Worker process: load the oracle and the cases, report ready, run the cases it is sent.

    The first message is ``("ready", available, reason)``; then one record a case (its key and
    declaring module), until ``None``. An unavailable oracle's worker ends after its ready
    message. The cases see the oracle as :class:`ServedOracle` shows it, the clock in
    ``clock_cells`` (shared with the parent, which reads it to bound the oracle's time); the
    renders they compare are saved under ``renders_dir``
    (:func:`conformance.running.execution.execute`).
    """
    die_with_parent(parent_pid)
    with contextlib.suppress(OSError):
        os.setpgid(0, 0)            # a group of its own: killed whole, out of the terminal's Ctrl-C
    clock = OracleClock(clock_cells) if clock_cells is not None else OracleClock.local()
    served = ServedOracle(oracle_name, case_modules, clock, cache_folder)
    connection.send(("ready", served.ok, served.why))
    if not served.ok:
        return
    while True:
        request = connection.recv()
        if request is None:
            return
        key, module = request
        connection.send(served.run(key, module, images_dir, renders_dir))


class _OracleHandle:
    """What both handles on an oracle's cases hold: the oracle, where a case's images and
    renders go, the extra case modules, the oracle cache's folder (None: no cache)."""

    def __init__(self, oracle_name: str, images_dir: Path | None, case_modules=(),
                 renders_dir: Path | None = None, cache_folder: Path | None = None):
        self.oracle_name, self.images_dir = oracle_name, images_dir
        self.case_modules, self.renders_dir = tuple(case_modules), renders_dir
        self.cache_folder = cache_folder
        self.startup_s: float | None = None     # seconds the latest start took, until ready


class OracleWorker(_OracleHandle):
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
        self.clock = OracleClock.shared(multiprocessing.get_context("spawn"))
        process, self.connection = spawn(
            _serve_cases, self.oracle_name, str(self.images_dir) if self.images_dir else None,
            self.case_modules, os.getpid(), self.clock.cells,
            str(self.renders_dir) if self.renders_dir else None,
            str(self.cache_folder) if self.cache_folder else None)
        self.process = process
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

    def run(self, case: Case, timeout: float, measurement_timeout: float | None = None
            ) -> CaseResult:
        """Run ``case`` in the started worker; a timeout or a death is a record with a ``fault``.

        ``timeout`` bounds the time inside the oracle's calls, ``measurement_timeout`` (by
        default the same) the rest of the case, the harness's own measurement: each part is
        timed apart (:mod:`conformance.running.oracle_clock`), so a slow measurement is never
        charged to the oracle. A measurement out of time is a timeout whose ``fault`` is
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
        return case_record(case, Verdict(status, None, reason), None, seconds).updated(fault=fault)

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


class InProcessOracle(_OracleHandle):
    """An oracle's cases run in this process, with the records a :class:`OracleWorker` gives: for a
    run that is contained already (each mutant's run is a process of its own, killed whole
    past its limit), which then pays no worker start-up. A case out of time is stopped by an
    alarm after its oracle and measurement limits together (the alarm interrupts Python code
    only, so a call inside a renderer ends first); its oracle is then loaded again.
    """

    def __init__(self, *arguments, **options):
        super().__init__(*arguments, **options)
        self.served: ServedOracle | None = None

    @property
    def alive(self) -> bool:
        return self.served is not None

    def start(self) -> tuple[bool, str]:
        started = time.perf_counter()
        served = ServedOracle(self.oracle_name, self.case_modules, OracleClock.local(),
                         self.cache_folder)
        self.startup_s = round(time.perf_counter() - started, 3)
        self.served = served if served.ok else None
        return served.ok, served.why

    def run(self, case: Case, timeout: float, measurement_timeout: float | None = None
            ) -> CaseResult:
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
        return record.updated(fault=fault)

    def stop(self, politely: bool = True):
        self.served = None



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


def _render_scene(connection, name: str, scene: Scene, flat: tuple, parent_pid: int):
    """In the worker: the oracle's render of ``scene``, or why not, sent as (kind, value)."""
    die_with_parent(parent_pid)
    try:
        from conformance.judging.compare import rebuild_tree
        from oracles import NotSupported, get_oracle
        from oracles.base import SceneOracle
        scene = rebuild_tree(scene, flat)
        # A 3D oracle's name: the callers send only those (a 2D one fails at .render, below).
        oracle = cast(SceneOracle, get_oracle(name))
        ok, why = oracle.available()
        if not ok:
            connection.send(("unavailable", why))
            return
        try:
            connection.send(("ok", oracle.render(scene)))
        except NotSupported as exc:
            connection.send(("not-supported", str(exc)))
    except BaseException as exc:    # anything the renderer raises ends as one line
        connection.send(("error", f"render failed: {type(exc).__name__}: {exc}"))
    finally:
        connection.close()


def render(name: str, scene: Scene, timeout: float) -> tuple[str, Any]:
    """The oracle ``name``'s render of ``scene`` in a worker process, within ``timeout`` s.

    Returns ``("ok", RenderResult)``, or ``(kind, message)`` with kind one of "unavailable",
    "not-supported", "error" (an exception, a crash, or no result within the timeout). The
    tree is sent flat (:func:`conformance.judging.compare.flat_tree`: pickling a 10,000-deep tree
    would exceed pickle's recursion); the worker is killed when the time is up.
    """
    from conformance.judging.compare import flat_tree
    bare = dataclasses.replace(scene, root=Node("<root>"))
    worker, receiver = spawn(_render_scene, name, bare, flat_tree(scene), os.getpid())
    try:
        if not receiver.poll(timeout):
            return "error", f"no render within --timeout {timeout:g} s (the worker was stopped)"
        try:
            return receiver.recv()
        except (EOFError, OSError):
            worker.join(5)
            return "error", f"the worker crashed (exit status {worker.exitcode})"
        except Exception as exc:   # a result that cannot be unpickled
            return "error", f"unreadable result ({type(exc).__name__}: {exc})"
    finally:
        receiver.close()
        if worker.is_alive():
            worker.kill()
        worker.join(5)
