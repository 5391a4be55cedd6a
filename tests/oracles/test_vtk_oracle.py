"""Pins of VTK's conventions on this machine (docs/oracles.md), through the adapter:
if a VTK, pyvista or Mesa upgrade changes one, a test here says which.

Colour is 8-bit: a pixel equals the course's value to within half a step (rounding) plus float
noise, hence ``STEP_TOLERANCE``.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from oracles.base import NotSupported
from reference_impl.scene.loader import parse_scene
from reference_impl.shading.lighting import illuminate

STEP_TOLERANCE = 0.51 / 255
WIDTH, HEIGHT = 32, 24


@pytest.fixture(scope="module")
def vtk_oracle():
    from oracles import ORACLES
    if "vtk" in ORACLES:
        from conformance.pytest_plugin import available_oracle
        return available_oracle("vtk")
    from oracles.vtk_oracle import VtkOracle
    oracle = VtkOracle()
    ok, why = oracle.available()
    if not ok:
        pytest.skip(f"oracle vtk not available: {why}")
    return oracle


def _quad_scene(lights=(), material=None, camera_type="perspective", faces=((0, 1, 2), (0, 2, 3)),
                transform=None, z=0.0, nodes=None, size=1.0):
    camera = {"type": camera_type, "position": [0, 0, 4], "target": [0, 0, 0], "near": 1.0,
              "far": 10.0, "yfov_deg": 60.0, "ymag": 2.0}
    node = {"name": "quad", "mesh": "quad", "material": "m", "shading": "flat"}
    if transform:
        node["transform"] = transform
    return parse_scene({
        "image": {"width": WIDTH, "height": HEIGHT, "background": [0.0, 0.0, 0.0]},
        "camera": camera, "lights": list(lights),
        "materials": {"m": material or {"color": [0.2, 0.4, 0.6]}},
        "meshes": {"quad": {"primitive": "triangles",
                            "vertices": [[-size, -size, z], [size, -size, z], [size, size, z],
                                         [-size, size, z]],
                            "faces": [list(f) for f in faces]}},
        "nodes": nodes or [node]})


def _material(scene):
    return scene.materials["m"]


def _pixel_point_on_plane_z0(row, col, camera_type="perspective"):
    """World point seen at a pixel centre on the plane z = 0 (camera at z = 4, looking down -z)."""
    x_ndc, y_ndc = 2 * (col + 0.5) / WIDTH - 1, 1 - 2 * (row + 0.5) / HEIGHT
    if camera_type == "orthographic":
        return np.array([x_ndc * 2.0 * WIDTH / HEIGHT, y_ndc * 2.0, 0.0])
    half = np.tan(np.radians(30.0)) * 4.0
    return np.array([x_ndc * half * WIDTH / HEIGHT, y_ndc * half, 0.0])


@pytest.mark.parametrize("camera_type", ["perspective", "orthographic"])
def test_vtk_depth_is_positive_eye_z_and_inf_background(vtk_oracle, camera_type):
    result = vtk_oracle.render(_quad_scene(camera_type=camera_type, z=1.0))
    hit = result.ids == 0
    assert hit.any() and (~hit).any()
    np.testing.assert_allclose(result.depth[hit], 3.0, rtol=1e-5)   # plane z = 1, eye at z = 4
    assert np.isinf(result.depth[~hit]).all()
    assert result.depth.dtype == np.float32 and result.color.dtype == np.float32


def test_vtk_depth_linearisation_literal():
    from types import SimpleNamespace

    from oracles.vtk_oracle import _linear_depth
    near, far = 1.0, 10.0
    window_z = np.array([0.0, 0.5, 1.0])
    ortho = _linear_depth(window_z, SimpleNamespace(type="orthographic", near=near, far=far))
    np.testing.assert_allclose(ortho, [1.0, 5.5, np.inf])              # w = 1: nothing drawn
    persp = _linear_depth(window_z, SimpleNamespace(type="perspective", near=near, far=far))
    np.testing.assert_allclose(persp, [1.0, 2 * near * far / (far + near), np.inf])


def test_vtk_flat_colour_is_the_course_lambert_value_on_a_tilted_quad(vtk_oracle):
    lights = [{"type": "ambient", "intensity": 0.4},
              {"type": "directional", "direction": [0.3, -0.5, -1.0], "intensity": 0.8}]
    material = {"color": [0.9, 0.5, 0.2], "ambient": 0.25, "diffuse": 0.7}
    scene = _quad_scene(lights, material, transform=[{"rotate_x": -35.0}, {"rotate_y": 20.0}])
    result = vtk_oracle.render(scene)
    hit = result.ids == 0
    assert hit.sum() > 50
    normal = scene.root.children[0].parent_from_node[:3, :3] @ [0.0, 0.0, 1.0]
    expected = illuminate(np.zeros((1, 3)), normal[None], np.array([[0.0, 0.0, 1.0]]),
                          _material(scene), scene.lights)[0]
    np.testing.assert_allclose(result.color[hit], np.broadcast_to(expected, (hit.sum(), 3)),
                               atol=STEP_TOLERANCE)
    assert len(np.unique(result.color[hit], axis=0)) == 1             # one colour: flat


def test_vtk_unlit_colour_is_the_base_colour_in_8_bits(vtk_oracle):
    scene = _quad_scene(nodes=[{"name": "quad", "mesh": "quad", "material": "m",
                                "shading": "unlit"}])
    colour = vtk_oracle.render(scene).color[12, 16]
    np.testing.assert_allclose(colour, np.round(np.array([0.2, 0.4, 0.6]) * 255) / 255, atol=1e-7)


def test_vtk_ambient_is_the_property_alone_light_ambient_colour_ignored(vtk_oracle):
    # E + pa Ia C with two coloured ambient lights; VTK has no ambient light of its own.
    lights = [{"type": "ambient", "color": [1.0, 0.5, 0.5], "intensity": 0.6},
              {"type": "ambient", "color": [0.0, 0.5, 1.0], "intensity": 0.4}]
    material = {"color": [0.8, 0.6, 0.4], "ambient": 0.5, "emission": [0.1, 0.0, 0.05]}
    colour = vtk_oracle.render(_quad_scene(lights, material)).color[12, 16]
    ia = np.array([0.6, 0.5, 0.7])
    np.testing.assert_allclose(colour, [0.1, 0.0, 0.05] + 0.5 * ia * [0.8, 0.6, 0.4],
                               atol=STEP_TOLERANCE)


def test_vtk_raw_light_ambient_colour_does_not_change_the_image(vtk_oracle, monkeypatch):
    import oracles.vtk_oracle as module
    lights = [{"type": "ambient", "intensity": 1.0},
              {"type": "directional", "direction": [0, 0, 1]}]        # lights the back only
    scene = _quad_scene(lights, {"color": [0.4, 0.6, 0.8], "ambient": 0.5})
    plain = vtk_oracle.render(scene).color
    original = module._vtk_light

    def red_ambient(pv, light):
        vtk_light = original(pv, light)
        vtk_light.SetAmbientColor(1.0, 0.0, 0.0)
        return vtk_light
    monkeypatch.setattr(module, "_vtk_light", red_ambient)
    np.testing.assert_array_equal(vtk_oracle.render(scene).color, plain)


def test_vtk_light_colour_times_intensity(vtk_oracle):
    lights = [{"type": "directional", "direction": [0, 0, -1], "intensity": 0.5,
               "color": [1.0, 0.5, 0.25]}]
    colour = vtk_oracle.render(_quad_scene(lights, {"color": [1, 1, 1], "ambient": 0.0,
                                                    "diffuse": 1.0})).color[12, 16]
    np.testing.assert_allclose(colour, [0.5, 0.25, 0.125], atol=STEP_TOLERANCE)


@pytest.mark.parametrize("height", [1.0, 3.0])
def test_vtk_point_light_is_not_attenuated(vtk_oracle, height):
    lights = [{"type": "point", "position": [0.4, 0.2, height], "intensity": 0.9}]
    scene = _quad_scene(lights, {"color": [1, 1, 1], "ambient": 0.0, "diffuse": 1.0}, size=2.0)
    result = vtk_oracle.render(scene)
    for row, col in [(12, 16), (6, 8), (18, 24)]:
        assert result.ids[row, col] == 0
        point = _pixel_point_on_plane_z0(row, col)
        expected = illuminate(point[None], np.array([[0.0, 0.0, 1.0]]),
                              np.array([[0.0, 0.0, 1.0]]), _material(scene), scene.lights)[0]
        np.testing.assert_allclose(result.color[row, col], expected, atol=STEP_TOLERANCE)


def test_vtk_spot_is_cos_power_inside_the_cone_and_dark_outside(vtk_oracle):
    lights = [{"type": "spot", "position": [0.0, 0.0, 2.0], "direction": [0.0, 0.0, -1.0],
               "cutoff_deg": 25.0, "exponent": 4.0}]
    scene = _quad_scene(lights, {"color": [1, 1, 1], "ambient": 0.0, "diffuse": 1.0}, size=3.0)
    result = vtk_oracle.render(scene)
    rows, cols = np.nonzero(result.ids == 0)
    points = np.array([_pixel_point_on_plane_z0(r, c) for r, c in zip(rows, cols)])
    normals = np.broadcast_to([0.0, 0.0, 1.0], points.shape)
    expected = illuminate(points, normals, normals, _material(scene), scene.lights)
    inside = expected[:, 0] > 0
    assert inside.any() and (~inside).any()
    # At the cone's edge cos(alpha)^4 is 0.67, so an edge pixel decided the other way would
    # differ by far more than a step; none does (no smoothing of the cone edge).
    np.testing.assert_allclose(result.color[rows, cols], expected, atol=STEP_TOLERANCE)


def test_vtk_front_face_lit_from_behind_gets_ambient_only(vtk_oracle):
    # Two-sided lighting off: no diffuse and no specular from a light behind the face.
    lights = [{"type": "ambient", "intensity": 1.0},
              {"type": "directional", "direction": [0.2, 0.1, 1.0], "intensity": 1.0}]
    material = {"color": [0.5, 0.5, 0.5], "ambient": 0.2, "diffuse": 0.8, "specular": 1.0,
                "shininess": 1.0}
    result = vtk_oracle.render(_quad_scene(lights, material))
    np.testing.assert_allclose(result.color[result.ids == 0], 0.1, atol=STEP_TOLERANCE)


def test_vtk_back_faces_are_culled(vtk_oracle):
    result = vtk_oracle.render(_quad_scene(faces=((0, 2, 1), (0, 3, 2))))
    assert (result.ids == -1).all() and np.isinf(result.depth).all()


def test_vtk_has_no_headlight(vtk_oracle):
    material = {"color": [1, 1, 1], "ambient": 0.5, "diffuse": 1.0, "specular": 1.0}
    result = vtk_oracle.render(_quad_scene([], material))
    assert (result.ids == 0).any()
    assert result.color.max() == 0.0


def test_vtk_specular_uses_the_reflection_vector_and_white(vtk_oracle):
    lights = [{"type": "directional", "direction": [0.3, 0.2, -1.0], "intensity": 0.8}]
    material = {"color": [0.2, 0.3, 0.9], "ambient": 0.0, "diffuse": 0.3, "specular": 0.7,
                "shininess": 10.0}
    scene = _quad_scene(lights, material, size=2.0)
    result = vtk_oracle.render(scene)
    for row, col in [(12, 16), (4, 7), (20, 25)]:
        assert result.ids[row, col] == 0
        point = _pixel_point_on_plane_z0(row, col)
        to_viewer = (np.array([0.0, 0.0, 4.0]) - point) / np.linalg.norm([0.0, 0.0, 4.0] - point)
        expected = illuminate(point[None], np.array([[0.0, 0.0, 1.0]]), to_viewer[None],
                              _material(scene), scene.lights)[0]
        np.testing.assert_allclose(result.color[row, col], expected, atol=STEP_TOLERANCE)


def test_vtk_orthographic_specular_keeps_a_finite_viewer(vtk_oracle):
    # VTK's parallel projection lights specular with V towards the camera position, not along
    # the view axis (the course's viewer at infinity): pinned here, a known divergence.
    lights = [{"type": "directional", "direction": [0.5, 0.0, -1.0], "intensity": 1.0}]
    material = {"color": [0, 0, 0], "ambient": 0.0, "diffuse": 0.0, "specular": 1.0,
                "shininess": 30.0}
    scene = _quad_scene(lights, material, camera_type="orthographic", size=3.0)
    result = vtk_oracle.render(scene)
    row, col = 12, 4
    assert result.ids[row, col] == 0
    point = _pixel_point_on_plane_z0(row, col, "orthographic")
    finite = (np.array([0.0, 0.0, 4.0]) - point) / np.linalg.norm([0.0, 0.0, 4.0] - point)
    normal = np.array([[0.0, 0.0, 1.0]])
    at_camera = illuminate(point[None], normal, finite[None], _material(scene), scene.lights)[0]
    at_infinity = illuminate(point[None], normal, normal, _material(scene), scene.lights)[0]
    np.testing.assert_allclose(result.color[row, col], at_camera, atol=STEP_TOLERANCE)
    assert np.abs(at_camera - at_infinity).max() > 10 * STEP_TOLERANCE


def test_vtk_ids_per_instance(vtk_oracle):
    from conformance.scenes import scene
    result = vtk_oracle.render(scene("scene_graph"))
    assert set(np.unique(result.ids)) == {-1, 0, 1, 2, 3}


# -------------------------------------------------------------------------------- transforms
def test_node_transform_order_literal():
    from oracles.vtk_oracle import node_transform
    transform = node_transform([("translate", (1.0, 0.0, 0.0)), ("rotate_z", 90.0),
                                ("scale", (2.0, 1.0, 1.0))])
    # the last step acts first: (1, 0, 0) -> scale (2, 0, 0) -> rotate (0, 2, 0) -> (1, 2, 0)
    np.testing.assert_allclose(transform.TransformPoint(1.0, 0.0, 0.0), [1, 2, 0], atol=1e-12)


def test_node_transform_parent_acts_after_the_child():
    from oracles.vtk_oracle import node_transform
    parent = node_transform([("scale", (1.0, 3.0, 1.0))])
    child = node_transform([("rotate_z", 90.0)], parent)
    # child first: (1, 0, 0) -> (0, 1, 0); then the parent's non-uniform scale: (0, 3, 0)
    np.testing.assert_allclose(child.TransformPoint(1.0, 0.0, 0.0), [0, 3, 0], atol=1e-12)
    # the parent's transform is not changed by its child's steps
    np.testing.assert_allclose(parent.TransformPoint(1.0, 0.0, 0.0), [1, 0, 0], atol=1e-12)


def test_node_transform_axis_rotation_and_row_major_matrix():
    from oracles.vtk_oracle import node_transform
    turn = node_transform([("rotate", ((0.0, 0.0, 2.0), 90.0))])     # any length, CCW
    np.testing.assert_allclose(turn.TransformPoint(1.0, 0.0, 0.0), [0, 1, 0], atol=1e-12)
    rows = node_transform([("matrix", ((1, 0, 0, 7), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1)))])
    np.testing.assert_allclose(rows.TransformPoint(0.0, 0.0, 0.0), [7, 0, 0])


def test_vtk_dag_actors_share_polydata_and_take_path_transforms(vtk_oracle):
    from conformance.scenes import scene
    dag = scene("scene_dag")
    pv = vtk_oracle._import()
    plotter = vtk_oracle._plotter(pv, dag.width, dag.height, dag.background)
    try:
        actors = dict(vtk_oracle._actors(pv, plotter, dag, has_direct_light=True))
        assert sorted(actors) == list(range(7))
        bar_front, bar_rear = actors[1], actors[4]
        assert bar_front.GetMapper().GetInput() is bar_rear.GetMapper().GetInput()
        front = bar_front.GetUserTransform().TransformPoint(0.0, 0.0, 0.0)
        rear = bar_rear.GetUserTransform().TransformPoint(0.0, 0.0, 0.0)
        # both bars sit at their axle's origin: (+-0.8, -0.2, 0) in the car, scaled by
        # (1.5, 0.7, 1) and turned 30 degrees about y
        c, s_ = np.cos(np.radians(30)), np.sin(np.radians(30))
        np.testing.assert_allclose(front, [1.2 * c, -0.14, -1.2 * s_], atol=1e-12)
        np.testing.assert_allclose(rear, [-1.2 * c, -0.14, 1.2 * s_], atol=1e-12)
    finally:
        plotter.close()
    assert set(np.unique(vtk_oracle.render(dag).ids)) == set(range(-1, 7))


def test_total_ambient_is_colour_times_intensity_summed():
    from oracles.vtk_oracle import total_ambient
    from reference_impl.scene.model import Light
    lights = [Light("ambient", (1.0, 0.5, 0.0), 0.5), Light("directional", direction=(0, 0, -1)),
              Light("ambient", (0.2, 0.2, 1.0), 2.0)]
    np.testing.assert_allclose(total_ambient(lights), [0.9, 0.65, 2.0])
    assert total_ambient([]).tolist() == [0.0, 0.0, 0.0]


# -------------------------------------------------------------------------------- oblique
def test_vtk_explicit_oblique_matrix_is_vtks_own_oblique_camera():
    # VTK's own oblique camera, SetObliqueAngles(alpha, beta), shears about the focal plane by
    # cos(alpha) / tan(beta), sin(alpha) / tan(beta): the adapter's matrix must be the same.
    from types import SimpleNamespace

    from vtkmodules.vtkRenderingCore import vtkCamera

    from oracles.projections import oblique_projection
    camera = SimpleNamespace(position=(0.0, 0.0, 5.0), target=(0.0, 0.0, 0.0), ymag=1.5,
                             near=1.0, far=10.0, oblique_angle_deg=63.4,
                             oblique_direction_deg=30.0)
    vtk_camera = vtkCamera()
    vtk_camera.SetPosition(*camera.position)
    vtk_camera.SetFocalPoint(*camera.target)
    vtk_camera.SetParallelProjection(True)
    vtk_camera.SetParallelScale(camera.ymag)
    vtk_camera.SetClippingRange(camera.near, camera.far)
    vtk_camera.SetObliqueAngles(camera.oblique_direction_deg, camera.oblique_angle_deg)
    matrix = vtk_camera.GetProjectionTransformMatrix(1.25, -1, 1)
    theirs = np.array([[matrix.GetElement(i, j) for j in range(4)] for i in range(4)])
    np.testing.assert_allclose(oblique_projection(camera, 1.25), theirs, atol=1e-12)


def test_vtk_oblique_depth_and_shift(vtk_oracle):
    # the quad at z = 0 is the picture plane (camera at z = 4, target at z = 0): it stays; the
    # same quad at z = 1 lies 1 in front and moves 1 left under a cavalier projection (0 deg)
    def render(z):
        scene = _quad_scene(camera_type="oblique", z=z)
        scene.camera = dataclasses.replace(scene.camera, oblique_angle_deg=45.0,
                                           oblique_direction_deg=0.0)
        return vtk_oracle.render(scene)
    plane, front = render(0.0), render(1.0)
    flat = vtk_oracle.render(_quad_scene(camera_type="orthographic"))
    np.testing.assert_allclose(front.depth[front.ids == 0], 3.0, rtol=1e-5)
    np.testing.assert_allclose(plane.depth[plane.ids == 0], 4.0, rtol=1e-5)
    assert np.array_equal(plane.ids, flat.ids)
    shift = np.nonzero(front.ids == 0)[1].mean() - np.nonzero(flat.ids == 0)[1].mean()
    assert shift == pytest.approx(-HEIGHT / (2 * 2.0), abs=0.5)     # 1 unit = H / (2 ymag) px


def test_vtk_window_is_offscreen_egl_and_caches_stay_put(vtk_oracle):
    import os
    ok, why = vtk_oracle.available()
    assert ok and ("EGL" in why or "OSOpenGL" in why)
    assert os.environ["MESA_SHADER_CACHE_DISABLE"] == "true"


def test_per_pixel_lighting_equals_flat_render_under_directional_light():
    # The cases' per-pixel model (conformance.cases.pipeline_vtk) agrees with the reference's
    # flat render where flat shading is exact: parallel light, no specular.
    from conformance.judging.lit_colour import lit_errors, per_pixel_lighting
    from reference_impl.pipeline import render
    scene = _quad_scene([{"type": "ambient", "intensity": 0.3},
                         {"type": "directional", "direction": [0.2, -0.4, -1.0]}],
                        {"color": [0.7, 0.6, 0.5]}, transform=[{"rotate_y": 30.0}])
    reference = render(scene)
    model = per_pixel_lighting(scene, reference)
    np.testing.assert_allclose(model, reference.color, atol=1e-6)
    measured, _ = lit_errors(model, reference, reference)
    assert measured["lit.max_abs_255"] == 0 and measured["lit.pixels"] == (reference.ids == 0).sum()


def test_lit_errors_leaves_out_only_facet_edge_pixels():
    from conformance.judging.lit_colour import lit_errors
    from reference_impl.framebuffer import RenderResult
    ids = np.zeros((2, 2), np.int32)
    colour = np.zeros((2, 2, 3), np.float32)
    edges = np.array([[[0.0, 0.5], [2.0, 0.5]]])         # through the centres of row 0
    reference = RenderResult(colour, np.ones((2, 2), np.float32), ids, edges=edges)
    oracle_colour = colour.copy()
    oracle_colour[0, 0] = 1.0                            # on the edge: explained
    oracle_colour[1, 1] = 3 / 255                        # off the edge: judged
    measured, _ = lit_errors(colour, reference, RenderResult(oracle_colour, reference.depth, ids))
    assert measured["lit.facet_edge_pixels"] == 1 and measured["lit.pixels"] == 3
    assert measured["lit.max_abs_255"] == pytest.approx(3.0, abs=1e-4)


def test_vtk_spot_of_90_degrees_is_still_a_spot(vtk_oracle):
    # VTK lights the whole sphere for a cone angle of 90; the adapter passes just under 90.
    lights = [{"type": "spot", "position": [0.0, 0.0, 0.5], "direction": [1.0, 0.0, 0.0],
               "cutoff_deg": 90.0, "exponent": 1.0}]
    scene = _quad_scene(lights, {"color": [1, 1, 1], "ambient": 0.0, "diffuse": 1.0}, size=2.0)
    result = vtk_oracle.render(scene)
    assert result.ids[12, 10] == 0 and result.ids[12, 22] == 0
    assert result.color[12, 10].max() == 0.0              # behind the spot (x < 0): dark
    assert result.color[12, 22].min() > 0.1               # in front of it: lit


def test_vtk_float32_reach_not_supported(vtk_oracle, monkeypatch):
    """A triangle reaching 1e8 around the view: refused with its bound; within reach, drawn;
    and the refusal is needed: let through, VTK draws 1,152 of the view's 3,072 pixels."""
    import oracles.float32_reach as reach
    from tests.oracles.test_pyrender_oracle import _reaching
    with pytest.raises(NotSupported, match=r"VTK draws in float32: a projected corner of node "
                                           r"'big' may be off by 1\.53e\+03 px"):
        vtk_oracle.render(_reaching(1e8))
    assert (vtk_oracle.render(_reaching(100.0)).ids == 0).all()
    monkeypatch.setattr(reach, "TOLERANCE_PX", np.inf)
    assert (vtk_oracle.render(_reaching(1e8)).ids == 0).sum() == 1152


