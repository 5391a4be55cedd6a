"""Cases: the course's illumination, shading, texturing and clipping against OpenGL's
fixed-function pipeline (Mesa llvmpipe through ``oracles.opengl_fixed``).

GL lights the scene itself (``glLight*`` / ``glMaterial*`` / ``glLightModel*``), per vertex for
``GL_SMOOTH`` and once per facet, at its centre, for ``GL_FLAT`` (the adapter's centroid fans), so
every lit scene is compared with the reference's own render, pixel by pixel, where both see the
same object (``conformance.judging.lit_colour.lit_errors``: pixels whose centre lies within
EDGE_EPSILON_PX of a projected edge, where the two rasterisers may pick neighbouring facets, are
counted under the rule "facet edge" and left out).

Thresholds (measured with Mesa 22.3.6 llvmpipe, PyOpenGL 3.1.9 on OSMesa):
- lit colour: GL rounds each colour once to 8 bits (the nearest step, pinned in
  tests/oracles/test_opengl_fixed.py), so an exact model is within half a step; measured 0.50
  (0.4999 to 0.5001) on every opaque lit scene, 0.51 with bilinear textures (GL filters in
  float32). LIT_STEPS = 1 step of 1/255 leaves half a step for GL's float32 lighting (the wrong
  models it fails: at LIT_STEPS).
- transparency (LIGHT-08): every blend is rounded to 8 bits in GL's framebuffer, the opaque
  colour below it too, and each rounding error is carried on by the next blend with weight
  1 - t < 1, so a pixel under L transparent layers is within 0.5 (1 + L) steps of the exact
  composite; BLEND_NOISE_STEPS = 0.02 more for GL's float32 lighting (measured: 0.94 under one
  layer, 1.02 under two, 0.77 under three; the largest excess over the bound -0.06). The case
  judges the excess over that per-pixel bound; the scene's fourth pane lies behind the opaque
  cube, where it must not blend (blending it there measured 22.7 steps over the bound).
- Gouraud (SHADE-02): GL interpolates the vertex colours perspective-correctly, as the
  reference's default (within LIT_STEPS). The course's interpolation along edges and spans is
  linear on the screen (``interpolation="affine"``), which differs inside every receding
  triangle: a known divergence, bounded from its measured value (AFFINE_CASES), on a floor of
  two large triangles (gl_gouraud_perspective). On finely tessellated
  surfaces it shrinks to rounding (gl_attenuation's floor: max 2.37, mean 0.511;
  gl_blinn_phong_local 0.93), too close to GL's rounding to bound, so it is not a case there.
- textures (SHADE-04): GL's perspective-correct texture coordinates and GL_NEAREST / GL_LINEAR
  against the reference's lookup (within LIT_STEPS); the affine mapping bends the checkerboard:
  a known divergence (its measured values: AFFINE_CASES).
- clipping (CLIP-06): the three moments give the same pixels as each other (ids identical, colour
  within float32 noise: measured 0) and as GL's scissor (rectangle) or stencil (polygons): ids
  and coverage 0 unexplained pixels, colour within LIT_STEPS (the star's transparent panes: the
  transparency bound).
"""
from __future__ import annotations

import functools

import numpy as np

from conformance import scene_renders, scenes
from conformance.judging import metrics
from conformance.judging.criteria import AtMost, Exact, KnownDivergence
from conformance.judging.lit_colour import blend_errors, lit_errors
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import BLEND_NOISE_STEPS
from conformance.registry import case
from conformance.reporting.images import signed_to_rgb
from reference_impl.pipeline import render

ORACLE = "opengl"
# Deliberately wrong models, measured on the scene that shows each, are far over LIT_STEPS: the
# reflection vector for the half vector 91.5 (gl_blinn_phong_local), attenuation terms swapped
# 104.2 (gl_attenuation), spot exponent + 1 10.3 (gl_spot), emission dropped 102.5
# (gl_emission), texture v flipped 216.5, bilinear read as nearest 108.5.
LIT_STEPS = 1.0               # one rounding to 8 bits (0.5, measured 0.50) + float32 lighting
MOMENT_NOISE_STEPS = 1e-3     # float32 colour of clipped corners' attributes (measured 0)
# Divergence bands: the maximum of an 8-bit render moves by up to one step with GL's rounding
# (band +-1 on a maximum), a mean over thousands of pixels by far less (+-0.25).
MAX_BAND, MEAN_BAND = 1.0, 0.25


@functools.lru_cache(maxsize=8)
def _variant(name: str, interpolation: str = "perspective", clip_moment: str = "during"):
    if (interpolation, clip_moment) == ("perspective", "during"):
        return scene_renders.reference_render(name)
    return render(scenes.scene(name), interpolation=interpolation, clip_moment=clip_moment)


