"""Painting pieces in a given order (the object-order algorithms: painter HSR-02, BSP tree
HSR-03): each pixel shows the last piece painted over it.

A piece (``polygons.Piece``) covers the pixels that the Z-buffer's coverage test gives to its
source triangle (pixel centres, top-left rule) and that lie on the kept side of each of its cut
lines. A painted pixel shows the source triangle with the depth and weights the Z-buffer computes
(``buffers.show``), so that an algorithm agrees with the Z-buffer wherever it picks the same
triangle.
"""
from __future__ import annotations

import numpy as np

from reference_impl.raster.triangles import Edges, fragment_chunks, pixel_bounds
from reference_impl.visibility.buffers import centre_weights, show
from reference_impl.visibility.polygons import Piece, Planes
from reference_impl.visibility.stage import DepthBuffers
from reference_impl.visibility.zbuffer import empty_buffers


def _keeps(cuts, px, py) -> np.ndarray:
    """Which pixel centres (px, py) are on the kept side of every cut line."""
    keep = np.ones(len(px), bool)
    for a, b, c, strict in cuts:
        value = a * px + b * py + c
        keep &= (value > 0) if strict else (value >= 0)
    return keep


def paint_simple(order, planes: Planes, inv_w, depth_over_w, width: int, height: int,
                 front_to_back: bool = False) -> DepthBuffers:
    """The course's painting: piece after piece, each pixel overwritten (back to front).

    With ``front_to_back`` the pieces come nearest first and a pixel is written only once.
    """
    buffers = empty_buffers(width, height)
    screen = planes.screen
    edges = Edges.of(screen)
    c0, c1, r0, r1 = pixel_bounds(screen, width, height)
    written = np.zeros((height, width), bool)
    for piece in order:
        t = piece.source
        rows, cols = (g.ravel() for g in np.mgrid[r0[t]:r1[t], c0[t]:c1[t]])
        lam, inside = centre_weights(edges, t, rows, cols)
        inside &= _keeps(piece.cuts, cols + 0.5, rows + 0.5)
        if front_to_back:
            inside &= ~written[rows, cols]
        # A piece's pixels are distinct: written together, each takes what it would alone.
        rows, cols = rows[inside], cols[inside]
        written[rows, cols] = True
        show(buffers, rows, cols, t, lam[inside], inv_w, depth_over_w)
    return buffers


def paint(order, planes: Planes, inv_w, depth_over_w, width: int, height: int) -> DepthBuffers:
    """Vectorised painting, same result as :func:`paint_simple` for a back-to-front ``order``.

    Each pixel keeps the fragment of the last piece painted over it: the Z-buffer's fragments of
    the source triangles, each given to the piece of its source whose cuts keep it, then a
    scatter-maximum of the pieces' rank in the painting order.
    """
    buffers = empty_buffers(width, height)
    if not order:
        return buffers
    screen = planes.screen
    rank_of_source = np.full(len(screen), -1, np.int64)
    split_sources: dict[int, list[tuple[int, Piece]]] = {}
    for rank, piece in enumerate(order):
        if piece.cuts:
            split_sources.setdefault(piece.source, []).append((rank, piece))
        else:
            rank_of_source[piece.source] = rank
    drawn = np.zeros(len(screen), bool)
    drawn[[piece.source for piece in order]] = True
    # Only the drawn triangles' fragments: move the others off screen (they cover no pixel).
    hidden = np.where(drawn[:, None, None], screen, -8.0)
    best_rank = np.full(width * height, -1, np.int64)
    best_lam = np.zeros((width * height, 3))
    best_triangle = buffers.triangle.reshape(-1)
    for pixel, triangle, lam in fragment_chunks(hidden, width, height):
        rank = rank_of_source[triangle]
        for source, parts in split_sources.items():
            mine = np.flatnonzero(triangle == source)
            if not len(mine):
                continue
            px = pixel[mine] % width + 0.5
            py = pixel[mine] // width + 0.5
            for part_rank, part in parts:
                rank[mine[_keeps(part.cuts, px, py)]] = part_rank
        top = best_rank.copy()
        np.maximum.at(top, pixel, rank)
        win = np.flatnonzero((rank == top[pixel]) & (rank >= 0))
        best_rank[pixel[win]], best_triangle[pixel[win]] = rank[win], triangle[win]
        best_lam[pixel[win]] = lam[win]
    hit = np.flatnonzero(best_triangle >= 0)
    rows, cols = np.divmod(hit, width)
    show(buffers, rows, cols, best_triangle[hit], best_lam[hit], inv_w, depth_over_w)
    return buffers
