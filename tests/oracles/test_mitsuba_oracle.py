"""Pins of Mitsuba's conventions on this machine (docs/oracles.md), through the adapter:
if a Mitsuba or Dr.Jit upgrade changes one, a test here says which."""
from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from oracles.base import NotSupported
from reference_impl.scene.loader import parse_scene

WIDTH, HEIGHT = 32, 24
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="module")
def mitsuba():
    from conformance.pytest_plugin import available_oracle
    return available_oracle("mitsuba")


def _quad_scene(camera_type="perspective", faces=((0, 1, 2), (0, 2, 3)), z=0.0, nodes=None,
                size=1.0, lights=(), material=None, meshes=None, width=WIDTH, height=HEIGHT):
    camera = {"type": camera_type, "position": [0, 0, 4], "target": [0, 0, 0], "near": 1.0,
              "far": 10.0, "yfov_deg": 60.0, "ymag": 2.0}
    quad = {"primitive": "triangles",
            "vertices": [[-size, -size, z], [size, -size, z], [size, size, z], [-size, size, z]],
            "faces": [list(f) for f in faces]}
    return parse_scene({
        "image": {"width": width, "height": height, "background": [0.0, 0.0, 0.0]},
        "camera": camera, "lights": list(lights),
        "materials": {"m": material or {"color": [0.2, 0.4, 0.6]}},
        "meshes": meshes or {"quad": quad},
        "nodes": nodes or [{"name": "quad", "mesh": "quad", "material": "m"}]})


def test_mitsuba_available_names_its_variant(mitsuba):
    ok, why = mitsuba.available()
    assert ok and mitsuba.variant in ("llvm_ad_rgb", "scalar_rgb") and mitsuba.variant in why


@pytest.mark.parametrize("camera_type", ["perspective", "orthographic"])
def test_mitsuba_depth_is_positive_eye_z_and_inf_background(mitsuba, camera_type):
    result = mitsuba.render(_quad_scene(camera_type, z=1.0))
    hit = result.ids == 0
    assert hit.any() and (~hit).any()
    np.testing.assert_allclose(result.depth[hit], 3.0, rtol=1e-6)      # plane z = 1, eye z = 4
    assert np.isinf(result.depth[~hit]).all() and (result.ids[~hit] == -1).all()
    assert result.depth.dtype == np.float32 and result.ids.dtype == np.int32


@pytest.mark.parametrize("camera_type", ["perspective", "orthographic"])
def test_mitsuba_rays_end_on_the_far_plane(mitsuba, camera_type):
    # A quad at eye z 4 + 8 = 12 lies beyond the far plane (10): no ray may reach it (the ray's
    # maxt set by name: a third positional argument of Ray3f is its time).
    result = mitsuba.render(_quad_scene(camera_type, z=-8.0, size=3.0))
    assert (result.ids == -1).all() and np.isinf(result.depth).all()
    assert (mitsuba.render(_quad_scene(camera_type, z=-5.0, size=3.0)).ids == 0).any()


@pytest.mark.parametrize("camera_type", ["perspective", "orthographic"])
def test_mitsuba_rays_start_on_the_near_plane(mitsuba, camera_type):
    from oracles.mitsuba_oracle import _sensor_frame, _sensor_rays, pixel_centres
    mi = mitsuba._import()
    mi_scene, _ = mitsuba.load(_quad_scene(camera_type))
    sensor = mi_scene.sensors()[0]
    origins, directions, maxt = _sensor_rays(mi, sensor, pixel_centres(WIDTH, HEIGHT) /
                                             [WIDTH, HEIGHT])
    eye, forward = _sensor_frame(sensor)
    np.testing.assert_allclose(eye, [0, 0, 4]) and np.testing.assert_allclose(forward, [0, 0, -1])
    np.testing.assert_allclose((origins - eye) @ forward, 1.0, rtol=1e-6)   # near = 1
    # maxt ends on the far plane (10): eye z of the end = near + maxt cos(theta)
    np.testing.assert_allclose(1.0 + maxt * (directions @ forward), 10.0, rtol=1e-6)


