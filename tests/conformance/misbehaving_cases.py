"""Cases that crash, hang or raise, to show that the runner survives them. Imported only by
tests/conformance/test_runner.py (in the test process and in the runner's workers).

The names set the order of the run (a crash, an exception, a hang, a pass): the exception
between the two worker faults keeps the circuit breaker closed, so that the last case shows the
run going on after a crash and a timeout."""
from __future__ import annotations

import os

import numpy as np

from conformance.judging.criteria import AtMost
from conformance.judging.measurement import Measurement
from conformance.registry import case

SCENE = "runner test"


@case("MATH-01", scene=SCENE, oracle="skimage", metric="value", criterion=AtMost(1),
      name="1_dies_like_a_segfault")
def dies_like_a_segfault(oracle):
    """The worker process exits abruptly, as a crashing native library would make it."""
    os._exit(139)


@case("MATH-01", scene=SCENE, oracle="skimage", metric="value", criterion=AtMost(1),
      name="3_hangs_forever")
def hangs_forever(oracle):
    """Never returns, inside the oracle: the runner must time it out and kill the worker."""
    from tests.conformance.runner_cases import stall_in_oracle
    stall_in_oracle(oracle, 3600)


@case("MATH-01", scene=SCENE, oracle="skimage", metric="value", criterion=AtMost(1),
      name="2_raises_an_error")
def raises_an_error(oracle):
    """An exception inside a case is that case's crash, with its cause."""
    return np.zeros(3)[7]


@case("MATH-01", scene=SCENE, oracle="skimage", metric="value", criterion=AtMost(1),
      name="4_passes_after_the_others")
def passes_after_the_others(oracle):
    """Runs after the crashes in a fresh worker, with an image for the report."""
    return Measurement({"value": 0.5}, images={"reference": np.ones((4, 4))})
