"""The reference's own algorithm judged exactly where its renderers compute another (CIRC-02,
AA-06) or reach only part of the input domain (SHADE-04's lookups: the scenes wrap by repeat
and mirror only, inside a few tiles; VIEW-02's look-at: every scene's up is far from the view
direction; LINE-01's first version, which no renderer draws: its steep lines are
disconnected), against the exact-arithmetic oracle
(``oracles/exact_arithmetic.py``).

skimage's ellipse is Zingl's and its antialiased line is Zingl's ``plotLineAA``: their cases
(``lines_circles.py``, ``antialiasing.py``) are known divergences whose bands are measured
around today's value, so a change of the midpoint ellipse or of Gupta-Sproull that stays
inside a band would pass them. These cases judge the definitions themselves, over the input
domain of ``docs/input-domains.md``: every pair of radii up to a bound and seeded draws far
beyond it, segments in every octant, of every kind (axis-aligned, diagonal, zero length, exact
midpoint ties, far from the origin, long), both filters and several sigmas.
"""
from __future__ import annotations

import numpy as np

from conformance.inputs.antialiasing import line_drawings
from conformance.inputs.lines import line_segments, radii_pairs
from conformance.judging.criteria import AtLeast, AtMost, Exact
from conformance.judging.measurement import Measurement
from conformance.judging.refusals import refusals_missed
from conformance.registry import case
from reference_impl.camera.viewing import look_at, world_from_camera
from reference_impl.errors import InvalidInputError
from reference_impl.geometry import classes
from reference_impl.raster.circles import circle_octant
from reference_impl.raster.ellipses import (
    MAX_RADIUS,
    ellipse_perimeter,
    ellipse_quadrant,
    ellipse_quadrant_direct,
)
from reference_impl.raster.gupta_sproull import (
    distance_filter,
    line_gupta_sproull,
    line_gupta_sproull_simple,
)
from reference_impl.raster.line_equation import line_equation_x
from reference_impl.shading.texture import checkerboard, sample_bilinear, sample_nearest

ELLIPSE_SEED, SEGMENT_SEED = 29, 31
# Every pair of radii 0..ALL_RADII (961 ellipses: zero, equal, thin, flat tips), then seeded
# pairs up to FAR_RADIUS, and large ones up to MAX_RADIUS (10^6), where 4 f reaches 2^83 and a
# decision kept in floating point would round: about 4 s in all, most of it the largest.
ALL_RADII = 30
N_FAR, FAR_RADIUS = 24, 1000
LARGE_RADII = ((100_000, 3), (3, 100_000), (150_000, 200_000), (MAX_RADIUS, MAX_RADIUS - 1))
# Circles and ellipses are drawn about a centre whose row and column differ and are not 0.
CENTRE = (23, -17)


def _ellipse_radii():
    pairs = [(r, c) for r in range(ALL_RADII + 1) for c in range(ALL_RADII + 1)]
    pairs += [tuple(p) for p in radii_pairs(ELLIPSE_SEED, N_FAR, FAR_RADIUS).tolist()]
    return pairs + list(LARGE_RADII)


@case("CIRC-02", scene=f"every pair of radii 0..{ALL_RADII}, {N_FAR} seeded pairs to "
      f"{FAR_RADIUS} (seed {ELLIPSE_SEED}), radii to {MAX_RADIUS:,}", oracle="exact",
      metric="differing_pixels", criterion=Exact(0),
      expect={"quadrant_order_differences": Exact(0), "region1_not_nearest": Exact(0)},
      covers=("radius-zero", "radii-equal", "radius-thin", "flat-tip", "radii-large",
              "radius-max", "radii-random", "region-switch", "centre-offset", "direct-form"))
