"""The framebuffer contract every renderer's output is converted to.

See docs/conventions.md, "The framebuffer".
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import overload

import numpy as np


@dataclass(frozen=True)
class Later:
    """A RenderResult field given as what makes it: ``function(*args)``, called when the field
    is first read, its result kept. A fine mesh's edges or a large image's normals are tens of
    MB that a render read for its colours alone (a benchmark's) never needs.

    >>> result = RenderResult(np.zeros((1, 1, 3)), np.ones((1, 1)), np.zeros((1, 1), np.int32),
    ...                       normals=Later(np.full, ((1, 1, 3), 0.5)))
    >>> result.normals.tolist()
    [[[0.5, 0.5, 0.5]]]
    """
    function: Callable[..., np.ndarray]
    args: tuple = ()


class _MadeWhenRead:
    """A RenderResult field that may be given as a :class:`Later`."""

    def __set_name__(self, owner, name):
        self.slot = "_" + name

    @overload
    def __get__(self, result: None, owner: type) -> None: ...

    @overload
    def __get__(self, result: "RenderResult", owner: type) -> np.ndarray | None: ...

    def __get__(self, result, owner=None):
        if result is None:
            return None                         # the field's default
        value = result.__dict__.get(self.slot)
        if isinstance(value, Later):
            value = result.__dict__[self.slot] = value.function(*value.args)
        return value

    def __set__(self, result: "RenderResult", value: np.ndarray | Later | None) -> None:
        result.__dict__[self.slot] = value


@dataclass
class RenderResult:
    """One rendered image; row 0 is the top row.

    color   : (H, W, 3) float32 linear RGB in [0, 1]
    depth   : (H, W) float32 positive eye-space z (along the view axis), inf where nothing was hit
    ids     : (H, W) int32 index of the visible object instance, -1 for background
    normals : (H, W, 3) float32 world-space unit normals of the visible surface, or None
    edges   : (E, 2, 2) float64 screen-space end points (x, y) of the projected triangle edges,
              or None; metrics use them to tell pixels on an edge from the others
    triangles : (T, 3, 2) float64 screen-space corners (x, y) of the triangles rasterised (after
              culling and clipping), or None; the harness decides from them which side of an
              edge a pixel centre lies on where the geometry decides it exactly
    triangle_ids : (H, W) int32 index of the visible triangle in its mesh's ``faces`` (with
              ``ids``, the instance, it names the primitive seen), -1 for background, or None
              where the renderer cannot say which triangle it drew
    triangle_keys : (T, 2) int64 (instance id, index in the mesh's faces) of each row of
              ``triangles`` (a triangle cut by clipping gives several rows), or None; the harness
              finds from it the screen edges of any triangle an oracle shows
    triangle_planes : (T, 3, 2) float64 (1/w, eye depth / w) at each corner of ``triangles``,
              or None: the eye depth at any screen point (x, y) of a row, with the corners'
              barycentric weights l, is sum(l depth/w) / sum(l 1/w), the Z-buffer's own

    ``normals``, ``edges``, ``triangle_ids``, ``triangle_keys`` and ``triangle_planes`` may be
    given as a :class:`Later`, made when first read.
    """
    color: np.ndarray
    depth: np.ndarray
    ids: np.ndarray
    normals: _MadeWhenRead = _MadeWhenRead()        # (these two: an array, None or a Later)
    edges: _MadeWhenRead = _MadeWhenRead()
    triangles: np.ndarray | None = None
    triangle_ids: _MadeWhenRead = _MadeWhenRead()
    triangle_keys: _MadeWhenRead = _MadeWhenRead()
    triangle_planes: _MadeWhenRead = _MadeWhenRead()

    @property
    def coverage(self) -> np.ndarray:
        return self.ids >= 0
