"""Lit colour compared where two renders see the same object, in 1/255 steps, and the course's
model evaluated at each pixel's own surface point (what a per-fragment renderer computes)."""
from __future__ import annotations

import dataclasses

import numpy as np

from conformance.judging import metrics
from reference_impl.camera.projection import centre_of_projection
from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline import camera_matrices, render
from reference_impl.scene.graph import instances
from reference_impl.scene.model import Scene
from reference_impl.shading.lighting import illuminate

# Half a rounding step is what exact 8-bit output can differ by; one step allows float32 noise.
LIT_THRESHOLD_STEPS = 1.0
# Pixels farther than this (in 1/255) are the candidates the "facet edge" rule must explain.
_EXACT_STEPS = 0.5 + 1e-3


def per_pixel_lighting(scene: Scene, reference: RenderResult, viewer=None) -> np.ndarray:
    """The course's model at each covered pixel's own surface point (what VTK evaluates).

    The point is the pixel centre unprojected at the reference's depth; its normal is the
    reference's shading normal (the face normal, or for Gouraud and Phong nodes the
    interpolated vertex normal); the view vector points to ``viewer`` (homogeneous; by default the
    centre of projection, a direction for an orthographic camera). Unlit nodes keep their base
    colour; background stays background.
    """
    camera_from_world, ndc_from_camera = camera_matrices(scene.camera, scene.width, scene.height)
    ndc_from_world = ndc_from_camera @ camera_from_world
    rows, cols = np.nonzero(reference.coverage)
    depth = reference.depth[rows, cols].astype(np.float64)
    clip_z = ndc_from_camera[2, 2] * -depth + ndc_from_camera[2, 3]
    clip_w = ndc_from_camera[3, 2] * -depth + ndc_from_camera[3, 3]
    ndc = np.stack([2 * (cols + 0.5) / scene.width - 1, 1 - 2 * (rows + 0.5) / scene.height,
                    clip_z / clip_w, np.ones(len(rows))], axis=1)
    world = ndc @ np.linalg.inv(ndc_from_world).T
    points = world[:, :3] / world[:, 3:]
    eye = centre_of_projection(ndc_from_world) if viewer is None else np.asarray(viewer, float)
    to_viewer = eye[:3] - eye[3] * points
    to_viewer /= np.linalg.norm(to_viewer, axis=1, keepdims=True)
    assert reference.normals is not None, "the reference render keeps its shading normals"
    normals = reference.normals[rows, cols].astype(np.float64)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    colour = reference.color.copy()
    for instance in instances(scene):
        mine = reference.ids[rows, cols] == instance.id
        material = scene.materials[instance.material]
        if instance.shading == "unlit" or not mine.any():
            continue
        colour[rows[mine], cols[mine]] = illuminate(points[mine], normals[mine], to_viewer[mine],
                                                    material, scene.lights)
    return colour


def lit_errors(expected: np.ndarray, reference: RenderResult, oracle: RenderResult,
               prefix: str = "lit") -> tuple[dict[str, float], np.ndarray]:
    """Colour error (in 1/255 steps) where both see the same object, edge pixels left out.

    Only the pixels that differ by more than exact rounding are checked against the edges (that
    keeps it fast on meshes of 20,000 triangles). Returns the metrics and the signed error map.
    """
    same = reference.coverage & (reference.ids == oracle.ids)
    error = np.zeros(same.shape)
    error[same] = np.abs(oracle.color[same].astype(np.float64) - expected[same]).max(axis=-1) * 255
    candidate = same & (error > _EXACT_STEPS)
    on_edge, rows, cols = metrics.near_edges(candidate, reference.edges)
    judged = same.copy()
    judged[rows[on_edge], cols[on_edge]] = False
    signed = np.zeros(same.shape)
    signed[judged] = (oracle.color[judged].astype(np.float64) - expected[judged]).mean(axis=-1)
    return {f"{prefix}.pixels": int(judged.sum()),
            f"{prefix}.max_abs_255": float(error[judged].max()) if judged.any() else float("nan"),
            f"{prefix}.mean_abs_255": float(error[judged].mean()) if judged.any() else float("nan"),
            f"{prefix}.facet_edge_pixels": int(on_edge.sum()),
            f"{prefix}.over_one_step": int((error[judged] > 1.0).sum())}, signed


