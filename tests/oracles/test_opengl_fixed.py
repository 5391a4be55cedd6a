"""Pins of OpenGL's fixed-function conventions on this machine (Mesa llvmpipe), through the adapter.

Each test sets up the smallest scene that shows one convention and compares GL's pixel with the
value written out by hand from GL's equations (not from the reference), in 8-bit steps: GL
rounds each colour to the nearest of 256 steps, so a pixel is within half a step plus float32
noise of the exact value, ``STEP``.
"""
from __future__ import annotations

import numpy as np
import pytest

from oracles.base import NotSupported
from reference_impl.scene.loader import parse_scene

STEP = 0.51 / 255
WIDTH, HEIGHT = 32, 24
CENTRE = (HEIGHT // 2, WIDTH // 2)


@pytest.fixture(scope="module")
def gl_oracle():
    from conformance.pytest_plugin import available_oracle
    return available_oracle("opengl")


def _scene(lights=(), material=None, camera=None, shading="flat", vertices=None, faces=None,
           uv=None, nodes=None, meshes=None, materials=None, background=(0.0, 0.0, 0.0)):
    """A 2x2 quad on z = 0 seen from z = 4 (60 degrees), or the given nodes and meshes."""
    quad = {"primitive": "triangles",
            "vertices": vertices or [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]],
            "faces": faces or [[0, 1, 2], [0, 2, 3]]}
    if uv is not None:
        quad["uv"] = uv
    return parse_scene({
        "image": {"width": WIDTH, "height": HEIGHT, "background": list(background)},
        "camera": camera or {"type": "perspective", "position": [0, 0, 4], "target": [0, 0, 0],
                             "near": 1.0, "far": 10.0, "yfov_deg": 60.0},
        "lights": list(lights),
        "materials": materials or {"m": material or {"color": [0.2, 0.4, 0.6]}},
        "meshes": meshes or {"quad": quad},
        "nodes": nodes or [{"name": "quad", "mesh": "quad", "material": "m",
                            "shading": shading}]})


def _steps(value):
    return np.round(np.asarray(value, float) * 255) / 255


# ---------------------------------------------------------------------------- context, buffers
def test_opengl_available_names_platform_and_compatibility_profile(gl_oracle):
    ok, why = gl_oracle.available()
    assert ok and "Compatibility Profile" in why and ("osmesa" in why or "egl" in why)


def test_opengl_colour_is_8_bit_rounded_to_nearest(gl_oracle):
    # unlit colours 100.4/255 and 100.6/255 come out as steps 100 and 101
    for level, expected in ((100.4, 100), (100.6, 101), (51.0, 51)):
        c = level / 255
        result = gl_oracle.render(_scene(material={"color": [c, c, c]}, shading="unlit"))
        np.testing.assert_allclose(result.color[CENTRE] * 255, expected, atol=1e-4)
    assert result.color.dtype == np.float32


def test_opengl_depth_is_positive_eye_z_and_ids_minus_one_outside(gl_oracle):
    for camera_type in ("perspective", "orthographic"):
        camera = {"type": camera_type, "position": [0, 0, 4], "target": [0, 0, 0], "near": 1.0,
                  "far": 10.0, "yfov_deg": 60.0, "ymag": 2.0}
        result = gl_oracle.render(_scene(camera=camera, shading="unlit",
                                         vertices=[[-1, -1, 1], [1, -1, 1], [1, 1, 1],
                                                   [-1, 1, 1]]))
        hit = result.ids == 0
        assert hit.any() and (~hit).any()
        # plane z = 1, eye at z = 4; 24-bit window depth limits the precision
        np.testing.assert_allclose(result.depth[hit], 3.0, rtol=2e-5)
        assert np.isinf(result.depth[~hit]).all() and (result.ids[~hit] == -1).all()


