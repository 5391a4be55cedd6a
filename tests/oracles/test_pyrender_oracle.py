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


def test_pyrender_default_platform_prefers_osmesa(monkeypatch):
    import ctypes.util
    from oracles import pyrender_oracle
    monkeypatch.setattr(ctypes.util, "find_library", lambda name: None)
    assert pyrender_oracle.default_platform() == "egl"
    monkeypatch.setattr(ctypes.util, "find_library", lambda name: f"lib{name}.so")
    assert pyrender_oracle.default_platform() == "osmesa"


def test_pyrender_egl_platform_multisamples(pyrender_oracle, tmp_path):
    """The second platform, Mesa's EGL, renders into pyrender's hard-coded 4x MSAA framebuffer:
    the visible objects match OSMesa's, but depth comes from a sample position off the pixel
    centre (it differs by up to ~2 % on steep slopes, measured 0.0195 on the icosphere). This
    pins that fact: if it changes, the EGL platform could take the OSMesa thresholds. It runs
    in a process of its own, since PyOpenGL binds one platform per process."""
    import os
    import subprocess
    import sys
    from tests.conftest import ROOT
    script = ("import numpy as np\n"
              "from oracles.pyrender_oracle import PyrenderOracle\n"
              "from conformance.scenes import scene\n"
              "oracle = PyrenderOracle()\n"
              "ok, why = oracle.available()\n"
              "print(why)\n"
              "if ok:\n"
              "    r = oracle.render(scene('cube'))\n"
              f"    np.savez(r'{tmp_path / 'egl.npz'}', depth=r.depth, ids=r.ids)\n")
    env = dict(os.environ, PYOPENGL_PLATFORM="egl", MESA_SHADER_CACHE_DISABLE="true")
    completed = subprocess.run([sys.executable, "-c", script], cwd=ROOT, env=env,
                               capture_output=True, text=True, timeout=120)
    if not (tmp_path / "egl.npz").exists():
        pytest.skip(f"EGL not usable here: {completed.stdout.strip()} {completed.stderr[-300:]}")
    from conformance.scenes import scene
    egl, osmesa = np.load(tmp_path / "egl.npz"), pyrender_oracle.render(scene("cube"))
    np.testing.assert_array_equal(egl["ids"], osmesa.ids)
    both = np.isfinite(egl["depth"]) & np.isfinite(osmesa.depth)
    relative = np.abs(egl["depth"][both] - osmesa.depth[both]) / osmesa.depth[both]
    assert relative.max() > 1e-4           # not sampled at the pixel centre
    assert relative.max() < 0.02           # but the same surface
