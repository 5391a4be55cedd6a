"""Cases: the reference pipeline against VTK (through pyvista, offscreen on EGL), scene by scene,
and the course's lighting model against VTK's classical Phong shading.

Thresholds:
- coverage and ids: 0 unexplained pixels, explained as for pyrender (a pixel centre within
  EDGE_EPSILON_PX of a projected edge, or a depth tie within 1e-4 relative): VTK draws through
  the same Mesa rasteriser, and every mismatch measured on the suite lies on an edge.
- depth: max relative error <= 1e-4, as for pyrender. The adapter linearises VTK's window
  z-buffer itself. Measured: the 99.9th percentile is under 1e-6 on every scene; the maximum
  (6.9e-5 on lit_specular, 1.6e-5 on lit_directional and icosphere, 5e-6 or less elsewhere)
  sits at a pixel whose centre lies within 0.0013 px of an edge between two facets of the same
  object, where the two rasterisers take the depth of neighbouring facets of a steep surface
  near the silhouette (same id, so the depth metric counts it). A wrong near plane, fov or
  parallel scale gives 1e-2 and more.
- lit colour: max absolute error, in 1/255 steps, over the pixels both renderers see on the
  same object, leaving out pixels whose centre lies within EDGE_EPSILON_PX of a projected edge
  (there the two rasterisers may pick neighbouring facets of the same object, whose colours
  differ: rule "facet edge", counted in details). VTK writes colour in 8 bits, rounded, so an
  exact model gives at most 0.5; measured: 0.34 to 0.5000 on every lit scene. The threshold 1.0
  allows half a step more for the GPU's float32 arithmetic. Measured with the adapter or the
  model deliberately broken: ambient without C 11.6 steps (lit_directional) and 143
  (lit_ambient); light intensity ignored 18.8; light colour ignored 30.8; 1/d^2 attenuation 122;
  spot exponent 1 77.8; spot cone 5 % wider 73.7; coloured specular 22.4; Blinn's half vector
  in the model 34.1.
- Where the light or the view vector changes across a face (point and spot lights, specular in
  perspective), VTK lights every fragment while the course's flat shading (SHADE-01) evaluates
  the model once at the facet's centre. The lighting model (LIGHT-01, -05) is then judged
  against the course's ``illuminate`` evaluated at each pixel's own surface point (unprojected
  from the reference depth, with the reference's face normal); the difference from the flat
  render is measured and reported as a known divergence (80.7 steps on lit_point).
- VTK's parallel projection keeps a viewer at the camera position for the specular term, where
  the course's orthographic viewer is at infinity: on lit_specular the model with VTK's viewer
  is judged (0.5 steps) and the 20.4-step distance from the course's flat render is a known
  divergence. (Diffuse and ambient do not depend on the viewer.)
"""
from __future__ import annotations

import tomllib

import numpy as np

from conformance import metrics, scenes
from conformance.compare import compare_renders, comparison_images
from conformance.images import signed_to_rgb
from conformance.outcome import KNOWN_DIVERGENCE, NOT_SUPPORTED, PASS, Outcome, judge
from conformance.registry import case
from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline import camera_matrices
from reference_impl.camera.projection import centre_of_projection
from reference_impl.scene.graph import instances
from reference_impl.scene.model import Scene
from reference_impl.shading.lighting import illuminate

# Half a rounding step is what exact 8-bit output can differ by; one step allows float32 noise.
LIT_THRESHOLD_STEPS = 1.0
# Pixels farther than this (in 1/255) are the candidates the "facet edge" rule must explain.
_EXACT_STEPS = 0.5 + 1e-3


def _camera_type(name: str) -> str:
    """The camera type of a suite scene, read without building its meshes (cheap at import)."""
    with open(scenes.scene_path(name), "rb") as file:
        return tomllib.load(file)["camera"]["type"]


VTK_SCENES = tuple(name for name in scenes.suite() if _camera_type(name) != "oblique")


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


