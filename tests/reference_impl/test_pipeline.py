"""VIEW-01: the whole pipeline on tiny scenes with literal framebuffers."""
from __future__ import annotations

import numpy as np
import pytest

from reference_impl.errors import InvalidInputError
from reference_impl.pipeline import render
from reference_impl.scene.loader import SceneError, parse_scene
from reference_impl.visibility.zbuffer import zbuffer_simple


def _scene(nodes, meshes, camera=None, width=4, height=4, lights=(), materials=None):
    return parse_scene({
        "image": {"width": width, "height": height, "background": [0.0, 0.0, 0.0]},
        "camera": camera or {"type": "orthographic", "position": [0, 0, 5], "target": [0, 0, 0],
                             "ymag": 2.0, "near": 1.0, "far": 10.0},
        "lights": list(lights), "materials": materials or {"white": {"color": [1, 1, 1]}},
        "meshes": meshes, "nodes": nodes})


SQUARE = {"primitive": "triangles", "vertices": [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]],
          "faces": [[0, 1, 2], [0, 2, 3]]}


def test_render_orthographic_square_fills_the_frame():
    result = render(_scene([{"name": "sq", "mesh": "sq", "material": "white",
                             "shading": "unlit"}], {"sq": SQUARE}))
    assert (result.ids == 0).all()
    np.testing.assert_allclose(result.depth, 5.0)          # positive eye z, plane at z = 0
    np.testing.assert_array_equal(result.color, np.ones((4, 4, 3), np.float32))
    assert result.color.dtype == np.float32 and result.depth.dtype == np.float32
    assert result.ids.dtype == np.int32


def test_render_back_face_is_culled():
    back = dict(SQUARE, faces=[[0, 2, 1], [0, 3, 2]])
    result = render(_scene([{"name": "sq", "mesh": "sq"}], {"sq": back}))
    assert (result.ids == -1).all() and np.isinf(result.depth).all()
    np.testing.assert_array_equal(result.color, np.zeros((4, 4, 3), np.float32))


def test_render_half_square_literal():
    # The triangle (-2,-2)-(2,-2)-(2,2) lands on screen as (0,4)-(4,4)-(4,0): the lower right
    # half. Centres on the hypotenuse (c + r = 3) are covered: with the inside towards +x it is a
    # left edge under the top-left rule.
    half = dict(SQUARE, faces=[[0, 1, 2]])
    ids = render(_scene([{"name": "t", "mesh": "t"}], {"t": half})).ids
    np.testing.assert_array_equal(ids, [[-1, -1, -1, 0], [-1, -1, 0, 0], [-1, 0, 0, 0],
                                        [0, 0, 0, 0]])


def test_render_nearer_object_hides_farther():
    meshes = {"sq": SQUARE}
    nodes = [{"name": "far", "mesh": "sq", "transform": [{"translate": [0, 0, -1]}]},
             {"name": "near", "mesh": "sq", "transform": [{"scale": [0.5, 0.5, 1]}]}]
    result = render(_scene(nodes, meshes))
    np.testing.assert_array_equal(result.ids, [[0, 0, 0, 0], [0, 1, 1, 0], [0, 1, 1, 0],
                                               [0, 0, 0, 0]])
    np.testing.assert_allclose(result.depth[1:3, 1:3], 5.0)
    np.testing.assert_allclose(result.depth[0], 6.0)


def test_render_near_plane_cut_keeps_depth_positive():
    camera = {"type": "perspective", "position": [0, 0, 0.5], "target": [0, 0, -1],
              "yfov_deg": 90.0, "near": 0.25, "far": 10.0}
    floor = {"primitive": "triangles", "vertices": [[-5, -1, 5], [5, -1, 5], [0, -1, -5]]}
    result = render(_scene([{"name": "f", "mesh": "f"}], {"f": floor}, camera, 16, 16))
    hit = result.ids == 0
    assert hit[-1].all() and not hit[0].any()
    assert (result.depth[hit] >= 0.25 - 1e-6).all() and np.isfinite(result.depth[hit]).all()


def test_render_flat_shading_lambert():
    lights = [{"type": "directional", "direction": [0, 0, -1], "intensity": 1.0},
              {"type": "ambient", "intensity": 1.0}]
    materials = {"m": {"color": [0.5, 1.0, 0.2], "ambient": 0.1, "diffuse": 0.8}}
    tilted = dict(SQUARE)
    nodes = [{"name": "sq", "mesh": "sq", "material": "m", "shading": "flat",
              "transform": [{"rotate_y": 60.0}]}]
    result = render(_scene(nodes, {"sq": tilted}, lights=lights, materials=materials,
                           width=8, height=8))
    colour = result.color[result.ids == 0]
    # pa Ia C + pd Il C cos(60 deg) = (0.1 + 0.8 * 0.5) C
    np.testing.assert_allclose(colour, np.tile([0.25, 0.5, 0.1], (len(colour), 1)), atol=1e-6)


