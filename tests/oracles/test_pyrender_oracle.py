"""Pins of pyrender's conventions on this machine (docs/oracles.md), through the
adapter: if a pyrender or Mesa upgrade changes one, a test here says which."""
from __future__ import annotations

import dataclasses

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


def test_pyrender_numpy2_alias_and_cache_disabled(pyrender_oracle):
    import os
    assert np.infty == np.inf
    assert os.environ["MESA_SHADER_CACHE_DISABLE"] == "true"


def test_pyrender_orthographic_depth_conversion_literal():
    from oracles.pyrender_oracle import _affine_from_perspective_depth
    near, far = 1.0, 10.0
    z_ndc = np.array([-1.0, 0.0, 1.0])
    perspective = 2 * near * far / (far + near - z_ndc * (far - near))   # what pyrender returns
    ortho = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -2 / 9, -11 / 9], [0, 0, 0, 1]])
    np.testing.assert_allclose(_affine_from_perspective_depth(perspective, near, far, ortho),
                               [1.0, 5.5, 10.0])
    assert _affine_from_perspective_depth(np.zeros(2), near, far, ortho).tolist() == [0.0, 0.0]


# -------------------------------------------------------------------------------- the camera
S2 = 2 ** -0.5


@pytest.mark.parametrize("position, target, up, expected", [
    ((0, 0, 5), (0, 0, 0), (0, 1, 0),
     [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 5], [0, 0, 0, 1]]),
    ((3, 0, 0), (0, 0, 0), (0, 1, 0),          # looking along -X: the camera's right is -Z
     [[0, 0, 1, 3], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]]),
    ((0, 0, 5), (0, 0, 0), (0, -1, 0),         # up turned over: the image rolled 180 degrees
     [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, 1, 5], [0, 0, 0, 1]]),
    ((1, 2, 3), (1, 2, 0), (1, 1, 0),          # up need not be orthogonal nor unit
     [[S2, S2, 0, 1], [-S2, S2, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]),
    ((0, 4, 0), (0, 0, 0), (0, 0, -1),         # looking straight down, -Z is the screen's up
     [[1, 0, 0, 0], [0, 0, 1, 4], [0, -1, 0, 0], [0, 0, 0, 1]]),
])
def test_camera_pose_literal(position, target, up, expected):
    from oracles.pyrender_oracle import _camera_pose
    np.testing.assert_allclose(_camera_pose(position, target, up), expected, atol=1e-12)


def test_pyrender_up_vector_turns_the_image(pyrender_oracle):
    scene = _plane_scene(faces=((0, 1, 2),))            # the lower-right half of the quad
    upright = pyrender_oracle.render(scene).ids == 0
    scene.camera = dataclasses.replace(scene.camera, up=(0.0, -1.0, 0.0))
    rolled = pyrender_oracle.render(scene).ids == 0
    rows, cols = np.nonzero(upright)
    assert rows.mean() > 12 and cols.mean() > 16               # lower right seen upright
    rolled_rows, rolled_cols = np.nonzero(rolled)              # upper left seen upside down
    assert rolled_rows.mean() == pytest.approx(23 - rows.mean(), abs=0.5)
    assert rolled_cols.mean() == pytest.approx(31 - cols.mean(), abs=0.5)


# -------------------------------------------------------------------------------- the hierarchy
def test_local_matrix_steps_in_written_order_literal():
    from oracles.pyrender_oracle import local_matrix
    matrix = local_matrix([("translate", (1.0, 0.0, 0.0)), ("rotate_z", 90.0),
                           ("scale", (2.0, 1.0, 1.0))])
    # scale first: (1, 0, 0) -> (2, 0, 0); rotate: -> (0, 2, 0); translate: -> (1, 2, 0)
    np.testing.assert_allclose(matrix @ [1, 0, 0, 1], [1, 2, 0, 1], atol=1e-12)
    axis = local_matrix([("rotate", ((0.0, 0.0, 2.0), 90.0))])     # any length, CCW from the tip
    np.testing.assert_allclose(axis @ [1, 0, 0, 1], [0, 1, 0, 1], atol=1e-12)
    rows = local_matrix([("matrix", ((1, 0, 0, 7), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1)))])
    np.testing.assert_allclose(rows @ [0, 0, 0, 1], [7, 0, 0, 1])   # row-major, column vectors