def test_opengl_linear_depth_literal():
    from types import SimpleNamespace

    from oracles.opengl_fixed import _linear_depth
    z = np.array([0.0, 1.0 - 1e-7, 1.0])
    perspective = _linear_depth(z, SimpleNamespace(type="perspective", near=1.0, far=10.0))
    assert perspective[0] == 1.0 and np.isinf(perspective[2]) and perspective[1] > 9.99
    parallel = _linear_depth(np.array([0.5]), SimpleNamespace(type="orthographic", near=1.0,
                                                               far=10.0))
    assert parallel.tolist() == [5.5]


def test_opengl_back_faces_are_culled(gl_oracle):
    result = gl_oracle.render(_scene(faces=[[0, 2, 1], [0, 3, 2]], shading="unlit"))
    assert (result.ids == -1).all()


def test_opengl_look_at_fallback_equals_glu(gl_oracle):
    from OpenGL import GL, GLU

    from oracles.opengl_fixed import _look_at_matrix
    gl_oracle._gl()
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glLoadIdentity()
    GLU.gluLookAt(1.0, 2.0, 3.0, 0.0, 0.5, -1.0, 0.0, 1.0, 0.2)
    glu = np.array(GL.glGetDoublev(GL.GL_MODELVIEW_MATRIX)).reshape(4, 4).T
    # Mesa keeps its matrix stacks in float32
    np.testing.assert_allclose(_look_at_matrix((1, 2, 3), (0, 0.5, -1), (0, 1, 0.2)), glu,
                               atol=1e-6)


def test_opengl_deep_hierarchy_beyond_the_matrix_stack(gl_oracle):
    # 40 nested nodes each moving by 0.01 (GL's modelview stack holds 32): the leaf sits at 0.4
    nodes = [{"name": "n0", "transform": [{"translate": [0.01, 0, 0]}]}]
    nodes += [{"name": f"n{i}", "parent": f"n{i - 1}", "transform": [{"translate": [0.01, 0, 0]}]}
              for i in range(1, 40)]
    nodes.append({"name": "leaf", "parent": "n39", "mesh": "quad", "material": "m",
                  "shading": "unlit"})
    nodes.append({"name": "after", "mesh": "quad", "material": "m", "shading": "unlit",
                  "transform": [{"translate": [0, 0, -1]}]})
    deep = gl_oracle.render(_scene(nodes=nodes))
    moved = gl_oracle.render(_scene(nodes=[
        {"name": "leaf", "mesh": "quad", "material": "m", "shading": "unlit",
         "transform": [{"translate": [0.4, 0, 0]}]},
        {"name": "after", "mesh": "quad", "material": "m", "shading": "unlit",
         "transform": [{"translate": [0, 0, -1]}]}]))
    np.testing.assert_array_equal(deep.ids, moved.ids)     # and the stack came back intact


@pytest.mark.parametrize("steps, expected", [
    # [A, B] is A @ B: B acts first. Translate then rotate: the point is rotated, then moved.
    ((("translate", (1.0, 2.0, 3.0)), ("rotate_z", 90.0)),
     [[0, -1, 0, 1], [1, 0, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]),
    ((("rotate_z", 90.0), ("translate", (1.0, 2.0, 3.0))),
     [[0, -1, 0, -2], [1, 0, 0, 1], [0, 0, 1, 3], [0, 0, 0, 1]]),
    ((("scale", (2.0, 3.0, 4.0)), ("rotate_x", 90.0)),
     [[2, 0, 0, 0], [0, 0, -3, 0], [0, 4, 0, 0], [0, 0, 0, 1]]),
    ((("rotate_y", 90.0),), [[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]]),
    # an axis of any length, counter-clockwise seen from its tip
    ((("rotate", ((0.0, 0.0, 5.0), 90.0)),), [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0],
                                               [0, 0, 0, 1]]),
    # a matrix step is row-major with column vectors: its translation is the last column
    ((("matrix", ((1.0, 0.5, 0.0, 7.0), (0.0, 1.0, 0.0, 8.0), (0.0, 0.0, 1.0, 9.0),
                  (0.0, 0.0, 0.0, 1.0))),),
     [[1, 0.5, 0, 7], [0, 1, 0, 8], [0, 0, 1, 9], [0, 0, 0, 1]]),
])
def test_apply_steps_builds_the_modelview_with_gl_calls(gl_oracle, steps, expected):
    from OpenGL import GL

    from oracles.opengl_fixed import _apply_steps
    from reference_impl.scene.model import Node
    gl_oracle._gl()
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glLoadIdentity()
    _apply_steps(GL, Node("n", steps=steps))
    modelview = np.array(GL.glGetDoublev(GL.GL_MODELVIEW_MATRIX)).reshape(4, 4).T
    np.testing.assert_allclose(modelview, expected, atol=1e-6)    # float32 matrix stack


