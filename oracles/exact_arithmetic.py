"""Oracle: exact arithmetic, for the reference's own algorithm where every renderer computes
another.

Where the only production oracle of an ID computes a different algorithm (skimage's Zingl
ellipse against the midpoint ellipse, CIRC-02; skimage's ``line_aa`` against Gupta-Sproull,
AA-06), its case is a known divergence with a band, and a change of the reference inside that
band would pass. This adapter gives the answer of the reference's algorithm itself, from the
textbook's definition and with none of the reference's code: exact integers and rationals
(:class:`fractions.Fraction`) for every decision and distance, and for a filter its formula or
its integral by quadrature (``scipy.integrate.quad``).

- :func:`midpoint_ellipse`: Foley, van Dam, Feiner and Hughes' "MidpointEllipse" (section 3.4)
  as the textbook writes it, each decision evaluated afresh and exactly.
- :func:`region1_nearest`: a property of region 1 that needs no walk: the row chosen at each
  column is the one nearest the curve.
- :func:`gupta_sproull`: the course's Gupta-Sproull ("à chaque itération de l'algorithme de
  Bresenham on active le pixel en cours ainsi que le voisinage", intensity a filter of
  ``D = |a x + b y + c| / sqrt(a^2 + b^2)``): Bresenham's pixel of each major step from its
  closed definition (the pixel nearest the ideal line, a tie kept on the start's side, as the
  course's ``e > 0``), ``D^2`` as a rational, and the filter :func:`gaussian_of_squared_distance`
  or :func:`cone_band_integral` (quadrature of the cone over the band of width 1).
- :func:`midpoint_circle_octant`: the midpoint circle's second octant from its closed
  definition (each column's row the one whose midpoint test puts the circle between
  ``y - 1/2`` and ``y + 1/2``), with Python's exact integer square root.
- :func:`line_from_equation`: the course's first line (LINE-01, ``DroiteSimple``), one pixel
  per column from ``y = a x + b`` in rationals, truncated as C's ``(int)`` or rounded half up.
- :func:`look_at_pose`: the look-at camera pose (right = up x backward, normalised; true up =
  backward x right) in 60-digit decimals, for up vectors nearly parallel to the view.
- :func:`warnock_statistics`: Warnock's recursion (HSR-04) as the course states it, each
  quadrant's case decided in rationals, counting the quadrants of each case and level.
- :func:`texture_lookup`: SHADE-04's nearest and bilinear lookups with OpenGL 4.5's wrap modes
  (section 8.14.2 and table 8.20: ``repeat``, ``clamp`` to edge, ``mirror``ed repeat), the
  texel coordinates and blending weights in rationals.
"""
from __future__ import annotations

import decimal
import functools
import math
from fractions import Fraction

import numpy as np

HALF = Fraction(1, 2)
# The course's Gaussian: unit peak and unit integral across the line, 1 / sqrt(2 pi).
GAUSSIAN_SIGMA = 1 / math.sqrt(2 * math.pi)


