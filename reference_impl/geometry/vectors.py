"""MATH-01: vectors in R^3, batched over leading axes (the last axis holds the coordinates)."""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array


def dot(u, v) -> np.ndarray:
    """Dot product ``u . v`` = |u| |v| cos(angle); its sign says on which side v lies.

    >>> float(dot([1, 2, 3], [4, 5, 6]))
    32.0
    """
    return np.einsum("...i,...i->...", finite_array(u, "u"), finite_array(v, "v"))


def cross(u, v) -> np.ndarray:
    """Cross product ``u x v``: normal to both, right-hand rule, norm = area of the parallelogram.

    >>> cross([1, 0, 0], [0, 1, 0]).tolist()
    [0.0, 0.0, 1.0]
    """
    return np.cross(finite_array(u, "u"), finite_array(v, "v"))


def norm(u) -> np.ndarray:
    """Euclidean length ``|u| = sqrt(u . u)``.

    >>> float(norm([3, 4, 0]))
    5.0
    """
    return np.sqrt(dot(u, u))


def normalize(u) -> np.ndarray:
    """``u / |u|``; a zero vector has no direction and is refused rather than turned into NaN.

    >>> normalize([0, 0, 2]).tolist()
    [0.0, 0.0, 1.0]
    """
    u = finite_array(u, "u")
    length = norm(u)
    if np.any(length == 0):
        raise InvalidInputError("u: cannot normalise a zero-length vector")
    return u / length[..., None]


def angle_between(u, v) -> np.ndarray:
    """Angle in radians from ``cos(angle) = u.v / (|u| |v|)``, clipped against rounding.

    >>> round(float(np.degrees(angle_between([1, 0, 0], [1, 1, 0]))), 6)
    45.0
    """
    cosine = dot(normalize(u), normalize(v))
    return np.arccos(np.clip(cosine, -1.0, 1.0))


def project_onto(u, axis) -> np.ndarray:
    """Orthogonal projection of ``u`` on the line of ``axis``: ``(u . a / a . a) a``.

    >>> project_onto([2, 3, 0], [1, 0, 0]).tolist()
    [2.0, 0.0, 0.0]
    """
    axis = finite_array(axis, "axis")
    length2 = dot(axis, axis)
    if np.any(length2 == 0):
        raise InvalidInputError("axis: cannot project onto a zero-length vector")
    return (dot(u, axis) / length2)[..., None] * axis


def plane_normal(a, b, c) -> np.ndarray:
    """Unit normal of the plane through a, b, c, oriented by the right-hand rule (a, b, c CCW).

    >>> plane_normal([0, 0, 0], [1, 0, 0], [0, 1, 0]).tolist()
    [0.0, 0.0, 1.0]
    """
    a = finite_array(a, "a")
    return normalize(cross(finite_array(b, "b") - a, finite_array(c, "c") - a))