def test_opengl_hierarchy_follows_the_steps_not_the_reference_matrix(gl_oracle):
    # the node's steps move the quad 0.5 right; its parent_from_node (the reference's matrix)
    # is set to the identity: GL must draw the quad where the steps put it. At z = 0 the view
    # is 2 * 4 tan(30 deg) = 4.6188 high and 6.1584 wide over 32 columns: x in [-0.5, 1.5]
    # covers the columns whose centre lies in [13.402, 23.791], 13 to 23.
    scene = _scene(shading="unlit", nodes=[
        {"name": "quad", "mesh": "quad", "material": "m", "shading": "unlit",
         "transform": [{"translate": [0.5, 0, 0]}]}])
    scene.root.children[0].parent_from_node = np.eye(4)
    result = gl_oracle.render(scene)
    columns = np.flatnonzero((result.ids == 0).any(axis=0))
    assert columns.tolist() == list(range(13, 24))


def test_opengl_hierarchy_ids_depth_first_in_file_order_with_a_shared_subtree(gl_oracle):
    # group g (two quads side by side) instanced under "up" and "down"; then a lone quad.
    # ids: up/g/a 0, up/g/b 1, down/g/a 2, down/g/b 3, lone 4; a small quad is 0.2 wide.
    small = {"primitive": "triangles",
             "vertices": [[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0]],
             "faces": [[0, 1, 2], [0, 2, 3]]}
    nodes = [{"name": "up", "transform": [{"translate": [0, 0.6, 0]}]},
             {"name": "g", "parent": "up"},
             {"name": "a", "parent": "g", "mesh": "q", "material": "m", "shading": "unlit",
              "transform": [{"translate": [-0.6, 0, 0]}]},
             {"name": "b", "parent": "g", "mesh": "q", "material": "m", "shading": "unlit",
              "transform": [{"translate": [0.6, 0, 0]}]},
             {"name": "down", "transform": [{"translate": [0, -0.6, 0]}], "instance": "g"},
             {"name": "lone", "mesh": "q", "material": "m", "shading": "unlit"}]
    result = gl_oracle.render(_scene(nodes=nodes, meshes={"q": small}))
    # world x = -0.6, 0, 0.6 -> columns 12.9, 16, 19.1; world y = 0.6, 0, -0.6 -> rows 8.9, 12, 15.1
    centres = {(12, 8): 0, (19, 8): 1, (12, 15): 2, (19, 15): 3, (16, 12): 4}
    assert {k: int(result.ids[k[1], k[0]]) for k in centres} == centres
    assert sorted(np.unique(result.ids).tolist()) == [-1, 0, 1, 2, 3, 4]


# ---------------------------------------------------------------------------- lighting
def test_opengl_lambert_directional_is_exact(gl_oracle):
    # I = pd Il C cos(theta), theta = 60 degrees: 0.9 * 0.5 * (0.2, 0.4, 0.6)
    light = {"type": "directional", "direction": [-np.sin(np.pi / 3), 0, -0.5]}
    result = gl_oracle.render(_scene([light], {"color": [0.2, 0.4, 0.6], "ambient": 0.0,
                                               "diffuse": 0.9}))
    np.testing.assert_allclose(result.color[CENTRE], _steps(0.45 * np.array([0.2, 0.4, 0.6])),
                               atol=1e-6)


