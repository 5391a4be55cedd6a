"""The executor: where cases, mutants and single renders run, with their faults contained.

One interface, :class:`Executor`, for everything the harness hands out to be computed: a
run's cases (:meth:`Executor.run_cases`), the mutation run's mutants
(:meth:`Executor.run_mutants`) and ``conformance compare``'s renders
(:meth:`Executor.render`). The case's timeout, the containment of a crash and the per-oracle
:class:`CircuitBreaker` are the executor's, in this one place; what to do with each result
(results.json, the SQLite store, the progress line) is the caller's, which receives the results
one at a time in its own thread.

:class:`LocalExecutor` is the back-end of this machine: each oracle's cases in a worker
process of that oracle's (:class:`conformance.running.workers.OracleWorker`), up to ``workers``
oracles' queues at once (:func:`conformance.running.scheduling.run_queues`), or in the calling
process for a run that is contained already (``in_process``); mutants ``jobs`` at a time, each
run by its own contained subprocess. :class:`conformance.running.dask_executor.DaskExecutor` is
the same interface on a Dask cluster.

Circuit breaker: an oracle whose worker times out or dies on :data:`CIRCUIT_BREAKER_AFTER`
cases in a row is marked unavailable for the rest of the run: its remaining cases are
``skipped`` with the reason (``"vtk: 2 consecutive timeouts; circuit open"``). A case that
raises is not a fault of the oracle (the worker answered): it is that case's crash and does
not count, nor does a measurement out of time (the harness's fault).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, NamedTuple, Protocol, TypeVar

from conformance.judging.statuses import SKIPPED
from conformance.judging.verdict import Verdict
from conformance.recording.results import CaseResult, as_case
from conformance.registry import Case
from conformance.running.execution import case_record
from conformance.running.workers import InProcessOracle, OracleWorker

# Each oracle's default limit on the time inside its calls in one case (--timeout overrides it
# for every oracle): ten times its slowest render of a suite scene (3D) or its slowest case (2D),
# rounded up to 10 s and at least 60 s; docs/oracles.md has the measured table. Ten times
# leaves room for a case that renders its scene several times (lit and unlit, a sweep) and for
# a loaded machine, which moved single renders by x3; the floor, for an oracle whose slowest
# render is under a second, keeps a first-use set-up (a JIT compile, a context) from being
# taken for a hang.
DEFAULT_TIMEOUTS = {"pyrender": 60.0, "vtk": 60.0, "opengl": 60.0, "mitsuba": 60.0,
                    "skimage": 60.0, "shapely": 60.0, "trimesh": 60.0}
# An oracle without a measured default, and the limit on a case's own measurement (the
# reference's render, the comparison: the harness's work, not the oracle's), which has no
# per-oracle measure: 300 s, which no case of the suite's full runs ever reached, whole case
# included.
DEFAULT_TIMEOUT_S = 300.0
# Worker faults (timeouts, worker deaths) in a row that open an oracle's circuit. Full runs on
# this machine (six of 164 to 363 cases) had no worker fault at all, so one fault is already
# exceptional and a second on the next, different case points at the oracle (a hung driver, a
# lost context) rather than at a case. One would give up a whole oracle for one pathological
# case; two bounds what a dead oracle costs at two timeouts (10 minutes at the default) instead
# of one timeout a case (hours); three would cost half as much again with nothing gained.
CIRCUIT_BREAKER_AFTER = 2

Task = TypeVar("Task")
Outcome = TypeVar("Outcome")


class CaseOutcome(NamedTuple):
    """What the executor hands back for one case."""

    record: CaseResult
    """The case's record (:func:`conformance.running.execution.case_record`)."""
    oracle: dict | None = None
    """What the oracle's start-up learned, when this case's start learned it."""
    opened: str | None = None
    """Why the oracle's circuit opened, when this record opened it."""


class Executor(Protocol):
    """Runs what the harness hands out; results reach the caller one at a time, in its thread."""

    oracles: dict[str, dict]
    """Each oracle's availability as its first start found it (available, reason, startup_s)."""

    def run_cases(self, cases: Sequence[Case], on_outcome: Callable[[Case, CaseOutcome], None],
                  *, kept: Mapping[str, CaseResult] | None = None,
                  stop: Callable[[dict], bool] = lambda record: False,
                  on_start: Callable[[Case], None] | None = None) -> None:
        """Run ``cases`` (each oracle's in :func:`conformance.running.scheduling.case_order`) and
        call ``on_outcome(case, outcome)`` as each ends. ``kept`` records (by key) are handed back
        as they are, in their place, and count for the circuit breaker as if run; once
        ``stop(record)`` is true no further case starts."""

    def run_mutants(self, mutants: Sequence[Task], run_one: Callable[[Task], Outcome],
                    on_outcome: Callable[[Task, Outcome], None], *,
                    on_start: Callable[[Task], None] | None = None,
                    lost: Callable[[Task, str], Outcome] | None = None) -> None:
        """``run_one(mutant)`` for every mutant (each contains its own run; a back-end that
        runs elsewhere needs ``run_one`` picklable), the outcomes handed to ``on_outcome`` in
        the order of ``mutants``; ``on_start(mutant)`` as each is handed out. Where the
        back-end lost a mutant's run (its machine died too often), ``lost(mutant, reason)``
        is its outcome."""

    def render(self, oracle: str, scene, timeout: float) -> tuple[str, Any]:
        """``oracle``'s render of ``scene`` within ``timeout`` s, or why not
        (:func:`conformance.running.workers.render`)."""

    def close(self) -> None:
        """Stop every worker."""

    def __enter__(self) -> Executor: ...

    def __exit__(self, *exc_info) -> None: ...


