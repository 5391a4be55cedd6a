"""MATH-01: vectors in R^3, batched over leading axes (the last axis holds the coordinates)."""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array


def _vectors(value, name: str) -> np.ndarray:
    """Finite (..., 3) vectors."""
    array = finite_array(value, name)
    if array.ndim == 0 or array.shape[-1] != 3:
        raise InvalidInputError(f"{name}: expected 3D vectors (last axis of length 3), got shape "
                                f"{array.shape}")
    return array


def _pair(u, v):
    u, v = _vectors(u, "u"), _vectors(v, "v")
    try:
        np.broadcast_shapes(u.shape, v.shape)
    except ValueError:
        raise InvalidInputError(f"u, v: shapes {u.shape} and {v.shape} do not match") from None
    return u, v


def dot(u, v) -> np.ndarray:
    """Dot product ``u . v`` = |u| |v| cos(angle); its sign says on which side v lies.

    >>> float(dot([1, 2, 3], [4, 5, 6]))
    32.0
    """
    u, v = _pair(u, v)
    return np.sum(u * v, axis=-1)


def cross(u, v) -> np.ndarray:
    """Cross product ``u x v``: normal to both, right-hand rule, norm = area of the parallelogram.

    >>> cross([1, 0, 0], [0, 1, 0]).tolist()
    [0.0, 0.0, 1.0]
    """
    return np.cross(*_pair(u, v))


def norm(u) -> np.ndarray:
    """Euclidean length ``|u| = sqrt(u . u)``.

    >>> float(norm([3, 4, 0]))
    5.0
    """
    return np.sqrt(dot(u, u))


def normalize(u, name: str = "u") -> np.ndarray:
    """``u / |u|``; a zero vector has no direction and is refused rather than turned into NaN.

    >>> normalize([0, 0, 2]).tolist()
    [0.0, 0.0, 1.0]
    """
    u = _vectors(u, name)
    length = np.sqrt(np.sum(u * u, axis=-1))
    if np.any(length == 0):
        raise InvalidInputError(f"{name}: cannot normalise a zero-length vector")
    return u / length[..., None]


def angle_between(u, v) -> np.ndarray:
    """Angle in radians from ``cos(angle) = u.v / (|u| |v|)``, clipped against rounding.

    >>> round(float(np.degrees(angle_between([1, 0, 0], [1, 1, 0]))), 6)
    45.0
    """
    cosine = dot(normalize(u, "u"), normalize(v, "v"))
    return np.arccos(np.clip(cosine, -1.0, 1.0))


def project_onto(u, axis) -> np.ndarray:
    """Orthogonal projection of ``u`` on the line of ``axis``: ``(u . a / a . a) a``.

    >>> project_onto([2, 3, 0], [1, 0, 0]).tolist()
    [2.0, 0.0, 0.0]
    """
    axis = _vectors(axis, "axis")
    length2 = np.sum(axis * axis, axis=-1)
    if np.any(length2 == 0):
        raise InvalidInputError("axis: cannot project onto a zero-length vector")
    return (np.sum(_vectors(u, "u") * axis, axis=-1) / length2)[..., None] * axis


def plane_normal(a, b, c) -> np.ndarray:
    """Unit normal of the plane through a, b, c, oriented by the right-hand rule (a, b, c CCW).

    >>> plane_normal([0, 0, 0], [1, 0, 0], [0, 1, 0]).tolist()
    [0.0, 0.0, 1.0]
    """
    a = _vectors(a, "a")
    normal = np.cross(_vectors(b, "b") - a, _vectors(c, "c") - a)
    if np.any(np.sum(normal * normal, axis=-1) == 0):
        raise InvalidInputError("a, b, c: the points are collinear, they span no plane")
    return normal / np.linalg.norm(normal, axis=-1, keepdims=True)
