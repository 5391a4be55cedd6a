"""VIEW-01: the pipeline, stage by stage, from a scene to a framebuffer.

modelling transform (object -> world) -> illumination (in world space: per face for flat
shading, per vertex for Gouraud) -> viewing transform (world -> camera) -> backface culling ->
projection and clipping in homogeneous space -> divide by w and viewport (screen) ->
rasterisation and Z-buffer -> per-pixel illumination for Phong shading, texture lookup
(SHADE-04) -> transparent surfaces composited back to front (LIGHT-08) -> framebuffer.

Gouraud colours and texture coordinates are interpolated perspective-correctly (as OpenGL);
``render(..., interpolation="affine")`` interpolates them linearly on the screen instead, the
course's interpolation along edges then spans, to measure what perspective does to it (a bent
texture, a shifted Gouraud gradient). Phong's normals stay perspective-correct.

A scene's clip region (CLIP-06) is applied before conversion (analytic clipping of the
triangles), during it (a mask every fragment is checked against, the default) or after it (a
full render, its window copied): ``render(..., clip_moment=...)``.
"""
from __future__ import annotations

import inspect
from dataclasses import dataclass

import numpy as np

from reference_impl import limits
from reference_impl.camera import projection, viewing
from reference_impl.camera.viewport import screen_from_ndc
from reference_impl.clip.homogeneous import VIEW_VOLUME_PLANES, clip_with_rounding
from reference_impl.clip.moments import CLIP_MOMENTS, copy_window, region_mask, region_planes
from reference_impl.errors import InvalidInputError
from reference_impl.framebuffer import RenderResult
from reference_impl.geometry.transforms import to_homogeneous
from reference_impl.scene.graph import instances
from reference_impl.scene.model import SHADING_MODES, Camera, Scene
from reference_impl.shading.lighting import illumination_terms
from reference_impl.shading.smooth import interpolate, vertex_normals
from reference_impl.shading.texture import sample, screen_weights
from reference_impl.shading.transparency import composite
from reference_impl.visibility.backface import front_facing_mesh
from reference_impl.visibility.zbuffer import (
    TRIANGLES_PER_BLOCK,
    fragments,
    pixel_bounds,
    zbuffer,
)

GOURAUD = SHADING_MODES.index("gouraud")      # shading modes from here on interpolate corners
VERTICES_PER_BLOCK = 3 << 14      # vertices transformed at once (a multiple of 3, see _times)
# Pixels shaded one by one (Gouraud, Phong, textures) at once: each carries its corners' values
# (about 300 bytes) through interpolation and lighting, so chunks bound the memory per pixel.
PIXELS_PER_CHUNK = 1 << 16

# World coordinates beyond this would overflow the products of the viewing and projection
# transforms (about 1e308 in double precision); within it every stage stays finite.
MAX_COORDINATE = limits.MAX_COORDINATE


@dataclass
class WorldTriangles:
    """Every triangle of the scene in world space, with what the framebuffer needs of it.

    What a flat or unlit face shows, one colour and one normal, is computed on demand for the
    faces that win a pixel (:class:`_FaceShading`): lighting every face of a fine mesh, most of
    them hidden or smaller than a pixel, then copying the result to its corners, was the
    pipeline's largest cost. Gouraud and Phong faces carry corner values, computed here. The
    corners themselves are gathered for the faces that need them only (:meth:`corners_of`).
    """
    vertices: np.ndarray         # (V, 3) world positions of the vertices of every mesh instance
    vertex_index: np.ndarray     # (T, 3) each corner's row in ``vertices``
    ids: np.ndarray              # (T,) instance id (its index in ``instances(scene)``)
    shading: np.ndarray          # (T,) index into SHADING_MODES of the node's shading
    alpha: np.ndarray            # (T,) the course's t = 1 - transparency (1: opaque)
    corner_values: np.ndarray | None   # (T, 3, 11) for Gouraud/Phong/textured faces (else 0):
                                 # linear RGB (for a textured material only the part the texel
                                 # multiplies), shading normal, emission + specular added after
                                 # the texel, texture coordinates; None if no face needs them

    def corners_of(self, faces) -> np.ndarray:
        """(N, 3, 3) world corners of ``faces``."""
        return self.vertices.take(self.vertex_index.take(faces, axis=0), axis=0)

    def normals(self, faces) -> np.ndarray:
        """Unit face normals (counter-clockwise = front) of ``faces``."""
        return _unit_normals(self.corners_of(faces))


