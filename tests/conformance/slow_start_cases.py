"""A case module that takes seconds to import in the runner's worker, as a heavy renderer does:
the worker's start-up must not be charged to the first case. Imported only by
tests/conformance/test_runner.py."""
from __future__ import annotations

import multiprocessing
import time

from conformance.judging.criteria import AtMost
from conformance.judging.measurement import Measurement
from conformance.registry import case

SCENE = "slow start"
IMPORT_S = 4.0                  # twice the test's per-case timeout

if multiprocessing.parent_process() is not None:      # in a worker, not in the test process
    time.sleep(IMPORT_S)


@case("MATH-04", scene=SCENE, oracle="skimage", metric="value", criterion=AtMost(1))
def answers_at_once(oracle):
    """Instant: only the start-up could make it time out."""
    return Measurement({"value": 0})
