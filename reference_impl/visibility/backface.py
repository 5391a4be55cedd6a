"""HSR-01: backface culling.

The course's test: a face is seen when ``(eye - P) . N > 0`` for a point P of the face and its
outward normal N. Alone it solves visibility for a single convex object; otherwise it halves
the work of the other algorithms.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import check_faces, finite_array

FACES_PER_BLOCK = 1 << 12      # faces tested at once: their 384 kB of corners in the cache


def front_facing(triangles, centre_of_projection) -> np.ndarray:
    """Which of the (T, 3, 3) counter-clockwise triangles face the centre of projection.

    Parameters
    ----------
    triangles : (T, 3, 3) array
        World-space corners, counter-clockwise seen from the front.
    centre_of_projection : (4,) array
        Homogeneous eye ``(x, y, z, 1)`` for a perspective, or ``(dx, dy, dz, 0)`` pointing
        towards the viewer for a parallel projection (see ``camera.projection``).

    Returns
    -------
    (T,) bool array

    Notes
    -----
    ``(eye - w P) . N`` covers both cases: with w = 1 it is the course's test, with w = 0 it
    compares the normal with the direction of the parallel projectors. A face seen edge-on
    (exactly 0) is culled: it covers no area.

    Examples
    --------
    >>> tri = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], float)
    >>> front_facing(tri, [0, 0, 5, 1]).tolist(), front_facing(tri, [0, 0, -5, 1]).tolist()
    ([True], [False])
    """
    triangles = finite_array(triangles, "triangles", shape=(None, 3, 3))
    eye = finite_array(centre_of_projection, "centre_of_projection", shape=(4,))
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    to_eye = eye[:3] - eye[3] * triangles[:, 0]
    # The dot product summed left to right, as written: np.einsum's order depends on its SIMD
    # loop (measured: (x + z) + y) and would differ from front_facing_mesh near edge-on.
    product = to_eye * normals
    return product[:, 0] + product[:, 1] + product[:, 2] > 0


def front_facing_mesh(vertices, faces, centre_of_projection, check_input: bool = True
                      ) -> np.ndarray:
    """:func:`front_facing` of an indexed mesh's faces, ``front_facing(vertices[faces], eye)``,
    without building their (T, 3, 3) corners.

    The same products in the same order (bit for bit, tested), on one coordinate of one corner
    at a time: gathering and multiplying contiguous (T,) columns is several times faster than
    ``np.cross`` on the rows of three of a fine mesh.

    Parameters
    ----------
    vertices : (V, 3) array
    faces : (T, 3) int array
        Counter-clockwise seen from the front, each index in [0, V).
    centre_of_projection : (4,) array
        As for :func:`front_facing`.
    check_input : bool
        False skips the checks of ``vertices`` and ``faces`` (finite, indices in range), for a
        caller that has made them: the pipeline, whose meshes the loader checked.

    Examples
    --------
    >>> vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    >>> front_facing_mesh(vertices, np.array([[0, 1, 2], [0, 2, 1]]), [0, 0, 5, 1]).tolist()
    [True, False]
    """
    if check_input:
        vertices = finite_array(vertices, "vertices", shape=(None, 3))
        faces = check_faces(faces, len(vertices))
    eye = finite_array(centre_of_projection, "centre_of_projection", shape=(4,))
    # A vertex's (x, y, z, 0) is one 32-byte item, which numpy's take copies whole: one cache
    # line a corner, where a take through each coordinate's column fetches three. Measured on
    # 1.3M faces: 64 ms by columns, 49 ms by items.
    padded = np.zeros((len(vertices), 4))
    padded[:, :3] = vertices
    items = padded.view(np.dtype((np.void, 32))).reshape(-1)
    corners = np.ascontiguousarray(faces).reshape(-1)       # corner after corner, face by face
    seen = np.empty(len(faces), bool)
    # In blocks: their temporaries stay in the cache and are reused, where those of a whole
    # fine mesh (tens of MB each) cost a page fault every 4 kB. A block's corners are gathered
    # in one take, then each coordinate read as a (B,) row (a strided view).
    for start in range(0, len(faces), FACES_PER_BLOCK):
        block = corners[3 * start:3 * (start + FACES_PER_BLOCK)]
        x0, y0, z0, _, x1, y1, z1, _, x2, y2, z2, _ = (
            items.take(block).view(np.float64).reshape(-1, 12).T)
        ax, ay, az = x1 - x0, y1 - y0, z1 - z0
        bx, by, bz = x2 - x0, y2 - y0, z2 - z0
        # front_facing's products and sum, term by term, in its order
        normal_x, normal_y, normal_z = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
        np.greater((eye[0] - eye[3] * x0) * normal_x + (eye[1] - eye[3] * y0) * normal_y
                   + (eye[2] - eye[3] * z0) * normal_z, 0, out=seen[start:start + len(x0)])
    return seen