def test_render_simple_and_vectorised_zbuffer_agree():
    from conformance.scenes import scene_path
    from reference_impl.scene.loader import load_scene
    scene = load_scene(scene_path("interpenetrating"))
    a, b = render(scene), render(scene, rasterize=zbuffer_simple)
    np.testing.assert_array_equal(a.ids, b.ids)
    np.testing.assert_array_equal(a.depth, b.depth)


def test_render_empty_scene_is_background():
    result = render(_scene([{"name": "group"}], {}))
    assert (result.ids == -1).all() and np.isinf(result.depth).all()


def test_render_degenerate_triangles_are_dropped():
    mesh = {"primitive": "triangles",
            "vertices": [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [0, 0, 0], [1, 1, 0]],
            "faces": [[0, 1, 2], [3, 3, 3], [0, 3, 4]]}          # one real, two of zero area
    lights = [{"type": "directional", "direction": [0, 0, -1]}]
    result = render(_scene([{"name": "m", "mesh": "m", "shading": "flat"}], {"m": mesh},
                           lights=lights))
    assert (result.ids == 0).sum() == 10 and np.isfinite(result.color).all()


@pytest.mark.parametrize("far_x", [1e3, 1e30, 1e99])
def test_render_huge_coordinates_give_the_same_pixels(far_x):
    # One corner far to the right: the guard band clips it (from the inside corners, so that
    # nothing cancels), and the visible part of the triangle does not change.
    camera = {"type": "perspective", "position": [0, 0, 5], "target": [0, 0, 0]}

    def covered(x):
        mesh = {"primitive": "triangles", "vertices": [[-1, -1, 0], [x, -1, 0], [0, 1, 0]]}
        return render(_scene([{"name": "t", "mesh": "t"}], {"t": mesh}, camera, 16, 16)).ids == 0
    np.testing.assert_array_equal(covered(far_x), covered(200.0))


def test_render_coordinates_beyond_the_limit_are_refused():
    mesh = {"primitive": "triangles", "vertices": [[-1, -1, 0], [1e300, -1, 0], [0, 1, 0]]}
    with pytest.raises(SceneError, match=r"meshes.t.vertices\[1\]\[0\]: expected a number in "
                                         r"\[-MAX_COORDINATE, MAX_COORDINATE\]"):
        render(_scene([{"name": "t", "mesh": "t"}], {"t": mesh}))
    scaled = [{"name": "t", "mesh": "sq", "transform": [{"scale": 1e60}, {"scale": 1e60}]}]
    with pytest.raises(InvalidInputError, match="node t: mesh 'sq' has world coordinates beyond "
                                                "1e\\+100"):
        render(_scene(scaled, {"sq": SQUARE}))


def test_render_coplanar_tie_goes_to_the_first_node_even_when_clipped():
    # Two coincident squares, the first one reaching behind the camera (clipped by the near
    # plane): at equal depth the first drawn still wins, as in OpenGL's LESS depth test.
    camera = {"type": "perspective", "position": [0, 0, 1], "target": [0, 0, 0],
              "yfov_deg": 120.0, "near": 0.5, "far": 10.0}
    big = {"primitive": "triangles", "vertices": [[-9, -9, 0], [9, -9, 0], [9, 9, 0], [-9, 9, 0]],
           "faces": [[0, 1, 2], [0, 2, 3]]}
    tilted = [{"rotate_x": -70.0}]          # its near half passes behind the eye
    nodes = [{"name": "first", "mesh": "big", "transform": tilted},
             {"name": "second", "mesh": "big", "transform": tilted}]
    ids = render(_scene(nodes, {"big": big}, camera, 16, 16)).ids
    assert (ids == 0).sum() > 50 and not (ids == 1).any()


def test_render_unused_far_vertex_changes_nothing():
    # A vertex that no face uses may lie beyond the coordinate limit (only corners are checked),
    # and is not projected: the framebuffer is the square's.
    far = dict(SQUARE, vertices=SQUARE["vertices"] + [[9e99, 0, 0]])      # 9e100 in the world
    scaled = [{"name": "s", "mesh": "s", "transform": [{"scale": 10.0}]}]
    a = render(_scene(scaled, {"s": SQUARE}, width=8, height=8))
    b = render(_scene(scaled, {"s": far}, width=8, height=8))
    np.testing.assert_array_equal(a.ids, b.ids)
    np.testing.assert_array_equal(a.depth, b.depth)


