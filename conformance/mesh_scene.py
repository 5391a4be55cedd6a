"""A bare mesh file as a scene: an automatic camera framing its bounds and a default light.

``conformance compare MESH_FILE --oracle NAME`` and the real-scene cases
(``conformance.cases.real_meshes``) judge a ``.ply/.obj/.stl/.off/.glb`` as a scene file. The
scene is written as TOML (:func:`mesh_scene_toml`) and read back through the scene loader, so
the printed TOML, saved beside the mesh file, is the scene that was judged.

The camera looks at the centre of the mesh's bounding box from ``centre + distance x diagonal x
normalise(direction)`` (the diagonal: the box's), with the vertical field of view that frames
the bounding sphere (radius: half the diagonal) exactly, ``2 asin(radius / camera distance)``,
in a square image; near and far planes enclose that sphere. The light is an ambient one and a
directional one from above the camera; the material is diffuse (no specular term).
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np

from reference_impl import limits
from reference_impl.scene.loader import parse_scene
from reference_impl.scene.model import Scene
from reference_impl.scene.reading import SceneError

MESH_SUFFIXES = limits.MESH_FILE_SUFFIXES
DIRECTION = (0.6, 0.9, 1.4)       # where the camera lies from the centre, by default
DISTANCE = 1.3                    # the camera's distance from the centre, in diagonals
SIZE = 192                        # pixels a side
SHADINGS = ("flat", "gouraud", "phong", "unlit")
# The near and far planes lie this fraction outside the bounding sphere: the sphere is never
# clipped, and a depth buffer's precision is spent on the sphere.
PLANE_MARGIN = 0.05


def is_mesh_file(name) -> bool:
    """Whether ``name`` names a mesh file (by its suffix) rather than a scene file.

    >>> is_mesh_file("airplane.PLY"), is_mesh_file("cube.toml")
    (True, False)
    """
    return Path(name).suffix.lower() in MESH_SUFFIXES


def mesh_scene_toml(path, direction=DIRECTION, distance: float = DISTANCE,
                    shading: str = "flat", size: int = SIZE) -> str:
    """The TOML of the scene that frames the mesh file ``path`` (see the module docstring).

    The mesh is read here only for its bounds; the scene names the file by its name, relative
    to the folder a scene file must lie in to reproduce it: the mesh's.

    Raises
    ------
    SceneError
        One line naming the file and what was expected: a mesh file that cannot be read, a
        degenerate box, a direction of length 0, a distance that puts the camera inside the
        bounding sphere.

    >>> sphere = shipped_meshes()["sphere"]            # pyvista's example sphere.ply
    >>> print(mesh_scene_toml(sphere).splitlines()[-5:])
    ['[[nodes]]', 'name = "sphere"', 'mesh = "mesh"', 'material = "surface"', 'shading = "flat"']
    >>> mesh_scene_toml(sphere, distance=0.4)
    Traceback (most recent call last):
    ...
    reference_impl.scene.reading.SceneError: .../sphere.ply: expected a camera distance > 0.5 \