def _unit_normals(corners):
    """Unit normals of (T, 3, 3) counter-clockwise corners of faces with an area."""
    cross, length = _cross(corners)
    return cross / length[:, None]


def _cross(corners):
    """(c1 - c0) x (c2 - c0) of (T, 3, 3) corners scaled by its largest component, and its
    length (summed as np.linalg.norm sums, bit for bit, without its reduction over an axis of
    3, ten times slower)."""
    cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    # Scaled by the largest component first: the squared length of a cross product of
    # large (1e99) or tiny (1e-170) edges would overflow or underflow.
    size = np.abs(cross)
    largest = np.maximum(np.maximum(size[:, 0], size[:, 1]), size[:, 2])[:, None]
    cross = np.divide(cross, largest, out=np.zeros_like(cross), where=largest > 0)
    return cross, np.sqrt(cross[:, 0] * cross[:, 0] + cross[:, 1] * cross[:, 1]
                          + cross[:, 2] * cross[:, 2])


def _times(rows, matrix):
    """``rows @ matrix.T`` for (N, 4) rows, three rows to a stack: numpy's stacked product
    computes each row exactly as for the (T, 3, 4) corners of triangles (bit for bit, tested),
    where one (N, 4) product goes to the threaded BLAS, which on this busy 2-core machine spent
    30 times more CPU on it."""
    count = len(rows)
    if count % 3:
        rows = np.concatenate([rows, np.zeros((-count % 3, rows.shape[1]))])
    return (rows.reshape(-1, 3, rows.shape[1]) @ matrix.T).reshape(-1, len(matrix))[:count]


def _transformed(points, target_from_source):
    """(V, 3) points through a 4x4 homogeneous transform, divided by w.

    In blocks (their temporaries stay in the cache), into a Fortran-ordered result: each
    coordinate contiguous, as front_facing_mesh reads them.
    """
    out = np.empty((len(points), 3), order="F")
    for at in range(0, len(points), VERTICES_PER_BLOCK):
        block = _times(to_homogeneous(points[at:at + VERTICES_PER_BLOCK]), target_from_source)
        np.divide(block[:, :3], block[:, 3:], out=out[at:at + VERTICES_PER_BLOCK])
    return out


def camera_matrices(camera: Camera, width: int, height: int):
    """``camera_from_world`` and ``ndc_from_camera`` for a scene camera (VIEW-02..05)."""
    camera_from_world = viewing.look_at(camera.position, camera.target, camera.up)
    aspect = width / height
    if camera.type == "perspective":
        ndc_from_camera = projection.perspective(camera.yfov_deg, aspect, camera.near, camera.far)
    elif camera.type == "orthographic":
        ndc_from_camera = projection.orthographic(camera.ymag, aspect, camera.near, camera.far)
    else:
        focus = float(np.linalg.norm(np.subtract(camera.target, camera.position)))
        ndc_from_camera = projection.oblique(camera.ymag, aspect, camera.near, camera.far,
                                             camera.oblique_angle_deg,
                                             camera.oblique_direction_deg, focus)
    return camera_from_world, ndc_from_camera


