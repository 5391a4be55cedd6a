"""From world to screen: projection, clipping in homogeneous space and the viewport of the faces
seen (VIEW-02..06, CLIP-05), with the limits on what is rasterised (``reference_impl.limits``:
every corner placed within PRECISION_PX, at most MAX_FRAGMENTS candidate pixels).
"""
from __future__ import annotations

import numpy as np

from reference_impl import limits
from reference_impl.camera.viewport import screen_from_ndc
from reference_impl.clip.homogeneous import clip_with_rounding
from reference_impl.errors import InvalidInputError
from reference_impl.geometry.transforms import to_homogeneous
from reference_impl.pipeline.world import stacked_product
from reference_impl.raster.triangles import pixel_bounds


def screen_triangles(world, visible, camera_from_world, ndc_from_world, planes, width, height):
    """Projection, clipping in homogeneous space and viewport of the faces seen.

    Returns the triangles to rasterise: screen corners (T, 3, 2), 1/w and eye depth / w (T, 3),
    corner attributes (T, 3, K), eye depth first (None where no face has corner values: every
    face shows one colour), and the face each comes from (T,).

    Each vertex is projected once (about six faces share it); a triangle inside every plane,
    most of a scene's, takes its vertices' values, and only the others are clipped, corner by
    corner (``clip_to_view_volume``). The values are those of the corners projected one by one,
    bit for bit, in the same order.

    >>> from reference_impl.clip.homogeneous import VIEW_VOLUME_PLANES
    >>> from reference_impl.pipeline import camera_matrices
    >>> from reference_impl.pipeline.world import world_triangles
    >>> from reference_impl.scene.examples import one_triangle
    >>> scene = one_triangle()
    >>> camera_from_world, ndc_from_camera = camera_matrices(scene.camera, 4, 4)
    >>> screen, inv_w, depth_over_w, _, faces = screen_triangles(
    ...     world_triangles(scene, np.array([0, 0, 1.0, 0])), np.array([0]), camera_from_world,
    ...     ndc_from_camera @ camera_from_world, VIEW_VOLUME_PLANES, 4, 4)
    >>> screen.tolist(), depth_over_w.tolist(), faces.tolist()   # y points down; w = 1
    ([[[2.0, 2.0], [4.0, 2.0], [2.0, 0.0]]], [[5.0, 5.0, 5.0]], [0])
    """
    corner_of = world.vertex_index.take(visible, axis=0)
    # Only the vertices of the faces seen (a third of a closed mesh's), renumbered; they are
    # within MAX_COORDINATE (world_triangles checked every corner).
    used = np.zeros(len(world.vertices), bool)
    used[corner_of] = True
    vertices = world.vertices[used]
    new_index = np.cumsum(used)
    new_index -= 1                  # (in place: no second array of every vertex)
    corner_of = new_index.take(corner_of)
    homogeneous = to_homogeneous(vertices, check_input=False)
    clip = stacked_product(homogeneous, ndc_from_world)
    if np.array_equal(ndc_from_world[3], -camera_from_world[2]):
        # A perspective projection's w is the eye depth: the same products negated, whose sums
        # are the negated sums (bit for bit, tested).
        eye_depth = clip[:, 3:4]
    else:
        eye_depth = -stacked_product(homogeneous, camera_from_world)[:, 2:3]
    inside = _inside(clip, planes).take(corner_of)
    inside = inside[:, 0] & inside[:, 1] & inside[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):    # w <= 0 only outside the volume
        screen, inv_w, depth_over_w = _viewport(clip, eye_depth[:, 0], width, height)
    screen, inv_w, depth_over_w = (a.take(corner_of, axis=0) for a in
                                   (screen, inv_w, depth_over_w))
    # Everything interpolated across a triangle rides through clipping as a corner attribute
    # (linear in clip space): eye depth, and where some face needs them colour, shading normal,
    # world position, the colour added after a texel, texture coordinates.
    # (A 1-D take: eight times faster than one along the first axis of a (V, 1) array.)
    attributes = None if world.corner_values is None else np.concatenate(
        [eye_depth[:, 0].take(corner_of)[..., None], world.corner_values[visible][..., 0:6],
         world.corners_of(visible), world.corner_values[visible][..., 6:11]], axis=2)
    if inside.all():
        # One bound for every vertex first: when it passes (nearly always) so does each.
        if len(clip) and not (_pixels_off(_bound_of_all(world.vertices, ndc_from_world),
                                          clip[:, 3].min(), width, height)
                              <= limits.PRECISION_PX):
            _check(_vertex_error(homogeneous, ndc_from_world).take(corner_of),
                   clip[:, 3].take(corner_of), width, height)
        return screen, inv_w, depth_over_w, attributes, visible
    corner_error = _vertex_error(homogeneous, ndc_from_world).take(corner_of)
    keep, cut = np.flatnonzero(inside), np.flatnonzero(~inside)
    # The pieces' eye depth is interpolated along with the other corner values, if any.
    values = (eye_depth[:, 0].take(corner_of[cut])[..., None] if attributes is None
              else attributes[cut])
    pieces, piece_attributes, piece_of, piece_error = clip_with_rounding(
        clip.take(corner_of[cut], axis=0), values, corner_error[cut], planes)
    piece_screen, piece_inv_w, piece_depth = _viewport(pieces, piece_attributes[..., 0], width,
                                                       height)
    _check(np.concatenate([corner_error[keep], np.repeat(piece_error[:, None], 3, axis=1)]),
           np.concatenate([clip[:, 3].take(corner_of[keep]), pieces[..., 3]]), width, height)
    # In drawing order, the pieces of a triangle where it was (as clip_to_view_volume does).
    source = np.concatenate([keep, cut[piece_of]])
    order = np.argsort(source, kind="stable")
    if attributes is not None:
        attributes = np.concatenate([attributes[keep], piece_attributes])[order]
    return (np.concatenate([screen[keep], piece_screen])[order],
            np.concatenate([inv_w[keep], piece_inv_w])[order],
            np.concatenate([depth_over_w[keep], piece_depth])[order], attributes,
            visible[source[order]])


