"""Cases: the hidden-surface chapter (HSR-02 to HSR-06) against pyrender, VTK and the Z-buffer.

Each algorithm is the pipeline's visibility stage (``render(scene, rasterize=...)``), the rest
of the pipeline (culling, clipping, shading) unchanged, so the image it gives is compared with
the oracle's as the Z-buffer's is: coverage, ids and depth, with ``geometry_3d``'s divergence
rules and thresholds. Next to the oracle, each case compares the algorithm's triangle buffer
with the reference Z-buffer's (``algorithms.compare_buffers``): the visible *triangle* at every
pixel, finer than the oracle's object ids. The two may differ only where two triangles are at
the same depth (``DEPTH_TIE``, 1e-9 relative: which of two coplanar surfaces wins is a tie rule,
the Z-buffer's first drawn and a painter's last drawn; ``tests/reference_impl/visibility`` test
the rule on coplanar triangle sets): any other difference is unexplained and must be 0, and
wherever the two show the same triangle the depth must be the same number (every algorithm
interpolates it with the Z-buffer's function).

Scenes: those that separate the algorithms and stay cheap (each algorithm takes 2 to 15 s on
the icosphere or many_small on 2 cores; ``tests/reference_impl/visibility`` compare every suite
scene instead):

- cyclic_overlap: three polygons in a cycle (the painter must split; the BSP tree cuts);
- interpenetrating: two triangles through each other (Watkins' crossing points; the painter
  and the BSP tree must cut one by the other's plane);
- warnock_deep: a fan of interpenetrating slivers where Warnock subdivides to single pixels;
- ortho_cubes: a parallel projection (w = 1: the pseudo-depth is affine in eye depth there);
- scene_graph: a hierarchy of several objects overlapping in depth (object-order algorithms);
- near_plane: boxes cut by the near plane (clipped polygons, for the scan-line Z-buffer);
- ties/coplanar_decals (Warnock against OpenGL): coplanar triangles at one exact depth, where
  only single pixels decide, with the Z-buffer's tie rule.

The course's forms of the painter, the BSP tree (both traversals) and the Z-buffer
(``algorithms.SIMPLE``: pixel after pixel, piece after piece, the specification of the
vectorised stages) are judged the same way on the cycle, the crossing and the parallel
projection, against pyrender. VTK judges the two cheapest scenes only: the oracles agree with
each other on the suite (``geometry_3d``), and each algorithm's render is computed once per
oracle worker.

Known divergences (the course's warnings, measured): the painter without splitting on
cyclic_overlap and Watkins without crossing points on interpenetrating. A painter whose splitting
breaks, or Watkins whose crossings are lost, fails its complete case; one whose incomplete
variant stops being wrong where the course says it must fails the divergence.
"""
from __future__ import annotations

import functools

import numpy as np

from conformance import scene_renders, scenes
from conformance.judging import metrics
from conformance.judging.criteria import AtMost, Exact, KnownDivergence
from conformance.judging.measurement import Measurement
from conformance.registry import case
from reference_impl.visibility.algorithms import (
    ALGORITHM_ID,
    DEPTH_TIE,
    SIMPLE,
    VISIBILITY,
    compare_buffers,
    render_buffers,
)

COVERAGE, IDS, DEPTH = ("silhouette.mismatch_outside_edge", "ids.mismatch_unexplained",
                        "depth.max_rel")
# The thresholds of geometry_3d (same oracles, same scenes, same pixel rules): depth measured at
# most 1.5e-5 (pyrender) and 6.9e-5 (VTK) on the suite; a wrong visible surface differs by 1e-3
# and more.
DEPTH_MAX_REL = 1e-4

CHEAP = ("cyclic_overlap", "interpenetrating")
SCENES = {
    "painter": CHEAP + ("warnock_deep", "ortho_cubes", "scene_graph"),
    "bsp": CHEAP + ("warnock_deep", "ortho_cubes", "scene_graph"),
    "bsp_front_to_back": CHEAP + ("warnock_deep", "ortho_cubes", "scene_graph"),
    "warnock": CHEAP + ("warnock_deep", "ortho_cubes"),
    "watkins": CHEAP + ("warnock_deep", "ortho_cubes"),
    "scanline_zbuffer": CHEAP + ("warnock_deep", "ortho_cubes", "near_plane"),
}
ORACLE_SCENES = {"pyrender": None, "vtk": CHEAP}       # None: every scene of the algorithm
# The course's forms (algorithms.SIMPLE) against pyrender, on the scenes that make each step
# work (a cycle, a crossing, a parallel projection) and cost 0.03 to 0.7 s each: painter,
# BSP tree and Z-buffer pixel after pixel. (The pipeline's own stage is the vectorised form.)
SIMPLE_SCENES = CHEAP + ("ortho_cubes",)