def world_triangles(scene: Scene, eye: np.ndarray) -> WorldTriangles:
    """Modelling transform; illumination at the corners for Gouraud and Phong (SHADE-02/03).

    ``eye`` is the homogeneous centre of projection; the view vector of a face points to it.
    Flat and unlit faces are lit later, for those seen (:class:`_FaceShading`).
    """
    parts, offset = [], 0
    for instance in instances(scene):
        mesh, material = scene.meshes[instance.mesh], scene.materials[instance.material]
        vertices = _transformed(mesh.vertices, instance.world_from_object)
        faces = mesh.faces
        # Every vertex within bounds, or else every corner (a vertex no face uses may lie
        # beyond). A NaN is not <= anything, so it is refused too.
        if not (np.abs(vertices).max(initial=0) <= MAX_COORDINATE
                or np.all(np.abs(vertices.take(faces, axis=0)) <= MAX_COORDINATE)):
            raise InvalidInputError(f"node {'/'.join(instance.path)}: mesh {instance.mesh!r} has "
                                    f"world coordinates beyond {MAX_COORDINATE:g} (or not finite)")
        values = None
        if instance.shading in ("gouraud", "phong") or material.texture is not None:
            # Degenerate faces are dropped here (they would count in the vertex normals);
            # elsewhere they are culled with the back faces (front_facing_mesh: no normal).
            corners = vertices.take(faces, axis=0)      # (take: twice as fast as [faces])
            cross, length = _cross(corners)
            keep = length > 0
            faces, corners = faces[keep], corners[keep]
            values = _corner_values(scene, instance, corners, cross[keep] / length[keep, None],
                                    faces, eye)
        count = len(faces)      # (per-face constants as read-only views: nothing to write)
        parts.append((vertices, faces + offset if offset else faces, values,
                      np.broadcast_to(np.int64(instance.id), (count,)),
                      np.broadcast_to(np.int64(SHADING_MODES.index(instance.shading)), (count,)),
                      np.broadcast_to(1.0 - material.transparency, (count,))))
        offset += len(vertices)
    if not parts:
        return WorldTriangles(np.zeros((0, 3)), np.zeros((0, 3), np.int64), np.zeros(0, np.int64),
                              np.zeros(0, np.int64), np.zeros(0), None)
    columns = list(zip(*parts))

    def joined(i):
        return columns[i][0] if len(parts) == 1 else np.concatenate(columns[i])

    corner_values = None
    if any(values is not None for values in columns[2]):
        corner_values = np.concatenate([np.zeros((len(faces), 3, 11)) if values is None
                                        else values for faces, values in zip(columns[1],
                                                                             columns[2])])
    return WorldTriangles(joined(0), joined(1), joined(3), joined(4), joined(5), corner_values)


def _corner_values(scene, instance, corners, normals, faces, eye):
    """(T, 3, 11) corner values of one mesh instance: colour, shading normal, added, uv."""
    mesh, material = scene.meshes[instance.mesh], scene.materials[instance.material]
    face_normals = np.repeat(normals[:, None], 3, axis=1)
    corner_normals = face_normals
    if instance.shading in ("gouraud", "phong"):
        smooth = vertex_normals(_vertices_of(corners, faces, len(mesh.vertices)), faces)[faces]
        # A corner whose faces' normals cancel has no vertex normal: use its face's.
        corner_normals = np.where(np.any(smooth != 0, axis=2, keepdims=True), smooth,
                                  face_normals)
        # gouraud: the model at the vertices (phong: replaced per pixel after the Z-test)
        points = corners.reshape(-1, 3)
        colors, added = (c.reshape(corners.shape) for c in _lit(
            points, corner_normals.reshape(-1, 3), _towards(eye, points), material,
            scene.lights))
    else:       # a textured flat or unlit face: its colours come from _FaceShading
        colors, added = np.zeros_like(corners), np.zeros_like(corners)
    uv = np.zeros(corners.shape[:2] + (2,))
    if material.texture is not None:
        if mesh.uv is None:
            raise InvalidInputError(f"node {'/'.join(instance.path)}: material "
                                    f"{instance.material!r} has a texture but mesh "
                                    f"{instance.mesh!r} has no uv coordinates")
        uv = mesh.uv[faces]
    return np.concatenate([colors, corner_normals, added, uv], axis=2)