def midpoint_ellipse_against_exact_walk(oracle) -> Measurement:
    """The midpoint ellipse against Foley et al.'s MidpointEllipse walked in exact arithmetic.

    ``differing_pixels``: pixels of ``ellipse_perimeter`` about an off-origin centre not in the
    four-fold exact quadrant, or the other way round (radii up to 2 FAR_RADIUS: the drawn
    perimeter is the quadrant mirrored); ``quadrant_order_differences``: quadrants of
    ``ellipse_quadrant`` and ``ellipse_quadrant_direct`` that are not the exact walk pixel for
    pixel, in order;
    ``region1_not_nearest``: pixels of the reference's region 1 that are not the row nearest
    the curve in their column (radii up to FAR_RADIUS, in rationals).
    """
    pairs = _ellipse_radii()
    differing, order, not_nearest, worst = 0, 0, 0, []
    for r_radius, c_radius in pairs:
        walk = oracle.ellipse_quadrant(c_radius, r_radius)
        forms = (ellipse_quadrant, ellipse_quadrant_direct)
        quadrants = [list(zip(x.tolist(), y.tolist()))
                     for x, y in (form(c_radius, r_radius) for form in forms)]
        order += sum(quadrant != walk for quadrant in quadrants)
        if max(r_radius, c_radius) > 2 * FAR_RADIUS:
            continue
        not_nearest += oracle.ellipse_region1_violations(c_radius, r_radius, quadrants[0])
        rr, cc = ellipse_perimeter(*CENTRE, r_radius, c_radius)
        ours = set(zip((rr - CENTRE[0]).tolist(), (cc - CENTRE[1]).tolist()))
        exact = {(sy * py, sx * px) for px, py in walk for sx in (1, -1) for sy in (1, -1)}
        if ours != exact:
            differing += len(ours ^ exact)
            worst.append((r_radius, c_radius))
    return Measurement({"differing_pixels": float(differing),
                        "quadrant_order_differences": float(order),
                        "region1_not_nearest": float(not_nearest),
                        "ellipses": float(len(pairs))}, {},
                       {"seed": ELLIPSE_SEED, "radii_differing": worst[:20]}, {},
                       f"{differing} differing pixels over {len(pairs)} ellipses (radii up to "
                       f"{MAX_RADIUS:,}); {order} quadrants in another order; {not_nearest} "
                       f"region-1 pixels not the nearest row")


# Segments: the seeded drawings of the AA cases, one of each of the eight octants and of the
# axes and diagonals, a zero-length one, exact midpoint ties (even major, odd minor extent),
# a long one and one 2^40 pixels from the origin (int64 pixel arithmetic, float distances).
FAR = 2 ** 40
KIND_SEGMENTS = [(0, 0, dr, dc) for dr, dc in
                 ((5, 17), (17, 5), (-5, 17), (-17, 5), (5, -17), (17, -5), (-5, -17), (-17, -5),
                  (0, 9), (0, -9), (9, 0), (-9, 0), (7, 7), (-7, 7), (7, -7), (-7, -7),
                  (0, 0), (30, 7), (-7, -30), (4, 1), (-1, -4),
                  (0, 1), (1, 0), (1, 1), (-1, 1), (1, -1))]         # one step: two pixels
KIND_SEGMENTS += [(3, -2, 3 + 1201, -2 + 4000), (FAR, -FAR, FAR + 13, -FAR + 40)]
N_RANDOM_SEGMENTS = 200
# The cone filter costs a quadrature a distinct distance (about 0.2 ms): the kind segments but
# the long and the far one, and 12 drawings.
N_CONE_DRAWINGS = 12
# Sigmas of distance_filter besides the default 1 / sqrt(2 pi): narrower and wider than a pixel.
SIGMAS = (0.15, 0.5, 1.0, 3.0)
# |reference - definition| over every lit pixel: measured 2.2e-16 with the Gaussian and 5.6e-16
# with the cone (the reference integrates the cone in closed form, the oracle by quadrature to
# an absolute 1e-14 before the division by pi / 3: 2.2e-14 measured on the 4,000-step segment,
# left out of the cone's set for time). 1e-13 is 4.5 times that quadrature noise;
# a sigma off by 1 %, a distance along the minor axis or a tie stepped the other way moves a
# value by 1e-3 or more.
VALUE_BOUND = 1e-13


def _segments():
    rng = np.random.default_rng(SEGMENT_SEED)
    drawn = rng.integers(-300, 301, (N_RANDOM_SEGMENTS, 4)).tolist()
    return line_drawings(11) + KIND_SEGMENTS + [tuple(s) for s in drawn]


def _compare(ours, exact):
    """(pixels in one set only, largest |value difference| over the pixels both light)."""
    both = ours.keys() & exact.keys()
    largest = max((abs(ours[p] - exact[p]) for p in both), default=0.0)
    return len(ours.keys() ^ exact.keys()), largest


