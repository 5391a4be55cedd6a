"""Cases: the reference pipeline (Z-buffer slice) against pyrender on OSMesa, scene by scene.

Thresholds:
- coverage and ids: 0 unexplained pixels. A mismatch is explained only when its pixel centre
  lies within EDGE_EPSILON_PX of a projected edge (conformance.metrics), or, for ids, when the two
  visible surfaces are at the same depth within 1e-4 relative (interpenetrating surfaces).
- depth: max relative error <= 1e-4 on pixels where both see the same object. pyrender reads a
  24-bit depth buffer (z_ndc quantised to 2^-23) that the GPU interpolates in float32; measured
  on the suite the error stays under 1.5e-5, so 1e-4 leaves headroom without hiding a wrong
  projection (a wrong near plane or fov gives errors of 1e-2 and more).
- unlit colour: SSIM >= 0.99, over the pixels where both renders see the same thing (pixels
  whose coverage or id differs for an explained reason take the reference's colour; see
  conformance.compare; ``color.ssim_raw`` keeps the unmasked value). pyrender quantises colour
  to 8 bits (1/255 steps); the measured SSIM is above 0.999 on every scene. SSIM is blind to a
  small object: one 31-pixel object 0.25 too bright leaves it at 0.9994 (a large one drops it to
  0.94-0.99), so the same pixels are also held to a max absolute error of one 8-bit step,
  1/255: the unlit colour is the material's, which pyrender rounds to the nearest step (measured
  0.5/255 on every scene).
"""
from __future__ import annotations

import numpy as np

from conformance import scenes
from conformance.compare import compare_renders, comparison_images
from conformance.outcome import NOT_SUPPORTED, Outcome, judge
from conformance.registry import case
from reference_impl.pipeline import render
from reference_impl.visibility.zbuffer import zbuffer

PYRENDER_SCENES = ("triangle", "interpenetrating", "cube", "icosphere", "scene_graph",
                   "near_plane", "ortho_cubes", "lit_ambient", "lit_directional", "lit_point",
                   "lit_specular", "lit_spot", "lit_smooth", "lit_phong", "lit_gouraud")


def _measure(oracle, name: str, metric: str, threshold: float, higher_is_better=False,
             reference=None) -> Outcome:
    reference = reference or scenes.reference_render(name)
    unlit = scenes.unlit_reference_render(name)
    theirs = scenes.oracle_render(oracle, name)
    measured = compare_renders(reference, theirs, unlit)
    value = measured[metric]
    return Outcome(judge(value, threshold, higher_is_better=higher_is_better), value,
                   metrics=measured, images=comparison_images(reference, theirs, unlit))


def _scene_case(algorithm: str, name: str, metric: str, threshold: float, doc: str,
                higher_is_better: bool = False, label: str | None = None):
    def run(oracle):
        return _measure(oracle, name, metric, threshold, higher_is_better)
    run.__name__ = f"{label or metric.replace('.', '_')}_{name}"
    run.__doc__ = doc
    case(algorithm, scene=name, oracle="pyrender", metric=metric, threshold=threshold,
         higher_is_better=higher_is_better)(run)


for _name in PYRENDER_SCENES:
    _scene_case("HSR-07", _name, "silhouette.mismatch_outside_edge", 0,
                "Z-buffer coverage at pixel centres against pyrender's; mismatches only on edges.",
                label="coverage")
    _scene_case("HSR-07", _name, "depth.max_rel", 1e-4,
                "Perspective-correct eye depth against pyrender's linearised 24-bit depth buffer.",
                label="depth")
    _scene_case("HSR-07", _name, "ids.mismatch_unexplained", 0,
                "Which object is visible at each pixel (pyrender's SEG pass).", label="ids")
    _scene_case("VIEW-01", _name, "color.ssim", 0.99,
                "The whole pipeline's unlit image against pyrender's FLAT render (SSIM).",
                higher_is_better=True, label="unlit_color")
    _scene_case("VIEW-01", _name, "color.max_abs", 1 / 255,
                "The unlit image pixel by pixel: pyrender's 8-bit FLAT colour within one step.",
                label="unlit_color_max_abs")