def midpoint_ellipse(a: int, b: int) -> list[tuple[int, int]]:
    """The quadrant ``(0, b)`` to ``(a, 0)`` of the midpoint ellipse, in exact arithmetic.

    Parameters
    ----------
    a, b : int
        Half-axes along x (columns) and y (rows), ``>= 0``.

    Returns
    -------
    list of (x, y)
        The pixels in the order the walk visits them.

    Notes
    -----
    As the textbook writes it, real-valued (``d1 = b^2 - a^2 b + a^2 / 4``): each decision is the
    sign of ``f(x, y) = b^2 x^2 + a^2 y^2 - a^2 b^2`` at the midpoint, evaluated afresh and exactly
    (not incremented), with the choices ``reference_impl.raster.ellipses`` documents (region 1
    while ``a^2 (y - 1/2) > b^2 (x + 1)``, the tip of a flat ellipse finished along ``y = 0``).

    Every decision evaluates ``f`` afresh at its midpoint, whose coordinates are integers or
    halves: ``4 f`` there is an integer, so Python's integers give it exactly (the same signs
    as :class:`~fractions.Fraction`, a hundred times faster, which lets the walk reach radii of
    10^5).

    Examples
    --------
    >>> midpoint_ellipse(4, 2)
    [(0, 2), (1, 2), (2, 2), (3, 1), (4, 0)]
    >>> midpoint_ellipse(3, 0)
    [(0, 0), (1, 0), (2, 0), (3, 0)]
    """
    aa, bb = a * a, b * b

    def four_f(twice_x, twice_y):                       # 4 f(x, y) from 2x and 2y
        return bb * twice_x * twice_x + aa * twice_y * twice_y - 4 * aa * bb
    x, y = 0, b
    pixels = [(x, y)]
    while aa * (2 * y - 1) > 2 * bb * (x + 1):          # region 1: a^2 (y - 1/2) > b^2 (x + 1)
        if four_f(2 * x + 2, 2 * y - 1) >= 0:           # (x + 1, y - 1/2) not inside: SE
            y -= 1
        x += 1
        pixels.append((x, y))
    while y > 0:                                        # region 2
        if four_f(2 * x + 1, 2 * y - 2) < 0:            # (x + 1/2, y - 1) inside: SE
            x += 1
        y -= 1
        pixels.append((x, y))
    pixels.extend((t, 0) for t in range(x + 1, a + 1))  # the tip of a flat ellipse
    return pixels


def ellipse_pixels(a: int, b: int) -> set[tuple[int, int]]:
    """The whole midpoint ellipse as (row offset, column offset) pairs, four-way symmetric.

    >>> sorted(ellipse_pixels(1, 1))
    [(-1, 0), (0, -1), (0, 1), (1, 0)]
    """
    return {(sy * y, sx * x) for x, y in midpoint_ellipse(a, b) for sx in (1, -1)
            for sy in (1, -1)}


def region1_nearest(a: int, b: int, pixels) -> int:
    """How many region-1 pixels of ``pixels`` (a quadrant in walk order, as
    :func:`midpoint_ellipse` returns it) break the definition of region 1.

    A pixel ``(x, y)`` is region 1's when it follows ``(x - 1, y')`` with the gradient test
    ``a^2 (y' - 1/2) > b^2 x`` true there: x steps every time, and the pixel of column x is the
    row y with the curve's height ``Y(x)`` in ``(y - 1/2, y + 1/2]``, that is
    ``f(x, y - 1/2) < 0 <= f(x, y + 1/2)`` (f grows with y >= 0; ``y = 0`` needs only the
    second test), wherever the curve is within one step, ``Y(x) > y' - 3/2``. (Near the tip of
    a thin ellipse the curve can fall further in one column, e.g. ``a = 7, b = 3`` from
    ``(6, 2)`` to ``Y(7) = 0``; region 1 steps one row at most, so those pixels are skipped.)

    >>> region1_nearest(10, 4, midpoint_ellipse(10, 4))
    0
    >>> region1_nearest(10, 4, [(0, 4), (1, 3)])
    1
    """
    aa, bb = Fraction(a * a), Fraction(b * b)

    def f(x, y):
        return bb * x * x + aa * y * y - aa * bb
    broken = 0
    for (px, py), (x, y) in zip(pixels, pixels[1:]):
        reach = py < 2 or f(x, py - 3 * HALF) < 0       # Y(x) > y' - 3/2 (Y >= 0 always)
        if x != px + 1 or not aa * (py - HALF) > bb * x or not reach:
            continue
        below = y == 0 or f(x, y - HALF) < 0
        broken += not (below and f(x, y + HALF) >= 0)
    return broken


def bresenham_minor(k: int, major: int, minor: int) -> int:
    """The minor offset of Bresenham's pixel at major step ``k``: the integer nearest to
    ``k minor / major``, a tie kept on the start's side (the course's ``e > 0`` steps only past
    the midpoint).

    >>> [bresenham_minor(k, 4, 2) for k in range(5)]
    [0, 0, 1, 1, 2]
    """
    ideal = Fraction(k * minor, major)
    return math.ceil(ideal - HALF)