def vtk_viewer(scene: Scene) -> np.ndarray:
    """Where VTK's specular term puts the viewer (homogeneous): the camera position, for a
    parallel projection too.

    >>> from reference_impl.scene.examples import one_triangle
    >>> vtk_viewer(one_triangle()).tolist()
    [0.0, 0.0, 5.0, 1.0]
    """
    return np.array([*scene.camera.position, 1.0])


def per_fragment_errors(scene: Scene, reference: RenderResult, oracle: RenderResult
                        ) -> tuple[dict[str, float], np.ndarray, np.ndarray]:
    """A per-fragment renderer's lit colour (VTK's) against the course: ``flat.*`` against the
    reference's render, ``per_pixel.*`` against the course's model at each pixel's own point with
    VTK's viewer, and ``per_pixel.predicted_divergence_255``, the largest difference of the two
    expected images (the reference alone) over the same pixels: where the oracle is within one
    step of the model everywhere, ``flat.max_abs_255`` is within one step of it.

    Returns the metrics and the two signed error maps (flat, per pixel).
    """
    expected = per_pixel_lighting(scene, reference, vtk_viewer(scene))
    flat, flat_map = lit_errors(reference.color, reference, oracle, "flat")
    pixel, pixel_map = lit_errors(expected, reference, oracle, "per_pixel")
    # The reference's render in the oracle's place: the same pixels (ids) and edge rule.
    predicted, _ = lit_errors(expected, reference,
                              dataclasses.replace(oracle, color=reference.color), "predicted")
    return ({**flat, **pixel,
             "per_pixel.predicted_divergence_255": predicted["predicted.max_abs_255"]},
            flat_map, pixel_map)


def transparent_layers(scene: Scene) -> np.ndarray:
    """(H, W): how many transparent nodes cover each pixel in front of the opaque surfaces.

    Each transparent top-level node is rendered alone and counted where it lies nearer than the
    render of the opaque nodes only (a pane behind the cube blends nothing). A ValueError for a
    scene whose top-level nodes have children.
    """
    children = scene.root.children
    if any(child.children for child in children):
        raise ValueError(f"{scene.name}: transparent_layers counts top-level leaf nodes only")

    def alone(nodes):
        return render(dataclasses.replace(scene, root=dataclasses.replace(scene.root,
                                                                          children=nodes)))
    clear = [c for c in children if scene.materials[c.material].transparency > 0]
    opaque = alone([c for c in children if c not in clear])
    layers = np.zeros((scene.height, scene.width), np.int64)
    for node in clear:
        layer = alone([node])
        layers += layer.coverage & (layer.depth < opaque.depth)
    return layers


def blend_errors(scene: Scene, reference: RenderResult, oracle: RenderResult
                 ) -> tuple[dict[str, float], np.ndarray, int]:
    """An 8-bit blending renderer's colour (GL's) against the reference's back-to-front
    composite: ``transparency.max_excess_255``, the largest excess of the error over the
    rounding bound 0.5 (1 + L) steps of the L layers blended at a pixel, where both see the same
    object, facet edges left out; with the layer counts and how many edge pixels were left out.
    """
    layers = transparent_layers(scene)
    same = reference.coverage & (reference.ids == oracle.ids)
    error = np.abs(oracle.color.astype(np.float64) - reference.color).max(axis=-1) * 255
    on_edge, rows, cols = metrics.near_edges(same & (error > 0.5 * (1 + layers)), reference.edges)
    judged = same.copy()
    judged[rows[on_edge], cols[on_edge]] = False
    excess = error - 0.5 * (1 + layers)
    measured = {"transparency.max_layers": int(layers[judged].max()),
                "transparency.max_excess_255": float(excess[judged].max()),
                "transparency.pixels_blended": int((judged & (layers > 0)).sum())}
    for count in range(1, int(layers.max()) + 1):
        mine = judged & (layers == count)
        if mine.any():
            measured[f"transparency.max_abs_255_{count}_layers"] = float(error[mine].max())
    return measured, layers, int(on_edge.sum())