def measure_colour(oracle, scene: str, interpolation: str = "perspective") -> Measurement:
    """GL's lit colour against the reference's render (``interpolation`` of its colours and
    texture coordinates), in 1/255 steps where both see the same object, facet edges left out."""
    reference, theirs = _variant(scene, interpolation), scene_renders.oracle_render(oracle, scene)
    measured, error = lit_errors(reference.color, reference, theirs)
    ids = metrics.ids(reference.ids, theirs.ids, reference.depth, theirs.depth, reference.edges)
    measured["ids.mismatch_unexplained"] = ids["ids.mismatch_unexplained"]
    return Measurement(measured, rules={"facet edge": measured["lit.facet_edge_pixels"]},
                       details={"units": "1/255 steps", "interpolation": interpolation},
                       images={"reference": reference.color, "oracle": theirs.color,
                               "error_vs_one_step": signed_to_rgb(error, LIT_STEPS / 255)},
                       notes=f"{interpolation} reference within {measured['lit.max_abs_255']:.3f}"
                             f" steps of GL (mean {measured['lit.mean_abs_255']:.3f}) over "
                             f"{measured['lit.pixels']} pixels")


def measure_transparency(oracle, scene: str) -> Measurement:
    """GL's blending against the reference's back-to-front composite, judged per pixel against
    the rounding bound of the layers blended there: the excess of the error over 0.5 (1 + L)
    (``conformance.judging.lit_colour.blend_errors``)."""
    measured = measure_colour(oracle, scene)
    reference = scene_renders.reference_render(scene)
    theirs = scene_renders.oracle_render(oracle, scene)
    blended, layers, on_edge = blend_errors(scenes.scene(scene), reference, theirs)
    measured.metrics.update(blended)
    measured.rules["facet edge (transparency bound)"] = on_edge
    measured.images["layers"] = layers / max(1, layers.max())
    return measured


@functools.lru_cache(maxsize=4)
def _moments(name: str) -> dict:
    """The reference's render at each moment of clipping that the region allows."""
    region = scenes.scene(name).clip_region
    assert region is not None, "a clipping scene declares its region"
    convex = region.kind == "rectangle" or _is_convex(region.polygon)
    moments = ("before", "during", "after") if convex else ("during", "after")
    return {moment: _variant(name, clip_moment=moment) for moment in moments}


def _is_convex(polygon) -> bool:
    from reference_impl.raster.polygon_shape import is_convex
    return bool(is_convex(np.asarray(polygon, float)))


def measure_clip(oracle, scene: str) -> Measurement:
    """Each moment of clipping against GL's scissor or stencil, and the moments against the
    mask during conversion (the default)."""
    theirs = scene_renders.oracle_render(oracle, scene)
    renders = _moments(scene)
    during = renders["during"]
    measured, images = {}, {"oracle": theirs.color}
    for moment, mine in renders.items():
        ids = metrics.ids(mine.ids, theirs.ids, mine.depth, theirs.depth, mine.edges)
        coverage = metrics.silhouette(mine.coverage, theirs.coverage, mine.edges)
        colour, error = lit_errors(mine.color, mine, theirs, moment)
        measured.update({f"{moment}.ids_unexplained": ids["ids.mismatch_unexplained"],
                         f"{moment}.coverage_unexplained":
                             coverage["silhouette.mismatch_outside_edge"],
                         f"{moment}.lit_max_abs_255": colour[f"{moment}.max_abs_255"],
                         # outside what either covers (the region's outside among it), both
                         # keep the background: GL's rounded clear colour, within half a step
                         f"{moment}.background_max_255": float(np.abs(
                             theirs.color[~mine.coverage & ~theirs.coverage].astype(np.float64)
                             - mine.color[~mine.coverage & ~theirs.coverage]).max(initial=0)
                             * 255),
                         f"{moment}.covered": int(mine.coverage.sum())})
        images[f"{moment}_error_vs_one_step"] = signed_to_rgb(error, LIT_STEPS / 255)
    others = [m for m in renders if m != "during"]
    measured["moments.pixels_differing"] = int(sum(
        (renders[m].ids != during.ids).sum() for m in others))
    measured["moments.colour_max_255"] = float(max(
        np.abs(renders[m].color - during.color).max() for m in others) * 255)
    measured["moments.count"] = len(renders)
    images["reference_during"] = during.color
    return Measurement(measured, details={"moments": list(renders), "units": "1/255 steps"},
                       images=images,
                       notes=f"{len(renders)} moments; {measured['moments.pixels_differing']} "
                             f"pixels differ between them; the region keeps "
                             f"{measured['during.covered']} covered pixels")


