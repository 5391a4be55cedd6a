"""Reading scene files (TOML or JSON) into the scene model, validating every field.

Errors name the file, the field and what was expected, in one line::

    scenes/bad.toml: meshes.tri.vertices[1][2]: expected a finite number, got nan

The format is documented in the README ("Scene files"). Mesh files (``primitive = "file"``) are
read by ``reference_impl.scene.mesh_files`` (trimesh), imported only when a scene uses one.

Every limit of ``reference_impl.limits`` is checked before the work it bounds: a file's kind and
size before reading it, a mesh file's place (inside the scene's folder) before opening it, the
size of the render before the scene is returned. Nothing here recurses on the document's shape.
"""
from __future__ import annotations

import json
import math
import os
import reprlib
import stat
import sys
import tomllib
from pathlib import Path
from typing import NoReturn

import numpy as np

from reference_impl import limits
from reference_impl.errors import one_line
from reference_impl.geometry import transforms as tf
from reference_impl.limits import MAX_COORDINATE
from reference_impl.scene import primitives
from reference_impl.scene.model import (
    CAMERA_TYPES,
    LIGHT_TYPES,
    SHADING_MODES,
    SPECULAR_MODELS,
    TEXTURE_FILTERS,
    TEXTURE_WRAPS,
    VIEWERS,
    Camera,
    ClipRegion,
    Light,
    Material,
    Mesh,
    Node,
    Scene,
    Texture,
)

MAX_IMAGE_SIDE = 8192
MAX_TEXTURE_SIDE = 4096

# Coordinates in the file (positions, vertices, translations, matrix entries) lie in this range.
COORDINATE = dict(low=-MAX_COORDINATE, high=MAX_COORDINATE)

# Faces of all the meshes a scene defines, used or not (an unused icosphere of 8 subdivisions
# still costs its 1.3 million faces): 4 million faces are about 200 MB of vertices and indices.
MAX_MESH_FACES = 4_000_000

# Lights: each one is evaluated at every lit point (every pixel for Phong shading). 100 is far
# more than the 8 of fixed-function OpenGL and keeps a 1-megapixel Phong render under a minute.
MAX_LIGHTS = 100


class SceneError(ValueError):
    """A scene file is malformed; the message names the file, the field and the expectation.

    The message is one line, capped in length, with control characters escaped.
    """

    def __init__(self, message=""):
        super().__init__(one_line(message))


