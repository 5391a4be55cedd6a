"""Cases: the whole pipeline's unlit image against pyrender's FLAT render (VIEW-01).

Coverage, ids and depth against pyrender are declared with every 3D oracle's in
``conformance.cases.geometry_3d``; this module judges the colour pyrender can show: the unlit
base colour (its lit shading is PBR metallic-roughness with a 1/2.2 gamma, not the course's
model, so no lighting case is declared against it: VTK judges the lighting).

Thresholds:
- unlit colour: SSIM >= 0.99, over the pixels where both renders see the same thing (pixels
  whose coverage or id differs for an explained reason take the reference's colour; see
  conformance.judging.compare; ``color.ssim_raw`` keeps the unmasked value). pyrender quantises
  colour to 8 bits (1/255 steps); the measured SSIM is above 0.999 on every scene. SSIM is blind to
  a small object: one 31-pixel object 0.25 too bright leaves it at 0.9994 (a large one drops it to
  0.94-0.99), so the same pixels are also held to a max absolute error of one 8-bit step,
  1/255: the unlit colour is the material's, which pyrender rounds to the nearest step (measured
  0.5/255 on every scene). A bilinear texture's 8-bit fixed-point filtering in llvmpipe allows 2
  steps (``conformance.cases.textures_pyrender``: measured 1.68/255 on gl_texture_bilinear).
"""
from __future__ import annotations

from conformance import scenes
from conformance.cases.geometry_3d import measure_scene
from conformance.judging.scene_checks import checks_for
from conformance.registry import case

# The two colour checks of `conformance compare` against pyrender
# (conformance.judging.scene_checks): the check's name -> (this case's name, description).
_COLOUR_CASES = {
    "colour": ("unlit_color", "The whole pipeline's unlit image against pyrender's FLAT render "
                              "(SSIM)."),
    "colour_max_abs": ("unlit_color_max_abs", "The unlit image pixel by pixel: pyrender's 8-bit "
                                              "FLAT colour within one step."),
}
for _scene in scenes.suite():
    for _check in checks_for(scenes.scene(_scene), "pyrender"):
        if _check.name in _COLOUR_CASES:
            _label, _description = _COLOUR_CASES[_check.name]
            case("VIEW-01", scene=_scene, oracle="pyrender", metric=_check.metric,
                 criterion=_check.criterion, expect=dict(_check.expect),
                 name=f"{_label}_{_scene}", params={"scene": _scene, "unlit_colour": True},
                 description=_description)(measure_scene)