class _FaceShading:
    """One colour (and the part added after a texel) and normal per flat or unlit face, for the
    faces seen only, by mesh instance.

    The illumination model is evaluated once per facet, at its centre (SHADE-01); an unlit face
    shows its base colour.
    """

    def __init__(self, scene: Scene, world: WorldTriangles, eye: np.ndarray):
        self.scene, self.world, self.eye = scene, world, eye
        self.instances = instances(scene)

    def __call__(self, faces, added=True):
        """(colours, added, normals) of world faces ``faces`` (N,), each (N, 3) (added: None
        unless asked for; only a texel needs it), each face lit once however often it shows."""
        seen = np.zeros(len(self.world.ids), bool)
        seen[faces] = True
        at = (np.cumsum(seen) - 1).take(faces)
        colours, extra, normals = self.values(np.flatnonzero(seen))
        return (colours.take(at, axis=0), extra.take(at, axis=0) if added else None,
                normals.take(at, axis=0))

    def tables(self, face, per_pixel, background):
        """The framebuffer's flat part at once, from tables of the faces seen.

        ``face`` (P,) is the world face of each pixel, ``len(faces)`` for the background, and
        ``per_pixel`` (F + 1,) marks the faces shaded pixel by pixel (their rows are left to
        them). Returns colour and normal tables (S + 1, 3) float32 of the S flat faces seen, the
        last row the background's (colour, zero normal), and each pixel's row (P,).
        """
        seen = np.zeros(len(per_pixel), bool)
        seen[face] = True
        seen &= ~per_pixel
        seen[-1] = True
        row = (np.cumsum(seen) - 1).take(face)
        colours, _, normals = self.values(np.flatnonzero(seen[:-1]))
        colour_table, normal_table = (np.zeros((len(colours) + 1, 3), np.float32)
                                      for _ in range(2))
        colour_table[:-1], normal_table[:-1] = colours, normals
        colour_table[-1] = background
        return colour_table, normal_table, row

    def values(self, faces):
        """(colours, added, normals) (N, 3) of world faces ``faces`` (N,), increasing."""
        values = [np.empty((len(faces), 3)) for _ in range(3)]
        if not len(faces):
            return values
        which = self.world.ids[faces]
        single = bool(np.all(which == which[0]))      # (one mesh: no sort of its faces)
        for index in which[:1] if single else np.unique(which):
            mine = slice(None) if single else which == index
            for value, new in zip(values, self._shade(self.instances[int(index)], faces[mine])):
                value[mine] = new
        return values

    def _shade(self, instance, faces):
        material = self.scene.materials[instance.material]
        corners = self.world.corners_of(faces)
        normals = _unit_normals(corners)
        added = np.zeros_like(normals)
        if instance.shading == "unlit":
            colors = np.broadcast_to(np.asarray(material.color, float), corners.shape)[:, 0]
        else:      # the model once per facet, at its centre (SHADE-01)
            centres = corners.mean(axis=1)
            colors, added = _lit(centres, normals, _towards(self.eye, centres), material,
                                 self.scene.lights)
        return colors, added, normals


def _lit(points, normals, to_viewer, material, lights):
    """(colour, added) at points: the whole model, or for a textured material its two parts.

    A texel multiplies only what the surface's colour reflects (OpenGL's modulate with a separate
    specular colour), so a textured material keeps the two parts apart, each clipped to [0, 1].
    """
    reflected, added = illumination_terms(points, normals, to_viewer, material, lights)
    if material.texture is None:
        return np.clip(reflected + added, 0, 1), np.zeros_like(added)
    return np.clip(reflected, 0, 1), np.clip(added, 0, 1)


