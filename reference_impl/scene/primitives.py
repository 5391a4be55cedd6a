"""Built-in meshes: triangle, quad, cube, icosphere. Faces counter-clockwise seen from outside."""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_scalar, integer_scalar


def cube(size: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned cube centred at the origin, 12 outward-facing triangles."""
    size = finite_scalar(size, "size")
    if size <= 0:
        raise InvalidInputError(f"size: expected a positive number, got {size}")
    h = size / 2
    vertices = np.array([[x, y, z] for x in (-h, h) for y in (-h, h) for z in (-h, h)])
    # Each face as a quad (a, b, c, d) counter-clockwise seen from outside, split along a-c.
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    faces = [(a, b, c) for a, b, c, d in quads] + [(a, c, d) for a, b, c, d in quads]
    return vertices, np.array(faces, dtype=np.int64)


def icosphere(subdivisions: int = 3, radius: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Sphere from an icosahedron whose edges are split ``subdivisions`` times: 20 * 4^s faces.

    Vertices are pushed back onto the sphere after each split, so all lie at ``radius``.
    """
    subdivisions = integer_scalar(subdivisions, "subdivisions")
    if not 0 <= subdivisions <= 8:
        raise InvalidInputError(f"subdivisions: expected 0..8, got {subdivisions}")
    t = (1 + 5 ** 0.5) / 2
    vertices = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]],
                        dtype=np.float64)
    faces = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9],
                      [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2],
                      [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
                      [8, 6, 7], [9, 8, 1]], dtype=np.int64)
    for _ in range(subdivisions):
        vertices, faces = _split_edges(vertices, faces)
    vertices /= np.linalg.norm(vertices, axis=1, keepdims=True)
    radius = finite_scalar(radius, "radius")
    if radius <= 0:
        raise InvalidInputError(f"radius: expected a positive number, got {radius}")
    return vertices * radius, faces


def _split_edges(vertices, faces):
    """Split every edge at its midpoint (shared between the two faces), four faces per face."""
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    midpoints = (vertices[unique[:, 0]] + vertices[unique[:, 1]]) / 2
    midpoints /= np.linalg.norm(midpoints, axis=1, keepdims=True)
    midpoints *= np.linalg.norm(vertices[0])
    mid = inverse.reshape(3, -1).T + len(vertices)          # ab, bc, ca midpoints per face
    a, b, c = faces.T
    ab, bc, ca = mid.T
    new_faces = np.concatenate([np.stack(f, axis=1) for f in
                                ((a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca))])
    return np.concatenate([vertices, midpoints]), new_faces
