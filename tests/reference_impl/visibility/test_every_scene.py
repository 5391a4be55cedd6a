"""Every hidden-surface algorithm on every suite scene, against the Z-buffer.

The conformance run judges the algorithms on a few cheap scenes only (``cases/hsr_chapter``:
each takes 2 to 15 s on the icosphere or many_small); here every scene of ``scenes/`` is
rendered with each complete algorithm in the pipeline's visibility stage. The triangle shown at
each pixel must be the Z-buffer's, except where two triangles are at the same depth
(``algorithms.DEPTH_TIE``, the only rule; the scan-line Z-buffer not even there), and wherever
it is, depth and ids are the Z-buffer's to the bit: the Z-buffer's agreement with pyrender and
VTK on the same scenes (HSR-07's cases) then carries over to every algorithm.

A scene with a clip region (CLIP-06: gl_clip_*) is compared without it: the region is a mask
the Z-buffer checks per fragment (``rasterize(..., mask=)``), not a visibility question, and the
other algorithms take no mask.

On the scenes of EXACT, made to exercise the algorithms' hard cases (interpenetrating and
cyclically overlapping faces, a deep quadtree, a scene graph, orthographic cubes), there is not
even a tie: every algorithm's ids and depths are the Z-buffer's to the bit at every pixel. Run it
alone: ``python -m pytest tests/reference_impl/visibility/test_every_scene.py -q``.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conformance.scenes import scene as suite_scene
from conformance.scenes import suite
from reference_impl.visibility.algorithms import against_zbuffer

COMPLETE = ("painter", "bsp", "bsp_front_to_back", "warnock", "watkins", "scanline_zbuffer")
EXACT = ("interpenetrating", "cyclic_overlap", "ortho_cubes", "warnock_deep", "scene_graph")


@pytest.mark.timeout(300)
@pytest.mark.parametrize("name", suite())
def test_against_zbuffer_every_suite_scene(name):
    scene = dataclasses.replace(suite_scene(name), clip_region=None)
    rows = against_zbuffer(scene, ("zbuffer",) + COMPLETE)
    reference = rows["zbuffer"]["result"]
    for algorithm in COMPLETE:
        row = rows[algorithm]
        assert row["coverage"] == 0 and row["unexplained"] == 0, (algorithm, row)
        if algorithm == "scanline_zbuffer" or name in EXACT:
            assert row["mismatch"] == 0, (algorithm, row)
        if row["mismatch"] == 0:
            np.testing.assert_array_equal(row["result"].ids, reference.ids, err_msg=algorithm)
            np.testing.assert_array_equal(row["result"].depth, reference.depth,
                                          err_msg=algorithm)
