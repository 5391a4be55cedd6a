"""Cases: HSR-08 ray casting against Mitsuba's ``ray_intersect`` and pyrender, scene by scene.

Two uses of the reference's ray casting (``reference_impl.visibility.raycast``) are judged:

- in the pipeline, in the Z-buffer's place (``render(scene, rasterize=raycast)``: one ray per
  pixel centre in screen space, the pixel grid as acceleration structure), against Mitsuba's
  rays at the pixel centres (``oracles.mitsuba_oracle``: its own sensor, its own BVH) on every
  suite scene it can express, and against pyrender's rasteriser (an independent oracle of the
  same visibility) on the scenes Mitsuba cannot express and a few more (PYRENDER_SCENES;
  measured on all of them once: 0 unexplained everywhere, depth 6.9e-5 at most);
- in world space (``camera_rays`` + ``nearest_hits`` through the BVH, the rays that the lighting,
  halo and antialiasing checks cast), against Mitsuba's rays through the same film positions, on
  three scenes with instancing, culling and an orthographic camera, at every other pixel centre
  of every other row (a quarter of the pixels: the BVH descent takes 0.7 s on scene_dag so,
  3 s at full size).

Thresholds (measured with Mitsuba 3.9.1 llvm_ad_rgb, pyrender 0.1.45 on OSMesa):

- ids: 0 unexplained mismatches (an explanation is the geometry_3d one: the centre within
  1/256 px of an edge, or two surfaces at the same depth within 1e-4). Measured: 0 on every
  scene against both; the only differences are on edges (pixel_ties: 53 against Mitsuba, 86
  against pyrender, the scene puts centres exactly on edges).
- coverage: 0 mismatches off an edge, and at every excused pixel that float64 geometry decides
  the ray casting's coverage must be the inclusive test's (a centre exactly on an edge is inside:
  Moller-Trumbore's ``u, v >= 0, u + v <= 1``), ``silhouette.band_against_inclusive`` = 0.
  The Z-buffer's top-left rule differs there by design: on pixel_ties the ray casting covers 60
  centres the Z-buffer leaves out, every one exactly on a silhouette edge (``zbuffer.*`` metrics,
  not judged: the Z-buffer is the reference's own, not an oracle).
- depth: as geometry_3d's per-oracle bounds, since the ray casting interpolates the same
  quantities as the Z-buffer (measured: the ray casting's depth equals the Z-buffer's to the
  bit where both see the same triangle): Mitsuba <= 1e-5 (worst 8.2e-6, lit_directional) with
  the error along the normal <= 1e-6 (worst 2.9e-7, open_box); pyrender <= 1e-4 (worst 6.9e-5,
  lit_specular, its 24-bit depth buffer).
- world-space rays against Mitsuba: the same ids rule and coverage band; depth (eye z of the
  float64 hit) <= 1e-5, Mitsuba's bound above (measured worst 5.0e-7 on the three scenes,
  which have no grazing incidence). The course's form of the search (``nearest_hits_simple``,
  every ray against every triangle with the one-ray Moller-Trumbore test) is judged the same
  way on two small scenes (measured: 0 mismatches, depth 1.2e-6 on cube, 1.8e-7 on
  interpenetrating).
"""
from __future__ import annotations

import functools

import numpy as np

from conformance import scene_renders, scenes
from conformance.judging import metrics
from conformance.judging.compare import depth_along_normal
from conformance.judging.criteria import AtMost, Exact
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import DEPTH_EXTRA, DEPTH_MAX_REL
from conformance.registry import case
from reference_impl.framebuffer import RenderResult
from reference_impl.geometry.polygon import distance_to_segments
from reference_impl.pipeline import camera_matrices, render
from reference_impl.visibility.raycast import nearest_hits, nearest_hits_simple, raycast

RAYCAST_ORACLES = ("mitsuba", "pyrender")
# pyrender judges the scenes Mitsuba cannot express (the oblique cameras) and a few where the
# two oracles' conventions differ most (exact pixel ties, culling through an opening, surfaces
# crossing, cyclic overlap, a DAG, grazing depth): the ray casting render is made again in each
# oracle's worker, and on every scene it would add 6 s to the run for no pixel that Mitsuba
# does not already judge.
PYRENDER_SCENES = ("oblique_cavalier", "oblique_cube", "pixel_ties", "open_box",
                   "interpenetrating", "cyclic_overlap", "scene_dag", "lit_specular")
IDS, COVERAGE, BAND, DEPTH = ("ids.mismatch_unexplained", "silhouette.mismatch_outside_edge",
                              "silhouette.band_against_inclusive", "depth.max_rel")
# Scenes of the world-space rays (module docstring) and the stride of their sample grid.
WORLD_SCENES = ("scene_dag", "open_box", "ortho_cubes")
WORLD_STRIDE = 2
WORLD_DEPTH_MAX_REL = 1e-5      # Mitsuba's float32 hits (measured 5.0e-7 on WORLD_SCENES)
# The course's form of the search (nearest_hits_simple: every ray against every triangle, one
# Moller-Trumbore test at a time, in Python) on two small scenes, a ray at every fourth pixel
# centre of every fourth row: 4,800 and 4,096 rays, a few seconds each.
HIT_SEARCHES = {"bvh": nearest_hits, "course": nearest_hits_simple}
COURSE_FORM_SCENES = ("cube", "interpenetrating")
COURSE_FORM_STRIDE = 4


