"""Reading scene files (TOML or JSON) into the scene model, validating every field.

Errors name the file, the field and what was expected, in one line::

    scenes/bad.toml: meshes.tri.vertices[1][2]: expected a finite number, got nan

The format is documented in the README ("Scene files"). This module is the entry:
:func:`load_scene` reads a file, :func:`parse_scene` checks a parsed document section by
section, each section read by its own module:

- ``reference_impl.scene.reading``: the typed access to the document (``Reader``), the one
  error (``SceneError``), the reading of files and their confinement to the scene's folder;
- ``reference_impl.scene.view``: ``[image]`` (size, background, clip region) and ``[camera]``;
- ``reference_impl.scene.appearance``: ``[materials]`` with their textures, and ``[[lights]]``;
- ``reference_impl.scene.meshes``: ``[meshes]``, mesh files included (read by
  ``reference_impl.scene.mesh_files``, trimesh, imported only when a scene uses one);
- ``reference_impl.scene.hierarchy``: ``[[nodes]]``, the scene graph and its transforms.

Every limit of ``reference_impl.limits`` is checked before the work it bounds: a file's kind and
size before reading it, a mesh file's place (inside the scene's folder) before opening it, the
size of the render before the scene is returned. Nothing here recurses on the document's shape.
"""
from __future__ import annotations

import json
import os
import sys
import tomllib
from pathlib import Path

from reference_impl import limits
from reference_impl.errors import one_line
from reference_impl.scene.appearance import (
    MAX_LIGHTS,
    MAX_TEXTURE_SIDE,
    light_from_table,
    material_from_table,
)
from reference_impl.scene.hierarchy import MAX_OCCURRENCES, nodes_from_list
from reference_impl.scene.meshes import MAX_MESH_FACES, check_declared_faces, mesh_from_table
from reference_impl.scene.model import Material, Scene
from reference_impl.scene.reading import (
    COORDINATE,
    Reader,
    SceneError,
    confined_path,
    read_regular_file,
)
from reference_impl.scene.view import (
    MAX_IMAGE_SIDE,
    camera_from_table,
    clip_region_from_table,
    image_from_table,
)

# The loader's public names, those of its sections' modules included, which callers read here.
__all__ = ["COORDINATE", "MAX_IMAGE_SIDE", "MAX_LIGHTS", "MAX_MESH_FACES", "MAX_OCCURRENCES",
           "MAX_TEXTURE_SIDE", "SceneError", "confined_path", "load_scene", "parse_scene",
           "read_regular_file"]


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
    """Validate a parsed scene document (the TOML/JSON structure) and build the model.

    >>> scene = parse_scene({"image": {"width": 4, "height": 3},
    ...                      "camera": {"type": "orthographic", "position": [0, 0, 3],
    ...                                 "target": [0, 0, 0]},
    ...                      "meshes": {"box": {"primitive": "cube"}},
    ...                      "nodes": [{"name": "a", "mesh": "box"}]})
    >>> scene.width, scene.camera.type, [node.name for node in scene.root.children]
    (4, 'orthographic', ['a'])
    """
    read = Reader(source)
    read.table(document, "scene")
    read.known_keys(document, "", {"image", "camera", "lights", "materials", "meshes", "nodes"})
    for required in ("image", "camera", "nodes"):
        if required not in document:
            read.fail(required, "this section to be present")
    width, height, background = image_from_table(read, document["image"])
    camera = camera_from_table(read, document["camera"])
    materials = {"default": Material()}
    for key, data in read.table(document.get("materials", {}), "materials").items():
        materials[key] = material_from_table(read, key, data, Path(base_dir))
    meshes, faces = {}, 0
    check_declared_faces(read, read.table(document.get("meshes", {}), "meshes"))
    for key, data in read.table(document.get("meshes", {}), "meshes").items():
        meshes[key] = mesh_from_table(read, key, data, Path(base_dir), MAX_MESH_FACES - faces)
        faces += len(meshes[key].faces)
    light_list = read.list_of_tables(document.get("lights", []), "lights")
    if len(light_list) > MAX_LIGHTS:
        read.fail("lights", f"at most MAX_LIGHTS ({MAX_LIGHTS}) lights", len(light_list))
    lights = [light_from_table(read, i, data) for i, data in enumerate(light_list)]
    root, triangles = nodes_from_list(read, read.list_of_tables(document["nodes"], "nodes"),
                                      meshes, materials)
    too_big = limits.budget_error(width, height, triangles)
    if too_big:
        read.fail("image", "a render within the memory budget: " + too_big)
    return Scene(width, height, camera, root, meshes, materials, lights, background, name,
                 clip_region_from_table(read, document["image"].get("clip"), width, height),
                 source)
