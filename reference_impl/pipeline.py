"""VIEW-01: the pipeline, stage by stage, from a scene to a framebuffer.

modelling transform (object -> world) -> illumination (in world space, per face) -> viewing
transform (world -> camera) -> backface culling -> projection and clipping in homogeneous space
-> divide by w and viewport (screen) -> rasterisation and Z-buffer -> framebuffer.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reference_impl.camera import projection, viewing
from reference_impl.camera.viewport import screen_from_ndc
from reference_impl.clip.homogeneous import FAR_PLANE, GUARD_PLANES, NEAR_PLANE, clip_triangles
from reference_impl.errors import InvalidInputError
from reference_impl.framebuffer import RenderResult
from reference_impl.geometry.transforms import to_homogeneous
from reference_impl.scene.graph import instances
from reference_impl.scene.model import Camera, Scene
from reference_impl.shading.lighting import illuminate
from reference_impl.visibility.backface import front_facing
from reference_impl.visibility.zbuffer import zbuffer


# World coordinates beyond this would overflow the products of the viewing and projection
# transforms (about 1e308 in double precision); within it every stage stays finite.
MAX_COORDINATE = 1e100


@dataclass
class WorldTriangles:
    """Every triangle of the scene in world space, with what the framebuffer needs of it."""
    corners: np.ndarray      # (T, 3, 3)
    normals: np.ndarray      # (T, 3) unit face normals (counter-clockwise = front)
    colors: np.ndarray       # (T, 3) linear RGB, lit or unlit per the node's shading mode
    ids: np.ndarray          # (T,) instance id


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
    """Modelling transform and per-face illumination (SHADE-01 flat, or unlit base colour).

    ``eye`` is the homogeneous centre of projection; the view vector of a face points to it.
    """
    parts = []
    for instance in instances(scene):
        mesh, material = scene.meshes[instance.mesh], scene.materials[instance.material]
        corners = to_homogeneous(mesh.vertices) @ instance.world_from_object.T
        corners = (corners[:, :3] / corners[:, 3:])[mesh.faces]
        if not np.all(np.abs(corners) <= MAX_COORDINATE):
            raise InvalidInputError(f"node {'/'.join(instance.path)}: mesh {instance.mesh!r} has "
                                    f"world coordinates beyond {MAX_COORDINATE:g} (or not finite)")
        normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        # A degenerate (zero-area) triangle covers no pixel and has no normal to light: drop it.
        keep = length[:, 0] > 0
        corners, normals = corners[keep], normals[keep] / length[keep]
        if instance.shading == "unlit":
            colors = np.broadcast_to(np.asarray(material.color, float), normals.shape)
        else:   # flat: the model evaluated once per facet, at its centre, with its face normal
            centres = corners.mean(axis=1)
            to_viewer = eye[:3] - eye[3] * centres
            to_viewer /= np.linalg.norm(to_viewer, axis=1, keepdims=True)
            colors = illuminate(centres, normals, to_viewer, material, scene.lights)
        parts.append((corners, normals, colors, np.full(len(corners), instance.id)))
    if not parts:
        return WorldTriangles(np.zeros((0, 3, 3)), np.zeros((0, 3)), np.zeros((0, 3)),
                              np.zeros(0, np.int64))
    return WorldTriangles(*(np.concatenate(column) for column in zip(*parts)))


def render(scene: Scene, rasterize=zbuffer) -> RenderResult:
    """Render a scene: colour, depth (positive eye z, inf background), instance ids, normals."""
    width, height = scene.width, scene.height
    camera_from_world, ndc_from_camera = camera_matrices(scene.camera, width, height)
    ndc_from_world = ndc_from_camera @ camera_from_world
    eye = projection.centre_of_projection(ndc_from_world)
    world = world_triangles(scene, eye)
    visible = np.flatnonzero(front_facing(world.corners, eye))           # HSR-01

    clip = to_homogeneous(world.corners[visible]) @ ndc_from_world.T
    eye_depth = -(to_homogeneous(world.corners[visible]) @ camera_from_world.T)[..., 2:3]
    for plane in (NEAR_PLANE, FAR_PLANE, *GUARD_PLANES):
        clip, eye_depth, kept = clip_triangles(clip, plane, eye_depth)
        visible = visible[kept]
    w = clip[..., 3]
    screen = (np.concatenate([clip[..., :3] / w[..., None], np.ones_like(w[..., None])], -1)
              @ screen_from_ndc(width, height).T)[..., :2]
    buffers = rasterize(screen, 1.0 / w, eye_depth[..., 0] / w, width, height)  # HSR-07

    hit = buffers.triangle >= 0
    source = visible[buffers.triangle[hit]]
    color = np.empty((height, width, 3), np.float32)
    color[:] = scene.background
    color[hit] = world.colors[source]
    ids = np.full((height, width), -1, np.int32)
    ids[hit] = world.ids[source]
    normals = np.zeros((height, width, 3), np.float32)
    normals[hit] = world.normals[source]
    edges = np.stack([screen, np.roll(screen, -1, axis=1)], axis=2).reshape(-1, 2, 2)
    return RenderResult(color, buffers.depth.astype(np.float32), ids, normals, edges)
