"""Antialiased lines: unweighted and weighted area sampling (Gupta-Sproull, AA-06, is in
``reference_impl.raster.gupta_sproull``).

The course ("Algorithmes de tracé de segments corrigés") lights several pixels per step with
intensities that depend on how close each pixel is to the segment:

- AA-04 :func:`line_aa_area`: "considérer un segment d'épaisseur non nulle (1 par exemple) et
  allumer chaque pixel couvert en fonction de l'aire de recouvrement" - the unweighted approach,
  "volume d'intersection entre le pixel (forme carrée unitaire) et la droite".
- AA-05 :func:`line_aa_weighted`: the weighted approach, which "intègre la distance entre le
  centre du pixel (forme circulaire unitaire) et la droite".

Conventions: end points are (row, col) as in ``skimage.draw.line_aa``, pixel (r, c) has its
centre at (r, c) in these coordinates, i.e. it is the square [c - 0.5, c + 0.5] x
[r - 0.5, r + 0.5] (docs/conventions.md's square [c, c+1] x [r, r+1] shifted by half a pixel: the
point (r, c) here is (x, y) = (c + 0.5, r + 0.5) there). AA-04/05 accept float end points; every
function returns ``rr, cc, val`` (intp, intp, float64), each pixel once, in no promised order.
The segment's band has flat caps at the end points: it is the rectangle of the given width
centred on the segment, not extended beyond the end points.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array, finite_scalar
from reference_impl.geometry.polygon import (
    clip_convex_polygon,
    clip_convex_polygon_simple,
    polygon_area,
    polygon_area_simple,
)
from reference_impl.limits import MAX_EXACT_COORDINATE

#: Refuse segments whose candidate pixels exceed this (a clear error instead of a MemoryError).
MAX_PIXELS = 10_000_000

#: Coverage below this is rounding noise of a band edge lying on a pixel edge; such pixels are
#: dropped (their exact coverage is 0 or below 1e-12, far under the 1e-9 the oracle judges).
AREA_EPSILON = 1e-12

CONE_VOLUME = np.pi / 3        # cone of height 1 over the unit disk: pi r^2 h / 3


def _coordinate(value, name: str) -> float:
    number = finite_scalar(value, name)
    # beyond, doubles no longer tell neighbouring pixels apart (reference_impl.limits)
    if abs(number) > MAX_EXACT_COORDINATE:
        raise InvalidInputError(f"{name}: expected |value| <= 2**52, got {value!r}")
    return number


def _endpoints(r0, c0, r1, c1, width):
    """End points as (x, y) = (col, row) relative to an integer origin, the origin, the width.

    Subtracting the integer pixel of p0 is exact in floating point and keeps the clipping
    precise for far-away segments (areas to 1e-15 whatever the coordinates' magnitude).
    """
    points = np.array([[_coordinate(c0, "c0"), _coordinate(r0, "r0")],
                       [_coordinate(c1, "c1"), _coordinate(r1, "r1")]])
    width = finite_scalar(width, "width")
    if not 0 < width <= 2.0 ** 52:      # wider would need more than MAX_PIXELS pixels anyway
        raise InvalidInputError(f"width: expected 0 < width <= 2**52, got {width!r}")
    origin = np.floor(points[0])
    return points[0] - origin, points[1] - origin, origin.astype(np.int64), width


def _shifted(rr, cc, val, origin):
    return (rr + np.intp(origin[1])).astype(np.intp), (cc + np.intp(origin[0])).astype(np.intp), val


def _band(p0, p1, width) -> np.ndarray:
    """The (4, 2) rectangle of ``width`` around segment p0-p1 (x, y), flat caps."""
    direction = (p1 - p0) / np.hypot(*(p1 - p0))
    half = width / 2 * np.array([-direction[1], direction[0]])
    return np.array([p0 - half, p1 - half, p1 + half, p0 + half])


def _candidate_pixels(p0, p1, width, reach=0.0):
    """Pixels (rows, cols) that may hold part of the band or lie within ``reach`` of it.

    For each column along the major axis, the band spans ``half-width / cos`` on either side
    of the line plus half the slope across the column: a fixed count of rows around the line.
    """
    steep = abs(p1[1] - p0[1]) > abs(p1[0] - p0[0])
    a, b = (p0[::-1], p1[::-1]) if steep else (p0, p1)       # a[0] is the major coordinate
    slope = (b[1] - a[1]) / (b[0] - a[0])
    cos = 1 / np.hypot(1, slope)
    ends = np.sort([a[0], b[0]])
    extent = (width / 2 + reach) / cos + 0.5 * abs(slope)
    lo = np.floor(ends[0] - width / 2 - reach + 0.5)
    hi = np.floor(ends[1] + width / 2 + reach + 0.5)
    rows_per_column = int(np.floor(2 * extent)) + 2
    count = float(hi - lo + 1) * rows_per_column       # Python floats: inf, not a warning
    if count > MAX_PIXELS:
        raise InvalidInputError(f"r0, c0, r1, c1: the segment needs {count:.3g} candidate pixels, "
                                f"more than MAX_PIXELS={MAX_PIXELS}")
    major = np.arange(lo, hi + 1)
    centre = a[1] + (major - a[0]) * slope
    minor = np.floor(centre - extent + 0.5)[:, None] + np.arange(rows_per_column)
    major = np.broadcast_to(major[:, None], minor.shape).ravel()
    minor = minor.ravel()
    rr, cc = (major, minor) if steep else (minor, major)
    return rr.astype(np.intp), cc.astype(np.intp)


def _empty():
    return np.zeros(0, np.intp), np.zeros(0, np.intp), np.zeros(0)


# --------------------------------------------------------------------------- AA-04
def line_aa_area(r0, c0, r1, c1, width: float = 1.0):
    """AA-04: antialiased segment by unweighted area sampling (exact pixel coverage).

    Parameters
    ----------
    r0, c0, r1, c1 : float
        End points (row, col); integers are pixel centres, as in ``skimage.draw.line_aa``.
    width : float
        Width of the band drawn (the course: 1).

    Returns
    -------
    rr, cc : (N,) intp arrays
        Pixels with a positive covered area.
    val : (N,) float array
        The area of the pixel's unit square covered by the band (in [0, 1]).

    Notes
    -----
    The band is the rectangle of ``width`` around the segment with flat caps. Its intersection
    with each candidate pixel square is clipped exactly (Sutherland-Hodgman against the
    square's four sides, vectorised over pixels, see :func:`~reference_impl.geometry.polygon.
    clip_convex_polygon`) and measured by the shoelace formula, in coordinates relative to the
    pixel centre for precision. A zero-length segment covers no area: empty arrays.

    Examples
    --------
    >>> rr, cc, val = line_aa_area(2, 1, 2, 4)
    >>> rr.tolist(), cc.tolist(), val.tolist()
    ([2, 2, 2, 2], [1, 2, 3, 4], [0.5, 1.0, 1.0, 0.5])
    """
    p0, p1, origin, width = _endpoints(r0, c0, r1, c1, width)
    if np.all(p0 == p1):
        return _empty()
    rr, cc = _candidate_pixels(p0, p1, width)
    corners = _band(p0, p1, width)
    polygons = corners[None] - np.stack([cc, rr], axis=1)[:, None, :]     # relative to centres
    count = np.full(len(rr), 4)
    for normal in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)):   # |x| <= 0.5, |y| <= 0.5
        normals = np.broadcast_to(normal, (len(rr), 2))
        polygons, count = clip_convex_polygon(polygons, count, normals, np.full(len(rr), 0.5))
    val = polygon_area(polygons, count)
    keep = val > AREA_EPSILON
    return _shifted(rr[keep], cc[keep], val[keep], origin)


def line_aa_area_simple(r0, c0, r1, c1, width: float = 1.0):
    """:func:`line_aa_area` pixel by pixel with the one-polygon clip (kept to check it).

    >>> line_aa_area_simple(0, 0, 0, 2)[2].tolist()
    [0.5, 1.0, 0.5]
    """
    p0, p1, origin, width = _endpoints(r0, c0, r1, c1, width)
    if np.all(p0 == p1):
        return _empty()
    rows, cols, vals = [], [], []
    for r, c in zip(*_candidate_pixels(p0, p1, width)):
        piece = _band(p0, p1, width)
        for normal, offset in (((1, 0), c + 0.5), ((-1, 0), 0.5 - c), ((0, 1), r + 0.5),
                               ((0, -1), 0.5 - r)):
            piece = clip_convex_polygon_simple(piece, normal, offset)
        area = polygon_area_simple(piece)
        if area > AREA_EPSILON:
            rows.append(r)
            cols.append(c)
            vals.append(area)
    return _shifted(np.array(rows, np.intp), np.array(cols, np.intp), np.array(vals, float), origin)


# --------------------------------------------------------------------------- AA-05
def _edge_cone_integral(a, b):
    """Signed integral of the cone ``1 - rho`` over the wedge (origin, a, b) cut by the unit disk.

    ``a, b`` are (..., 2) edge end points relative to the cone's apex. In polar coordinates the
    wedge integrand integrates to ``g(R) = R^2/2 - R^3/3`` along each ray, with R the distance to
    the edge's line (``d / cos u``) inside the disk and 1 outside (g(1) = 1/6). With s the
    abscissa along the edge from the foot of the perpendicular, the inside part has the
    antiderivative ``d s / 2 - d s q / 6 - d^3 asinh(s / d) / 6`` (q = sqrt(d^2 + s^2)).
    """
    edge = b - a
    length = np.hypot(edge[..., 0], edge[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        e = edge / np.where(length > 0, length, 1.0)[..., None]
        side = e[..., 1] * a[..., 0] - e[..., 0] * a[..., 1]          # cross(e, origin - a)
        d = np.abs(side)
        sa = np.sum(a * e, axis=-1)
        sb = np.sum(b * e, axis=-1)
        h = np.sqrt(np.maximum(1 - d * d, 0.0))
        lo, hi = np.maximum(sa, -h), np.minimum(sb, h)
        inside = (d < 1) & (lo < hi)
        lo, hi = np.where(inside, lo, 0.0), np.where(inside, hi, 0.0)

        def antiderivative(s):
            q = np.hypot(d, s)
            log_term = np.where(d > 0, d ** 3 * np.arcsinh(s / np.where(d > 0, d, 1.0)), 0.0)
            return d * s / 2 - d * s * q / 6 - log_term / 6
        sweep = np.arctan2(sb, d) - np.arctan2(sa, d)
        sweep_inside = np.arctan2(hi, d) - np.arctan2(lo, d)
        total = antiderivative(hi) - antiderivative(lo) + (sweep - sweep_inside) / 6
    return np.where((length > 0) & (d > 0), np.sign(side) * total, 0.0)


def cone_weighted_coverage(polygon, centres) -> np.ndarray:
    """Cone-weighted area of a polygon around each centre (AA-05's definition).

    Parameters
    ----------
    polygon : (V, 2) array_like
        A simple polygon (x, y), either orientation.
    centres : (P, 2) array_like
        Pixel centres (x, y).

    Returns
    -------
    (P,) float array
        ``integral over polygon of max(0, 1 - |p - centre|) dA / (pi / 3)``: the polygon's
        area seen through a circular pixel of radius 1 with a cone filter of volume 1; a
        polygon covering the whole disk gives 1.

    Examples
    --------
    >>> big = [(-5, -5), (5, -5), (5, 5), (-5, 5)]
    >>> cone_weighted_coverage(big, [(0, 0), (5, 0)]).round(12)
    array([1. , 0.5])
    """
    poly = finite_array(polygon, "polygon", shape=(None, 2))
    centres = finite_array(centres, "centres")
    if centres.ndim not in (1, 2) or centres.shape[-1] != 2:
        raise InvalidInputError(f"centres: expected shape Px2 (or one (x, y)), got "
                                f"{centres.shape}")
    centres = centres.reshape(-1, 2)
    a = poly[None, :, :] - centres[:, None, :]
    b = np.roll(poly, -1, axis=0)[None, :, :] - centres[:, None, :]
    return np.clip(np.abs(np.sum(_edge_cone_integral(a, b), axis=1)) / CONE_VOLUME, 0.0, 1.0)


def line_aa_weighted(r0, c0, r1, c1, width: float = 1.0):
    """AA-05: antialiased segment by weighted area sampling (cone filter, circular pixel).

    Parameters
    ----------
    r0, c0, r1, c1 : float
        End points (row, col), pixel centres at integers.
    width : float
        Width of the band (the course: 1).

    Returns
    -------
    rr, cc : (N,) intp arrays
        Pixels whose unit disk meets the band.
    val : (N,) float array
        ``integral over band of max(0, 1 - |p - centre|) dA / (pi / 3)``.

    Notes
    -----
    Definition (the course's weighted approach, Foley et al. section 3.17's weighted area
    sampling): the pixel is the disk of radius 1 around its centre, weighted by a cone of
    height 3/pi (volume 1), so the intensity decreases with the distance of the covered area to
    the pixel centre. A band through the centre gives about 0.78 (as Gupta-Sproull's table), a
    band covering the whole disk 1. Computed analytically, not by quadrature: the band is
    decomposed into wedges from the pixel centre, one per edge, each integrated in closed form
    (see ``_edge_cone_integral``); exact up to rounding. A zero-length segment: empty arrays.

    Examples
    --------
    >>> rr, cc, val = line_aa_weighted(0, 0, 0, 40)
    >>> column = dict(zip(rr[cc == 20].tolist(), val[cc == 20].round(4).tolist()))
    >>> column
    {-1: 0.1101, 0: 0.7799, 1: 0.1101}
    """
    p0, p1, origin, width = _endpoints(r0, c0, r1, c1, width)
    if np.all(p0 == p1):
        return _empty()
    rr, cc = _candidate_pixels(p0, p1, width, reach=1.0)
    val = cone_weighted_coverage(_band(p0, p1, width), np.stack([cc, rr], axis=1))
    keep = val > AREA_EPSILON
    return _shifted(rr[keep], cc[keep], val[keep], origin)
