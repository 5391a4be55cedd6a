"""Cases: vector products (MATH-01), matrices (MATH-02) and homogeneous coordinates (MATH-03)
against ``trimesh.transformations``.

Both sides compute closed forms in double precision, so agreement is to rounding. Thresholds:
- products of vectors and matrices with entries in [-10, 10]: 1e-12 relative to the size of the
  operands' product (|u| |v|, or the product of the matrices' largest entries), a few ulps of
  sums of three or four terms; a swapped operand, a transposed product or a missing divide by w
  gives errors of order 1 (measured: 3.1e-16 for the dot product, 0 for the cross product and
  the matrix products, which trimesh computes with the same numpy products);
- inverses of random affine transforms (linear block ``4 I + U(-3, 3)``, condition number at
  most ~50 over the seeded draws): 1e-10, rounding times the condition number with room; the
  measured error is ~1e-15;
- the divide by w: perspective projections onto a plane built by trimesh
  (``projection_matrix(point, normal, perspective=eye)``) against the intersection of the line
  from the eye through each point with that plane, computed in closed form here (1e-9: points
  within 10 of the eye and the plane, lines within 0.6 degrees of the plane left out, measured
  8.5e-15 relative to the intersections' size); and the 8 corners of trimesh's perspective view
  frustum (``clip_matrix``) onto the corners of the cube [-1, 1]^3 (1e-12, measured 4.4e-16).
"""
from __future__ import annotations

import numpy as np

from conformance.judging.criteria import AtMost, Exact
from conformance.judging.measurement import Measurement
from conformance.judging.refusals import refusals_missed
from conformance.registry import case
from reference_impl.errors import InvalidInputError
from reference_impl.geometry import transforms as tf
from reference_impl.geometry import vectors

SEED = 20261217
COUNT = 500
PRODUCT_TOLERANCE = 1e-12
INVERSE_TOLERANCE = 1e-10
PROJECTION_TOLERANCE = 1e-9


def _relative(mine, theirs, scale) -> float:
    return float(np.max(np.abs(np.asarray(mine) - np.asarray(theirs)) / scale))


def _measurement(errors: dict[str, float], details=None) -> Measurement:
    metrics = {f"max_rel.{k}": v for k, v in errors.items()}
    metrics["max_rel"] = max(errors.values())
    return Measurement(metrics, details={"seed": SEED, "count": COUNT, **(details or {})},
                       notes=f"worst: {max(errors, key=errors.__getitem__)} "
                             f"({max(errors.values()):.3g})")


@case("MATH-01", scene=f"{COUNT} random vector pairs and triangles (seed {SEED})",
      oracle="trimesh", metric="max_rel", criterion=AtMost(PRODUCT_TOLERANCE),
      covers=("vectors-random",))
def products_against_trimesh(oracle) -> Measurement:
    """The dot product against |u| |v| cos(angle) from trimesh's ``vector_norm`` and
    ``angle_between_vectors``; the cross product against ``vector_product``; a plane's unit
    normal (right-hand rule) against ``unit_vector(vector_product(b - a, c - a))``."""
    import trimesh.transformations as t
    rng = np.random.default_rng(SEED)
    u, v, w = rng.uniform(-10, 10, (3, COUNT, 3))
    lengths = t.vector_norm(u, axis=1) * t.vector_norm(v, axis=1)
    angle = t.angle_between_vectors(u, v, directed=True, axis=1)
    normal = t.unit_vector(t.vector_product(v - u, w - u, axis=1), axis=1)
    return _measurement({
        "dot": _relative(vectors.dot(u, v), lengths * np.cos(angle), lengths),
        "cross": _relative(vectors.cross(u, v), t.vector_product(u, v, axis=1),
                           lengths[:, None]),
        "plane_normal": _relative(vectors.plane_normal(u, v, w), normal, 1.0)})


def _random_affine(rng) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, :3] = rng.uniform(-3, 3, (3, 3)) + 4 * np.eye(3)
    matrix[:3, 3] = rng.uniform(-10, 10, 3)
    return matrix


@case("MATH-02", scene=f"{COUNT} random 4x4 matrices and affine transforms (seed {SEED})",
      oracle="trimesh", metric="max_rel", criterion=AtMost(PRODUCT_TOLERANCE),
      expect={"max_rel.inverse": AtMost(INVERSE_TOLERANCE),
              "max_rel.normals": AtMost(INVERSE_TOLERANCE)},
      covers=("matrices-random",))