def _hsr_measure(oracle, name: str, metric: str, threshold: float) -> Outcome:
    reference = scenes.reference_render(name)
    theirs = scenes.oracle_render(oracle, name)
    measured = compare_renders(reference, theirs)
    value = measured[metric]
    return Outcome(judge(value, threshold), value, metrics=measured,
                   images=comparison_images(reference, theirs))


def _hsr_case(name: str, metric: str, threshold: float, label: str, doc: str):
    def run(oracle):
        return _hsr_measure(oracle, name, metric, threshold)
    run.__name__ = f"{label}_{name}"
    run.__doc__ = doc
    case("HSR-07", scene=name, oracle="vtk", metric=metric, threshold=threshold)(run)


for _name in VTK_SCENES:
    _hsr_case(_name, "silhouette.mismatch_outside_edge", 0, "coverage",
              "Z-buffer coverage at pixel centres against VTK's (no MSAA); mismatches only on edges.")
    _hsr_case(_name, "depth.max_rel", 1e-4, "depth",
              "Perspective-correct eye depth against VTK's z-buffer, linearised by the adapter.")
    _hsr_case(_name, "ids.mismatch_unexplained", 0, "ids",
              "Which object is visible at each pixel (VTK's flat unlit id pass).")


_PER_FRAGMENT = ("VTK lights each fragment (the course's model at each pixel's point: within "
                 "{model:.3f} steps); the course's flat shading lights each facet once, at its "
                 "centre: up to {flat:.1f}/255 apart inside faces")
_GOURAUD = ("VTK lights every fragment for 'gouraud' too, with interpolated vertex normals (the "
            "course's model there, i.e. Phong shading: within {model:.3f} steps); the course's "
            "Gouraud lights the vertices and interpolates the colours, which loses the highlight "
            "inside facets: up to {flat:.1f}/255 apart")
_FINITE_VIEWER = ("VTK's parallel projection keeps a viewer at the camera position for the "
                  "specular term (V = normalize(-vertexVC), per fragment; the model with that "
                  "viewer: within {model:.3f} steps); the course's orthographic viewer is at "
                  "infinity: up to {flat:.1f}/255 apart")


def _vtk_viewer(scene: Scene):
    """Where VTK's specular term puts the viewer: the camera position, for parallel projection too."""
    return np.array([*scene.camera.position, 1.0])


def _lit_measure(oracle, name: str, per_pixel: bool, divergence: str | None = None) -> Outcome:
    """VTK's lit colour against the reference flat render, or against the model per pixel.

    With ``divergence`` (a reason template), the per-pixel model is judged and the distance from
    the flat render is the measured size of a known divergence.
    """
    scene, reference = scenes.scene(name), scenes.reference_render(name)
    theirs = scenes.oracle_render(oracle, name)
    flat, flat_map = lit_errors(reference.color, reference, theirs, "flat")
    measured = dict(flat)
    images = {"reference_flat": reference.color, "oracle": theirs.color,
              "flat_error_vs_threshold": signed_to_rgb(flat_map, LIT_THRESHOLD_STEPS / 255)}
    if per_pixel:
        model, model_map = lit_errors(per_pixel_lighting(scene, reference, _vtk_viewer(scene)),
                                      reference, theirs, "per_pixel")
        measured.update(model)
        images["per_pixel_error_vs_threshold"] = signed_to_rgb(model_map,
                                                               LIT_THRESHOLD_STEPS / 255)
    measured["color.ssim_flat"] = metrics.ssim(reference.color, theirs.color)
    key = "per_pixel.max_abs_255" if per_pixel else "flat.max_abs_255"
    value = measured[key]
    rules = {"facet edge (centre within EDGE_EPSILON_PX of a projected edge)":
             measured[key.replace("max_abs_255", "facet_edge_pixels")]}
    status = judge(value, LIT_THRESHOLD_STEPS)
    reason = ""
    if divergence and status == PASS:
        status, value = KNOWN_DIVERGENCE, measured["flat.max_abs_255"]
        reason = divergence.format(model=measured[key], flat=value)
    return Outcome(status, value, reason=reason, metrics=measured,
                   details={"divergence_rules": rules, "units": "1/255 steps"}, images=images)


