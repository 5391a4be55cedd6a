"""The checks the suite holds a scene's render to, from the scene's content and the oracle.

One table of criteria for every way a render is judged: the run's 3D cases
(``conformance.cases.geometry_3d``, ``pipeline_pyrender``, ``pipeline_vtk``, ``real_meshes``)
declare theirs from here, and ``conformance compare`` and the pytest plugin's
``assert_conforms`` judge a scene with :func:`checks_for`, through ``conformance.judging.verdict``.
What decides a check is what the scene holds (shading models, light kinds, specular materials, the
projection, textures), never its file name: a user's scene gets the judgement a suite scene with
the same content gets.

- geometry, every 3D oracle: coverage and ids 0 unexplained pixels, depth within the oracle's
  bound (the reasons, measured, are in ``conformance.cases.geometry_3d``'s docstring), in the
  edge band too at the triangle level (``EDGE_BAND_DEPTH``);
- colour: pyrender's and Mitsuba's unlit colour (SSIM, and pyrender's 8-bit step); VTK's lit
  colour within one step of the course's flat, Gouraud or Phong render, or, where the scene has
  a feature VTK lights differently by design (:func:`vtk_divergences`), a known divergence
  whose band is the one measured on the suite's scene of that content, or else predicted
  (``conformance.judging.criteria.PredictedDivergence``) while VTK is judged within one step of the
  course's model at each pixel; OpenGL's lit colour within one step of the course's render, or
  where transparent panes blend, within the 8-bit rounding of the layers at each pixel.
"""
from __future__ import annotations

import functools
import hashlib
from dataclasses import dataclass, fields, is_dataclass, replace

import numpy as np

from conformance.judging.criteria import (
    AtLeast,
    AtMost,
    Criterion,
    Exact,
    KnownDivergence,
    PredictedDivergence,
)
from reference_impl.scene.graph import instances
from reference_impl.scene.model import Scene


@dataclass(frozen=True)
class Check:
    """One judged metric of a comparison, with further conditions: what a case declares."""
    name: str
    metric: str
    criterion: Criterion
    expect: tuple[tuple[str, Criterion], ...] = ()


COVERAGE, IDS, DEPTH = ("silhouette.mismatch_outside_edge", "ids.mismatch_unexplained",
                        "depth.max_rel")
# Depth bounds per oracle: a depth buffer read back (pyrender, VTK, OpenGL: measured at most
# 1.5e-5, 6.9e-5, 1.6e-5 on the suite, a wrong near plane or fov gives 1e-2) or the ray's own
# hit (Mitsuba: measured 8.2e-6 at grazing incidence); conformance.cases.geometry_3d says how.
# A renderer of the user's, unknown here, is held to the depth buffers' bound.
DEPTH_MAX_REL = {"pyrender": 1e-4, "vtk": 1e-4, "opengl": 1e-4, "mitsuba": 1e-5}
DEPTH_BUFFER_MAX_REL = 1e-4
# Mitsuba's float32 geometry seen along the surface normal: measured 2.6e-7 over the suite
# (about 4 units of 2^-24), bounded by 16 units.
DEPTH_ALONG_NORMAL = "depth.max_rel_along_normal"
DEPTH_EXTRA: dict[str, dict[str, Criterion]] = {"mitsuba": {DEPTH_ALONG_NORMAL: AtMost(1e-6)}}
# The edge band bounded (conformance.judging.pixel_classes.edge_band_depth): where the oracle shows
# another triangle at a pixel of the band, its depth is that triangle's own at the pixel centre
# as the reference's geometry gives it, within the oracle's depth bound. Measured on the suite:
# at most 2.4e-5 for pyrender, VTK and OpenGL (near_plane, 238, 202 and 220 band pixels over the
# suite), 9.4e-8 for Mitsuba (lit_spot, 77 pixels); at most 8.7e-6 on pyvista's airplane against
# pyrender, VTK and OpenGL (tests/conformance/test_pixel_classes.py); 0 where no pixel is in the
# band; a band pixel 1 % off fails (the same test). Judged at the triangle level only: a render
# without triangle ids has nothing measured here (NaN), and conformance.judging.compare.judge then
# judges without it (at_instance_level), the weaker judgement, named by
# ``pixels.triangle_level`` = 0; the run's cases assume renders with triangle ids (pyrender on
# OSMesa, whose FLAT pass is not multisampled: oracles.pyrender_oracle), so NaN fails there.
EDGE_BAND_DEPTH = "depth.edge_band_max_rel"
# Every pixel the edge band excuses is checked against float64 geometry (the reference's
# coverage with the top-left rule), so a wrong tie rule cannot hide in the band.
BAND_EXACT: dict[str, Criterion] = {"silhouette.band_against_geometry": Exact(0)}

