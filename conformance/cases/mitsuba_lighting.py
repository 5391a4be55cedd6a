"""Cases: lighting, extended sources, the halo and 3D antialiasing against Mitsuba 3.

Mitsuba computes light physically; where its result is the course's by construction, it judges
the reference's lighting (``conformance.judging.mitsuba_checks`` holds the measurements, the scenes
are ``scenes/lighting/*.toml``, each with a header comment saying what it isolates):

- Deterministic (Mitsuba's ``direct`` integrator, one pixel-centre sample, box filter): Lambert
  under a directional and a point light (LIGHT-04), the course's Fd = 1 / (k2 d^2) (LIGHT-07),
  coloured lights summed (LIGHT-08), ambient as a constant environment (LIGHT-03); the
  reference's own model (``lighting.illumination_terms``) at each pixel's hit point (HSR-08) with
  the facet normal, relative error over the pixels away from edges. Bound 1e-3 relative
  (the issue's): Mitsuba computes in float32, so its hit point, its normal and its light vector
  each carry about 6e-8 relative error, which the cosine and 1/d^2 amplify where the light
  grazes the surface; measured (Mitsuba 3.9.1): at most 2.6e-6 (falloff; mean
  5e-7), 2.4e-6 point, 1.5e-6 directional, 6e-7 colours, 4e-8 ambient. A bound under 1e-4 would
  start to test float32 near the terminator rather than the model; 1e-3 still fails an intensity
  off by 0.1 %, a forgotten 1/pi (a factor of 3) or Fd (a factor of up to 70 on the falloff
  scene) by orders of magnitude.
- Statistical (a per-pixel Welch t-test, Sidak-corrected to a family-wise alpha of 0.01,
  ``conformance.judging.stats``): the extended light source (LIGHT-01, 1,024 samples a pixel on each
  side), the reference's supersampling (AA-01, 64 jittered rays a pixel) and the exact area of a
  width-1 line (AA-04), against Mitsuba's box-filtered renders with many samples. The case
  passes when no pixel-channel fails; the smallest p-value and the per-test level are in the
  metrics. Seeds are fixed, so each verdict is reproducible. Measured: smallest p 0.0027
  (LIGHT-01, 1,188 tests, level 8.5e-6), 0.014 (AA-01, 3,600 tests, level 2.8e-6), 0.0068
  (AA-04, 96 tests, level 1.1e-4).
- Regular supersampling (AA-01, the course's x5 grid and box filter, ``supersampling.
  supersample`` over the coverage of each object seen by HSR-08 rays) against Mitsuba's
  ``stratified`` sampler without jitter, whose 25 samples sit at the same sub-square centres:
  deterministic, equal to float32 rounding (measured max 1.2e-7 of full colour, i.e. 3e-6 of
  one sample's weight; 1e-6 bounds it), and no pixel may differ by half a sample.
- Halo (LIGHT-08): the thickness crossed at each pixel centre, entry and exit by the reference's
  ray casting against Mitsuba's ray queries, relative to the scene's size: <= 1e-5 (float32
  hits; measured 1.3e-6).

No case can take the run down: Mitsuba's directional emitter aborts the llvm backend here, so
the adapter renders it in ``scalar_rgb``; the per-sample estimates (area light) need llvm and
are not supported in scalar (``oracles.mitsuba_oracle``); and every case runs in the runner's
worker process, where a crash is that case's failure, not the run's.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TypedDict

import numpy as np

from conformance import scenes
from conformance.judging.criteria import AtLeast, AtMost, Criterion, Exact
from conformance.judging.measurement import Measurement
from conformance.judging.mitsuba_checks import (
    LAMBERT_MAX_REL,
    antialiasing,
    area_light,
    halo,
    lambert,
    line_coverage,
    regular_supersampling,
)
from conformance.registry import case
from reference_impl.shading.extended import AreaLight


class HaloSetting(TypedDict):
    """The halo case's medium (density) and its two colours (halo, background)."""
    density: float
    colour: tuple[float, float, float]
    background: tuple[float, float, float]


LIGHTING = "lighting/"
# The area light over mitsuba_area's floor: a unit square 1 above it, facing down, warm white.
AREA_LIGHT = AreaLight(corner=(-0.5, 1.0, -0.5), edge_u=(1.0, 0.0, 0.0), edge_v=(0.0, 0.0, 1.0),
                       color=(1.0, 0.9, 0.8), intensity=2.0)