def test_render_unused_nan_vertex_built_in_code_changes_nothing():
    # The loader refuses a NaN; a scene built in code may hold one in a vertex no face uses:
    # the projection's one rounding bound for every vertex is NaN then, so each corner is
    # checked instead, and the framebuffer is the square's.
    import dataclasses

    from reference_impl.scene.model import Mesh
    scene = _scene([{"name": "s", "mesh": "s"}], {"s": SQUARE}, width=8, height=8)
    mesh = scene.meshes["s"]
    vertices = np.vstack([mesh.vertices, [[np.nan, 0.0, 0.0]]])
    nan = dataclasses.replace(scene, meshes={"s": Mesh("s", vertices, mesh.faces)})
    a, b = render(scene), render(nan)
    assert (a.ids == 0).any()
    np.testing.assert_array_equal(a.ids, b.ids)
    np.testing.assert_array_equal(a.depth, b.depth)


@pytest.mark.parametrize("shading", ["flat", "gouraud"])
def test_render_shared_vertices_equal_separate_corners(shading):
    # Vertices are projected once and shared by their faces; corners of unshared faces are
    # projected one by one: the buffers are equal bit for bit, with faces inside the view
    # volume and faces cut by the near plane (it cuts the sphere's cap off).
    from reference_impl.scene.primitives import icosphere
    vertices, faces = icosphere(2, 1.0)
    shared = {"primitive": "triangles", "vertices": vertices.tolist(), "faces": faces.tolist()}
    apart = {"primitive": "triangles", "vertices": vertices[faces].reshape(-1, 3).tolist(),
             "faces": np.arange(3 * len(faces)).reshape(-1, 3).tolist()}
    camera = {"type": "perspective", "position": [0, 0, 2.2], "target": [0, 0, 0],
              "yfov_deg": 60.0, "near": 1.3, "far": 10.0}
    lights = [{"type": "directional", "direction": [-1, -1, -1]}]
    nodes = [{"name": "ball", "mesh": "m", "shading": shading}]
    a, b = (render(_scene(nodes, {"m": mesh}, camera, 48, 40, lights)) for mesh in (shared, apart))
    assert (a.ids == 0).sum() > 400 and a.ids[20, 24] == -1     # a ring: the cap is cut off
    # (Gouraud's colours and normals differ: unshared corners have no vertex normal.)
    for name in ("ids", "depth") + (("color", "normals") if shading == "flat" else ()):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


@pytest.mark.parametrize("name, moment", [("scene_graph", "during"), ("lit_gouraud", "during"),
                                          ("gl_texture_bilinear", "during"),
                                          ("gl_transparency", "during"),
                                          ("gl_clip_star", "after")])
def test_render_walks_the_scene_graph_once(monkeypatch, name, moment):
    """The instances are found once a render (by check_scene) and handed to every stage:
    flat and smooth shading, textures, transparency, a clip region applied after."""
    import reference_impl.pipeline as pipeline
    import reference_impl.pipeline.shading as shading
    import reference_impl.pipeline.world as world
    import reference_impl.scene.graph as graph
    from conformance.scenes import scene as suite_scene
    walks = []

    def counted(scene):
        walks.append(scene.name)
        return graph.instances(scene)
    for module in (pipeline, shading, world):
        monkeypatch.setattr(module, "instances", counted)
    render(suite_scene(name), clip_moment=moment)
    assert len(walks) == 1


def test_render_stage_contract_is_declared_not_inspected():
    """The pipeline learns what a visibility stage takes from its declaration
    (``visibility.stage.fragment_stage``), never from its signature."""
    import ast
    from pathlib import Path

    import reference_impl.pipeline as pipeline
    from reference_impl.visibility.raycast import raycast
    from reference_impl.visibility.stage import is_fragment_stage
    from reference_impl.visibility.warnock import warnock
    from reference_impl.visibility.zbuffer import zbuffer
    for path in Path(pipeline.__file__).parent.glob("*.py"):
        imported = {alias.name for node in ast.walk(ast.parse(path.read_text()))
                    if isinstance(node, (ast.Import, ast.ImportFrom))
                    for alias in node.names} | {node.module for node in ast.walk(
                        ast.parse(path.read_text())) if isinstance(node, ast.ImportFrom)}
        assert "inspect" not in imported, path
    assert [is_fragment_stage(s) for s in (zbuffer, zbuffer_simple, raycast, warnock)] == [
        True, True, True, False]
