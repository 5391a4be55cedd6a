"""Cases: the reference pipeline's geometry against every 3D renderer, scene by scene.

Each 3D oracle renders every suite scene; the same comparison (``conformance.judging.compare``)
gives coverage, ids and depth, and each check below judges one of its keys. A scene an oracle cannot
express (an oblique camera for a renderer without explicit projection matrices, a sheared node)
is refused by its adapter at run time and is ``not-supported``.

Thresholds (measured on the suite, pyrender 0.1.45 / VTK 9.7.2 on Mesa 22.3.6; OpenGL's
fixed-function pipeline, the same Mesa, on the 32 scenes it can draw: the
lit scenes with Phong's reflection-vector specular or Phong shading are refused):
- coverage and ids: 0 unexplained pixels. A mismatch is explained only when its pixel centre
  lies within EDGE_EPSILON_PX of a projected edge (``conformance.judging.metrics``: Mesa's llvmpipe
  snaps to 1/256 px), or, for ids, when the two visible surfaces are at the same depth within 1e-4
  relative (interpenetrating surfaces). Every mismatch measured lies within 0.0015 px of an edge
  (at most 20 pixels a scene, on lit_spot's floor). The band excuses the oracle, not the
  reference: at every excused pixel that float64 geometry decides, the reference's coverage is
  checked against the exact point-in-triangle test with the top-left rule
  (``silhouette.band_against_geometry`` must be 0), so a wrong tie rule or pixel centre in the
  reference cannot hide in the band.
- depth: max relative error <= 1e-4 where both see the same object. pyrender reads a 24-bit
  depth buffer (z_ndc quantised to 2^-23) interpolated in float32 and VTK's window z is
  linearised by its adapter; measured at most 1.5e-5 (pyrender) and 6.9e-5 (VTK, at a pixel
  within 0.0013 px of a facet edge of a steep surface); a wrong near plane, fov or parallel scale
  gives 1e-2 and more. OpenGL (24-bit depth buffer, linearised by its adapter): at most 1.6e-5
  (lit_directional).
- depth against Mitsuba (3.9.1, llvm_ad_rgb): no depth buffer, the depth is the ray's own hit
  (``oracles.mitsuba_oracle``), so the bound is 1e-5 (the issue's). Measured on the 32 scenes it
  expresses: worst 8.2e-6 on lit_directional, 4.7e-6 lit_specular, 4.5e-6
  lit_smooth, 2.7e-6 icosphere, under 2e-6 elsewhere; the median pixel 9e-8. The worst is not
  the float32 rounding of the framebuffer's depth (6e-8 relative): it is Mitsuba's float32
  geometry (vertices moved by its float32 instance transform, the ray and t in float32) seen at
  grazing incidence, where a surface displaced by delta along its normal moves the hit by
  delta / cos along the ray (the worst pixel's ray meets the floor at cos = 0.0063). The error
  along the normal, ``depth.max_rel_along_normal`` = max of relative depth error x |cos| of
  incidence, is the tighter bound that float32 sets: measured 2.6e-7 at most over the suite
  (about 4 units of 2^-24), bounded by 1e-6 (16 units). The reference computes in float64.
"""
from __future__ import annotations

import numpy as np

from conformance import scene_renders, scenes
from conformance.judging.compare import depth_along_normal
from conformance.judging.criteria import AtMost, Exact, KnownDivergence
from conformance.judging.lit_colour import lit_errors
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import (
    DEPTH_ALONG_NORMAL,
    DEPTH_EXTRA,
    geometry_checks,
)
from conformance.registry import case
from conformance.reporting.images import signed_to_rgb
from conformance.running.subject import subject_name
from oracles import scene_oracles_from_entry_points
from reference_impl.pipeline import render
from reference_impl.visibility.zbuffer import zbuffer

# Oracle -> whether its colour is the unlit base colour (pyrender's FLAT, Mitsuba's adapter)
# rather than lit.
GEOMETRY_ORACLES = {"pyrender": True, "vtk": False, "opengl": False, "mitsuba": True}
# A 3D renderer another package declares (an entry point, oracles.ENTRY_POINT_GROUP) gets the
# same tables: the geometry every renderer is held to, with the depth buffers' bound
# (scene_checks.DEPTH_BUFFER_MAX_REL); what it cannot draw it refuses at run time
# (not-supported). Its capabilities say which colour it draws.
GEOMETRY_ORACLES.update({name: "lit-color" not in cls.capabilities
                         for name, cls in scene_oracles_from_entry_points().items()})


