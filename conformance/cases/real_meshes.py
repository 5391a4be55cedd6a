"""Cases: real meshes, the ones installed packages ship, framed automatically, against every 3D
oracle.

Each mesh of ``conformance.mesh_scene.shipped_meshes`` (pyvista's example PLYs: airplane, ant,
nut, sphere, 840 to 2,452 triangles), and fine copies of two of them (FINE: 39,232 and 16,736
triangles), is framed as ``conformance compare MESH_FILE`` frames it
(``conformance.mesh_scene``) from VIEWPOINTS directions (FINE_VIEWPOINTS for the fine copies):
the first is the issue's (0.6, 0.9, 1.4), the others drawn uniformly on the sphere from
VIEWPOINT_SEED; viewpoint i is shaded with ``SHADINGS[i % 4]`` (flat, Gouraud, Phong, unlit), so
each model is seen from two viewpoints of every shipped mesh. Every scene is judged against every
3D oracle by the checks ``conformance compare`` gives it
(``conformance.judging.scene_checks.checks_for``), with the criteria, measured and justified there,
of the suite's own scenes, in two cases (:func:`case_checks`): ``geometry`` (HSR-07: coverage, ids,
depth) and ``colour`` (the shading model's ID, VIEW-01 for an oracle that draws base colours), each
failing where any of its checks fails. A scene a renderer cannot express (Phong under fixed-function
GL) is refused by its adapter: ``not-supported``.

Where two triangles of one mesh meet, a pixel centre within the rasterisers' 1/256 px snapping
band of the shared edge is covered by a different triangle in each renderer: the triangle-level
classification (``conformance.judging.pixel_classes``) puts it in the edge band, its depth is not
compared with the other facet's, and ``depth.edge_band_max_rel`` holds the oracle's depth there to
its own triangle's. Measured (pyrender 0.1.45, VTK 9.7.2, Mesa 22.3.6 llvmpipe), pixels that
instance ids alone would fail on depth.max_rel, each a triangle of the same mesh in the band: the
airplane from viewpoint 2 (row 53, column 93, 1.25e-2 relative, centre 0.0005 px from an edge;
pyrender, VTK; its fine copy too, from a viewpoint past FINE_VIEWPOINTS), the ant from viewpoint 3
(row 101, column 113, 3.86e-2, 0.00006 px) and 5 (row 83, column 101, 1.09e-1, 0.0003 px; pyrender,
VTK, OpenGL); all pass. Two cases wait (AWAITING_GRAZING_DEPTH): the nut's geometry from viewpoint 7
against pyrender and Mitsuba fails at a face seen edge-on, by float32 depth at grazing
incidence, not by a triangle choice.

Cost: each scene is rendered once per oracle and process for its two cases (under pytest-xdist
they share a group), and the comparison's images are made only when written. Measured on the
shared 2-core machine, ``pytest tests/conformance/test_cases.py -k real -n 2 --dist loadgroup``
(286 cases): 54 CPU-seconds (user + sys), of which about 21 the same command spends selecting 8
cases (collecting the suite, starting the oracles); a scene against one oracle costs about
0.22 s of CPU on a shipped mesh and 0.34 s on a fine copy, most of it the oracle's render.
Every process that declares the cases (each worker, each run's subprocess) imports this module,
so declaring reads no mesh file and imports no trimesh (:func:`declared_scene`); the fine
copies are checked against their keys, or made, when a real scene is first read
(docs/measurements.md, The test run's cost).
"""
from __future__ import annotations

import functools
import hashlib
import json
import tomllib
from pathlib import Path

import numpy as np

from conformance.cases.geometry_3d import geometry_measurement
from conformance.judging.compare import comparison_images, measure, unlit, visibility_level
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import (
    Check,
    checks_for,
    joined,
    may_have_measured_divergence,
)
from conformance.mesh_scene import (
    DIRECTION,
    SHADINGS,
    framed_scene_toml,
    mesh_scene,
    shipped_meshes,
)
from conformance.recording.render_timing import timed
from conformance.registry import case
from reference_impl.pipeline import render
from reference_impl.scene.loader import parse_scene
from reference_impl.scene.model import Scene

