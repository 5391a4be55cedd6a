"""MATH-07: the classes of transforms and what each preserves.

rigid (6 DOF: distances, angles) < similarity (7: angles, ratios of distances) < affine (12:
parallelism, ratios along a line, barycentres, ratios of areas) < projective (15: lines,
cross-ratio, incidence).
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array

DEGREES_OF_FREEDOM = {"rigid": 6, "similarity": 7, "affine": 12, "projective": 15}


def classify(matrix, tolerance: float = 1e-9) -> str:
    """The narrowest class of an invertible 4x4 homogeneous transform.

    A reflection keeps distances but flips orientation; the course counts only proper motions as
    rigid, so a reflection is classified as a similarity.

    >>> classify(np.diag([2.0, 2.0, 2.0, 1.0]))
    'similarity'
    """
    m = finite_array(matrix, "matrix", shape=(4, 4))
    if abs(np.linalg.det(m)) < 1e-300:
        raise InvalidInputError("matrix: singular, it belongs to no transform class")
    if not np.allclose(m[3, :3], 0, rtol=0, atol=tolerance) or abs(m[3, 3]) < tolerance:
        return "projective"
    linear = m[:3, :3] / m[3, 3]
    gram = linear.T @ linear
    scale2 = np.trace(gram) / 3
    if not np.allclose(gram, scale2 * np.eye(3), rtol=0, atol=tolerance * max(scale2, 1)):
        return "affine"
    if np.isclose(scale2, 1, rtol=0, atol=tolerance) and np.linalg.det(linear) > 0:
        return "rigid"
    return "similarity"


def cross_ratio(a, b, c, d) -> float:
    """Cross-ratio (A, B; C, D) = (AC / BC) / (AD / BD) of four collinear points (signed)."""
    a, b, c, d = (finite_array(p, name) for p, name in zip((a, b, c, d), "abcd"))
    direction = d - a
    t = [float(np.dot(p - a, direction)) for p in (a, b, c, d)]
    ta, tb, tc, td = t
    if tb == tc or tb == td:
        raise InvalidInputError("a, b, c, d: the cross-ratio needs B distinct from C and D")
    return ((tc - ta) / (tc - tb)) / ((td - ta) / (td - tb))