def measure_scene(oracle, scene: str, unlit_colour: bool) -> Measurement:
    """Coverage, ids, depth and colour of the oracle's render of ``scene`` against the
    reference's, with the counts of each divergence rule; the two renders go with it, for the
    run's agreement across oracles (``conformance.recording.agreement``)."""
    measured, later_images = scene_renders.comparison(oracle, scene, unlit_colour)
    measured = dict(measured)
    if oracle.name in DEPTH_EXTRA:
        key = (oracle.name, scene, subject_name())
        if key not in _along_normal:    # the scene's three checks share it, as the comparison
            _along_normal[key] = depth_along_normal(scenes.scene(scene),
                                                    scene_renders.reference_render(scene),
                                                    scene_renders.oracle_render(oracle, scene))
        measured[DEPTH_ALONG_NORMAL] = _along_normal[key]
    result = geometry_measurement(measured, {}, scene_renders.visibility_level(oracle, scene))
    result.later_images = later_images
    result.details["render_seconds"] = scene_renders.render_seconds(oracle, scene)
    result.details["error_histograms"] = scene_renders.error_histograms(oracle, scene, unlit_colour)
    result.renders = {scene: {"reference": scene_renders.reference_render(scene),
                              oracle.name: scene_renders.oracle_render(oracle, scene)}}
    return result


def geometry_measurement(measured: dict, images: dict, level: str) -> Measurement:
    """The Measurement of a comparison's metrics, with the counts of each divergence rule;
    ``level`` is the visibility level judged (``conformance.judging.compare.visibility_level``)."""
    rules = {"coverage: centre within 1/256 px of an edge": measured["silhouette.mismatch_on_edge"],
             "ids: centre within 1/256 px of an edge": measured["ids.mismatch_on_edge"],
             "ids: surfaces tie in depth within 1e-4": measured["ids.mismatch_depth_tie"],
             "ids: another triangle of the instance, centre within 1/256 px of an edge of either":
                 measured["ids.triangle_mismatch_on_edge"]}
    notes = (f"{measured['silhouette.mismatch']} coverage mismatches "
             f"({measured['silhouette.mismatch_on_edge']} on an edge, "
             f"{measured['silhouette.band_checked']} of them checked against the geometry), "
             f"{measured['ids.mismatch']} id mismatches, "
             f"{measured['ids.triangle_mismatch']} pixels of another triangle of the same "
             f"instance, depth max_rel {measured['depth.max_rel']:.3g} over "
             f"{measured['depth.pixels']} pixels; visibility judged at the {level} level")
    return Measurement(dict(measured), rules=rules, images=images, notes=notes,
                       details={"visibility_level": level})


_along_normal: dict[tuple[str, str, str | None], float] = {}


def _check(algorithm: str, oracle: str, scene: str, check: str, description: str,
           label: str | None = None, expect=None, covers: tuple[str, ...] = ()):
    declared = {c.name: c for c in geometry_checks(oracle)}[check]
    case(algorithm, scene=scene, oracle=oracle, metric=declared.metric,
         criterion=declared.criterion, expect={**dict(declared.expect), **(expect or {})},
         name=f"{label or check}_{scene}", covers=covers,
         params={"scene": scene, "unlit_colour": GEOMETRY_ORACLES[oracle]},
         description=description)(measure_scene)


def measure_culling_alone(oracle, scene: str) -> Measurement:
    """Backface culling with no depth test at all (every depth equal, so the triangle order
    decides), against the oracle's lit colour: one convex object needs nothing more."""
    reference = scene_renders.reference_render(scene)
    culled = render(scenes.scene(scene), rasterize=_culling_only)
    theirs = scene_renders.oracle_render(oracle, scene)
    measured, error = lit_errors(culled.color, reference, theirs, "culled")
    measured["culled.pixels_differing_from_zbuffer"] = int(
        np.any(culled.color != reference.color, axis=-1).sum())
    return Measurement(measured, rules={"facet edge": measured["culled.facet_edge_pixels"]},
                       images={"culling_alone": culled.color, "oracle": theirs.color,
                               "error_vs_one_step": signed_to_rgb(error, 1 / 255)},
                       details={"units": "1/255 steps"},
                       notes=f"culling alone differs from the Z-buffer at "
                             f"{measured['culled.pixels_differing_from_zbuffer']} pixels")