def matrices_against_trimesh(oracle) -> Measurement:
    """Matrix-matrix products (``concatenate_matrices``), matrix-vector products of points and
    directions (``transform_points`` with and without the translation), the inverse
    (``inverse_matrix``) and the normals' inverse transpose (``inverse_matrix`` transposed,
    rows renormalised by ``unit_vector``). ``max_rel`` is the products'; the inverse's own
    tolerance is an expectation."""
    import trimesh.transformations as t
    rng = np.random.default_rng(SEED)
    errors = {"matrix_product": 0.0, "points": 0.0, "directions": 0.0, "inverse": 0.0,
              "normals": 0.0}
    for _ in range(COUNT):
        a, b = rng.uniform(-10, 10, (2, 4, 4))
        scale = np.max(np.abs(a)) * np.max(np.abs(b)) * 4
        errors["matrix_product"] = max(errors["matrix_product"], _relative(
            tf.compose(a, b), t.concatenate_matrices(a, b), scale))
        affine = _random_affine(rng)
        points = rng.uniform(-10, 10, (8, 3))
        reach = np.max(np.abs(affine)) * 40
        errors["points"] = max(errors["points"], _relative(
            tf.transform_points(affine, points), t.transform_points(points, affine), reach))
        errors["directions"] = max(errors["directions"], _relative(
            tf.transform_vectors(affine, points),
            t.transform_points(points, affine, translate=False), reach))
        errors["inverse"] = max(errors["inverse"], _relative(
            tf.inverse(affine), t.inverse_matrix(affine), np.max(np.abs(t.inverse_matrix(affine)))))
        normals = rng.normal(size=(8, 3))
        expected = t.unit_vector(t.transform_points(normals, t.inverse_matrix(affine).T,
                                                    translate=False), axis=1)
        errors["normals"] = max(errors["normals"], _relative(
            tf.transform_normals(affine, normals), expected, 1.0))
    return _measurement(errors)


@case("MATH-03", scene=f"{COUNT} random perspective projections onto planes, and view frusta "
                       f"(seed {SEED})", oracle="trimesh", metric="max_rel",
      criterion=AtMost(PROJECTION_TOLERANCE),
      expect={"max_rel.frustum_corners": AtMost(PRODUCT_TOLERANCE),
              "refusals_missed": Exact(0)},
      covers=("perspective-divide", "refused-shapes"))
def homogeneous_against_trimesh(oracle) -> Measurement:
    """Points (x, y, z, 1) through trimesh's perspective matrices, divided by w: onto a plane
    (``projection_matrix`` with a perspective point, whose last row is not (0, 0, 0, 1)) they
    land where the line from the eye through each point meets the plane; the 8 corners of a
    view frustum (``clip_matrix(perspective=True)``) land on the corners of [-1, 1]^3."""
    import trimesh.transformations as t
    rng = np.random.default_rng(SEED)
    errors = {"plane_projection": 0.0, "frustum_corners": 0.0}
    for _ in range(COUNT):
        point, normal, eye = rng.uniform(-5, 5, (3, 3))
        points = rng.uniform(-10, 10, (8, 3))
        towards = points - eye
        along = (point - eye) @ normal / (towards @ normal)
        keep = np.abs(towards @ normal) > 1e-2 * np.linalg.norm(towards, axis=1) * \
            np.linalg.norm(normal)           # lines nearly parallel to the plane meet it far off
        meeting = eye + along[:, None] * towards
        projected = tf.transform_points(t.projection_matrix(point, normal, perspective=eye),
                                        points[keep])
        errors["plane_projection"] = max(errors["plane_projection"], _relative(
            projected, meeting[keep], max(1.0, float(np.max(np.abs(meeting[keep]))))))
        left, bottom, near = rng.uniform(-3, -0.5), rng.uniform(-3, -0.5), rng.uniform(0.1, 2)
        right, top, far = rng.uniform(0.5, 3), rng.uniform(0.5, 3), near + rng.uniform(1, 50)
        clip = t.clip_matrix(left, right, bottom, top, near, far, perspective=True)
        # trimesh's frustum: x and y at the near plane, each corner pushed along its ray to far
        corners, cube = [], []
        for x, cx in ((left, -1), (right, 1)):
            for y, cy in ((bottom, -1), (top, 1)):
                for z, cz in ((near, -1), (far, 1)):
                    corners.append([x * z / near, y * z / near, z])
                    cube.append([cx, cy, cz])
        errors["frustum_corners"] = max(errors["frustum_corners"], _relative(
            tf.transform_points(clip, np.array(corners)), np.array(cube), 1.0))
    measured = _measurement(errors)
    measured.metrics["refusals_missed"] = float(_homogeneous_refusals_missed())
    return measured