class _Reader:
    """Typed access to a parsed document, remembering the file for error messages."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, field: str, expected: str, got=None) -> NoReturn:
        shown = "" if got is None else f", got {_show(got)}"
        raise SceneError(f"{self.source}: {one_line(field, 120)}: expected {expected}{shown}")

    def table(self, data, field: str) -> dict:
        if not isinstance(data, dict):
            self.fail(field, "a table", data)
        return data

    def number(self, data, field: str, *, low=-math.inf, high=math.inf) -> float:
        return float(self._checked(data, field, low, high, integer=False))

    def integer(self, data, field: str, *, low=-math.inf, high=math.inf) -> int:
        return int(self._checked(data, field, low, high, integer=True))

    def _checked(self, data, field: str, low: float, high: float, integer: bool) -> int | float:
        """``data`` if it is a finite number (an integer where asked) within [low, high]."""
        ok = isinstance(data, (int, float)) and not isinstance(data, bool)
        if ok and isinstance(data, int) and abs(data) > 2 ** 62:
            ok = False       # beyond int64 and beyond any range below: refused without float()
        if not ok or not math.isfinite(data):
            self.fail(field, "an integer" if integer else "a finite number", data)
        if integer and (abs(data) > 2 ** 62 or data != int(data)):   # 2**62: fits int64
            self.fail(field, "an integer", data)
        if not low <= data <= high:
            self.fail(field, f"a number in [{low}, {high}]", data)
        return int(data) if integer else float(data)

    def vector(self, data, field: str, size: int, **bounds) -> tuple[float, ...]:
        self._sized(data, field, size)
        return tuple(self.number(x, f"{field}[{i}]", **bounds) for i, x in enumerate(data))

    def vector3(self, data, field: str, **bounds) -> tuple[float, float, float]:
        x, y, z = self.vector(data, field, 3, **bounds)
        return x, y, z

    def integers(self, data, field: str, size: int, **bounds) -> tuple[int, ...]:
        self._sized(data, field, size)
        return tuple(self.integer(x, f"{field}[{i}]", **bounds) for i, x in enumerate(data))

    def _sized(self, data, field: str, size: int) -> None:
        if not isinstance(data, (list, tuple)) or len(data) != size:
            self.fail(field, f"a list of {size} numbers", data)

    def direction(self, data, field: str, what: str = "direction") -> tuple[float, float, float]:
        """A non-zero 3-vector, rescaled so that its largest component is +-1.

        Only the direction matters: rescaling by the largest component is exact in its sign and
        ratios, and keeps a vector of length 1e-170 from underflowing to zero when normalised.
        """
        vector = np.array(self.vector(data, field, 3, **COORDINATE))
        largest = np.max(np.abs(vector))
        if largest == 0:
            self.fail(field, f"a non-zero {what}", [float(x) for x in vector])
        x, y, z = (float(x) for x in vector / largest)
        return x, y, z

    def array(self, data, field: str, columns: int, *, integer=False) -> np.ndarray:
        if not isinstance(data, (list, tuple)) or not data:
            self.fail(field, f"a non-empty list of {columns}-number lists", data)
        row_of = self.integers if integer else self.vector
        rows = [row_of(row, f"{field}[{i}]", columns) for i, row in enumerate(data)]
        return np.array(rows, dtype=np.int64 if integer else np.float64)

    def choice(self, data, field: str, options) -> str:
        if data not in options:
            self.fail(field, "one of " + ", ".join(repr(o) for o in options), data)
        return data

    def string(self, data, field: str) -> str:
        if not isinstance(data, str) or not data:
            self.fail(field, "a non-empty string", data)
        return data

    def known_keys(self, data: dict, field: str, allowed):
        unknown = sorted(set(data) - set(allowed))
        if unknown:
            self.fail(f"{field}.{unknown[0]}" if field else unknown[0],
                      "a known key (" + ", ".join(sorted(allowed)) + ")")


_REPR = reprlib.Repr()    # Python 3.11's Repr takes no keyword arguments
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 2, 4, 4, 3
_REPR.maxstring = _REPR.maxother = _REPR.maxlong = 40


def _show(value) -> str:
    """A short repr: a deeply nested or huge value is abbreviated, never printed whole."""
    text = _REPR.repr(value)
    return one_line(text if len(text) <= 60 else text[:57] + "...", 80)


def read_regular_file(path: Path, limit: int, limit_name: str) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes, else a SceneError naming why.

    The file is checked with ``os.stat`` before it is opened, so that a directory, a FIFO or a
    device (``/dev/zero``) is refused at once without reading; it is opened with ``O_NONBLOCK``
    so that a FIFO swapped in after the check cannot hang the open, checked again on the open
    descriptor, and read up to ``limit + 1`` bytes at most.
    """
    where = one_line(os.fspath(path), 200)
    try:
        info = os.stat(path)
    except (OSError, ValueError) as exc:          # ValueError: a NUL byte in the path
        raise SceneError(f"{where}: cannot read the file "
                         f"({getattr(exc, 'strerror', None) or exc})") from None
    kinds = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"),
             (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
             (stat.S_ISSOCK, "a socket"))

    def check(mode: int, size: int):
        if not stat.S_ISREG(mode):
            kind = next((name for test, name in kinds if test(mode)), "not a regular file")
            raise SceneError(f"{where}: expected a regular file, got {kind}")
        if size > limit:
            raise SceneError(f"{where}: the file is {size / limits.MiB:.1f} MiB, over "
                             f"{limit_name} ({limit // limits.MiB} MiB)")

    check(info.st_mode, info.st_size)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise SceneError(f"{where}: cannot read the file ({exc.strerror})") from None
    with os.fdopen(descriptor, "rb") as stream:
        info = os.fstat(stream.fileno())
        check(info.st_mode, info.st_size)
        data = stream.read(limit + 1)
    check(stat.S_IFREG, len(data))                # a file that grew after the check
    return data


