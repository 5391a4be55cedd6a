"""SHADE-02 Gouraud and SHADE-03 Phong shading: what they need beyond flat shading.

Both start from vertex normals, the normalised mean of the normals of the faces around each
vertex (Gouraud 1971). Gouraud lights the vertices and interpolates the colours; Phong (1973)
interpolates the normals and lights every pixel, which catches a highlight inside a facet that
Gouraud's vertex colours miss.

Interpolation across a triangle is perspective-correct (barycentrics of 1/w, as OpenGL's
``smooth``): the course describes it along edges then along the scan line, which is the same
thing in screen space under a parallel projection and its perspective-correct counterpart under
a perspective one.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import check_faces, finite_array


def vertex_normals(vertices, faces, check_input: bool = True) -> np.ndarray:
    """Unit normal of each vertex: the mean of its faces' unit normals, renormalised.

    A triangle counts as one face (so a quad split in two counts twice at its diagonal). A
    vertex whose faces' normals cancel (a sheet folded flat) or that no face uses gets a zero
    normal; callers fall back on the face normal there.

    >>> v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    >>> np.round(vertex_normals(v, np.array([[0, 2, 1], [0, 1, 3]])) * np.sqrt(2), 6).tolist()[0]
    [0.0, -1.0, -1.0]

    ``check_input=False`` skips the checks (finite vertices, faces indexing them) for a caller
    that has made them: the pipeline, whose meshes the loader checked.
    """
    if check_input:
        vertices = finite_array(vertices, "vertices", shape=(None, 3))
        faces = check_faces(faces, len(vertices))
    faces = np.asarray(faces, dtype=np.int64)
    corners = vertices[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    unit = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
    total = np.zeros_like(vertices)
    for k in range(3):
        np.add.at(total, faces[:, k], unit)
    length = np.linalg.norm(total, axis=1, keepdims=True)
    return np.divide(total, length, out=np.zeros_like(total), where=length > 1e-12)


def interpolate(weights: np.ndarray, corner_values: np.ndarray) -> np.ndarray:
    """Values at pixels from (N, 3) barycentric weights and (N, 3, K) corner values."""
    return np.einsum("nk,nkc->nc", weights, corner_values)
