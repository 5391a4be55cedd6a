"""MATH-02..05: 4x4 homogeneous transforms, named ``target_from_source``.

Points are columns ``(x, y, z, 1)``; a product ``A @ B`` applies B first, so chains read right to
left (the course: ``p'' = M' M p`` applies M first).
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array, finite_scalar


def identity() -> np.ndarray:
    return np.eye(4)


def translation(offset) -> np.ndarray:
    """Translation by ``offset = (tx, ty, tz)``: the 3x1 block of the homogeneous matrix.

    >>> translation([3, 1, 0]) @ [0, 0, 0, 1]
    array([3., 1., 0., 1.])
    """
    matrix = np.eye(4)
    matrix[:3, 3] = finite_array(offset, "offset", shape=(3,))
    return matrix


def scaling(factors) -> np.ndarray:
    """Scaling: isotropic for one number, anisotropic ("affinité orthogonale") for three.

    A negative factor is a reflection through the corresponding plane.

    >>> np.diag(scaling(2)).tolist()
    [2.0, 2.0, 2.0, 1.0]
    """
    factors = finite_array(factors, "factors")
    if factors.shape not in ((), (3,)):
        raise InvalidInputError(f"factors: expected one number or 3, got shape {factors.shape}")
    return np.diag([*np.broadcast_to(factors, (3,)), 1.0])


def reflection(axis: str) -> np.ndarray:
    """Reflection through the plane orthogonal to ``axis`` ("x", "y" or "z")."""
    factors = np.ones(3)
    factors[_axis_index(axis)] = -1.0
    return scaling(factors)


def rotation(axis: str, degrees: float) -> np.ndarray:
    """Rotation about a coordinate axis, built by the course's rule.

    Row 1 belongs to x, row 2 to y, row 3 to z; 1 on the diagonal for the axis (and w); cos on the
    diagonal for the two others; sin completes the square, and on the row that follows the axis's
    row (cyclically) the sine takes a minus sign.

    >>> np.round(rotation("z", 90) @ [1, 0, 0, 1], 12).tolist()
    [0.0, 1.0, 0.0, 1.0]
    """
    k = _axis_index(axis)
    theta = np.radians(finite_scalar(degrees, "degrees"))
    i, j = (k + 1) % 3, (k + 2) % 3          # the rows after the axis's row, cyclically
    matrix = np.eye(4)
    matrix[i, i] = matrix[j, j] = np.cos(theta)
    matrix[i, j] = -np.sin(theta)             # the row following the axis gets the minus sign
    matrix[j, i] = np.sin(theta)
    return matrix


def rotation_about_axis(axis, degrees: float) -> np.ndarray:
    """Rotation by ``degrees`` about an arbitrary direction through the origin (Rodrigues)."""
    axis = finite_array(axis, "axis", shape=(3,))
    if not np.any(axis):
        raise InvalidInputError("axis: a rotation axis must not be the zero vector")
    axis = axis / np.max(np.abs(axis))      # first: an axis of length 1e-170 would underflow
    x, y, z = axis / np.linalg.norm(axis)
    theta = np.radians(finite_scalar(degrees, "degrees"))
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    matrix = np.eye(4)
    matrix[:3, :3] = np.eye(3) + np.sin(theta) * k + (1 - np.cos(theta)) * k @ k
    return matrix


def shear_x(k: float, y_ref: float = 0.0) -> np.ndarray:
    """Shear parallel to x with ratio k about the line y = y_ref: ``x' = x + k (y - y_ref)``.

    >>> shear_x(2, y_ref=1) @ [0, 3, 0, 1]
    array([4., 3., 0., 1.])
    """
    k, y_ref = finite_scalar(k, "k"), finite_scalar(y_ref, "y_ref")
    matrix = np.eye(4)
    matrix[0, 1] = k
    matrix[0, 3] = -k * y_ref
    return matrix


def compose(*matrices) -> np.ndarray:
    """``compose(A, B, C) = A @ B @ C``: C is applied first, as the course reads products."""
    result = np.eye(4)
    for index, matrix in enumerate(matrices):
        result = result @ finite_array(matrix, f"matrices[{index}]", shape=(4, 4))
    return result


def about_point(point, matrix) -> np.ndarray:
    """``T(p) M T(-p)``: apply ``matrix`` about ``point`` instead of the origin (MATH-05).

    >>> np.round(about_point([1, 1, 0], rotation("z", 90)) @ [2, 1, 0, 1], 12).tolist()
    [1.0, 2.0, 0.0, 1.0]
    """
    point = finite_array(point, "point", shape=(3,))
    return translation(point) @ finite_array(matrix, "matrix", shape=(4, 4)) @ translation(-point)


MAX_CONDITION = 1e12     # beyond it an inverse has lost most of its 16 significant digits


def inverse(matrix, name: str = "matrix") -> np.ndarray:
    """Inverse of a homogeneous transform; a singular one (a projection onto a plane) is refused.

    Singular is judged by the condition number, not the determinant, which scales with the
    matrix: a rank-2 block can have det 1e-17 from rounding yet no meaningful inverse.
    """
    matrix = finite_array(matrix, name, shape=(4, 4))
    if not np.linalg.cond(matrix) < MAX_CONDITION:
        raise InvalidInputError(f"{name}: singular (or nearly: condition number above "
                                f"{MAX_CONDITION:g}), it has no inverse")
    return np.linalg.inv(matrix)


def transform_points(target_from_source, points) -> np.ndarray:
    """Apply a 4x4 transform to Nx3 points, with the divide by w (MATH-03).

    >>> transform_points(translation([1, 2, 3]), [[0, 0, 0]]).tolist()
    [[1.0, 2.0, 3.0]]
    """
    points = finite_array(points, "points", shape=(None, 3))
    homogeneous = to_homogeneous(points) @ finite_array(target_from_source, "target_from_source",
                                                        shape=(4, 4)).T
    w = homogeneous[:, 3:]
    if np.any(w == 0):
        raise InvalidInputError("points: a point maps to infinity (w = 0) under this transform")
    return homogeneous[:, :3] / w


def transform_vectors(target_from_source, vectors) -> np.ndarray:
    """Apply the linear 3x3 block to directions (w = 0: translations do not move them)."""
    matrix = finite_array(target_from_source, "target_from_source", shape=(4, 4))
    return finite_array(vectors, "vectors", shape=(None, 3)) @ matrix[:3, :3].T


def transform_normals(target_from_source, normals) -> np.ndarray:
    """Normals transform by the inverse transpose of the linear block, then are renormalised."""
    linear = finite_array(target_from_source, "target_from_source", shape=(4, 4))[:3, :3]
    if not np.linalg.cond(linear) < MAX_CONDITION:
        raise InvalidInputError("target_from_source: its linear block is singular, normals "
                                "have no image")
    transformed = finite_array(normals, "normals", shape=(None, 3)) @ np.linalg.inv(linear)
    length = np.linalg.norm(transformed, axis=1, keepdims=True)
    if np.any(length == 0):
        raise InvalidInputError("normals: a zero-length normal has no direction")
    return transformed / length


def to_homogeneous(points, check_input: bool = True) -> np.ndarray:
    """Nx3 points to Nx4 with w = 1 (any leading shape).

    ``check_input=False`` skips the checks (finite numbers, a last axis of 3) for a caller
    that has made them already: the pipeline, whose scene the loader checked.

    >>> to_homogeneous([[1.0, 2.0, 3.0]]).tolist()
    [[1.0, 2.0, 3.0, 1.0]]
    """
    if check_input:
        points = finite_array(points, "points")
        if points.ndim == 0 or points.shape[-1] != 3:
            raise InvalidInputError(f"points: expected (..., 3) coordinates, got shape "
                                    f"{points.shape}")
    out = np.empty(points.shape[:-1] + (4,))
    out[..., :3], out[..., 3] = points, 1.0
    return out


def _axis_index(axis: str) -> int:
    try:
        return "xyz".index(str(axis).lower())
    except ValueError:
        raise InvalidInputError(f"axis: expected 'x', 'y' or 'z', got {axis!r}") from None