# Unlit colour: SSIM over the pixels both see alike, measured above 0.999 on every suite scene
# (conformance.cases.pipeline_pyrender), and pyrender's 8-bit rounding: one step, two for
# llvmpipe's fixed-point bilinear filtering (conformance.cases.textures_pyrender: 1.68).
UNLIT_SSIM = 0.99
NEAREST_STEPS = 1.0
BILINEAR_STEPS = 2.0
# Lit colour, in 1/255 steps: 8-bit output rounded (0.5) and half a step for float32 lighting;
# measured 0.34 to 0.50 against VTK and 0.50 against OpenGL on every lit suite scene.
LIT_STEPS = 1.0
# Transparency against GL: every blend is rounded to 8 bits and its error carried on with weight
# 1 - t < 1, so a pixel under L layers is within 0.5 (1 + L) steps of the exact composite; this
# much more for GL's float32 lighting (measured: the largest excess -0.06 on gl_transparency;
# conformance.cases.opengl_fixed says how).
BLEND_NOISE_STEPS = 0.02

PER_FRAGMENT = ("VTK lights each fragment (the course's model at each pixel's point is judged "
                "within one step); the course's flat shading lights each facet once, at its "
                "centre, so the two differ inside faces under a point light")
GOURAUD = ("VTK lights every fragment for 'gouraud' too, with interpolated vertex normals (the "
           "course's Phong shading, judged within one step); the course's Gouraud lights the "
           "vertices and interpolates the colours, which loses the highlight inside facets")
FINITE_VIEWER = ("VTK's parallel projection keeps a viewer at the camera position for the "
                 "specular term (V = normalize(-vertexVC), per fragment; the model with that "
                 "viewer is judged within one step); the course's orthographic viewer is at "
                 "infinity")

# The divergences measured against VTK (9.7.2, Mesa 22.3.6) on the suite's scenes: the largest
# and the mean difference of the course's render from VTK's, in 1/255 steps. The maximum of an
# 8-bit render moves by one step with the GPU's float32 arithmetic (band +-1), a mean over
# thousands of pixels by far less (+-0.25).
VTK_MEASURED = {"lit_specular": (20.436, 1.208), "lit_point": (80.655, 23.828),
                "lit_gouraud": (116.831, 4.151)}     # Gouraud with halved vertex colours: 180.4
MAX_BAND, MEAN_BAND = 1.0, 0.25
PREDICTED = "per_pixel.predicted_divergence_255"


def unlit_colour_steps(scene: Scene) -> float:
    """The largest 8-bit difference pyrender's FLAT colour may show on ``scene``, in 1/255 steps.

    >>> from reference_impl.scene.examples import one_triangle
    >>> unlit_colour_steps(one_triangle())
    1.0
    """
    bilinear = any(m.texture is not None and m.texture.filter == "bilinear"
                   for m in scene.materials.values())
    return BILINEAR_STEPS if bilinear else NEAREST_STEPS


def vtk_divergences(scene: Scene) -> tuple[str, ...]:
    """Why VTK's lit colour differs from the course's render of ``scene`` by design, if it does.

    Per drawn lit node: Gouraud under a light that varies across the surface (VTK lights the
    fragments); flat shading where the light or the view vector changes across a face (a point
    or spot light, a specular material in perspective); a specular material under a parallel
    projection (VTK's finite viewer).

    >>> from reference_impl.scene.examples import one_triangle
    >>> vtk_divergences(one_triangle()), vtk_divergences(one_triangle("gouraud"))
    ((), ())
    """
    varying = any(light.type != "ambient" for light in scene.lights)
    positional = any(light.type in ("point", "spot") for light in scene.lights)
    perspective = scene.camera.type == "perspective"
    reasons = []
    for instance in instances(scene):
        specular = scene.materials[instance.material].specular > 0 and varying
        if instance.shading == "gouraud" and varying:
            reasons.append(GOURAUD)
        if instance.shading == "flat" and (positional or (specular and perspective)):
            reasons.append(PER_FRAGMENT)
        if instance.shading != "unlit" and specular and not perspective:
            reasons.append(FINITE_VIEWER)
    return tuple(dict.fromkeys(reasons))


def vtk_colour_checks(scene: Scene, measured: tuple[float, float] | None = None
                      ) -> tuple[Check, ...]:
    """VTK's lit colour check on ``scene``: within one step of the course's render, or a known
    divergence (band measured on the suite, ``measured`` = (max, mean), else predicted)."""
    reasons = vtk_divergences(scene)
    if not reasons:
        return (Check("colour", "flat.max_abs_255", AtMost(LIT_STEPS)),)
    reason = "; ".join(reasons)
    per_pixel = ("per_pixel.max_abs_255", AtMost(LIT_STEPS))
    if measured is None:
        return (Check("colour", "flat.max_abs_255", PredictedDivergence(PREDICTED, LIT_STEPS,
                                                                        reason),
                      (per_pixel,)),)
    largest, mean = measured
    return (Check("colour", "flat.max_abs_255",
                  KnownDivergence(largest - MAX_BAND, largest + MAX_BAND, reason),
                  (per_pixel, ("flat.mean_abs_255", KnownDivergence(mean - MEAN_BAND,
                                                                    mean + MEAN_BAND,
                                                                    reason)))),)


