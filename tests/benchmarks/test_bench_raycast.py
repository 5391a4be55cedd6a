"""HSR-08 speed: the reference's ray casting (numpy, in the pipeline in the Z-buffer's place, the
pixel grid as acceleration structure) of the icosphere scene at 512x512, next to Mitsuba tracing
one ray per pixel centre (``scene.ray_intersect_preliminary``, llvm_ad_rgb where it works), in
the same run. Three groups: the whole framebuffer (scene built, rays cast, ids and depth out),
the rays alone (scenes built once), and world-space rays through the reference's BVH on a
sixteenth of the pixels. Under ``--benchmark-disable`` each runs once (about 7 s in all)."""
from __future__ import annotations

import numpy as np
import pytest

from conformance.scenes import scene
from reference_impl.pipeline import render
from reference_impl.visibility.raycast import raycast

pytestmark = pytest.mark.benchmark_suite
GROUP = "raycast-icosphere-512"
ROUNDS = 3      # the reference takes seconds a frame on this 2-core machine


def test_bench_reference_raycast_icosphere(benchmark):
    icosphere = scene("icosphere")
    benchmark.group, benchmark.extra_info["side"] = GROUP, "reference"
    result = benchmark.pedantic(render, args=(icosphere,), kwargs={"rasterize": raycast},
                                rounds=ROUNDS, iterations=1, warmup_rounds=0)   # numpy: no JIT
    assert result.ids.max() == 0 and (result.ids == 0).sum() > 100_000


def test_bench_mitsuba_ray_intersect_icosphere(benchmark, mitsuba_oracle):
    icosphere = scene("icosphere")
    benchmark.group, benchmark.extra_info["side"] = GROUP, "oracle:mitsuba"
    result = benchmark.pedantic(mitsuba_oracle.render, args=(icosphere,), rounds=ROUNDS,
                                iterations=1, warmup_rounds=1)
    assert (result.ids == 0).sum() > 100_000


def test_bench_mitsuba_rays_only_icosphere(benchmark, mitsuba_oracle):
    from oracles.mitsuba_oracle import pixel_centres
    icosphere = scene("icosphere")
    mi_scene, to_id = mitsuba_oracle.load(icosphere)
    centres = pixel_centres(icosphere.width, icosphere.height)
    benchmark.group, benchmark.extra_info["side"] = GROUP + "-rays-only", "oracle:mitsuba"
    hits = benchmark.pedantic(mitsuba_oracle.trace, args=(icosphere, centres, mi_scene, to_id),
                              rounds=ROUNDS, iterations=1, warmup_rounds=1)
    assert (hits.ids == 0).sum() > 100_000


def test_bench_reference_rays_only_icosphere(benchmark):
    """The pipeline's ray casting alone (``raycast`` on the screen triangles the pipeline gives
    it: the same pixel-centre rays), next to Mitsuba's trace of the scene built once."""
    icosphere = scene("icosphere")
    captured = {}

    def capture(*args, **kwargs):
        captured["args"] = args
        return raycast(*args, **kwargs)
    render(icosphere, rasterize=capture)
    benchmark.group, benchmark.extra_info["side"] = GROUP + "-rays-only", "reference"
    buffers = benchmark.pedantic(raycast, args=captured["args"], rounds=ROUNDS, iterations=1,
                                 warmup_rounds=0)
    assert np.count_nonzero(buffers.triangle >= 0) > 100_000


# World-space rays through the BVH (the lighting, halo and antialiasing checks' rays) at every
# fourth pixel centre of every fourth row: 16,384 rays (the BVH takes about 1.3 s for them here;
# all 262,144 would take a minute).
WORLD_STRIDE = 4


def _world_positions(icosphere):
    from conformance.judging.mitsuba_checks import pixel_centres
    centres = pixel_centres(icosphere.width, icosphere.height).reshape(icosphere.height,
                                                                        icosphere.width, 2)
    return centres[::WORLD_STRIDE, ::WORLD_STRIDE].reshape(-1, 2)


def test_bench_reference_world_rays_icosphere(benchmark):
    from conformance.judging.mitsuba_checks import world_geometry
    from reference_impl.pipeline import camera_matrices
    from reference_impl.visibility.raycast import build_bvh, camera_rays, nearest_hits
    icosphere = scene("icosphere")
    camera_from_world, ndc_from_camera = camera_matrices(icosphere.camera, icosphere.width,
                                                         icosphere.height)
    origins, directions, far = camera_rays(camera_from_world, ndc_from_camera,
                                           _world_positions(icosphere), icosphere.width,
                                           icosphere.height)
    corners, _, _ = world_geometry(icosphere)
    bvh = build_bvh(corners)
    benchmark.group, benchmark.extra_info["side"] = GROUP + "-world-rays", "reference"
    hits = benchmark.pedantic(nearest_hits, args=(origins, directions, corners, 0.0, far, "back",
                                                  bvh), rounds=2, iterations=1,
                              warmup_rounds=0)
    assert np.count_nonzero(hits.triangle >= 0) > 6_000


def test_bench_mitsuba_world_rays_icosphere(benchmark, mitsuba_oracle):
    icosphere = scene("icosphere")
    mi_scene, to_id = mitsuba_oracle.load(icosphere)
    benchmark.group, benchmark.extra_info["side"] = GROUP + "-world-rays", "oracle:mitsuba"
    hits = benchmark.pedantic(mitsuba_oracle.trace, args=(icosphere, _world_positions(icosphere),
                                                          mi_scene, to_id),
                              rounds=ROUNDS, iterations=1, warmup_rounds=1)
    assert (hits.ids == 0).sum() > 6_000
