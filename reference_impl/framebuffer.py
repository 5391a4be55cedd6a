"""The framebuffer contract every renderer's output is converted to.

See docs/conventions.md, "The framebuffer".
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import overload

import numpy as np


class _EdgesOfTriangles:
    """The ``edges`` field of a RenderResult: as given, or else, when ``triangles`` are known,
    made from them when first read (a fine mesh's edges are tens of MB that a render for its
    colours alone, a benchmark's, never reads)."""

    def __set_name__(self, owner, name):
        self.slot = "_" + name

    @overload
    def __get__(self, result: None, owner: type) -> None: ...

    @overload
    def __get__(self, result: "RenderResult", owner: type) -> np.ndarray | None: ...

    def __get__(self, result, owner=None):
        if result is None:
            return None                         # the field's default
        edges = result.__dict__.get(self.slot)
        if edges is None and result.triangles is not None:
            edges = result.__dict__[self.slot] = triangle_edges(result.triangles)
        return edges

    def __set__(self, result: "RenderResult", edges: np.ndarray | None) -> None:
        result.__dict__[self.slot] = edges


def triangle_edges(triangles) -> np.ndarray:
    """The (3T, 2, 2) edges of (T, 3, 2) triangles, corner k to corner k + 1.

    >>> triangle_edges(np.array([[[0., 0], [1, 0], [0, 1]]]))[:, :, 0].tolist()   # the x's
    [[0.0, 1.0], [1.0, 0.0], [0.0, 0.0]]
    """
    triangles = np.asarray(triangles, np.float64)
    edges = np.empty((len(triangles), 3, 2, 2))
    edges[:, :, 0] = triangles
    edges[:, :2, 1], edges[:, 2, 1] = triangles[:, 1:], triangles[:, 0]
    return edges.reshape(-1, 2, 2)


@dataclass
class RenderResult:
    """One rendered image; row 0 is the top row.

    color   : (H, W, 3) float32 linear RGB in [0, 1]
    depth   : (H, W) float32 positive eye-space z (along the view axis), inf where nothing was hit
    ids     : (H, W) int32 index of the visible object instance, -1 for background
    normals : (H, W, 3) float32 world-space unit normals of the visible surface, or None
    edges   : (E, 2, 2) float64 screen-space end points (x, y) of the projected triangle edges,
              or None; metrics use them to tell pixels on an edge from the others. Left out,
              they are those of ``triangles`` (made when first read)
    triangles : (T, 3, 2) float64 screen-space corners (x, y) of the triangles rasterised (after
              culling and clipping), or None; the harness decides from them which side of an
              edge a pixel centre lies on where the geometry decides it exactly
    """
    color: np.ndarray
    depth: np.ndarray
    ids: np.ndarray
    normals: np.ndarray | None = None
    edges: _EdgesOfTriangles = _EdgesOfTriangles()      # an array or None, see the docstring
    triangles: np.ndarray | None = None

    @property
    def coverage(self) -> np.ndarray:
        return self.ids >= 0