AREA_SAMPLES = 1024      # per pixel on each side: 0.3 s; 5 % too strong fails 21 pixel-channels
AREA_SEED = 0
HALO: HaloSetting = {"density": 1.5, "colour": (1.0, 0.8, 0.2), "background": (0.0, 0.0, 0.2)}
# Float32 entry and exit hits: 1.3e-6 of the scene's size measured, 1e-5 allows 7 times that.
HALO_THICKNESS_MAX = 1e-5
AA_SAMPLES, AA_SPP, AA_RENDERS = 64, 256, 8       # reference rays a pixel; Mitsuba spp x renders
LINE_SPP, LINE_RENDERS = 1024, 8
REGULAR_K = 5             # the course's x3, x5, x7: 5 (measured equal to float32 for all three)
# Enough compared pixels that no case passes on an empty comparison (the scenes give 680-1,800).
MIN_PIXELS = 300


def measure_lambert(oracle, scene: str) -> Measurement:
    """Mitsuba's direct lighting against the course's model, per pixel away from edges."""
    images: dict[str, np.ndarray] = {}
    measured = lambert(oracle, scenes.scene(LIGHTING + scene), images)
    return Measurement(measured, images=images,
                       notes=f"{measured['lambert.pixels']} pixels compared, max relative error "
                             f"{measured['lambert.max_rel']:.3g}, mean "
                             f"{measured['lambert.mean_rel']:.3g}")


def measure_area_light(oracle, scene: str) -> Measurement:
    """The reference's sampled extended source against Mitsuba's area emitter (Welch)."""
    measured, result = area_light(oracle, scenes.scene(LIGHTING + scene), AREA_LIGHT,
                                  AREA_SAMPLES, seed=AREA_SEED)
    return Measurement(measured, details={"seed": AREA_SEED, "samples": AREA_SAMPLES,
                                          "light": AREA_LIGHT.__dict__},
                       notes=_welch_notes(measured))


def measure_halo(oracle, scene: str) -> Measurement:
    """Thickness crossed, reference ray casting against Mitsuba's entry and exit hits."""
    measured = halo(oracle, scenes.scene(LIGHTING + scene), HALO["density"], HALO["colour"],
                    HALO["background"])
    return Measurement(measured, details=dict(HALO),
                       notes=f"{measured['halo.pixels']} pixels through an object, thickness "
                             f"error {measured['halo.thickness_max_abs_over_size']:.3g} of the "
                             f"scene's size")


def measure_antialiasing(oracle, scene: str) -> Measurement:
    """AA-01: jittered supersampling through HSR-08 against Mitsuba's many-sample render."""
    measured, result = antialiasing(oracle, scenes.scene(LIGHTING + scene), AA_SAMPLES, AA_SPP,
                                    AA_RENDERS)
    return Measurement(measured, details={"seed": 0, "samples": AA_SAMPLES, "spp": AA_SPP,
                                          "renders": AA_RENDERS},
                       notes=_welch_notes(measured))


def measure_line(oracle, scene: str) -> Measurement:
    """AA-04: a width-1 line's exact pixel areas against Mitsuba's many-sample render."""
    measured, result, images = line_coverage(oracle, scenes.scene(LIGHTING + scene), LINE_SPP,
                                             LINE_RENDERS)
    return Measurement(measured, images=images,
                       details={"spp": LINE_SPP, "renders": LINE_RENDERS, "seeds": "0 .. 7"},
                       notes=_welch_notes(measured))


def measure_regular(oracle, scene: str) -> Measurement:
    """AA-01 on the course's regular grid against Mitsuba's unjittered stratified samples."""
    measured, images = regular_supersampling(oracle, scenes.scene(LIGHTING + scene), REGULAR_K)
    return Measurement(measured, images=images, details={"k": REGULAR_K},
                       notes=f"{measured['aa.edge_pixels']} partly covered pixels; largest "
                             f"difference {measured['aa.max_abs']:.3g} "
                             f"({measured['aa.max_samples']:.3g} of one sample's weight)")


