"""HSR-09: the course's cost comparison, every point measured in one pytest-benchmark run.

Each hidden-surface algorithm's visibility stage on ``hsr_costs.random_triangles`` at 100,
2,500 and 60,000 polygons (128 x 128 pixels): ``ROUNDS[n]`` timed rounds (the fastest is the
point's time), which must end within ``POINT_BUDGET_S`` (else the point and the larger ones of
that algorithm are listed as not measured), then, where a call takes at most ``TRACE_LIMIT_S``,
one call under tracemalloc, whose peak is the point's memory. ``EXCLUDED`` points are not
attempted (the BSP tree at 60,000: past 300 s). Each result is checked against the
Z-buffer's (the same triangle at every pixel: the random depths never tie). At the end of
the module the points and the fitted growth exponents are written to ``$HSR_COSTS_JSON``,
which the report in that folder draws.

It takes minutes (about 3 to 6 on the shared 2-core machine, depending on its load; most of it
the painter at 60,000 polygons), so it runs only when ``HSR_COSTS_JSON`` is set::

    HSR_COSTS_JSON=reports/hsr_costs.json \
        python -m pytest tests/benchmarks/test_bench_hsr_costs.py -p no:cacheprovider

or ``python -m conformance.cli hsr-costs --out reports``, which does the same.
``tests/conformance/test_hsr_costs.py`` tests the plumbing on small sizes in every run.
"""
from __future__ import annotations

import os
import signal
import tracemalloc
from pathlib import Path

import pytest

from conformance.reporting import hsr_costs
from reference_impl.visibility.algorithms import compare_buffers
from reference_impl.visibility.zbuffer import zbuffer

# One worker gathers the module's measurements (save_costs) under pytest-xdist.
pytestmark = [pytest.mark.benchmark_suite, pytest.mark.xdist_group(__name__)]
POINTS = [(name, n) for n in hsr_costs.SIZES for name in hsr_costs.ALGORITHMS]
_measured: list[dict] = []
_skipped: list[dict] = []
_over_budget: set[str] = set()         # algorithms whose timed rounds ran past the budget


class _OverBudget(Exception):
    pass


def _alarm(signum, frame):
    raise _OverBudget


class budget:
    """Raise :class:`_OverBudget` in the block past ``seconds`` (SIGALRM: the main thread)."""

    def __init__(self, seconds: float):
        self.seconds = seconds

    def __enter__(self):
        self.previous = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, self.seconds)

    def __exit__(self, *exc):
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, self.previous)
        return False


def traced_call(function, args):
    """(result, peak traced bytes) of one call under tracemalloc."""
    tracemalloc.start()
    try:
        result = function(*args)
        return result, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.fixture(scope="module", autouse=True)
def save_costs(request):
    yield
    if _measured and not request.config.getoption("benchmark_disable", False):
        path = Path(os.environ.get("HSR_COSTS_JSON", hsr_costs.DEFAULT_PATH))
        data = hsr_costs.save(_measured, path, _skipped)
        print(f"\nHSR-09 data: {path}")
        for name, row in data["summary"].items():
            print(f"  {name:<18} time exponent {row['time_exponent']}  memory exponent "
                  f"{row['memory_exponent']}  seconds {row['seconds']}")


def _skip(algorithm: str, polygons: int, reason: str):
    _skipped.append({"algorithm": algorithm, "polygons": polygons, "reason": reason})
    pytest.skip(f"{algorithm} at {polygons} polygons: {reason}")


@pytest.mark.skipif(not os.environ.get("HSR_COSTS_JSON"),
                    reason="HSR-09 takes minutes: `conformance hsr-costs`, or set "
                           "HSR_COSTS_JSON=reports/hsr_costs.json")
@pytest.mark.parametrize("algorithm, polygons", POINTS,
                         ids=[f"{name}-{n}" for name, n in POINTS])
def test_bench_hsr_cost(benchmark, algorithm, polygons):
    if algorithm in _over_budget:
        _skip(algorithm, polygons, "over the budget at a smaller size")
    if (algorithm, polygons) in hsr_costs.EXCLUDED:
        _skip(algorithm, polygons, hsr_costs.EXCLUDED[algorithm, polygons])
    args = hsr_costs.random_triangles(polygons)
    stage = hsr_costs.stage(algorithm)
    benchmark.group = f"hsr-costs-{polygons}"
    benchmark.extra_info.update(algorithm=algorithm, polygons=polygons)
    try:
        with budget(hsr_costs.POINT_BUDGET_S):
            buffers = benchmark.pedantic(stage, args=args, rounds=hsr_costs.ROUNDS[polygons],
                                         iterations=1, warmup_rounds=0)   # numpy: no JIT
    except _OverBudget:
        _over_budget.add(algorithm)
        _skip(algorithm, polygons, f"the timed call ran past {hsr_costs.POINT_BUDGET_S} s")
    counts = compare_buffers(buffers, zbuffer(*args))
    assert counts["mismatch"] == 0, counts
    if benchmark.stats is None:          # --benchmark-disable: checked, not measured
        return
    # Peak memory in a call of its own: tracemalloc slows the Python-heavy algorithms (the
    # painter's lists, Warnock's stack) by 2 to 3 times, so it stays out of the timed rounds.
    peak = None
    if benchmark.stats.stats.min <= hsr_costs.TRACE_LIMIT_S:
        _, peak = traced_call(stage, args)
    else:
        _skipped.append({"algorithm": algorithm, "polygons": polygons,
                         "reason": f"memory not measured: a call takes more than "
                                   f"{hsr_costs.TRACE_LIMIT_S} s, 2 to 3 times more traced"})
    benchmark.extra_info["peak_bytes"] = peak
    stats = benchmark.stats.stats
    _measured.append({"algorithm": algorithm, "polygons": polygons, "seconds": stats.min,
                      "median_s": stats.median, "rounds": stats.rounds,
                      "peak_bytes": None if peak is None else int(peak)})
