"""Cases for the scale-out tests (tests/conformance/test_scheduling.py): a serial run of them is
compared with the same cases run as shards, two oracles' queues at a time, and merged. Instant
and deterministic, so that the comparison costs the workers' start-ups alone; two oracles
(skimage and shapely, whose workers start quickest), each with enough cases for every shard to
hold both; every kind of record the merge must carry over: values, an infinite PSNR (strict
JSON's null and note), rules, details, images, a pass, a fail and a refusal. Imported only by
that test (in the test process and in the runner's workers).
"""
from __future__ import annotations

import time

import numpy as np

from conformance.judging.criteria import AtLeast, AtMost
from conformance.judging.measurement import Measurement
from conformance.registry import case
from oracles.base import NotSupported

SCENE = "scale-out"
CASES = {"skimage": 5, "shapely": 4}
STEP_S = 0.05                   # a case's time: long enough for the two queues to interleave


def measured(oracle, i: int):
    """Everything from ``i``: case 3 is refused, case 4's value is past its bound."""
    time.sleep(STEP_S)
    if i == 3:
        raise NotSupported("case 3 is refused, as an oracle refuses an input")
    return Measurement({"value": i / 10, "color.psnr": float("inf")},
                       rules={"ties": i}, details={"seed": i},
                       images={"reference": np.full((4, 4), i / 10)})


for _oracle, _count in CASES.items():
    for _i in range(_count):
        case("MATH-01" if _oracle == "skimage" else "LINE-01", scene=SCENE, oracle=_oracle,
             metric="value", criterion=AtMost(0.35), expect={"color.psnr": AtLeast(40)},
             name=f"scale_out_{_i}", params={"i": _i})(measured)