# Against the Z-buffer, every algorithm but the scan-line Z-buffer may differ at exact depth
# ties only; the scan-line Z-buffer is the Z-buffer line by line (same spans, same strict test,
# first drawn wins), so not even a tie may differ.
ZBUFFER_EXACT = {"zbuffer.unexplained": Exact(0), "zbuffer.coverage": Exact(0),
                 "zbuffer.depth_differs": Exact(0)}

DESCRIPTIONS = {
    "painter": "HSR-02 painter's algorithm (Newell, Newell and Sancha: sort by farthest z, the "
               "five tests in the course's order, moves, splitting by the other's plane) in the "
               "pipeline's visibility stage, against the oracle and the Z-buffer.",
    "bsp": "HSR-03 BSP tree (partition planes, straddling polygons cut, renderBSP back to "
           "front from the eye) against the oracle and the Z-buffer.",
    "bsp_front_to_back": "HSR-03 BSP tree traversed front to back (near subtree first, each "
                         "pixel written once) against the oracle and the Z-buffer.",
    "warnock": "HSR-04 Warnock's area subdivision (empty, single, surrounding polygon in front, "
               "down to a pixel) against the oracle and the Z-buffer.",
    "watkins": "HSR-05 Watkins' scan line (spans per polygon, intervals cut at every end and "
               "crossing, the nearest segment in each) against the oracle and the Z-buffer.",
    "scanline_zbuffer": "HSR-06 scan-line Z-buffer (a depth buffer one line long) against the "
                        "oracle and, pixel for pixel, the Z-buffer.",
}


@functools.lru_cache(maxsize=64)
def algorithm_render(name: str, scene: str, simple: bool = False):
    """(RenderResult, DepthBuffers, seconds) of ``scene`` with the visibility stage ``name``
    (its course's form with ``simple``), computed once per process: the oracles' cases of one
    scene share it."""
    return render_buffers(scenes.scene(scene), (SIMPLE if simple else VISIBILITY)[name])


def buffer_differences(buffers, reference) -> dict:
    """The triangle buffer against the Z-buffer's (``compare_buffers``) as ``zbuffer.*``
    metrics, and ``zbuffer.depth_differs``: pixels where both show the same triangle at
    different depths.

    >>> from reference_impl.visibility.stage import DepthBuffers
    >>> a = DepthBuffers(np.array([[1.0, 2.0, np.inf]]), np.array([[0, 1, -1]]), None)
    >>> b = DepthBuffers(np.array([[1.0, 2.5, np.inf]]), np.array([[0, 1, -1]]), None)
    >>> buffer_differences(a, b)["zbuffer.depth_differs"]
    1
    """
    counts = {f"zbuffer.{key}": value for key, value in compare_buffers(buffers,
                                                                         reference).items()}
    same = (buffers.triangle == reference.triangle) & (buffers.triangle >= 0)
    counts["zbuffer.depth_differs"] = int((same & (buffers.depth != reference.depth)).sum())
    return counts