def gaussian_of_squared_distance(d2: Fraction, sigma: float) -> float:
    """``exp(-D^2 / (2 sigma^2))`` from the exact ``D^2``.

    >>> gaussian_of_squared_distance(Fraction(0), 0.5)
    1.0
    """
    return math.exp(-float(d2) / (2.0 * sigma * sigma))


@functools.lru_cache(maxsize=1 << 16)
def cone_band_integral(distance: float) -> float:
    """The cone filter of radius 1 (``1 - rho``, normalised by its volume pi / 3) integrated
    over a band of width 1 whose axis is ``distance`` from the centre, by quadrature: along the
    band's axis the cone's integral over the disk's chord is closed-form, across it scipy's
    ``quad`` integrates that over the band's part of the disk.

    >>> round(cone_band_integral(0.0), 4), round(cone_band_integral(0.5), 4)
    (0.7799, 0.5)
    >>> cone_band_integral(1.5)
    0.0
    """
    from scipy.integrate import quad

    def chord(t):                    # integral of 1 - sqrt(s^2 + t^2) for |s| <= sqrt(1 - t^2)
        w = math.sqrt(max(1.0 - t * t, 0.0))
        if w == 0.0:
            return 0.0
        return w - t * t * math.log((1 + w) / abs(t)) if t else w
    lo, hi = max(distance - 0.5, -1.0), min(distance + 0.5, 1.0)
    if lo >= hi:
        return 0.0
    value, _ = quad(chord, lo, hi, epsabs=1e-14, epsrel=1e-13, points=[0.0] if lo < 0 < hi
                    else None)
    return value / (math.pi / 3)


def gupta_sproull(r0: int, c0: int, r1: int, c1: int, filter: str = "gaussian",
                  sigma: float = GAUSSIAN_SIGMA) -> dict[tuple[int, int], float]:
    """Gupta-Sproull's lit pixels and intensities, from the definition: ``{(row, col): value}``.

    Each major step k lights Bresenham's pixel (:func:`bresenham_minor`) and its two neighbours
    across the minor axis with ``filter(D)``; a pixel of intensity 0 is not lit.

    Examples
    --------
    >>> lit = gupta_sproull(0, 0, 0, 2)
    >>> sorted(lit)[:3], round(lit[(0, 1)], 4), round(lit[(1, 1)], 4)
    ([(-1, 0), (-1, 1), (-1, 2)], 1.0, 0.0432)
    """
    dr, dc = r1 - r0, c1 - c0
    steep = abs(dr) > abs(dc)
    major, minor = (abs(dr), abs(dc)) if steep else (abs(dc), abs(dr))
    s_major = -1 if (dr if steep else dc) < 0 else 1
    s_minor = -1 if (dc if steep else dr) < 0 else 1
    if major == 0:
        return {(r0, c0): _filter(Fraction(0), filter, sigma)}
    norm2 = major * major + minor * minor
    lit = {}
    for k in range(major + 1):
        j = bresenham_minor(k, major, minor)
        for offset in (-1, 0, 1):
            # the centre (k, j + offset) against the line through (0, 0) and (major, minor)
            d2 = Fraction((k * minor - (j + offset) * major) ** 2, norm2)
            value = _filter(d2, filter, sigma)
            if value > 0:
                along, across = s_major * k, s_minor * (j + offset)
                pixel = (r0 + along, c0 + across) if steep else (r0 + across, c0 + along)
                lit[pixel] = value
    return lit


def _filter(d2: Fraction, filter: str, sigma: float) -> float:
    if filter == "gaussian":
        return gaussian_of_squared_distance(d2, sigma)
    return cone_band_integral(math.sqrt(d2))     # memoised: lines repeat their distances


def as_arrays(lit: dict[tuple[int, int], float]):
    """``(rr, cc, val)`` arrays of a ``{(row, col): value}`` mapping, sorted by pixel.

    >>> [a.tolist() for a in as_arrays({(1, 2): 0.5, (0, 3): 1.0})]
    [[0, 1], [3, 2], [1.0, 0.5]]
    """
    keys = sorted(lit)
    return (np.array([k[0] for k in keys], np.int64), np.array([k[1] for k in keys], np.int64),
            np.array([lit[k] for k in keys], float))


