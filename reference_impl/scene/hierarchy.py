"""The ``[[nodes]]`` of a scene file: the scene graph (SCENE-01, SCENE-02) and its transforms.

Each node names an earlier node as its ``parent`` (or hangs below the root), places itself by a
list of transform steps multiplied in the order written (the last acts first), and may draw a
mesh with a material and a shading mode, or ``instance`` an earlier node's whole subtree: the
graph is a DAG. The nodes are read in one pass and the drawn occurrences counted without
expanding the instances, so that loading is linear in the number of nodes whatever the depth;
``MAX_NODES`` and ``MAX_INSTANCES`` of ``reference_impl.limits`` bound both.
"""
from __future__ import annotations

import numpy as np

from reference_impl import limits
from reference_impl.geometry import transforms as tf
from reference_impl.limits import MAX_COORDINATE
from reference_impl.scene.model import SHADING_MODES, Node
from reference_impl.scene.reading import COORDINATE, Reader

MAX_OCCURRENCES = limits.MAX_INSTANCES      # the loader's name for it (reference_impl.limits)


def _transform(read: Reader, steps, field: str) -> np.ndarray:
    """A list of steps, multiplied in the order written: [A, B] means A @ B, so B acts first."""
    matrix = np.eye(4)
    for i, step in enumerate(read.list_of_tables(steps, field)):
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


def nodes_from_list(read: Reader, entries: list, meshes: dict,
                    materials: dict) -> tuple[Node, int]:
    """Build the graph; ``parent`` names an earlier node, or is absent for a child of the root.

    Parameters
    ----------
    read : Reader
        The reader of the scene document.
    entries : list
        The ``nodes`` list of tables, in file order.
    meshes, materials : dict
        The meshes and materials already read, by name, which the nodes refer to.

    Returns
    -------
    (root, triangles)
        The root node (``"<root>"``), and the number of triangle instances (the faces of every
        drawn occurrence of a mesh, instances expanded).

    Notes
    -----
    ``instance`` names an earlier node whose whole subtree this node draws again (SCENE-02): the
    same node object becomes a child of this node too, so the graph is a DAG. One pass over the
    list, with a dict of the nodes by name: linear in the number of nodes, whatever the depth of
    the graph.

    Examples
    --------
    >>> from reference_impl.scene.model import Mesh
    >>> tri = Mesh("tri", np.eye(3), np.array([[0, 1, 2]]))
    >>> root, triangles = nodes_from_list(Reader("s.toml"), [
    ...     {"name": "a", "mesh": "tri"}, {"name": "b", "instance": "a"}], {"tri": tri},
    ...     {"default": None})
    >>> [child.name for child in root.children], triangles
    (['a', 'b'], 2)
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


def _check_occurrences(read: Reader, root: Node, meshes: dict) -> int:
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
