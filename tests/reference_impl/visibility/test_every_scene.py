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

A visibility stage is a function of its arguments (the screen triangles, their 1/w and z/w, the
image size), and what is compared here is what it returns. Scenes that differ in their lights,
materials or textures only give every stage the same arguments: the test of each of SAME_INPUT
checks that its scene does give the same arguments as the scene it names, whose test compares
the algorithms (a scene whose geometry changes fails it, and must be compared again).
"""
from __future__ import annotations

import dataclasses
import hashlib

import numpy as np
import pytest

from conformance.scenes import scene as suite_scene
from conformance.scenes import suite
from reference_impl.pipeline import render
from reference_impl.visibility.algorithms import against_zbuffer
from reference_impl.visibility.zbuffer import zbuffer

COMPLETE = ("painter", "bsp", "bsp_front_to_back", "warnock", "watkins", "scanline_zbuffer")
EXACT = ("interpenetrating", "cyclic_overlap", "ortho_cubes", "warnock_deep", "scene_graph")
# Scene -> the scene whose visibility-stage arguments it shares (lights, materials, clip regions
# or textures apart), compared in its place.
SAME_INPUT = {"gl_blinn_phong_local": "gl_blinn_phong_infinite",
              "gl_clip_rectangle": "gl_clip_convex", "gl_flat_directional": "gl_clip_convex",
              "gl_texture_nearest": "gl_texture_bilinear", "lit_phong": "lit_gouraud"}


def _scene(name):
    return dataclasses.replace(suite_scene(name), clip_region=None)


def _stage_input(name) -> str:
    """A digest of every call of the visibility stage in the scene's render: the arguments each
    algorithm of COMPLETE is given (the Z-buffer's buffers carry the render on)."""
    digest = hashlib.sha256()

    def recording(screen, inv_w, depth_over_w, width, height):
        for value in (screen, inv_w, depth_over_w, width, height):
            array = np.ascontiguousarray(value)
            digest.update(f"{array.dtype.str}{array.shape}".encode())
            digest.update(array.tobytes())
        return zbuffer(screen, inv_w, depth_over_w, width, height)
    render(_scene(name), rasterize=recording)
    return digest.hexdigest()


def test_against_zbuffer_same_input_names_compared_scenes_told_apart():
    """SAME_INPUT names suite scenes, each compared one not itself left out; the digest of two
    scenes of different geometry differs."""
    assert set(SAME_INPUT) | set(SAME_INPUT.values()) <= set(suite())
    assert not set(SAME_INPUT) & set(SAME_INPUT.values())
    assert _stage_input("gl_blinn_phong_infinite") != _stage_input("gl_clip_convex")


@pytest.mark.timeout(300)
@pytest.mark.parametrize("name", suite())
def test_against_zbuffer_every_suite_scene(name):
    if name in SAME_INPUT:      # compared in the test of the scene it names
        assert _stage_input(name) == _stage_input(SAME_INPUT[name]), SAME_INPUT[name]
        return
    scene = _scene(name)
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