def wrapped(index: int, size: int, mode: str) -> int:
    """A texel index wrapped into ``0..size - 1`` as OpenGL 4.5's table 8.20 defines it.

    ``repeat``: ``index mod size``; ``clamp`` (CLAMP_TO_EDGE): the nearest of 0 and
    ``size - 1``; ``mirror`` (MIRRORED_REPEAT): tiles alternate, every odd tile read backwards.

    >>> [wrapped(i, 3, "mirror") for i in range(-4, 7)]
    [2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0]
    """
    if mode == "repeat":
        return index % size
    if mode == "clamp":
        return min(max(index, 0), size - 1)
    tile, offset = divmod(index, size)
    return offset if tile % 2 == 0 else size - 1 - offset


def texture_lookup(image, uv, filter: str, wrap: str) -> np.ndarray:
    """The colour at each ``(u, v)`` of ``image`` ((H, W, 3), row 0 at the top, v = 0 at the
    bottom), by ``filter`` ("nearest" or "bilinear") and ``wrap``, in exact rationals.

    Nearest reads the texel ``(floor(u W), floor(v H))``; bilinear blends the texels at
    ``floor(x)`` and ``floor(x) + 1`` of ``x = u W - 1/2`` with weights ``1 - a`` and ``a``,
    ``a = x - floor(x)`` (and the same along v), each index wrapped by :func:`wrapped`.

    >>> image = np.array([[[1.0] * 3, [0.0] * 3]])                # white, black
    >>> texture_lookup(image, [[0.5, 0.5], [0.625, 0.5], [1.0, 0.5]], "bilinear",
    ...                "clamp")[:, 0].tolist()
    [0.5, 0.25, 0.0]
    """
    image = np.asarray(image, float)
    height, width = image.shape[:2]

    def texel(column, row_from_bottom):
        return [Fraction(c) for c in image[height - 1 - row_from_bottom, column]]
    colours = []
    for u, v in np.asarray(uv, float).tolist():
        fu, fv = Fraction(u), Fraction(v)
        if filter == "nearest":
            column = wrapped(math.floor(fu * width), width, wrap)
            row = wrapped(math.floor(fv * height), height, wrap)
            colours.append([float(c) for c in texel(column, row)])
            continue
        x, y = fu * width - HALF, fv * height - HALF
        x0, y0 = math.floor(x), math.floor(y)
        a, b = x - x0, y - y0
        total = [Fraction(0)] * 3
        for dx, wx in ((0, 1 - a), (1, a)):
            for dy, wy in ((0, 1 - b), (1, b)):
                values = texel(wrapped(x0 + dx, width, wrap), wrapped(y0 + dy, height, wrap))
                total = [t + wx * wy * c for t, c in zip(total, values)]
        colours.append([float(t) for t in total])
    return np.array(colours, float).reshape(-1, 3)


def midpoint_circle_octant(radius: int) -> list[tuple[int, int]]:
    """The second octant of the midpoint circle, from ``(0, r)`` to the first point with
    ``y <= x``, by its closed definition.

    Where the slope is at most 1 the midpoint algorithm keeps, at each column x, the row y
    nearest the circle by the midpoint test: the largest y with ``x^2 + (y - 1/2)^2 < r^2``,
    that is ``(2y - 1)^2 < D = 4 (r^2 - x^2)``, so ``2y - 1`` is the largest odd number not
    above ``isqrt(D - 1)`` (at ``x = r``, ``D = 0``: row 0, where the circle is). A step
    moves one row at most (E or SE): past the diagonal, where the slope exceeds 1, the last
    point is the row below the previous one when the nearest row is further down.

    >>> midpoint_circle_octant(5)
    [(0, 5), (1, 5), (2, 5), (3, 4), (4, 3)]
    >>> midpoint_circle_octant(0)
    [(0, 0)]
    """
    if radius == 0:
        return [(0, 0)]
    points: list[tuple[int, int]] = []
    x = 0
    while True:
        d = 4 * (radius * radius - x * x)
        nearest = (math.isqrt(d - 1) + 1) // 2 if d > 0 else 0    # x = r: row 0
        y = nearest if not points else max(nearest, points[-1][1] - 1)
        points.append((x, y))
        if y <= x:
            return points
        x += 1