def load_scene(path) -> Scene:
    """Read and validate a ``.toml`` or ``.json`` scene file.

    >>> from pathlib import Path
    >>> load_scene(Path(__file__).parents[2] / "scenes" / "triangle.toml").width
    256
    """
    path = Path(path)
    where = one_line(os.fspath(path), 200)
    data = read_regular_file(path, limits.MAX_SCENE_FILE_BYTES, "MAX_SCENE_FILE_BYTES")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SceneError(f"{where}: not UTF-8 text (byte {exc.start})") from None
    language = "JSON" if path.suffix == ".json" else "TOML"
    try:
        document = json.loads(text) if language == "JSON" else tomllib.loads(text)
    except RecursionError:
        raise SceneError(f"{where}: not valid {language}: nested too deeply for the parser "
                         f"(more than about {_recursion_depth()} levels)") from None
    except MemoryError:
        raise SceneError(f"{where}: not valid {language}: out of memory while parsing") from None
    except ValueError as exc:     # TOMLDecodeError, JSONDecodeError, and too many digits
        if "digits" in str(exc) and "integer string conversion" in str(exc):
            raise SceneError(f"{where}: not valid {language}: an integer of more than "
                             f"{sys.get_int_max_str_digits()} digits (integer string "
                             f"conversion limit)") from None
        raise SceneError(f"{where}: not valid {language}: {exc}") from None
    return parse_scene(document, source=where, base_dir=path.parent, name=path.stem)


def _recursion_depth() -> int:
    return sys.getrecursionlimit()


def parse_scene(document: dict, source: str = "<scene>", base_dir=Path("."),
                name: str = "scene") -> Scene:
    """Validate a parsed scene document (the TOML/JSON structure) and build the model."""
    read = _Reader(source)
    read.table(document, "scene")
    read.known_keys(document, "", {"image", "camera", "lights", "materials", "meshes", "nodes"})
    for required in ("image", "camera", "nodes"):
        if required not in document:
            read.fail(required, "this section to be present")
    width, height, background = _image(read, document["image"])
    camera = _camera(read, document["camera"])
    materials = {"default": Material()}
    for key, data in read.table(document.get("materials", {}), "materials").items():
        materials[key] = _material(read, key, data, Path(base_dir))
    meshes, faces = {}, 0
    _check_declared_faces(read, read.table(document.get("meshes", {}), "meshes"))
    for key, data in read.table(document.get("meshes", {}), "meshes").items():
        meshes[key] = _mesh(read, key, data, Path(base_dir), MAX_MESH_FACES - faces)
        faces += len(meshes[key].faces)
    light_list = _list(read, document.get("lights", []), "lights")
    if len(light_list) > MAX_LIGHTS:
        read.fail("lights", f"at most MAX_LIGHTS ({MAX_LIGHTS}) lights", len(light_list))
    lights = [_light(read, i, data) for i, data in enumerate(light_list)]
    root, triangles = _nodes(read, _list(read, document["nodes"], "nodes"), meshes, materials)
    too_big = limits.budget_error(width, height, triangles)
    if too_big:
        read.fail("image", "a render within the memory budget: " + too_big)
    return Scene(width, height, camera, root, meshes, materials, lights, background, name,
                 _clip_region(read, document["image"].get("clip"), width, height), source)


def _check_declared_faces(read: _Reader, tables: dict):
    """Refuse icospheres whose faces (20 * 4^s each) exceed MAX_MESH_FACES before building any:
    three of 8 subdivisions take seconds to build, and a fourth would be refused anyway."""
    declared = 0
    for key, data in tables.items():
        if isinstance(data, dict) and data.get("primitive") == "icosphere":
            s = data.get("subdivisions", 3)
            if isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= 8:
                declared += 20 * 4 ** s
                if declared > MAX_MESH_FACES:
                    read.fail(f"meshes.{key}.subdivisions", f"meshes of at most MAX_MESH_FACES "
                              f"({MAX_MESH_FACES:,}) faces in all", s)


def _list(read: _Reader, data, field: str) -> list:
    if not isinstance(data, list):
        read.fail(field, "a list of tables", data)
    return data


def _image(read: _Reader, data):
    read.table(data, "image")
    read.known_keys(data, "image", {"width", "height", "background", "clip"})
    width = read.integer(data.get("width"), "image.width", low=1, high=MAX_IMAGE_SIDE)
    height = read.integer(data.get("height"), "image.height", low=1, high=MAX_IMAGE_SIDE)
    background = read.vector(data.get("background", [0, 0, 0]), "image.background", 3,
                             low=0, high=1)
    return width, height, background