def test_mitsuba_vertical_fov_and_unmirrored_image(mitsuba):
    from oracles.mitsuba_oracle import _sensor_rays
    mi = mitsuba._import()
    mi_scene, _ = mitsuba.load(_quad_scene())
    corner = np.array([[0.5 / WIDTH, 0.5 / HEIGHT]])      # centre of pixel (row 0, col 0)
    _, d, _ = _sensor_rays(mi, mi_scene.sensors()[0], corner)
    slope = np.tan(np.radians(30.0))                        # fov_axis 'y': yfov 60 degrees
    expected = [-slope * WIDTH / HEIGHT * (1 - 1 / WIDTH), slope * (1 - 1 / HEIGHT), -1.0]
    np.testing.assert_allclose(d[0] / -d[0, 2], expected, rtol=1e-6)   # top left is -x, +y


def test_mitsuba_orthographic_half_height_is_ymag(mitsuba):
    from oracles.mitsuba_oracle import _sensor_rays
    mi = mitsuba._import()
    mi_scene, _ = mitsuba.load(_quad_scene("orthographic"))
    o, d, _ = _sensor_rays(mi, mi_scene.sensors()[0], np.array([[0.0, 0.0], [1.0, 1.0]]))
    np.testing.assert_allclose(o[:, :2], [[-2.0 * WIDTH / HEIGHT, 2.0],
                                          [2.0 * WIDTH / HEIGHT, -2.0]], rtol=1e-6)
    np.testing.assert_allclose(d, [[0, 0, -1], [0, 0, -1]], atol=1e-7)


def test_mitsuba_normals_are_the_counter_clockwise_geometric_normal(mitsuba):
    result = mitsuba.render(_quad_scene())
    np.testing.assert_allclose(result.normals[result.ids == 0],
                               [[0, 0, 1]] * (result.ids == 0).sum(), atol=1e-7)