def test_opengl_global_ambient_replaces_gl_default(gl_oracle):
    # GL's default GL_LIGHT_MODEL_AMBIENT is 0.2 grey; the scene's ambient lights replace it
    dark = gl_oracle.render(_scene([], {"color": [1, 1, 1], "ambient": 1.0}))
    assert dark.color[CENTRE].tolist() == [0, 0, 0]
    lit = gl_oracle.render(_scene([{"type": "ambient", "intensity": 0.4}],
                                  {"color": [1.0, 0.5, 0.25], "ambient": 0.5}))
    np.testing.assert_allclose(lit.color[CENTRE], _steps([0.2, 0.1, 0.05]), atol=STEP)


def test_opengl_emission_without_light(gl_oracle):
    result = gl_oracle.render(_scene([], {"color": [1, 1, 1], "emission": [0.1, 0.2, 0.3]}))
    np.testing.assert_allclose(result.color[CENTRE], [0.1, 0.2, 0.3], atol=STEP)


def test_opengl_specular_is_blinn_half_vector(gl_oracle):
    # infinite viewer V = +z, light from 40 degrees: N.H = cos(20), R.V = cos(40)
    theta = np.radians(40)
    light = {"type": "directional", "direction": [-np.sin(theta), 0, -np.cos(theta)]}
    material = {"color": [1, 1, 1], "ambient": 0.0, "diffuse": 0.0, "specular": 0.8,
                "shininess": 10.0, "specular_model": "blinn-phong"}
    camera = {"type": "perspective", "position": [0, 0, 4], "target": [0, 0, 0], "near": 1.0,
              "far": 10.0, "yfov_deg": 60.0, "viewer": "infinite"}
    result = gl_oracle.render(_scene([light], material, camera=camera))
    blinn = 0.8 * np.cos(theta / 2) ** 10
    np.testing.assert_allclose(result.color[CENTRE], [blinn] * 3, atol=STEP)
    assert abs(result.color[CENTRE][0] - 0.8 * np.cos(theta) ** 10) > 0.2


def test_opengl_local_viewer_looks_from_the_eye(gl_oracle):
    # flat: lit once at the centroid of the triangle; V from there to the eye at (0, 0, 4)
    light = {"type": "directional", "direction": [0, 0, -1]}
    material = {"color": [1, 1, 1], "ambient": 0.0, "diffuse": 0.0, "specular": 1.0,
                "shininess": 50.0, "specular_model": "blinn-phong"}
    vertices = [[1, -1, 0], [3, -1, 0], [3, 1, 0]]
    scene = _scene([light], material, vertices=vertices, faces=[[0, 1, 2]])
    centroid = np.mean(vertices, axis=0)
    to_eye = np.array([0, 0, 4]) - centroid
    half = to_eye / np.linalg.norm(to_eye) + [0, 0, 1]
    expected = (half[2] / np.linalg.norm(half)) ** 50
    result = gl_oracle.render(scene)
    lit = result.color[result.ids == 0][:, 0]
    np.testing.assert_allclose(lit, expected, atol=STEP)


def test_opengl_attenuation_is_one_over_quadratic_unclamped(gl_oracle):
    # flat: lit at the centroid (0, -1/3, 0) of the lower triangle, light 2 above it
    # Fd = 1 / (0.25 + 0.5 * 2 + 0.125 * 4) = 1 / 1.75; and k0 = 0.5 alone doubles the light
    centroid = [1 / 3, -1 / 3, 0]
    material = {"color": [1, 1, 1], "ambient": 0.0, "diffuse": 0.3}
    for terms, factor in (([0.25, 0.5, 0.125], 1 / 1.75), ([0.5, 0.0, 0.0], 2.0)):
        light = {"type": "point", "position": [centroid[0], centroid[1], 2.0],
                 "attenuation": terms}
        result = gl_oracle.render(_scene([light], material, faces=[[0, 1, 2]]))
        np.testing.assert_allclose(result.color[result.ids == 0], 0.3 * factor, atol=STEP)


