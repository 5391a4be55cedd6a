"""Cases: vectors and homogeneous transforms (MATH) against trimesh.transformations.

Both sides compute the same closed forms (sines, cosines, products) in double precision, so
agreement is to rounding: every threshold is 1e-12 on matrix entries of magnitude ~1, a few
hundred ulps, where a wrong sign, axis or order of composition gives errors of order 1. Inputs
are seeded (``SEED``) and bounded (angles in [-360, 360], offsets and scales in [-10, 10]).
"""
from __future__ import annotations

import numpy as np

from conformance.judging.criteria import AtMost, Exact
from conformance.judging.measurement import Measurement
from conformance.registry import case
from reference_impl.geometry import classes, frames, vectors
from reference_impl.geometry import transforms as tf

SEED = 20261214
COUNT = 500
TOLERANCE = 1e-12
AXES = {"x": [1, 0, 0], "y": [0, 1, 0], "z": [0, 0, 1]}


def _measurement(errors: dict[str, float], details=None) -> Measurement:
    metrics = {f"max_abs.{k}": v for k, v in errors.items()}
    metrics["max_abs"] = max(errors.values())
    return Measurement(metrics, details={"seed": SEED, "count": COUNT, **(details or {})},
                       notes=f"worst entry {max(errors, key=errors.__getitem__)}")


def _max_error(pairs) -> float:
    return max(float(np.max(np.abs(np.asarray(a) - np.asarray(b)))) for a, b in pairs)


@case("MATH-01", scene=f"{COUNT} random vector pairs (seed {SEED})", oracle="trimesh",
      metric="max_abs", criterion=AtMost(TOLERANCE),
      covers=("vectors-random",))
def vectors_against_trimesh(oracle) -> Measurement:
    """Norm, normalisation and the angle between two vectors."""
    import trimesh.transformations as t
    rng = np.random.default_rng(SEED)
    u, v = rng.uniform(-10, 10, (2, COUNT, 3))
    return _measurement({
        "norm": _max_error([(vectors.norm(u), t.vector_norm(u, axis=1))]),
        "normalize": _max_error([(vectors.normalize(u), t.unit_vector(u, axis=1))]),
        "angle": _max_error([(vectors.angle_between(u, v),
                              t.angle_between_vectors(u, v, axis=1))])})


@case("MATH-04", scene=f"{COUNT} random elementary transforms (seed {SEED})", oracle="trimesh",
      metric="max_abs", criterion=AtMost(TOLERANCE),
      covers=("transforms-random", "shear-base-line"))
def elementary_transforms_against_trimesh(oracle) -> Measurement:
    """Rotations about x, y, z (the course's sign rule), translations, isotropic scaling and
    scaling along one axis, reflections, and shear parallel to x about y = y_ref."""
    rng = np.random.default_rng(SEED)
    errors = {}
    for axis, direction in AXES.items():
        angles = rng.uniform(-360, 360, COUNT)
        errors[f"rotation_{axis}"] = _max_error(
            (tf.rotation(axis, a), oracle.rotation(direction, a)) for a in angles)
        factors = rng.uniform(-10, 10, COUNT)
        one_axis = np.where(np.eye(3)[list(AXES).index(axis)] == 1, 1.0, np.nan)
        errors[f"scaling_along_{axis}"] = _max_error(
            (tf.scaling(np.nan_to_num(one_axis * f, nan=1.0)),
             oracle.scaling(f, direction=direction)) for f in factors)
        errors[f"reflection_{axis}"] = _max_error(
            [(tf.reflection(axis), oracle.reflection(direction))])
    offsets = rng.uniform(-10, 10, (COUNT, 3))
    errors["translation"] = _max_error((tf.translation(o), oracle.translation(o)) for o in offsets)
    errors["isotropic_scaling"] = _max_error((tf.scaling(f), oracle.scaling(f))
                                             for f in rng.uniform(-10, 10, COUNT))
    errors["shear_x"] = _max_error((tf.shear_x(k, y), oracle.shear_x(k, y))
                                   for k, y in rng.uniform(-10, 10, (COUNT, 2)))
    return _measurement(errors)