def test_mitsuba_back_faces_are_culled(mitsuba):
    clockwise = mitsuba.render(_quad_scene(faces=((0, 2, 1), (0, 3, 2))))
    assert (clockwise.ids == -1).all()
    # A back face in front of a front face: the ray goes on and sees the farther front face.
    meshes = {"back": {"primitive": "triangles", "vertices": [[-1, -1, 1], [1, -1, 1], [0, 1, 1]],
                       "faces": [[0, 2, 1]]},
              "front": {"primitive": "triangles", "vertices": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]],
                        "faces": [[0, 1, 2]]}}
    nodes = [{"name": "back", "mesh": "back", "material": "m"},
             {"name": "front", "mesh": "front", "material": "m"}]
    result = mitsuba.render(_quad_scene(meshes=meshes, nodes=nodes))
    centre = result.ids[HEIGHT // 2, WIDTH // 2], result.depth[HEIGHT // 2, WIDTH // 2]
    assert centre[0] == 1 and centre[1] == pytest.approx(4.0, rel=1e-6)


def test_mitsuba_back_face_coplanar_with_a_front_face(mitsuba):
    # The bottom of a box (a back face from above) lies in the plane of a floor's top: the floor
    # must show, as under the reference's culling (rays traced again one instance at a time).
    nodes = [{"name": "box", "mesh": "cube", "material": "m",
              "transform": [{"translate": [0, 0.5, 0]}]},
             {"name": "floor", "mesh": "cube", "material": "m",
              "transform": [{"translate": [0, -0.1, 0]}, {"scale": [4, 0.2, 4]}]}]
    scene = parse_scene({"image": {"width": WIDTH, "height": HEIGHT},
                         "camera": {"type": "perspective", "position": [0.2, 0.05, 0.1],
                                    "target": [0.2, -1, 0.1], "up": [0, 0, -1], "near": 0.01,
                                    "yfov_deg": 60.0},
                         "meshes": {"cube": {"primitive": "cube", "size": 1.0}},
                         "materials": {"m": {}}, "nodes": nodes})
    result = mitsuba.render(scene)         # the eye is inside the box, above the floor
    assert (result.ids == 1).all()
    np.testing.assert_allclose(result.depth, 0.05, rtol=1e-5)


def test_mitsuba_ids_follow_the_depth_first_order_with_shared_meshes(mitsuba):
    tri = {"primitive": "triangles", "vertices": [[-0.2, -0.2, 0], [0.2, -0.2, 0], [0, 0.2, 0]],
           "faces": [[0, 1, 2]]}
    nodes = [{"name": "group", "transform": [{"translate": [-1.0, 0, 0]}]},
             {"name": "a", "parent": "group", "mesh": "tri", "material": "m"},
             {"name": "b", "parent": "a", "mesh": "tri", "material": "m",
              "transform": [{"translate": [0, 0.8, 0]}]},
             {"name": "c", "mesh": "tri", "material": "m", "transform": [{"translate": [1, 0, 0]}]}]
    scene = _quad_scene(meshes={"tri": tri}, nodes=nodes)
    mi = mitsuba._import()
    document, keys = mitsuba.scene_dict(mi, scene)
    assert sum(v["type"] == "shapegroup" for v in document.values() if isinstance(v, dict)) == 1
    assert sorted(keys.values()) == [0, 1, 2]
    # a (world x -1), b (a's child, 0.8 higher), c (x +1): ids 0, 1, 2 in depth-first order
    hits = mitsuba.trace(scene, _pixels_of(scene, [[-1.0, 0.0, 0.0], [-1.0, 0.8, 0.0],
                                                   [1.0, 0.0, 0.0]]))
    assert hits.ids.tolist() == [0, 1, 2]
    assert set(np.unique(mitsuba.render(scene).ids).tolist()) == {-1, 0, 1, 2}


def test_mitsuba_node_transform_composes_the_steps_in_the_order_written(mitsuba):
    from oracles.mitsuba_oracle import node_transform
    mi = mitsuba._import()
    parent = node_transform(mi, [("translate", (0.0, 0.0, -1.0))])
    steps = [("translate", (1.0, 2.0, 3.0)), ("rotate", ((0.0, 0.0, 2.0), 90.0)),
             ("scale", (2.0, 1.0, 1.0)), ("rotate_x", 180.0),
             ("matrix", ((1, 0, 0, 0), (0, 1, 0, 0.5), (0, 0, 1, 0), (0, 0, 0, 1)))]
    world = node_transform(mi, steps, parent)
    # (1, 0.5, 0): matrix -> (1, 1, 0); rotate_x 180 -> (1, -1, 0); scale -> (2, -1, 0);
    # rotate z 90 (axis not unit) -> (1, 2, 0); translate -> (2, 4, 3); parent -> (2, 4, 2)
    point = world @ mi.ScalarPoint3f(1.0, 0.5, 0.0)
    np.testing.assert_allclose(list(point), [2.0, 4.0, 2.0], atol=1e-6)
    # Mitsuba's own rotate expects a unit axis (hence the adapter's normalising): pinned.
    raw = mi.ScalarTransform4f().rotate([0.0, 0.0, 2.0], 90.0) @ mi.ScalarPoint3f(2.0, -1.0, 0.0)
    np.testing.assert_allclose(list(raw), [2.0, 4.0, 0.0], atol=1e-6)


def test_mitsuba_places_nodes_from_their_steps_not_the_reference_matrix(mitsuba):
    import dataclasses

    from oracles.mitsuba_oracle import drawn_instances
    mi = mitsuba._import()
    scene = _quad_scene(nodes=[{"name": "quad", "mesh": "quad", "material": "m",
                                "transform": [{"translate": [0.5, 0, 0]}]}])
    # The same node with the reference's matrix wiped: the adapter must not read it.
    child = dataclasses.replace(scene.root.children[0], parent_from_node=np.eye(4))
    wiped = dataclasses.replace(scene, root=dataclasses.replace(scene.root, children=[child]))
    (instance,) = drawn_instances(mi, wiped)
    matrix = np.array(instance.world_from_node.matrix, np.float64).reshape(4, 4)
    np.testing.assert_allclose(matrix[:3, 3], [0.5, 0.0, 0.0])


def _pixels_of(scene, points):
    """Film positions of world points for the test camera (eye at z = 4 looking down -z)."""
    points = np.asarray(points, float)
    slope = np.tan(np.radians(scene.camera.yfov_deg / 2))
    depth = scene.camera.position[2] - points[:, 2]
    x_ndc = points[:, 0] / (depth * slope * scene.width / scene.height)
    y_ndc = points[:, 1] / (depth * slope)
    return np.stack([(x_ndc + 1) / 2 * scene.width, (1 - y_ndc) / 2 * scene.height], axis=1)


def test_mitsuba_has_no_oblique_camera(mitsuba):
    with pytest.raises(NotSupported, match="oblique"):
        mitsuba.render(_quad_scene("oblique"))


def _python(code: str, env: dict) -> subprocess.CompletedProcess:
    """``code`` run by a Python process of its own at the project's root (Mitsuba's variant and
    Dr.Jit's cache are per process), with ``json`` and this module's ``_quad_scene`` imported."""
    code = "import json; from tests.oracles.test_mitsuba_oracle import _quad_scene; " + code
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                          timeout=300, env={**env, "PYTHONPATH": ROOT})