def test_opengl_spot_cutoff_and_exponent(gl_oracle):
    # the spot above the centroid looks 30 degrees off it: cos(30)^exponent inside a 40-degree
    # cone, nothing with a 25-degree one
    centroid = np.array([1 / 3, -1 / 3, 0])
    alpha = np.radians(30)
    base = {"type": "spot", "position": [*(centroid[:2]), 1.0],
            "direction": [np.sin(alpha), 0, -np.cos(alpha)]}
    material = {"color": [1, 1, 1], "ambient": 0.0, "diffuse": 0.5}
    for cutoff, exponent, expected in ((40, 2.0, 0.5 * np.cos(alpha) ** 2),
                                       (40, 3.0, 0.5 * np.cos(alpha) ** 3),
                                       (25, 2.0, 0.0)):
        light = dict(base, cutoff_deg=cutoff, exponent=exponent)
        result = gl_oracle.render(_scene([light], material, faces=[[0, 1, 2]]))
        np.testing.assert_allclose(result.color[result.ids == 0], expected, atol=STEP)


def test_opengl_light_ambient_fades_with_attenuation(gl_oracle):
    # a light's own GL_AMBIENT is weighted by its attenuation: pa * Ial * Fd, light behind
    centroid = [1 / 3, -1 / 3, 0]
    light = {"type": "point", "position": [centroid[0], centroid[1], -2.0],
             "ambient": [0.8, 0.8, 0.8], "attenuation": [1.0, 1.5, 0.0]}
    result = gl_oracle.render(_scene([light], {"color": [1, 1, 1], "ambient": 0.5},
                                     faces=[[0, 1, 2]]))
    np.testing.assert_allclose(result.color[result.ids == 0], 0.5 * 0.8 / 4.0, atol=STEP)


def test_opengl_flat_lights_the_centroid_not_a_corner(gl_oracle):
    # a point light close above corner 0: GL_FLAT alone would use the provoking vertex's
    # colour (corner 2 by default); the adapter's centroid fan lights the facet's centre
    vertices = [[-1, -1, 0], [1, -1, 0], [1, 1, 0]]
    light = {"type": "point", "position": [-1, -1, 0.5]}
    result = gl_oracle.render(_scene([light], {"color": [1, 1, 1], "ambient": 0.0,
                                               "diffuse": 1.0}, vertices=vertices,
                                     faces=[[0, 1, 2]]))
    to_light = np.array([-1, -1, 0.5]) - np.mean(vertices, axis=0)
    expected = to_light[2] / np.linalg.norm(to_light)
    lit = result.color[result.ids == 0]
    np.testing.assert_allclose(lit, expected, atol=STEP)


def test_opengl_provoking_vertex_is_first_under_the_adapters_convention(gl_oracle):
    from OpenGL import GL

    from oracles.opengl_fixed import _Framebuffer
    gl_oracle._gl()
    target = _Framebuffer(GL, 8, 8)
    try:
        GL.glViewport(0, 0, 8, 8)
        for matrix in (GL.GL_PROJECTION, GL.GL_MODELVIEW):
            GL.glMatrixMode(matrix)
            GL.glLoadIdentity()
        GL.glDisable(GL.GL_LIGHTING)
        GL.glDisable(GL.GL_CULL_FACE)
        GL.glDisable(GL.GL_DEPTH_TEST)
        GL.glShadeModel(GL.GL_FLAT)
        seen = {}
        for convention in ("GL_LAST_VERTEX_CONVENTION", "GL_FIRST_VERTEX_CONVENTION"):
            GL.glProvokingVertex(getattr(GL, convention))
            GL.glBegin(GL.GL_TRIANGLES)
            for colour, (x, y) in zip(((255, 0, 0), (0, 255, 0), (0, 0, 255)),
                                      ((-1, -1), (3, -1), (-1, 3))):
                GL.glColor3ub(*colour)
                GL.glVertex2d(x, y)
            GL.glEnd()
            seen[convention] = target.read_rgb()[4, 4].tolist()
    finally:
        target.delete()
    assert seen == {"GL_LAST_VERTEX_CONVENTION": [0, 0, 255],
                    "GL_FIRST_VERTEX_CONVENTION": [255, 0, 0]}


