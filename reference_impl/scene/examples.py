"""Small scenes built in code, for the examples of the documentation (doctests).

Each is the smallest scene that shows a stage at work; the suite's scenes are in ``scenes/``.
"""
from __future__ import annotations

import numpy as np

from reference_impl.scene.model import Camera, Light, Material, Mesh, Node, Scene


def one_triangle(shading: str = "flat", size: int = 4) -> Scene:
    """A right triangle with corners (0, 0, 0), (1, 0, 0), (0, 1, 0), facing an orthographic
    camera on +z (half-height 1), in a ``size``-square image, lit by an ambient light of
    intensity 0.5 only: every lit point shows ``0.5 * C`` with C = (1, 0.5, 0).

    >>> scene = one_triangle()
    >>> scene.meshes["triangle"].faces.tolist(), scene.camera.type
    ([[0, 1, 2]], 'orthographic')
    """
    mesh = Mesh("triangle", np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
    node = Node("triangle", mesh="triangle", material="clay", shading=shading)
    return Scene(size, size, Camera("orthographic", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0), ymag=1.0),
                 Node("root", children=[node]), {"triangle": mesh},
                 {"clay": Material("clay", color=(1.0, 0.5, 0.0), ambient=1.0)},
                 [Light("ambient", intensity=0.5)], name="one_triangle")