def shoelace(points) -> Fraction:
    """Twice the signed area of a polygon, its vertices ``(x, y)`` taken exactly as
    rationals (counter-clockwise positive, with y up).

    >>> shoelace([(0, 0), (2, 0), (0, 1)]), shoelace([(0, 0), (0, 1), (2, 0)])
    (Fraction(2, 1), Fraction(-2, 1))
    """
    exact = [(Fraction(x), Fraction(y)) for x, y in points]
    return sum((a[0] * b[1] - b[0] * a[1] for a, b in zip(exact, exact[1:] + exact[:1])),
               Fraction(0))


def line_from_equation(x1: int, y1: int, x2: int, y2: int,
                       rounding: str = "truncate") -> list[tuple[int, int]] | None:
    """The course's first line, ``DroiteSimple``: for each column x from x1 to x2 (both
    included), the pixel ``(x, (int)(a x + b))`` with ``a = (y2 - y1) / (x2 - x1)`` and
    ``b = y1 - a x1``, in rationals; ``"nearest"`` rounds ``a x + b`` half up instead of
    towards zero. A single point is its one pixel; a vertical segment has no equation
    ``y = a x + b``: ``None``.

    >>> line_from_equation(1, 1, 5, 6)                  # the course's example
    [(1, 1), (2, 2), (3, 3), (4, 4), (5, 6)]
    >>> line_from_equation(0, 0, -2, -1), line_from_equation(0, 0, -2, -1, "nearest")
    ([(0, 0), (-1, 0), (-2, -1)], [(0, 0), (-1, 0), (-2, -1)])
    >>> line_from_equation(3, 1, 3, 4) is None, line_from_equation(3, 1, 3, 1)
    (True, [(3, 1)])
    """
    if x1 == x2:
        return [(x1, y1)] if y1 == y2 else None
    a = Fraction(y2 - y1, x2 - x1)
    b = y1 - a * x1
    step = 1 if x2 > x1 else -1
    # int() of a Fraction truncates towards zero, as C's (int) cast does
    pick = int if rounding == "truncate" else (lambda v: math.floor(v + HALF))
    return [(x, pick(a * x + b)) for x in range(x1, x2 + step, step)]


def look_at_pose(position, target, up) -> np.ndarray | None:
    """``world_from_camera`` of a camera at ``position`` looking at ``target``, computed in
    60-digit decimals from the float inputs (taken exactly) and rounded once: columns right,
    true up, backward (unit vectors) and the position. ``None`` where ``up`` is exactly parallel
    to the view direction (no pose exists).

    >>> look_at_pose([0, 0, 5], [0, 0, 0], [0, 1, 0])[:3, :3].tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    >>> look_at_pose([0, 0, 5], [0, 0, 0], [0, 0, 2]) is None
    True
    """
    with decimal.localcontext() as context:
        context.prec = 60
        p = [decimal.Decimal(float(v)) for v in position]
        u = [decimal.Decimal(float(v)) for v in up]
        forward = [decimal.Decimal(float(t)) - q for t, q in zip(target, p)]

        def cross(a, b):
            return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0]]

        def unit(a):
            length = sum(x * x for x in a).sqrt()
            return [x / length for x in a]
        backward = unit([-x for x in forward])
        right = cross(u, backward)
        if all(x == 0 for x in cross(u, forward)):
            return None
        right = unit(right)
        pose = np.eye(4)
        for column, axis in enumerate((right, cross(backward, right), backward, p)):
            pose[:3, column] = [float(x) for x in axis]
        return pose


