"""Illumination inside the pipeline: the model's colour at points (LIGHT-01..08 through
``reference_impl.shading.lighting``), the view vectors (LIGHT-06) and the corner values of
smooth and textured faces (SHADE-02/03/04).

Its inputs come from checked stages (the scene's lights at ``render``'s boundary, geometry
within the coordinate limits), so the model's own input checks are skipped.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError
from reference_impl.scene.model import Camera
from reference_impl.shading.lighting import illumination_terms
from reference_impl.shading.smooth import vertex_normals


def corner_values_of(scene, instance, corners, normals, faces, eye):
    """(T, 3, 11) corner values of one mesh instance: colour, shading normal, added, uv.

    ``corners`` (T, 3, 3) and unit ``normals`` (T, 3) are those of its faces with an area,
    ``faces`` (T, 3) their vertex indices, ``eye`` the homogeneous point the view vectors
    point to. Gouraud and Phong corners get the vertex normals and the model's colour there
    (Phong's colour is replaced per pixel later); a textured flat face gets only its uv.

    >>> from reference_impl.scene.examples import one_triangle
    >>> from reference_impl.scene.graph import instances
    >>> scene = one_triangle(shading="gouraud")
    >>> mesh = scene.meshes["triangle"]
    >>> values = corner_values_of(scene, instances(scene)[0], mesh.vertices[mesh.faces],
    ...                           np.array([[0, 0, 1.0]]), mesh.faces, np.array([0, 0, 5, 1.0]))
    >>> values.shape, values[0, 0, 0:3].tolist(), values[0, 0, 3:6].tolist()  # Ia ka C, N
    ((1, 3, 11), [0.5, 0.25, 0.0], [0.0, 0.0, 1.0])
    """
    mesh, material = scene.meshes[instance.mesh], scene.materials[instance.material]
    face_normals = np.repeat(normals[:, None], 3, axis=1)
    corner_normals = face_normals
    if instance.shading in ("gouraud", "phong"):
        smooth = vertex_normals(_vertices_of(corners, faces, len(mesh.vertices)), faces,
                                check_input=False)[faces]
        # A corner whose faces' normals cancel has no vertex normal: use its face's.
        corner_normals = np.where(np.any(smooth != 0, axis=2, keepdims=True), smooth,
                                  face_normals)
        # gouraud: the model at the vertices (phong: replaced per pixel after the Z-test)
        points = corners.reshape(-1, 3)
        colors, added = (c.reshape(corners.shape) for c in lit(
            points, corner_normals.reshape(-1, 3), towards_viewer(eye, points), material,
            scene.lights))
    else:       # a textured flat or unlit face: its colours come from FaceShading
        colors, added = np.zeros_like(corners), np.zeros_like(corners)
    uv = np.zeros(corners.shape[:2] + (2,))
    if material.texture is not None:
        if mesh.uv is None:
            raise InvalidInputError(f"node {'/'.join(instance.path)}: material "
                                    f"{instance.material!r} has a texture but mesh "
                                    f"{instance.mesh!r} has no uv coordinates")
        uv = mesh.uv[faces]
    return np.concatenate([colors, corner_normals, added, uv], axis=2)


def lit(points, normals, to_viewer, material, lights):
    """(colour, added) at points: the whole model, or for a textured material its two parts.

    A texel multiplies only what the surface's colour reflects (OpenGL's modulate with a separate
    specular colour), so a textured material keeps the two parts apart, each clipped to [0, 1].

    >>> from reference_impl.scene.model import Light, Material
    >>> up = np.array([[0.0, 0.0, 1.0]])
    >>> clay = Material(color=(1.0, 0.5, 0.0), ambient=1.0)
    >>> colour, added = lit(np.zeros((1, 3)), up, up, clay, [Light("ambient", intensity=0.5)])
    >>> colour.tolist(), added.tolist()
    ([[0.5, 0.25, 0.0]], [[0.0, 0.0, 0.0]])
    """
    reflected, added = illumination_terms(points, normals, to_viewer, material, lights,
                                          check_input=False)
    if material.texture is None:
        return np.clip(reflected + added, 0, 1), np.zeros_like(added)
    return np.clip(reflected, 0, 1), np.clip(added, 0, 1)


def towards_viewer(eye: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Unit vectors from points to the centre of projection (a direction when w = 0); a point
    at the centre itself has none (zero): only faces through the eye, culled edge-on, have one.

    >>> towards_viewer(np.array([0.0, 0, 2, 1]), np.array([[0.0, 0, 0], [0, 0, 2]])).tolist()
    [[0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]
    """
    to_viewer = eye[:3] - eye[3] * points
    length = np.linalg.norm(to_viewer, axis=1, keepdims=True)
    return np.divide(to_viewer, length, out=np.zeros_like(to_viewer), where=length > 0)


def _vertices_of(corners: np.ndarray, faces: np.ndarray, count: int) -> np.ndarray:
    """World positions of a mesh's vertices, from the corners of its (kept) faces."""
    vertices = np.zeros((count, 3))
    vertices[faces.ravel()] = corners.reshape(-1, 3)
    return vertices


def lighting_viewer(camera: Camera, eye: np.ndarray) -> np.ndarray:
    """Where the lighting's view vectors point (LIGHT-06): the centre of projection ``eye``, or
    for an infinite viewer the camera's backward axis, a point at infinity (w = 0).

    >>> from reference_impl.scene.model import Camera
    >>> camera = Camera("perspective", (0, 0, 4), (0, 0, 0), viewer="infinite")
    >>> lighting_viewer(camera, np.array([0, 0, 4, 1.0]))
    array([0., 0., 1., 0.])
    """
    if camera.viewer == "infinite" and eye[3] != 0:
        backward = np.subtract(camera.position, camera.target)
        return np.append(backward / np.linalg.norm(backward), 0.0)
    return eye
