"""The ``[meshes]`` of a scene file: triangles written out, cubes, icospheres and mesh files.

A mesh table names its ``primitive``: ``triangles`` (vertices, faces, optional uv), ``cube``
(size), ``icosphere`` (subdivisions, radius) or ``file`` (a path inside the scene's folder, read
by ``reference_impl.scene.mesh_files``, imported only when a scene uses one). The faces of all
the meshes a scene defines are bounded by ``MAX_MESH_FACES``, checked before they are built.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from reference_impl import limits
from reference_impl.limits import MAX_COORDINATE
from reference_impl.scene import primitives
from reference_impl.scene.model import Mesh
from reference_impl.scene.reading import Reader, SceneError, confined_path, read_regular_file

# Faces of all the meshes a scene defines, used or not (an unused icosphere of 8 subdivisions
# still costs its 1.3 million faces): 4 million faces are about 200 MB of vertices and indices.
MAX_MESH_FACES = 4_000_000


def check_declared_faces(read: Reader, tables: dict) -> None:
    """Refuse icospheres whose faces (20 * 4^s each) exceed MAX_MESH_FACES before building any.

    Three icospheres of 8 subdivisions take seconds to build, and a fourth would be refused
    anyway: the faces they declare are counted from their tables first.

    Parameters
    ----------
    read : Reader
        The reader of the scene document.
    tables : dict
        The ``meshes`` table: mesh name -> mesh table (checked later, one by one).

    Examples
    --------
    >>> check_declared_faces(Reader("s.toml"), {"ball": {"primitive": "icosphere"}}) is None
    True
    """
    declared = 0
    for key, data in tables.items():
        if isinstance(data, dict) and data.get("primitive") == "icosphere":
            s = data.get("subdivisions", 3)
            if isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= 8:
                declared += 20 * 4 ** s
                if declared > MAX_MESH_FACES:
                    read.fail(f"meshes.{key}.subdivisions", f"meshes of at most MAX_MESH_FACES "
                              f"({MAX_MESH_FACES:,}) faces in all", s)


def mesh_from_table(read: Reader, key: str, data, base_dir: Path, faces_left: int) -> Mesh:
    """One mesh table of ``[meshes]``, built: vertices in the coordinate range, faces indexing them.

    Parameters
    ----------
    read : Reader
        The reader of the scene document.
    key, data : str, dict
        The mesh's name (``meshes.<key>``) and its table.
    base_dir : Path
        The scene file's folder, where a mesh file lies.
    faces_left : int
        How many faces the meshes read before this one leave of ``MAX_MESH_FACES``.

    Returns
    -------
    Mesh

    Examples
    --------
    >>> cube = mesh_from_table(Reader("s.toml"), "box", {"primitive": "cube"}, Path("."), 100)
    >>> cube.vertices.shape, cube.faces.shape
    ((8, 3), (12, 3))
    """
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


def _mesh_file(read: Reader, base_dir: Path, relative: str, field: str):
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
