"""HSR-01: backface culling.

The course's test: a face is seen when ``(eye - P) . N > 0`` for a point P of the face and its
outward normal N. Alone it solves visibility for a single convex object; otherwise it halves
the work of the other algorithms.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import finite_array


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
    return np.einsum("ij,ij->i", to_eye, normals) > 0
