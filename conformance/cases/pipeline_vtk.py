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

from conformance import scene_renders, scenes
from conformance.judging import metrics
from conformance.judging.criteria import AtMost
from conformance.judging.lit_colour import LIT_THRESHOLD_STEPS, lit_errors, per_fragment_errors
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import VTK_MEASURED, vtk_colour_checks
from conformance.registry import case
from conformance.reporting.images import signed_to_rgb


def measure_lighting(oracle, scene: str, per_pixel: bool = False) -> Measurement:
    """VTK's lit colour against the reference's flat render, and (``per_pixel``) against the
    course's model evaluated at each pixel's own surface point with VTK's viewer."""
    model, reference = scenes.scene(scene), scene_renders.reference_render(scene)
    theirs = scene_renders.oracle_render(oracle, scene)
    if per_pixel:
        measured, flat_map, pixel_map = per_fragment_errors(model, reference, theirs)
    else:
        flat, flat_map = lit_errors(reference.color, reference, theirs, "flat")
        measured = dict(flat)
    rules = {"facet edge (centre within EDGE_EPSILON_PX of a projected edge), flat":
             measured["flat.facet_edge_pixels"]}
    images = {"reference_flat": reference.color, "oracle": theirs.color,
              "flat_error_vs_threshold": signed_to_rgb(flat_map, LIT_THRESHOLD_STEPS / 255)}
    if per_pixel:
        rules["facet edge, per pixel"] = measured["per_pixel.facet_edge_pixels"]
        images["per_pixel_error_vs_threshold"] = signed_to_rgb(pixel_map,
                                                               LIT_THRESHOLD_STEPS / 255)
    measured["color.ssim_flat"] = metrics.ssim(reference.color, theirs.color)
    return Measurement(measured, rules=rules, details={"units": "1/255 steps"}, images=images,
                       notes=f"flat render within {measured['flat.max_abs_255']:.3f} steps of VTK"
                             + (f", the model per pixel within "
                                f"{measured['per_pixel.max_abs_255']:.3f}" if per_pixel else ""))


def _lit_case(algorithm: str, scene: str, label: str, doc: str, per_pixel: bool = False):
    metric = "per_pixel.max_abs_255" if per_pixel else "flat.max_abs_255"
    case(algorithm, scene=scene, oracle="vtk", metric=metric,
         criterion=AtMost(LIT_THRESHOLD_STEPS), name=f"{label}_{scene}",
         params={"scene": scene, "per_pixel": per_pixel}, description=doc)(measure_lighting)


def _divergence_case(algorithm: str, scene: str, label: str, doc: str):
    """A known divergence: the model per pixel is judged (within one step), and the flat
    render's distance from VTK is held to the band it was measured in
    (``conformance.judging.scene_checks.VTK_MEASURED``), for the reasons the scene's content gives
    (``vtk_divergences``): the check ``conformance compare`` gives a scene of that content.

    The size of a divergence is part of its expectation, so a reference that changes its flat,
    Gouraud or specular term shows even where the divergence hides it from a plain threshold.
    """
    check, = vtk_colour_checks(scenes.scene(scene), VTK_MEASURED[scene])
    case(algorithm, scene=scene, oracle="vtk", metric=check.metric, criterion=check.criterion,
         expect=dict(check.expect), name=f"{label}_{scene}",
         params={"scene": scene, "per_pixel": True}, description=doc)(measure_lighting)


# The lit cases judged within one step against the reference's flat render:
# (algorithm, scene, label of the case's name, description).
FLAT_CASES = (
    ("LIGHT-03", "lit_ambient", "ambient",
     "Ambient term E + pa Ia C (two coloured ambient lights, emission) against VTK's ambient "
     "colour, in 1/255 steps."),
    ("LIGHT-04", "lit_directional", "lambert",
     "Lambert diffuse pd Il C cos(theta) from two coloured directional lights plus ambient."),
    ("LIGHT-04", "icosphere", "lambert",
     "Lambert diffuse on the 20,480-facet icosphere under a directional light."),
    ("SHADE-01", "icosphere", "flat",
     "Flat shading: one colour per facet from its face normal (directional light), against "
     "VTK's interpolation='flat'."),
    ("SHADE-01", "lit_directional", "flat",
     "Flat shading of a cube and a coarse sphere under two directional lights."),
    ("LIGHT-01", "lit_directional", "directional",
     "Directional light: parallel rays along the scene's direction (VTK scene light, "
     "position = -direction, focal point 0)."),
    ("SHADE-03", "lit_phong", "phong",
     "Phong shading: vertex normals interpolated and the model evaluated at every pixel, "
     "against VTK's interpolation='phong' with vertex normals VTK computes itself."),
)
# The lit cases judged within one step against the course's model at each pixel's own point
# (VTK lights every fragment): as FLAT_CASES.
PER_PIXEL_CASES = (
    ("LIGHT-05", "lit_point", "phong_specular_per_pixel",
     "Phong specular in perspective with a point light: the model at each pixel's point."),
    ("LIGHT-01", "lit_point", "point",
     "Point light, isotropic and unattenuated: the model at each pixel's point."),
    ("LIGHT-01", "cube", "point",
     "Point light on the suite's cube, the model at each pixel's point."),
    ("LIGHT-01", "lit_spot", "spot",
     "Spot light: cos(alpha)^exponent inside the cone of half-angle cutoff_deg, 0 outside; the "
     "model at each pixel's point."),
)
for _per_pixel, _rows in ((False, FLAT_CASES), (True, PER_PIXEL_CASES)):
    for _algorithm, _scene, _label, _description in _rows:
        _lit_case(_algorithm, _scene, _label, _description, per_pixel=_per_pixel)

# Known divergences (_divergence_case): (algorithm, scene, label, description); the reasons
# come from each scene's content and the measured bands from conformance.judging.scene_checks.
DIVERGENCES = (
    ("LIGHT-05", "lit_specular", "phong_specular_orthographic",
     "Phong specular ps Il cos(theta')^n under an orthographic camera and a directional light, "
     "where the course's flat shading is exact per facet; VTK keeps a finite viewer (a known "
     "divergence, measured; the model with VTK's viewer is judged)."),
    ("SHADE-01", "lit_point", "flat_point_light",
     "Flat shading under a point light: the course's one value per facet against VTK's "
     "per-fragment light vector (a known divergence, measured)."),
    ("SHADE-02", "lit_gouraud", "gouraud",
     "Gouraud shading: the model at the vertices, colours interpolated; VTK has no per-vertex "
     "lighting (a known divergence, measured; Phong at each pixel is judged)."),
)
for _row in DIVERGENCES:
    _divergence_case(*_row)