@case("AA-06", scene=f"{len(line_drawings(11)) + len(KIND_SEGMENTS)} segments of every kind and "
      f"{N_RANDOM_SEGMENTS} seeded in [-300, 300]^2 (seed {SEGMENT_SEED}), both filters, "
      f"{len(SIGMAS)} sigmas", oracle="exact", metric="value.max_abs_error",
      criterion=AtMost(VALUE_BOUND),
      expect={"differing_pixels": Exact(0), "sigma.max_abs_error": AtMost(VALUE_BOUND)},
      covers=("octant-all", "axis-aligned", "diagonal", "zero-length", "midpoint-tie",
              "far-from-origin", "long-segment", "filter-gaussian", "filter-cone",
              "cone-support-edge", "sigma-range", "random-segments"))
def gupta_sproull_against_definition(oracle) -> Measurement:
    """Gupta-Sproull against its definition: Bresenham's pixels from rationals, ``D^2`` exact.

    ``value.max_abs_error`` is the largest |reference - definition| over every pixel both
    light, with either filter; ``differing_pixels`` counts pixels lit by one side only;
    ``sigma.max_abs_error`` is distance_filter's against the definition on distances 0..2: the
    Gaussian at other sigmas, the cone past its support.
    """
    segments = _segments()
    differing, largest, cone_pixels = 0, 0.0, 0
    kinds = len(segments) - N_RANDOM_SEGMENTS
    cone_segments = set(range(kinds - 2)) | set(range(N_CONE_DRAWINGS))
    for index, segment in enumerate(segments):
        r0, c0, r1, c1 = segment
        for filter in ("gaussian", "cone") if index in cone_segments else ("gaussian",):
            exact = oracle.gupta_sproull(*segment, filter=filter)
            # the course's loop too, on the kinds (its pixel loop is slow on the long ones)
            forms = (line_gupta_sproull, line_gupta_sproull_simple) \
                if index < kinds - 2 else (line_gupta_sproull,)
            for form in forms:
                rr, cc, val = form(r0, c0, r1, c1, filter=filter)
                ours = {(int(r), int(c)): float(v) for r, c, v in zip(rr, cc, val)}
                count, worst = _compare(ours, exact)
                differing, largest = differing + count, max(largest, worst)
            cone_pixels += len(exact) if filter == "cone" else 0
    # distance_filter on its own: every sigma, and the cone up to and past its support (1.5)
    distances = np.linspace(0.0, 2.0, 81)
    sigma_error = max(float(np.max(np.abs(distance_filter(distances, "gaussian", sigma)
                                          - oracle.distance_filter(distances, "gaussian",
                                                                   sigma))))
                      for sigma in SIGMAS)
    sigma_error = max(sigma_error, float(np.max(np.abs(
        distance_filter(distances, "cone") - oracle.distance_filter(distances, "cone")))))
    return Measurement({"value.max_abs_error": largest, "differing_pixels": float(differing),
                        "sigma.max_abs_error": sigma_error, "segments": float(len(segments)),
                        "cone_pixels": float(cone_pixels)}, {},
                       {"seed": SEGMENT_SEED, "sigmas": list(SIGMAS)}, {},
                       f"max |reference - definition| {largest:.3g} over {len(segments)} "
                       f"segments; {differing} pixels lit by one side only")


# Texture lookups at the borders: image sizes from one texel to non-square and not powers of
# two, (u, v) drawn over [-3, 4]^2 (three tiles either side), on every texel edge k / W of the
# power-of-two sizes (where nearest changes texel and bilinear's weight is 0 or 1/2), on 0 and 1
# and one ulp either side of them (where the wrap modes part).
TEXTURE_SEED = 37
TEXTURE_SIZES = ((1, 1), (1, 5), (4, 4), (3, 7), (8, 2), (16, 16))
N_TEXTURE_POINTS = 300
WRAPS, FILTERS = ("repeat", "clamp", "mirror"), ("nearest", "bilinear")
# |reference - definition| over every lookup: measured 1.7e-15 (the reference blends in floats
# with weights taken from u W - 1/2 up to 64 texels from the origin); 1e-14 is 6 times that,
# while a texel off by one or a wrong wrap reads another random texel (order 0.1).
TEXTURE_BOUND = 1e-14


