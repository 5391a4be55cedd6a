"""FILL-05 speed: the reference scan-line fill of a seeded random 64-vertex concave polygon in a
1024x1024 image, next to skimage.draw.polygon on the same polygon, in the same run."""
from __future__ import annotations

import numpy as np
import pytest

from reference_impl.raster.scanline_fill import polygon

pytestmark = pytest.mark.benchmark_suite
GROUP = "scanline-fill"
SHAPE = (1024, 1024)
SEED = 64


def concave_polygon(seed: int = SEED, vertices: int = 64):
    """A star-shaped polygon: jittered sorted angles, radii 30-100 % of 480 px around the centre."""
    rng = np.random.default_rng(seed)
    angles = (np.arange(vertices) + rng.uniform(0, 0.9, vertices)) * (2 * np.pi / vertices)
    radii = 480 * rng.uniform(0.3, 1.0, vertices)
    return 512 + radii * np.sin(angles), 512 + radii * np.cos(angles)


def test_bench_reference_scanline_fill(benchmark):
    rows, cols = concave_polygon()
    benchmark.group, benchmark.extra_info["side"] = GROUP, "reference"
    rr, cc = benchmark.pedantic(polygon, args=(rows, cols, SHAPE), rounds=20, iterations=1,
                                warmup_rounds=2)
    assert rr.size > 100_000


def test_bench_skimage_polygon(benchmark, skimage_oracle):
    rows, cols = concave_polygon()
    benchmark.group, benchmark.extra_info["side"] = GROUP, "oracle:skimage"
    rr, cc = benchmark.pedantic(skimage_oracle.polygon, args=(rows, cols, SHAPE), rounds=5,
                                iterations=1, warmup_rounds=1)
    assert rr.size > 100_000