@case("MATH-05", scene=f"{COUNT} random compositions (seed {SEED})", oracle="trimesh",
      metric="max_abs", criterion=AtMost(TOLERANCE),
      covers=("composition-random", "course-example"))
def composition_against_trimesh(oracle) -> Measurement:
    """T(p) R T(-p) against trimesh's rotation about an axis through p, and chains of three
    transforms against ``concatenate_matrices`` (same right-to-left order)."""
    rng = np.random.default_rng(SEED)
    about, chains = [], []
    for _ in range(COUNT):
        axis, point = rng.normal(size=3), rng.uniform(-10, 10, 3)
        angle = rng.uniform(-360, 360)
        about.append((tf.about_point(point, tf.rotation_about_axis(axis, angle)),
                      oracle.rotation(axis, angle, point)))
        steps = [tf.rotation_about_axis(rng.normal(size=3), rng.uniform(-360, 360)),
                 tf.scaling(rng.uniform(0.1, 10, 3)), tf.translation(rng.uniform(-10, 10, 3))]
        chains.append((tf.compose(*steps), oracle.compose(*steps)))
    scale, translate = tf.scaling([2, 2, 1]), tf.translation([3, 1, 0])
    order = {"T.S": (tf.compose(translate, scale) @ [1, 1, 0, 1])[:2].tolist(),
             "S.T": (tf.compose(scale, translate) @ [1, 1, 0, 1])[:2].tolist()}
    return _measurement({"rotation_about_point": _max_error(about), "compose": _max_error(chains)},
                    {"course_example_(1,1)": order})


@case("MATH-06", scene=f"{COUNT} random orthonormal frames (seed {SEED})", oracle="trimesh",
      metric="max_abs", criterion=AtMost(1e-9),
      covers=("frame-orthonormal", "origin-random"))
def change_of_frame_against_trimesh(oracle) -> Measurement:
    """The matrix of frame R2 in R1, and its inverse, against trimesh: ``superimposition_matrix``
    finds (by SVD) the rigid motion taking R2's origin and axis tips, (0, 0, 0), (1, 0, 0),
    (0, 1, 0), (0, 0, 1) in R2, onto the points O, O + i, O + j, O + k given in R1, and
    ``inverse_matrix`` inverts it. The frames come from a QR factorisation (independent of the
    reference's rotations), with a right-handed determinant."""
    import trimesh.transformations as t
    rng = np.random.default_rng(SEED)
    errors = {"frame": 0.0, "inverse": 0.0}
    in_r2 = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    for _ in range(COUNT):
        axes, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        axes[:, 2] *= np.sign(np.linalg.det(axes))
        origin = rng.uniform(-10, 10, 3)
        in_r1 = np.column_stack([origin, origin + axes[:, 0], origin + axes[:, 1],
                                 origin + axes[:, 2]])
        expected = t.superimposition_matrix(in_r2, in_r1)
        r1_from_r2 = frames.frame_matrix(origin, *axes.T)
        errors["frame"] = max(errors["frame"], float(np.max(np.abs(expected - r1_from_r2))))
        errors["inverse"] = max(errors["inverse"], float(np.max(np.abs(
            t.inverse_matrix(expected) - frames.change_of_frame(r1_from_r2)))))
    # The SVD solution is not a closed form: its rounding grows with the condition of the
    # point set, measured at ~1e-14 here; 1e-9 still catches any transposed or inverted frame.
    return Measurement({"max_abs": max(errors.values()), **{f"max_abs.{k}": v
                                                           for k, v in errors.items()}},
                       details={"seed": SEED, "count": COUNT})


@case("MATH-07", scene=f"{COUNT} random transforms of each class (seed {SEED})",
      oracle="trimesh", metric="disagreements", criterion=Exact(0),
      covers=("class-each",))
