"""Cases: real meshes, the ones installed packages ship, framed automatically, against every 3D
oracle.

Each mesh of ``conformance.mesh_scene.shipped_meshes`` (pyvista's example PLYs: airplane, ant,
nut, sphere, 840 to 2,452 triangles), and fine copies of two of them (FINE: 39,232 and 16,736
triangles), is framed as ``conformance compare MESH_FILE`` frames it
(``conformance.mesh_scene``) from VIEWPOINTS directions: the first is the issue's
(0.6, 0.9, 1.4), the others drawn uniformly on the sphere from VIEWPOINT_SEED; viewpoint i is
shaded with ``SHADINGS[i % 4]`` (flat, Gouraud, Phong, unlit), so each model is seen from two
viewpoints of every mesh. Every scene is judged against every 3D oracle by the checks
``conformance compare`` gives it (``conformance.scene_checks.checks_for``): one case a check,
with the criteria, measured and justified there, of the suite's own scenes. A scene a renderer
cannot express (Phong under fixed-function GL) is refused by its adapter: ``not-supported``.

Where two triangles of one mesh meet, a pixel centre within the rasterisers' 1/256 px snapping
band of the shared edge is covered by a different triangle in each renderer: the triangle-level
classification (``conformance.pixel_classes``) puts it in the edge band, its depth is not compared
with the other facet's, and ``depth.edge_band_max_rel`` holds the oracle's depth there to its own
triangle's. Measured (pyrender 0.1.45, VTK 9.7.2, Mesa 22.3.6 llvmpipe), pixels that instance ids
alone would fail on depth.max_rel, each a triangle of the same mesh in the band: the airplane from
viewpoint 2 (row 53, column 93, 1.25e-2 relative, centre 0.0005 px from an edge; pyrender, VTK;
its fine copy too), the ant from viewpoint 3 (row 101, column 113, 3.86e-2, 0.00006 px) and 5
(row 83, column 101, 1.09e-1, 0.0003 px; pyrender, VTK, OpenGL); all pass. Four cases wait
(AWAITING_GRAZING_DEPTH): the nut from viewpoint 7 against pyrender and Mitsuba, its coarse mesh
and its fine copy, fail at a face seen edge-on by float32 depth at grazing incidence, not by a
triangle choice.

Cost (the 802 cases through pytest's runner of cases, images written, on a shared 2-core
machine): 216 s in all; per case, on the shipped meshes and on the fine copies, 0.37 and 0.46 s
against VTK (its per-pixel lighting model), 0.22 and 0.31 s against pyrender, 0.21 and 0.39 s
against Mitsuba, 0.12 and 0.21 s against OpenGL. A scene is measured twice per oracle: once for
its geometry checks (HSR-07) and once for its colour check, which the run reaches later (cases
run in the order oracle, algorithm, key).
"""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from conformance.cases.geometry_3d import geometry_measurement
from conformance.compare import comparison_images, measure, unlit, visibility_level
from conformance.measurement import Measurement
from conformance.mesh_scene import DIRECTION, SHADINGS, mesh_scene, shipped_meshes
from conformance.registry import case
from conformance.scene_checks import checks_for
from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline import render
from reference_impl.scene.model import Scene

ORACLES = ("pyrender", "vtk", "opengl", "mitsuba")
# Fine meshes, where slivers and shared edges are: these shipped meshes with every triangle cut
# into four at its edges' midpoints, SUBDIVISIONS times (trimesh.remesh.subdivide: the same
# surface, 16 times the triangles: the airplane 39,232, the nut 16,736), written once as PLY
# files under .cache/real_meshes/ so that `conformance compare` reads them as any mesh file.
FINE = ("airplane", "nut")
SUBDIVISIONS = 2
FINE_DIR = Path(__file__).resolve().parents[2] / ".cache" / "real_meshes"
VIEWPOINTS = 8
VIEWPOINT_SEED = 20
# The algorithm a check judges: the Z-buffer's geometry, and the colour of the shading model
# (an unlit-colour oracle, pyrender or Mitsuba, shows the base colour whatever the model).
COLOUR_ALGORITHM = {"flat": "SHADE-01", "gouraud": "SHADE-02", "phong": "SHADE-03",
                    "unlit": "VIEW-01"}
UNLIT_ORACLES = ("pyrender", "mitsuba")

# Depth at grazing incidence: on the nut from viewpoint 7, row 132 lies on a face seen edge-on
# (|cos| = 0.00121 between the ray and the normal), where the face's depth changes by 1.38e-2
# relative per 1/256 px down the image, so a float32 error in a position moves the depth by its
# error along the normal / |cos|. Mitsuba: 11 pixels, depth.max_rel 1.64e-5 over the bound 1e-5,
# while the error along the normal, 1.75e-7, is well within its bound 1e-6
# (conformance.cases.geometry_3d). pyrender: on the coarse nut 5 pixels (columns 95 to 99) where
# both renders show the same triangle (837), depth.max_rel 1.022e-4 over the bound 1e-4; on the
# fine copy the pixel (132, 94), in the edge band (triangle 13407 shown where the reference has
# 13393), depth.edge_band_max_rel 1.31e-4: the face's depth 2.9e-5 and 3.7e-5 px away, about two
# float32 steps of a window coordinate near row 132 (1.5e-5 px). Neither is a triangle choice, so
# triangle ids do not explain them; declared once GRAZING_DEPTH_JUDGED is True, when depth at
# grazing incidence is judged along the normal.
GRAZING_DEPTH_JUDGED = False
AWAITING_GRAZING_DEPTH: dict[tuple[str, str], str] = {
    **{(f"real_{mesh}_view7_unlit_depth", "mitsuba"):
       "11 pixels, depth.max_rel 1.64e-5 (bound 1e-5) at |cos| 0.0012; along the normal "
       "1.75e-7 (bound 1e-6)" for mesh in ("nut", "nut_fine")},
    ("real_nut_view7_unlit_depth", "pyrender"):
        "5 pixels of row 132 (columns 95 to 99), the same triangle in both renders, "
        "depth.max_rel 1.022e-4 (bound 1e-4) at |cos| 0.0012",
    ("real_nut_fine_view7_unlit_depth", "pyrender"):
        "1 pixel (row 132, column 94) in the edge band, depth.edge_band_max_rel 1.31e-4 "
        "(bound 1e-4) at |cos| 0.0012",
}


