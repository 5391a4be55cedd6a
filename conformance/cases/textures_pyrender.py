"""Cases: texture mapping (SHADE-04) against pyrender's FLAT render of a base-colour texture.

pyrender's ``flat.frag`` draws ``baseColorFactor * texture(base_color_texture, uv_0)``, unlit and
without gamma: the reference's unlit textured colour ``C * texel`` (the adapter's conventions:
``oracles.pyrender_oracle``). Compared where both see the same object, facet edges left out
(``conformance.judging.lit_colour.lit_errors``), in 1/255 steps, against the reference's unlit
render.

Thresholds (measured with pyrender 0.1.45, Mesa 22.3.6 llvmpipe on OSMesa):
- nearest: pyrender keeps textures in 8 bits (the adapter rounds each texel to the nearest
  step, half a step at most, times C <= 1) and writes 8-bit colour (half a step): within
  NEAREST_STEPS = 1 step; measured 0.50.
- bilinear: llvmpipe filters 8-bit textures in fixed point, with texture coordinates rounded to
  1/256 of a texel (``lp_bld_sample_aos.c``: ``coord * 256``, weights 0..255), so each axis'
  weight is off by up to 1/512 and the blend of two texels of contrast D steps by up to D / 512;
  both axes: D / 256, 0.85 step for the checkerboard's largest contrast (0.95 - 0.1 = 217
  steps). With the two roundings above, BILINEAR_STEPS = 1 + 0.85 = 1.85, rounded up to 2;
  measured 1.68. (GL's fixed-function adapter uploads float textures, which llvmpipe filters in
  float: 0.51 there.) A bilinear lookup read as nearest measures 108 steps, a v axis flipped
  216.
"""
from __future__ import annotations

from conformance import scene_renders, scenes
from conformance.judging import metrics
from conformance.judging.criteria import AtMost, Exact
from conformance.judging.lit_colour import lit_errors
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import BILINEAR_STEPS, NEAREST_STEPS, unlit_colour_steps
from conformance.registry import case
from conformance.reporting.images import signed_to_rgb


def unlit_colour_bound(scene: str) -> float:
    """The largest 8-bit difference pyrender's FLAT colour may show on the suite's ``scene``, in
    1/255 steps: NEAREST_STEPS, or BILINEAR_STEPS where a material has a bilinear texture
    (``conformance.judging.scene_checks.unlit_colour_steps``, which ``conformance compare`` uses
    too)."""
    return unlit_colour_steps(scenes.scene(scene))


def measure_texture(oracle, scene: str) -> Measurement:
    """pyrender's FLAT textured colour against the reference's unlit render, in 1/255 steps."""
    reference = scene_renders.unlit_reference_render(scene)
    theirs = scene_renders.oracle_render(oracle, scene)
    measured, error = lit_errors(reference.color, reference, theirs)
    ids = metrics.ids(reference.ids, theirs.ids, reference.depth, theirs.depth, reference.edges)
    measured["ids.mismatch_unexplained"] = ids["ids.mismatch_unexplained"]
    return Measurement(measured, rules={"facet edge": measured["lit.facet_edge_pixels"]},
                       details={"units": "1/255 steps"},
                       images={"reference_unlit": reference.color, "oracle": theirs.color,
                               "error_vs_one_step": signed_to_rgb(error, 1 / 255)},
                       notes=f"unlit textured reference within {measured['lit.max_abs_255']:.3f}"
                             f" steps of pyrender (mean {measured['lit.mean_abs_255']:.3f})")


def texture_cases(oracle: str, bounds: dict[str, float], against: str) -> None:
    """Declare SHADE-04 on ``gl_texture_<filter>`` against ``oracle`` for each filter of
    ``bounds`` (filter -> bound in 1/255 steps), measured by :func:`measure_texture`;
    ``against`` ends each description, with ``{filter}`` for the filter's name.

    >>> from conformance.registry import all_cases
    >>> [c.name for c in all_cases() if c.oracle == "mitsuba" and c.algorithm == "SHADE-04"]
    ['texture_bilinear_gl_texture_bilinear', 'texture_nearest_gl_texture_nearest']
    """
    for filter_, bound in bounds.items():
        case("SHADE-04", scene=f"gl_texture_{filter_}", oracle=oracle, metric="lit.max_abs_255",
             criterion=AtMost(bound), expect={"ids.mismatch_unexplained": Exact(0)},
             name=f"texture_{filter_}_gl_texture_{filter_}",
             params={"scene": f"gl_texture_{filter_}"},
             description=f"Texture mapping, {filter_} lookup with perspective-correct "
                         f"coordinates, repeat and mirror wraps, against "
                         f"{against.format(filter=filter_)}.")(measure_texture)


texture_cases("pyrender", {"nearest": NEAREST_STEPS, "bilinear": BILINEAR_STEPS},
              "pyrender's base-colour texture in FLAT mode")