def test_opengl_gouraud_lights_vertices_and_interpolates(gl_oracle):
    # a point light close above the quad's centre: per-vertex lighting sees it only at the
    # corners (cos = 0.5 / sqrt(2.25)), so the centre pixel is that, not the 1.0 directly below
    light = {"type": "point", "position": [0, 0, 0.5]}
    result = gl_oracle.render(_scene([light], {"color": [1, 1, 1], "ambient": 0.0,
                                               "diffuse": 1.0}, shading="gouraud"))
    np.testing.assert_allclose(result.color[CENTRE], 0.5 / 1.5, atol=STEP)


def test_opengl_mirrored_node_keeps_its_lit_side(gl_oracle):
    # scale x by -1 flips the winding: the quad given clockwise becomes front-facing; its normal
    # must point at the light (+z), as the reference's world-space face normal does
    light = {"type": "directional", "direction": [0, 0, -1]}
    nodes = [{"name": "quad", "mesh": "quad", "material": "m", "shading": "flat",
              "transform": [{"scale": [-1.0, 2.0, 1.0]}]}]
    result = gl_oracle.render(_scene([light], {"color": [1, 1, 1], "ambient": 0.0,
                                               "diffuse": 0.6}, faces=[[0, 2, 1], [0, 3, 2]],
                                     nodes=nodes))
    np.testing.assert_allclose(result.color[CENTRE], 0.6, atol=STEP)


# ---------------------------------------------------------------------------- textures
TWO_BY_TWO = {"checkerboard": {"size": [2, 2], "squares": [2, 2],
                               "colors": [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]}}


def test_opengl_texture_v_points_up_image_row_zero_on_top(gl_oracle):
    # image: red top-left, blue top-right, blue bottom-left; uv (0, 0) at the quad's bottom left
    material = {"color": [1, 1, 1], "texture": dict(TWO_BY_TWO, filter="nearest")}
    camera = {"type": "orthographic", "position": [0, 0, 4], "target": [0, 0, 0], "near": 1.0,
              "far": 10.0, "ymag": 1.0}
    result = gl_oracle.render(_scene(material=material, shading="unlit", camera=camera,
                                     uv=[[0, 0], [1, 0], [1, 1], [0, 1]]))
    # the quad spans x in [-1, 1] of a [-4/3, 4/3] wide view: columns 4..27
    np.testing.assert_array_equal(result.color[2, 8], [1, 0, 0])     # top left
    np.testing.assert_array_equal(result.color[2, 24], [0, 0, 1])    # top right
    np.testing.assert_array_equal(result.color[20, 8], [0, 0, 1])    # bottom left


def test_opengl_texture_bilinear_blends_between_texel_centres(gl_oracle):
    # across the quad's middle row u runs from 0 to 1: bilinear with clamp is red up to the first
    # texel centre (u = 1/4), blue after the second (3/4), linear between
    material = {"color": [1, 1, 1], "texture": dict(TWO_BY_TWO, filter="bilinear",
                                                    wrap="clamp")}
    camera = {"type": "orthographic", "position": [0, 0, 4], "target": [0, 0, 0], "near": 1.0,
              "far": 10.0, "ymag": 1.0}
    result = gl_oracle.render(_scene(material=material, shading="unlit", camera=camera,
                                     uv=[[0, 0.75], [1, 0.75], [1, 0.75], [0, 0.75]]))
    row = result.color[6, 4:28]                  # v = 0.75: the top texel row (red, blue)
    u = (np.arange(24) + 0.5) / 24
    blue = np.clip((u - 0.25) / 0.5, 0, 1)
    np.testing.assert_allclose(row[:, 2], blue, atol=1.5 / 255)
    np.testing.assert_allclose(row[:, 0], 1 - blue, atol=1.5 / 255)


