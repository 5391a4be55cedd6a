"""Mutants of the 2D raster and clipping reference (LINE, CIRC, AA, CLIP, FILL).

Each entry is a plausible real bug planted in ``reference_impl/``: ``find`` occurs exactly once
in ``file`` and becomes ``replace`` (see ``conformance.mutants``). Each was planted in a
scratch copy and the cases of its algorithm ID run there (skimage and shapely): every one is
killed by a case of its ID except those with an ``equivalent`` field, which says why the mutant
changes no result the course defines in the cases' domain.
"""
from __future__ import annotations

from conformance.mutants import Mutant

LINES = "reference_impl/raster/lines.py"
CIRCLES = "reference_impl/raster/circles.py"
ELLIPSES = "reference_impl/raster/ellipses.py"
AA = "reference_impl/raster/antialias/"
SUPERSAMPLING = AA + "supersampling.py"
PATTERNS = AA + "patterns.py"
FILTERS = AA + "filters.py"
VORONOI = AA + "voronoi.py"
AA_LINES = "reference_impl/raster/antialiased_lines.py"
POINT = "reference_impl/clip/point.py"
COHEN = "reference_impl/clip/cohen_sutherland.py"
LIANG = "reference_impl/clip/liang_barsky.py"
HODGMAN = "reference_impl/clip/sutherland_hodgman.py"
PIP = "reference_impl/raster/point_in_polygon.py"
SCANLINE = "reference_impl/raster/scanline_fill.py"
SEED = "reference_impl/raster/seed_fill.py"


def _mutant(id, algorithm, file, find, replace, description, equivalent=""):
    return Mutant(id, algorithm, file, find, replace, description, equivalent)


