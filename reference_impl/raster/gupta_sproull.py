"""AA-06: Gupta-Sproull antialiased segments.

The course ("Algorithmes de tracé de segments corrigés"): "à chaque itération de l'algorithme de
Bresenham on active le pixel en cours ainsi que le voisinage", with an intensity from a filter of
the distance ``D = |a x + b y + c| / sqrt(a^2 + b^2)`` (:func:`distance_filter`).

Conventions as ``reference_impl.raster.antialiased_lines`` (end points (row, col), pixel (r, c)
centred at (r, c), ``rr, cc, val`` returned); the end points here are integers, as Bresenham's.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array, finite_scalar
from reference_impl.raster._checks import END_POINTS, integer_coordinates
from reference_impl.raster.antialiased_lines import MAX_PIXELS, cone_weighted_coverage

GAUSSIAN_SIGMA = 1 / np.sqrt(2 * np.pi)    # unit peak and unit integral across the line


def distance_filter(distance, filter: str = "gaussian", sigma: float = GAUSSIAN_SIGMA):
    """Intensity of a pixel at ``distance`` (pixels) from the line's axis (AA-06's filter).

    Parameters
    ----------
    distance : array_like
        D >= 0, the pixel centre's perpendicular distance to the line.
    filter : {"gaussian", "cone"}
        "gaussian" (the course: "classiquement, on applique une fonction de filtrage
        Gaussienne"): ``exp(-D^2 / (2 sigma^2))``; the default sigma ``1 / sqrt(2 pi)`` gives a
        peak of 1 on the line and an integral of 1 across it, the line width. "cone"
        (Gupta-Sproull's own table): AA-05's cone-weighted coverage of an infinite band of
        width 1 at distance D, exact instead of tabulated; 0.7799 at D = 0, 0.5 at D = 0.5,
        0.1101 at D = 1, 0 from D = 1.5 (where the band no longer meets the disk).
    sigma : float
        Gaussian standard deviation in pixels.

    >>> distance_filter([0.0, 1.0]).round(4)
    array([1.    , 0.0432])
    >>> distance_filter([0.0, 1.5], "cone").round(4)
    array([0.7799, 0.    ])
    """
    if filter not in ("gaussian", "cone"):
        raise InvalidInputError(f"filter: expected 'gaussian' or 'cone', got {filter!r}")
    d = np.abs(finite_array(distance, "distance"))
    if filter == "gaussian":
        sigma = finite_scalar(sigma, "sigma")
        if sigma <= 0:
            raise InvalidInputError(f"sigma: expected a value > 0, got {sigma!r}")
        return np.exp(-d ** 2 / (2 * sigma ** 2))
    band = np.array([(-3.0, -0.5), (3.0, -0.5), (3.0, 0.5), (-3.0, 0.5)])   # longer than 2 radii
    flat = d.ravel()
    val = cone_weighted_coverage(band, np.stack([np.zeros_like(flat), flat], axis=1))
    return np.where(flat < 1.5, val, 0.0).reshape(d.shape)     # exact zero, not rounding noise


def _octant(r0, c0, r1, c1):
    """The course's first-octant frame: major/minor deltas >= 0 and how to map back."""
    dx, dy = c1 - c0, r1 - r0
    steep = abs(dy) > abs(dx)
    major, minor = (abs(dy), abs(dx)) if steep else (abs(dx), abs(dy))
    step_major = -1 if (dy if steep else dx) < 0 else 1
    step_minor = -1 if (dx if steep else dy) < 0 else 1     # a flat line still has neighbours
    return major, minor, steep, step_major, step_minor


def _unfold(r0, c0, steep, step_major, step_minor, k, j):
    """Back from (major step k, minor offset j) to (row, col)."""
    if steep:
        return r0 + step_major * k, c0 + step_minor * j
    return r0 + step_minor * j, c0 + step_major * k


def _gupta_sproull_octant(r0, c0, r1, c1):
    """Both forms' start: integer end points, the first-octant frame, and the pixel budget (three
    pixels a step along the major axis)."""
    # within ±2**53 (_checks.integer_coordinate): the pixel arithmetic then stays exact in int64
    r0, c0, r1, c1 = integer_coordinates((r0, c0, r1, c1), END_POINTS)
    dx, dy, steep, sm, sn = _octant(r0, c0, r1, c1)
    if 3 * (dx + 1) > MAX_PIXELS:
        raise InvalidInputError(f"r0, c0, r1, c1: {3 * (dx + 1)} pixels, more than MAX_PIXELS")
    return r0, c0, dx, dy, steep, sm, sn


# AA-06 in its two forms, a deliberate pair: the course's step-by-step loop
# (line_gupta_sproull_simple) checks the vectorised one (line_gupta_sproull).
def line_gupta_sproull_simple(r0, c0, r1, c1, filter: str = "gaussian"):
    """AA-06 as the course writes it: one Bresenham step at a time (kept to check the fast one).

    Same parameters and result as :func:`line_gupta_sproull`.

    >>> rr, cc, val = line_gupta_sproull_simple(0, 0, 0, 2)
    >>> rr.tolist(), cc.tolist()
    ([-1, 0, 1, -1, 0, 1, -1, 0, 1], [0, 0, 0, 1, 1, 1, 2, 2, 2])
    >>> val.round(4).tolist()
    [0.0432, 1.0, 0.0432, 0.0432, 1.0, 0.0432, 0.0432, 1.0, 0.0432]
    """
    r0, c0, dx, dy, steep, sm, sn = _gupta_sproull_octant(r0, c0, r1, c1)
    if dx == 0:
        return np.array([r0], np.intp), np.array([c0], np.intp), distance_filter([0.0], filter)
    norm = np.sqrt(dx * dx + dy * dy)
    e, inc_h, inc_d = 2 * dy - dx, 2 * dy, 2 * (dy - dx)     # the course's decision variable
    x = y = 0
    numerator = 0                    # a x + b y + c with a = dy, b = -dx, c = 0 at the start
    rows, cols, dists = [], [], []
    while True:
        for j in (-1, 0, 1):         # the pixel and its neighbours across the minor axis
            r, c = _unfold(r0, c0, steep, sm, sn, x, y + j)
            rows.append(r)
            cols.append(c)
            dists.append(abs(numerator - j * dx) / norm)
        if x == dx:
            break
        x, numerator = x + 1, numerator + dy
        if e > 0:                    # the course's test: strictly positive -> diagonal step
            y, numerator, e = y + 1, numerator - dx, e + inc_d
        else:
            e += inc_h
    val = distance_filter(dists, filter)
    keep = val > 0
    return (np.array(rows, np.intp)[keep], np.array(cols, np.intp)[keep], val[keep])


def line_gupta_sproull(r0, c0, r1, c1, filter: str = "gaussian"):
    """AA-06: Gupta-Sproull antialiased segment between integer end points.

    Parameters
    ----------
    r0, c0, r1, c1 : int
        End points (row, col), both drawn.
    filter : {"gaussian", "cone"}
        Intensity as a function of distance, see :func:`distance_filter`.

    Returns
    -------
    rr, cc : (N,) intp arrays
        For every Bresenham pixel, itself and its two neighbours across the minor axis (pixels
        with zero intensity are left out), so the 3x3 neighbourhoods of the course are covered.
    val : (N,) float array
        ``filter(D)`` with ``D = |a x + b y + c| / sqrt(a^2 + b^2)`` the distance of the pixel
        centre to the line (a = dy, b = -dx).

    Notes
    -----
    The course: Bresenham with ``e = 2 dy - dx``, ``IncH = 2 dy``, ``IncD = 2 (dy - dx)``, a
    diagonal step when ``e > 0`` (so a tie steps horizontally), generalised to the eight
    octants by swapping and mirroring the axes. Along the loop the numerator ``a x + b y + c``
    grows by ``dy`` per major step and falls by ``dx`` per minor step (incremental, as
    Gupta-Sproull's ``two_v_dx``). This vectorised form uses the closed form of that loop:
    after k steps the minor offset is ``ceil((2 k dy - dx) / (2 dx))`` (round half down) and
    the numerator ``k dy - j dx``; it equals :func:`line_gupta_sproull_simple`. End points get
    no special treatment (the original paper also adjusts the caps). A zero-length segment is
    the one pixel with ``filter(0)``.

    Examples
    --------
    >>> rr, cc, val = line_gupta_sproull(0, 0, 2, 2)
    >>> rr.tolist(), cc.tolist()
    ([-1, 0, 1, 0, 1, 2, 1, 2, 3], [0, 0, 0, 1, 1, 1, 2, 2, 2])
    >>> val.round(3).tolist()
    [0.208, 1.0, 0.208, 0.208, 1.0, 0.208, 0.208, 1.0, 0.208]
    """
    r0, c0, dx, dy, steep, sm, sn = _gupta_sproull_octant(r0, c0, r1, c1)
    if dx == 0:
        return np.array([r0], np.intp), np.array([c0], np.intp), distance_filter([0.0], filter)
    k = np.arange(dx + 1, dtype=np.int64)
    y = (2 * k * dy + dx - 1) // (2 * dx)            # ceil((2 k dy - dx) / (2 dx))
    numerator = k * dy - y * dx
    j = np.array([-1, 0, 1])
    dist = np.abs(numerator[:, None] - j * dx) / np.sqrt(float(dx * dx + dy * dy))
    rr, cc = _unfold(r0, c0, steep, sm, sn, np.repeat(k, 3), (y[:, None] + j).ravel())
    val = distance_filter(dist.ravel(), filter)
    keep = val > 0
    return rr.astype(np.intp)[keep], cc.astype(np.intp)[keep], val[keep]