# ---------------------------------------------------------------------------- blending
def test_opengl_transparency_blends_back_to_front(gl_oracle):
    # a red pane t = 0.25 in front of a green pane t = 0.5 over a blue background:
    # 0.25 red + 0.75 (0.5 green + 0.5 blue), whatever order the file lists them in
    meshes = {"quad": {"primitive": "triangles",
                       "vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]],
                       "faces": [[0, 1, 2], [0, 2, 3]]}}
    materials = {"red": {"color": [1, 0, 0], "transparency": 0.75},
                 "green": {"color": [0, 1, 0], "transparency": 0.5}}
    nodes = [{"name": "front", "mesh": "quad", "material": "red", "shading": "unlit",
              "transform": [{"translate": [0, 0, 1]}]},
             {"name": "back", "mesh": "quad", "material": "green", "shading": "unlit"}]
    result = gl_oracle.render(_scene(nodes=nodes, meshes=meshes, materials=materials,
                                     background=(0, 0, 1)))
    np.testing.assert_allclose(result.color[CENTRE], [0.25, 0.375, 0.375], atol=1.01 / 255)
    assert result.ids[CENTRE] == 0                           # the nearest surface's id
    np.testing.assert_allclose(result.depth[CENTRE], 3.0, rtol=2e-5)


# ---------------------------------------------------------------------------- not supported
@pytest.mark.parametrize("change, message", [
    (dict(shading="phong"), "Phong shading"),
    (dict(material={"specular": 0.5}), "Blinn-Phong"),
    (dict(material={"specular": 0.5, "specular_model": "blinn-phong", "shininess": 200.0}),
     "shininess"),
    (dict(material={"emission": [0.1, 0, 0],
                    "texture": {"checkerboard": {"size": [2, 2]}}},
          uv=[[0, 0], [1, 0], [1, 1], [0, 1]]), "emission"),
])
def test_opengl_refuses_what_fixed_function_cannot_draw(gl_oracle, change, message):
    light = {"type": "directional", "direction": [0, 0, -1]}
    with pytest.raises(NotSupported, match=message):
        gl_oracle.render(_scene([light], **change))


def test_opengl_refuses_specular_under_an_oblique_camera(gl_oracle):
    camera = {"type": "oblique", "position": [0, 0, 4], "target": [0, 0, 0], "near": 1.0,
              "far": 10.0, "ymag": 2.0}
    with pytest.raises(NotSupported, match="oblique"):
        gl_oracle.render(_scene([{"type": "directional", "direction": [0, 0, -1]}],
                                {"specular": 0.5, "specular_model": "blinn-phong"},
                                camera=camera))


# ---------------------------------------------------------------------------- CLIP-06
@pytest.mark.parametrize("clip", [{"rectangle": [5, 3, 20, 17]},
                                  {"polygon": [[4.3, 2.2], [27.7, 4.1], [15.2, 6.6],
                                               [26.1, 20.3], [3.4, 19.2]]}])
def test_opengl_scissor_and_stencil_keep_the_region(gl_oracle, clip):
    # the quad fills the frame: what GL keeps is the region's pixels (centres inside, even-odd
    # rule for the concave polygon drawn into the stencil buffer), the rest stays background
    from skimage.measure import points_in_poly
    scene = _scene(material={"color": [1, 1, 1]}, shading="unlit",
                   vertices=[[-4, -4, 0], [4, -4, 0], [4, 4, 0], [-4, 4, 0]],
                   background=(0.2, 0.2, 0.2))
    import dataclasses

    from reference_impl.scene.model import ClipRegion
    if "rectangle" in clip:
        c0, r0, c1, r1 = clip["rectangle"]
        expected = np.zeros((HEIGHT, WIDTH), bool)
        expected[r0:r1, c0:c1] = True
        region = ClipRegion("rectangle", rectangle=tuple(clip["rectangle"]))
    else:
        rows, cols = np.mgrid[0:HEIGHT, 0:WIDTH]
        centres = np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5], 1)
        expected = points_in_poly(centres, clip["polygon"]).reshape(HEIGHT, WIDTH)
        region = ClipRegion("polygon", polygon=tuple(map(tuple, clip["polygon"])))
    result = gl_oracle.render(dataclasses.replace(scene, clip_region=region))
    np.testing.assert_array_equal(result.ids == 0, expected)
    np.testing.assert_allclose(result.color[~expected], 0.2, atol=STEP)


