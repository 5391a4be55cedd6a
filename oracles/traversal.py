"""The adapters' own walk over the scene graph: which node occurrence gets which id.

The contract (README, "Conventions"): ids number the drawable occurrences (nodes with a mesh) in
depth-first order, a node before its children, children in file order; a node shared by two
parents (``instance``, a DAG) is met once per path, and each meeting is an occurrence of its
own. This module says nothing of transforms: each adapter builds its renderer's node for every
occurrence (``enter``), from the node's steps, with its renderer's API.
"""
from __future__ import annotations

from typing import Callable, TypeVar

from reference_impl.scene.model import Node

Handle = TypeVar("Handle")


def walk(root: Node,
         enter: Callable[[Node, Handle | None], Handle]) -> list[tuple[int, Node, Handle]]:
    """Call ``enter(node, parent_handle)`` for every occurrence, parents first, depth first.

    ``enter`` returns the renderer's handle for that occurrence (a pyrender node, a VTK
    transform), which its children receive as ``parent_handle`` (``None`` for the root). Returns
    ``(id, node, handle)`` for the occurrences that draw a mesh, ids in the contract's order. The
    stack is explicit so that a deep hierarchy cannot exhaust Python's recursion limit.

    >>> leaf = Node("leaf", mesh="m")
    >>> root = Node("<root>", children=[Node("a", children=[leaf]), Node("b", children=[leaf])])
    >>> found = walk(root, lambda node, parent: (parent or "") + "/" + node.name)
    >>> [(i, node.name, path) for i, node, path in found]
    [(0, 'leaf', '/<root>/a/leaf'), (1, 'leaf', '/<root>/b/leaf')]
    """
    drawn: list[tuple[int, Node, Handle]] = []
    stack: list[tuple[Node, Handle | None]] = [(root, None)]
    while stack:
        node, parent = stack.pop()
        handle = enter(node, parent)
        if node.mesh is not None:
            drawn.append((len(drawn), node, handle))
        stack.extend((child, handle) for child in reversed(node.children))   # file order
    return drawn


def mesh_key(node: Node) -> str:
    """The mesh of a node that :func:`walk` returned (it returns only nodes with one).

    >>> mesh_key(Node("leaf", mesh="m"))
    'm'
    """
    if node.mesh is None:
        raise ValueError(f"node {node.name!r} draws no mesh")
    return node.mesh
