"""Screen-space polygons for the object-order algorithms (painter HSR-02, BSP tree HSR-03).

Every visibility stage receives what the Z-buffer receives (``pipeline.render``'s ``rasterize``
argument): screen corners (x right, y down), and per corner ``1/w`` and ``d/w`` (d = eye depth).
The object-order algorithms need planes and "which side of a plane" tests. They work in the
course's window coordinates with a pseudo-depth

    z_s = d/w - 1/w = (d - 1) / w,

an affine function of ``1/w`` and ``d/w``, hence affine in screen space across each triangle: a
triangle stays a plane in (x, y, z_s). For a perspective (w = d) z_s = 1 - 1/d, for a parallel
projection (w = 1) z_s = d - 1: both increase with depth, so in this space the view is a parallel
projection along +z_s (the eye at z_s = -inf) and "nearer" is "smaller z_s".

A polygon here is a :class:`Piece`: a convex polygon cut out of one input triangle (its
``source``) by the planes of others. Its pixels are those the Z-buffer's coverage test gives to
the source triangle (pixel centres, top-left rule) that also lie on the kept side of each cut
line, so that the pieces of a triangle tile exactly the pixels of the triangle: splitting never
adds nor loses a pixel (``painting`` paints pieces in a given order).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from reference_impl.raster.triangles import Edges

# Relative tolerance of the plane-side tests. A vertex on a plane (a shared vertex, a coplanar
# neighbour) leaves a residual of a few units of rounding of the terms A x + B y + C - z (measured
# on the scene suite: at most 3e-16 of their magnitude); 1e-12 of it calls such a vertex "on the
# plane" with a margin of 3000, while a polygon that really crosses a plane by more than 1e-12 of
# the magnitude is still seen to cross it.
SIDE_TOLERANCE = 1e-12


@dataclass
class Piece:
    """A convex polygon of one source triangle, in (x, y, z_s)."""
    source: int                    # index of the input triangle it was cut from
    points: np.ndarray             # (k, 3) vertices (x, y, z_s), in order around the polygon
    cuts: tuple = ()               # ((a, b, c, strict), ...): keep a x + b y + c > 0 (>= 0 if
    #                                not strict) at a pixel centre
    moved: int = field(default=0, compare=False)   # times moved ahead in the painter's list

    @property
    def lo(self) -> np.ndarray:
        return self.points.min(axis=0)

    @property
    def hi(self) -> np.ndarray:
        return self.points.max(axis=0)


@dataclass
class Planes:
    """The plane z_s = A x + B y + C of each input triangle, and the triangles themselves."""
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    screen: np.ndarray             # (T, 3, 2)
    z: np.ndarray                  # (T, 3) pseudo-depth of each corner

    def side(self, t, points) -> np.ndarray:
        """Signed distance along z_s of ``points`` (..., 3) from triangle t's plane: > 0 behind it
        (farther from the eye), < 0 in front, 0 on it (within SIDE_TOLERANCE)."""
        return self.side_of(t, points[..., 0], points[..., 1], points[..., 2])

    def side_of(self, t, x, y, z) -> np.ndarray:
        """:meth:`side` of the points with coordinates ``x``, ``y``, ``z`` (arrays of one
        shape): contiguous coordinates, gathered once, serve several planes faster."""
        ax, by, c = self.a[t] * x, self.b[t] * y, self.c[t]
        value = z - ax - by - c
        scale = np.abs(z) + np.abs(ax) + np.abs(by) + np.abs(c)
        return np.where(np.abs(value) <= SIDE_TOLERANCE * scale, 0.0, value)


class PieceTable:
    """Pieces as arrays (extents, sources, vertices padded by repeating the first one), numbered
    in order of appearance, for the vectorised versions."""

    def __init__(self, pieces: list):
        self.pieces, self.number = pieces, {id(piece): i for i, piece in enumerate(pieces)}
        self.lo = np.array([piece.lo for piece in pieces]).reshape(-1, 3)
        self.hi = np.array([piece.hi for piece in pieces]).reshape(-1, 3)
        self.source = np.array([piece.source for piece in pieces], np.int64)
        self.points = self._padded(pieces, 3)

    @staticmethod
    def _padded(pieces, size):
        return np.array([np.concatenate([q.points, np.repeat(q.points[:1], size - len(q.points),
                                                             axis=0)])
                         for q in pieces]).reshape(-1, size, 3)

    def renumber(self, listed: list) -> np.ndarray:
        """Add the pieces of ``listed`` not numbered yet (after a split); return its numbers."""
        new = [piece for piece in listed if id(piece) not in self.number]
        if new:
            size = max(self.points.shape[1], *(len(piece.points) for piece in new))
            if size > self.points.shape[1]:
                self.points = self._padded(self.pieces, size)
            for piece in new:
                self.number[id(piece)] = len(self.pieces)
                self.pieces.append(piece)
            self.lo = np.concatenate([self.lo, [piece.lo for piece in new]])
            self.hi = np.concatenate([self.hi, [piece.hi for piece in new]])
            self.source = np.concatenate([self.source, [piece.source for piece in new]])
            self.points = np.concatenate([self.points, self._padded(new, size)])
        return np.array([self.number[id(piece)] for piece in listed], np.int64)


def pseudo_depth(inv_w, depth_over_w) -> np.ndarray:
    """The course's window depth z_s = d/w - 1/w: affine in screen space, increasing with depth.

    Examples
    --------
    >>> pseudo_depth(np.array([1 / 2, 1 / 4]), np.array([1.0, 1.0])).tolist()   # perspective
    [0.5, 0.75]
    >>> pseudo_depth(np.array([1.0, 1.0]), np.array([2.0, 4.0])).tolist()       # parallel
    [1.0, 3.0]
    """
    return np.asarray(depth_over_w, float) - np.asarray(inv_w, float)


def triangle_planes(screen, inv_w, depth_over_w) -> Planes:
    """The plane z_s = A x + B y + C of each triangle in window coordinates (x, y, z_s).

    A degenerate triangle (no area on the screen) has no such plane: its A, B, C are not finite.

    Examples
    --------
    >>> screen = np.array([[[0, 0], [4, 0], [0, 4]]], float)
    >>> planes = triangle_planes(screen, np.ones((1, 3)), np.array([[2.0, 4.0, 6.0]]))
    >>> float(planes.a[0]), float(planes.b[0]), float(planes.c[0])      # z_s = x / 2 + y + 1
    (0.5, 1.0, 1.0)
    """
    screen = np.asarray(screen, float)
    z = pseudo_depth(inv_w, depth_over_w)
    p = np.concatenate([screen, z[..., None]], axis=-1)
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b = -normal[:, 0] / normal[:, 2], -normal[:, 1] / normal[:, 2]
    c = p[:, 0, 2] - a * p[:, 0, 0] - b * p[:, 0, 1]
    return Planes(a, b, c, screen, z)


def triangle_pieces(screen, inv_w, depth_over_w):
    """One :class:`Piece` per triangle that covers some area, and the triangles' planes.

    Examples
    --------
    >>> screen = np.array([[[0, 0], [4, 0], [0, 4]], [[1, 1], [1, 1], [1, 1]]], float)
    >>> pieces, planes = triangle_pieces(screen, np.ones((2, 3)), np.full((2, 3), 2.0))
    >>> [p.source for p in pieces], float(planes.c[0])
    ([0], 1.0)
    """
    planes = triangle_planes(screen, inv_w, depth_over_w)
    p = np.concatenate([planes.screen, planes.z[..., None]], axis=-1)
    area = Edges.of(planes.screen).area
    return [Piece(int(t), p[t]) for t in np.flatnonzero(area > 0)], planes


def split(piece: Piece, planes: Planes, t: int):
    """Cut ``piece`` by the plane of triangle ``t``: (part behind it, part in front of it).

    The cut line on the screen is where the two planes meet, G(x, y) = z_piece - z_t = 0; the
    part behind keeps G >= 0, the part in front G < 0, so a pixel centre on the line goes to
    exactly one part. Either part is None when the piece does not cross the plane.

    Examples
    --------
    >>> screen = np.array([[[0, 0], [8, 0], [0, 8]], [[0, 0], [8, 0], [0, 8]]], float)
    >>> dw = np.array([[2.0, 4.0, 2.0], [3.0, 3.0, 3.0]])       # a slope and a flat plane
    >>> pieces, planes = triangle_pieces(screen, np.ones((2, 3)), dw)
    >>> behind, front = split(pieces[0], planes, 1)
    >>> behind.points[:, 0].round(6).tolist(), front.points[:, 0].round(6).tolist()
    ([4.0, 8.0, 4.0], [0.0, 4.0, 4.0, 0.0])
    """
    s = planes.side(t, piece.points)
    if not (s > 0).any():
        return None, piece
    if not (s < 0).any():
        return piece, None
    s_own = piece.source
    cut = (planes.a[s_own] - planes.a[t], planes.b[s_own] - planes.b[t],
           planes.c[s_own] - planes.c[t])
    behind: list[np.ndarray] = []
    front: list[np.ndarray] = []
    points = piece.points
    for k in range(len(points)):          # Sutherland-Hodgman against the plane, both halves
        p, q, sp, sq = points[k], points[(k + 1) % len(points)], s[k], s[(k + 1) % len(points)]
        (behind if sp >= 0 else front).append(p)
        if (sp > 0 and sq < 0) or (sp < 0 and sq > 0):
            crossing = p + (sp / (sp - sq)) * (q - p)
            behind.append(crossing)
            front.append(crossing)
    return (Piece(piece.source, np.array(behind), piece.cuts + ((*cut, False),)),
            Piece(piece.source, np.array(front),
                  piece.cuts + ((-cut[0], -cut[1], -cut[2], True),)))


def any_vertex(mask: np.ndarray) -> np.ndarray:
    """``mask.any(axis=1)`` of an (n, k) mask over the vertices of n polygons, a few each.

    The columns or-ed one after the other: numpy's reduction over an axis of 3 takes about 15
    times as long on the thousands of pieces a BSP node sorts.

    >>> any_vertex(np.array([[True, False, False], [False, False, False]])).tolist()
    [True, False]
    """
    out = mask[:, 0].copy()
    for column in range(1, mask.shape[1]):
        out |= mask[:, column]
    return out


def all_vertices(mask: np.ndarray) -> np.ndarray:
    """``mask.all(axis=1)`` of an (n, k) mask, as :func:`any_vertex`.

    >>> all_vertices(np.array([[True, True, True], [True, False, True]])).tolist()
    [True, False]
    """
    out = mask[:, 0].copy()
    for column in range(1, mask.shape[1]):
        out &= mask[:, column]
    return out