MUTANTS = [
    # ------------------------------------------------------------------------------ LINE-01
    _mutant("LINE-01-half-down", "LINE-01", LINES,
            "return floor + (2 * remainder >= denominator)",
            "return floor + (2 * remainder > denominator)",
            "rounding to nearest sends ties down instead of up (floor(v + 1/2) loses its tie)"),
    _mutant("LINE-01-steep-threshold", "LINE-01", LINES,
            "    if abs(y2 - y1) <= abs(x2 - x1):\n        return _step_x(x1, y1, x2, y2, "
            "rounding)",
            "    if abs(y2 - y1) <= 2 * abs(x2 - x1):\n        return _step_x(x1, y1, x2, y2, "
            "rounding)",
            "switches to the y version only beyond slope 2, so steep lines get gaps"),
    _mutant("LINE-01-truncate-towards-floor", "LINE-01", LINES,
            "return floor + ((remainder > 0) & (floor < 0))",
            "return floor",
            "the course's (int) cast taken as floor: negative ordinates truncate the wrong way"),
    _mutant("LINE-01-reversed-offset", "LINE-01", LINES,
            "    if dx < 0:                          # same a = dy/dx, positive denominator\n"
            "        dx, dy = -dx, -dy",
            "    if dx < 0:                          # same a = dy/dx, positive denominator\n"
            "        dx = -dx",
            "a segment drawn right to left keeps the sign of dy: the slope flips"),
    # ------------------------------------------------------------------------------ LINE-02
    _mutant("LINE-02-batch-tie-rule", "LINE-02", LINES,
            "2 * minor, np.maximum(major - 1, 0),      # 2 dy and dx - 1 (0 for one pixel)",
            "2 * minor, major,      # 2 dy and dx - 1 (0 for one pixel)",
            "the closed form rounds ties up (e >= 0): identical to skimage's d >= 0, against "
            "the course's strict test"),
    _mutant("LINE-02-scalar-tie-rule", "LINE-02", LINES,
            "        if e > 0:\n            y += sy",
            "        if e >= 0:\n            y += sy",
            "the eight-octant loop steps at midpoint ties (e >= 0)"),
    _mutant("LINE-02-course-diagonal-increment", "LINE-02", LINES,
            "    inc_d = 2 * (dy - dx)\n",
            "    inc_d = 2 * dy - dx\n",
            "the course's final form forgets the factor 2 on dx in IncD"),
    _mutant("LINE-02-minor-direction", "LINE-02", LINES,
            "np.where(steep, np.sign(dc), np.sign(dr))]).astype(np.float64)",
            "np.where(steep, np.sign(dc), np.abs(np.sign(dr)))]).astype(np.float64)",
            "shallow lines always step down the rows, whatever the direction of the end point"),
    _mutant("LINE-02-steep-at-diagonal", "LINE-02", LINES,
            "    steep = np.abs(dr) > np.abs(dc)\n    major = np.where(steep, np.abs(dr), "
            "np.abs(dc))",
            "    steep = np.abs(dr) >= np.abs(dc)\n    major = np.where(steep, np.abs(dr), "
            "np.abs(dc))",
            "diagonal segments take the rows as major axis",
            equivalent="at |dr| == |dc| the minor offset of step k is k on either axis (no tie "
                       "can occur), so the pixels are the same: the course leaves the choice "
                       "open"),
    # ------------------------------------------------------------------------------ LINE-03
    _mutant("LINE-03-connected-4-test", "LINE-03", LINES,
            "return bool(np.all(np.maximum(step_r, step_c) == 1))",
            "return bool(np.all(np.maximum(step_r, step_c) <= 1))",
            "8-connectivity accepts a repeated pixel (a step of 0) as connected"),
    _mutant("LINE-03-minimal-count", "LINE-03", LINES,
            "    if len(rr) != least:\n        return False",
            "    if len(rr) > least:\n        return False",
            "minimality accepts a segment with a missing pixel (fewer than max(|dr|, |dc|) + 1)"),
    _mutant("LINE-03-half-pixel-strict", "LINE-03", LINES,
            "return bool(np.all(inside & (np.abs(gap) <= abs(d_major))))",
            "return bool(np.all(inside & (np.abs(gap) <= 2 * abs(d_major))))",
            "the half-pixel test accepts a pixel a whole pixel away from the ideal segment"),
    _mutant("LINE-03-half-pixel-range", "LINE-03", LINES,
            "    inside = (t >= 0) & (t <= abs(d_major))",
            "    inside = t >= 0",
            "the half-pixel test forgets that a pixel must lie within the segment's extent"),
    # Bad lines from the batch form, which the case against shapely's geometry rejects with
    # none of the reference's predicates (conformance/cases/lines_circles.py).
    _mutant("LINE-03-batch-one-pixel-short", "LINE-03", LINES,
            "    counts = major + 1",
            "    counts = major",
            "every batch line stops one pixel before its end (not minimal, the end missing)"),
    _mutant("LINE-03-batch-minor-ceil", "LINE-03", LINES,
            "minor = np.floor((k * twice_minor + bias) / twice_major)",
            "minor = np.ceil((k * twice_minor + bias) / twice_major)",
            "the batch form's minor offset rounded up: pixels off the ideal segment by more "
            "than 1/2"),
    # ------------------------------------------------------------------------------ CIRC-01
    _mutant("CIRC-01-initial-decision", "CIRC-01", CIRCLES,
            "    h = 1 - radius\n",
            "    h = -radius\n",
            "h0 = -r instead of 1 - r (e0 = 5/4 - r rounded the wrong way)"),
    _mutant("CIRC-01-tie-to-east", "CIRC-01", CIRCLES,
            "        if h < 0:\n            h = h + 2 * x + 3",
            "        if h <= 0:\n            h = h + 2 * x + 3",
            "h == 0 (midpoint outside, e = 1/4) taken as inside: E instead of SE"),
    _mutant("CIRC-01-south-east-increment", "CIRC-01", CIRCLES,
            "h = h + 2 * (x - y) + 5",
            "h = h + 2 * (x - y) + 3",
            "the SE increment 2(x - y) + 5 written + 3"),
    _mutant("CIRC-01-centre-row-for-column", "CIRC-01", CIRCLES,
            "    return r + y8, c + x8",
            "    return r + y8, r + x8",
            "the circle is centred on (r, r): the column of the centre is ignored"),
    _mutant("CIRC-01-one-image-missing", "CIRC-01", CIRCLES,
            "y8 = np.stack([y, -y, y, -y, x, -x, x, -x], axis=1).ravel()",
            "y8 = np.stack([y, -y, y, -y, x, -x, x, x], axis=1).ravel()",
            "the eighth image (-y, -x) is written (-y, x): one octant is missing"),
    # ------------------------------------------------------------------------------ CIRC-02
    _mutant("CIRC-02-region-switch", "CIRC-02", ELLIPSES,
            "while aa * (2 * y - 1) > 2 * bb * (x + 1):          # region 1",
            "while aa * y > bb * x:          # region 1",
            "region 1 ends where the slope is -1 at the pixel, not at the midpoint"),
    _mutant("CIRC-02-region2-start", "CIRC-02", ELLIPSES,
            "4 * aa * (y - 1) ** 2 - 4 * aa * bb   # 4 f(x + 1/2, y - 1)",
            "4 * aa * y ** 2 - 4 * aa * bb   # 4 f(x + 1/2, y - 1)",
            "region 2's first decision at (x + 1/2, y) instead of (x + 1/2, y - 1)"),
    _mutant("CIRC-02-radii-swapped", "CIRC-02", ELLIPSES,
            'x, y = ellipse_quadrant(integer_radius(c_radius, "c_radius"),\n'
            '                            integer_radius(r_radius, "r_radius"))',
            'x, y = ellipse_quadrant(integer_radius(r_radius, "r_radius"),\n'
            '                            integer_radius(c_radius, "c_radius"))',
            "the ellipse's half-axes exchanged (rows for columns)"),
    _mutant("CIRC-02-flat-tip", "CIRC-02", ELLIPSES,
            "    xs.extend(range(x + 1, a + 1))                      # the tip of a flat ellipse",
            "    xs.extend(range(x + 1, a))                      # the tip of a flat ellipse",
            "the tip of a flat ellipse stops one pixel short (off by one)"),
    _mutant("CIRC-02-region1-tie", "CIRC-02", ELLIPSES,
            "        if d1 < 0:\n            d1 += 4 * bb * (2 * x + 3)\n",
            "        if d1 <= 0:\n            d1 += 4 * bb * (2 * x + 3)\n",
            "region 1 keeps the row when the midpoint lies exactly on the ellipse",
            equivalent="4 f(x + 1, y - 1/2) = 4 b^2 (x + 1)^2 + a^2 (2y - 1)^2 - 4 a^2 b^2 is "
                       "never 0 in region 1 for radii 0..150 (searched exhaustively; odd a "
                       "makes it odd): the midpoint never lies on the ellipse there, so the tie "
                       "rule decides nothing in the case's domain (radii <= 100)"),
    # ------------------------------------------------------------------------------ AA-01
    _mutant("AA-01-samples-at-corners", "AA-01", SUPERSAMPLING,
            "    x = (np.arange(cols * k) + 0.5) / k\n",
            "    x = np.arange(cols * k) / k\n",
            "supersamples at the sub-squares' left edges instead of their centres"),
    _mutant("AA-01-window-shifted", "AA-01", SUPERSAMPLING,
            "    start = pad - margin\n",
            "    start = pad - margin + 1\n",
            "the box filter averages a block shifted by one sample"),
    _mutant("AA-01-rows-off-by-one", "AA-01", SUPERSAMPLING,
            "    y = (np.arange(rows * k) + 0.5) / k\n",
            "    y = (np.arange(rows * k) + 1.5) / k\n",
            "the sample rows are off by one sample"),
    # ------------------------------------------------------------------------------ AA-02
    _mutant("AA-02-regular-corners", "AA-02", PATTERNS,
            "    centres = (np.arange(side) + 0.5) / side\n    ox, oy = np.meshgrid(centres, "
            "centres)\n    return _per_pixel",
            "    centres = np.arange(side) / side\n    ox, oy = np.meshgrid(centres, centres)\n"
            "    return _per_pixel",
            "the regular grid at the sub-squares' corners instead of their centres"),
    _mutant("AA-02-jitter-shared", "AA-02", PATTERNS,
            "(cy.ravel() + jitter[1]) / side)",
            "(cy.ravel() + jitter[0]) / side)",
            "the same random number jitters x and y (samples on the strata's diagonals)"),
    _mutant("AA-02-poisson-radius-not-squared", "AA-02", PATTERNS,
            "keep = np.all(d2 >= radius * radius, axis=1)",
            "keep = np.all(d2 >= radius, axis=1)",
            "the squared distance compared with r instead of r^2"),
    _mutant("AA-02-poisson-own-pixel-only", "AA-02", PATTERNS,
            "near = np.concatenate([points[rr + 1 + dr, cc + 1 + dc] for dr in (-1, 0, 1)\n"
            "                                   for dc in (-1, 0, 1)], axis=1)",
            "near = np.concatenate([points[rr + 1 + dr, cc + 1 + dc] for dr in (0,)\n"
            "                                   for dc in (0,)], axis=1)",
            "Poisson disk checks the darts of its own pixel only: samples cluster across "
            "pixel borders"),
    _mutant("AA-02-adaptive-always-split", "AA-02", PATTERNS,
            "split = np.ptp(values, axis=1) > tolerance if level < levels",
            "split = np.ptp(values, axis=1) >= tolerance if level < levels",
            "adaptive sampling refines every cell (>= 0 always holds): regular 9x9 at 5 times "
            "the cost"),
    _mutant("AA-02-adaptive-children-misplaced", "AA-02", PATTERNS,
            "x0 = (x0[split][:, None] + (ox * side - 0.5) * child[:, None]).ravel()",
            "x0 = (x0[split][:, None] + (ox * side) * child[:, None]).ravel()",
            "the refined cells are shifted by half a cell to the right"),
    # ------------------------------------------------------------------------------ AA-03
    _mutant("AA-03-gaussian-sigma-not-squared", "AA-03", FILTERS,
            "weights = np.exp(-(ox ** 2 + oy ** 2) / (2 * sigma ** 2))",
            "weights = np.exp(-(ox ** 2 + oy ** 2) / (2 * sigma))",
            "the Gaussian divides by 2 sigma instead of 2 sigma^2"),
    _mutant("AA-03-sigma-rule", "AA-03", FILTERS,
            "return 0.3 * ((size - 1) / 2 - 1) + 0.8",
            "return 0.3 * ((size - 1) / 2) + 0.8",
            "OpenCV's sigma rule without its - 1 (sigma 1.1, 1.4, 1.7 for 3, 5, 7)"),
    _mutant("AA-03-cone-radius-half-side", "AA-03", FILTERS,
            "reach = size / (2 * k) * np.sqrt(2)",
            "reach = size / (2 * k)",
            "the grid cone's radius is the footprint's half side, not its half diagonal "
            "(corner samples get negative weights)"),
    _mutant("AA-03-kernel-unnormalised", "AA-03", FILTERS,
            "return weights / weights.sum()",
            "return weights",
            "the filter kernel's weights are not normalised to sum 1"),
    _mutant("AA-03-sample-cone-radius", "AA-03", FILTERS,
            "return np.maximum(1 - d / (np.sqrt(2) / 2), 0.0)",
            "return np.maximum(1 - d / np.sqrt(2), 0.0)",
            "the scattered samples' cone reaches the pixel's diagonal, not its half diagonal"),
    _mutant("AA-03-voronoi-bisector", "AA-03", VORONOI,
            "offset = (np.sum(other ** 2, axis=1) - np.sum(owners ** 2, axis=1)) / 2",
            "offset = (np.sum(other ** 2, axis=1) - np.sum(owners ** 2, axis=1))",
            "the Voronoi bisector's offset without its 1/2: cells cut at the wrong place"),
    _mutant("AA-03-voronoi-last-neighbour", "AA-03", VORONOI,
            "    for shift in range(1, width):\n",
            "    for shift in range(1, width - 1):\n",
            "each Voronoi cell ignores one neighbour (off by one): cells overlap"),
    # ------------------------------------------------------------------------------ AA-04
    _mutant("AA-04-band-width", "AA-04", AA_LINES,
            "half = width / 2 * np.array([-direction[1], direction[0]])",
            "half = width * np.array([-direction[1], direction[0]])",
            "the band is drawn twice as wide (half width taken as the width)"),
    _mutant("AA-04-missing-clip-side", "AA-04", AA_LINES,
            "for normal in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)):   # |x| <= 0.5",
            "for normal in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0)):   # |x| <= 0.5",
            "the pixel square is clipped by three sides only"),
    _mutant("AA-04-candidate-rows", "AA-04", AA_LINES,
            "rows_per_column = int(np.floor(2 * extent)) + 2",
            "rows_per_column = int(np.floor(2 * extent))",
            "too few candidate rows per column: pixels the band touches are left out"),
    # ------------------------------------------------------------------------------ AA-05
    _mutant("AA-05-cone-volume", "AA-05", AA_LINES,
            "CONE_VOLUME = np.pi / 3 ",
            "CONE_VOLUME = np.pi / 2 ",
            "the cone normalised by pi/2 instead of its volume pi/3"),
    _mutant("AA-05-wedge-outside-disk", "AA-05", AA_LINES,
            "total = antiderivative(hi) - antiderivative(lo) + (sweep - sweep_inside) / 6",
            "total = antiderivative(hi) - antiderivative(lo) + (sweep - sweep_inside) / 3",
            "the part of a wedge beyond the disk integrates to 1/3 instead of g(1) = 1/6"),
    _mutant("AA-05-no-reach", "AA-05", AA_LINES,
            "rr, cc = _candidate_pixels(p0, p1, width, reach=1.0)",
            "rr, cc = _candidate_pixels(p0, p1, width, reach=0.0)",
            "weighted sampling looks only at pixels the band covers, not those whose disk it "
            "meets"),
    # ------------------------------------------------------------------------------ AA-06
    _mutant("AA-06-sigma", "AA-06", AA_LINES,
            "GAUSSIAN_SIGMA = 1 / np.sqrt(2 * np.pi)",
            "GAUSSIAN_SIGMA = 1 / np.sqrt(np.pi)",
            "the Gaussian's sigma 1/sqrt(pi) instead of 1/sqrt(2 pi) (unit integral lost)"),
    _mutant("AA-06-vertical-distance", "AA-06", AA_LINES,
            "dist = np.abs(numerator[:, None] - j * dx) / np.sqrt(float(dx * dx + dy * dy))",
            "dist = np.abs(numerator[:, None] - j * dx) / float(dx)",
            "the distance along the minor axis instead of the perpendicular distance"),
    _mutant("AA-06-tie-rule", "AA-06", AA_LINES,
            "y = (2 * k * dy + dx - 1) // (2 * dx)            # ceil((2 k dy - dx) / (2 dx))",
            "y = (2 * k * dy + dx) // (2 * dx)            # ceil((2 k dy - dx) / (2 dx))",
            "Gupta-Sproull's Bresenham steps at ties (e >= 0)"),
    _mutant("AA-06-two-neighbours", "AA-06", AA_LINES,
            "    j = np.array([-1, 0, 1])\n",
            "    j = np.array([0, 1])\n",
            "only the pixel and one neighbour lit per step instead of three"),
    # ------------------------------------------------------------------------------ CLIP-01
    _mutant("CLIP-01-open-left", "CLIP-01", POINT,
            "return (xmin <= x) & (x <= xmax) & (ymin <= y) & (y <= ymax)",
            "return (xmin < x) & (x <= xmax) & (ymin <= y) & (y <= ymax)",
            "the left edge excluded (strict xmin < x)"),
    _mutant("CLIP-01-y-against-xmax", "CLIP-01", POINT,
            "return (xmin <= x) & (x <= xmax) & (ymin <= y) & (y <= ymax)",
            "return (xmin <= x) & (x <= xmax) & (ymin <= y) & (y <= xmax)",
            "y compared with xmax (a copy-paste slip)"),
    # ------------------------------------------------------------------------------ CLIP-02
    _mutant("CLIP-02-right-bit-sign", "CLIP-02", COHEN,
            "(RIGHT, 0, xmax, 1)", "(RIGHT, 0, xmax, -1)",
            "the RIGHT bit set for points left of xmax"),
    # (An open window, ">= 0" in the outcodes, is a bug too, but a moved point keeps its bit and
    # the loop never ends: the case times out, which costs the run its timeout.)
    _mutant("CLIP-02-intersection-parameter", "CLIP-02", COHEN,
            "t = (edge - out[axis]) / (other[axis] - out[axis])",
            "t = (edge - out[axis]) / (other[axis] - edge)",
            "the intersection parameter divided by the other end's distance to the boundary "
            "instead of the segment's extent"),
    _mutant("CLIP-02-reject-on-both-outside", "CLIP-02", COHEN,
            "        if code_a & code_b:\n            return None",
            "        if code_a and code_b:\n            return None",
            "trivial reject when both ends are outside, whatever their bits"),
    _mutant("CLIP-02-batch-no-snap", "CLIP-02", COHEN,
            "    moved[rows, axis] = edge\n    return moved",
            "    return moved",
            "the vectorised form does not put the moved point exactly on the boundary"),
    # ------------------------------------------------------------------------------ CLIP-03
    _mutant("CLIP-03-zmax-sign", "CLIP-03", COHEN,
            "(Z_ABOVE, 2, zmax, 1)", "(Z_ABOVE, 2, zmax, -1)",
            "the z > zmax bit set for points below zmax"),
    _mutant("CLIP-03-zmin-plane", "CLIP-03", COHEN,
            "(Z_BELOW, 2, zmin, -1)", "(Z_BELOW, 2, zmax, -1)",
            "the z < zmin bit tested against zmax (wrong plane)"),
    _mutant("CLIP-03-box-order", "CLIP-03", COHEN,
            "    xmin, ymin, zmin, xmax, ymax, zmax = box\n",
            "    xmin, ymin, xmax, ymax, zmin, zmax = box\n",
            "the box read as (xmin, ymin, xmax, ymax, zmin, zmax)"),
    # ------------------------------------------------------------------------------ CLIP-04
    _mutant("CLIP-04-strict-order", "CLIP-04", LIANG,
            "    if t_enter > t_exit:\n        return None                  # it leaves",
            "    if t_enter >= t_exit:\n        return None                  # it leaves",
            "the course's order taken strictly: a segment touching the window is rejected"),
    _mutant("CLIP-04-bottom-q", "CLIP-04", LIANG,
            "tests = ((-d[1], a[1] - ymin), ", "tests = ((-d[1], ymin - a[1]), ",
            "the bottom boundary's q with the wrong sign"),
    _mutant("CLIP-04-no-clamp", "CLIP-04", LIANG,
            "    return np.clip(point, box[:2], box[2:])",
            "    return point",
            "a cut end point is not clamped into the window (rounding leaves it an ulp out)"),
    _mutant("CLIP-04-exit-parallel", "CLIP-04", LIANG,
            "            if q < 0:\n                return None          # parallel",
            "            if q <= 0:\n                return None          # parallel",
            "a segment lying along a boundary line is rejected"),
    # ------------------------------------------------------------------------------ CLIP-05
    _mutant("CLIP-05-bottom-sign", "CLIP-05", HODGMAN,
            "((0, xmin, -1), (0, xmax, 1), (1, ymin, -1), (1, ymax, 1))",
            "((0, xmin, -1), (0, xmax, 1), (1, ymin, 1), (1, ymax, 1))",
            "the bottom boundary keeps the wrong side"),
    _mutant("CLIP-05-crossing-from-p", "CLIP-05", HODGMAN,
            "crossing = s + (edge - s[axis]) / (p[axis] - s[axis]) * (p - s)",
            "crossing = s + (edge - p[axis]) / (p[axis] - s[axis]) * (p - s)",
            "the crossing's parameter measured from the wrong end of the edge"),
    _mutant("CLIP-05-duplicate-crossing", "CLIP-05", HODGMAN,
            "            if (s[axis] if s_in else p[axis]) != edge:\n"
            "                output.append(crossing)",
            "            output.append(crossing)",
            "a crossing output again when the edge's inside end already lies on the boundary"),
    _mutant("CLIP-05-open-half-plane", "CLIP-05", HODGMAN,
            "s_in, p_in = sign * (s[axis] - edge) <= 0, sign * (p[axis] - edge) <= 0",
            "s_in, p_in = sign * (s[axis] - edge) < 0, sign * (p[axis] - edge) < 0",
            "a vertex on the boundary counted outside"),
    # ------------------------------------------------------------------------------ FILL-01
    _mutant("FILL-01-closed", "FILL-01", PIP,
            "inside[part] = np.all(signed < 0, axis=1)",
            "inside[part] = np.all(signed <= 0, axis=1)",
            "the half-plane test keeps boundary points (closed instead of strict)"),
    _mutant("FILL-01-orientation-ignored", "FILL-01", PIP,
            "normal = orientation * np.stack([edge[:, 1], -edge[:, 0]], axis=1)",
            "normal = np.stack([edge[:, 1], -edge[:, 0]], axis=1)",
            "the outward normals of a clockwise polygon point inwards"),
    # ------------------------------------------------------------------------------ FILL-02
    _mutant("FILL-02-boundary-kept", "FILL-02", PIP,
            "    return inside & ~on_polygon_boundary(points, vertices)",
            "    return inside",
            "boundary points are not set apart (the winding sum is undefined there)"),
    _mutant("FILL-02-positive-winding", "FILL-02", PIP,
            'inside = winding != 0 if rule == "nonzero" else (winding % 2) == 1',
            'inside = winding > 0 if rule == "nonzero" else (winding % 2) == 1',
            "non-zero rule read as positive winding: clockwise polygons are empty"),
    _mutant("FILL-02-vertex-not-on-boundary", "FILL-02", PIP,
            "result[part] = np.any((cross == 0) & (dot <= 0), axis=1)",
            "result[part] = np.any((cross == 0) & (dot < 0), axis=1)",
            "the boundary test misses the vertices (dot == 0 there)"),
    # ------------------------------------------------------------------------------ FILL-03
    _mutant("FILL-03-closed-span", "FILL-03", PIP,
            "spans = (y_low <= py) & (py < y_high)",
            "spans = (y_low <= py) & (py <= y_high)",
            "an edge counts its upper end too: a vertex on the ray counted twice"),
    _mutant("FILL-03-ray-tie", "FILL-03", PIP,
            "count[part] = np.sum(spans & (px < crossing_x(x_low, y_low, dx, dy, py)), axis=1)",
            "count[part] = np.sum(spans & (px <= crossing_x(x_low, y_low, dx, dy, py)), axis=1)",
            "a crossing exactly at the point counts: right edges become inside"),
    _mutant("FILL-03-low-end-by-x", "FILL-03", PIP,
            "start_is_low = start[:, 1] <= end[:, 1]",
            "start_is_low = start[:, 0] <= end[:, 0]",
            "an edge's lower end chosen by x instead of y"),
    # ------------------------------------------------------------------------------ FILL-04
    _mutant("FILL-04-first-vertex-turn", "FILL-04", PIP,
            "extreme = np.lexsort((poly[:, 1], poly[:, 0]))[0]",
            "extreme = 0",
            "orientation read from the first vertex's turn, which may be re-entrant"),
    _mutant("FILL-04-collinear-rejected", "FILL-04", PIP,
            "if np.any((turns == 0) & (dots < 0)) or",
            "if np.any((turns == 0) & (dots > 0)) or",
            "a straight (collinear) vertex makes the polygon non-convex, a spike does not"),
    _mutant("FILL-04-total-turn", "FILL-04", PIP,
            "return bool(abs(np.arctan2(turns, dots).sum()) < 3 * np.pi)",
            "return bool(abs(np.arctan2(turns, dots).sum()) < 5 * np.pi)",
            "a star polygon turning twice around (a pentagram) is called convex"),
    # ------------------------------------------------------------------------------ FILL-05
    _mutant("FILL-05-span-floor", "FILL-05", SCANLINE,
            "start = np.clip(np.ceil(x[0::2]), col0, col1 + 1).astype(np.intp)",
            "start = np.clip(np.floor(x[0::2]), col0, col1 + 1).astype(np.intp)",
            "spans start at floor(x_left): the pixel left of the edge is filled"),
    _mutant("FILL-05-upper-end-included", "FILL-05", SCANLINE,
            "np.minimum(np.ceil(y_high) - 1, row1) - first + 1, 0)",
            "np.minimum(np.floor(y_high), row1) - first + 1, 0)",
            "an edge covers its upper end row too (y_low <= y <= y_high)"),
    _mutant("FILL-05-lca-order", "FILL-05", SCANLINE,
            "order = np.lexsort((dx / dy, x, y))",
            "order = np.lexsort((x, dx / dy, y))",
            "LCA sorted by dx/dy before x"),
    _mutant("FILL-05-simple-ymax", "FILL-05", SCANLINE,
            "active = [edge for edge in active if y < edge.ymax]",
            "active = [edge for edge in active if y <= edge.ymax]",
            "the course's loop keeps an edge on its ymax line"),
    # ------------------------------------------------------------------------------ FILL-06
    _mutant("FILL-06-scanline-no-diagonal", "FILL-06", SEED,
            "reach = 1 if connectivity == 8 else 0",
            "reach = 0",
            "the scan-line seed fill ignores diagonal neighbours when 8-connected"),
    _mutant("FILL-06-run-search", "FILL-06", SEED,
            "hi = bisect_right(starts[nr], right + reach)",
            "hi = bisect_left(starts[nr], right + reach)",
            "a run of the next row starting exactly at the span's end is not pushed"),
    _mutant("FILL-06-stack-diagonal-missing", "FILL-06", SEED,
            "(1, 1), (1, -1), (-1, 1), (-1, -1))}",
            "(1, 1), (1, -1), (-1, 1))}",
            "the 8-neighbourhood lacks one diagonal"),
]