def _clip_region(read: _Reader, data, width: int, height: int) -> ClipRegion | None:
    """CLIP-06: ``clip = { rectangle = [c0, r0, c1, r1] }`` or ``{ polygon = [[x, y], ...] }``."""
    if data is None:
        return None
    field = "image.clip"
    read.table(data, field)
    read.known_keys(data, field, {"rectangle", "polygon"})
    if len(data) != 1:
        read.fail(field, "exactly one of rectangle, polygon", data)
    if "rectangle" in data:
        c0, r0, c1, r1 = read.integers(data["rectangle"], f"{field}.rectangle", 4)
        if not (0 <= c0 < c1 <= width and 0 <= r0 < r1 <= height):
            read.fail(f"{field}.rectangle", f"0 <= c0 < c1 <= {width}, 0 <= r0 < r1 <= {height}",
                      data["rectangle"])
        return ClipRegion("rectangle", rectangle=(c0, r0, c1, r1))
    polygon = read.array(data["polygon"], f"{field}.polygon", 2)
    if len(polygon) < 3:
        read.fail(f"{field}.polygon", "at least 3 vertices", len(polygon))
    return ClipRegion("polygon", polygon=tuple(map(tuple, polygon.tolist())))


def _camera(read: _Reader, data) -> Camera:
    read.table(data, "camera")
    read.known_keys(data, "camera", {"type", "position", "target", "up", "near", "far", "yfov_deg",
                                     "ymag", "oblique_angle_deg", "oblique_direction_deg",
                                     "viewer"})
    kind = read.choice(data.get("type"), "camera.type", CAMERA_TYPES)
    position = read.vector3(data.get("position"), "camera.position", **COORDINATE)
    target = read.vector3(data.get("target"), "camera.target", **COORDINATE)
    up = read.direction(data.get("up", [0, 1, 0]), "camera.up")
    forward = np.subtract(target, position)
    if not np.any(forward):
        read.fail("camera.target", "a point different from camera.position", list(target))
    # Both directions made unit length after scaling by their largest component, so that
    # neither a camera far away (1e100) nor a tiny up vector overflows or underflows the test.
    forward = forward / np.max(np.abs(forward))
    forward, up_unit = forward / np.linalg.norm(forward), np.divide(up, np.linalg.norm(up))
    if not np.linalg.norm(np.cross(forward, up_unit)) > 1e-12:
        read.fail("camera.up", "a direction not parallel to the viewing direction", list(up))
    near = read.number(data.get("near", 0.1), "camera.near", low=1e-9, high=MAX_COORDINATE)
    far = read.number(data.get("far", 100.0), "camera.far", low=1e-9, high=MAX_COORDINATE)
    if far <= near:
        read.fail("camera.far", f"a number greater than camera.near ({near})", far)
    return Camera(kind, position, target, up, near, far,
                  yfov_deg=read.number(data.get("yfov_deg", 45.0), "camera.yfov_deg",
                                       low=1e-3, high=179.0),
                  ymag=read.number(data.get("ymag", 1.0), "camera.ymag", low=1e-9,
                                   high=MAX_COORDINATE),
                  oblique_angle_deg=read.number(data.get("oblique_angle_deg", 45.0),
                                                "camera.oblique_angle_deg", low=1, high=90),
                  oblique_direction_deg=read.number(data.get("oblique_direction_deg", 45.0),
                                                    "camera.oblique_direction_deg", low=-360,
                                                    high=360),
                  viewer=read.choice(data.get("viewer", "local"), "camera.viewer", VIEWERS))


def _material(read: _Reader, key: str, data, base_dir: Path = Path(".")) -> Material:
    field = f"materials.{key}"
    read.table(data, field)
    read.known_keys(data, field, {"color", "ambient", "diffuse", "specular", "shininess",
                                  "emission", "transparency", "specular_model", "texture"})
    unit = dict(low=0, high=1)
    return Material(
        key, read.vector3(data.get("color", [0.8, 0.8, 0.8]), f"{field}.color", **unit),
        read.number(data.get("ambient", 0.1), f"{field}.ambient", **unit),
        read.number(data.get("diffuse", 0.9), f"{field}.diffuse", **unit),
        read.number(data.get("specular", 0.0), f"{field}.specular", **unit),
        read.number(data.get("shininess", 32.0), f"{field}.shininess", low=0, high=1e4),
        read.vector3(data.get("emission", [0, 0, 0]), f"{field}.emission", **unit),
        read.number(data.get("transparency", 0.0), f"{field}.transparency", **unit),
        read.choice(data.get("specular_model", "phong"), f"{field}.specular_model",
                    SPECULAR_MODELS),
        None if "texture" not in data else _texture(read, data["texture"], f"{field}.texture",
                                                    base_dir))