def measure_algorithm(oracle, algorithm: str, scene: str, simple: bool = False) -> Measurement:
    """The algorithm's render of ``scene`` (its course's form with ``simple``) against the
    oracle's (coverage, ids, depth) and its triangle buffer against the Z-buffer's, with the
    count of each divergence rule."""
    result, buffers, seconds = algorithm_render(algorithm, scene, simple)
    _, reference, zbuffer_seconds = algorithm_render("zbuffer", scene)
    theirs = scene_renders.oracle_render(oracle, scene)
    measured = metrics.silhouette(result.coverage, theirs.coverage, result.edges)
    measured.update(metrics.band_against_geometry(result.coverage, theirs.coverage, result.edges,
                                                  result.triangles))
    measured.update(metrics.ids(result.ids, theirs.ids, result.depth, theirs.depth,
                                result.edges))
    measured.update(metrics.depth(result.depth, theirs.depth, result.ids == theirs.ids))
    measured.update(buffer_differences(buffers, reference))
    rules = {"coverage: centre within 1/256 px of an edge": measured["silhouette.mismatch_on_edge"],
             "ids: centre within 1/256 px of an edge": measured["ids.mismatch_on_edge"],
             "ids: surfaces tie in depth within 1e-4": measured["ids.mismatch_depth_tie"],
             f"Z-buffer: exact depth tie (within {DEPTH_TIE:g})": measured["zbuffer.depth_tie"]}
    statistics = {key: value for key, value in getattr(buffers, "statistics", {}).items()
                  if isinstance(value, (int, float, list))}
    against = buffers.triangle != reference.triangle
    images = {"reference": result.color, "oracle": theirs.color,
              "difference": _difference(result, theirs),
              "triangles_differing_from_zbuffer": against}
    notes = (f"{algorithm} on {scene}: {measured['ids.mismatch']} id mismatches with the oracle "
             f"({measured['ids.mismatch_unexplained']} unexplained), "
             f"{measured['silhouette.mismatch']} coverage mismatches, depth max_rel "
             f"{measured['depth.max_rel']:.3g}; against the Z-buffer "
             f"{measured['zbuffer.mismatch']} pixels show another triangle "
             f"({measured['zbuffer.depth_tie']} exact ties, {measured['zbuffer.unexplained']} "
             f"unexplained); its time and the Z-buffer's are in the details")
    return Measurement(measured, rules=rules,
                       details={"seconds": round(seconds, 3),
                                "zbuffer_seconds": round(zbuffer_seconds, 3),
                                "statistics": statistics},
                       images=images, notes=notes)


def _difference(result, theirs) -> np.ndarray:
    """Grey where both see the same object, red/cyan where only one covers, yellow where the
    ids differ."""
    picture = np.zeros(result.depth.shape + (3,), np.float32)
    both = result.coverage & theirs.coverage
    picture[both] = 0.35
    picture[result.coverage & ~theirs.coverage] = (1.0, 0.2, 0.2)
    picture[~result.coverage & theirs.coverage] = (0.2, 0.9, 0.9)
    picture[both & (result.ids != theirs.ids)] = (1.0, 1.0, 0.0)
    return picture


for _algorithm, _scenes in SCENES.items():
    for _oracle, _only in ORACLE_SCENES.items():
        for _scene in _scenes:
            if _only is not None and _scene not in _only:
                continue
            _extra = ({"zbuffer.mismatch": Exact(0)} if _algorithm == "scanline_zbuffer"
                      else {})
            case(ALGORITHM_ID[_algorithm], scene=_scene, oracle=_oracle, metric=IDS,
                 criterion=Exact(0),
                 expect={COVERAGE: Exact(0), "silhouette.band_against_geometry": Exact(0),
                         DEPTH: AtMost(DEPTH_MAX_REL), **ZBUFFER_EXACT, **_extra},
                 name=f"{_algorithm}_{_scene}",
                 params={"algorithm": _algorithm, "scene": _scene},
                 description=DESCRIPTIONS[_algorithm])(measure_algorithm)

for _algorithm in SIMPLE:
    for _scene in SIMPLE_SCENES:
        # The Z-buffer's course form is the Z-buffer: not even a tie may differ from it.
        _extra = {"zbuffer.mismatch": Exact(0)} if _algorithm == "zbuffer" else {}
        case(ALGORITHM_ID[_algorithm], scene=_scene, oracle="pyrender", metric=IDS,
             criterion=Exact(0),
             expect={COVERAGE: Exact(0), "silhouette.band_against_geometry": Exact(0),
                     DEPTH: AtMost(DEPTH_MAX_REL), **ZBUFFER_EXACT, **_extra},
             name=f"{_algorithm}_simple_{_scene}",
             params={"algorithm": _algorithm, "scene": _scene, "simple": True},
             description=f"The course's form of {ALGORITHM_ID[_algorithm]} ({_algorithm}: "
                         f"pixel after pixel, the specification of the vectorised stage) "
                         f"against the oracle and the Z-buffer.")(measure_algorithm)