def geometry_checks(oracle: str | None) -> tuple[Check, ...]:
    """Coverage, ids and depth, as every 3D case judges them against ``oracle``.

    >>> [check.metric for check in geometry_checks("vtk")]
    ['silhouette.mismatch_outside_edge', 'ids.mismatch_unexplained', 'depth.max_rel']
    >>> [key for key, _ in geometry_checks("mitsuba")[2].expect]
    ['depth.max_rel_along_normal', 'depth.edge_band_max_rel']
    """
    depth = DEPTH_MAX_REL.get(oracle or "", DEPTH_BUFFER_MAX_REL)
    extra = {**DEPTH_EXTRA.get(oracle or "", {}), EDGE_BAND_DEPTH: AtMost(depth)}
    return (Check("coverage", COVERAGE, Exact(0), tuple(BAND_EXACT.items())),
            Check("ids", IDS, Exact(0)),
            Check("depth", DEPTH, AtMost(depth), tuple(extra.items())))


def at_instance_level(checks: tuple[Check, ...]) -> tuple[Check, ...]:
    """``checks`` as judged at the instance level: without the edge band's depth
    (``EDGE_BAND_DEPTH``), which needs both renders' triangle ids.

    >>> [key for key, _ in at_instance_level(geometry_checks("vtk"))[2].expect]
    []
    """
    return tuple(replace(check, expect=tuple((key, criterion) for key, criterion in check.expect
                                             if key != EDGE_BAND_DEPTH))
                 for check in checks if check.metric != EDGE_BAND_DEPTH)


def joined(name: str, checks: tuple[Check, ...]) -> Check:
    """One check that fails where any of ``checks`` fails: the first's metric and criterion, the
    others' and every condition as its conditions (a case that judges them in one verdict).

    >>> whole = joined("geometry", geometry_checks("vtk"))
    >>> whole.metric, [key for key, _ in whole.expect][1]
    ('silhouette.mismatch_outside_edge', 'ids.mismatch_unexplained')
    """
    first, *rest = checks
    conditions = dict(first.expect)
    for check in rest:
        for key, criterion in ((check.metric, check.criterion), *check.expect):
            if conditions.get(key, criterion) != criterion or key == first.metric:
                raise ValueError(f"{name}: {key} judged twice")
            conditions[key] = criterion
    return Check(name, first.metric, first.criterion, tuple(conditions.items()))


def checks_for(scene: Scene, oracle: str | None) -> tuple[Check, ...]:
    """Every check of ``oracle``'s render of ``scene`` (``None``: a renderer unknown here, held
    to the geometry of a depth buffer and the unlit or lit colour's SSIM).

    >>> from reference_impl.scene.examples import one_triangle
    >>> [(c.name, c.metric) for c in checks_for(one_triangle(), "pyrender")][3:]
    [('colour', 'color.ssim'), ('colour_max_abs', 'color.max_abs')]
    """
    colour: tuple[Check, ...]
    if oracle == "pyrender":
        colour = (Check("colour", "color.ssim", AtLeast(UNLIT_SSIM)),
                  Check("colour_max_abs", "color.max_abs",
                        AtMost(unlit_colour_steps(scene) / 255)))
    elif oracle == "vtk":
        colour = vtk_colour_checks(scene, measured_divergence(scene))
    elif oracle == "opengl" and blends(scene):
        colour = (Check("colour", "transparency.max_excess_255", AtMost(BLEND_NOISE_STEPS)),)
    elif oracle == "opengl":
        colour = (Check("colour", "lit.max_abs_255", AtMost(LIT_STEPS)),)
    elif oracle == "mitsuba" and any(m.transparency > 0 for m in scene.materials.values()):
        # Mitsuba's adapter paints each pixel with the base colour of the first surface its ray
        # hits (oracles.mitsuba_oracle): it blends nothing, so its colour says nothing about a
        # transparent scene's, and no colour check is made (coverage, ids and depth are).
        colour = ()
    else:
        colour = (Check("colour", "color.ssim", AtLeast(UNLIT_SSIM)),)
    return geometry_checks(oracle) + colour


