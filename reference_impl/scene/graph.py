"""SCENE-01..03: traversing the scene graph with a transform stack.

The world transform of a leaf is the product of the arc transforms along its path from the root
(the course's house: ``Tm . Tg . Tga``). The traversal keeps a stack ("pile de transformations"):
entering a node pushes ``top @ parent_from_node``, leaving it pops.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reference_impl.scene.model import Node, Scene


@dataclass(frozen=True)
class Instance:
    """One drawable occurrence of a mesh: its id is its index in traversal order."""
    id: int
    path: tuple[str, ...]
    world_from_object: np.ndarray
    mesh: str
    material: str
    shading: str


def instances(scene: Scene) -> list[Instance]:
    """Every node with a mesh, depth first in file order, with its world transform (SCENE-03).

    The stack holds (node, path, world_from_parent); it is explicit so that a deep hierarchy
    cannot exhaust Python's recursion limit.
    """
    found: list[Instance] = []
    stack: list[tuple[Node, tuple[str, ...], np.ndarray]] = [(scene.root, (), np.eye(4))]
    while stack:
        node, path, world_from_parent = stack.pop()
        world_from_node = world_from_parent @ node.parent_from_node
        if node.mesh is not None:
            found.append(Instance(len(found), path, world_from_node, node.mesh, node.material,
                                  node.shading))
        for child in reversed(node.children):        # reversed: pop them in file order
            stack.append((child, path + (child.name,), world_from_node))
    return found