def _culling_only(screen, inv_w, depth_over_w, width, height):
    """Rasterise with no depth test: every depth is equal, the first triangle drawn wins."""
    return zbuffer(screen, inv_w, np.zeros_like(depth_over_w), width, height)


def receding_ratio(scene_name: str):
    """``(L along x, L along y, (tolerance x, tolerance y))``: the oblique projection's receding
    factor L read off the reference image of a box seen face on: the silhouette is the front face
    grown by L * depth along the receding direction,
    so ``L = (extent / pixels per unit - front size) / (depth * |cos or sin of the direction|)``
    on each axis. The course: cavalier keeps receding lengths (L = 1), cabinet halves them."""
    scene, image = scenes.scene(scene_name), scene_renders.reference_render(scene_name)
    camera = scene.camera
    per_unit = scene.height / (2 * camera.ymag)
    rows, cols = np.nonzero(image.coverage)
    size = np.ptp(np.concatenate([m.vertices for m in scene.meshes.values()]), axis=0)
    direction = np.radians(camera.oblique_direction_deg)
    along_x = ((np.ptp(cols) + 1) / per_unit - size[0]) / (size[2] * abs(np.cos(direction)))
    along_y = ((np.ptp(rows) + 1) / per_unit - size[1]) / (size[2] * abs(np.sin(direction)))
    # One pixel of quantisation on each extent, in units of L.
    tolerance = (1.0 / (per_unit * size[2] * abs(np.cos(direction))),
                 1.0 / (per_unit * size[2] * abs(np.sin(direction))))
    return along_x, along_y, tolerance


def measure_oblique(oracle, scene: str, unlit_colour: bool) -> Measurement:
    """The oblique scene against the oracle (given the course's shear-then-orthographic matrix
    by its adapter), with the receding factor measured on the reference image."""
    measured = measure_scene(oracle, scene, unlit_colour)
    along_x, along_y, tolerance = receding_ratio(scene)
    expected = 1.0 / np.tan(np.radians(scenes.scene(scene).camera.oblique_angle_deg))
    measured.metrics.update({"oblique.receding_x": float(along_x),
                             "oblique.receding_y": float(along_y),
                             "oblique.receding_expected": float(expected),
                             "oblique.receding_x_error": float(abs(along_x - expected)),
                             "oblique.receding_y_error": float(abs(along_y - expected))})
    measured.details["receding_tolerance"] = [float(t) for t in tolerance]
    return measured