def _last_json(out: subprocess.CompletedProcess):
    """The JSON value of the last line that a :func:`_python` process printed."""
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_mitsuba_writes_its_kernel_cache_inside_the_work_tree(tmp_path):
    """With HOME an empty folder and no DRJIT_CACHE_DIR, an llvm render writes nothing there."""
    home = tmp_path / "home"
    home.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "DRJIT_CACHE_DIR"}
    env.update(HOME=str(home))
    out = _python("from oracles.mitsuba_oracle import MitsubaOracle, _ROOT;"
                  "o = MitsubaOracle(); ok, why = o.available(); "
                  "r = o.render(_quad_scene()) if ok else None;"
                  "import os; print(json.dumps([ok, why, os.environ['DRJIT_CACHE_DIR']]))", env)
    assert out.returncode == 0, out.stderr
    ok, why, cache = _last_json(out)
    if not ok:
        pytest.skip(f"oracle mitsuba not available: {why}")
    assert list(home.iterdir()) == []
    assert cache.startswith(ROOT) and os.path.isdir(cache)


# -- lighting: the direct integrator against the course's model ------------------------------------

def _ball(lights, width=40, height=30, material=None):
    return parse_scene({"image": {"width": width, "height": height},
                        "camera": {"type": "perspective", "position": [0.3, 0.5, 4],
                                   "target": [0, 0, 0], "yfov_deg": 40},
                        "lights": lights, "materials": {"m": material or {
                            "color": [0.9, 0.6, 0.3], "ambient": 0.2, "diffuse": 0.8}},
                        "meshes": {"s": {"primitive": "icosphere", "subdivisions": 2}},
                        "nodes": [{"name": "s", "mesh": "s", "material": "m"}]})


LIGHTS = {
    "directional": [{"type": "directional", "direction": [-0.3, -0.5, -1], "intensity": 0.9}],
    "point": [{"type": "point", "position": [1.5, 2, 2.5], "intensity": 6,
               "color": [1, 0.8, 0.6], "attenuation": [0, 0, 1]}],
    "ambient": [{"type": "ambient", "intensity": 0.7, "color": [0.5, 0.7, 1.0]}],
    "several": [{"type": "directional", "direction": [-0.3, -0.5, -1], "intensity": 0.4,
                 "color": [1, 0.2, 0.2]},
                {"type": "point", "position": [-1.5, 1, 2.5], "intensity": 3,
                 "color": [0.2, 1, 0.3], "attenuation": [0, 0, 1]},
                {"type": "ambient", "intensity": 0.3}],
}


@pytest.mark.parametrize("name", sorted(LIGHTS))
def test_mitsuba_direct_lighting_is_the_course_model_with_quadratic_falloff(mitsuba, name):
    from conformance.judging.mitsuba_checks import LAMBERT_MAX_REL, lambert
    measured = lambert(mitsuba, _ball(LIGHTS[name]))
    assert measured["lambert.pixels"] > 150
    assert measured["lambert.max_rel"] <= LAMBERT_MAX_REL      # measured: 7e-6 at most


