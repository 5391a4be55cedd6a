"""Each 3D adapter's triangle ids (``RenderResult.triangle_ids``), read with its renderer's own
means, against the reference's: the same triangle at every pixel but those the geometry
explains (conformance.judging.pixel_classes), and the same covered pixels as the instance ids."""
from __future__ import annotations

import numpy as np
import pytest

from conformance import scene_renders, scenes
from conformance.judging import pixel_classes
from tests.conftest import shares_renders

# Instances of one mesh (scene_dag), a near-plane cut (near_plane: several rows a triangle),
# a fine mesh (icosphere), many small meshes, Gouraud shading (VTK's smoothed copy, GL's
# smooth arrays) and Phong (VTK) and an orthographic camera.
SCENES = ("scene_dag", "near_plane", "icosphere", "many_small", "lit_gouraud", "ortho_cubes",
          "gl_gouraud_perspective")


def _check(oracle, name: str):
    reference = scene_renders.reference_render(name)
    try:
        theirs = scene_renders.oracle_render(oracle, name)
    except Exception as exc:         # an adapter refusing a scene raises NotSupported
        from oracles import NotSupported
        if isinstance(exc, NotSupported):
            pytest.skip(f"{oracle.name} does not support {name}: {exc}")
        raise
    assert theirs.triangle_ids is not None, f"{oracle.name} gave no triangle ids for {name}"
    assert theirs.triangle_ids.dtype == np.int32 and theirs.triangle_ids.shape == theirs.ids.shape
    np.testing.assert_array_equal(theirs.triangle_ids >= 0, theirs.ids >= 0)
    faces = {i: len(scenes.scene(name).meshes[n].faces) for i, n in
             enumerate(_instance_meshes(scenes.scene(name)))}
    for instance, count in faces.items():
        shown = theirs.triangle_ids[theirs.ids == instance]
        assert shown.min(initial=0) >= 0 and shown.max(initial=0) < count
    classes = pixel_classes.classify(reference, theirs)
    assert classes.level == "triangle"
    counts = classes.counts()
    assert counts["pixels.unexplained"] == 0, counts
    # Most covered pixels show the same triangle on both sides: the ids are the faces' indices.
    both = (reference.ids >= 0) & (theirs.ids >= 0)
    assert (classes.same & both).sum() >= 0.99 * both.sum()


def _instance_meshes(scene):
    from reference_impl.scene.graph import instances
    return [i.mesh for i in instances(scene)]


@pytest.mark.parametrize("oracle, name", [
    pytest.param(oracle, n, id=f"{oracle}-{n}", marks=shares_renders(oracle, n))
    for oracle in ("pyrender", "vtk", "opengl", "mitsuba") for n in SCENES])
def test_render_triangle_ids(request, oracle, name):
    # The session's oracle fixture (conformance.pytest_plugin), skipping where it is missing.
    _check(request.getfixturevalue(f"{oracle}_oracle"), name)


@pytest.mark.parametrize("name", ["pyrender", "vtk", "opengl"])
def test_render_triangle_ids_left_out_on_request(name):
    from conformance.pytest_plugin import available_oracle
    adapter = type(available_oracle(name))(triangle_ids=False)
    result = adapter.render(scenes.scene("triangle"))
    full = scene_renders.oracle_render(available_oracle(name), "triangle")
    assert result.triangle_ids is None and full.triangle_ids is not None
    np.testing.assert_array_equal(result.ids, full.ids)
    np.testing.assert_array_equal(result.depth, full.depth)