@functools.lru_cache(maxsize=4)
def raycast_render(name: str) -> RenderResult:
    """The reference pipeline with ray casting in the Z-buffer's place (cached per process)."""
    return render(scenes.scene(name), rasterize=raycast)


def coverage_inclusive(points: np.ndarray, triangles: np.ndarray):
    """Whether each point (x, y) lies in one of the screen triangles, edges included, decided
    exactly (``conformance.judging.metrics``' rational edge functions); ``(covered, decided)``: a
    point within GEOMETRY_UNDECIDED_PX of an edge but not on it is undecided.

    >>> tri = np.array([[[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]])
    >>> coverage_inclusive(np.array([[1.0, 1.0], [2.0, 2.0], [2.5, 2.5]]), tri)
    (array([ True,  True, False]), array([ True,  True,  True]))
    """
    points = np.asarray(points, np.float64).reshape(-1, 2)
    covered, decided = np.zeros(len(points), bool), np.ones(len(points), bool)
    if triangles is None or len(triangles) == 0:
        return covered, decided
    low, high = triangles.min(axis=1), triangles.max(axis=1)
    for i, point in enumerate(points):
        for t in np.flatnonzero(np.all((low <= point) & (point <= high), axis=1)):
            (ax, ay), (bx, by), (cx, cy) = triangles[t].tolist()
            if (bx - ax) * (cy - ay) == (by - ay) * (cx - ax):
                continue                        # degenerate: no area, no coverage
            sides, distances, _ = metrics.edge_sides(point, triangles[t])
            if any(0 < d <= metrics.GEOMETRY_UNDECIDED_PX for s, d in zip(sides, distances)
                   if s != 0):
                decided[i] = False
            if all(s >= 0 for s in sides):
                covered[i] = True
    return covered, decided


def band_against_inclusive(ours: RenderResult, theirs_coverage: np.ndarray) -> dict[str, int]:
    """The coverage mismatches that the edge band excuses, checked against the inclusive test:
    where the geometry decides, the ray casting must cover exactly the centres it says."""
    on_edge, rows, cols = metrics.near_edges(ours.coverage != theirs_coverage, ours.edges)
    rows, cols = rows[on_edge], cols[on_edge]
    assert ours.triangles is not None, "the reference's renders keep their triangles"
    covered, decided = coverage_inclusive(np.stack([cols + 0.5, rows + 0.5], axis=1),
                                          ours.triangles)
    wrong = decided & (covered != ours.coverage[rows, cols])
    return {"silhouette.band_checked": int(decided.sum()), BAND: int(wrong.sum()),
            "silhouette.band_undecided": int((~decided).sum())}


def measure_raycast(oracle, scene: str) -> Measurement:
    """The ray casting render of ``scene`` against the oracle's: coverage, ids, depth; and, as
    details, against the reference's own Z-buffer."""
    ours, theirs = raycast_render(scene), scene_renders.oracle_render(oracle, scene)
    measured = metrics.silhouette(ours.coverage, theirs.coverage, ours.edges)
    measured.update(band_against_inclusive(ours, theirs.coverage))
    measured.update(metrics.ids(ours.ids, theirs.ids, ours.depth, theirs.depth, ours.edges))
    measured.update(metrics.depth(ours.depth, theirs.depth, ours.ids == theirs.ids))
    if oracle.name in DEPTH_EXTRA:
        measured["depth.max_rel_along_normal"] = depth_along_normal(scenes.scene(scene), ours,
                                                                    theirs)
    zbuffer = scene_renders.reference_render(scene)
    versus = metrics.silhouette(ours.coverage, zbuffer.coverage, ours.edges)
    versus.update(metrics.ids(ours.ids, zbuffer.ids, ours.depth, zbuffer.depth, ours.edges))
    versus.update(metrics.depth(ours.depth, zbuffer.depth, ours.ids == zbuffer.ids))
    measured.update({f"zbuffer.{key}": value for key, value in versus.items()})
    rules: dict[str, float] = {
        "coverage: centre within 1/256 px of an edge": measured["silhouette.mismatch_on_edge"],
        "ids: centre within 1/256 px of an edge": measured["ids.mismatch_on_edge"],
        "ids: surfaces tie in depth within 1e-4": measured["ids.mismatch_depth_tie"]}
    differ = (ours.ids != theirs.ids)
    notes = (f"{measured['silhouette.mismatch']} coverage mismatches "
             f"({measured['silhouette.mismatch_on_edge']} on an edge), "
             f"{measured['ids.mismatch']} id mismatches, depth max_rel "
             f"{measured['depth.max_rel']:.3g}; against the Z-buffer: "
             f"{versus['silhouette.mismatch']} coverage and {versus['ids.mismatch']} id "
             f"mismatches, depth max_rel {versus['depth.max_rel']:.3g}")
    return Measurement(measured, rules=rules, notes=notes,
                       images={"ray_casting": ours.color, "oracle": theirs.color,
                               "ids_differ": differ})