def _texture(read: _Reader, data, field: str, base_dir: Path) -> Texture:
    """SHADE-04: an image file (``path``) or a generated ``checkerboard``, filter and wrap mode."""
    from reference_impl.errors import InvalidInputError
    from reference_impl.scene.image_files import decode_image
    from reference_impl.shading import texture as tx
    read.table(data, field)
    read.known_keys(data, field, {"path", "checkerboard", "filter", "wrap"})
    if ("path" in data) == ("checkerboard" in data):
        read.fail(field, "exactly one of path, checkerboard")
    if "path" in data:
        relative = read.string(data["path"], f"{field}.path")
        path = confined_path(read, base_dir, relative, f"{field}.path")
        try:
            contents = read_regular_file(path, limits.MAX_TEXTURE_FILE_BYTES,
                                         "MAX_TEXTURE_FILE_BYTES")
        except SceneError as exc:
            read.fail(f"{field}.path", f"a readable image file ({exc})")
        try:
            image = decode_image(contents, relative, MAX_TEXTURE_SIDE)
        except InvalidInputError as exc:
            read.fail(f"{field}.path", f"a readable image ({exc})")
        if max(image.shape[:2]) > MAX_TEXTURE_SIDE:
            read.fail(f"{field}.path", f"an image at most {MAX_TEXTURE_SIDE} pixels a side",
                      list(image.shape[:2]))
    else:
        where = f"{field}.checkerboard"
        board = read.table(data["checkerboard"], where)
        read.known_keys(board, where, {"size", "squares", "colors"})
        size = read.integers(board.get("size", [64, 64]), f"{where}.size", 2, low=1,
                             high=MAX_TEXTURE_SIDE)
        squares = read.integers(board.get("squares", [8, 8]), f"{where}.squares", 2, low=1,
                                high=MAX_TEXTURE_SIDE)
        colors = board.get("colors", [[1, 1, 1], [0, 0, 0]])
        if not isinstance(colors, list) or len(colors) != 2:
            read.fail(f"{where}.colors", "two colours", colors)
        colors = [read.vector(c, f"{where}.colors[{i}]", 3, low=0, high=1)
                  for i, c in enumerate(colors)]
        image = tx.checkerboard(size[0], size[1], squares, colors)
    return Texture(image, read.choice(data.get("filter", "nearest"), f"{field}.filter",
                                      TEXTURE_FILTERS),
                   read.choice(data.get("wrap", "repeat"), f"{field}.wrap", TEXTURE_WRAPS))


def _mesh(read: _Reader, key: str, data, base_dir: Path, faces_left: int) -> Mesh:
    field = f"meshes.{key}"
    read.table(data, field)
    kind = read.choice(data.get("primitive"), f"{field}.primitive",
                       ("triangles", "cube", "icosphere", "file"))
    allowed = {"triangles": {"vertices", "faces", "uv"}, "cube": {"size"},
               "icosphere": {"subdivisions", "radius"}, "file": {"path"}}[kind]
    read.known_keys(data, field, allowed | {"primitive"})
    if kind == "cube":
        vertices, faces = primitives.cube(read.number(data.get("size", 1.0), f"{field}.size",
                                                      low=1e-9, high=MAX_COORDINATE))
    elif kind == "icosphere":
        subdivisions = read.integer(data.get("subdivisions", 3), f"{field}.subdivisions", low=0,
                                    high=8)
        if 20 * 4 ** subdivisions > faces_left:
            read.fail(f"{field}.subdivisions", f"meshes of at most MAX_MESH_FACES "
                      f"({MAX_MESH_FACES:,}) faces in all", subdivisions)
        vertices, faces = primitives.icosphere(
            subdivisions, read.number(data.get("radius", 1.0), f"{field}.radius", low=1e-9,
                                      high=MAX_COORDINATE))
    elif kind == "file":
        vertices, faces = _mesh_file(read, base_dir, read.string(data.get("path"),
                                                                 f"{field}.path"), f"{field}.path")
    else:
        vertices = read.array(data.get("vertices"), f"{field}.vertices", 3)
        faces = read.array(data.get("faces", [[0, 1, 2]]), f"{field}.faces", 3, integer=True)
        if np.any(np.abs(vertices) > MAX_COORDINATE):
            bad = np.argwhere(np.abs(vertices) > MAX_COORDINATE)[0]
            read.fail(f"{field}.vertices[{bad[0]}][{bad[1]}]",
                      f"a number in [-MAX_COORDINATE, MAX_COORDINATE] ({MAX_COORDINATE:g})",
                      float(vertices[tuple(bad)]))
        if faces.min() < 0 or faces.max() >= len(vertices):
            read.fail(f"{field}.faces", f"vertex indices in [0, {len(vertices) - 1}]",
                      int(faces.max() if faces.max() >= len(vertices) else faces.min()))
        if "uv" in data:          # SHADE-04: one (u, v) per vertex
            uv = read.array(data["uv"], f"{field}.uv", 2)
            if len(uv) != len(vertices):
                read.fail(f"{field}.uv", f"one (u, v) per vertex ({len(vertices)})", len(uv))
            if len(faces) > faces_left:
                read.fail(field, f"meshes of at most MAX_MESH_FACES ({MAX_MESH_FACES:,}) "
                          "faces in all", len(faces))
            return Mesh(key, vertices, faces, uv)
    if len(faces) > faces_left:
        read.fail(field, f"meshes of at most MAX_MESH_FACES ({MAX_MESH_FACES:,}) faces in all",
                  len(faces))
    return Mesh(key, vertices, faces)