def _towards(eye: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Unit vectors from points to the centre of projection (a direction when w = 0)."""
    to_viewer = eye[:3] - eye[3] * points
    return to_viewer / np.linalg.norm(to_viewer, axis=1, keepdims=True)


def _vertices_of(corners: np.ndarray, faces: np.ndarray, count: int) -> np.ndarray:
    """World positions of a mesh's vertices, from the corners of its (kept) faces."""
    vertices = np.zeros((count, 3))
    vertices[faces.ravel()] = corners.reshape(-1, 3)
    return vertices


def lighting_viewer(camera: Camera, eye: np.ndarray) -> np.ndarray:
    """Where the lighting's view vectors point (LIGHT-06): the centre of projection ``eye``, or
    for an infinite viewer the camera's backward axis, a point at infinity (w = 0)."""
    if camera.viewer == "infinite" and eye[3] != 0:
        backward = np.subtract(camera.position, camera.target)
        return np.append(backward / np.linalg.norm(backward), 0.0)
    return eye


INTERPOLATIONS = ("perspective", "affine")


def render(scene: Scene, rasterize=zbuffer, interpolation: str = "perspective",
           clip_moment: str = "during") -> RenderResult:
    """Render a scene: colour, depth (positive eye z, inf background), instance ids, normals.

    Depth, ids and normals are those of the nearest surface, transparent or not; the colour of a
    transparent surface is combined with the colours behind it (LIGHT-08). Outside the scene's
    clip region (if any) the framebuffer keeps the background.

    Every refusal (a limit of ``reference_impl.limits``, a malformed model) is an
    InvalidInputError whose one-line message starts with the scene's file and ``render:``.
    """
    try:
        return _render(scene, rasterize, interpolation, clip_moment)
    except InvalidInputError as exc:
        raise InvalidInputError(f"{scene.source or scene.name}: render: {exc}") from None


def check_budget(scene: Scene):
    """Refuse, before any work, a render over the instance count or the memory budget."""
    found = instances(scene)
    if len(found) > limits.MAX_INSTANCES:
        raise InvalidInputError(f"{len(found):,} instances, over MAX_INSTANCES "
                                f"({limits.MAX_INSTANCES:,})")
    faces = [len(scene.meshes[i.mesh].faces) for i in found]
    smooth = sum(n for n, i in zip(faces, found) if i.shading in ("gouraud", "phong")
                 or scene.materials[i.material].texture is not None)
    layers = sum(1 for i in found if scene.materials[i.material].transparency > 0)
    too_big = limits.budget_error(scene.width, scene.height, sum(faces), smooth, layers)
    if too_big:
        raise InvalidInputError(too_big)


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
    error_px = error_clip / w_min * max(width, height) / 2
    worst = int(np.argmax(error_px))
    if not error_px[worst] <= limits.PRECISION_PX:
        raise InvalidInputError(
            "coordinates too large for exact float64 arithmetic: a projected corner may be off "
            f"by {error_px[worst]:.3g} px, over PRECISION_PX ({limits.PRECISION_PX:g} px); "
            "bring the geometry closer to the camera's scale (README, Limits)")


def _render(scene: Scene, rasterize, interpolation: str, clip_moment: str) -> RenderResult:
    check_budget(scene)
    if interpolation not in INTERPOLATIONS:
        raise InvalidInputError(f"interpolation: expected one of {', '.join(INTERPOLATIONS)},"
                                f" got {interpolation!r}")
    if clip_moment not in CLIP_MOMENTS:
        raise InvalidInputError(f"clip_moment: expected one of {', '.join(CLIP_MOMENTS)}, got "
                                f"{clip_moment!r}")
    region, mask, planes = scene.clip_region, None, VIEW_VOLUME_PLANES
    if region is not None:
        if clip_moment == "after":
            return copy_window(_render(_without_region(scene), rasterize, interpolation,
                                       "during"),
                               region_mask(region, scene.width, scene.height), scene.background)
        if clip_moment == "during":
            mask = region_mask(region, scene.width, scene.height)
            rasterize = _masked(rasterize, mask)
        else:
            planes = np.vstack([VIEW_VOLUME_PLANES,
                                region_planes(region, scene.width, scene.height)])
    width, height = scene.width, scene.height
    camera_from_world, ndc_from_camera = camera_matrices(scene.camera, width, height)
    ndc_from_world = ndc_from_camera @ camera_from_world
    eye = projection.centre_of_projection(ndc_from_world)
    viewer = lighting_viewer(scene.camera, eye)
    world = world_triangles(scene, viewer)
    # HSR-01. A face without area has no normal: culled with the back faces (so no test of
    # its area is needed after this one).
    visible = np.flatnonzero(front_facing_mesh(world.vertices, world.vertex_index, eye))

    screen, inv_w, depth_over_w, attributes, visible = _project(
        world, visible, camera_from_world, ndc_from_world, planes, width, height)
    buffers = rasterize(screen, inv_w, depth_over_w, width, height)      # HSR-07
    fragment = _Fragments(scene, world, visible, attributes, inv_w, viewer, interpolation)

    # The world face of every pixel, the background a last row: flat faces are read off tables
    # of their values, and only the pixels of smooth or textured faces are shaded one by one.
    face = np.append(visible, len(world.ids)).take(buffers.triangle.reshape(-1))
    ids = np.append(world.ids, -1).astype(np.int32).take(face).reshape(height, width)
    per_pixel = np.append(fragment.per_pixel_faces(), False)
    face_colours, face_normals, row = fragment.faces.tables(face, per_pixel, scene.background)
    color = face_colours.take(row, axis=0).reshape(height, width, 3)
    normals = face_normals.take(row, axis=0).reshape(height, width, 3)
    per_pixel_at = np.flatnonzero(per_pixel.take(face))
    for at in range(0, len(per_pixel_at), PIXELS_PER_CHUNK):
        pixels = per_pixel_at[at:at + PIXELS_PER_CHUNK]
        triangle = buffers.triangle.reshape(-1)[pixels]
        weights = buffers.weights_at(pixels) if fragment.needs_weights(triangle) else None
        colours, shading_normals = fragment.shade(triangle, weights)
        color.reshape(-1, 3)[pixels] = colours
        normals.reshape(-1, 3)[pixels] = shading_normals
    clear = world.alpha[visible] < 1
    if clear.any():     # LIGHT-08: the opaque surfaces first, then the transparent ones over them
        for channel, value in enumerate(scene.background):
            color[..., channel] = value
        opaque = np.flatnonzero(~clear)
        solid = rasterize(screen[opaque], inv_w[opaque], depth_over_w[opaque], width, height)
        seen = solid.triangle >= 0
        color[seen] = fragment.shade(opaque[solid.triangle[seen]], solid.weights[seen])[0]
        see_through = np.flatnonzero(clear)
        pixel, local, lam = fragments(screen[see_through], width, height, mask)
        triangle = see_through[local]
        depth = (lam * depth_over_w[triangle]).sum(axis=1) / (lam * inv_w[triangle]).sum(axis=1)
        front = depth < solid.depth.reshape(-1)[pixel]
        pixel, triangle, lam, depth = pixel[front], triangle[front], lam[front], depth[front]
        weights = lam * inv_w[triangle]
        layer_colours = fragment.shade(triangle, weights / weights.sum(axis=1, keepdims=True))[0]
        color.reshape(-1, 3)[:] = composite(color.reshape(-1, 3), pixel, depth, layer_colours,
                                            world.alpha[visible[triangle]])
    edges = screen.take([0, 1, 1, 2, 2, 0], axis=1).reshape(-1, 2, 2)    # corner k to k + 1
    return RenderResult(color, buffers.depth.astype(np.float32), ids, normals, edges, screen)


def _project(world, visible, camera_from_world, ndc_from_world, planes, width, height):
    """Projection, clipping in homogeneous space and viewport of the faces seen.

    Returns the triangles to rasterise: screen corners (T, 3, 2), 1/w and eye depth / w (T, 3),
    corner attributes (T, 3, K) and the face each comes from (T,).

    Each vertex is projected once (about six faces share it); a triangle inside every plane,
    most of a scene's, takes its vertices' values, and only the others are clipped, corner by
    corner (``clip_to_view_volume``). The values are those of the corners projected one by one,
    bit for bit, in the same order.
    """
    corner_of = world.vertex_index[visible]
    # Only the vertices of the faces seen (a third of a closed mesh's), renumbered; they are
    # within MAX_COORDINATE (world_triangles checked every corner).
    used = np.zeros(len(world.vertices), bool)
    used[corner_of] = True
    vertices = world.vertices[used]
    corner_of = (np.cumsum(used) - 1).take(corner_of)
    homogeneous = to_homogeneous(vertices)
    clip = _times(homogeneous, ndc_from_world)
    # Rounding bound of each clip-space corner (reference_impl.limits): the product's terms.
    terms = _times(np.abs(homogeneous), np.abs(ndc_from_world)).T    # (max of rows: faster
    vertex_error = limits.TRANSFORM_ULPS * limits.EPSILON * np.maximum(   # than a reduction)
        np.maximum(terms[0], terms[1]), np.maximum(terms[2], terms[3]))
    eye_depth = -_times(homogeneous, camera_from_world)[:, 2:3]
    inside = _inside(clip, planes).take(corner_of)
    inside = inside[:, 0] & inside[:, 1] & inside[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):    # w <= 0 only outside the volume
        screen, inv_w, depth_over_w = _viewport(clip, eye_depth[:, 0], width, height)
    screen, inv_w, depth_over_w = (a.take(corner_of, axis=0) for a in
                                   (screen, inv_w, depth_over_w))
    # Everything interpolated across a triangle rides through clipping as a corner attribute
    # (linear in clip space): eye depth, and where some face needs them colour, shading normal,
    # world position, the colour added after a texel, texture coordinates.
    attributes = eye_depth.take(corner_of, axis=0)
    if world.corner_values is not None:
        values = world.corner_values[visible]
        attributes = np.concatenate([attributes, values[..., 0:6], world.corners_of(visible),
                                     values[..., 6:11]], axis=2)
    if inside.all():
        _check(vertex_error, clip[:, 3], screen, width, height, corner_of)
        return screen, inv_w, depth_over_w, attributes, visible
    corner_error = vertex_error.take(corner_of)
    keep, cut = np.flatnonzero(inside), np.flatnonzero(~inside)
    pieces, piece_attributes, piece_of, piece_error = clip_with_rounding(
        clip.take(corner_of[cut], axis=0), attributes[cut], corner_error[cut], planes)
    piece_screen, piece_inv_w, piece_depth = _viewport(pieces, piece_attributes[..., 0], width,
                                                       height)
    _check(np.concatenate([corner_error[keep], np.repeat(piece_error[:, None], 3, axis=1)]),
           np.concatenate([clip[:, 3].take(corner_of[keep]), pieces[..., 3]]),
           np.concatenate([screen[keep], piece_screen]), width, height)
    # In drawing order, the pieces of a triangle where it was (as clip_to_view_volume does).
    source = np.concatenate([keep, cut[piece_of]])
    order = np.argsort(source, kind="stable")
    return (np.concatenate([screen[keep], piece_screen])[order],
            np.concatenate([inv_w[keep], piece_inv_w])[order],
            np.concatenate([depth_over_w[keep], piece_depth])[order],
            np.concatenate([attributes[keep], piece_attributes])[order], visible[source[order]])


def _inside(clip, planes):
    """Which clip-space points (N, 4) lie on the inner side (>= 0) of every plane (P, 4).

    Each plane's dot product is summed over its nonzero coefficients only, in the order of a
    matrix product: the view volume's planes have two, and the zero terms of finite points add
    nothing to the sum (bit for bit).
    """
    inside = np.ones(len(clip), bool)
    for plane in np.asarray(planes, np.float64):
        value = np.zeros(len(clip))
        for k in np.flatnonzero(plane):
            value += clip[:, k] * plane[k]
        inside &= value >= 0
    return inside


def _check(error, w, screen, width, height, corner_of=None):
    """The limits on what is rasterised: each triangle's corners placed within PRECISION_PX
    (``error`` (T, 3) bounds its corners' rounding in clip space, ``w`` (T, 3) their w; or both
    (V,) per vertex, with ``corner_of`` (T, 3) the corners' vertices), and at most MAX_FRAGMENTS
    candidate pixels in all."""
    if corner_of is not None:
        # The largest error over the smallest w bounds every triangle's ratio: when it passes,
        # so does each triangle, and the per-corner arrays are not needed.
        if not (len(error) and error.max() / w.min() * max(width, height) / 2
                <= limits.PRECISION_PX):
            error, w = error.take(corner_of), w.take(corner_of)
    if error.ndim == 2:
        worst = np.maximum(np.maximum(error[:, 0], error[:, 1]), error[:, 2])
        check_precision(worst, np.minimum(np.minimum(w[:, 0], w[:, 1]), w[:, 2]), width, height)
    candidates = 0
    for at in range(0, len(screen), TRIANGLES_PER_BLOCK):      # (temporaries in the cache)
        c0, c1, r0, r1 = pixel_bounds(screen[at:at + TRIANGLES_PER_BLOCK], width, height)
        candidates += int(np.sum((c1 - c0) * (r1 - r0)))
    if candidates > limits.MAX_FRAGMENTS:
        raise InvalidInputError(f"{candidates:,} candidate pixels to rasterise, over "
                                f"MAX_FRAGMENTS ({limits.MAX_FRAGMENTS:,})")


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


def _without_region(scene: Scene) -> Scene:
    import dataclasses
    return dataclasses.replace(scene, clip_region=None)


def _masked(rasterize, mask):
    """The rasteriser with CLIP-06's mask checked for every fragment.

    A visibility stage that takes no mask (painter, BSP, Warnock, ...) has its buffers cleared
    outside it instead: each pixel is decided alone, so dropping the fragments outside the mask
    or the pixels they made gives the same buffers.
    """
    if "mask" in inspect.signature(rasterize).parameters:
        def masked(screen, inv_w, depth_over_w, width, height):
            return rasterize(screen, inv_w, depth_over_w, width, height, mask=mask)
        return masked

    def cleared(screen, inv_w, depth_over_w, width, height):
        buffers = rasterize(screen, inv_w, depth_over_w, width, height)
        buffers.depth[~mask], buffers.triangle[~mask] = np.inf, -1
        buffers.weights[~mask] = 0
        return buffers
    return cleared


class _Fragments:
    """Colours of fragments: clipped triangles (indices into ``attributes``) and their
    perspective-correct barycentric weights."""

    def __init__(self, scene, world, visible, attributes, inv_w, viewer, interpolation):
        self.scene, self.world, self.visible = scene, world, visible
        self.attributes, self.inv_w, self.viewer = attributes, inv_w, viewer
        self.affine = interpolation == "affine"
        self.materials = {i.id: scene.materials[i.material] for i in instances(scene)}
        self.textured = {i: m.texture for i, m in sorted(self.materials.items())
                         if m.texture is not None}
        self.faces = _FaceShading(scene, world, viewer)

    def per_pixel_faces(self) -> np.ndarray:
        """(F,) bool over the world faces: those shaded pixel by pixel (smooth or textured)."""
        smooth = self.world.shading >= GOURAUD
        if self.textured:
            smooth |= np.isin(self.world.ids, list(self.textured))
        return smooth

    def needs_weights(self, triangle) -> bool:
        """Whether shading these fragments uses their weights (smooth or textured faces)."""
        if self.textured or np.any(self.world.shading[self.visible] >= GOURAUD):
            return bool(np.any(self.world.shading[self.visible[triangle]] >= GOURAUD)
                        or np.any(np.isin(self.world.ids[self.visible[triangle]],
                                          list(self.textured))))
        return False

    def shade(self, triangle, weights):
        """(colours, shading normals) of fragments (N,) with weights (N, 3) (None will do
        where :meth:`needs_weights` says so)."""
        attributes, source = self.attributes, self.visible[triangle]
        shading = self.world.shading[source]
        # Unlit and flat faces show one colour and normal, computed once per face seen.
        flat = shading < GOURAUD
        textured = bool(self.textured)
        if flat.all():
            colours, added, normals = self.faces(source, textured)
        else:
            colours, added, normals = (np.zeros((len(triangle), 3)) for _ in range(3))
            colours[flat], added[flat], normals[flat] = self.faces(source[flat])
        smooth = np.flatnonzero(~flat)
        if len(smooth):
            values = interpolate(weights[smooth], attributes[triangle[smooth], :, 1:13])
            if self.affine:         # the course's spans: colours linear on the screen
                spans = screen_weights(weights[smooth], self.inv_w[triangle[smooth]])
                values[:, 0:3] = interpolate(spans, attributes[triangle[smooth], :, 1:4])
                values[:, 9:12] = interpolate(spans, attributes[triangle[smooth], :, 10:13])
            colours[smooth], added[smooth] = values[:, 0:3], values[:, 9:12]
            # Corner normals that cancel at a pixel leave no interpolated direction: the face's.
            length = np.linalg.norm(values[:, 3:6], axis=1, keepdims=True)
            normals[smooth] = np.where(length > 0, values[:, 3:6] / np.where(length > 0, length, 1),
                                       self.world.normals(source[smooth]))
            per_pixel = shading[smooth] == SHADING_MODES.index("phong")
            phong = smooth[per_pixel]
            colours[phong], added[phong] = self._phong(self.world.ids[source[phong]],
                                                       values[per_pixel, 6:9], normals[phong])
        for instance_id, texture in self.textured.items():
            mine = np.flatnonzero(self.world.ids[source] == instance_id)   # SHADE-04
            if not len(mine):
                continue
            mapping = (screen_weights(weights[mine], self.inv_w[triangle[mine]]) if self.affine
                       else weights[mine])
            uv = interpolate(mapping, attributes[triangle[mine], :, 13:15])
            colours[mine] = np.clip(colours[mine] * sample(texture, uv) + added[mine], 0, 1)
        return colours, normals

    def _phong(self, ids, points, normals):
        """SHADE-03: the illumination model at every pixel, with the interpolated normal."""
        colours, added = np.empty_like(points), np.empty_like(points)
        for instance_id in np.unique(ids):
            mine = ids == instance_id
            colours[mine], added[mine] = _lit(points[mine], normals[mine],
                                              _towards(self.viewer, points[mine]),
                                              self.materials[int(instance_id)],
                                              self.scene.lights)
        return colours, added
