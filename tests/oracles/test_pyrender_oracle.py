"""Pins of pyrender's conventions on this machine (DESIGN.md, "Oracle facts"), through the
adapter: if a pyrender or Mesa upgrade changes one, a test here says which."""
from __future__ import annotations

import numpy as np
import pytest

from oracles.base import NotSupported
from reference_impl.scene.loader import parse_scene


def _plane_scene(camera_type="perspective", faces=((0, 1, 2), (0, 2, 3)), color=(0.2, 0.4, 0.6)):
    camera = {"type": camera_type, "position": [0, 0, 4], "target": [0, 0, 0], "near": 1.0,
              "far": 10.0, "yfov_deg": 60.0, "ymag": 2.0}
    return parse_scene({
        "image": {"width": 32, "height": 24, "background": [0.0, 0.0, 0.0]},
        "camera": camera, "materials": {"m": {"color": list(color)}},
        "meshes": {"quad": {"primitive": "triangles",
                            "vertices": [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
                            "faces": [list(f) for f in faces]}},
        "nodes": [{"name": "quad", "mesh": "quad", "material": "m", "shading": "flat"}]})


@pytest.mark.parametrize("camera_type", ["perspective", "orthographic"])
def test_pyrender_depth_is_positive_eye_z_and_inf_background(pyrender_oracle, camera_type):
    result = pyrender_oracle.render(_plane_scene(camera_type))
    hit = result.ids == 0
    assert hit.any() and (~hit).any()
    np.testing.assert_allclose(result.depth[hit], 3.0, rtol=1e-5)   # plane z = 1, eye at z = 4
    assert np.isinf(result.depth[~hit]).all()


def test_pyrender_flat_colour_is_unlit_base_colour_in_8_bits(pyrender_oracle):
    result = pyrender_oracle.render(_plane_scene(color=(0.2, 0.4, 0.6)))
    colour = result.color[result.ids == 0]
    expected = np.round(np.array([0.2, 0.4, 0.6]) * 255) / 255
    np.testing.assert_allclose(colour, np.broadcast_to(expected, colour.shape), atol=1e-7)
    assert result.color.dtype == np.float32


def test_pyrender_back_faces_are_culled(pyrender_oracle):
    result = pyrender_oracle.render(_plane_scene(faces=((0, 2, 1), (0, 3, 2))))
    assert (result.ids == -1).all()


def test_pyrender_seg_ids_per_instance(pyrender_oracle):
    from conformance.scenes import scene
    result = pyrender_oracle.render(scene("scene_graph"))
    assert set(np.unique(result.ids)) == {-1, 0, 1, 2, 3}


def test_pyrender_has_no_oblique_camera(pyrender_oracle):
    with pytest.raises(NotSupported, match="oblique"):
        pyrender_oracle.render(_plane_scene("oblique"))


def test_pyrender_numpy2_alias_and_cache_disabled(pyrender_oracle):
    import os
    assert np.infty == np.inf
    assert os.environ["MESA_SHADER_CACHE_DISABLE"] == "true"


def test_pyrender_orthographic_depth_conversion_literal():
    from oracles.pyrender_oracle import _orthographic_depth
    near, far = 1.0, 10.0
    z_ndc = np.array([-1.0, 0.0, 1.0])
    perspective = 2 * near * far / (far + near - z_ndc * (far - near))   # what pyrender returns
    np.testing.assert_allclose(_orthographic_depth(perspective, near, far), [1.0, 5.5, 10.0])
    assert _orthographic_depth(np.zeros(2), near, far).tolist() == [0.0, 0.0]


def test_pyrender_unavailable_says_why(monkeypatch):
    from oracles.pyrender_oracle import PyrenderOracle
    oracle = PyrenderOracle()

    def broken():
        raise ImportError("no module named pyrender")
    monkeypatch.setattr(oracle, "_import", broken)
    ok, why = oracle.available()
    assert not ok and "ImportError: no module named pyrender" in why