def _edge_rules(corners, turn):
    """Per edge k (corner k+1 to k+2) of a triangle whose corners turn by ``turn`` (its
    shoelace): (start, direction, top-left), the direction turned so that the inside is
    positive."""
    sign = 1 if turn > 0 else -1
    rules = []
    for k in range(3):
        (x1, y1), (x2, y2) = corners[(k + 1) % 3], corners[(k + 2) % 3]
        dx, dy = sign * (x2 - x1), sign * (y2 - y1)
        rules.append((x1, y1, dx, dy, -dy > 0 or (dy == 0 and dx > 0)))
    return rules


def _outside(rule, x, y) -> bool:
    """Whether (x, y) is outside an edge: its function negative, or 0 on an edge that is not
    top or left."""
    x1, y1, dx, dy, top_left = rule
    value = dx * (y - y1) - dy * (x - x1)
    return value < 0 or (value == 0 and not top_left)


def warnock_statistics(screen, depth, width: int, height: int) -> dict:
    """The quadrants of Warnock's recursion in each case (``empty``, ``single``, ``pixel``,
    ``surrounding``, ``subdivided``) and per level, in rationals.

    ``screen`` (T, 3, 2) window corners and ``depth`` (T, 3) their depths, under a parallel
    projection (w = 1: z_s = depth - 1). A block of rows [r0, r1) x columns [c0, c1) is
    judged at the corner centres of its rectangle R; it splits at the rounded-up middles into
    up to four blocks, the first rows and columns first.

    Each quadrant's polygon list and case are decided in rationals at the corner centres of its
    block (the rules of ``reference_impl/visibility/warnock.py``'s docstring: the screen box
    against the rectangle R of the centres, an edge with every corner of R outside, the four
    corners covered, the plane z_s = d/w - 1/w in front at the four corners).

    >>> stats = warnock_statistics([[[0, 0], [8, 0], [0, 8]], [[0, 0], [8, 0], [8, 8]]],
    ...                            [[1, 1, 1], [2, 2, 2]], 8, 8)
    >>> stats["surrounding"] > 0, stats["depth"]
    (True, 3)
    """
    triangles = []
    for corners, z in zip(screen, depth):
        exact = [tuple(Fraction(float(v)) for v in corner) for corner in corners]
        turn = shoelace(exact)
        if turn == 0:
            continue
        (x0, y0), (x1, y1), (x2, y2) = exact
        za, zb, zc = (Fraction(float(v)) - 1 for v in z)
        # z_s = A x + B y + C through the three corners (Cramer's rule; the determinant is the
        # shoelace)
        a = ((zb - za) * (y2 - y0) - (zc - za) * (y1 - y0)) / turn
        b = ((x1 - x0) * (zc - za) - (x2 - x0) * (zb - za)) / turn
        triangles.append({"rules": _edge_rules(exact, turn), "plane": (a, b, za - a * x0 - b * y0),
                          "lo": (min(x0, x1, x2), min(y0, y1, y2)),
                          "hi": (max(x0, x1, x2), max(y0, y1, y2))})
    counts = {"empty": 0, "single": 0, "surrounding": 0, "pixel": 0, "subdivided": 0}
    levels: list[int] = []
    deepest = 0
    stack = [(0, height, 0, width, list(range(len(triangles))), 0)]
    half = Fraction(1, 2)
    while stack:
        r0, r1, c0, c1, candidates, level = stack.pop()
        if level == len(levels):
            levels.append(0)
        levels[level] += 1
        deepest = max(deepest, level)
        left, right, top, bottom = c0 + half, c1 - 1 + half, r0 + half, r1 - 1 + half
        points = [(left, top), (right, top), (left, bottom), (right, bottom)]
        kept = [t for t in candidates
                if triangles[t]["hi"][0] >= left and triangles[t]["lo"][0] <= right
                and triangles[t]["hi"][1] >= top and triangles[t]["lo"][1] <= bottom
                and not any(all(_outside(rule, x, y) for x, y in points)
                            for rule in triangles[t]["rules"])]
        if not kept:
            counts["empty"] += 1
        elif len(kept) == 1:
            counts["single"] += 1
        elif r1 - r0 == 1 and c1 - c0 == 1:
            counts["pixel"] += 1
        elif _surrounding_in_front([triangles[t] for t in kept], points):
            counts["surrounding"] += 1
        else:
            counts["subdivided"] += 1
            rm, cm = (r0 + r1 + 1) // 2, (c0 + c1 + 1) // 2
            for rows in ((r0, rm), (rm, r1)):
                for cols in ((c0, cm), (cm, c1)):
                    if rows[1] > rows[0] and cols[1] > cols[0]:
                        stack.append((*rows, *cols, kept, level + 1))
    return {**counts, "levels": levels, "depth": deepest}


