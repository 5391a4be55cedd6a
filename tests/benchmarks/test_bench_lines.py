"""LINE-02 speed: the vectorised batch Bresenham (``line``) on 100,000 random segments in a
512 x 512 range, next to a Python loop of ``skimage.draw.line`` over the same segments."""
from __future__ import annotations

import numpy as np
import pytest

from reference_impl.raster.lines import line

pytestmark = pytest.mark.benchmark_suite
GROUP = "bresenham-batch-100k"
SEED = 2024


def _segments() -> np.ndarray:
    return np.random.default_rng(SEED).integers(0, 512, (100_000, 4))


def test_bench_reference_lines_batch(benchmark):
    segments = _segments()
    benchmark.group, benchmark.extra_info["side"] = GROUP, "reference"
    benchmark.extra_info["seed"] = SEED
    rr, cc, index = benchmark.pedantic(line, args=(segments,), rounds=3, iterations=1,
                                       warmup_rounds=1)
    assert index[-1] == len(segments) - 1 and rr.size == cc.size > 10 * len(segments)


def test_bench_skimage_line_loop(benchmark):
    draw = pytest.importorskip("skimage.draw")
    rows = _segments().tolist()
    benchmark.group, benchmark.extra_info["side"] = GROUP, "oracle:skimage"
    benchmark.extra_info["seed"] = SEED

    def loop():
        return [draw.line(r0, c0, r1, c1) for r0, c0, r1, c1 in rows]
    drawn = benchmark.pedantic(loop, rounds=3, iterations=1, warmup_rounds=1)
    assert len(drawn) == len(rows)