def test_opengl_egl_platform_draws_the_same_pixels(gl_oracle, tmp_path):
    # PyOpenGL's platform is chosen once per process: the EGL path runs in a child process
    import os
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[2]
    script = (
        "import numpy as np\n"
        "from oracles.opengl_fixed import OpenGLFixedOracle\n"
        "from reference_impl.scene.loader import load_scene\n"
        "o = OpenGLFixedOracle()\n"
        "ok, why = o.available()\n"
        "print(why)\n"
        "if ok:\n"
        "    np.save(r'%s', o.render(load_scene(r'%s')).color)\n"
        % (tmp_path / "egl.npy", root / "scenes" / "gl_spot.toml"))
    env = dict(os.environ, PYOPENGL_PLATFORM="egl", MESA_SHADER_CACHE_DISABLE="true")
    done = subprocess.run([sys.executable, "-c", script], cwd=root, env=env, capture_output=True,
                          text=True, timeout=120)
    if not (tmp_path / "egl.npy").exists():
        pytest.skip(f"EGL not available here: {done.stdout.strip()} {done.stderr[-300:]}")
    from reference_impl.scene.loader import load_scene
    osmesa = gl_oracle.render(load_scene(root / "scenes" / "gl_spot.toml")).color
    np.testing.assert_array_equal(np.load(tmp_path / "egl.npy"), osmesa)


def test_opengl_float32_reach_not_supported(gl_oracle, monkeypatch):
    """A triangle reaching 1e8 around the view: refused with its bound; within reach, drawn;
    and the refusal is needed: let through, Mesa draws 1,152 of the view's 3,072 pixels."""
    import oracles.float32_reach as reach
    from tests.oracles.test_pyrender_oracle import _reaching
    with pytest.raises(NotSupported, match=r"GL transforms in float32 \(Mesa\): a projected "
                                           r"corner of node 'big' may be off by 1\.53e\+03 px"):
        gl_oracle.render(_reaching(1e8))
    assert (gl_oracle.render(_reaching(100.0)).ids == 0).all()
    monkeypatch.setattr(reach, "TOLERANCE_PX", np.inf)
    assert (gl_oracle.render(_reaching(1e8)).ids == 0).sum() == 1152


def test_opengl_depth_step_past_24_bits_not_supported(gl_oracle, monkeypatch):
    """A near plane 1e-3 from the eye, far 10, a square 3 away: the 24-bit buffer steps by
    1.8e-4 of the depth there, past the 1e-4 the harness allows: refused, and let through GL
    reads it back off by more than 1e-4; near 1e-2 steps by 1.8e-5 and is drawn, its depth
    within 1e-4."""
    import oracles.opengl_fixed as gl
    def square_at(near):
        return parse_scene({
            "image": {"width": 16, "height": 16},
            "camera": {"type": "perspective", "position": [0, 0, 3], "target": [0, 0, 0],
                       "near": near, "far": 10.0},
            "meshes": {"sq": {"primitive": "triangles", "faces": [[0, 1, 2], [0, 2, 3]],
                              "vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]}},
            "nodes": [{"name": "sq", "mesh": "sq", "shading": "unlit"}]})
    with pytest.raises(NotSupported, match=r"24-bit depth buffer steps by 0\.000179 of the "
                                           r"depth at 3 \(near 0\.001, far 10\), over 0\.0001"):
        gl_oracle.render(square_at(1e-3))
    depth = gl_oracle.render(square_at(1e-2)).depth
    assert np.all(np.abs(depth[np.isfinite(depth)] / 3.0 - 1) <= 1e-4)
    monkeypatch.setattr(gl, "DEPTH_STEP_TOLERANCE", np.inf)          # the check removed
    depth = gl_oracle.render(square_at(1e-3)).depth
    assert np.max(np.abs(depth[np.isfinite(depth)] / 3.0 - 1)) > 1e-4
