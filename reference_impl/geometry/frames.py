"""MATH-06: change of frame.

A frame R2 given in R1 by its origin O and axes (i, j, k) defines the matrix ``r1_from_r2`` whose
columns are i, j, k (w = 0) and O (w = 1): ``p1 = r1_from_r2 @ p2``. Its inverse goes back.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array
from reference_impl.geometry.transforms import inverse


def frame_matrix(origin, x_axis, y_axis, z_axis) -> np.ndarray:
    """``parent_from_frame`` for a frame given by its origin and axes in the parent frame.

    >>> frame_matrix([1, 2, 3], [0, 1, 0], [-1, 0, 0], [0, 0, 1]) @ [1, 0, 0, 1]
    array([1., 3., 3., 1.])
    """
    columns = [finite_array(v, name, shape=(3,)) for v, name in
               ((x_axis, "x_axis"), (y_axis, "y_axis"), (z_axis, "z_axis"), (origin, "origin"))]
    matrix = np.eye(4)
    matrix[:3, :] = np.stack(columns, axis=1)
    if abs(np.linalg.det(matrix[:3, :3])) < 1e-12:
        raise InvalidInputError("x_axis, y_axis, z_axis: the axes are linearly dependent")
    return matrix


def change_of_frame(parent_from_frame) -> np.ndarray:
    """``frame_from_parent``: the inverse change of frame (p2 = M^-1 p1)."""
    return inverse(parent_from_frame, "parent_from_frame")
