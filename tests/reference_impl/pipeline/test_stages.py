"""The pipeline's stages one by one: what each promises its neighbours (bit-identical products,
bounds that hold, checks made once at the boundary)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from reference_impl import limits
from reference_impl.errors import InvalidInputError
from reference_impl.geometry.transforms import to_homogeneous
from reference_impl.pipeline import camera_matrices, check_scene, render
from reference_impl.pipeline.screen import _bound_of_all, _inside, _vertex_error, check_fragments
from reference_impl.pipeline.world import (
    WorldTriangles,
    _transformed,
    cross_of_columns,
    stacked_product,
    unit_normals,
)
from reference_impl.scene.examples import one_triangle
from reference_impl.scene.model import Camera, Light, Material
from reference_impl.shading.lighting import illumination_terms
from reference_impl.shading.smooth import vertex_normals
from reference_impl.visibility.backface import front_facing_mesh
from reference_impl.visibility.zbuffer import zbuffer

RNG = np.random.default_rng(20261216)


@pytest.mark.parametrize("count", [1, 2, 3, 4, 5, 7, 3 << 5])
def test_stacked_product_row_independent_of_its_neighbours(count):
    rows = RNG.normal(size=(count, 4)) * 10.0 ** RNG.integers(-3, 4, size=(count, 1))
    matrix = RNG.normal(size=(4, 4))
    product = stacked_product(rows, matrix)
    # The padded last stack computes its rows as a full stack does: each row alone, bit for bit.
    assert np.array_equal(product, np.vstack([stacked_product(rows[i:i + 1], matrix)
                                              for i in range(count)]))
    np.testing.assert_allclose(product, rows @ matrix.T, rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize("exponent", [-3, 0, 5])
def test_stacked_product_perspective_w_is_the_negated_eye_depth_bit_for_bit(exponent):
    # screen_triangles reads a perspective camera's eye depth off clip w: the same products
    # negated, summed in the same order, whatever the camera.
    points = RNG.normal(size=(3001, 3)) * 10.0 ** exponent
    for position in RNG.normal(size=(5, 3)) * 10.0 ** exponent:
        camera = Camera("perspective", tuple(position), tuple(RNG.normal(size=3)), yfov_deg=37.0)
        camera_from_world, ndc_from_camera = camera_matrices(camera, 64, 48)
        ndc_from_world = ndc_from_camera @ camera_from_world
        assert np.array_equal(ndc_from_world[3], -camera_from_world[2])
        homogeneous = to_homogeneous(points)
        assert np.array_equal(stacked_product(homogeneous, ndc_from_world)[:, 3],
                              -stacked_product(homogeneous, camera_from_world)[:, 2])


@pytest.mark.parametrize("translation", [(0.0, 0, 0), (1.5, -2e3, 7e-3), (1e30, 0, -1e-30)])
def test_transformed_translation_equals_the_product_bit_for_bit(translation):
    points = RNG.normal(size=(1001, 3)) * 10.0 ** RNG.integers(-5, 6, size=(1001, 1))
    world_from_object = np.eye(4)
    world_from_object[:3, 3] = translation
    expected = stacked_product(to_homogeneous(points), world_from_object)[:, :3]
    assert np.array_equal(_transformed(points, world_from_object), expected)


@pytest.mark.parametrize("exponent", [-3, 0, 30, 90])
def test_bound_of_all_bounds_every_vertex_error(exponent):
    points = RNG.normal(size=(301, 3)) * 10.0 ** exponent
    points[RNG.integers(0, 301, 20)] *= RNG.uniform(0, 1e-3, size=(20, 1))
    matrix = RNG.normal(size=(4, 4)) * 10.0 ** RNG.integers(-2, 3, size=(4, 4))
    homogeneous = to_homogeneous(points)
    assert _bound_of_all(points, matrix) >= _vertex_error(homogeneous, matrix).max()


def test_inside_literal():
    clip = np.array([[0.0, 0, 0, 1], [2, 0, 0, 1], [-1, -1, -1, 1], [0, 0, 1.5, 1]])
    planes = np.array([[1.0, 0, 0, 1], [-1, 0, 0, 1], [0, 0, -1, 1]])     # -w <= x <= w, z <= w
    assert _inside(clip, planes).tolist() == [True, False, True, False]


def test_inside_equals_the_plane_products():
    # Small integers: every product and sum is exact, so the two must agree everywhere.
    clip = RNG.integers(-4, 5, size=(500, 4)).astype(float)
    planes = RNG.integers(-2, 3, size=(6, 4)).astype(float)
    assert np.array_equal(_inside(clip, planes), np.all(clip @ planes.T >= 0, axis=1))
    assert _inside(clip, np.zeros((1, 4))).all()      # a plane of zeros keeps every point


def test_check_input_false_changes_no_result():
    vertices = RNG.normal(size=(40, 3))
    faces = RNG.integers(0, 40, size=(60, 3))
    eye = np.array([0.3, -0.2, 4.0, 1.0])
    assert np.array_equal(to_homogeneous(vertices), to_homogeneous(vertices, check_input=False))
    assert np.array_equal(front_facing_mesh(vertices, faces, eye),
                          front_facing_mesh(vertices, faces, eye, check_input=False))
    assert np.array_equal(vertex_normals(vertices, faces),
                          vertex_normals(vertices, faces, check_input=False))
    normals = vertices / np.linalg.norm(vertices, axis=1, keepdims=True)
    lights = [Light("ambient", intensity=0.2), Light("point", position=(1.0, 2.0, 3.0)),
              Light("spot", position=(0.0, 0.0, 3.0), direction=(0.0, 0.0, -1.0))]
    material = Material(specular=0.5)
    for checked, unchecked in zip(
            illumination_terms(vertices, normals, normals, material, lights),
            illumination_terms(vertices, normals, normals, material, lights, check_input=False)):
        assert np.array_equal(checked, unchecked)


@pytest.mark.parametrize("light, named", [
    (Light("directional", direction=(0.0, 0.0, 0.0)), "light.direction: a zero vector"),
    (Light("point", position=(0.0, float("nan"), 1.0)), "light.position: expected finite"),
    (Light("spot", position=(0.0, 0.0, 1.0), direction=(0.0, 0.0, -1.0),
           attenuation=(0.0, 0.0, 0.0)), "light.attenuation: expected k0, k1, k2 >= 0"),
])
def test_render_refuses_a_bad_light_built_in_code(light, named):
    scene = dataclasses.replace(one_triangle(), lights=[Light("ambient"), light])
    with pytest.raises(InvalidInputError, match=f"one_triangle: render: lights\\[1\\]: {named}"):
        render(scene)
    with pytest.raises(InvalidInputError, match=f"lights\\[1\\]: {named}"):
        check_scene(scene)


def test_render_vertex_at_the_eye_gives_no_nan():
    # A Gouraud face through the centre of projection is culled edge-on; its corner at the eye
    # has no view vector, which must not make the face's neighbours' colours NaN.
    scene = one_triangle(shading="gouraud")
    mesh = scene.meshes["triangle"]
    vertices = np.vstack([mesh.vertices, [[0.0, 0.0, 5.0]]])
    faces = np.array([[0, 1, 2], [0, 1, 3]])
    scene = dataclasses.replace(scene, meshes={"triangle": dataclasses.replace(
        mesh, vertices=vertices, faces=faces)})
    result = render(scene)
    assert np.isfinite(result.color).all() and (result.ids == 0).sum() == 1


def test_check_fragments_boxes_are_the_zbuffers():
    screen = RNG.uniform(-4, 36, size=(200, 3, 2))
    inv_w, depth_over_w = RNG.uniform(0.5, 1, size=(200, 3)), RNG.uniform(1, 2, size=(200, 3))
    bounds = check_fragments(screen, 32, 24)
    given = zbuffer(screen, inv_w, depth_over_w, 32, 24, bounds=bounds)
    found = zbuffer(screen, inv_w, depth_over_w, 32, 24)
    assert np.array_equal(given.triangle, found.triangle) and np.array_equal(given.depth,
                                                                             found.depth)


def test_check_fragments_refuses_over_the_limit(monkeypatch):
    monkeypatch.setattr(limits, "MAX_FRAGMENTS", 15)
    with pytest.raises(InvalidInputError, match="16 candidate pixels to rasterise, over "
                                                "MAX_FRAGMENTS"):
        check_fragments(np.array([[[0, 0], [4, 0], [0, 4.0]]]), 8, 8)


@pytest.mark.parametrize("change, named", [
    ({"faces": np.array([[0, 1, 3]])}, "mesh 'triangle': faces: expected a Tx3 array of vertex "
                                       "indices in \\[0, 3\\)"),
    ({"uv": np.zeros((2, 2))}, "mesh 'triangle': uv: expected one \\(u, v\\) a vertex"),
])
def test_render_refuses_a_bad_mesh_built_in_code(change, named):
    scene = one_triangle()
    mesh = dataclasses.replace(scene.meshes["triangle"], **change)
    with pytest.raises(InvalidInputError, match=f"one_triangle: render: {named}"):
        render(dataclasses.replace(scene, meshes={"triangle": mesh}))


def test_cross_of_columns_equals_np_cross_and_norm_bit_for_bit():
    # The face normals of flat shading, by column: np.cross's products, and np.linalg.norm's
    # length of the scaled cross product, over many magnitudes.
    corners = RNG.normal(size=(5000, 3, 3)) * 10.0 ** RNG.integers(-6, 7, size=(5000, 1, 1))
    cross, length = cross_of_columns(*([corners[:, k, axis] for axis in range(3)]
                                       for k in range(3)))
    expected = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    largest = np.abs(expected).max(axis=1, keepdims=True)
    expected = expected / largest
    np.testing.assert_array_equal(np.stack(cross, axis=1), expected)
    np.testing.assert_array_equal(length, np.linalg.norm(expected, axis=1))
    np.testing.assert_array_equal(unit_normals(corners), expected / length[:, None])


def test_corner_columns_are_the_corners_and_their_mean_the_centres():
    vertices = np.asfortranarray(RNG.normal(size=(50, 3)) * 1e3)
    faces = RNG.integers(0, 50, size=(40, 3))
    world = WorldTriangles(vertices, faces, np.zeros(40, np.int64), np.zeros(40, np.int64),
                           np.ones(40), None)
    seen = np.array([3, 0, 17, 39])
    columns = world.corner_columns(seen)
    corners = world.corners_of(seen)
    np.testing.assert_array_equal(np.stack([np.stack(c, axis=1) for c in columns], axis=1),
                                  corners)
    centres = np.stack([(columns[0][a] + columns[1][a] + columns[2][a]) / 3 for a in range(3)],
                       axis=1)
    np.testing.assert_array_equal(centres, corners.mean(axis=1))      # FaceShading's centres


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_render_normals_flat_faces_from_the_table_smooth_ones_per_pixel(shading):
    # A flat square facing the camera beside a smooth one turned 60 degrees about its left edge:
    # the normal image (made when read) takes the flat face's normal from the faces' table and
    # the smooth face's, pixel by pixel, from its interpolated corner normals.
    from reference_impl.scene.loader import parse_scene
    square = {"primitive": "triangles", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
              "faces": [[0, 1, 2], [0, 2, 3]]}
    scene = parse_scene({
        "image": {"width": 8, "height": 4},
        "camera": {"type": "orthographic", "position": [1, 0.5, 5], "target": [1, 0.5, 0],
                   "ymag": 0.5},
        "lights": [{"type": "directional", "direction": [0, 0, -1]}],
        "meshes": {"square": square},
        "nodes": [{"name": "flat", "mesh": "square", "shading": "flat"},
                  {"name": "smooth", "mesh": "square", "shading": shading,
                   "transform": [{"translate": [1, 0, 0]}, {"rotate_y": 60.0}]}]})
    result = render(scene)
    assert result.ids.tolist() == [[0] * 4 + [1] * 2 + [-1] * 2] * 4   # x from 1 to 1.5
    turned = [np.sin(np.radians(60)), 0, 0.5]                           # (0, 0, 1) turned
    np.testing.assert_array_equal(result.normals[:, :4], np.tile([0, 0, 1], (4, 4, 1)))
    np.testing.assert_allclose(result.normals[:, 4:6], np.tile(turned, (4, 2, 1)), atol=1e-6)
    np.testing.assert_array_equal(result.normals[:, 6:], 0)


def test_render_triangle_ids_are_mesh_face_indices():
    """Each pixel's triangle id is the index of its face in the mesh's own faces, also where a
    degenerate face (dropped by the smooth shading's corner values) comes first, and each row of
    the rasterised triangles carries its (instance, face)."""
    from reference_impl.pipeline import render
    from reference_impl.scene.model import Camera, Material, Mesh, Node, Scene
    vertices = np.array([[-1.0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]])
    faces = np.array([[0, 0, 1], [0, 1, 2], [0, 2, 3]])       # face 0 has no area
    for shading in ("flat", "gouraud"):
        scene = Scene(8, 8, Camera("orthographic", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0), ymag=1.0),
                      Node("<root>", children=[Node("a", mesh="quad", shading=shading),
                                               Node("b", mesh="quad", shading=shading,
                                                    parent_from_node=np.diag([1, 1, 1, 1.0]))]),
                      {"quad": Mesh("quad", vertices, faces)}, {"default": Material()})
        result = render(scene)
        assert set(np.unique(result.triangle_ids).tolist()) == {1, 2}, shading
        assert result.triangle_ids[6, 6] == 1 and result.triangle_ids[1, 1] == 2   # either side
        np.testing.assert_array_equal(result.triangle_ids >= 0, result.ids >= 0)
        assert sorted(map(tuple, result.triangle_keys.tolist())) == [(0, 1), (0, 2), (1, 1),
                                                                     (1, 2)]
        assert result.triangle_planes.shape == (4, 3, 2)
