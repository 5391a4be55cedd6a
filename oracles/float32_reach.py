"""How far a float32 renderer can place a scene's triangles: a bound, in pixels, on the rounding
of their projected corners, for the adapters whose renderer transforms in float32 (pyrender's
vertex shader: ``gl_Position = P * V * M * position``, every factor a float32 uniform).

Each clip coordinate is a sum of four float32 products, once for the model matrix, once for the
view and once for the projection, and GL's clipper interpolates a crossing as ``a + t (b - a)``;
each step rounds to a few units of float32's epsilon (``2^-24``) of the largest magnitude
involved, the vertex's, its world, eye or clip coordinates'. ``8 eps T`` bounds their sum, ``T``
the largest such magnitude of a triangle's corners; divided by the triangle's smallest ``w``
(no less than the near plane's, where the clipper cuts it) and taken to pixels (``max(width,
height) / 2``), it bounds how far a corner can land from its exact place. A triangle wholly
outside one clip plane is never drawn and is not counted.

The bound has the form of the reference's own (README, "Exact coordinates", float64 there);
the adapter refuses a scene past ``TOLERANCE_PX``, the size of the band in which the harness
lets coverage differ at all (``conformance.judging.metrics.EDGE_EPSILON_PX``): inside it, no pixel
centre outside the band can change sides through float32 rounding.

>>> eye = np.eye(4)
>>> square = (np.array([[-1, -1, 0], [1, -1, 0], [0, 1, 0]], float), np.array([[0, 1, 2]]))
>>> worst_error_px([(eye, *square)], eye, eye, 1.0, 64, 48)[0] < TOLERANCE_PX
True
"""
from __future__ import annotations

import numpy as np

EPSILON = 2.0 ** -24                # float32's unit roundoff
# The tolerance on a projected corner: the harness's edge band (conformance.judging.metrics
# EDGE_EPSILON_PX, 1/256 px, llvmpipe's sub-pixel step). Measured over the suite (scenes/*.toml
# through pyrender's own matrices): the largest bound is 0.00104 px (near_plane.toml), a quarter
# of it; a triangle reaching 1e3 in a 64 x 48 orthographic view of half-height 1 is bounded by
# 0.015 px and refused, one reaching 1e8 (which pyrender draws with 1,152 of the reference's
# 3,072 pixels) by 1.53e3 px.
TOLERANCE_PX = 1.0 / 256.0


def worst_error_px(instances, camera_from_world: np.ndarray, ndc_from_camera: np.ndarray,
                   near_w: float, width: int, height: int) -> tuple[float, int]:
    """The largest bound on a projected corner's rounding over the drawn triangles, in pixels,
    and the index of the instance that has it (-1 when nothing is drawn).

    Parameters
    ----------
    instances : iterable of (world_from_model, vertices, faces)
        Each drawn instance: its 4x4 matrix, its (N, 3) vertices and (F, 3) faces.
    camera_from_world, ndc_from_camera : (4, 4) arrays
        The view and projection matrices the renderer is given.
    near_w : float
        The clip ``w`` on the near plane (``near`` for a perspective camera, 1 for an affine
        one), where a triangle crossing it is cut.
    width, height : int
        The image size.

    Returns
    -------
    tuple of (float, int)

    >>> far = np.array([[-1e7, -1e7, 0], [1e7, -1e7, 0], [0, 1e7, 0]])
    >>> error, where = worst_error_px([(np.eye(4), far, np.array([[0, 1, 2]]))], np.eye(4),
    ...                               np.eye(4), 1.0, 64, 48)
    >>> round(error, 1), where
    (152.6, 0)
    """
    worst, where = 0.0, -1
    clip_from_world = ndc_from_camera @ camera_from_world
    for index, (world_from_model, vertices, faces) in enumerate(instances):
        if len(faces) == 0:
            continue
        model = np.c_[np.asarray(vertices, np.float64), np.ones(len(vertices))]
        world = model @ np.asarray(world_from_model, np.float64).T
        eye = world @ camera_from_world.T
        clip = world @ clip_from_world.T
        magnitude = np.maximum.reduce([np.abs(model[:, :3]).max(1), np.abs(world[:, :3]).max(1),
                                       np.abs(eye[:, :3]).max(1), np.abs(clip).max(1)])
        corners = clip[faces]                               # (F, 3, 4)
        w = corners[..., 3]
        hidden = np.zeros(len(faces), bool)
        for axis in range(3):
            hidden |= (corners[..., axis] > w).all(1) | (corners[..., axis] < -w).all(1)
        bound = (8 * EPSILON * magnitude[faces].max(1) / np.maximum(w.min(1), near_w)
                 * max(width, height) / 2)
        bound[hidden] = 0.0
        if bound.max() > worst:
            worst, where = float(bound.max()), index
    return worst, where