@pytest.mark.parametrize("attenuation", [[1, 0, 0], [0, 1, 0], [0.5, 0, 1]])
def test_mitsuba_point_light_needs_the_quadratic_falloff(mitsuba, attenuation):
    lamp = [{"type": "point", "position": [1.5, 2, 2.5], "attenuation": attenuation}]
    with pytest.raises(NotSupported, match="1/d"):
        mitsuba.render_direct(_ball(lamp))


def test_mitsuba_point_light_k2_scales_the_intensity(mitsuba):
    from conformance.judging.mitsuba_checks import LAMBERT_MAX_REL, lambert
    lamp = [{"type": "point", "position": [1.5, 2, 2.5], "intensity": 6,
             "attenuation": [0, 0, 2.5]}]
    assert lambert(mitsuba, _ball(lamp))["lambert.max_rel"] <= LAMBERT_MAX_REL


@pytest.mark.parametrize("scale, why", [(1 / np.pi, "the 1/pi of Mitsuba's BSDF not undone"),
                                        (1.01, "intensity 1 % too strong")])
def test_mitsuba_lighting_check_fails_a_wrong_mapping(mitsuba, monkeypatch, scale, why):
    import oracles.mitsuba_oracle as module
    from conformance.judging.mitsuba_checks import LAMBERT_MAX_REL, lambert
    original = module.light_emitter

    def broken(light, scene):
        emitter, samples = original(light, scene)
        key = {"point": "intensity", "directional": "irradiance", "constant": "radiance"}[
            emitter["type"]]
        emitter[key] = {"type": "rgb", "value": (np.array(emitter[key]["value"]) * scale).tolist()}
        return emitter, samples
    monkeypatch.setattr(module, "light_emitter", broken)
    for name in ("directional", "point"):
        assert lambert(mitsuba, _ball(LIGHTS[name]))["lambert.max_rel"] > LAMBERT_MAX_REL, why


def _floor():
    return parse_scene({"image": {"width": 32, "height": 24},
                        "camera": {"type": "perspective", "position": [0, 1.5, 3],
                                   "target": [0, 0, 0], "yfov_deg": 50},
                        "materials": {"m": {"color": [0.9, 0.6, 0.3], "diffuse": 0.8}},
                        "meshes": {"f": {"primitive": "triangles",
                                         "vertices": [[-2, 0, -2], [2, 0, -2], [2, 0, 2],
                                                      [-2, 0, 2]],
                                         "faces": [[0, 2, 1], [0, 3, 2]]}},
                        "nodes": [{"name": "f", "mesh": "f", "material": "m"}]})


@pytest.mark.parametrize("scale, passes", [(1.0, True), (1.05, False), (1 / np.pi, False)])
def test_mitsuba_area_light_passes_the_welch_test_and_a_wrong_one_fails(mitsuba, scale, passes):
    # 1,024 samples a pixel on each side: measured p_min 0.0027 for the right light (threshold
    # 8.5e-6 after Sidak over 1,188 tests); 5 % too strong: 21 failing pixel-channels.
    import dataclasses

    from conformance.judging.mitsuba_checks import area_light
    from reference_impl.shading.extended import AreaLight
    if mitsuba.variant.startswith("scalar"):
        pytest.skip("per-sample estimates need the llvm variant")
    light = AreaLight((-0.5, 1.0, -0.5), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.9, 0.8), 2.0)
    wrong = dataclasses.replace(light, intensity=light.intensity * scale)
    numbers, result = area_light(mitsuba, _floor(), light, 1024, seed=0, oracle_light=wrong)
    assert numbers["area.pixels"] > 300 and result.passed is passes


def test_mitsuba_halo_thickness_matches_the_reference_ray_casting(mitsuba):
    from conformance.judging.mitsuba_checks import halo
    numbers = halo(mitsuba, _ball([]), 1.5, [1.0, 0.8, 0.2], [0.0, 0.0, 0.2])
    assert numbers["halo.pixels"] > 300 and numbers["halo.coverage_mismatch"] == 0
    assert numbers["halo.thickness_max_abs_over_size"] < 1e-5     # measured 1.3e-6 (float32)
    assert numbers["halo.colour_max_abs"] < 1e-5


