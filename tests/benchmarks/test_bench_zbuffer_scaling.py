"""HSR-07 speed against size: the reference Z-buffer (depth + ids + flat shading, the whole
``render``) next to pyrender and VTK rendering the same scene, in the same run.

Two series on the icosphere scene (its camera, lights and clay material), the mesh and the image
built in code:

- triangles: icospheres of 1,280 to 1,310,720 faces (subdivisions 3 to 8) at 512 x 512;
- pixels: the 20,480-face icosphere at 512, 1024 and 2048 pixels square.

Each point is a benchmark group ``zbuffer-scaling-<faces>-<size>``; the reference's ratios to
each oracle (median and min of the rounds, < 1: the reference is faster) are saved in its
``extra_info["ratios"]`` by ``conftest.py``, with the point's ``faces`` and ``pixels`` for the
report's curves. Timings on a shared 2-core machine are too noisy to assert: no test does.

The two largest points (1.3M faces, 2048 px) take tens of seconds with their rounds; they are
marked ``benchmark_large`` and run only with ``BENCHMARK_LARGE=1``::

    BENCHMARK_LARGE=1 python -m pytest tests/benchmarks/test_bench_zbuffer_scaling.py \\
        -m benchmark_suite -p no:cacheprovider

Under ``--benchmark-disable`` (the test suite) each runs once, as a smoke test of the series.
"""
from __future__ import annotations

import dataclasses
import functools
import os

import pytest

from conformance.scenes import scene
from reference_impl.pipeline import render
from reference_impl.scene import primitives
from reference_impl.scene.model import Mesh

pytestmark = pytest.mark.benchmark_suite
LARGE = pytest.mark.skipif(not os.environ.get("BENCHMARK_LARGE"),
                           reason="a large point: set BENCHMARK_LARGE=1 to run it")

# (subdivisions, image size, rounds): fewer rounds where one takes seconds.
POINTS = [
    pytest.param(3, 512, 7, id="1k-512"),
    pytest.param(5, 512, 7, id="20k-512"),
    pytest.param(6, 512, 5, id="80k-512"),
    pytest.param(7, 512, 3, id="330k-512"),
    pytest.param(8, 512, 3, id="1.3M-512", marks=[pytest.mark.benchmark_large, LARGE]),
    pytest.param(5, 1024, 3, id="20k-1024"),
    pytest.param(5, 2048, 3, id="20k-2048", marks=[pytest.mark.benchmark_large, LARGE]),
]
SIDES = ["reference", "oracle:pyrender", "oracle:vtk"]


@functools.lru_cache(maxsize=2)
def sphere_scene(subdivisions: int, size: int):
    """The icosphere scene with an icosphere of ``subdivisions`` in a ``size``-square image."""
    vertices, faces = primitives.icosphere(subdivisions, 1.0)
    return dataclasses.replace(scene("icosphere"), width=size, height=size,
                               meshes={"sphere": Mesh("sphere", vertices, faces)})


def _renderer(side: str):
    if side == "reference":
        return render
    from conformance.pytest_plugin import available_oracle
    # Colour, depth and ids, as the reference's render: no triangle pass (the reference makes
    # its triangle ids only when they are read; the pass costs pyrender 1.9 times its render).
    return type(available_oracle(side.split(":", 1)[1]))(triangle_ids=False).render


@pytest.mark.parametrize("side", SIDES)
@pytest.mark.parametrize("subdivisions, size, rounds", POINTS)
def test_bench_zbuffer_scaling(benchmark, subdivisions, size, rounds, side):
    subject = sphere_scene(subdivisions, size)
    draw = _renderer(side)
    faces = len(subject.meshes["sphere"].faces)
    benchmark.group = f"zbuffer-scaling-{faces}-{size}"
    series = (["triangles"] if size == 512 else []) + (["pixels"] if subdivisions == 5 else [])
    benchmark.extra_info.update(side=side, faces=faces, pixels=size * size, series=series)
    result = benchmark.pedantic(draw, args=(subject,), rounds=rounds, iterations=1,
                                warmup_rounds=1)
    # The sphere fills about half of the frame (a check that each side drew it, not a timing).
    covered = (result.ids == 0).mean()
    assert result.ids.shape == (size, size) and 0.4 < covered < 0.6