def transform_classes_against_trimesh(oracle) -> Measurement:
    """The narrowest class of a matrix (rigid, similarity, affine, projective) against the one
    read off trimesh's ``decompose_matrix`` (scales, shears, perspective partition)."""
    rng = np.random.default_rng(SEED)
    disagreements = 0
    counts: dict[str, int] = {}
    for expected in ("rigid", "similarity", "affine", "projective"):
        for _ in range(COUNT):
            matrix = _random_transform(rng, expected)
            ours, theirs = classes.classify(matrix), _class_from_decomposition(oracle, matrix)
            disagreements += ours != theirs
            counts[f"{expected}->{ours}"] = counts.get(f"{expected}->{ours}", 0) + 1
    return Measurement({"disagreements": disagreements},
                       details={"seed": SEED, "generated->classified": counts})


def _random_transform(rng, kind: str) -> np.ndarray:
    rigid = tf.translation(rng.uniform(-10, 10, 3)) @ tf.rotation_about_axis(
        rng.normal(size=3), rng.uniform(5, 355))
    if kind == "rigid":
        return rigid
    if kind == "similarity":
        return rigid @ tf.scaling(rng.choice([-1, 1]) * rng.uniform(1.5, 5))
    affine = rigid.copy()
    affine[:3, :3] = rng.uniform(-3, 3, (3, 3)) + 4 * np.eye(3)
    if kind == "affine" and rng.random() < 0.5:
        # Columns of equal length that are not orthogonal: a shear that keeps every axis's
        # length, which only the off-diagonal terms of the Gram matrix reveal.
        sheared = affine[:3, :3] / np.linalg.norm(affine[:3, :3], axis=0)
        affine[:3, :3] = sheared * rng.uniform(0.5, 3)
        return affine
    if kind == "affine":
        return affine
    affine[3, :3] = rng.uniform(0.2, 1, 3) * rng.choice([-1, 1], 3)
    return affine


def _class_from_decomposition(oracle, matrix) -> str:
    if not np.allclose(matrix[3, :3], 0, atol=1e-9):
        return "projective"      # decompose_matrix's perspective partition is non-zero
    scale, shear, _, _, _ = oracle.decompose(matrix)
    if np.max(np.abs(shear)) > 1e-9 or np.ptp(np.abs(scale)) > 1e-9:
        return "affine"
    return "rigid" if np.allclose(scale, 1, atol=1e-9) else "similarity"


# Frames that are not orthonormal: axes scaled by 0.1..10 each, sheared (each axis mixed with
# the others by up to +-1), a third left-handed, so that an inverse taken as the transpose
# (right for rotations only) or an axis normalised on the way fails. Their condition numbers
# reach 130. The largest entry error relative to the largest entry, measured 8.3e-15 (frame
# 4.8e-15, inverse 8.3e-15); 1e-12 leaves 120 times that for the registration's rounding,
# while a transposed inverse is off by order 1.
AFFINE_FRAME_TOLERANCE = 1e-12
FRAME_KINDS = ("scaled", "sheared", "left-handed", "scaled-sheared")


def _affine_frame(rng, kind: str) -> np.ndarray:
    """Axes (columns) of a frame of ``kind``: a rotation (QR) times a scale and/or shear."""
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    rotation[:, 2] *= np.sign(np.linalg.det(rotation))
    scale = np.diag(10.0 ** rng.uniform(-1, 1, 3)) if "scaled" in kind else np.eye(3)
    shear = np.eye(3) + (np.triu(rng.uniform(-1, 1, (3, 3)), 1) if "sheared" in kind else 0)
    axes = rotation @ shear @ scale
    if kind == "left-handed":
        axes[:, 0] *= -1
    return axes


@case("MATH-06", scene=f"{COUNT} random scaled, sheared and left-handed frames (seed {SEED})",
      oracle="trimesh", metric="max_rel", criterion=AtMost(AFFINE_FRAME_TOLERANCE),
      covers=("frame-scaled", "frame-sheared", "frame-left-handed", "origin-random"))