ORACLES = ("pyrender", "vtk", "opengl", "mitsuba")
# Fine meshes, where slivers and shared edges are: these shipped meshes with every triangle cut
# into four at its edges' midpoints, SUBDIVISIONS times (trimesh.remesh.subdivide: the same
# surface, 16 times the triangles: the airplane 39,232, the nut 16,736), written once as PLY
# files under .cache/real_meshes/ so that `conformance compare` reads them as any mesh file, each
# beside a key file that says what it was made from (fine_mesh).
FINE = ("airplane", "nut")
SUBDIVISIONS = 2
FINE_DIR = Path(__file__).resolve().parents[2] / ".cache" / "real_meshes"
VIEWPOINTS = 8
# The fine copies from the first two viewpoints (flat and Gouraud shading: VTK's predicted
# divergence at 17k and 39k triangles): a scene of theirs costs about 1.5 times a coarse one's
# against an oracle (0.34 s against 0.22 s of CPU, measured), and the coarse meshes keep all
# eight viewpoints against every oracle.
FINE_VIEWPOINTS = 2
VIEWPOINT_SEED = 20
# The checks of conformance compare that the geometry case joins (the rest: the colour case).
GEOMETRY = ("coverage", "ids", "depth")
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
# (conformance.cases.geometry_3d). pyrender: 5 pixels (columns 95 to 99) where both renders show
# the same triangle (837), depth.max_rel 1.022e-4 over the bound 1e-4: the face's depth 2.9e-5 px
# away, about two float32 steps of a window coordinate near row 132 (1.5e-5 px); the fine copy
# from that viewpoint (past FINE_VIEWPOINTS) shows it at one pixel of the edge band, (132, 94),
# depth.edge_band_max_rel 1.31e-4. Neither is a triangle choice, so triangle ids do not explain
# them; declared once GRAZING_DEPTH_JUDGED is True, when depth at grazing incidence is judged
# along the normal. Each waits with the scene's other geometry checks (one case judges them).
GRAZING_DEPTH_JUDGED = False
AWAITING_GRAZING_DEPTH: dict[tuple[str, str], str] = {
    ("real_nut_view7_unlit_geometry", "mitsuba"):
        "11 pixels, depth.max_rel 1.64e-5 (bound 1e-5) at |cos| 0.0012; along the normal "
        "1.75e-7 (bound 1e-6)",
    ("real_nut_view7_unlit_geometry", "pyrender"):
        "5 pixels of row 132 (columns 95 to 99), the same triangle in both renders, "
        "depth.max_rel 1.022e-4 (bound 1e-4) at |cos| 0.0012",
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


def case_scene(mesh: str, view: int) -> str:
    """The ``scene`` of the cases of ``mesh`` from viewpoint ``view``: its file's name, the
    viewpoint and the shading.

    >>> case_scene("sphere", 1)
    'sphere.ply, viewpoint 1, gouraud'
    """
    return f"{mesh_paths()[mesh].name}, viewpoint {view}, {SHADINGS[view % len(SHADINGS)]}"


def scene_label(mesh: str, view: int) -> str:
    """The name of mesh ``mesh`` seen from viewpoint ``view``: ``airplane_view0_flat``."""
    return f"{mesh}_view{view}_{SHADINGS[view % len(SHADINGS)]}"


@functools.lru_cache(maxsize=1)
def mesh_paths() -> dict[str, Path]:
    """The mesh files of the real-scene cases by name, as :func:`real_meshes` gives them but
    with the fine copies not made: what the cases are declared from.

    >>> sorted(mesh_paths())
    ['airplane', 'airplane_fine', 'ant', 'nut', 'nut_fine', 'sphere']
    """
    found = dict(shipped_meshes())
    for name in FINE:
        if name in found:
            found[f"{name}_fine"] = FINE_DIR / f"{name}_fine.ply"
    return found


@functools.lru_cache(maxsize=1)
def real_meshes() -> dict[str, Path]:
    """The meshes of the real-scene cases by name: ``shipped_meshes``, and for each of FINE
    its subdivided copy ``<name>_fine`` (:func:`fine_mesh`: written when missing or different).

    >>> real_meshes()["nut_fine"].name
    'nut_fine.ply'
    """
    found = dict(mesh_paths())
    for name in FINE:
        if name in found:
            found[f"{name}_fine"] = fine_mesh(found[name], FINE_DIR)
    return found


def fine_mesh(source: Path, folder: Path) -> Path:
    """The fine copy of the mesh file ``source`` in ``folder`` (``<stem>_fine.ply``), made with
    trimesh only when its key file (``<stem>_fine.key``) is missing or names another source,
    SUBDIVISIONS, trimesh or numpy, or another PLY than the one there.

    The key holds the SHA-256 of the source's bytes and of the PLY written, SUBDIVISIONS, and
    the versions of trimesh and numpy (read from their metadata, neither imported), whose
    subdivision and export make the PLY: a process whose key matches reads the source's bytes
    and the PLY's, nothing through trimesh. A damaged, truncated or edited PLY no longer matches
    its key's digest and is made again; each file is written whole (``write_bytes_atomically``)
    and the key after the PLY, so that a process killed between the two leaves a key that does
    not match.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     made = fine_mesh(shipped_meshes()["sphere"], Path(folder))
    ...     sorted(p.name for p in Path(folder).iterdir())
    ['sphere_fine.key', 'sphere_fine.ply']
    """
    from conformance.recording.healing import write_bytes_atomically
    path = folder / f"{source.stem}_fine.ply"
    key_path = path.with_suffix(".key")
    key = _fine_key(source, path)
    try:
        if key is not None and json.loads(key_path.read_text(encoding="utf-8")) == key:
            return path
    except (OSError, ValueError):
        pass                                # a missing or damaged key: the copy is made again
    data = _subdivided_ply(source)
    folder.mkdir(parents=True, exist_ok=True)
    write_bytes_atomically(data, path)
    made = _fine_key(source, path)
    write_bytes_atomically(json.dumps(made, sort_keys=True).encode("utf-8"), key_path)
    return path


def _fine_key(source: Path, path: Path) -> dict | None:
    """What the fine copy ``path`` of ``source`` is made from, and its own digest; None when
    either file cannot be read."""
    from importlib.metadata import version
    try:
        return {"source_sha256": hashlib.sha256(source.read_bytes()).hexdigest(),
                "ply_sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
                "subdivisions": SUBDIVISIONS, "trimesh": version("trimesh"),
                "numpy": version("numpy")}
    except OSError:
        return None


def _subdivided_ply(source: Path) -> bytes:
    """The PLY bytes of ``source`` subdivided SUBDIVISIONS times by trimesh."""
    import io

    import trimesh
    mesh = trimesh.load(source, force="mesh", process=False)
    vertices, faces = mesh.vertices, mesh.faces
    for _ in range(SUBDIVISIONS):
        vertices, faces = trimesh.remesh.subdivide(vertices, faces)
    stream = io.BytesIO()
    trimesh.Trimesh(vertices, faces, process=False).export(stream, file_type="ply")
    return stream.getvalue()


@functools.lru_cache(maxsize=None)
def real_scene(mesh: str, view: int) -> Scene:
    """The scene of ``mesh`` (a name of :func:`real_meshes`) from viewpoint ``view``."""
    scene, _ = mesh_scene(real_meshes()[mesh], direction=viewpoints()[view],
                          shading=SHADINGS[view % len(SHADINGS)])
    return scene


# A triangle in the place of the mesh's file in declared_scene: any mesh would do.
STAND_IN_MESH = {"primitive": "triangles", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}


def declared_scene(mesh: str, view: int) -> Scene:
    """A scene that gets the checks :func:`real_scene` gets, made without reading the mesh.

    ``checks_for`` reads the materials, lights, kind of camera and graph of a scene, which the
    framing's TOML writes whatever the mesh (``conformance.mesh_scene.framed_scene_toml``), and
    the VTK divergence measured on a suite scene of the same content, which compares the camera
    and meshes too: this scene has the real one's TOML but for a unit box's framing and a
    triangle in place of the mesh. Where no measured suite scene shares what the two scenes
    share (``may_have_measured_divergence``), neither has a measured divergence, and their
    checks are equal; else the real scene is read. So declaring the cases imports no trimesh
    and reads no mesh file (the fine copies are made when first measured).

    >>> [c.name for c in case_checks(declared_scene("airplane_fine", 1), "vtk")]
    ['geometry', 'colour']
    """
    path = mesh_paths()[mesh]
    text = framed_scene_toml(path, (-1.0, -1.0, -1.0), (1.0, 1.0, 1.0),
                             direction=viewpoints()[view], shading=SHADINGS[view % len(SHADINGS)])
    document = tomllib.loads(text)
    document["meshes"]["mesh"] = dict(STAND_IN_MESH)
    scene = parse_scene(document, source=str(path), base_dir=path.parent, name=path.stem)
    return real_scene(mesh, view) if may_have_measured_divergence(scene) else scene


_measured: dict[tuple[str, str, int], Measurement] = {}


def measure_real(oracle, mesh: str, view: int) -> Measurement:
    """Every metric of the oracle's render of the real scene against the reference's, computed
    once a process for the scene's cases; the comparison's images made only when written."""
    key = (oracle.name, mesh, view)
    if key not in _measured:
        # Under pytest-xdist a scene's two cases against one oracle share a group and run one
        # after the other (tests/conformance/test_cases.py), so one measurement is kept; the
        # run, ordered by oracle, algorithm and key, measures a scene once for each case.
        _measured.clear()
        scene = real_scene(mesh, view)
        reference, reference_seconds = timed(lambda: render(scene))
        theirs, oracle_seconds = timed(lambda: oracle.render(scene), oracle)
        # The unlit render only for an oracle that draws base colours.
        colour = render(unlit(scene)) if oracle.name in UNLIT_ORACLES else None
        measured = measure(scene, oracle.name, reference, theirs, colour)
        result = geometry_measurement(measured.metrics, {}, visibility_level(reference, theirs))
        result.later_images = functools.partial(comparison_images, reference, theirs, colour)
        result.details.update({"mesh": mesh, "viewpoint": list(viewpoints()[view]),
                               "seed": VIEWPOINT_SEED,
                               "triangles": int(len(scene.meshes["mesh"].faces)),
                               "render_seconds": {"reference": reference_seconds,
                                                  "oracle": oracle_seconds}})
        # Under the scene's name in its cases, which the run's agreement reads them by.
        result.renders = {case_scene(mesh, view): {"reference": reference, oracle.name: theirs}}
        _measured[key] = result
    return _measured[key]


def _declared(name: str, oracle: str) -> bool:
    """Whether the case is declared now (not waiting in the list above)."""
    return not ((name, oracle) in AWAITING_GRAZING_DEPTH and not GRAZING_DEPTH_JUDGED)


def case_checks(scene: Scene, oracle: str) -> tuple[Check, ...]:
    """The checks of ``conformance compare`` for ``oracle``'s render of ``scene``, joined into
    the two cases of the scene: ``geometry`` (coverage, ids, depth) and ``colour`` (every other
    check; none where the oracle's colour is not judged).

    >>> from conformance.judging.scene_checks import Check, checks_for, joined
    >>> scene = real_scene("sphere", 0)
    >>> [check.name for check in case_checks(scene, "pyrender")]
    ['geometry', 'colour']
    """
    checks = checks_for(scene, oracle)
    geometry = tuple(c for c in checks if c.name in GEOMETRY)
    colour = tuple(c for c in checks if c.name not in GEOMETRY)
    return (joined("geometry", geometry),) + ((joined("colour", colour),) if colour else ())


def views(mesh: str) -> range:
    """The viewpoints a mesh is seen from: VIEWPOINTS, FINE_VIEWPOINTS for a fine copy."""
    return range(FINE_VIEWPOINTS if mesh.endswith("_fine") else VIEWPOINTS)


def _declare() -> None:
    meshes = mesh_paths()
    for mesh in sorted(meshes):
        for view in views(mesh):
            label = scene_label(mesh, view)
            scene = declared_scene(mesh, view)
            shading = SHADINGS[view % len(SHADINGS)]
            for oracle in ORACLES:
                for check in case_checks(scene, oracle):
                    name = f"real_{label}_{check.name}"
                    if not _declared(name, oracle):
                        continue
                    colour = "VIEW-01" if oracle in UNLIT_ORACLES else COLOUR_ALGORITHM[shading]
                    case("HSR-07" if check.name == "geometry" else colour,
                         scene=case_scene(mesh, view),
                         oracle=oracle, metric=check.metric, criterion=check.criterion,
                         expect=dict(check.expect), name=name,
                         params={"mesh": mesh, "view": view},
                         description=f"A real mesh ({meshes[mesh].name}, framed automatically "
                                     f"from viewpoint {view} of seed {VIEWPOINT_SEED}, "
                                     f"{shading} shading): the {check.name} checks of "
                                     f"`conformance compare`, judged in one verdict.")(measure_real)


_declare()
