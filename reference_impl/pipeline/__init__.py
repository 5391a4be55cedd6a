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

The stages live in one module each: ``world`` (modelling transform, corner values),
``illumination`` (the model inside the pipeline), ``screen`` (projection, clipping, viewport and
the limits on rasterisation), ``shading`` (what each pixel shows). :func:`check_scene` is the
pipeline's boundary: the stages after it trust what they receive.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from reference_impl import limits
from reference_impl.camera import projection, viewing
from reference_impl.clip.homogeneous import VIEW_VOLUME_PLANES
from reference_impl.clip.moments import CLIP_MOMENTS, copy_window, region_mask, region_planes
from reference_impl.errors import InvalidInputError, check_faces
from reference_impl.framebuffer import Later, RenderResult
from reference_impl.pipeline.illumination import lighting_viewer
from reference_impl.pipeline.screen import check_fragments, screen_triangles, triangle_edges
from reference_impl.pipeline.shading import Fragments
from reference_impl.pipeline.world import world_triangles
from reference_impl.raster.triangles import fragments
from reference_impl.scene.graph import Instance, instances
from reference_impl.scene.model import Camera, Scene
from reference_impl.shading.lighting import check_light
from reference_impl.shading.transparency import composite
from reference_impl.visibility.backface import front_facing_mesh
from reference_impl.visibility.stage import VisibilityStage, is_fragment_stage
from reference_impl.visibility.zbuffer import zbuffer

# Pixels shaded one by one (Gouraud, Phong, textures) at once: each carries its corners' values
# (about 300 bytes) through interpolation and lighting, so chunks bound the memory per pixel.
PIXELS_PER_CHUNK = 1 << 16

INTERPOLATIONS = ("perspective", "affine")


def render(scene: Scene, rasterize: VisibilityStage = zbuffer,
           interpolation: str = "perspective", clip_moment: str = "during") -> RenderResult:
    """Render a scene: colour, depth (positive eye z, inf background), instance ids, normals,
    and the index of each pixel's triangle in its mesh (``triangle_ids``).

    Depth, ids and normals are those of the nearest surface, transparent or not; the colour of a
    transparent surface is combined with the colours behind it (LIGHT-08). Outside the scene's
    clip region (if any) the framebuffer keeps the background.

    Every refusal (a limit of ``reference_impl.limits``, a malformed model) is an
    InvalidInputError whose one-line message starts with the scene's file and ``render:``.

    >>> from reference_impl.scene.examples import one_triangle
    >>> result = render(one_triangle())
    >>> result.ids.tolist()             # the one pixel centre the triangle covers
    [[-1, -1, -1, -1], [-1, -1, 0, -1], [-1, -1, -1, -1], [-1, -1, -1, -1]]
    >>> result.color[1, 2].tolist(), float(result.depth[1, 2])
    ([0.5, 0.25, 0.0], 5.0)
    >>> int(result.triangle_ids[1, 2]), result.triangle_keys.tolist()  # (instance, face) rows
    (0, [[0, 0]])
    """
    try:
        return _render(scene, rasterize, interpolation, clip_moment)
    except InvalidInputError as exc:
        raise InvalidInputError(f"{scene.source or scene.name}: render: {exc}") from None


def camera_matrices(camera: Camera, width: int, height: int):
    """``camera_from_world`` and ``ndc_from_camera`` for a scene camera (VIEW-02..05).

    >>> from reference_impl.scene.model import Camera
    >>> camera_from_world, ndc_from_camera = camera_matrices(
    ...     Camera("orthographic", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0)), 4, 4)
    >>> (camera_from_world @ [0, 0, 0, 1]).tolist()     # the target, 5 in front of the eye
    [0.0, 0.0, -5.0, 1.0]
    """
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