def _lit(algorithm: str, scene: str, label: str, doc: str):
    case(algorithm, scene=scene, oracle=ORACLE, metric="lit.max_abs_255",
         criterion=AtMost(LIT_STEPS), expect={"ids.mismatch_unexplained": Exact(0)},
         name=f"{label}_{scene}", params={"scene": scene}, description=doc)(measure_colour)


def _affine(algorithm: str, scene: str, label: str, doc: str, reason: str, metric: str,
            measured_max: float, measured_mean: float):
    """The affine variant's distance from GL: a known divergence on ``metric`` (the maximum or
    the mean), the other held to its band too."""
    bands = {"lit.max_abs_255": KnownDivergence(measured_max - MAX_BAND, measured_max + MAX_BAND,
                                                reason),
             "lit.mean_abs_255": KnownDivergence(measured_mean - MEAN_BAND,
                                                 measured_mean + MEAN_BAND, reason)}
    criterion = bands.pop(metric)
    case(algorithm, scene=scene, oracle=ORACLE, metric=metric, criterion=criterion,
         expect=bands, name=f"{label}_{scene}",
         params={"scene": scene, "interpolation": "affine"}, description=doc)(measure_colour)


_AFFINE_GOURAUD = ("the course interpolates Gouraud's colours linearly along the edges and spans "
                   "of the screen; GL interpolates them perspective-correctly (as the reference's "
                   "default, judged within one step), so the two differ inside receding triangles")
_AFFINE_TEXTURE = ("the affine (screen-linear) mapping interpolates u and v linearly on the "
                   "screen, which bends the checkerboard's lines where the floor recedes; GL's "
                   "mapping is perspective-correct (as the reference's default, judged within "
                   "one step)")

# The lit cases, each judged within LIT_STEPS (_lit): (algorithm, scene, label of the case's
# name, description).
LIT_CASES = (
    # SHADE-01: GL_FLAT with the adapter's centroid fans lights each facet at its centre.
    *(("SHADE-01", _scene, "flat", "Flat shading, the model once per facet at its centre under "
       "directional lights, against GL_FLAT (the adapter's fans make GL's provoking vertex the "
       "facet's centre).") for _scene in ("gl_flat_directional", "lit_directional", "icosphere")),
    # LIGHT-06: Blinn-Phong's half vector, local and infinite viewer (GL_LIGHT_MODEL_LOCAL_VIEWER).
    ("LIGHT-06", "gl_blinn_phong_local", "blinn_phong_local_viewer",
     "Blinn-Phong specular ps Il (N.H)^n, V towards the eye at every vertex (GL's local viewer), "
     "point and directional lights, Gouraud."),
    ("LIGHT-06", "gl_blinn_phong_infinite", "blinn_phong_infinite_viewer",
     "Blinn-Phong specular with an infinite viewer (V the camera's backward axis everywhere, "
     "GL's default viewer)."),
    ("LIGHT-06", "lighting/gl_infinite_viewer_side", "blinn_phong_infinite_viewer",
     "Blinn-Phong specular with an infinite viewer seen from the side, the camera's z 0 (V "
     "the backward axis whatever the eye's coordinates; a local viewer differs by up to 43 "
     "steps here)."),
    # SHADE-02: Gouraud, perspective-correct variant judged; the course's affine one a divergence.
    ("SHADE-02", "gl_gouraud_perspective", "gouraud_perspective_correct",
     "Gouraud shading (the model at the vertices, colours interpolated perspective-correctly) "
     "on a steeply receding floor of two triangles, against GL_SMOOTH."),
    ("SHADE-02", "gl_blinn_phong_local", "gouraud_perspective_correct",
     "Gouraud shading of a sphere and a floor with Blinn-Phong highlights, against GL_SMOOTH."),
    # CLIP-07: attributes through homogeneous clipping (GL clips its colours in clip space).
    ("CLIP-07", "lighting/gl_gouraud_near_cut", "gouraud_through_the_near_plane",
     "Gouraud colours carried through homogeneous clipping: a floor reaching behind the eye, "
     "both triangles cut by the near plane, against GL's clipped GL_SMOOTH."),
    # LIGHT-07: the full model with Fd = 1 / (k0 + k1 d + k2 d^2), GL's attenuation.
    ("LIGHT-07", "gl_attenuation", "attenuation",
     "The complete model with attenuation: one light with every term, one quadratic only "
     "(k0 = 0: Fd > 1 near it, unclamped as GL), Gouraud."),
    # LIGHT-01: spot lights (GL_SPOT_CUTOFF, GL_SPOT_EXPONENT).
    ("LIGHT-01", "gl_spot", "spot",
     "Spot lights cos(alpha)^exponent inside the cut-off half-angle, 0 outside, per vertex on a "
     "tessellated floor, against GL's spot."),
    ("LIGHT-01", "lit_spot", "spot",
     "The suite's spot light over a floor, flat shading, against GL's spot."),
    # LIGHT-02 emission, LIGHT-03 ambient (global and per light).
    ("LIGHT-02", "gl_emission", "emission",
     "Emission E: an emissive sphere shows E whatever the lights (GL_EMISSION)."),
    ("LIGHT-03", "gl_emission", "ambient_per_light",
     "Ambient per light: a directional light's own ambient colour reflected with pa C "
     "(GL_AMBIENT of the light), plus the global ambient."),
    ("LIGHT-03", "lit_ambient", "ambient_global",
     "Global ambient pa Ia C from two coloured ambient lights (GL_LIGHT_MODEL_AMBIENT, GL's "
     "default 0.2 grey replaced), with emission."),
    # SHADE-04: textures, perspective-correct, GL_NEAREST and GL_LINEAR.
    *(("SHADE-04", f"gl_texture_{_filter}", f"texture_{_filter}",
       f"Texture mapping, {_filter} lookup, perspective-correct coordinates, on a receding "
       f"checkerboard floor, against GL's {_gl_filter}.")
      for _filter, _gl_filter in (("nearest", "GL_NEAREST"), ("bilinear", "GL_LINEAR"))),
)
for _row in LIT_CASES:
    _lit(*_row)

