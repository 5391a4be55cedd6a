"""Cases: texture mapping (SHADE-04) against Mitsuba's ``bitmap`` texture, nearest and bilinear.

The Mitsuba adapter paints a textured instance with ``C`` times the texel Mitsuba's ``bitmap``
gives at the pixel centre, from the mesh's per-vertex uv interpolated by Mitsuba's ray hit
(``oracles.mitsuba_oracle``: v flipped for Mitsuba's row order, float32 texels, no 8-bit
rounding), against the reference's unlit textured colour, where both see the same object,
facet edges left out (``conformance.judging.lit_colour.lit_errors``), in 1/255 steps: the same
measurement as pyrender's (``conformance.cases.textures_pyrender``) on the same scenes.

Thresholds (measured with Mitsuba 3.9.1 llvm_ad_rgb): MITSUBA_STEPS below; far tighter
than pyrender's (1 and 2 steps), which keeps textures and colour in 8 bits.
"""
from __future__ import annotations

from conformance.cases.textures_pyrender import texture_cases

# Max |reference - Mitsuba| in 1/255 steps, measured over 17,430 pixels each:
# - nearest: 1.5e-5 (the float32 colour; every pixel picks the same texel as the reference).
#   0.01 allows float32 rounding only: one texel picked differently costs up to the board's
#   contrast, 217 steps.
# - bilinear: 0.014 (Mitsuba's uv interpolated in float32: on the floor's 4-times repeated 64-texel
#   board a relative error of 1e-7 moves the blend weights by ~3e-5 texel, times 217 steps of
#   contrast); 0.05 allows 3.5 times that. A v axis flipped measures 216 steps against pyrender,
#   bilinear read as nearest 108, a half-texel shift of the texel centres tens of steps.
MITSUBA_STEPS = {"nearest": 0.01, "bilinear": 0.05}

texture_cases("mitsuba", MITSUBA_STEPS,
              "Mitsuba's bitmap texture (filter_type={filter}) at its ray hit's uv")
