"""The executor (conformance.running.executor, conformance.running.workers) apart from a run: the
circuit breaker over kept records, the order of the mutants' outcomes, a render or a command past
its time. Its faults inside a run (crash, hang, the two clocks, in-process) are tested through
``run_all`` in test_runner.py."""
from __future__ import annotations

import sys
import threading
import time
from pathlib import Path

import pytest

from conformance.judging.verdict import Verdict
from conformance.registry import all_cases, import_case_modules
from conformance.running.execution import case_record
from conformance.running.executor import CIRCUIT_BREAKER_AFTER, LocalExecutor
from conformance.running.workers import run_command
from conformance.scenes import scene

RUNNER_CASES = "tests.conformance.runner_cases"


def _hanging_cases():
    import_case_modules([RUNNER_CASES])
    from tests.conformance.runner_cases import HANGING
    return [c for c in all_cases() if c.scene == HANGING and c.oracle == "skimage"]


def test_local_executor_kept_faults_open_the_circuit_without_a_worker(tmp_path):
    """Kept records count for the breaker as if run: after CIRCUIT_BREAKER_AFTER kept timeouts,
    the next case is skipped with the circuit's reason, and no worker is started for it."""
    cases = _hanging_cases()
    kept = {}
    for case in cases[:CIRCUIT_BREAKER_AFTER]:
        record = case_record(case, Verdict("timeout", None, "kept from an earlier run"))
        kept[case.key] = record.updated(fault="timeout")
    outcomes = []
    with LocalExecutor(images_dir=tmp_path, case_modules=[RUNNER_CASES]) as executor:
        executor.run_cases(cases[:CIRCUIT_BREAKER_AFTER + 1],
                           lambda case, outcome: outcomes.append(outcome), kept=kept)
        assert executor.oracles == {}           # nothing was started
    assert [o.record for o in outcomes[:-1]] == list(kept.values())
    assert outcomes[CIRCUIT_BREAKER_AFTER - 1].opened == \
        f"skimage: {CIRCUIT_BREAKER_AFTER} consecutive timeouts; circuit open"
    last = outcomes[-1].record
    assert (last.status, last.reason) == ("skipped", outcomes[-2].opened)


def test_local_executor_run_mutants_hands_outcomes_in_order():
    """``jobs`` mutants run at once; their outcomes come back in the mutants' order, the first
    (the slowest) included."""
    running, most, lock = [0], [0], threading.Lock()

    def run_one(seconds):
        with lock:
            running[0] += 1
            most[0] = max(most[0], running[0])
        time.sleep(seconds)
        with lock:
            running[0] -= 1
        return seconds
    handed = []
    LocalExecutor(jobs=2).run_mutants([0.3, 0.0, 0.1], run_one,
                                      lambda mutant, outcome: handed.append(outcome))
    assert handed == [0.3, 0.0, 0.1]
    assert most[0] == 2


def test_local_executor_refuses_parallel_in_process_queues():
    with pytest.raises(ValueError, match="one oracle's queue at a time"):
        LocalExecutor(workers=2, in_process=True)


def test_local_executor_render_out_of_time_is_an_error_line():
    kind, message = LocalExecutor().render("pyrender", scene("cube"), timeout=0.01)
    assert (kind, message) == ("error", "no render within --timeout 0.01 s (the worker was "
                                        "stopped)")


def test_run_command_past_its_time_is_false():
    started = time.monotonic()
    assert not run_command([sys.executable, "-c", "import time; time.sleep(30)"],
                           cwd=Path.cwd(), environment={}, timeout=0.5)
    assert time.monotonic() - started < 10
