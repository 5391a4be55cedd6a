"""Triangle rasterisation: which pixel centres a screen-space triangle covers (HSR-07).

Pixel (r, c) is covered when its centre (c + 0.5, r + 0.5) lies inside the triangle; a centre
exactly on an edge belongs to the triangle only if that edge is a top or left edge (the
top-left rule), so that two triangles sharing an edge never both cover, nor both miss, a pixel
on it. :class:`Edges` holds the three edge functions of each triangle, :func:`pixel_bounds` the
pixel boxes, and :func:`fragments` every covered centre with its screen barycentrics, in
drawing order. The visibility stages (``reference_impl.visibility``) decide which of a pixel's
fragments it shows; this module decides only which fragments there are.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FRAGMENTS_PER_CHUNK = 1 << 14     # fragments processed at once: their arrays stay in the cache
TRIANGLES_PER_BLOCK = 1 << 15     # triangles set up at once, for the same reason
SPANS_PER_BLOCK = 1 << 14         # and their spans (rows of their boxes): see _fragment_rows
# Pixel boxes of at most this many centres a side are tested whole, centre by centre, not by
# spans. Measured (the Z-buffer alone, icosphere at 512 px): 80k faces 48 -> 28 ms, 330k 110 ->
# 50 ms, 1.3M 195 -> 118 ms; 20k faces (boxes of about 7 px) and 2048 px unchanged. Sides of
# 5 to 12 measured within 10% of each other; 3 and 4 left 80k faces' 3-4 px boxes to the spans
# (50 and 36 ms).
SMALL_BOX = 5


@dataclass
class Edges:
    """The three edge functions of each triangle, oriented so that the inside is positive.

    Edge k runs from corner k+1 to corner k+2 (it faces corner k):
    ``E_k(p) = dx_k (p_y - y_k) - dy_k (p_x - x_k)``, twice the signed area of (start, end, p),
    evaluated from the edge's lexicographically smaller end (x_k, y_k) so that two triangles
    sharing an edge get exactly opposite values (watertight).
    """
    x: np.ndarray              # (T, 3) the edge's smaller end (by x, then y)
    y: np.ndarray
    dx: np.ndarray             # (T, 3) edge vector, times the sign of the triangle's area
    dy: np.ndarray
    top_left: np.ndarray       # (T, 3) bool: a centre exactly on this edge is covered
    area: np.ndarray           # (T,) twice the absolute area; 0 for a degenerate triangle

    @classmethod
    def of(cls, screen) -> "Edges":
        """The edges of (T, 3, 2) screen triangles.

        The arrays are (T, 3) views of corner-first (3, T) ones (``edges.dx.T`` is contiguous),
        the layout in which numpy runs fastest through the three corners.

        >>> Edges.of(np.array([[[0, 0], [4, 0], [0, 4.]]])).top_left.tolist()  # y points down
        [[False, True, True]]
        """
        # Corner k's coordinates, and those of the edge facing it, from corner k+1 to k+2.
        x, y = (np.ascontiguousarray(np.asarray(screen, np.float64)[:, :, i].T) for i in (0, 1))
        x1, y1 = x[[1, 2, 0]], y[[1, 2, 0]]
        x2, y2 = x[[2, 0, 1]], y[[2, 0, 1]]
        dx, dy = x2 - x1, y2 - y1
        signed = dx[0] * (y[0] - y1[0]) - dy[0] * (x[0] - x1[0])
        sign = np.sign(signed)
        dx, dy = dx * sign, dy * sign
        # The inward normal of edge k is (-dy, dx): a left edge has the inside towards +x, a top
        # edge (y down) is horizontal with the inside towards +y.
        top_left = (-dy > 0) | ((dy == 0) & (dx > 0))
        # Watertight: each edge is measured from the lexicographically smaller of its two ends,
        # so that the two triangles sharing it compute the same products, with dx, dy negated
        # (exact), and their edge functions are exact negations. Measured from opposite ends,
        # both could round below 0 at a centre on the edge and leave a crack (lit_spot's floor).
        swap = (x2 < x1) | ((x2 == x1) & (y2 < y1))
        return cls(np.where(swap, x2, x1).T, np.where(swap, y2, y1).T, dx.T, dy.T, top_left.T,
                   np.abs(signed))

    def select(self, kept) -> "Edges":
        """The edges of the triangles ``kept`` (a mask or indices), in the same layout."""
        x, y, dx, dy, top_left = (np.ascontiguousarray(a.T[:, kept]).T for a in
                                  (self.x, self.y, self.dx, self.dy, self.top_left))
        return Edges(x, y, dx, dy, top_left, self.area[kept])

    def covers(self, triangle, px, py):
        """Screen barycentrics (N, 3) and coverage of points (px, py) by triangles ``triangle``."""
        edge = (self.dx[triangle] * (py[:, None] - self.y[triangle])
                - self.dy[triangle] * (px[:, None] - self.x[triangle]))
        inside = np.all((edge > 0) | ((edge == 0) & self.top_left[triangle]), axis=1)
        inside &= self.area[triangle] > 0
        return edge, inside


def pixel_bounds(screen, width: int, height: int):
    """Per triangle, the half-open ranges of columns and rows whose centres may be covered.

    In blocks of TRIANGLES_PER_BLOCK: the temporaries of a fine mesh's whole arrays would miss
    the cache (measured on 449k triangles: 76 ms whole, 13 ms in blocks).

    >>> corners = np.array([[[0.2, 0.4], [3.7, 0.4], [0.2, 2.6]]])   # centres 0.5 .. 3.5, .. 2.5
    >>> [b.tolist() for b in pixel_bounds(corners, 8, 8)]
    [[0], [4], [0], [3]]
    """
    screen = np.asarray(screen, np.float64)
    bounds = tuple(np.empty(len(screen), np.int64) for _ in range(4))
    for at in range(0, len(screen), TRIANGLES_PER_BLOCK):
        block = slice(at, at + TRIANGLES_PER_BLOCK)
        for out, value in zip(bounds, _block_bounds(screen[block], width, height)):
            out[block] = value
    return bounds


def _block_bounds(screen, width: int, height: int):
    """:func:`pixel_bounds` of one block of triangles."""
    # Rows x0, y0, x1, y1, x2, y2: min/max of three contiguous rows is faster than a reduction
    # over an axis of 3 or than strided columns.
    x0, y0, x1, y1, x2, y2 = screen.reshape(len(screen), 6).T.copy()
    lo_x, hi_x = np.minimum(np.minimum(x0, x1), x2), np.maximum(np.maximum(x0, x1), x2)
    lo_y, hi_y = np.minimum(np.minimum(y0, y1), y2), np.maximum(np.maximum(y0, y1), y2)
    c0 = np.clip(np.ceil(lo_x - 0.5), 0, width).astype(np.int64)
    c1 = np.clip(np.floor(hi_x - 0.5) + 1, 0, width).astype(np.int64)
    r0 = np.clip(np.ceil(lo_y - 0.5), 0, height).astype(np.int64)
    r1 = np.clip(np.floor(hi_y - 0.5) + 1, 0, height).astype(np.int64)
    return c0, np.maximum(c1, c0), r0, np.maximum(r1, r0)


def fragments(screen, width: int, height: int, mask=None):
    """Every covered pixel centre of every triangle, none set aside by a depth test.

    Returns (pixel index ``r * width + c``, triangle index, screen barycentrics (N, 3)), in
    drawing order: the fragments that transparent surfaces need all of (LIGHT-08).

    >>> pixel, triangle, lam = fragments(np.array([[[0, 0], [3, 0], [0, 3.]]]), 2, 2)
    >>> pixel.tolist(), triangle.tolist()
    ([0, 1, 2], [0, 0, 0])
    """
    pieces = list(fragment_chunks(np.asarray(screen, np.float64), width, height, mask))
    if not pieces:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 3))
    return tuple(np.concatenate(column) for column in zip(*pieces))


def fragment_chunks(screen, width: int, height: int, mask=None):
    """Yield (pixel index, triangle index, screen barycentrics (N, 3)) of covered pixel centres,
    in drawing order, in chunks of about FRAGMENTS_PER_CHUNK: :func:`fragments` without
    holding them all at once.

    >>> [pixel.tolist() for pixel, _, _ in fragment_chunks(np.array([[[0, 0], [3, 0], [0, 3.]]]),
    ...                                                    2, 2)]
    [[0, 1, 2]]
    """
    for pixel, triangle, lam, _ in _fragment_rows(screen, width, height, mask):
        yield pixel, triangle, lam.T


def _fragment_rows(screen, width: int, height: int, mask=None, carried=(), bounds=None,
                   among=None):
    """Fragments in drawing order, in chunks: (pixel, triangle, lam, [carried]) where lam (3, N)
    holds the screen barycentrics and ``carried`` the (T, 3) per-corner arrays of their
    triangles, as (3, N) too; of the triangles that ``among`` (T,) bool marks, by default all.

    Triangle after triangle, row after row of its bounding box, a triangle's covered centres on
    a row form one span (it is convex), found exactly by :func:`_searched_spans`; the fragments are
    the spans' pixels. Their edge functions are the very products of :meth:`Edges.covers`, the
    row's part ``dx (py - y)`` computed once per span. Per-span values reach the fragments by
    ``np.repeat`` on contiguous rows (several times faster than gathers by triangle index).
    """
    screen = np.asarray(screen, np.float64)
    carried = [np.asarray(a, np.float64) for a in carried]
    if bounds is None:
        bounds = pixel_bounds(screen, width, height)
    c0, c1, r0, r1 = bounds
    boxed = (c1 > c0) & (r1 > r0)              # only triangles whose box holds a centre
    boxed = np.flatnonzero(boxed if among is None else boxed & among)
    # In blocks of triangles, in drawing order, of at most TRIANGLES_PER_BLOCK triangles and
    # SPANS_PER_BLOCK spans: the per-triangle and per-span tables of a fine mesh or of large
    # triangles (twenty rows of hundreds of thousands) would otherwise miss the cache and cost
    # a page fault every 4 kB. Measured, the fragments of 7k triangles of 20 rows at 2048 px:
    # 103 ms in one block, 91, 84, 76 and 83 ms in blocks of 2^12, 2^13, 2^14 and 2^15 spans.
    spans = np.cumsum(r1[boxed] - r0[boxed])
    cuts = np.searchsorted(spans, np.arange(SPANS_PER_BLOCK, spans[-1] if len(spans) else 0,
                                            SPANS_PER_BLOCK), side="right")
    for lo, hi in zip(np.r_[0, cuts], np.r_[cuts, len(boxed)]):
        for at in range(lo, hi, TRIANGLES_PER_BLOCK):
            block = boxed[at:min(at + TRIANGLES_PER_BLOCK, hi)]
            if len(block):
                yield from _block_fragments(screen, block, bounds, width, mask, carried)


def fragments_by_size(screen, width: int, height: int, mask=None, carried=(), bounds=None):
    """Every fragment, as (pixel, triangle, lam (3, N), [carried (3, N)]) chunks: those of
    :func:`fragment_chunks`, the small triangles' found apart and in no particular order.

    A fine mesh's triangles cover a pixel or two: finding the spans of their rows costs more
    than testing every centre of their pixel boxes (:func:`_box_fragments`). A depth test needs
    no order; ``carried`` are (T, 3) per-corner arrays handed along with each fragment.

    >>> screen = np.array([[[0, 0], [3, 0], [0, 3.]], [[2, 2], [3.2, 2], [2, 3.2]]])
    >>> sorted(int(p) for pixel, _, _, _ in fragments_by_size(screen, 3, 3) for p in pixel)
    [0, 1, 3, 8]
    """
    screen = np.asarray(screen, np.float64)
    if bounds is None:
        bounds = pixel_bounds(screen, width, height)
    c0, c1, r0, r1 = bounds
    small = (c1 - c0 <= SMALL_BOX) & (r1 - r0 <= SMALL_BOX)
    yield from _fragment_rows(screen, width, height, mask, carried, bounds, among=~small)
    yield from _box_fragments(screen, np.flatnonzero(small & (c1 > c0) & (r1 > r0)), bounds,
                              width, mask, carried)


def _box_fragments(screen, small, bounds, width: int, mask, carried):
    """Fragments of the triangles ``small`` (increasing), every centre of their pixel boxes
    tested: (pixel, triangle, lam, [carried]) as :func:`_fragment_rows` gives them.

    Grouped by the shape of their boxes, rows x columns, the edge functions of K triangles at
    their boxes' centres are one (3, rows, columns, K) array, broadcast from the triangles'
    values: no table repeated per span or per fragment, and the triangles the long inner axis
    (an inner axis of 2 or 3 columns ran six times slower). They are the products of
    :meth:`Edges.covers`, the row's part ``dx (py - y)`` first, as the spans compute them.
    """
    c0, c1, r0, r1 = bounds
    shape = (r1[small] - r0[small]) * (SMALL_BOX + 1) + (c1[small] - c0[small])
    for key in np.unique(shape):
        rows, cols = divmod(int(key), SMALL_BOX + 1)
        group = small[shape == key]
        step = max(FRAGMENTS_PER_CHUNK // (rows * cols), 1)
        for at in range(0, len(group), step):
            triangles = group[at:at + step]
            edges = Edges.of(screen[triangles])
            live = edges.area > 0
            if not live.all():          # (nearly always all: the pipeline culls faces without area)
                triangles, edges = triangles[live], edges.select(live)
            if not len(triangles):
                continue
            area = edges.area
            dx, dy, x, y, rule = (a.T[:, None, None, :] for a in
                                  (edges.dx, edges.dy, edges.x, edges.y, edges.top_left))
            top, left = r0[triangles], c0[triangles]
            centre_y = (np.arange(rows)[:, None] + top) + 0.5
            column = (np.arange(cols)[:, None] + left)[None, None]
            edge = _edge_at(dx * (centre_y[None, :, None] - y), dy, x, column)
            inside = (_covered(edge[0], rule[0]) & _covered(edge[1], rule[1])
                      & _covered(edge[2], rule[2]))
            hit = np.flatnonzero(inside)            # box cell after box cell (any order will do)
            cell, k = np.divmod(hit, len(triangles))
            pixel = (top[k] + cell // cols) * width + (left[k] + cell % cols)
            if mask is not None:            # CLIP-06: each fragment checked against the mask
                kept = mask.reshape(-1)[pixel]
                hit, k, pixel = hit[kept], k[kept], pixel[kept]
            if len(pixel):
                triangle = triangles[k]
                yield (pixel, triangle, edge.reshape(3, -1).take(hit, axis=1) / area[k],
                       [a.take(triangle, axis=0).T for a in carried])


def _block_fragments(screen, boxed, bounds, width: int, mask, carried):
    """:func:`_fragment_rows` of the triangles ``boxed``."""
    c0, c1, r0, r1 = bounds
    edges = Edges.of(screen[boxed])
    live = np.flatnonzero(edges.area > 0)
    every = len(live) == len(boxed)            # (then no copy for the selection)
    source = boxed[live]
    rows = r1[source] - r0[source]
    # One column per triangle: dx, top-left, dy, x, y (3 rows each), area, the carried values.
    table = np.concatenate([(a.T if every else a.T[:, live]) for a in
                            (edges.dx, edges.top_left, edges.dy, edges.x, edges.y)]
                           + [edges.area[None, live]]
                           + [a[source].T for a in carried])
    # One column per (triangle, row) span; tiny triangles have a single row.
    spans = table if np.all(rows == 1) else np.repeat(table, rows, axis=1)
    triangle = np.repeat(source, rows)
    row = np.repeat(r0[source], rows) + _ragged_arange(rows)
    first, end = np.repeat(c0[source], rows), np.repeat(c1[source], rows)
    spans[12:15] = spans[0:3] * ((row + 0.5) - spans[12:15])   # y_k becomes R_k = dx_k (py - y_k)
    start, end = _searched_spans(spans[12:15], spans[6:9], spans[9:12], spans[3:6] != 0, first,
                                 end)
    length = np.maximum(end - start, 0)
    # Rows repeated to fragments: dy_k, x_k, R_k, area, the carried values.
    table = spans[6:]
    total = np.cumsum(length)
    cuts = np.searchsorted(total, np.arange(FRAGMENTS_PER_CHUNK, total[-1] if len(total) else 0,
                                            FRAGMENTS_PER_CHUNK), side="right")
    for lo, hi in zip(np.r_[0, cuts], np.r_[cuts, len(length)]):
        count = length[lo:hi]
        n = int(total[hi - 1] - (total[lo - 1] if lo else 0)) if hi > lo else 0
        if not n:
            continue
        # Fragment j of the chunk is column start + (j - the span's first j) of its span.
        shift = start[lo:hi] - (np.cumsum(count) - count)
        j = np.arange(n)
        pixel = np.repeat(row[lo:hi] * width + shift, count) + j
        px = np.repeat(shift + 0.5, count) + j         # exact: half-integers
        values = np.repeat(table[:, lo:hi], count, axis=1)
        fragment_triangle = np.repeat(triangle[lo:hi], count)
        if mask is not None:            # CLIP-06: each fragment checked against the mask
            kept = mask.reshape(-1)[pixel]
            pixel, px, fragment_triangle = pixel[kept], px[kept], fragment_triangle[kept]
            values = values[:, kept]
        # the same arithmetic as Edges.covers: dx (py - y) - dy (px - x)
        edge = values[6:9] - values[0:3] * (px - values[3:6])
        yield pixel, fragment_triangle, edge / values[9], [values[10 + 3 * j:13 + 3 * j]
                                                           for j in range(len(carried))]


def _searched_spans(row_part, dy, x, top_left, first, end):
    """Per (triangle, row of centres) span: the half-open range [start, end) of the covered
    columns within [first, end), from the row's part ``dx (py - y)`` of the edge functions and
    dy, x, top-left of each edge ((3, S) arrays).

    Along a row, edge k's function ``E(c) = dx (py - y) - dy (c + 0.5 - x)`` is monotonic in c,
    even rounded (each rounding is monotonic): if dy > 0 the edge covers the columns up to a
    last one, if dy < 0 from a first one, if dy = 0 all or none. That bound is estimated where E
    crosses 0, then moved column by column until exact under the top-left rule.
    """
    lo, hi = first.copy(), end - 1                 # the span [lo, hi], inclusive
    for part, slope, at, rule in zip(row_part, dy, x, top_left):

        def covered(column, part=part, slope=slope, at=at, rule=rule):
            return _edge_covers(part, slope, at, rule, column)

        # dy > 0: the bound is the last covered column (first - 1 if none), outwards is +1;
        # dy < 0: the first covered column (end if none), outwards is -1.
        outer = np.where(slope < 0, -1, 1)
        # A flat edge's crossing (a division by 0: inf or NaN) is replaced just below; an
        # overflow to inf is clipped to the span like any estimate beyond it.
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            crossing = at + part / slope - 0.5
            rounded = np.where(outer > 0, np.floor(crossing), np.ceil(crossing))
            prefix = outer > 0
            bound = np.clip(rounded, first - prefix, end - prefix).astype(np.int64)
        flat = slope == 0                          # all or nothing along the row
        bound[flat] = np.where(covered(first)[flat], end[flat] - 1, first[flat] - 1)
        bound = _settle(bound, covered, first, end - 1, outer, flat)
        hi = np.where(prefix, np.minimum(hi, bound), hi)
        lo = np.where(prefix, lo, np.maximum(lo, bound))
    return lo, np.maximum(hi + 1, lo)


def _edge_covers(part, slope, at, rule, column):
    """Whether edge k covers the centre of ``column`` on a span's row, from the row's part
    ``dx (py - y)``, dy, x and the top-left rule of the edge."""
    return _covered(_edge_at(part, slope, at, column), rule)


def _edge_at(part, slope, at, column):
    """Edge k's function ``dx (py - y) - dy (px - x)`` at the centre of ``column`` on a row
    whose part is ``part``."""
    return part - slope * ((column + 0.5) - at)


def _covered(e, rule):
    """Whether a centre where an edge's function is ``e`` is on its inner side, an exact 0
    counting under the top-left rule ``rule``."""
    return (e > 0) | ((e == 0) & rule)


def _settle(bound, covered, first, last, outer, fixed):
    """Exact bounds from estimates: move each outwards (by ``outer``) while the next column is
    covered, then inwards while its own column is not (except the ``fixed`` ones). Covered
    columns lie on the inner side of the bound (monotonic), so this ends on the last covered
    one; real columns are in [first, last]."""
    for outwards in (True, False):
        while True:
            column = bound + outer if outwards else bound
            real = (column >= first) & (column <= last) & ~fixed
            covers = covered(column)
            move = real & (covers if outwards else ~covers)
            if not move.any():
                break
            bound = bound + np.where(move, outer if outwards else -outer, 0)
    return bound


def _ragged_arange(counts):
    """0, 1, ..., n - 1 for each n of ``counts``, concatenated."""
    ends = np.cumsum(counts)
    return np.arange(int(ends[-1]) if len(ends) else 0) - np.repeat(ends - counts, counts)