def measure_world_rays(oracle, scene: str, search: str = "bvh",
                       stride: int = WORLD_STRIDE) -> Measurement:
    """World-space ray casting (``camera_rays`` + the nearest hits, back faces culled, found by
    the BVH's ``nearest_hits`` or, ``search="course"``, by ``nearest_hits_simple``) against the
    oracle's rays through the same film positions (every ``stride``-th pixel centre of every
    ``stride``-th row): coverage and ids (explained on an edge of the reference's projected
    edges, or by a depth tie) and eye depth."""
    from conformance.judging.mitsuba_checks import reference_hits
    world = scenes.scene(scene)
    rows, cols = np.mgrid[0:world.height:stride, 0:world.width:stride]
    positions = np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5], axis=1).astype(np.float64)
    ours = reference_hits(world, positions, HIT_SEARCHES[search])
    theirs = oracle.trace(world, positions)
    camera_from_world, _ = camera_matrices(world.camera, world.width, world.height)
    depth = np.full(len(positions), np.inf)
    hit = ours.ids >= 0
    depth[hit] = -(ours.points[hit] @ camera_from_world[:3, :3].T + camera_from_world[:3, 3])[:, 2]
    cover_differ = (ours.ids >= 0) != (theirs.ids >= 0)
    both = (ours.ids >= 0) & (theirs.ids >= 0)
    ids_differ = both & (ours.ids != theirs.ids)
    near = np.zeros(len(positions), bool)           # on an edge: asked of the mismatches only
    differ = np.flatnonzero(cover_differ | ids_differ)
    edges = scene_renders.reference_render(scene).edges
    assert edges is not None, "the reference's renders keep their edges"
    near[differ] = distance_to_segments(positions[differ], edges[:, 0],
                                        edges[:, 1]) <= metrics.EDGE_EPSILON_PX
    with np.errstate(invalid="ignore"):
        tie = np.abs(depth - theirs.depth) <= 1e-4 * depth
    same = both & (ours.ids == theirs.ids)
    error = np.abs(depth[same] - theirs.depth[same]) / depth[same]
    measured = {"rays": len(positions), "rays.hit": int(hit.sum()),
                "silhouette.mismatch": int(cover_differ.sum()),
                "silhouette.mismatch_outside_edge": int((cover_differ & ~near).sum()),
                "ids.mismatch": int(ids_differ.sum()),
                "ids.mismatch_unexplained": int((ids_differ & ~near & ~tie).sum()),
                "depth.pixels": int(same.sum()),
                "depth.max_rel": float(error.max()) if len(error) else float("nan")}
    rules: dict[str, float] = {
        "coverage: centre within 1/256 px of an edge": int((cover_differ & near).sum()),
        "ids: centre within 1/256 px of an edge or a depth tie":
            int((ids_differ & (near | tie)).sum())}
    return Measurement(measured, rules=rules, details={"stride": stride, "search": search},
                       notes=f"{len(positions)} rays, {measured['silhouette.mismatch']} coverage "
                             f"and {measured['ids.mismatch']} id mismatches, depth max_rel "
                             f"{measured['depth.max_rel']:.3g}")


for _oracle in RAYCAST_ORACLES:
    for _scene in (scenes.suite() if _oracle == "mitsuba" else PYRENDER_SCENES):
        case("HSR-08", scene=_scene, oracle=_oracle, metric=IDS, criterion=Exact(0),
             expect={COVERAGE: Exact(0), BAND: Exact(0),
                     DEPTH: AtMost(DEPTH_MAX_REL[_oracle]), **DEPTH_EXTRA.get(_oracle, {})},
             name=f"visibility_{_scene}", params={"scene": _scene},
             description="Ray casting in the Z-buffer's place (one ray per pixel centre, the "
                         "nearest hit): the same object seen at each pixel, coverage with "
                         "inclusive edges, and depth.")(measure_raycast)

for _scene in WORLD_SCENES:
    case("HSR-08", scene=_scene, oracle="mitsuba", metric=IDS, criterion=Exact(0),
         expect={COVERAGE: Exact(0), DEPTH: AtMost(WORLD_DEPTH_MAX_REL)},
         name=f"world_rays_{_scene}", params={"scene": _scene},
         description="World-space rays from the eye through film positions, nearest front "
                     "face through the BVH, against Mitsuba's rays through the same "
                     "positions.")(measure_world_rays)

for _scene in COURSE_FORM_SCENES:
    case("HSR-08", scene=_scene, oracle="mitsuba", metric=IDS, criterion=Exact(0),
         expect={COVERAGE: Exact(0), DEPTH: AtMost(WORLD_DEPTH_MAX_REL)},
         name=f"world_rays_course_form_{_scene}",
         params={"scene": _scene, "search": "course", "stride": COURSE_FORM_STRIDE},
         description="The course's ray casting (every ray against every triangle, "
                     "Moller-Trumbore one test at a time) from the eye through film positions, "
                     "against Mitsuba's rays through the same positions.")(measure_world_rays)