def confined_path(read: _Reader, base_dir: Path, relative: str, field: str) -> Path:
    """``relative`` resolved inside the scene's folder, or a SceneError.

    A mesh file must lie in the scene file's folder or below it: no absolute path, no ``..``
    component, and no symbolic link that leads out of the folder once resolved.
    """
    candidate = Path(relative)
    if candidate.is_absolute() or candidate.drive:
        read.fail(field, "a path relative to the scene's folder (not an absolute path)", relative)
    if ".." in candidate.parts:
        read.fail(field, "a path inside the scene's folder (no '..')", relative)
    try:
        folder = base_dir.resolve()
        resolved = (folder / candidate).resolve()
    except (OSError, RuntimeError, ValueError) as exc:   # a symlink loop, a NUL byte
        read.fail(field, f"a path that resolves ({type(exc).__name__})", relative)
    if not resolved.is_relative_to(folder):
        read.fail(field, "a path inside the scene's folder (a symbolic link leads out of it)",
                  relative)
    return resolved


def _mesh_file(read: _Reader, base_dir: Path, relative: str, field: str):
    path = confined_path(read, base_dir, relative, field)
    if path.suffix.lower() not in limits.MESH_FILE_SUFFIXES:
        read.fail(field, "a mesh file named " + ", ".join(f"*{s}" for s in
                                                          limits.MESH_FILE_SUFFIXES), relative)
    try:
        data = read_regular_file(path, limits.MAX_MESH_FILE_BYTES, "MAX_MESH_FILE_BYTES")
    except SceneError as exc:
        read.fail(field, f"a readable mesh file ({exc})")
    from reference_impl.scene.mesh_files import MeshFileError, parse_mesh
    try:
        vertices, faces = parse_mesh(data, path.suffix.lower()[1:])
    except MeshFileError as exc:
        read.fail(field, str(exc), relative)
    if np.any(np.abs(vertices) > MAX_COORDINATE):
        read.fail(field, f"vertices in [-MAX_COORDINATE, MAX_COORDINATE] ({MAX_COORDINATE:g})",
                  relative)
    if faces.min() < 0 or faces.max() >= len(vertices):
        read.fail(field, f"face indices in [0, {len(vertices) - 1}]", relative)
    return vertices, faces


def _light(read: _Reader, index: int, data) -> Light:
    field = f"lights[{index}]"
    read.table(data, field)
    kind = read.choice(data.get("type"), f"{field}.type", LIGHT_TYPES)
    needs = {"ambient": set(), "directional": {"direction"}, "point": {"position"},
             "spot": {"position", "direction"}}[kind]
    # attenuation (LIGHT-07) belongs to lights at a finite distance, a light's own ambient colour
    # (LIGHT-03) to every direct light
    extras = ({"attenuation"} if kind in ("point", "spot") else set()) | (
        {"ambient"} if kind != "ambient" else set())
    read.known_keys(data, field, needs | extras | {"type", "color", "intensity", "cutoff_deg",
                                                   "exponent"})
    for required in sorted(needs):
        if required not in data:
            read.fail(f"{field}.{required}", f"a list of 3 numbers for a {kind} light")
    direction = data.get("direction")
    if direction is not None:
        direction = read.direction(direction, f"{field}.direction")
    position = data.get("position")
    return Light(kind,
                 read.vector3(data.get("color", [1, 1, 1]), f"{field}.color", low=0, high=1),
                 read.number(data.get("intensity", 1.0), f"{field}.intensity", low=0, high=1e6),
                 None if position is None else read.vector3(position, f"{field}.position",
                                                            **COORDINATE),
                 direction,
                 read.number(data.get("cutoff_deg", 45.0), f"{field}.cutoff_deg", low=0, high=90),
                 read.number(data.get("exponent", 1.0), f"{field}.exponent", low=0, high=1e4),
                 _attenuation(read, data.get("attenuation", [1, 0, 0]), f"{field}.attenuation"),
                 read.vector3(data.get("ambient", [0, 0, 0]), f"{field}.ambient", low=0, high=1))