def _surrounding_in_front(kept, points) -> bool:
    """Whether one polygon covers the four points and its plane lies, at the four points,
    in front of (below) every other polygon's lowest value there."""
    def z(t, x, y):
        a, b, c = t["plane"]
        return a * x + b * y + c
    for k, t in enumerate(kept):
        if all(not _outside(rule, x, y) for x, y in points for rule in t["rules"]):
            highest = max(z(t, x, y) for x, y in points)
            if all(highest < min(z(o, x, y) for x, y in points)
                   for j, o in enumerate(kept) if j != k):
                return True
    return False


class ExactArithmeticOracle:
    """The definitions above behind the oracle protocol (``name``, ``capabilities``,
    ``available``).

    >>> ExactArithmeticOracle().ellipse_quadrant(2, 1)
    [(0, 1), (1, 1), (2, 0)]
    """
    name = "exact"
    capabilities = frozenset({"ellipse_quadrant", "ellipse_region1_violations",
                              "gupta_sproull", "distance_filter", "texture_lookup",
                              "look_at_pose", "midpoint_circle_octant",
                              "line_from_equation", "warnock_statistics"})

    def available(self) -> tuple[bool, str]:
        try:
            import scipy
        except ImportError as exc:
            return False, f"scipy is not installed ({exc}); its quadrature is needed"
        return True, f"Python fractions, scipy {scipy.__version__} (integrate.quad)"

    def ellipse_quadrant(self, a: int, b: int) -> list[tuple[int, int]]:
        """:func:`midpoint_ellipse`."""
        return midpoint_ellipse(a, b)

    def ellipse_region1_violations(self, a: int, b: int, pixels) -> int:
        """:func:`region1_nearest`."""
        return region1_nearest(a, b, pixels)

    def gupta_sproull(self, r0: int, c0: int, r1: int, c1: int, filter: str = "gaussian",
                      sigma: float = GAUSSIAN_SIGMA) -> dict[tuple[int, int], float]:
        """:func:`gupta_sproull`."""
        return gupta_sproull(r0, c0, r1, c1, filter, sigma)

    def distance_filter(self, distances, filter: str = "gaussian",
                        sigma: float = GAUSSIAN_SIGMA) -> np.ndarray:
        """AA-06's filter at each of ``distances`` (floats, taken exactly as rationals).

        >>> ExactArithmeticOracle().distance_filter([0.0, 0.5], "cone").round(4).tolist()
        [0.7799, 0.5]
        """
        squares = [Fraction(float(d)) ** 2 for d in np.ravel(distances)]
        return np.array([_filter(d2, filter, sigma) for d2 in squares], float)

    def texture_lookup(self, image, uv, filter: str, wrap: str) -> np.ndarray:
        """:func:`texture_lookup`."""
        return texture_lookup(image, uv, filter, wrap)

    def look_at_pose(self, position, target, up) -> np.ndarray | None:
        """:func:`look_at_pose`."""
        return look_at_pose(position, target, up)

    def midpoint_circle_octant(self, radius: int) -> list[tuple[int, int]]:
        """:func:`midpoint_circle_octant`."""
        return midpoint_circle_octant(radius)

    def line_from_equation(self, x1: int, y1: int, x2: int, y2: int,
                           rounding: str = "truncate") -> list[tuple[int, int]] | None:
        """:func:`line_from_equation`."""
        return line_from_equation(x1, y1, x2, y2, rounding)

    def warnock_statistics(self, screen, depth, width: int, height: int) -> dict:
        """:func:`warnock_statistics`."""
        return warnock_statistics(screen, depth, width, height)