def _homogeneous_refusals_missed() -> int:
    """How many inputs outside MATH-03's domain the reference fails to refuse with
    InvalidInputError: a scalar and points of 2 or 4 coordinates for ``to_homogeneous``, and a
    point sent to infinity (w = 0: on the plane z = 0 of a perspective divide by z)."""
    divide_by_z = np.eye(4)[[0, 1, 2, 2]]              # w = z
    return refusals_missed([
        (tf.to_homogeneous, (np.float64(1.0),)), (tf.to_homogeneous, (np.ones((5, 2)),)),
        (tf.to_homogeneous, (np.ones((5, 4)),)),
        (tf.transform_points, (divide_by_z, np.array([[1.0, 2.0, 0.0]])))])


# Singular and nearly singular matrices: trimesh's projections onto planes (orthographic and
# perspective, rank 3) and flattening scales (factor 0 along a direction) have no inverse, and
# nor, to 16 digits, do matrices of condition number 1e13 to 1e15 (past MAX_CONDITION, 1e12):
# the reference must refuse them all. Below it (1e6 to 1e11) it must invert, and its inverse
# equals trimesh's inverse_matrix (both LU): measured 0 difference, judged by
# INVERSE_TOLERANCE as for the random matrices.
NEAR_SINGULAR_EXPONENTS = (6, 8, 10, 11)
PAST_LIMIT_EXPONENTS = (13, 14, 15)


def _conditioned(rng, exponent: int) -> np.ndarray:
    """A 4x4 matrix of singular values 1, 2, 0.5 and 10^-exponent, between random rotations."""
    u, _ = np.linalg.qr(rng.normal(size=(4, 4)))
    v, _ = np.linalg.qr(rng.normal(size=(4, 4)))
    return u @ np.diag([1.0, 2.0, 0.5, 10.0 ** -exponent]) @ v.T


@case("MATH-02", scene=f"trimesh's projections and flattening scales, and matrices of condition "
      f"1e6 to 1e15 (seed {SEED})", oracle="trimesh", metric="wrong_refusals",
      criterion=Exact(0), expect={"max_rel.inverse": AtMost(INVERSE_TOLERANCE)},
      covers=("matrices-singular",))
def singular_matrices_against_trimesh(oracle) -> Measurement:
    """The inverse at its limits: ``wrong_refusals`` counts singular or past-limit matrices the
    reference inverted and invertible ones it refused; ``max_rel.inverse`` compares the
    accepted inverses with trimesh's ``inverse_matrix``."""
    import trimesh.transformations as t
    rng = np.random.default_rng(SEED + 2)
    singular = []
    for _ in range(COUNT // 10):
        point, normal = rng.uniform(-10, 10, 3), rng.normal(size=3)
        singular.append(t.projection_matrix(point, normal))
        singular.append(t.projection_matrix(point, normal, perspective=rng.uniform(-10, 10, 3)))
        singular.append(t.scale_matrix(0.0, point, normal))
        singular.extend(_conditioned(rng, e) for e in PAST_LIMIT_EXPONENTS)
    invertible = [_conditioned(rng, e) for _ in range(COUNT // 10)
                  for e in NEAR_SINGULAR_EXPONENTS]
    wrong, worst = 0, 0.0
    for matrix in singular:
        try:
            tf.inverse(matrix)
            wrong += 1
        except InvalidInputError:
            pass
    for matrix in invertible:
        try:
            ours = tf.inverse(matrix)
        except InvalidInputError:
            wrong += 1
            continue
        theirs = t.inverse_matrix(matrix)
        worst = max(worst, _relative(ours, theirs, np.max(np.abs(theirs))))
    return Measurement({"wrong_refusals": float(wrong), "max_rel.inverse": worst,
                        "singular": float(len(singular)), "invertible": float(len(invertible))},
                       details={"seed": SEED + 2, "count": COUNT})