def _attenuation(read: _Reader, data, field: str) -> tuple[float, float, float]:
    """(k0, k1, k2) of Fd = 1 / (k0 + k1 d + k2 d^2): non-negative, not all zero."""
    terms = read.vector3(data, field, low=0, high=1e6)
    if not sum(terms) > 0:
        read.fail(field, "at least one positive term (all zero divides by zero)", list(terms))
    return terms


def _transform(read: _Reader, steps, field: str) -> np.ndarray:
    """A list of steps, multiplied in the order written: [A, B] means A @ B, so B acts first."""
    matrix = np.eye(4)
    for i, step in enumerate(_list(read, steps, field)):
        where = f"{field}[{i}]"
        read.table(step, where)
        if len(step) != 1:
            read.fail(where, "exactly one of translate, scale, rotate_x, rotate_y, rotate_z, "
                             "rotate, matrix", step)
        (kind, value), = step.items()
        if kind == "translate":
            matrix = matrix @ tf.translation(read.vector(value, f"{where}.translate", 3,
                                                         **COORDINATE))
        elif kind == "scale":
            factors = ([value] * 3 if isinstance(value, (int, float)) else value)
            factors = read.vector(factors, f"{where}.scale", 3, **COORDINATE)
            if 0 in factors:
                read.fail(f"{where}.scale", "non-zero factors (a zero scale flattens the node)",
                          value)
            matrix = matrix @ tf.scaling(factors)
        elif kind in ("rotate_x", "rotate_y", "rotate_z"):
            matrix = matrix @ tf.rotation(kind[-1], read.number(value, f"{where}.{kind}"))
        elif kind == "rotate":
            read.table(value, f"{where}.rotate")
            read.known_keys(value, f"{where}.rotate", {"axis", "degrees"})
            axis = read.direction(value.get("axis"), f"{where}.rotate.axis", "axis")
            matrix = matrix @ tf.rotation_about_axis(axis, read.number(value.get("degrees"),
                                                                       f"{where}.rotate.degrees"))
        elif kind == "matrix":
            m = read.array(value, f"{where}.matrix", 4)
            if m.shape == (4, 4) and np.any(np.abs(m) > MAX_COORDINATE):
                read.fail(f"{where}.matrix", f"entries in [-MAX_COORDINATE, MAX_COORDINATE] "
                          f"({MAX_COORDINATE:g})")
            if m.shape != (4, 4) or not abs(np.linalg.det(m)) >= 1e-12:
                read.fail(f"{where}.matrix", "an invertible 4x4 matrix (4 rows of 4 numbers)")
            matrix = matrix @ m
        else:
            read.fail(f"{where}.{kind}", "one of translate, scale, rotate_x, rotate_y, rotate_z, "
                                         "rotate, matrix")
    return matrix


def _step_data(steps) -> tuple:
    """The steps of a transform already checked by ``_transform``, as plain data for the model:
    ``(kind, value)`` pairs in the order written (see ``reference_impl.scene.model``)."""
    found = []
    for step in steps:
        (kind, value), = step.items()
        if kind == "scale":
            value = tuple(float(x) for x in ([value] * 3 if isinstance(value, (int, float))
                                             else value))
        elif kind == "translate":
            value = tuple(float(x) for x in value)
        elif kind == "rotate":
            value = (tuple(float(x) for x in value["axis"]), float(value["degrees"]))
        elif kind == "matrix":
            value = tuple(tuple(float(x) for x in row) for row in value)
        else:
            value = float(value)
        found.append((kind, value))
    return tuple(found)


def _ancestors(node: Node, parents: dict) -> set:
    """Names of ``node`` and of every node above it, along every path (the graph is a DAG)."""
    seen, todo = set(), [node.name]
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo.extend(parents.get(name, ()))
    return seen


