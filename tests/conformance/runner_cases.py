"""Cases for the runner's fault tests: a steady run to kill and resume, an oracle that hangs on
every case. Imported only by tests/conformance/test_runner.py (in the test process, in the
runner's workers, and through ``conformance run --case-module``); each group has an algorithm
ID of its own among the skimage cases, so ``--oracle skimage --algorithm ID`` selects it alone.
"""
from __future__ import annotations

import os
import time

import numpy as np

from conformance.judging.criteria import AtLeast, AtMost
from conformance.judging.measurement import Measurement
from conformance.registry import case
from conformance.running.executor import CIRCUIT_BREAKER_AFTER
from oracles.base import NotSupported

STEADY = "steady run"              # MATH-02 on skimage: deterministic, 0.3 s a case
STEADY_CASES = 8
STEP_S = 0.3                       # long enough to kill a run between two cases
HANGING = "oracle that hangs"      # MATH-03: every skimage case hangs, the shapely ones pass
HANGING_CASES = 6
SPLIT = "oracle time apart"        # MATH-06: the oracle's time and the measurement's, each timed
SPLIT_S = 1.2                      # each part: 0.6 of the 2 s timeout the test gives


# A file whose existence case steady_2 waits for (at most HOLD_S), where the environment names
# one: a test then knows the run is still going while it tries a second run into its folder.
HOLD = "RUNNER_CASES_HOLD"
HOLD_S = 120.0


def steady(oracle, i: int):
    """A value, an infinite PSNR (strict JSON's null and note) and an image, all from ``i``;
    one case is refused and one raises, so that every kind of record is resumed."""
    time.sleep(STEP_S)
    if i == 2 and os.environ.get(HOLD):
        waited = time.monotonic()
        while not os.path.exists(os.environ[HOLD]) and time.monotonic() - waited < HOLD_S:
            time.sleep(0.02)
    if i == 3:
        raise NotSupported("case 3 is refused, as an oracle refuses an input")
    if i == 5:
        raise ZeroDivisionError("case 5 raises")
    return Measurement({"value": i / 10, "color.psnr": float("inf")},
                       rules={"ties": i}, details={"seed": i},
                       images={"reference": np.full((4, 4), i / 10)})


for _i in range(STEADY_CASES):
    case("MATH-02", scene=STEADY, oracle="skimage", metric="value", criterion=AtMost(1),
         expect={"color.psnr": AtLeast(40)}, name=f"steady_{_i}", params={"i": _i})(steady)


def stall_in_oracle(oracle, seconds: float):
    """Sleep inside a call into ``oracle``, as a renderer whose driver is stuck: the adapter
    gets a ``stall`` method, called through the worker's timed view of the oracle
    (conformance.running.oracle_clock.TimedOracle), so the time is the oracle's."""
    adapter = getattr(oracle, "_oracle", oracle)
    adapter.stall = time.sleep
    oracle.stall(seconds)


def hangs(oracle, i: int):
    """Never returns, as an oracle whose driver is stuck."""
    stall_in_oracle(oracle, 3600)


def answers(oracle, i: int):
    """Another oracle's cases in the same run: the breaker is the hanging oracle's alone."""
    return Measurement({"value": i})


for _i in range(HANGING_CASES):
    case("MATH-03", scene=HANGING, oracle="skimage", metric="value", criterion=AtMost(1),
         name=f"hangs_{_i}", params={"i": _i})(hangs)
for _i in range(2):
    case("MATH-03", scene=HANGING, oracle="shapely", metric="value", criterion=AtMost(1),
         name=f"answers_{_i}", params={"i": _i})(answers)


def slow_on_both_sides(oracle):
    """0.6 of the timeout in the oracle and 0.6 in the measurement: more than the timeout in
    all, within it on each side, so it passes."""
    stall_in_oracle(oracle, SPLIT_S)
    time.sleep(SPLIT_S)
    return Measurement({"value": 0})


def slow_measurement(oracle):
    """A quick oracle and a measurement that never ends: the harness's timeout, not the
    oracle's."""
    stall_in_oracle(oracle, 0.01)
    time.sleep(3600)


case("MATH-06", scene=SPLIT, oracle="skimage", metric="value", criterion=AtMost(1),
     name="a_slow_on_both_sides")(slow_on_both_sides)
# As many in a row as would open the circuit if the runner charged them to the oracle.
for _i in range(CIRCUIT_BREAKER_AFTER):
    case("MATH-06", scene=SPLIT, oracle="skimage", metric="value", criterion=AtMost(1),
         name=f"b_slow_measurement_{_i}")(slow_measurement)
case("MATH-06", scene=SPLIT, oracle="skimage", metric="value", criterion=AtMost(1),
     name="c_after_the_slow_measurements")(slow_on_both_sides)