_scene_case("SCENE-01", "scene_graph", "ids.mismatch_unexplained", 0,
            "World transforms as products along each path: every instance lands where pyrender "
            "puts the same node.")
_scene_case("SCENE-02", "scene_graph", "ids.mismatch_unexplained", 0,
            "One mesh drawn by three nodes (a DAG): each instance keeps its own id and place.")
_scene_case("SCENE-03", "scene_graph", "silhouette.mismatch_outside_edge", 0,
            "The transform stack's traversal covers the same pixels as pyrender's node tree.")
_scene_case("VIEW-02", "cube", "silhouette.mismatch_outside_edge", 0,
            "Look-at viewing transform: the cube seen at an angle covers the same pixels.")
_scene_case("VIEW-03", "ortho_cubes", "depth.max_rel", 1e-4,
            "Orthographic (axonometric) projection: depth affine in screen space.")
_scene_case("VIEW-05", "icosphere", "depth.max_rel", 1e-4,
            "Perspective projection: eye depth of a curved surface through the homogeneous divide.")
_scene_case("VIEW-06", "triangle", "silhouette.mismatch_outside_edge", 0,
            "Viewport transform and pixel centres at +0.5: one triangle's pixels.")
_scene_case("CLIP-07", "near_plane", "depth.max_rel", 1e-4,
            "Clipping in homogeneous space: boxes cut by the near plane keep the right depth.")
_scene_case("CLIP-07", "near_plane", "silhouette.mismatch_outside_edge", 0,
            "Clipping in homogeneous space: the near-plane cut leaves the same pixels.")


def _culling_only(screen, inv_w, depth_over_w, width, height):
    """Rasterise with no depth test at all: every depth is equal, the first triangle wins."""
    return zbuffer(screen, inv_w, np.zeros_like(depth_over_w), width, height)


def _register_culling_case(name: str):
    def run(oracle):
        """Backface culling alone, with no depth test, solves a single convex object: the same
        visible faces as pyrender's depth-tested render."""
        reference = scenes.reference_render(name)
        culled = render(scenes.scene(name), rasterize=_culling_only)
        culled.depth = reference.depth      # the culling-only render has no depth of its own
        return _measure(oracle, name, "ids.mismatch_unexplained", 0, reference=culled)
    run.__name__ = f"culling_alone_{name}"
    case("HSR-01", scene=name, oracle="pyrender", metric="ids.mismatch_unexplained",
         threshold=0)(run)


for _name in ("cube", "icosphere"):
    _register_culling_case(_name)


@case("VIEW-04", scene="oblique_cube", oracle="pyrender", metric="silhouette.mismatch_outside_edge",
      threshold=0)
def oblique_projection(oracle):
    """Cabinet projection: pyrender's cameras are perspective, orthographic or intrinsics only."""
    scenes.oracle_render(oracle, "oblique_cube")      # raises NotSupported
    return Outcome(NOT_SUPPORTED, reason="pyrender has no oblique camera")


def _lighting_not_supported(algorithm: str, what: str):
    def run(oracle):
        return Outcome(NOT_SUPPORTED, reason=(
            f"pyrender lights with PBR metallic-roughness and a 1/2.2 gamma, not the course's "
            f"{what}; only its unlit FLAT colour is comparable (see VIEW-01)"))
    run.__name__ = f"lighting_{algorithm.lower().replace('-', '_')}"
    run.__doc__ = f"The course's {what} against pyrender's lighting."
    case(algorithm, scene="cube", oracle="pyrender", metric="color.ssim", threshold=0.99,
         higher_is_better=True)(run)


_lighting_not_supported("LIGHT-03", "ambient term pa Ia")
_lighting_not_supported("LIGHT-04", "Lambert diffuse term pd Il cos(theta)")
_lighting_not_supported("SHADE-01", "flat (one Lambert value per facet) shading")