# Scenes that change every part of the window's state from one render to the next: size,
# perspective / orthographic / oblique (an explicit projection matrix), lights of every kind
# and none, Gouraud's world-space meshes, instancing, the triangle pass.
WINDOW_SEQUENCE = ("oblique_cube", "lit_spot", "cube", "lit_gouraud", "ortho_cubes",
                   "scene_graph", "lit_point", "oblique_cube", "triangle")


def test_vtk_one_window_renders_as_fresh_windows(vtk_oracle):
    """The adapter keeps its window between renders (its shader cache): a sequence of scenes
    through one window gives, to the bit, what a new window gives for each scene."""
    from conformance.scenes import scene
    from oracles.vtk_oracle import VtkOracle
    kept = VtkOracle()
    for name in WINDOW_SEQUENCE:
        fresh = VtkOracle()
        expected, got = fresh.render(scene(name)), kept.render(scene(name))
        fresh.close()
        for field in ("color", "depth", "ids", "triangle_ids"):
            np.testing.assert_array_equal(getattr(got, field), getattr(expected, field),
                                          err_msg=f"{name}: {field}")
    kept.close()


def test_vtk_render_that_raises_closes_its_window(vtk_oracle, monkeypatch):
    """A render that fails inside VTK leaves no half-drawn window behind: the next one opens
    a new window and draws as a fresh adapter would."""
    from conformance.scenes import scene
    from oracles import vtk_oracle as module
    adapter = module.VtkOracle()
    adapter.render(scene("cube"))

    def broken(*args):
        raise RuntimeError("lost context")
    monkeypatch.setattr(module, "_read_rgb", broken)
    with pytest.raises(RuntimeError, match="lost context"):
        adapter.render(scene("cube"))
    assert adapter._open is None
    monkeypatch.undo()
    again = adapter.render(scene("triangle"))
    np.testing.assert_array_equal(again.ids, module.VtkOracle().render(scene("triangle")).ids)
    adapter.close()


@pytest.mark.parametrize("other", ["opengl", "pyrender"])
def test_vtk_renders_right_after_another_gl_context(vtk_oracle, other):
    """In one process (pytest, ``run --in-process``) another oracle's OSMesa context may be made
    current between two VTK renders; Mesa's GL dispatch then follows it while glvnd still holds
    VTK's EGL context as current, so the adapter makes its context current anew each render
    (without that VTK drew nothing after pyrender, and 10 stray pixels after GL)."""
    from conformance.pytest_plugin import available_oracle
    from conformance.scenes import scene
    from oracles.vtk_oracle import VtkOracle
    adapter, cube = VtkOracle(), scene("cube")
    before = adapter.render(cube)
    available_oracle(other).render(cube)
    after = adapter.render(cube)
    adapter.close()
    for field in ("color", "depth", "ids", "triangle_ids"):
        np.testing.assert_array_equal(getattr(after, field), getattr(before, field),
                                      err_msg=field)