def _welch_notes(measured: dict) -> str:
    return (f"Welch per pixel-channel: {measured['stats.failures']} of {measured['stats.tests']} "
            f"below the Sidak level {measured['stats.threshold']:.3g}; smallest p "
            f"{measured['stats.p_min']:.3g}")


LAMBERT_CASES = (
    ("LIGHT-04", "mitsuba_directional", "Lambert under a directional light: pd Il C cos(theta), "
                                        "Mitsuba's irradiance pi Il through its rho / pi BSDF."),
    ("LIGHT-04", "mitsuba_point", "Lambert under a point light, Fd = 1 / d^2: light vector and "
                                  "distance change over every facet."),
    ("LIGHT-07", "mitsuba_falloff", "Distance attenuation Fd = 1 / (k2 d^2) of a point light "
                                    "over a floor, Fd spanning a factor of 70."),
    ("LIGHT-08", "mitsuba_colours", "Coloured lights summed: red directional, green and blue "
                                    "point lights and a coloured ambient light."),
    ("LIGHT-03", "mitsuba_ambient", "Ambient pa Ia C from two coloured ambient lights, as "
                                    "Mitsuba's constant environment on a convex object."),
)
# Every case of a lighting scene against Mitsuba: (algorithm, scene of scenes/lighting/, case
# name, measurement, judged metric, its criterion, further expectations, description).
LightingCase = tuple[str, str, str, Callable[..., Measurement], str, Criterion,
                     Mapping[str, Criterion], str]
LIGHTING_CASES: tuple[LightingCase, ...] = (
    *((_algorithm, _scene, f"direct_{_scene}", measure_lambert, "lambert.max_rel",
       AtMost(LAMBERT_MAX_REL), {"lambert.pixels": AtLeast(MIN_PIXELS)}, _description)
      for _algorithm, _scene, _description in LAMBERT_CASES),
    ("LIGHT-01", "mitsuba_area", "area_light_floor", measure_area_light, "stats.failures",
     Exact(0), {"area.pixels": AtLeast(MIN_PIXELS)},
     "An extended source (a square of total intensity Il, Lambertian emission): the "
     "reference's Monte Carlo mean of pd C Il cos cos' / d^2 against Mitsuba's area emitter, "
     "per-pixel Welch test at alpha 0.01 (Sidak)."),
    ("LIGHT-08", "mitsuba_halo", "halo_thickness", measure_halo,
     "halo.thickness_max_abs_over_size", AtMost(HALO_THICKNESS_MAX),
     {"halo.coverage_mismatch": Exact(0), "halo.negative_thickness": Exact(0),
      "halo.pixels": AtLeast(MIN_PIXELS)},
     "Halo: the thickness crossed between the entry and the exit of each pixel's ray, which "
     "colours t = 1 - exp(-density e)."),
    ("AA-01", "mitsuba_aa", "supersampling_3d", measure_antialiasing, "stats.failures", Exact(0),
     {"aa.edge_pixels": AtLeast(50)},
     "Supersampling in 3D (64 jittered rays a pixel, box filter) against Mitsuba with 8 x 256 "
     "samples a pixel: per-pixel Welch at alpha 0.01 (Sidak)."),
    ("AA-04", "mitsuba_aa_line", "line_area_3d", measure_line, "stats.failures", Exact(0),
     {"aa.partial_pixels": AtLeast(50)},
     "Unweighted area sampling of a width-1 line drawn in 3D: the exact covered areas against "
     "Mitsuba with 8 x 1,024 samples a pixel (Welch, Sidak)."),
    ("AA-01", "mitsuba_aa", "supersampling_regular_3d", measure_regular,
     "aa.pixels_over_half_sample", Exact(0),
     {"aa.edge_pixels": AtLeast(50), "aa.max_abs": AtMost(1e-6)},
     "The course's supersampling in 3D (x5: the 25 sub-square centres of each pixel, seen by "
     "HSR-08 rays, box filter) against Mitsuba's stratified sampler without jitter (the same 25 "
     "positions): equal up to float32 rounding."),
)
for (_algorithm, _scene, _name, _measure, _metric, _criterion, _expect,
     _description) in LIGHTING_CASES:
    case(_algorithm, scene=LIGHTING + _scene, oracle="mitsuba", metric=_metric,
         criterion=_criterion, expect=_expect, name=_name, params={"scene": _scene},
         description=_description)(_measure)