def test_mitsuba_antialiasing_matches_the_reference_supersampling(mitsuba):
    import dataclasses

    from conformance.judging.mitsuba_checks import antialiasing
    from conformance.scenes import scene
    small = dataclasses.replace(scene("scene_graph"), width=40, height=30)
    numbers, result = antialiasing(mitsuba, small, samples=64, spp=256, renders=8)
    assert numbers["aa.edge_pixels"] > 50 and result.passed, numbers


def test_mitsuba_scalar_variant_gives_the_same_geometry():
    """The fallback variant (one ray at a time) in a process of its own: variants are global."""
    out = _python("import oracles.mitsuba_oracle as mo;"
                  "mo._variant_choice = ('scalar_rgb', 'scalar_rgb');"
                  "r = mo.MitsubaOracle().render(_quad_scene(z=1.0));"
                  "print(json.dumps([int((r.ids == 0).sum()), float(r.depth[r.ids == 0].max())]))",
                  dict(os.environ))
    if out.returncode != 0 and "No module named 'mitsuba'" in out.stderr:
        pytest.skip("mitsuba is not installed")
    assert out.returncode == 0, out.stderr
    covered, deepest = _last_json(out)
    assert covered > 50 and deepest == pytest.approx(3.0, rel=1e-6)


def test_mitsuba_refuses_a_clip_region(mitsuba):
    from conformance.scenes import scene
    with pytest.raises(NotSupported, match="clip"):
        mitsuba.render(scene("gl_clip_convex"))


def test_mitsuba_facet_normals_are_its_geometric_normals(mitsuba):
    """The adapter's facet normals (from the preliminary hit's triangle) equal Mitsuba's si.n."""
    from oracles.mitsuba_oracle import _intersect, _sensor_rays, pixel_centres
    if mitsuba.variant.startswith("scalar"):
        pytest.skip("the comparison traces the rays as one llvm array")
    mi = mitsuba._import()
    scene = _quad_scene(nodes=[{"name": "quad", "mesh": "quad", "material": "m",
                                "transform": [{"rotate": {"axis": [1, 1, 0], "degrees": 40.0}}]}])
    mi_scene, lookup = mitsuba.load(scene)
    o, d, maxt = _sensor_rays(mi, mi_scene.sensors()[0], pixel_centres(WIDTH, HEIGHT) /
                              [WIDTH, HEIGHT])
    t, ids, normals, _ = _intersect(mi, mi_scene, lookup, o, d, maxt)
    hit = ids == 0
    assert hit.sum() > 50
    ray = mi.Ray3f(mi.Point3f(*(mi.Float(c.astype(np.float32)) for c in o.T)),
                   mi.Vector3f(*(mi.Float(c.astype(np.float32)) for c in d.T)))
    si_n = np.array(mi_scene.ray_intersect(ray).n, np.float64).reshape(3, -1).T
    np.testing.assert_allclose(si_n[hit], normals[hit], atol=1e-6)
    assert np.abs(normals[hit] - normals[hit][0]).max() < 1e-6    # one plane, tilted
    assert abs(normals[hit][0][2]) < 0.9


def test_mitsuba_mirrored_node_is_culled_by_its_world_winding(mitsuba):
    # scale x by -1: the counter-clockwise quad becomes clockwise seen from the camera.
    from reference_impl.pipeline import render
    scene = _quad_scene(nodes=[{"name": "quad", "mesh": "quad", "material": "m",
                                "transform": [{"scale": [-1, 1, 1]}]}])
    assert (render(scene).ids == -1).all()
    assert (mitsuba.render(scene).ids == -1).all()


def _textured_quad(filter, uv_high=1.0, wrap="repeat"):
    """A 2 x 2 checkerboard on a quad filling a 4 x 4 orthographic view, uv 0 .. uv_high."""
    quad = {"primitive": "triangles",
            "vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]],
            "faces": [[0, 1, 2], [0, 2, 3]],
            "uv": [[0, 0], [uv_high, 0], [uv_high, uv_high], [0, uv_high]]}
    material = {"color": [1.0, 1.0, 1.0], "texture": {
        "checkerboard": {"size": [2, 2], "squares": [2, 2],
                         "colors": [[0.9, 0.1, 0.2], [0.1, 0.3, 0.8]]},
        "filter": filter, "wrap": wrap}}
    scene = _quad_scene("orthographic", material=material, meshes={"quad": quad}, width=4,
                        height=4)
    camera = dict(position=[0, 0, 4], target=[0, 0, 0], ymag=1.0)
    import dataclasses
    return dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, **camera))