def change_of_frame_affine_against_trimesh(oracle) -> Measurement:
    """The matrix of a non-orthonormal frame R2 in R1, and its inverse, against trimesh's
    ``affine_matrix_from_points`` (Hartley and Zisserman's affine registration, shear and
    scale allowed) from R2's origin, axis tips and 4 more points mapped into R1, and
    ``inverse_matrix``. ``max_rel``: the largest entry error over the largest entry."""
    import trimesh.transformations as t
    rng = np.random.default_rng(SEED + 6)
    errors = {"frame": 0.0, "inverse": 0.0}
    conditions = []
    tips = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])   # origin and axis tips
    in_r2 = np.hstack([tips, rng.uniform(-2, 2, (3, 4))])
    for index in range(COUNT):
        axes = _affine_frame(rng, FRAME_KINDS[index % len(FRAME_KINDS)])
        origin = rng.uniform(-10, 10, 3)
        in_r1 = origin[:, None] + axes @ in_r2
        expected = t.affine_matrix_from_points(in_r2, in_r1, shear=True, scale=True)
        r1_from_r2 = frames.frame_matrix(origin, *axes.T)
        conditions.append(float(np.linalg.cond(axes)))
        for key, ours, theirs in (("frame", r1_from_r2, expected),
                                  ("inverse", frames.change_of_frame(r1_from_r2),
                                   t.inverse_matrix(expected))):
            relative = float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs)))
            errors[key] = max(errors[key], relative)
    return Measurement({"max_rel": max(errors.values()),
                        **{f"max_rel.{k}": v for k, v in errors.items()},
                        "condition.max": max(conditions)},
                       details={"seed": SEED + 6, "count": COUNT, "kinds": list(FRAME_KINDS)})


# Parallel and antiparallel pairs: v = k u with k in +-[0.1, 10], and u itself. There the cosine
# is 1 or -1 up to rounding and may leave [-1, 1] (arccos would give NaN without a clip), and
# arccos turns an ulp of the cosine into sqrt(2 ulp) = 2.1e-8 of angle: measured 2.6e-8 against
# the exact 0 or pi and against trimesh. 1e-7 is four times that; an angle off by a sign or a
# missing clip gives pi or NaN. The cross product's norm over |u| |v| is measured 1.0e-16 (it
# is 0 exactly); 1e-14 leaves 100 times that.
PARALLEL_ANGLE_TOLERANCE = 1e-7
PARALLEL_CROSS_TOLERANCE = 1e-14


@case("MATH-01", scene=f"{COUNT} random parallel and antiparallel pairs v = k u (seed {SEED})",
      oracle="trimesh", metric="max_abs", criterion=AtMost(PARALLEL_ANGLE_TOLERANCE),
      expect={"cross.max_relative": AtMost(PARALLEL_CROSS_TOLERANCE)},
      covers=("vectors-parallel",))
def parallel_vectors_against_trimesh(oracle) -> Measurement:
    """Angle between parallel and antiparallel vectors against trimesh's
    ``angle_between_vectors`` and the exact 0 or pi; the cross product against
    ``vector_product`` and 0 (relative to |u| |v|)."""
    import trimesh.transformations as t
    rng = np.random.default_rng(SEED + 1)
    u = rng.uniform(-10, 10, (COUNT, 3))
    k = rng.uniform(0.1, 10, COUNT) * np.where(np.arange(COUNT) % 2 == 0, 1, -1)
    k[::10] = 1.0                                       # u against itself
    v = u * k[:, None]
    exact = np.where(k > 0, 0.0, np.pi)
    ours = vectors.angle_between(u, v)
    cross = vectors.cross(u, v)
    scale = np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1)
    errors = {"angle_exact": float(np.max(np.abs(ours - exact))),
              "angle_trimesh": float(np.max(np.abs(ours - t.angle_between_vectors(u, v, axis=1))))}
    return Measurement({"max_abs": max(errors.values()),
                        **{f"max_abs.{key}": value for key, value in errors.items()},
                        "cross.max_relative": float(np.max(np.linalg.norm(cross, axis=1) / scale)),
                        "cross.max_abs_trimesh": float(np.max(np.abs(
                            cross - t.vector_product(u, v, axis=1))))},
                       details={"seed": SEED + 1, "count": COUNT})