# One check of one scene each: (algorithm, scene, check, description, label of the case's name,
# None for the check's own), judged against every 3D oracle by _check. A scene missing from the
# suite (scenes/) fails its cases: a check is not dropped quietly.
SCENE_CHECKS = (
    ("SCENE-01", "scene_graph", "ids",
     "World transforms as products along each path: every instance lands where the oracle's own "
     "hierarchy puts the same node.", "ids_unexplained"),
    ("SCENE-02", "scene_graph", "ids",
     "One mesh drawn by three nodes (a DAG): each instance keeps its own id and place.",
     "ids_unexplained"),
    ("SCENE-03", "scene_graph", "coverage",
     "The transform stack's traversal covers the same pixels as the oracle's node tree.",
     "silhouette_mismatch_outside_edge"),
    *((_algorithm, "scene_dag", _check_name, _description, None)
      for _algorithm in ("SCENE-01", "SCENE-02", "SCENE-03")
      for _check_name, _description in (
          ("ids", "A group node (a subtree of several meshes) instanced twice under parents with "
                  "rotations and a non-uniform scale: each occurrence's place and id."),
          ("coverage", "The instanced group's silhouette, built by the oracle's own hierarchy."))),
    ("VIEW-02", "cube", "coverage",
     "Look-at viewing transform: the cube seen at an angle covers the same pixels.",
     "silhouette_mismatch_outside_edge"),
    ("VIEW-02", "open_box", "ids",
     "Look-at from an oblique viewpoint: which of four objects is seen at each pixel.", None),
    ("VIEW-03", "ortho_cubes", "depth",
     "Orthographic (axonometric) projection: depth affine in screen space.", "depth_max_rel"),
    ("VIEW-03", "ortho_near_far", "coverage",
     "Orthographic near and far planes cutting a slab and a box: the projection's depth mapping "
     "decides which pixels remain.", "silhouette_mismatch_outside_edge"),
    ("VIEW-05", "icosphere", "depth",
     "Perspective projection: eye depth of a curved surface through the homogeneous divide.",
     "depth_max_rel"),
    ("VIEW-06", "triangle", "coverage",
     "Viewport transform and pixel centres at +0.5: one triangle's pixels.",
     "silhouette_mismatch_outside_edge"),
    ("VIEW-06", "pixel_ties", "coverage",
     "Viewport transform with every vertex on a pixel centre: which centres on an edge are "
     "covered is decided by the transform's exact +0.5 and the top-left rule.",
     "silhouette_mismatch_outside_edge"),
    ("VIEW-05", "near_plane", "depth",
     "Perspective projection of vertices behind the eye (w < 0): depth after clipping in "
     "homogeneous space and the divide.", "depth_max_rel"),
    ("CLIP-07", "near_plane", "depth",
     "Clipping in homogeneous space: boxes cut by the near plane keep the right depth.",
     "depth_max_rel"),
    ("CLIP-07", "near_plane", "coverage",
     "Clipping in homogeneous space: the near-plane cut leaves the same pixels.",
     "silhouette_mismatch_outside_edge"),
    *(("CLIP-07", "ortho_near_far", _check_name,
       f"Clipping in homogeneous space against the far plane as well as the near one (a slab "
       f"and a box cut by both, orthographic): the {_check_name} the cuts leave.",
       f"far_plane_{_check_name}") for _check_name in ("coverage", "depth")),
    *(("HSR-01", "open_box", _check_name,
       "Backface culling on an open mesh with objects inside and behind it: through the opening "
       "the inner walls face away and are culled, so what is seen there is culling's decision.",
       f"culling_{_check_name}") for _check_name in ("coverage", "ids")),
    ("VIEW-04", "oblique_cavalier", "coverage",
     "Cavalier projection of two boxes, one behind the other: the receding direction and length "
     "(1) decide what overlaps.", "oblique_coverage"),
    ("VIEW-04", "oblique_cavalier", "depth",
     "Cavalier projection: depth affine in screen space after the shear.", "oblique_depth"),
)

# HSR-07's tie rule, on a scene outside the suite (scenes/ties/coplanar_decals.toml: pyrender
# draws its meshes in no fixed order). Every depth there is exactly 10 on both sides (corners on
# a quarter-pixel grid and power-of-two areas make the reference's arithmetic exact; OpenGL's
# depth plane is constant), so the order of drawing alone decides each pixel, and no mismatch is
# explained by any rule. OpenGL's GL_LESS, like the course's strict test, gives a tie to the first
# drawn: measured 0 of 3,072 pixels differ. VTK's depth test is GL_LEQUAL (its renderer expects
# it), which gives a tie to the last drawn: measured 66 pixels, the 32 of the stamps drawn before
# the wall and the 34 of the decals drawn after it, a band of exactly that.
TIES = "ties/coplanar_decals"
TIE_DESCRIPTION = ("Coplanar triangles at one exact depth: the first drawn wins each tie (the "
                   "strict depth test), small triangles drawn before and after a large one.")
case("HSR-07", scene=TIES, oracle="opengl", metric="ids.mismatch", criterion=Exact(0),
     expect={"silhouette.mismatch": Exact(0)}, name="tie_rule_coplanar_decals",
     params={"scene": TIES, "unlit_colour": GEOMETRY_ORACLES["opengl"]},
     description=TIE_DESCRIPTION)(measure_scene)