def test_mitsuba_texture_nearest_v_up_row_zero_at_the_top(mitsuba):
    scene = _textured_quad("nearest")
    image = scene.materials["m"].texture.image
    colour = mitsuba.render(scene).color
    # Each texel covers 2 x 2 pixels; the image's row 0 (v = 1) at the top of the render.
    expected = np.repeat(np.repeat(image, 2, axis=0), 2, axis=1)
    np.testing.assert_allclose(colour, expected, atol=1e-6)


def test_mitsuba_texture_repeat_wraps_every_unit(mitsuba):
    scene = _textured_quad("nearest", uv_high=2.0)
    image = scene.materials["m"].texture.image
    np.testing.assert_allclose(mitsuba.render(scene).color, np.tile(image, (2, 2, 1)), atol=1e-6)


def test_mitsuba_texture_bilinear_texel_centres(mitsuba):
    # Pixel (0, 0) is at u = 1/8, v = 7/8: a quarter texel left of and above texel (0, 0)'s
    # centre, so with repeat 3/4 of it along each axis and 1/4 of its wrapped neighbours:
    # 0.75^2 + 0.25^2 = 0.625 of texel (0, 0)'s colour and 0.375 of the other.
    scene = _textured_quad("bilinear")
    image = scene.materials["m"].texture.image
    colour = mitsuba.render(scene).color
    np.testing.assert_allclose(colour[0, 0], 0.625 * image[0, 0] + 0.375 * image[0, 1],
                               atol=1e-6)
    np.testing.assert_allclose(colour[1, 1], 0.625 * image[0, 0] + 0.375 * image[0, 1],
                               atol=1e-6)       # u = v' = 3/8: the mirror image of (0, 0)


def test_mitsuba_uv_flips_v():
    from oracles.mitsuba_oracle import mitsuba_uv
    assert mitsuba_uv([[0.25, 1.0], [0.5, -0.5]]).tolist() == [[0.25, 0.0], [0.5, 1.5]]


def _edge_near_a_centre(offset):
    """A square whose left edge lies 1/64 px right of a column of pixel centres, the scene
    moved by ``offset`` along x (camera too): the reference covers none of those centres."""
    x0 = -0.46875 + 0.0009765625                 # 16 px a unit: 1/64 px past the centre
    vertices = [[x + offset, y, 0.0] for x, y in ((x0, -0.5), (0.5, -0.5), (0.5, 0.5),
                                                  (x0, 0.5))]
    return parse_scene({
        "image": {"width": 32, "height": 32},
        "camera": {"type": "orthographic", "position": [offset, 0, 3],
                   "target": [offset, 0, 0], "ymag": 1.0, "near": 0.5, "far": 10.0},
        "meshes": {"sq": {"primitive": "triangles", "vertices": vertices,
                          "faces": [[0, 1, 2], [0, 2, 3]]}},
        "nodes": [{"name": "sq", "mesh": "sq", "shading": "unlit"}]})


def test_mitsuba_float32_geometry_not_supported(mitsuba, monkeypatch):
    """Moved 1.2345678e4.5 along x, the scene is refused with its bound; at 123 it is drawn
    as the reference draws it; and the refusal is needed: let through, Mitsuba covers the
    16 centres the edge passes 1/64 px from."""
    import oracles.float32_reach as reach
    far = 1.2345678 * 10 ** 4.5
    with pytest.raises(NotSupported, match=r"float32: a hit may be off by 0\.298 px, over "
                                           r"0\.00390625 px"):
        mitsuba.render(_edge_near_a_centre(far))
    near = mitsuba.render(_edge_near_a_centre(123.45678))
    assert (near.ids[:, 8] == -1).all() and (near.ids[8:24, 9] == 0).all()
    monkeypatch.setattr(reach, "TOLERANCE_PX", np.inf)
    assert (mitsuba.render(_edge_near_a_centre(far)).ids[:, 8] == 0).sum() == 16
