"""The render times a run records beside its verdicts: the reference's and each oracle's, per
scene, as benchmark rounds of the SQLite history (``conformance.recording.store``), so that the main
job tracks speed with no benchmark run of its own.

Each oracle's worker renders a scene with the reference and with its oracle once, timed where
the geometry cases make the renders: a scene's reference rounds are the four 3D workers' (four
rounds a commit, for the rank test of ``conformance.reporting.trends``), each oracle's one. Where
the oracle cache answered (``conformance.running.oracle_cache``), the oracle's time is the one
measured when the answer was computed: the renderer's own time at the version and on the platform
that the cache's key holds fixed.
"""
from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from typing import Any

from conformance.recording.results import CaseResult, as_case


def timed(call: Callable[[], Any], oracle=None) -> tuple[Any, float | None]:
    """``call()``'s result and its seconds; for an ``oracle`` seen through the cache, the
    seconds its answer took when it was computed (None if its entry does not say).

    >>> timed(lambda: "render")[0]
    'render'
    """
    started = time.perf_counter()
    result = call()
    measured = time.perf_counter() - started
    if oracle is not None and hasattr(oracle, "last_seconds"):
        return result, oracle.last_seconds
    return result, measured


def render_rounds(cases: Iterable[CaseResult | dict]) -> dict[tuple[str, str], list[float]]:
    """The benchmark rounds of a run's records (:class:`CaseResult`, or their JSON):
    ``("render SCENE", side)`` -> seconds, side
    ``reference`` (every oracle worker's round of the scene) or ``oracle:NAME``, from the
    ``render_seconds`` of the records' details (the same in every case of a scene and oracle).

    >>> rounds = render_rounds([{"key": "k", "status": "pass", "scene": "cube", "oracle": "vtk",
    ...     "details": {"render_seconds": {"reference": 0.02, "oracle": 0.1}}}])
    >>> rounds[("render cube", "reference")], rounds[("render cube", "oracle:vtk")]
    ([0.02], [0.1])
    """
    rounds: dict[tuple[str, str], list[float]] = {}
    seen = set()
    for record in map(as_case, cases):
        timing = (record.details or {}).get("render_seconds")
        key = (record.scene, record.oracle)
        if not isinstance(timing, dict) or key in seen:
            continue
        seen.add(key)
        group = f"render {record.scene}"
        for side, seconds in (("reference", timing.get("reference")),
                              (f"oracle:{record.oracle}", timing.get("oracle"))):
            if isinstance(seconds, (int, float)) and seconds > 0:
                rounds.setdefault((group, side), []).append(float(seconds))
    return rounds