case("HSR-07", scene=TIES, oracle="vtk", metric="ids.mismatch",
     criterion=KnownDivergence(66, 66, "VTK's depth test is GL_LEQUAL: an exact tie goes to "
                                       "the last triangle drawn, not the first"),
     expect={"silhouette.mismatch": Exact(0)}, name="tie_rule_coplanar_decals",
     params={"scene": TIES, "unlit_colour": GEOMETRY_ORACLES["vtk"]},
     description=TIE_DESCRIPTION)(measure_scene)


for _oracle in GEOMETRY_ORACLES:
    for _scene in scenes.suite():
        _check("HSR-07", _oracle, _scene, "coverage",
               "Z-buffer coverage at pixel centres against the oracle's; mismatches only on edges.")
        _check("HSR-07", _oracle, _scene, "depth",
               "Perspective-correct eye depth against the oracle's linearised depth buffer.")
        _check("HSR-07", _oracle, _scene, "ids",
               "Which object is visible at each pixel (the oracle's flat id pass).")
    for _algorithm, _scene, _check_name, _description, _label in SCENE_CHECKS:
        _check(_algorithm, _oracle, _scene, _check_name, _description, label=_label)
    # The cabinet cube is one axis-aligned box seen face on, so its receding factor can be read
    # off the reference image (receding_ratio). The factor can be off by the pixel quantisation
    # of each extent (0.011 in x and 0.020 in y for this cube); 0.03 allows both, and a
    # cavalier/cabinet mix-up (0.5) or the receding direction's sine and cosine swapped (0.21
    # in x) are far outside.
    for _declared in geometry_checks(_oracle):
        if _declared.name == "ids":
            continue
        _check_name = _declared.name
        case("VIEW-04", scene="oblique_cube", oracle=_oracle, metric=_declared.metric,
             criterion=_declared.criterion,
             expect={**dict(_declared.expect),
                     "oblique.receding_x_error": AtMost(0.03),
                     "oblique.receding_y_error": AtMost(0.03)},
             name=f"oblique_{_check_name}_oblique_cube",
             params={"scene": "oblique_cube", "unlit_colour": GEOMETRY_ORACLES[_oracle]},
             description="Cabinet projection (shear then orthographic, built by the adapter "
                         "from the course's definition) against the reference; the receding "
                         "edges' factor (1/2) measured on the reference image.")(measure_oblique)

# The perspective projection at the ends of its field of view (scenes/camera, outside the suite:
# the every-scene tests need not draw them): half a degree, f = 229, and 150 degrees on an image
# twice as wide as high, f = 0.27. Every oracle builds its own camera from the same yfov.
FIELDS_OF_VIEW = {"camera/telephoto": ("fov-narrow",),
                  "camera/wide_angle": ("fov-wide", "aspect-wide")}
for _oracle in GEOMETRY_ORACLES:
    for _scene, _covers in FIELDS_OF_VIEW.items():
        for _check_name in ("coverage", "ids", "depth"):
            _check("VIEW-05", _oracle, _scene, _check_name,
                   f"Perspective projection at an end of its field of view ({_scene}): "
                   f"{_check_name} against the oracle's own camera.", covers=_covers)

# The measurements that compare a scene's render with an oracle's, and nothing of the
# reference's internals: a subject's render takes the reference's place in them
# (conformance.running.subject; culling alone, below, measures the reference's own stages).
SUBJECT_MEASURES = (measure_scene, measure_oblique)

# Culling alone, against VTK's lit colour (pyrender's unlit colour cannot tell two faces of one
# object apart). One step of 1/255, as for every lit case (pipeline_vtk: rounding is 0.5). The
# fine icosphere has more faces than one block of the culling (FACES_PER_BLOCK), so its faces
# are culled in three blocks, the last one partial; its depth against pyrender's is judged too
# (a front face culled shows the far side's inside, deeper).
FINE_ICOSPHERE = "large/fine_icosphere"
_check("HSR-01", "pyrender", FINE_ICOSPHERE, "depth",
       "Backface culling of a mesh of 81,920 faces, culled in three blocks: the visible surface "
       "keeps the oracle's depth.", label="culling_blocks_depth")
for _scene in ("icosphere", FINE_ICOSPHERE):
    case("HSR-01", scene=_scene, oracle="vtk", metric="culled.max_abs_255",
         criterion=AtMost(1.0), name=f"culling_alone_{_scene}",
         params={"scene": _scene})(measure_culling_alone)