def check_precision(error_clip: np.ndarray, w_min: np.ndarray, width: int, height: int):
    """Refuse triangles whose projected corners float64 cannot place within PRECISION_PX.

    ``error_clip`` bounds the rounding error of each triangle's clip-space corners, ``w_min``
    is its smallest w; the error in pixels is ``error_clip / w_min * max(width, height) / 2``
    (reference_impl.limits says how the bound is derived).

    >>> check_precision(np.array([1e-12]), np.array([1.0]), 64, 64)
    >>> check_precision(np.array([1.0]), np.array([1.0]), 64, 64)
    Traceback (most recent call last):
    ...
    reference_impl.errors.InvalidInputError: coordinates too large for exact float64 arithmetic: ...
    """
    if not len(error_clip):
        return
    error_px = _pixels_off(error_clip, w_min, width, height)
    worst = int(np.argmax(error_px))
    if not error_px[worst] <= limits.PRECISION_PX:
        raise InvalidInputError(
            "coordinates too large for exact float64 arithmetic: a projected corner may be off "
            f"by {error_px[worst]:.3g} px, over PRECISION_PX ({limits.PRECISION_PX:g} px); "
            "bring the geometry closer to the camera's scale (README, Limits)")


def _inside(clip, planes):
    """Which clip-space points (N, 4) lie on the inner side (>= 0) of every plane (P, 4).

    Each plane's dot product is summed over its nonzero coefficients only, in the order of a
    matrix product, on contiguous coordinates: the view volume's planes have two, of which a 1
    needs no product, and the zero terms of finite points add nothing to the sum (only the sign
    of a zero could differ, which the test ``>= 0`` does not see).
    """
    coordinates = clip.T.copy()
    inside = np.ones(len(clip), bool)
    for plane in np.asarray(planes, np.float64):
        value = None
        for k in np.flatnonzero(plane):
            term = coordinates[k] if plane[k] == 1 else coordinates[k] * plane[k]
            value = term if value is None else value + term
        if value is not None:
            inside &= value >= 0
    return inside


def _vertex_error(homogeneous, ndc_from_world):
    """(V,) rounding bound of each vertex's clip-space coordinates (reference_impl.limits):
    the largest of its product's terms, summed."""
    terms = stacked_product(np.abs(homogeneous), np.abs(ndc_from_world)).T
    # (the largest of four rows: faster than a reduction over an axis of 4)
    return limits.TRANSFORM_ULPS * limits.EPSILON * np.maximum(
        np.maximum(terms[0], terms[1]), np.maximum(terms[2], terms[3]))