def _lit_case(algorithm: str, name: str, label: str, doc: str, per_pixel: bool = False,
              divergence: str | None = None):
    def run(oracle):
        return _lit_measure(oracle, name, per_pixel or bool(divergence), divergence)
    run.__name__ = f"{label}_{name}"
    run.__doc__ = doc
    metric = "per_pixel.max_abs_255" if per_pixel and not divergence else "flat.max_abs_255"
    case(algorithm, scene=name, oracle="vtk", metric=metric,
         threshold=LIT_THRESHOLD_STEPS)(run)


_lit_case("LIGHT-03", "lit_ambient", "ambient",
          "Ambient term E + pa Ia C (two coloured ambient lights, emission) against VTK's ambient "
          "colour, in 1/255 steps.")
_lit_case("LIGHT-04", "lit_directional", "lambert",
          "Lambert diffuse pd Il C cos(theta) from two coloured directional lights plus ambient.")
_lit_case("LIGHT-04", "icosphere", "lambert",
          "Lambert diffuse on the 20,480-facet icosphere under a directional light.")
_lit_case("LIGHT-05", "lit_specular", "phong_specular_orthographic",
          "Phong specular ps Il cos(theta')^n under an orthographic camera and a directional "
          "light, where the course's flat shading is exact per facet; VTK keeps a finite viewer "
          "(a known divergence, measured; the model with VTK's viewer is judged).",
          divergence=_FINITE_VIEWER)
_lit_case("LIGHT-05", "lit_point", "phong_specular_per_pixel",
          "Phong specular in perspective with a point light: the model at each pixel's point.",
          per_pixel=True)
_lit_case("SHADE-01", "icosphere", "flat",
          "Flat shading: one colour per facet from its face normal (directional light), against "
          "VTK's interpolation='flat'.")
_lit_case("SHADE-01", "lit_directional", "flat",
          "Flat shading of a cube and a coarse sphere under two directional lights.")
_lit_case("SHADE-01", "lit_point", "flat_point_light",
          "Flat shading under a point light: the course's one value per facet against VTK's "
          "per-fragment light vector (a known divergence, measured).", divergence=_PER_FRAGMENT)
_lit_case("LIGHT-01", "lit_directional", "directional",
          "Directional light: parallel rays along the scene's direction (VTK scene light, "
          "position = -direction, focal point 0).")
_lit_case("LIGHT-01", "lit_point", "point",
          "Point light, isotropic and unattenuated: the model at each pixel's point.",
          per_pixel=True)
_lit_case("LIGHT-01", "cube", "point",
          "Point light on the suite's cube, the model at each pixel's point.", per_pixel=True)
_lit_case("LIGHT-01", "lit_spot", "spot",
          "Spot light: cos(alpha)^exponent inside the cone of half-angle cutoff_deg, 0 outside; "
          "the model at each pixel's point.", per_pixel=True)


_lit_case("SHADE-03", "lit_phong", "phong",
          "Phong shading: vertex normals interpolated and the model evaluated at every pixel, "
          "against VTK's interpolation='phong' with vertex normals VTK computes itself.")
_lit_case("SHADE-02", "lit_gouraud", "gouraud",
          "Gouraud shading: the model at the vertices, colours interpolated; VTK has no "
          "per-vertex lighting (a known divergence, measured; Phong at each pixel is judged).",
          divergence=_GOURAUD)


@case("VIEW-04", scene="oblique_cube", oracle="vtk", metric="silhouette.mismatch_outside_edge",
      threshold=0)
def oblique_projection(oracle):
    """Cabinet projection: VTK's camera is perspective or parallel (orthographic) only."""
    scenes.oracle_render(oracle, "oblique_cube")      # raises NotSupported
    return Outcome(NOT_SUPPORTED, reason="VTK has no oblique camera")