def _nodes(read: _Reader, entries: list, meshes: dict, materials: dict) -> tuple[Node, int]:
    """Build the graph; ``parent`` names an earlier node, or is absent for a child of the root.

    ``instance`` names an earlier node whose whole subtree this node draws again (SCENE-02): the
    same node object becomes a child of this node too, so the graph is a DAG.

    Returns the root and the number of triangle instances (the faces of every drawn
    occurrence of a mesh, instances expanded). One pass over the list, with a dict of the
    nodes by name: linear in the number of nodes, whatever the depth of the graph.
    """
    if not entries:
        read.fail("nodes", "at least one node")
    if len(entries) > limits.MAX_NODES:
        read.fail("nodes", f"at most MAX_NODES ({limits.MAX_NODES:,}) nodes", len(entries))
    root = Node("<root>")
    by_name = {root.name: root}
    parents: dict[str, list[str]] = {}
    for i, data in enumerate(entries):
        field = f"nodes[{i}]"
        read.table(data, field)
        read.known_keys(data, field, {"name", "parent", "transform", "mesh", "material", "shading",
                                      "instance"})
        name = read.string(data.get("name"), f"{field}.name")
        if name in by_name:
            read.fail(f"{field}.name", "a name not used by another node", name)
        parent = data.get("parent", root.name)
        if not isinstance(parent, str) or parent not in by_name:
            read.fail(f"{field}.parent", "the name of a node defined before this one", parent)
        mesh = data.get("mesh")
        if mesh is not None and (not isinstance(mesh, str) or mesh not in meshes):
            read.fail(f"{field}.mesh", "one of the meshes (" + _names(meshes) + ")", mesh)
        material = data.get("material", "default")
        if not isinstance(material, str) or material not in materials:
            read.fail(f"{field}.material", "one of the materials (" + _names(materials) + ")",
                      material)
        node = Node(name, _transform(read, data.get("transform", []), f"{field}.transform"), mesh,
                    material, read.choice(data.get("shading", "flat"), f"{field}.shading",
                                          SHADING_MODES),
                    steps=_step_data(data.get("transform", [])))
        if "instance" in data:
            shared = data["instance"]
            if not isinstance(shared, str) or shared not in by_name or shared == root.name:
                read.fail(f"{field}.instance", "the name of a node defined before this one",
                          shared)
            if mesh is not None:
                read.fail(f"{field}.mesh", "no mesh on a node that instances another (put the "
                                           "mesh on a child)", mesh)
            if shared in _ancestors(by_name[parent], parents):
                read.fail(f"{field}.instance", "a node that is not above this one (instancing "
                          f"{shared!r} under {parent!r} makes a cycle)", shared)
            node.children.append(by_name[shared])
            parents.setdefault(shared, []).append(name)
        by_name[parent].children.append(node)
        parents.setdefault(name, []).append(parent)
        by_name[name] = node
    return root, _check_occurrences(read, root, meshes)


MAX_OCCURRENCES = limits.MAX_INSTANCES      # the name this limit had before limits.py


def _check_occurrences(read: _Reader, root: Node, meshes: dict) -> int:
    """Count the drawable occurrences of the DAG without expanding it (each node once), refuse
    more than MAX_INSTANCES, and return the triangle instances they draw."""
    counts: dict[int, tuple[int, int]] = {}          # id -> (occurrences, triangles)
    todo = [(root, False)]
    while todo:                    # post-order without recursion: children counted first
        node, children_done = todo.pop()
        if id(node) in counts:
            continue
        if children_done:
            own = (1, len(meshes[node.mesh].faces)) if node.mesh is not None else (0, 0)
            below = [counts[id(c)] for c in node.children]
            counts[id(node)] = (own[0] + sum(c[0] for c in below),
                                own[1] + sum(c[1] for c in below))
        else:
            todo.append((node, True))
            todo.extend((child, False) for child in node.children if id(child) not in counts)
    occurrences, triangles = counts[id(root)]
    if occurrences > limits.MAX_INSTANCES:
        read.fail("nodes", f"at most MAX_INSTANCES ({limits.MAX_INSTANCES:,}) drawn meshes once "
                  "instances are expanded", occurrences)
    return triangles


def _names(table: dict) -> str:
    """The first few names of a table, for an error message."""
    names = sorted(table)
    shown = ", ".join(n if len(n) <= 30 else n[:27] + "..." for n in names[:8])
    return shown + (f", ... {len(names) - 8} more" if len(names) > 8 else "")