# The affine variants, known divergences judged on their mean (_affine): (algorithm, scene,
# label, description, reason, measured max, measured mean).
AFFINE_CASES = (
    ("SHADE-02", "gl_gouraud_perspective", "gouraud_affine",
     "The course's screen-linear Gouraud interpolation against GL's perspective-correct one on a "
     "receding floor (a known divergence, measured).", _AFFINE_GOURAUD, 24.93, 15.504),
    # max 216.5: the checkerboard's contrast
    ("SHADE-04", "gl_texture_nearest", "texture_affine",
     "The affine texture mapping against GL's perspective-correct one (a known divergence: the "
     "course's distortion, measured).", _AFFINE_TEXTURE, 216.5, 97.142),
    ("SHADE-04", "gl_texture_bilinear", "texture_affine",
     "The affine mapping with bilinear lookup against GL's (a known divergence, measured).",
     _AFFINE_TEXTURE, 216.5, 95.365),
)
for _algorithm, _scene, _label, _description, _reason, _max, _mean in AFFINE_CASES:
    _affine(_algorithm, _scene, _label, _description, _reason, "lit.mean_abs_255", _max, _mean)

# LIGHT-08: three transparent panes (up to three layers at a pixel) over an opaque cube.
case("LIGHT-08", scene="gl_transparency", oracle=ORACLE, metric="transparency.max_excess_255",
     criterion=AtMost(BLEND_NOISE_STEPS),
     expect={"transparency.max_layers": Exact(3), "ids.mismatch_unexplained": Exact(0)},
     name="transparency_gl_transparency", params={"scene": "gl_transparency"},
     description="Transparency t I(P) + (1 - t) I(behind), back to front, against GL's "
                 "blending (GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA): each pixel within the 8-bit "
                 "rounding of its layers, 0.5 (1 + L) steps.")(measure_transparency)

# CLIP-06: the three moments against each other and against GL's scissor or stencil.
for _scene, _colour in (("gl_clip_rectangle", LIT_STEPS), ("gl_clip_convex", LIT_STEPS),
                        ("gl_clip_star", 0.5 * (1 + 2) + BLEND_NOISE_STEPS)):
    # the star's scene has transparent panes, at most two layers inside the star
    _moments_here = ("before", "during", "after") if _scene != "gl_clip_star" else ("during",
                                                                                   "after")
    case("CLIP-06", scene=_scene, oracle=ORACLE, metric="moments.pixels_differing",
         criterion=Exact(0),
         expect={"moments.colour_max_255": AtMost(MOMENT_NOISE_STEPS),
                 "moments.count": Exact(len(_moments_here))},
         name=f"moments_agree_{_scene}", params={"scene": _scene},
         description="The three moments of clipping (analytic before conversion, a mask during "
                     "it, a window copied after it) give the same pixels.")(measure_clip)
    for _moment in _moments_here:
        case("CLIP-06", scene=_scene, oracle=ORACLE, metric=f"{_moment}.ids_unexplained",
             criterion=Exact(0),
             expect={f"{_moment}.coverage_unexplained": Exact(0),
                     f"{_moment}.lit_max_abs_255": AtMost(_colour),
                     f"{_moment}.background_max_255": AtMost(LIT_STEPS)},
             name=f"{_moment}_against_gl_{_scene}", params={"scene": _scene},
             description=f"Clipping {_moment} conversion against GL's "
                         f"{'scissor' if _scene == 'gl_clip_rectangle' else 'stencil mask'}: "
                         f"the same pixels, ids and colours.")(measure_clip)
