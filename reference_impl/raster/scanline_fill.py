"""FILL-05: scan-line polygon fill with the course's edge table (SI) and active edge list (LCA).

Coordinate convention (scikit-image's, so that ``skimage.draw.polygon`` compares directly)
-----------------------------------------------------------------------------------------
- The polygon's vertices are given as float ``(row, col)`` coordinates, ``rows[i], cols[i]``.
- Pixel ``(r, c)`` is filled when the *point* ``(row = r, col = c)`` is inside the polygon:
  pixel centres sit at integer coordinates. docs/conventions.md puts the centre of pixel
  ``(r, c)`` at ``x = c + 0.5, y = r + 0.5`` instead; a polygon given in those continuous
  coordinates is filled with ``polygon(y - 0.5, x - 0.5)`` (a shift by half a pixel, nothing
  else changes).
- In the course's terms the scan lines are the rows (``y = row``, growing downwards on screen)
  and ``x = col``.
- Inside/outside: the parity (even-odd) rule, as the course: self-intersecting polygons are
  allowed, and regions crossed an even number of times are holes.
- Boundary conflicts ("gestion des conflits frontaliers: on prend les points intérieurs au
  polygone pour éviter les chevauchements"): spans keep the pixels inside, so a span from
  ``x_left`` to ``x_right`` fills the columns ``x_left <= c < x_right``, and an edge covers
  the rows ``y_low <= r < y_high``. Exactly: pixel ``(r, c)`` is filled when the point
  ``(r + e, c + e')`` is inside, for infinitesimal ``0 < e << e'``. So a centre exactly on the
  boundary is filled only where the interior lies towards higher columns (a left edge) or,
  along a horizontal edge or at a vertex, towards higher rows then columns: on screen, top and
  left edges are filled, bottom and right edges are not (the top-left rule), and a vertex is
  filled only when the interior lies just below-right of it. Two polygons sharing an edge never
  both fill its pixels and leave no gap. scikit-image fills the closed polygon instead (all
  its boundary centres are filled): the conformance report counts that difference.
- This is exactly the FILL-03 crossing test of :mod:`reference_impl.raster.point_in_polygon`
  applied to every pixel centre: both use its ``crossing_x``.
- Output: pixels with negative indices are never returned (as scikit-image, so that ``rr, cc``
  index an image directly); with ``shape`` the pixels are clipped to ``0 <= r < shape[0]``,
  ``0 <= c < shape[1]``. Fewer than 3 vertices (zero area) fill nothing.
- Limits: the scanned bounding box (after clipping) may hold at most ``MAX_PIXELS = 2**25``
  pixels and the polygon may cross the scan lines at most ``MAX_CROSSINGS = 2**25`` times;
  beyond that an :class:`InvalidInputError` asks for ``shape``. Coordinates beyond
  ``MAX_EXACT_COORDINATE`` (2**52) in magnitude are refused (exactness of the limit cases, see
  ``point_in_polygon`` and ``reference_impl.limits``).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array, integer_scalar
from reference_impl.raster._checks import check_exact_magnitude
from reference_impl.raster.point_in_polygon import crossing_x, edges_low_high

MAX_PIXELS = 1 << 25
MAX_CROSSINGS = 1 << 25


class EdgeEntry(NamedTuple):
    """One edge of the course's edge table SI: ``ymax, xmin, dx/dy``, plus what makes it exact.

    ``xmin`` is the course's name for the x of the edge's *lower* end (smaller y), not the
    smaller x. The crossing at scan line y is ``xmin + (y - ymin) * dx / dy``, evaluated in
    closed form by ``x_at`` rather than by adding ``dx/dy`` line after line: the sum of rounded
    increments drifts, and a pixel centre exactly on an edge would then land on the wrong side.
    """

    ymax: float
    xmin: float
    dxdy: float
    ymin: float
    dx: float
    dy: float

    def x_at(self, y: float) -> float:
        return float(crossing_x(self.xmin, self.ymin, self.dx, self.dy, float(y)))


def _as_polygon(rows, cols) -> tuple[np.ndarray, np.ndarray]:
    r = finite_array(rows, "rows")
    c = finite_array(cols, "cols")
    if r.ndim != 1 or c.ndim != 1 or r.shape != c.shape:
        raise InvalidInputError(f"rows, cols: expected two 1-D arrays of the same length, got "
                                f"shapes {r.shape} and {c.shape}")
    return check_exact_magnitude(r, "rows"), check_exact_magnitude(c, "cols")


def _as_shape(shape) -> tuple[int, int] | None:
    if shape is None:
        return None
    if np.ndim(shape) != 1 or len(shape) < 2:
        raise InvalidInputError(f"shape: expected (rows, cols, ...), got {shape!r}")
    height, width = (integer_scalar(n, "shape") for n in shape[:2])
    if height < 0 or width < 0:
        raise InvalidInputError(f"shape: expected non-negative sizes, got {shape!r}")
    return height, width


def _scan_window(r: np.ndarray, c: np.ndarray, shape) -> tuple[int, int, int, int] | None:
    """Inclusive ``(row0, row1, col0, col1)`` that can hold filled pixels, or None if none can.

    A filled row satisfies ``y_low <= row < y_high`` for some edge, so it lies in
    ``[ceil(min r), ceil(max r) - 1]``; likewise for columns.
    """
    size = _as_shape(shape)
    if r.size < 3:
        return None
    row0, row1 = max(math.ceil(r.min()), 0), math.ceil(r.max()) - 1
    col0, col1 = max(math.ceil(c.min()), 0), math.ceil(c.max()) - 1
    if size is not None:
        row1, col1 = min(row1, size[0] - 1), min(col1, size[1] - 1)
    if row1 < row0 or col1 < col0:
        return None
    if (row1 - row0 + 1) * (col1 - col0 + 1) > MAX_PIXELS:
        raise InvalidInputError(
            f"rows, cols: the polygon's bounding box holds {(row1 - row0 + 1)} x "
            f"{(col1 - col0 + 1)} pixels, more than MAX_PIXELS = 2**25; pass a smaller shape "
            f"to clip it")
    return row0, row1, col0, col1


def edge_table(rows, cols, first_row: int | None = None) -> dict[int, list[EdgeEntry]]:
    """The course's SI: every non-horizontal edge, filed under the first scan line it crosses.

    Parameters
    ----------
    rows, cols : (N,) array_like
        Polygon vertices ``(row, col)``; rows are the scan lines (the course's y).
    first_row : int, optional
        First scan line processed (clipping): edges starting above it are filed under it.

    Returns
    -------
    table : dict int -> list of EdgeEntry
        Scan line ``ceil(ymin)`` (or ``first_row``) -> the edges entering LCA there, in polygon
        order. Horizontal edges are left out (they lie on a scan line: the half-open rule never
        counts them), and so are edges crossing no integer scan line.

    Examples
    --------
    The course's edge A-B: ``ymax = 10, xmin = 1, dx/dy = 3/6``.

    >>> edge_table([4, 10, 10], [1, 4, 0])[4][0][:3]
    (10.0, 1.0, 0.5)
    """
    r, c = _as_polygon(rows, cols)
    first_row = None if first_row is None else integer_scalar(first_row, "first_row")
    table: dict[int, list[EdgeEntry]] = {}
    if r.size < 2:
        return table
    x_low, y_low, x_high, y_high = edges_low_high(np.stack([c, r], axis=1))
    for xl, yl, xh, yh in zip(x_low.tolist(), y_low.tolist(), x_high.tolist(), y_high.tolist()):
        first = math.ceil(yl) if first_row is None else max(math.ceil(yl), first_row)
        if yh == yl or first >= yh:
            continue
        dx, dy = xh - xl, yh - yl
        table.setdefault(first, []).append(EdgeEntry(yh, xl, dx / dy, yl, dx, dy))
    return table


# Course form (FILL-05, the course's line-by-line LCA), kept beside polygon on purpose.
def polygon_simple(rows, cols, shape=None) -> tuple[np.ndarray, np.ndarray]:
    """FILL-05, the course's procedure line by line (Python loops; same pixels as :func:`polygon`).

    Parameters and returns as :func:`polygon`.

    Notes
    -----
    ``remplir_polygone``: build SI; LCA empty; for each scan line crossing the polygon, enter
    the edges SI files under it, remove those whose ``ymax`` is reached, and draw the spans
    between the pairs ``(P_{2j-1}, P_{2j})`` of the crossings sorted by x, then by dx/dy.

    Examples
    --------
    >>> rr, cc = polygon_simple([1, 1, 4], [1, 5, 1])
    >>> img = np.zeros((5, 6), int); img[rr, cc] = 1; img
    array([[0, 0, 0, 0, 0, 0],
           [0, 1, 1, 1, 1, 0],
           [0, 1, 1, 1, 0, 0],
           [0, 1, 1, 0, 0, 0],
           [0, 0, 0, 0, 0, 0]])
    """
    r, c = _as_polygon(rows, cols)
    window = _scan_window(r, c, shape)
    if window is None:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    row0, row1, col0, col1 = window
    table = edge_table(r, c, first_row=row0)
    active: list[EdgeEntry] = []
    rr: list[int] = []
    cc: list[int] = []
    for y in range(row0, row1 + 1):
        active.extend(table.pop(y, []))
        active = [edge for edge in active if y < edge.ymax]     # upper end excluded
        # Sorted each line, not only on entry: edges of a self-intersecting polygon swap order.
        crossings = sorted((edge.x_at(y), edge.dxdy) for edge in active)
        for (x_left, _), (x_right, _) in zip(crossings[0::2], crossings[1::2]):
            start, stop = max(math.ceil(x_left), col0), min(math.ceil(x_right), col1 + 1)
            rr.extend([y] * max(stop - start, 0))
            cc.extend(range(start, stop))
    return np.array(rr, np.intp), np.array(cc, np.intp)


# Vectorised form of polygon_simple (FILL-05): the same docstring example, the same pixels.
def polygon(rows, cols, shape=None) -> tuple[np.ndarray, np.ndarray]:
    """FILL-05: pixels inside a polygon, by the scan-line algorithm (vectorised).

    Parameters
    ----------
    rows, cols : (N,) array_like
        Row and column coordinates of the vertices (floats allowed); the polygon closes itself.
    shape : tuple, optional
        Image shape; pixels outside ``shape[:2]`` are not returned. Without it, every pixel
        with non-negative indices is returned (up to ``MAX_PIXELS`` in the bounding box).

    Returns
    -------
    rr, cc : ndarray of intp
        Filled pixels, row by row from the top, left to right in each row.

    Raises
    ------
    InvalidInputError
        NaN or infinite coordinates, rows and cols of different lengths, a bad ``shape``, a
        bounding box above ``MAX_PIXELS`` or more than ``MAX_CROSSINGS`` crossings.

    Notes
    -----
    The same algorithm as :func:`polygon_simple`, all scan lines at once: each edge of SI
    yields its crossings with the scan lines it covers, ``ceil(ymin) <= y < ymax``; sorting them
    by (line, x, dx/dy) gives every line's LCA, and consecutive pairs are the spans. See the
    module docstring for the coordinate and boundary conventions. Reference: the course, "algorithme
    de balayage de lignes"; Foley, van Dam et al., *Computer Graphics* (1990), 3.6.

    Examples
    --------
    >>> rr, cc = polygon([1, 1, 4], [1, 5, 1])
    >>> img = np.zeros((5, 6), int); img[rr, cc] = 1; img
    array([[0, 0, 0, 0, 0, 0],
           [0, 1, 1, 1, 1, 0],
           [0, 1, 1, 1, 0, 0],
           [0, 1, 1, 0, 0, 0],
           [0, 0, 0, 0, 0, 0]])
    """
    r, c = _as_polygon(rows, cols)
    window = _scan_window(r, c, shape)
    empty = np.zeros(0, np.intp), np.zeros(0, np.intp)
    if window is None:
        return empty
    row0, row1, col0, col1 = window
    x_low, y_low, x_high, y_high = edges_low_high(np.stack([c, r], axis=1))
    first = np.maximum(np.ceil(y_low), row0)
    lines = np.where(y_high > y_low, np.minimum(np.ceil(y_high) - 1, row1) - first + 1, 0)
    lines = np.maximum(lines, 0).astype(np.intp)
    total = int(lines.sum())
    if total > MAX_CROSSINGS:
        raise InvalidInputError(f"rows, cols: {total} edge/scan-line crossings, more than "
                                "MAX_CROSSINGS = 2**25; pass a smaller shape or fewer vertices")
    if total == 0:
        return empty
    edge = np.repeat(np.arange(len(lines)), lines)
    y = first[edge] + (np.arange(total) - np.repeat(np.cumsum(lines) - lines, lines))
    dx, dy = (x_high - x_low)[edge], (y_high - y_low)[edge]
    x = crossing_x(x_low[edge], y_low[edge], dx, dy, y)
    order = np.lexsort((dx / dy, x, y))              # LCA order: line, then x, then dx/dy
    y, x = y[order], x[order]
    start = np.clip(np.ceil(x[0::2]), col0, col1 + 1).astype(np.intp)
    stop = np.clip(np.ceil(x[1::2]), col0, col1 + 1).astype(np.intp)
    length = np.maximum(stop - start, 0)
    rr = np.repeat(y[0::2].astype(np.intp), length)
    cc = np.arange(int(length.sum())) - np.repeat(np.cumsum(length) - length - start, length)
    return rr, cc.astype(np.intp)