def _texture_points(rng, height: int, width: int) -> np.ndarray:
    """Seeded (u, v) over [-3, 4]^2, then the borders: 0, 1, one ulp either side, other tiles'
    edges, and where the size is a power of two (so that ``k / W`` and ``u W`` are exact in
    floating point) every texel edge. (For other sizes ``fl(k / W) W`` rounds onto ``k`` where
    the exact product lies an ulp below it: the float lookup and the rational one then read
    neighbouring texels, a difference of the input's rounding, not of the lookup.)"""
    special = [0.0, 1.0, -0.0, np.nextafter(0.0, -1.0), np.nextafter(0.0, 1.0),
               np.nextafter(1.0, 0.0), np.nextafter(1.0, 2.0), -1.0, 2.0, 3.5, -2.5]

    def edges(size):
        exact = size & (size - 1) == 0
        return [k / size for k in range(-size, 2 * size + 1)] if exact else []
    along_u, along_v = np.array(special + edges(width)), np.array(special + edges(height))
    drawn = rng.uniform(-3, 4, (N_TEXTURE_POINTS, 2))
    on_u = np.column_stack([along_u, rng.uniform(-3, 4, len(along_u))])
    on_v = np.column_stack([rng.uniform(-3, 4, len(along_v)), along_v])
    corners = np.array([(a, b) for a in special for b in special])
    return np.vstack([drawn, on_u, on_v, corners])


@case("SHADE-04", scene=f"{len(TEXTURE_SIZES)} texture sizes (1x1 to 16x16, non-square) x "
      f"{N_TEXTURE_POINTS} seeded (u, v) in [-3, 4]^2 (seed {TEXTURE_SEED}) and every texel "
      f"edge, 0, 1 and their neighbours; 3 wraps x 2 filters", oracle="exact",
      metric="max_abs_error", criterion=AtMost(TEXTURE_BOUND),
      covers=("texture-wrap-repeat", "texture-wrap-clamp", "texture-wrap-mirror",
              "texture-filter-nearest", "texture-filter-bilinear",
              "uv-outside-unit", "texel-edge", "texture-border", "texture-one-texel",
              "texture-non-square"))
def texture_lookup_against_definition(oracle) -> Measurement:
    """sample_nearest and sample_bilinear against OpenGL 4.5's lookups and wrap modes (section
    8.14.2, table 8.20) in rationals, over random textures and (u, v) at the borders."""
    rng = np.random.default_rng(TEXTURE_SEED)
    largest, lookups, worst = 0.0, 0, None
    for height, width in TEXTURE_SIZES:
        image = rng.uniform(0, 1, (height, width, 3))
        uv = _texture_points(rng, height, width)
        for wrap in WRAPS:
            for filter, sample in (("nearest", sample_nearest), ("bilinear", sample_bilinear)):
                error = np.abs(sample(image, uv, wrap)
                               - oracle.texture_lookup(image, uv, filter, wrap)).max(axis=1)
                lookups += len(uv)
                if error.max() > largest:
                    largest = float(error.max())
                    worst = [height, width, wrap, filter, uv[int(error.argmax())].tolist()]
    return Measurement({"max_abs_error": largest, "lookups": float(lookups)}, {},
                       {"seed": TEXTURE_SEED, "worst": worst}, {},
                       f"max |reference - definition| {largest:.3g} over {lookups} lookups")


# The procedural checkerboard (scene files' ``checkerboard`` textures): ``squares`` = (across,
# down) squares, column j in square floor(j across / width) and row i in floor(i down / height),
# the top-left square colors[0], alternating; colours left out: white, then black.
CHECKERBOARDS = ((1, 1, (1, 1)), (4, 2, (2, 1)), (7, 5, (3, 2)), (64, 64, (8, 8)),
                 (5, 9, (5, 9)), (10, 3, (4, 3)))
CHECKER_COLOURS = ((0.2, 0.4, 0.6), (0.9, 0.1, 0.0))


@case("SHADE-04", scene=f"{len(CHECKERBOARDS)} checkerboards (1x1 to 64x64, sizes not multiples "
      "of the squares), default and given colours", oracle="exact", metric="texels.wrong",
      criterion=Exact(0), covers=("checkerboard",),
      description="SHADE-04 the procedural checkerboard texture against its definition, texel "
                  "by texel.")