class LocalExecutor:
    """The executor of this machine: worker processes, one per oracle, and a thread pool.

    ``images_dir`` and ``renders_dir`` receive the cases' images and the renders they compared;
    ``cache_folder`` is the oracle cache (None: no cache); ``timeout`` bounds each case's time
    inside its oracle's calls and, apart, its measurement (None: :func:`default_timeout` and
    :data:`DEFAULT_TIMEOUT_S`). ``workers`` oracles' queues run at once, ``jobs`` mutants.
    """

    def __init__(self, *, workers: int = 1, jobs: int = 1, in_process: bool = False,
                 images_dir: Path | None = None, renders_dir: Path | None = None,
                 cache_folder: Path | None = None, case_modules: Sequence[str] = (),
                 timeout: float | None = None):
        if in_process and workers > 1:
            raise ValueError("an in-process run runs one oracle's queue at a time")
        self.workers, self.jobs = workers, jobs
        self.timeout = None if timeout is None else check_timeout(timeout)
        self._kind = InProcessOracle if in_process else OracleWorker
        self._handle_options = dict(images_dir=images_dir, case_modules=tuple(case_modules),
                                    renders_dir=renders_dir, cache_folder=cache_folder)
        self._handles: dict[str, OracleWorker | InProcessOracle] = {}
        self.breaker = CircuitBreaker()
        self.oracles: dict[str, dict] = {}

    def run_cases(self, cases, on_outcome, *, kept=None, stop=lambda record: False,
                  on_start=None) -> None:
        from conformance.running.scheduling import run_queues
        kept = kept or {}
        for name in sorted({case.oracle for case in cases}):
            if name not in self._handles:
                self._handles[name] = self._kind(name, **self._handle_options)

        def run_case(case):          # in the case's oracle queue, which alone uses its worker
            if case.key in kept:
                return kept[case.key], None
            return self._run_case(case)

        def handled(case, outcome):  # in the caller's thread, one at a time
            record, learned = outcome
            on_outcome(case, CaseOutcome(record, learned, self.breaker.observe(record)))
        run_queues(cases, run_case, self.workers, handled, on_start=on_start,
                   stop=lambda outcome: stop(outcome[0]))

    def _run_case(self, case: Case) -> tuple[CaseResult, dict | None]:
        """One case's record, skipped (circuit open, oracle unavailable) or run in its worker,
        and the oracle's availability when this case's start of its worker learned it.

        The worker is started (or restarted after a fault) before the case's clock starts.
        """
        name, handle = case.oracle, self._handles[case.oracle]
        if self.breaker.is_open(name):
            return case_record(case, Verdict(SKIPPED, None, self.breaker.open[name])), None
        known = self.oracles.get(name)
        if known is not None and not known["available"]:
            return case_record(case, Verdict(SKIPPED, None, known["reason"])), None
        learned = None
        if not handle.alive:
            ok, why = handle.start()
            if known is None:
                known = {"available": ok, "reason": why, "startup_s": handle.startup_s}
            elif not ok:
                known = {**known, "available": False, "reason": f"restart after a fault: {why}"}
            learned = self.oracles[name] = known
            if not ok:
                return case_record(case, Verdict(SKIPPED, None, known["reason"])), dict(known)
        timeout = self.timeout or default_timeout(name)
        record = handle.run(case, timeout, self.timeout or DEFAULT_TIMEOUT_S)
        return record, None if learned is None else dict(learned)

    def run_mutants(self, mutants, run_one, on_outcome, *, on_start=None, lost=None) -> None:
        def started(mutant):
            if on_start is not None:
                on_start(mutant)
            return run_one(mutant)
        with ThreadPoolExecutor(max(1, self.jobs)) as pool:
            futures = [pool.submit(started, mutant) for mutant in mutants]
            for mutant, future in zip(mutants, futures):
                on_outcome(mutant, future.result())

    def render(self, oracle: str, scene, timeout: float) -> tuple[str, Any]:
        from conformance.running.workers import render
        return render(oracle, scene, timeout)

    def close(self) -> None:
        for handle in self._handles.values():
            handle.stop()

    def __enter__(self) -> LocalExecutor:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()


class CircuitBreaker:
    """Counts each oracle's worker faults in a row; ``after`` of them open its circuit.

    >>> from conformance.recording.results import CaseResult
    >>> def timed_out(oracle, fault="timeout"):
    ...     return CaseResult(key="k", status="timeout", oracle=oracle, fault=fault)
    >>> breaker = CircuitBreaker(2)
    >>> breaker.observe(timed_out("vtk")) is None
    True
    >>> breaker.observe(timed_out("vtk"))
    'vtk: 2 consecutive timeouts; circuit open'
    >>> breaker.observe(timed_out("pyrender", "crash")), breaker.is_open("pyrender")
    (None, False)
    """

    def __init__(self, after: int = CIRCUIT_BREAKER_AFTER):
        self.after = after
        self.open: dict[str, str] = {}          # oracle -> why its circuit is open
        self._streak: dict[str, list[str]] = {}

    def is_open(self, oracle: str) -> bool:
        return oracle in self.open

    def observe(self, record: CaseResult | dict) -> str | None:
        """Count one case's record (:class:`conformance.recording.results.CaseResult`, or its
        JSON); return the reason when it opens its oracle's circuit."""
        record = as_case(record)
        oracle, fault = str(record.oracle), record.fault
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
