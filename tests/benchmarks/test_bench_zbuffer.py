"""HSR-07 speed: the reference Z-buffer (depth + ids + flat shading) of the icosphere scene at
512x512, next to pyrender rendering the same scene (colour + depth + ids, no triangle ids), in
the same run."""
from __future__ import annotations

import pytest

from conformance.scenes import scene
from reference_impl.pipeline import render

pytestmark = pytest.mark.benchmark_suite
GROUP = "zbuffer-icosphere-512"


def test_bench_reference_zbuffer_icosphere(benchmark):
    icosphere = scene("icosphere")
    benchmark.group, benchmark.extra_info["side"] = GROUP, "reference"
    result = benchmark.pedantic(render, args=(icosphere,), rounds=15, iterations=1,
                                warmup_rounds=2)
    assert result.ids.max() == 0 and (result.ids == 0).sum() > 100_000


def test_bench_pyrender_icosphere(benchmark, pyrender_oracle):
    icosphere = scene("icosphere")
    benchmark.group, benchmark.extra_info["side"] = GROUP, "oracle:pyrender"
    # Colour, depth and ids, as the reference's render: no triangle pass (the reference makes
    # its triangle ids only when they are read).
    oracle = type(pyrender_oracle)(triangle_ids=False)
    result = benchmark.pedantic(oracle.render, args=(icosphere,), rounds=15,
                                iterations=1, warmup_rounds=2)
    assert (result.ids == 0).sum() > 100_000 and result.triangle_ids is None