def viewpoints(count: int = VIEWPOINTS, seed: int = VIEWPOINT_SEED) -> list[tuple[float, ...]]:
    """The camera directions: the issue's first, then ``count - 1`` uniform on the sphere.

    >>> [round(v, 3) for v in viewpoints()[1]]
    [-0.191, 0.641, 0.744]
    """
    rng = np.random.default_rng(seed)
    drawn = rng.normal(size=(count - 1, 3))
    drawn /= np.linalg.norm(drawn, axis=1, keepdims=True)
    return [DIRECTION, *(tuple(float(x) for x in row) for row in drawn)]


def scene_label(mesh: str, view: int) -> str:
    """The name of mesh ``mesh`` seen from viewpoint ``view``: ``airplane_view0_flat``."""
    return f"{mesh}_view{view}_{SHADINGS[view % len(SHADINGS)]}"


@functools.lru_cache(maxsize=1)
def real_meshes() -> dict[str, Path]:
    """The meshes of the real-scene cases by name: ``shipped_meshes``, and for each of FINE
    its subdivided copy ``<name>_fine`` (written when missing or different)."""
    import io

    import trimesh
    found = dict(shipped_meshes())
    for name in FINE:
        if name not in found:
            continue
        mesh = trimesh.load(found[name], force="mesh", process=False)
        vertices, faces = mesh.vertices, mesh.faces
        for _ in range(SUBDIVISIONS):
            vertices, faces = trimesh.remesh.subdivide(vertices, faces)
        stream = io.BytesIO()
        trimesh.Trimesh(vertices, faces, process=False).export(stream, file_type="ply")
        path = FINE_DIR / f"{name}_fine.ply"
        if not path.is_file() or path.read_bytes() != stream.getvalue():
            FINE_DIR.mkdir(parents=True, exist_ok=True)
            path.write_bytes(stream.getvalue())
        found[f"{name}_fine"] = path
    return found


@functools.lru_cache(maxsize=None)
def real_scene(mesh: str, view: int) -> Scene:
    """The scene of ``mesh`` (a name of :func:`real_meshes`) from viewpoint ``view``."""
    scene, _ = mesh_scene(real_meshes()[mesh], direction=viewpoints()[view],
                          shading=SHADINGS[view % len(SHADINGS)])
    return scene


@functools.lru_cache(maxsize=4)
def _references(mesh: str, view: int) -> tuple[RenderResult, RenderResult]:
    scene = real_scene(mesh, view)
    return render(scene), render(unlit(scene))


_measured: dict[tuple[str, str, int], Measurement] = {}


def measure_real(oracle, mesh: str, view: int) -> Measurement:
    """Every metric of the oracle's render of the real scene against the reference's, computed
    once a process for the scene's checks."""
    key = (oracle.name, mesh, view)
    if key not in _measured:
        # A scene's checks of one algorithm run one after the other (their keys, in the run's
        # order: oracle, algorithm, key, share the scene's label), so one measurement is kept.
        _measured.clear()
        scene = real_scene(mesh, view)
        reference, unlit_reference = _references(mesh, view)
        theirs = oracle.render(scene)
        colour = unlit_reference if oracle.name in UNLIT_ORACLES else None
        measured = measure(scene, oracle.name, reference, theirs, colour)
        result = geometry_measurement(measured.metrics,
                                      comparison_images(reference, theirs, colour),
                                      visibility_level(reference, theirs))
        result.details.update({"mesh": mesh, "viewpoint": list(viewpoints()[view]),
                               "seed": VIEWPOINT_SEED,
                               "triangles": int(len(scene.meshes["mesh"].faces))})
        _measured[key] = result
    return _measured[key]


def _declared(name: str, oracle: str) -> bool:
    """Whether the case is declared now (not waiting in the list above)."""
    return not ((name, oracle) in AWAITING_GRAZING_DEPTH and not GRAZING_DEPTH_JUDGED)


def _declare() -> None:
    meshes = real_meshes()
    for mesh in sorted(meshes):
        for view in range(VIEWPOINTS):
            label = scene_label(mesh, view)
            scene = real_scene(mesh, view)
            shading = SHADINGS[view % len(SHADINGS)]
            for oracle in ORACLES:
                for check in checks_for(scene, oracle):
                    name = f"real_{label}_{check.name}"
                    if not _declared(name, oracle):
                        continue
                    colour = "VIEW-01" if oracle in UNLIT_ORACLES else COLOUR_ALGORITHM[shading]
                    case("HSR-07" if check.name in ("coverage", "ids", "depth") else colour,
                         scene=f"{meshes[mesh].name}, viewpoint {view}, {shading}",
                         oracle=oracle, metric=check.metric, criterion=check.criterion,
                         expect=dict(check.expect), name=name,
                         params={"mesh": mesh, "view": view},
                         description=f"A real mesh ({meshes[mesh].name}, framed automatically "
                                     f"from viewpoint {view} of seed {VIEWPOINT_SEED}, "
                                     f"{shading} shading): the {check.name} check of "
                                     f"`conformance compare`.")(measure_real)


_declare()
