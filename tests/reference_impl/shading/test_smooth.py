"""SHADE-02 Gouraud and SHADE-03 Phong shading: vertex normals, interpolation, the pipeline."""
from __future__ import annotations

import numpy as np
import pytest

from reference_impl.scene.primitives import icosphere
from reference_impl.shading.smooth import interpolate, vertex_normals


def test_vertex_normals_icosahedron_are_radial():
    # Every vertex of an icosahedron has five congruent faces around it: the mean is radial.
    vertices, faces = icosphere(0)
    expected = vertices / np.linalg.norm(vertices, axis=1, keepdims=True)
    np.testing.assert_allclose(vertex_normals(vertices, faces), expected, atol=1e-12)


def test_vertex_normals_literal_corner_of_two_faces():
    # Faces in the planes z = 0 (normal -z) and y = 0 (normal -y) share the edge 0-1.
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    normals = vertex_normals(vertices, [[0, 2, 1], [0, 1, 3]])
    s = 1 / np.sqrt(2)
    np.testing.assert_allclose(normals, [[0, -s, -s], [0, -s, -s], [0, 0, -1], [0, -1, 0]],
                               atol=1e-15)


def test_vertex_normals_cancelling_and_unused_vertices_are_zero():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], float)
    normals = vertex_normals(vertices, [[0, 1, 2], [0, 2, 1]])       # a sheet folded flat
    np.testing.assert_array_equal(normals, np.zeros((4, 3)))


def test_interpolate_literal():
    weights = np.array([[0.5, 0.25, 0.25]])
    corners = np.array([[[1.0, 0.0], [0.0, 4.0], [2.0, 8.0]]])
    np.testing.assert_allclose(interpolate(weights, corners), [[1.0, 3.0]])


def _scene(shading, light, subdivisions=2, specular=0.6):
    from reference_impl.scene.loader import parse_scene
    meshes = {"plane": {"primitive": "triangles",
                        "vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]],
                        "faces": [[0, 1, 2], [0, 2, 3]]}}
    if subdivisions is not None:
        meshes["ball"] = {"primitive": "icosphere", "subdivisions": subdivisions}
    return parse_scene({
        "image": {"width": 64, "height": 64},
        "camera": {"type": "perspective", "position": [0, 0, 5], "target": [0, 0, 0],
                   "yfov_deg": 30.0},
        "lights": [{"type": "ambient", "intensity": 1.0}, light],
        "materials": {"m": {"color": [0.2, 0.5, 0.9], "ambient": 0.1, "diffuse": 0.7,
                            "specular": specular, "shininess": 30.0}},
        "meshes": meshes,
        "nodes": [{"name": "n", "mesh": "ball" if subdivisions is not None else "plane",
                   "material": "m", "shading": shading}]})


DIRECTIONAL = {"type": "directional", "direction": [0.3, -0.2, -1.0]}
POINT = {"type": "point", "position": [1.5, 2.0, 4.0]}


def test_render_planar_mesh_flat_gouraud_phong_agree():
    # Every vertex normal of a plane is its face normal, and a directional light's diffuse term
    # is the same all over it (no specular: that depends on the view vector, which varies).
    from reference_impl.pipeline import render
    colours = {shading: render(_scene(shading, DIRECTIONAL, None, specular=0.0)).color
               for shading in ("flat", "gouraud", "phong")}
    np.testing.assert_allclose(colours["gouraud"], colours["flat"], atol=1e-6)
    np.testing.assert_allclose(colours["phong"], colours["flat"], atol=1e-6)


def test_render_phong_catches_the_highlight_gouraud_misses():
    from reference_impl.pipeline import render
    phong = render(_scene("phong", POINT)).color.max()
    gouraud = render(_scene("gouraud", POINT)).color.max()
    flat = render(_scene("flat", POINT)).color.max()
    assert phong > gouraud + 0.1 and phong > 0.9
    assert flat > 0   # all three draw the sphere


def test_render_smooth_normals_are_unit_and_colours_finite():
    from reference_impl.pipeline import render
    for shading in ("gouraud", "phong"):
        result = render(_scene(shading, POINT))
        hit = result.ids == 0
        np.testing.assert_allclose(np.linalg.norm(result.normals[hit], axis=1), 1, atol=1e-6)
        assert np.isfinite(result.color).all()


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_render_folded_sheet_falls_back_on_face_normals(shading):
    from reference_impl.pipeline import render
    from reference_impl.scene.loader import parse_scene
    scene = parse_scene({
        "image": {"width": 8, "height": 8},
        "camera": {"type": "orthographic", "position": [0, 0, 5], "target": [0, 0, 0]},
        "lights": [DIRECTIONAL],
        "meshes": {"fold": {"primitive": "triangles",
                            "vertices": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]],
                            "faces": [[0, 1, 2], [0, 2, 1]]}},
        "nodes": [{"name": "f", "mesh": "fold", "shading": shading}]})
    result = render(scene)
    hit = result.ids == 0
    assert hit.any() and np.isfinite(result.color).all()
    np.testing.assert_allclose(result.normals[hit], np.tile([0, 0, 1], (hit.sum(), 1)), atol=1e-6)