diagonals (outside the bounding sphere), got 0.4
    """
    from reference_impl.scene.mesh_files import MeshFileError, read_mesh
    path = Path(path)
    _check_shading(path, shading)
    try:
        vertices, _ = read_mesh(path)
    except MeshFileError as exc:
        raise SceneError(f"{path}: expected {exc}") from None
    return framed_scene_toml(path, vertices.min(axis=0), vertices.max(axis=0), direction,
                             distance, shading, size)


def framed_scene_toml(path, low, high, direction=DIRECTION, distance: float = DISTANCE,
                      shading: str = "flat", size: int = SIZE) -> str:
    """The TOML of :func:`mesh_scene_toml` for the mesh file ``path`` whose bounds are ``low``
    and ``high`` (its vertices' smallest and largest coordinates), the file not read.

    Raises
    ------
    SceneError
        As :func:`mesh_scene_toml` does, but for a file that cannot be read.

    >>> text = framed_scene_toml("box.ply", (-1, -1, -1), (1, 1, 1), direction=(0, 0, 1))
    >>> [line for line in text.splitlines() if line.startswith(("position", "path"))]
    ['position = [0.0, 0.0, 4.50333209967908]', 'path = "box.ply"']
    """
    path = Path(path)
    where = str(path)
    _check_shading(path, shading)
    low, high = np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64)
    centre = (low + high) / 2
    diagonal = float(np.linalg.norm(high - low))
    towards = np.asarray(direction, dtype=np.float64)
    length = float(np.linalg.norm(towards))
    if not (diagonal > 0 and math.isfinite(diagonal)):
        raise SceneError(f"{where}: expected a mesh whose bounds have a diagonal > 0")
    if not (length > 0 and math.isfinite(length)):
        raise SceneError(f"{where}: expected a camera direction of length > 0, got {direction}")
    radius, away = diagonal / 2, distance * diagonal
    if not away > radius:
        raise SceneError(f"{where}: expected a camera distance > 0.5 diagonals (outside the "
                         f"bounding sphere), got {distance}")
    towards /= length
    position = centre + away * towards
    up = (0.0, 0.0, 1.0) if abs(towards[1]) > 0.99 else (0.0, 1.0, 0.0)
    yfov = math.degrees(2 * math.asin(radius / away))
    near, far = (away - radius) * (1 - PLANE_MARGIN), (away + radius) * (1 + PLANE_MARGIN)
    # Light travels from above and behind the camera towards the mesh.
    light = -(towards + np.array(up)) / np.linalg.norm(towards + np.array(up))
    shown = "[" + ", ".join(f"{v:g}" for v in np.asarray(direction, float)) + "]"
    return "\n".join([
        f"# {path.name} framed by conformance: camera at the bounds' centre + {distance:g} x "
        f"diagonal x normalise({shown[1:-1]}),",
        "# looking at the centre, the field of view framing the bounding sphere. Save this file",
        f"# beside {path.name} to render it through the scene loader.",
        "[image]", f"width = {size}", f"height = {size}", "background = [0.0, 0.0, 0.0]", "",
        "[camera]", 'type = "perspective"', f"position = {_vector(position)}",
        f"target = {_vector(centre)}", f"up = {_vector(up)}", f"yfov_deg = {yfov!r}",
        f"near = {near!r}", f"far = {far!r}", "",
        "[[lights]]", 'type = "ambient"', "intensity = 1.0", "",
        "[[lights]]", 'type = "directional"', f"direction = {_vector(light)}",
        "intensity = 0.8", "",
        "[materials.surface]", "color = [0.8, 0.65, 0.45]", "ambient = 0.2", "diffuse = 0.8",
        "specular = 0.0", "",
        "[meshes.mesh]", 'primitive = "file"', f"path = {_string(path.name)}", "",
        "[[nodes]]", f"name = {_string(path.stem)}", 'mesh = "mesh"', 'material = "surface"',
        f'shading = "{shading}"', ""])


def mesh_scene(path, direction=DIRECTION, distance: float = DISTANCE, shading: str = "flat",
               size: int = SIZE) -> tuple[Scene, str]:
    """The scene of :func:`mesh_scene_toml` read through the scene loader, and its TOML.

    >>> scene, text = mesh_scene(Path("no/such/mesh.ply"))
    Traceback (most recent call last):
    ...
    reference_impl.scene.reading.SceneError: no/such/mesh.ply: expected an existing mesh file, \
got 'no/such/mesh.ply'
    """
    path = Path(path)
    text = mesh_scene_toml(path, direction, distance, shading, size)
    scene = parse_scene(tomllib.loads(text), source=str(path), base_dir=path.parent,
                        name=path.stem)
    return scene, text


def shipped_meshes() -> dict[str, Path]:
    """The mesh files that installed packages ship, by name: pyvista's example meshes
    (``pyvista/examples/*.ply``: airplane, ant, nut, sphere), found without importing pyvista.

    >>> sorted(shipped_meshes())
    ['airplane', 'ant', 'nut', 'sphere']
    """
    import importlib.util
    spec = importlib.util.find_spec("pyvista")
    if spec is None or not spec.submodule_search_locations:
        return {}
    found = {}
    for folder in spec.submodule_search_locations:
        for path in sorted((Path(folder) / "examples").glob("*")):
            if path.suffix.lower() in MESH_SUFFIXES and path.is_file():
                found[path.stem] = path
    return found


def _check_shading(path: Path, shading: str) -> None:
    if shading not in SHADINGS:
        raise SceneError(f"{path}: expected a shading among {', '.join(SHADINGS)}, got "
                         f"{shading!r}")


def _vector(values) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def _string(text: str) -> str:
    """A TOML basic string (quotes and backslashes escaped)."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    return f'"{escaped}"'