def _bound_of_all(points, ndc_from_world) -> float:
    """A bound of :func:`_vertex_error` for every point of ``points`` (V, 3) at once (w = 1),
    from the largest magnitude of each coordinate: each product term grows with its factors,
    so do the sums and their largest (rounding is monotonic); the factor 1 + 2**-40 covers a
    product summed in another order or with fused multiply-adds (a few units in the last
    place). Taken over all of a scene's vertices, it bounds those of the faces seen too."""
    # (np.maximum, not max: a NaN of an unused vertex makes the bound NaN, so each vertex is
    # checked instead, whichever of the two it shows up in)
    largest = np.append(np.maximum(points.max(axis=0), -points.min(axis=0)), 1.0)
    terms = np.abs(ndc_from_world) @ largest
    return float(limits.TRANSFORM_ULPS * limits.EPSILON * terms.max() * (1 + 2.0 ** -40))


def _pixels_off(error_clip, w_min, width: int, height: int):
    """How far, in pixels, a clip-space rounding ``error_clip`` at ``w_min`` may move a projected
    corner (reference_impl.limits)."""
    return error_clip / w_min * max(width, height) / 2


def _check(error, w, width, height):
    """Each triangle's corners placed within PRECISION_PX: ``error`` (T, 3) bounds its corners'
    rounding in clip space, ``w`` (T, 3) holds their w."""
    worst = np.maximum(np.maximum(error[:, 0], error[:, 1]), error[:, 2])
    check_precision(worst, np.minimum(np.minimum(w[:, 0], w[:, 1]), w[:, 2]), width, height)


def check_fragments(screen, width: int, height: int):
    """Refuse triangles over MAX_FRAGMENTS candidate pixels in all (their boxes' centres), and
    return the boxes, ``pixel_bounds(screen, width, height)``, for a rasteriser to reuse.

    >>> c0, c1, r0, r1 = check_fragments(np.array([[[0, 0], [4, 0], [0, 4.]]]), 8, 8)
    >>> c0.tolist(), c1.tolist(), r0.tolist(), r1.tolist()
    ([0], [4], [0], [4])
    """
    bounds = pixel_bounds(screen, width, height)
    c0, c1, r0, r1 = bounds
    candidates = int(np.dot(c1 - c0, r1 - r0))
    if candidates > limits.MAX_FRAGMENTS:
        raise InvalidInputError(f"{candidates:,} candidate pixels to rasterise, over "
                                f"MAX_FRAGMENTS ({limits.MAX_FRAGMENTS:,})")
    return bounds


def triangle_edges(triangles) -> np.ndarray:
    """The (3T, 2, 2) edges of (T, 3, 2) triangles, corner k to corner k + 1.

    >>> triangle_edges(np.array([[[0., 0], [1, 0], [0, 1]]]))[:, :, 0].tolist()   # the x's
    [[0.0, 1.0], [1.0, 0.0], [0.0, 0.0]]
    """
    triangles = np.asarray(triangles, np.float64)
    edges = np.empty((len(triangles), 3, 2, 2))
    edges[:, :, 0] = triangles
    edges[:, :2, 1], edges[:, 2, 1] = triangles[:, 1:], triangles[:, 0]
    return edges.reshape(-1, 2, 2)


def _viewport(clip, eye_depth, width, height):
    """Screen positions (..., 2), 1/w and eye depth / w of clip-space points (..., 4): the
    divide by w, then the viewport (VIEW-06)."""
    w = clip[..., 3]
    viewport = screen_from_ndc(width, height)
    screen = np.empty(clip.shape[:-1] + (2,))
    for axis in (0, 1):
        # The viewport matrix's row, its terms in the order of a matrix product; the others
        # are zeros, which add nothing to a finite sum (a point whose w <= 0, outside the
        # view volume, is replaced by its clipped pieces).
        np.multiply(clip[..., axis] / w, viewport[axis, axis], out=screen[..., axis])
        screen[..., axis] += viewport[axis, 3]
    return screen, 1.0 / w, eye_depth / w