def check_scene(scene: Scene) -> list[Instance]:
    """Refuse, before any work, what the render cannot take: more instances than
    MAX_INSTANCES, a face whose vertex index is not one of its mesh's, uv coordinates not one
    pair a vertex, a render over the memory budget, a light the model cannot use (non-finite
    coordinates are refused by the first stage, on the world coordinates).

    This is the pipeline's boundary (a scene built in code has not been through the loader);
    the stages after it trust what they receive. Returns the scene's instances
    (``scene.graph.instances``), which the stages are given: the graph is walked once a render.

    >>> import dataclasses
    >>> from reference_impl.scene.examples import one_triangle
    >>> from reference_impl.scene.model import Light
    >>> check_scene(dataclasses.replace(one_triangle(), lights=[Light("point")]))
    Traceback (most recent call last):
    ...
    reference_impl.errors.InvalidInputError: lights[0]: light.position: expected shape 3, got ()
    """
    for index, light in enumerate(scene.lights):
        try:
            check_light(light)
        except InvalidInputError as exc:
            raise InvalidInputError(f"lights[{index}]: {exc}") from None
    found = instances(scene)
    if len(found) > limits.MAX_INSTANCES:
        raise InvalidInputError(f"{len(found):,} instances, over MAX_INSTANCES "
                                f"({limits.MAX_INSTANCES:,})")
    for name in sorted({i.mesh for i in found}):
        mesh = scene.meshes[name]
        check_faces(mesh.faces, len(mesh.vertices), f"mesh {name!r}: faces")
        if mesh.uv is not None and np.shape(mesh.uv) != (len(mesh.vertices), 2):
            raise InvalidInputError(f"mesh {name!r}: uv: expected one (u, v) a vertex, shape "
                                    f"({len(mesh.vertices)}, 2), got {np.shape(mesh.uv)}")
    faces = [len(scene.meshes[i.mesh].faces) for i in found]
    smooth = sum(n for n, i in zip(faces, found) if i.shading in ("gouraud", "phong")
                 or scene.materials[i.material].texture is not None)
    layers = sum(1 for i in found if scene.materials[i.material].transparency > 0)
    too_big = limits.budget_error(scene.width, scene.height, sum(faces), smooth, layers)
    if too_big:
        raise InvalidInputError(too_big)
    return found


def _render(scene: Scene, rasterize: VisibilityStage, interpolation: str, clip_moment: str,
            found: list[Instance] | None = None) -> RenderResult:
    found = check_scene(scene) if found is None else found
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
                                       "during", found),
                               region_mask(region, scene.width, scene.height), scene.background)
        if clip_moment == "during":
            mask = region_mask(region, scene.width, scene.height)
        else:
            planes = np.vstack([VIEW_VOLUME_PLANES,
                                region_planes(region, scene.width, scene.height)])
    width, height = scene.width, scene.height
    camera_from_world, ndc_from_camera = camera_matrices(scene.camera, width, height)
    ndc_from_world = ndc_from_camera @ camera_from_world
    eye = projection.centre_of_projection(ndc_from_world)
    viewer = lighting_viewer(scene.camera, eye)
    world = world_triangles(scene, viewer, found)
    # HSR-01. A face without area has no normal: culled with the back faces (so no test of
    # its area is needed after this one).
    visible = np.flatnonzero(front_facing_mesh(world.vertices, world.vertex_index, eye,
                                               check_input=False))

    screen, inv_w, depth_over_w, attributes, visible = screen_triangles(
        world, visible, camera_from_world, ndc_from_world, planes, width, height)
    bounds = check_fragments(screen, width, height)
    buffers = _rasterized(rasterize, screen, inv_w, depth_over_w, width, height, mask,
                          bounds)      # HSR-07
    fragment = Fragments(scene, world, visible, attributes, inv_w, viewer, interpolation, found)

    # Tables over the rasterised triangles, the background a last row (the triangle -1 of its
    # pixels), each read once per pixel: the world face's id, whether the face is shaded pixel
    # by pixel (smooth or textured), and the row of the flat faces' colours and normals.
    triangle = buffers.triangle.reshape(-1)
    face_of = np.append(visible, len(world.ids))
    ids = np.append(world.ids, -1).astype(np.int32).take(face_of).take(triangle)
    per_pixel = np.append(fragment.per_pixel_faces(), False)
    face_colours, face_normals, row_of = fragment.faces.tables(face_of, triangle, per_pixel,
                                                               scene.background)
    if len(row_of) < len(triangle):     # fewer triangles than pixels: tables by triangle,
        face_colours, face_normals = (t.take(row_of, axis=0) for t in (face_colours, face_normals))
        row = triangle                  # (one gather a pixel less)
    else:
        row = row_of.take(triangle)
    color = face_colours.take(row, axis=0).reshape(height, width, 3)
    per_pixel_at = (np.flatnonzero(per_pixel.take(face_of).take(triangle)) if per_pixel.any()
                    else np.zeros(0, np.int64))        # (all flat: no pass over the pixels)
    shading_normals = []      # (pixels, their normals), over the faces' in the normal image
    for at in range(0, len(per_pixel_at), PIXELS_PER_CHUNK):
        pixels = per_pixel_at[at:at + PIXELS_PER_CHUNK]
        shaded = triangle[pixels]
        weights = buffers.weights_at(pixels) if fragment.needs_weights(shaded) else None
        colours, normals = fragment.shade(shaded, weights)
        color.reshape(-1, 3)[pixels] = colours
        shading_normals.append((pixels, normals.astype(np.float32)))
    clear = world.alpha[visible] < 1
    if clear.any():     # LIGHT-08: the opaque surfaces first, then the transparent ones over them
        for channel, value in enumerate(scene.background):
            color[..., channel] = value
        opaque = np.flatnonzero(~clear)
        solid = _rasterized(rasterize, screen[opaque], inv_w[opaque], depth_over_w[opaque],
                            width, height, mask, tuple(b[opaque] for b in bounds))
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
    faces = world.faces          # (None only for triangles a test builds without their faces)
    return RenderResult(color, buffers.depth.astype(np.float32), ids.reshape(height, width),
                        Later(_normal_image, (face_normals, row, shading_normals, height, width)),
                        Later(triangle_edges, (screen,)), screen,
                        None if faces is None else Later(_triangle_image,
                                                         (faces, face_of, buffers.triangle)),
                        None if faces is None else Later(_triangle_keys,
                                                         (world.ids, faces, visible)),
                        Later(np.stack, ((inv_w, depth_over_w), 2)))