def test_local_matrix_rotation_axis_of_any_length_without_warnings():
    import warnings

    from oracles.pyrender_oracle import local_matrix
    unit = local_matrix([("rotate", ((1.0, 0.0, 0.0), 30.0))])
    with warnings.catch_warnings():
        warnings.simplefilter("error")              # a RuntimeWarning fails the test
        for length in (1e-200, 1e-100, 3.0, 1e100):
            turned = local_matrix([("rotate", ((length, 0.0, 0.0), 30.0))])
            np.testing.assert_array_equal(turned, unit)     # bit for bit: the same axis


def test_pyrender_scale_outside_float32_not_supported_without_warnings(pyrender_oracle):
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tiny = _scene_with_nodes([{"name": "speck", "mesh": "box",
                                   "transform": [{"scale": 1e-300}]}])
        with pytest.raises(NotSupported, match=r"node 'speck': its local matrix has an entry "
                                               r"of 1e-300, outside float32's normal range"):
            pyrender_oracle.render(tiny)
        small = _scene_with_nodes([{"name": "speck", "mesh": "box",
                                    "transform": [{"scale": 1e-30}]}])
        assert (pyrender_oracle.render(small).ids == -1).all()    # float32 holds it: drawn


def _scene_with_nodes(nodes):
    document = {"image": {"width": 32, "height": 24},
                "camera": {"type": "perspective", "position": [0, 0, 8], "target": [0, 0, 0]},
                "meshes": {"box": {"primitive": "cube"}}, "nodes": nodes}
    return parse_scene(document)