def checkerboard_against_definition(oracle) -> Measurement:
    wrong = texels = 0
    for width, height, (across, down) in CHECKERBOARDS:
        for colours in (None, CHECKER_COLOURS):
            image = (checkerboard(width, height, (across, down)) if colours is None
                     else checkerboard(width, height, (across, down), colours))
            pair = ((1.0, 1.0, 1.0), (0.0, 0.0, 0.0)) if colours is None else colours
            for i in range(height):
                for j in range(width):
                    square = (i * down // height) + (j * across // width)
                    wrong += tuple(image[i, j].tolist()) != tuple(pair[square % 2])
                    texels += 1
    return Measurement({"texels.wrong": wrong, "texels": texels}, {},
                       {"boards": [list(b[:2]) + list(b[2]) for b in CHECKERBOARDS]}, {},
                       f"{wrong} of {texels} checkerboard texels not the definition's colour")


# Look-at with an up vector nearly parallel to the view: angles of 1e-2 to 1e-11 rad between
# them (and generic ones, 0.1 to pi/2), up scaled by 10^-6 to 10^6, and up exactly parallel.
# right = up x backward has length |up| sin(angle), so normalising it multiplies its rounding
# by 1 / sin(angle): the pose's error is C eps / sin(angle). Measured C <= 0.49 at the small
# angles and 1.0 at the generic ones (an ulp or two of a unit axis); 4 leaves four times that,
# while a wrong axis or order is off by order 1 (C ~ 1e15 at the generic angles). Below 1e-12
# |up| the reference refuses (its documented limit), so angles of 1e-11 and more must be
# accepted and exact parallels refused. With up left out (the y axis, the signature's
# default; N_DEFAULT_UP random poses, look_at and world_from_camera) measured C = 1.0: the same
# bound.
LOOK_AT_SEED = 43
LOOK_AT_ANGLES = (1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-11)
N_LOOK_AT = 60
N_DEFAULT_UP = 20
LOOK_AT_CONSTANT = 4.0
EPS = float(np.finfo(float).eps)


@case("VIEW-02", scene=f"look-at with up at 1e-2 to 1e-11 rad from the view direction, scaled "
      f"1e-6 to 1e6, generic and exactly parallel ({N_LOOK_AT} each, seed {LOOK_AT_SEED}); "
      f"{N_DEFAULT_UP} with up left out",
      oracle="exact", metric="error_constant", criterion=AtMost(LOOK_AT_CONSTANT),
      expect={"wrong_refusals": Exact(0), "default_up.error_constant": AtMost(LOOK_AT_CONSTANT)},
      covers=("up-near-view-direction", "up-scaled", "up-default"))
def look_at_near_parallel_against_decimals(oracle) -> Measurement:
    """world_from_camera against the pose in 60-digit decimals: ``error_constant`` is the
    largest |reference - exact| of the axes times sin(angle) / eps; ``wrong_refusals`` counts
    poses refused where one exists and parallel ups accepted."""
    rng = np.random.default_rng(LOOK_AT_SEED)
    worst, wrong = 0.0, 0
    for angle in (*LOOK_AT_ANGLES, None, 0.0):
        for _ in range(N_LOOK_AT):
            position, target = rng.uniform(-10, 10, (2, 3))
            if angle == 0.0:                        # exactly parallel: integer coordinates
                position, target = np.rint(position), np.rint(target) + [0, 0, 1]
            forward = (target - position) / np.linalg.norm(target - position)
            other = rng.normal(size=3)
            other -= other.dot(forward) * forward
            other /= np.linalg.norm(other)
            theta = rng.uniform(0.1, np.pi / 2) if angle is None else angle
            up = (np.cos(theta) * forward + np.sin(theta) * other) * 10 ** rng.uniform(-6, 6)
            if angle == 0.0:
                up = (target - position) * rng.integers(1, 5)
            exact = oracle.look_at_pose(position, target, up)
            try:
                ours = world_from_camera(position, target, up)
            except InvalidInputError:
                wrong += exact is not None
                continue
            if exact is None:
                wrong += 1
                continue
            error = float(np.max(np.abs(ours - exact)[:3, :3]))
            worst = max(worst, float(error * np.sin(theta) / EPS))
    # up left out: the y axis (the signature's default), for look_at and world_from_camera
    default = 0.0
    for _ in range(N_DEFAULT_UP):
        position, target = rng.uniform(-10, 10, (2, 3))
        exact = oracle.look_at_pose(position, target, (0.0, 1.0, 0.0))
        forward = (target - position) / np.linalg.norm(target - position)
        sine = float(np.sqrt(max(1.0 - forward[1] ** 2, 0.0)))
        error = max(float(np.max(np.abs(world_from_camera(position, target) - exact)[:3, :3])),
                    float(np.max(np.abs(look_at(position, target)[:3, :3] - exact[:3, :3].T))))
        default = max(default, error * sine / EPS)
    return Measurement({"error_constant": worst, "wrong_refusals": float(wrong),
                        "default_up.error_constant": default}, {},
                       {"seed": LOOK_AT_SEED, "angles": list(LOOK_AT_ANGLES)}, {},
                       f"pose error at most {worst:.3g} eps / sin(angle); {wrong} wrong "
                       f"refusals")


# The midpoint circle at the largest radius it takes (MAX_RADIUS = 10^6) and the one below it:
# a million steps of the decision variable (|h| up to 4e6), against the octant's closed
# definition with Python's exact integer square root (skimage's whole perimeter at that radius
# costs tens of seconds on a loaded machine; the octant, 707,108 points, about 2 s a radius).
LARGEST_RADII = (MAX_RADIUS, MAX_RADIUS - 1)


@case("CIRC-01", scene=f"the second octant at radii {MAX_RADIUS:,} (MAX_RADIUS) and "
      f"{MAX_RADIUS - 1:,}", oracle="exact", metric="differing_points",
      criterion=Exact(0), covers=("radius-max",))
def midpoint_circle_octant_against_definition(oracle) -> Measurement:
    """circle_octant at the largest radii against the octant's closed definition: each
    column's row the nearest by the midpoint test, one row a step at most. ``differing_points``
    counts the points of either list not in the other's place."""
    differing = 0
    for radius in LARGEST_RADII:
        x, y = circle_octant(radius)
        ours = list(zip(x.tolist(), y.tolist()))
        exact = oracle.midpoint_circle_octant(radius)
        differing += sum(a != b for a, b in zip(ours, exact)) + abs(len(ours) - len(exact))
    return Measurement({"differing_points": float(differing)}, {},
                       {"seed": None, "radii": list(LARGEST_RADII)}, {},
                       f"{differing} differing points of the octants at radii "
                       f"{', '.join(f'{r:,}' for r in LARGEST_RADII)}")


# LINE-01's first version (x stepping, the course's DroiteSimple) on every kind of segment of
# the LINE cases, steep ones included (its pixels are then disconnected, as the course's
# (1,1)-(5,6) example shows), ends in [-64, 64]^2 so that both roundings meet negative
# ordinates (towards zero and half up part there), plus one point and vertical segments, which
# it must refuse (no equation y = a x + b). About 0.3 s of rationals.
FIRST_VERSION_SEED, FIRST_VERSION_SEGMENTS, FIRST_VERSION_SPAN = 37, 600, 64


@case("LINE-01", scene=f"{FIRST_VERSION_SEGMENTS} segments of every kind (seed "
      f"{FIRST_VERSION_SEED}), ends in [-{FIRST_VERSION_SPAN}, {FIRST_VERSION_SPAN}]^2, both "
      f"roundings, the first (x stepping) version", oracle="exact",
      metric="first_version.pixels_differing", criterion=Exact(0),
      expect={"first_version.refusals_missed": Exact(0),
              # the draw must reach what makes the version: steep, vertical and point segments
              "steep_segments": AtLeast(1), "vertical_segments": AtLeast(1),
              "point_segments": AtLeast(1)},
      covers=("first-version", "first-version-vertical", "rounding-nearest",
              "rounding-truncate"))
def line_equation_x_against_definition(oracle) -> Measurement:
    """``line_equation_x`` against ``y = a x + b`` column by column in rationals.

    ``first_version.pixels_differing``: pixels (in order) of either line not in the other's
    place, over every non-vertical segment and both roundings; ``refusals_missed``: vertical
    segments it did not refuse with an input error.
    """
    segments, _ = line_segments(FIRST_VERSION_SEED, FIRST_VERSION_SEGMENTS, FIRST_VERSION_SPAN)
    differing, counts = 0, {"steep": 0, "vertical": 0, "point": 0}
    worst: list[tuple] = []
    verticals: list[tuple[int, int, int, int]] = []
    for r0, c0, r1, c1 in segments.tolist():
        counts["steep"] += abs(r1 - r0) > abs(c1 - c0) > 0
        counts["point"] += (r0, c0) == (r1, c1)
        for rounding in ("truncate", "nearest"):
            exact = oracle.line_from_equation(c0, r0, c1, r1, rounding)
            if exact is None:           # vertical: line_equation_x must refuse it
                verticals += [(c0, r0, c1, r1)] if rounding == "truncate" else []
                continue
            xx, yy = line_equation_x(c0, r0, c1, r1, rounding)
            ours = list(zip(xx.tolist(), yy.tolist()))
            wrong = sum(a != b for a, b in zip(ours, exact)) + abs(len(ours) - len(exact))
            if wrong and len(worst) < 10:
                worst.append((r0, c0, r1, c1, rounding))
            differing += wrong
    counts["vertical"] = len(verticals)
    missed = refusals_missed((line_equation_x, segment) for segment in verticals)
    return Measurement({"first_version.pixels_differing": float(differing),
                        "first_version.refusals_missed": float(missed),
                        **{f"{kind}_segments": float(n) for kind, n in counts.items()}}, {},
                       {"seed": FIRST_VERSION_SEED, "segments_differing": worst}, {},
                       f"{differing} pixels differ from y = a x + b in rationals over "
                       f"{len(segments)} segments and both roundings; {missed} of "
                       f"{len(verticals)} vertical segments not refused")


# The cross-ratio (A, B; C, D) = (AC / BC) / (AD / BD) of four collinear points: seeded points
# a + k u on lines of integer direction (every ratio exact in rationals), then the same four
# points through a projective map (x, y, z, w) -> (M p), which the cross-ratio is invariant
# under (the course's projective invariant). Measured 2.3e-16 relative at most, 3.2e-14 after
# the map (the points' parameters computed by dot products in floats, the images divided by
# w); 1e-9 still tells a wrong sign or a swapped point (another order of the points gives
# another ratio, off by order 1).
CROSS_SEED, CROSS_LINES = 43, 200
CROSS_BOUND = 1e-9


@case("MATH-07", scene=f"{CROSS_LINES} lines of four seeded collinear points (seed "
      f"{CROSS_SEED}), and their images by a projective map", oracle="exact",
      metric="cross_ratio.max_rel_error", criterion=AtMost(CROSS_BOUND),
      expect={"projected.max_rel_error": AtMost(CROSS_BOUND)}, covers=("cross-ratio",))
def cross_ratio_against_definition(oracle) -> Measurement:
    """``cross_ratio`` against (AC / BC) / (AD / BD) from the points' exact parameters along
    their line, and its invariance under a projective map of the four points."""
    from fractions import Fraction
    rng = np.random.default_rng(CROSS_SEED)
    worst = projected = 0.0
    for _ in range(CROSS_LINES):
        origin, direction = rng.integers(-8, 9, 3), rng.integers(-4, 5, 3)
        if not direction.any():
            direction[0] = 1
        ks = rng.choice(np.arange(-20, 21), 4, replace=False)
        points = [origin + k * direction for k in ks]
        ka, kb, kc, kd = (Fraction(int(k)) for k in ks)
        exact = float(((kc - ka) / (kc - kb)) / ((kd - ka) / (kd - kb)))
        ours = classes.cross_ratio(*points)
        worst = max(worst, abs(ours - exact) / abs(exact))
        matrix = np.eye(4) + rng.uniform(-0.3, 0.3, (4, 4))
        images = [(matrix @ np.append(p, 1.0)) for p in points]
        if min(abs(image[3]) for image in images) < 0.05:
            continue                   # a point sent (nearly) to infinity: no finite image
        moved = classes.cross_ratio(*(image[:3] / image[3] for image in images))
        projected = max(projected, abs(moved - exact) / abs(exact))
    return Measurement({"cross_ratio.max_rel_error": worst, "projected.max_rel_error": projected},
                       {}, {"seed": CROSS_SEED}, {},
                       f"cross_ratio off the exact ratio by {worst:.3g} relative at most, "
                       f"{projected:.3g} after a projective map")