def _triangle_image(faces: np.ndarray, face_of: np.ndarray, triangle: np.ndarray) -> np.ndarray:
    """(H, W) int32: the index in its mesh of the world face each pixel's triangle came from
    (``face_of``: the world face of each rasterised triangle, the background last), -1 for
    the background."""
    return np.append(faces, -1).astype(np.int32).take(face_of).take(triangle)


def _triangle_keys(ids: np.ndarray, faces: np.ndarray, visible: np.ndarray) -> np.ndarray:
    """(T, 2) int64: (instance id, index in the mesh's faces) of each rasterised triangle."""
    return np.stack([ids.take(visible), faces.take(visible)], axis=1).astype(np.int64)


def _normal_image(face_normals, row, shading_normals, height: int, width: int) -> np.ndarray:
    """The (H, W, 3) normals: each pixel's row of the faces' table, then the normals of the
    pixels shaded one by one, (pixels, normals) pairs."""
    normals = face_normals.take(row, axis=0)
    for pixels, values in shading_normals:
        normals[pixels] = values
    return normals.reshape(height, width, 3)


def _without_region(scene: Scene) -> Scene:
    return dataclasses.replace(scene, clip_region=None)


def _rasterized(rasterize: VisibilityStage, screen, inv_w, depth_over_w, width, height, mask,
                bounds):
    """The visibility stage's buffers, with CLIP-06's mask (None: none) and the triangles'
    pixel boxes ``bounds`` handed to a fragment stage (``visibility.stage``).

    Any other stage (painter, BSP, Warnock, ...) has its buffers cleared outside the mask
    instead: each pixel is decided alone, so dropping the fragments outside the mask or the
    pixels they made gives the same buffers.
    """
    if is_fragment_stage(rasterize):
        return rasterize(screen, inv_w, depth_over_w, width, height, mask=mask, bounds=bounds)
    buffers = rasterize(screen, inv_w, depth_over_w, width, height)
    if mask is not None:
        buffers.depth[~mask], buffers.triangle[~mask] = np.inf, -1
        buffers.weights[~mask] = 0
    return buffers