@pytest.mark.parametrize("transform", [
    [{"scale": [2, 1, 1]}, {"rotate_z": 30}],            # the rotation acts first: a shear
    [{"matrix": [[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}],
    [{"scale": [-1, 1, 1]}],                             # a mirror: no rotation quaternion
])
def test_pyrender_sheared_local_matrix_not_supported(pyrender_oracle, transform):
    scene = _scene_with_nodes([{"name": "skewed", "mesh": "box", "transform": transform}])
    with pytest.raises(NotSupported, match="node 'skewed'"):
        pyrender_oracle.render(scene)


def test_pyrender_shear_along_a_path_is_drawn(pyrender_oracle):
    # the same world transform as the first case above, split over a parent and a child
    scene = _scene_with_nodes([{"name": "parent", "transform": [{"scale": [2, 1, 1]}]},
                               {"name": "child", "parent": "parent", "mesh": "box",
                                "transform": [{"rotate_z": 30}]}])
    assert (pyrender_oracle.render(scene).ids == 0).any()


def test_pyrender_dag_two_nodes_share_one_mesh_ids_depth_first(pyrender_oracle):
    from conformance.scenes import scene
    dag = scene("scene_dag")
    pyrender = pyrender_oracle._import()
    gl_scene, nodes, _ = pyrender_oracle._build(pyrender, dag)
    names = [node.name for _, node in nodes]
    assert [index for index, _ in nodes] == list(range(7))
    assert names == ["chassis", "bar", "wheel_near", "wheel_far", "bar", "wheel_near", "wheel_far"]
    gl = dict(nodes)
    assert gl[1] is not gl[4] and gl[1].mesh is gl[4].mesh      # two nodes, one mesh
    assert gl[2].mesh is gl[3].mesh is gl[5].mesh                # the wheel mesh, four times
    # pyrender multiplies along its own tree: the two bars differ only by their parents' poses
    assert not np.allclose(gl_scene.get_pose(gl[1]), gl_scene.get_pose(gl[4]))
    result = pyrender_oracle.render(dag)
    assert set(np.unique(result.ids)) == set(range(-1, 7))


# -------------------------------------------------------------------------------- oblique
def test_pyrender_oblique_depth_and_shift(pyrender_oracle):
    # camera at z = 4 looking at the origin: the picture plane is z = 0; the quad at z = 1 lies
    # 1 in front of it, so a cavalier projection to the right (direction 0) moves it 1 left.
    flat = pyrender_oracle.render(_plane_scene("orthographic"))
    scene = _plane_scene("oblique")
    scene.camera = dataclasses.replace(scene.camera, oblique_angle_deg=45.0,
                                       oblique_direction_deg=0.0)
    oblique = pyrender_oracle.render(scene)
    hit = oblique.ids == 0
    np.testing.assert_allclose(oblique.depth[hit], 3.0, rtol=1e-5)
    pixels_per_unit = 24 / (2 * 2.0)            # height / (2 ymag)
    shift = np.nonzero(hit)[1].mean() - np.nonzero(flat.ids == 0)[1].mean()
    assert shift == pytest.approx(-1.0 * pixels_per_unit, abs=0.5)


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


def _textured_scene(texture, uv=((0, 0), (1, 0), (1, 1), (0, 1))):
    """A quad x, y in [-1, 1] at z = 1, seen orthographically (ymag 1: 12 pixels a unit, so it
    covers columns 4..27 and every row of the 32 x 24 image), textured with ``texture``
    through ``uv`` at its corners."""
    return parse_scene({
        "image": {"width": 32, "height": 24, "background": [0.0, 0.0, 0.0]},
        "camera": {"type": "orthographic", "position": [0, 0, 4], "target": [0, 0, 0],
                   "near": 1.0, "far": 10.0, "ymag": 1.0},
        "materials": {"m": {"color": [1.0, 1.0, 1.0], "texture": texture}},
        "meshes": {"quad": {"primitive": "triangles",
                            "vertices": [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
                            "faces": [[0, 1, 2], [0, 2, 3]], "uv": [list(p) for p in uv]}},
        "nodes": [{"name": "quad", "mesh": "quad", "material": "m", "shading": "unlit"}]})


def test_pyrender_texture_v_points_up_and_odd_widths_keep_their_rows(pyrender_oracle):
    # a 3 x 2 image (3 texels: an RGB row of 9 bytes, not 4-byte aligned): top row red, green,
    # blue; bottom row white, black, grey. The quad spans columns 4..27 and rows 0..23, so the
    # texel (row i, column j) covers columns 4 + 8j .. 11 + 8j and rows 12 i .. 12 i + 11.
    image = {"checkerboard": {"size": [3, 2], "squares": [3, 2],
                              "colors": [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]}}
    result = pyrender_oracle.render(_textured_scene(dict(image, filter="nearest")))
    # checkerboard(3, 2, squares 3 x 2): top row colors[0], [1], [0]; bottom row [1], [0], [1]
    np.testing.assert_array_equal(result.color[5, [7, 15, 23]], [[1, 0, 0], [0, 0, 1], [1, 0, 0]])
    np.testing.assert_array_equal(result.color[18, [7, 15, 23]], [[0, 0, 1], [1, 0, 0], [0, 0, 1]])


def test_pyrender_texture_bilinear_blends_between_texel_centres(pyrender_oracle):
    # two texels, 0.2 and 0.6 grey (8-bit steps 51 and 153), clamped: along the quad's 24
    # columns u = (k + 0.5) / 24 and GL's linear filter gives 51 + 102 clip(2 u - 1/2, 0, 1);
    # llvmpipe's 8-bit fixed-point weights (1/256 of a texel) and the 8-bit output keep it
    # within 1.5 steps
    image = {"checkerboard": {"size": [2, 1], "squares": [2, 1],
                              "colors": [[0.2, 0.2, 0.2], [0.6, 0.6, 0.6]]}}
    result = pyrender_oracle.render(_textured_scene(dict(image, filter="bilinear", wrap="clamp")))
    row = result.color[12, 4:28, 0].astype(np.float64) * 255
    u = (np.arange(24) + 0.5) / 24
    np.testing.assert_allclose(row, 51 + 102 * np.clip(2 * u - 0.5, 0, 1), atol=1.5)
    np.testing.assert_allclose(row[[0, -1]], [51, 153], atol=1e-4)   # clamped ends: the texels


def test_pyrender_refuses_transparency_and_clip_regions(pyrender_oracle):
    from conformance.scenes import scene
    for name in ("gl_transparency", "gl_clip_rectangle"):
        with pytest.raises(NotSupported):
            pyrender_oracle.render(scene(name))


def test_pyrender_refuses_a_clip_region(pyrender_oracle):
    from conformance.scenes import scene
    with pytest.raises(NotSupported, match="clip"):
        pyrender_oracle.render(scene("gl_clip_convex"))


def test_worst_error_px_literal():
    from oracles.float32_reach import EPSILON, worst_error_px
    reach = 2.0 ** 20
    vertices = np.array([[-reach, -reach, 0], [reach, -reach, 0], [0, reach, 0]])
    eye = np.eye(4)
    error, where = worst_error_px([(eye, vertices, np.array([[0, 1, 2]]))], eye, eye, 1.0, 64, 48)
    assert (error, where) == (8 * EPSILON * reach * 32, 0)         # 8 eps T / w * 64 / 2
    beside = np.array([[5.0, 5.0, 0.0], [6.0, 5.0, 0.0], [5.0, 6.0, 0.0]])   # outside x <= w
    assert worst_error_px([(eye, beside, np.array([[0, 1, 2]]))], eye, eye, 1.0, 64, 48) \
        == (0.0, -1)


def _reaching(reach):
    """A 64 x 48 orthographic view (half-height 1) inside a triangle reaching ``reach``."""
    return parse_scene({
        "image": {"width": 64, "height": 48},
        "camera": {"type": "orthographic", "position": [0, 0, 3], "target": [0, 0, 0],
                   "ymag": 1.0, "near": 0.5, "far": 10.0},
        "meshes": {"big": {"primitive": "triangles", "faces": [[0, 1, 2]],
                           "vertices": [[-reach, -reach, 0], [reach, -reach, 0],
                                        [0, reach, 0]]}},
        "nodes": [{"name": "big", "mesh": "big", "shading": "unlit"}]})


def test_pyrender_float32_reach_not_supported(pyrender_oracle, monkeypatch):
    """The issue's triangle: past float32's reach pyrender is refused with its bound, and the
    refusal is needed: let through, pyrender draws 1,152 of the view's 3,072 pixels."""
    import oracles.float32_reach as reach
    with pytest.raises(NotSupported, match=r"node 'big' may be off by 1\.53e\+03 px, over "
                                           r"0\.00390625 px"):
        pyrender_oracle.render(_reaching(1e8))
    assert (pyrender_oracle.render(_reaching(100.0)).ids == 0).all()      # within reach
    monkeypatch.setattr(reach, "TOLERANCE_PX", np.inf)                   # the check removed
    assert (pyrender_oracle.render(_reaching(1e8)).ids == 0).sum() == 1152


def test_pyrender_compiles_each_program_once_per_renderer(pyrender_oracle):
    """pyrender's own program cache never hits on OSMesa (its key holds a context pointer
    object that equals no other): the adapter's cache gives the 72 nodes of many_small, in
    three passes, the few programs their shaders and defines need, and the render is the
    same at a second call."""
    from conformance.scenes import scene
    many = scene("many_small")
    first = pyrender_oracle.render(many)
    renderer = pyrender_oracle._renderers[(many.width, many.height)]
    programs = renderer._renderer._program_cache
    assert len(programs._by_shaders) <= 6
    assert len(programs._program_cache) == len(programs._by_shaders)
    second = pyrender_oracle.render(many)
    assert np.array_equal(first.color, second.color) and np.array_equal(first.ids, second.ids)


@pytest.mark.parametrize("translation", [(0.0, 0.0, 0.0), (1e-4, 0.0, 0.0), (3.0, -2.5, 1e20)])
def test_trs_node_translation_built_as_pyrender_decomposes_it(translation):
    """A translation's node is built from its translation (no decomposition): the node pyrender
    makes from the matrix, rotation, scale and matrix equal."""
    pyrender = pytest.importorskip("pyrender")
    from oracles.pyrender_oracle import _trs_node
    from reference_impl.scene.model import Node
    matrix = np.eye(4)
    matrix[:3, 3] = translation
    built = _trs_node(pyrender, Node("n", matrix), None)
    decomposed = pyrender.Node(name="n", matrix=matrix)
    for part in ("translation", "rotation", "scale", "matrix"):
        np.testing.assert_array_equal(getattr(built, part), getattr(decomposed, part), part)
    np.testing.assert_array_equal(built.matrix, matrix)
