"""CLIP-06: the three moments of clipping ("trois approches" of the course).

- Before conversion ("AVANT LA CONVERSION : calcul analytique des intersections avec la frontière
  de la région de découpage, abordable pour des formes simples"): the region's edges become
  half-spaces in clip space, and the triangles are cut against them like against the view
  volume (Sutherland-Hodgman, :mod:`reference_impl.clip.homogeneous`); only convex regions.
- During conversion ("PENDANT : on construit un masque de la région puis on vérifie que chaque
  pixel devant être allumé y figure"): :func:`region_mask`, tested by the rasteriser for every
  fragment; any region (OpenGL's scissor for a rectangle, its stencil buffer for the rest).
- After conversion ("APRÈS : on convertit tout l'objet dans un espace mémoire temporaire puis on
  copie le sous-ensemble d'intérêt"): :func:`copy_window` of a full off-screen render.

A pixel is in the region when its centre is: a rectangle's sides lie on pixel boundaries (whole
numbers), so no centre is ever on one; a polygon's centres are classified by the even-odd rule.
The three moments then give the same pixels (tested), up to the rounding of the clipped corners
for the analytic one.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError
from reference_impl.framebuffer import RenderResult
from reference_impl.raster.point_in_polygon import point_in_polygon_crossings
from reference_impl.raster.polygon_shape import is_convex, polygon_orientation
from reference_impl.scene.model import ClipRegion

CLIP_MOMENTS = ("before", "during", "after")


def region_mask(region: ClipRegion, width: int, height: int) -> np.ndarray:
    """(H, W) bool: the pixels whose centre lies in the region.

    >>> region_mask(ClipRegion("rectangle", rectangle=(1, 0, 3, 1)), 4, 2).astype(int).tolist()
    [[0, 1, 1, 0], [0, 0, 0, 0]]
    >>> triangle = ClipRegion("polygon", polygon=((0, 0), (4, 0), (0, 2)))
    >>> region_mask(triangle, 4, 2).astype(int).tolist()
    [[1, 1, 1, 0], [1, 0, 0, 0]]
    """
    if region.kind == "rectangle":
        assert region.rectangle is not None, "a rectangle region has its rectangle"
        c0, r0, c1, r1 = region.rectangle
        mask = np.zeros((height, width), bool)
        mask[max(r0, 0):max(r1, 0), max(c0, 0):max(c1, 0)] = True
        return mask
    rows, cols = np.mgrid[0:height, 0:width]
    centres = np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5], axis=1)
    return point_in_polygon_crossings(centres, np.asarray(region.polygon, float)).reshape(
        height, width)


def region_planes(region: ClipRegion, width: int, height: int) -> np.ndarray:
    """(K, 4) clip-space half-spaces ``plane . (x, y, z, w) >= 0`` bounding a convex region.

    A screen half-plane ``a x_s + b y_s + c >= 0`` with ``x_s = (x / w + 1) W / 2`` and
    ``y_s = (1 - y / w) H / 2`` becomes, multiplied by w > 0 (the near plane is cut first),
    ``(a W / 2, -b H / 2, 0, a W / 2 + b H / 2 + c)``.

    >>> region_planes(ClipRegion("rectangle", rectangle=(0, 0, 4, 2)), 4, 2).tolist()[0]  # x_s >= 0
    [2.0, 0.0, 0.0, 2.0]
    """
    if region.kind == "rectangle":
        assert region.rectangle is not None, "a rectangle region has its rectangle"
        c0, r0, c1, r1 = region.rectangle
        lines = [(1, 0, -c0), (-1, 0, c1), (0, 1, -r0), (0, -1, r1)]
    else:
        vertices = np.asarray(region.polygon, float)
        if not is_convex(vertices):
            raise InvalidInputError("clip region: analytic clipping (before conversion) needs a "
                                    "convex polygon; clip during or after conversion instead")
        # inside on the left of each edge in a y-up frame for a counter-clockwise polygon
        sign = polygon_orientation(vertices)
        lines = []
        for (x0, y0), (x1, y1) in zip(vertices, np.roll(vertices, -1, axis=0)):
            a, b = -(y1 - y0) * sign, (x1 - x0) * sign        # inward normal (a, b)
            lines.append((a, b, -(a * x0 + b * y0)))
    return np.array([[a * width / 2, -b * height / 2, 0.0, a * width / 2 + b * height / 2 + c]
                     for a, b, c in lines], dtype=np.float64)


def copy_window(full: RenderResult, mask: np.ndarray, background) -> RenderResult:
    """The region of an off-screen render copied onto a cleared framebuffer (after conversion).

    >>> full = RenderResult(np.ones((1, 2, 3), np.float32), np.ones((1, 2), np.float32),
    ...                     np.zeros((1, 2), np.int32))
    >>> copy_window(full, np.array([[True, False]]), (0, 0, 0)).ids.tolist()
    [[0, -1]]
    """
    color = np.empty_like(full.color)
    color[:] = background
    color[mask] = full.color[mask]
    depth = np.where(mask, full.depth, np.inf).astype(full.depth.dtype)
    ids = np.where(mask, full.ids, -1).astype(full.ids.dtype)
    normals = None if full.normals is None else np.where(mask[..., None], full.normals, 0)
    triangle_ids = (None if full.triangle_ids is None
                    else np.where(mask, full.triangle_ids, -1).astype(full.triangle_ids.dtype))
    return RenderResult(color, depth, ids, normals, full.edges, triangle_ids=triangle_ids)