def blends(scene: Scene) -> bool:
    """Whether ``scene`` has transparent materials on top-level leaf nodes, whose blending the
    transparency check judges layer by layer (``conformance.judging.lit_colour.blend_errors``).

    >>> from reference_impl.scene.examples import one_triangle
    >>> blends(one_triangle())
    False
    """
    children = scene.root.children
    return (not any(child.children for child in children)
            and any(scene.materials[child.material].transparency > 0 for child in children
                    if child.mesh))


def measured_divergence(scene: Scene) -> tuple[float, float] | None:
    """The (max, mean) VTK divergence measured on the suite scene whose content ``scene`` has,
    whatever its file is called; None when no measured scene has that content.

    Only a measured scene that :func:`scene_digest` without the camera and meshes already finds
    equal has the whole scene compared, so a scene unlike all of them has no array hashed.

    >>> from reference_impl.scene.examples import one_triangle
    >>> measured_divergence(one_triangle()) is None
    True
    """
    layout, whole = scene_digest(scene, geometry=False), None
    for name, measured_layout, measured_whole in _measured_digests():
        if measured_layout != layout:
            continue
        whole = whole or scene_digest(scene)
        if measured_whole == whole:
            return VTK_MEASURED[name]
    return None


def may_have_measured_divergence(scene: Scene) -> bool:
    """Whether a suite scene of VTK_MEASURED has the content of ``scene`` but its camera and
    meshes: where none has, :func:`measured_divergence` is None whatever the camera and meshes
    are, so a scene that differs from ``scene`` only in them gets the same checks.

    >>> from reference_impl.scene.examples import one_triangle
    >>> may_have_measured_divergence(one_triangle())
    False
    """
    layout = scene_digest(scene, geometry=False)
    return any(layout == measured for _, measured, _ in _measured_digests())


@functools.cache
def _measured_digests() -> tuple[tuple[str, str, str], ...]:
    """(name, digest without camera and meshes, whole digest) of each scene of VTK_MEASURED,
    once a process: ``conformance.scenes.scene`` keeps each parsed suite scene for the process
    already, and hashing its arrays again for every scene judged cost milliseconds each."""
    from conformance import scenes
    return tuple((name, scene_digest(scenes.scene(name), geometry=False),
                  scene_digest(scenes.scene(name))) for name in VTK_MEASURED)


def scene_digest(scene: Scene, geometry: bool = True) -> str:
    """A digest of what ``scene`` renders (its name and file left out): equal for two scenes
    with the same image, camera, lights, materials, meshes and graph; with ``geometry`` False,
    the camera and the meshes' contents are left out too (the graph still names each node's
    mesh).

    >>> from reference_impl.scene.examples import one_triangle
    >>> scene_digest(one_triangle()) == scene_digest(one_triangle())
    True
    >>> scene_digest(one_triangle()) == scene_digest(one_triangle("gouraud"))
    False
    >>> moved = one_triangle()
    >>> moved.meshes["triangle"].vertices[0, 0] += 0.5
    >>> scene_digest(moved) == scene_digest(one_triangle())
    False
    >>> scene_digest(moved, geometry=False) == scene_digest(one_triangle(), geometry=False)
    True
    """
    digest = hashlib.sha256()
    if geometry:
        _feed(digest, [scene.width, scene.height, scene.camera, scene.meshes, scene.materials,
                       scene.lights, scene.background, scene.clip_region])
    else:
        # A leading tag of its own: a digest without geometry never equals a whole one.
        _feed(digest, ["without geometry", scene.width, scene.height, scene.materials,
                       scene.lights, scene.background, scene.clip_region])
    # The graph with an explicit stack (a 10,000-deep chain is fine), a shared node once.
    seen: dict[int, int] = {}
    stack = [scene.root]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            _feed(digest, ("shared", seen[id(node)]))
            continue
        seen[id(node)] = len(seen)
        _feed(digest, [node.name, node.parent_from_node, node.mesh, node.material, node.shading,
                       node.steps, len(node.children)])
        stack.extend(reversed(node.children))
    return digest.hexdigest()


def _feed(digest, value) -> None:
    """Feed ``value`` (dataclasses, arrays, mappings, sequences, scalars) into ``digest``."""
    if isinstance(value, np.ndarray):
        digest.update(f"a{value.dtype}{value.shape}".encode())
        digest.update(np.ascontiguousarray(value).tobytes())
    elif is_dataclass(value) and not isinstance(value, type):
        digest.update(type(value).__name__.encode())
        for item in fields(value):
            _feed(digest, getattr(value, item.name))
    elif isinstance(value, dict):
        digest.update(b"{")
        for key in value:
            _feed(digest, key)
            _feed(digest, value[key])
        digest.update(b"}")
    elif isinstance(value, (list, tuple)):
        digest.update(b"[")
        for item in value:
            _feed(digest, item)
        digest.update(b"]")
    else:
        digest.update(repr(value).encode())