def _step_left_out(algorithm_id: str, variant: str, scene: str, pixels: int, reason: str,
                   seen: str, description: str):
    """``variant``, the algorithm without one of the course's steps, on the scene that needs it:
    a known divergence of exactly ``pixels`` against the Z-buffer (float64 on both sides), and
    the same pixels' ids against pyrender (``seen``), its coverage unchanged."""
    case(algorithm_id, scene=scene, oracle="pyrender", metric="zbuffer.unexplained",
         criterion=KnownDivergence(pixels, pixels, reason),
         expect={IDS: KnownDivergence(pixels, pixels, seen), COVERAGE: Exact(0)},
         name=f"{variant}_{scene}", params={"algorithm": variant, "scene": scene},
         description=description)(measure_algorithm)


# The painter without splitting on cyclic_overlap (measured): its three polygons
# form a cycle, so the order it settles on paints one of the three crossings the wrong way
# round: 180 pixels show the lower polygon where the Z-buffer shows the upper one. The count is
# the area of that crossing, in float64 on both sides, and no pixel of it is near a tie (the
# smallest depth gap there is 4.9e-2 relative): an exact band. Against pyrender the same 180
# pixels differ by object id (each polygon is its own node), the smallest gap 4.7e-2 (470 times
# the 1e-4 tie rule) and no centre within 1/256 px of an edge, so renderer rounding cannot move
# one of them into a rule: the same exact band.
_step_left_out("HSR-02", "painter_no_split", "cyclic_overlap", 180,
               "the painter without splitting cannot order a cyclic overlap: one crossing is "
               "painted the wrong way round (the course: cut one polygon by the other's plane)",
               "the same crossing, seen by the oracle",
               "The painter's algorithm with splitting disabled on three polygons in a cycle: the "
               "course's case for cutting a polygon by another's plane.")

# Watkins without the crossing points on interpenetrating (measured): along each scan
# line where the two triangles pass through each other, the interval between two span ends
# takes the segment nearest at its middle for its whole length, so the part beyond the crossing
# shows the wrong triangle: 4,276 pixels against the Z-buffer. The smallest depth gap there is
# 1.5e-3 relative (the pixel centres nearest the intersection line), far from the 1e-9 tie
# band, and against pyrender the same 4,276 pixels differ, the smallest gap 1.5e-3 (15 times
# the 1e-4 tie rule, pyrender's depth being within 1.5e-5) and no centre within 1/256 px of an
# edge: exact bands on both.
_step_left_out("HSR-05", "watkins_no_crossings", "interpenetrating", 4276,
               "Watkins without the crossing points: an interval between two span ends keeps "
               "one segment where two segments cross in depth (the course: add the intersection "
               "point to the scan line)", "the same intervals, seen by the oracle",
               "Watkins' scan line without the crossing points, on two triangles passing through "
               "each other: the course's case for them.")

# Warnock at exact ties (HSR-04): every fragment of ties/coplanar_decals is at depth 10 exactly
# (geometry_3d says why), so no polygon is ever strictly in front of a quadrant, and wherever
# the stamps, the wall and the decals overlap the subdivision goes down to single pixels of any
# row and column; there the course's last case takes the nearest polygon at the pixel's centre
# with the Z-buffer's rule, the first drawn winning a tie. OpenGL's GL_LESS gives a tie to the
# first drawn too (geometry_3d's tie case, 0 of 3,072 pixels apart), so every id, every pixel
# of coverage and every triangle of the Z-buffer's buffer must agree: exact.
TIES = "ties/coplanar_decals"
case("HSR-04", scene=TIES, oracle="opengl", metric=IDS, criterion=Exact(0),
     expect={COVERAGE: Exact(0), "silhouette.band_against_geometry": Exact(0),
             DEPTH: AtMost(DEPTH_MAX_REL), **ZBUFFER_EXACT, "zbuffer.mismatch": Exact(0)},
     name="warnock_tie_rule_coplanar_decals", params={"algorithm": "warnock", "scene": TIES},
     description="HSR-04 Warnock's area subdivision on coplanar triangles at one exact depth: "
                 "no quadrant has a polygon strictly in front, so single pixels decide, the "
                 "first drawn winning each tie as in the Z-buffer and OpenGL.")(measure_algorithm)
