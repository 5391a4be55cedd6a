"""Oracle: shapely (GEOS) for exact 2D geometry: clipping, areas, point-in-polygon.

Conventions: shapely works in continuous (x, y) coordinates with no pixel grid. Where a pixel
grid is needed (coverage of a width-1 line), pixel (row r, col c) is the unit square
[c, c+1] x [r, r+1], so its centre is (c + 0.5, r + 0.5) as in docs/conventions.md. GEOS computes in
double precision; its results are exact up to rounding, which is why it judges areas to 1e-9.
"""
from __future__ import annotations

import numpy as np


class ShapelyOracle:
    name = "shapely"
    capabilities = frozenset({"clip_segment", "clip_polygon_area", "clip_polygon_parts",
                              "line_coverage", "point_in_polygon", "is_valid", "is_ccw",
                              "is_convex", "pixels_crossed", "pixels_adjacent", "segments_meet",
                              "cell_areas", "distances", "boundary_meets_boxes"})

    def available(self) -> tuple[bool, str]:
        try:
            import shapely
        except ImportError as exc:
            return False, f"shapely is not installed ({exc}); pip install '.[2d]'"
        return True, f"shapely {shapely.__version__} (GEOS {shapely.geos_version_string})"

    def clip_segment(self, p0, p1, window):
        """Segment p0-p1 clipped by ``window = (xmin, ymin, xmax, ymax)``.

        Returns ``None`` when nothing (or a single point) remains, else the two end points in
        the direction p0 -> p1.
        """
        from shapely.geometry import LineString, box
        piece = LineString([p0, p1]).intersection(box(*window))
        if piece.is_empty or piece.geom_type != "LineString" or piece.length == 0:
            return None
        a, b = np.asarray(piece.coords[0]), np.asarray(piece.coords[-1])
        direction = np.subtract(p1, p0)
        return (a, b) if np.dot(b - a, direction) >= 0 else (b, a)

    def clip_polygon_area(self, vertices, window) -> float:
        """Area of the intersection of a simple polygon with the window rectangle."""
        from shapely.geometry import Polygon, box
        return Polygon(vertices).intersection(box(*window)).area

    def clip_polygon_parts(self, vertices, window) -> int:
        """How many polygons the intersection with the window has (0 when it is empty).

        A concave subject can fall apart into several pieces, where Sutherland-Hodgman returns
        one polygon joined by zero-area bridges along the window's boundary.
        """
        from shapely.geometry import Polygon, box
        piece = Polygon(vertices).intersection(box(*window))
        if piece.is_empty:
            return 0
        parts = getattr(piece, "geoms", [piece])
        return sum(1 for part in parts if part.geom_type == "Polygon" and part.area > 0)

    def line_coverage(self, p0, p1, shape: tuple[int, int], width: float = 1.0) -> np.ndarray:
        """Exact area of each pixel covered by the rectangle of ``width`` around segment p0-p1.

        The rectangle has flat caps at the end points (no extension), as the course's
        unweighted area sampling of a line of width 1 assumes. Returns an array of ``shape``.
        """
        import shapely
        from shapely.geometry import LineString
        rows, cols = shape
        coverage = np.zeros(shape)
        if np.array_equal(p0, p1):
            return coverage          # a zero-length segment covers no area
        band = LineString([p0, p1]).buffer(width / 2, cap_style="flat")
        minx, miny, maxx, maxy = band.bounds
        r0, r1 = max(int(np.floor(miny)), 0), min(int(np.ceil(maxy)), rows)
        c0, c1 = max(int(np.floor(minx)), 0), min(int(np.ceil(maxx)), cols)
        if r0 >= r1 or c0 >= c1:
            return coverage
        rr, cc = np.mgrid[r0:r1, c0:c1]
        pixels = shapely.box(cc.ravel(), rr.ravel(), cc.ravel() + 1, rr.ravel() + 1)
        coverage[r0:r1, c0:c1] = shapely.area(shapely.intersection(pixels, band)).reshape(rr.shape)
        return coverage

    def pixels_crossed(self, p0, p1, rows, cols) -> np.ndarray:
        """For each pixel ``(rows[i], cols[i])``: does segment ``p0[i]``-``p1[i]`` ((x, y)
        points, one a pixel) meet its closed square [c, c+1] x [r, r+1]?

        >>> ShapelyOracle().pixels_crossed([[0.5, 0.5]] * 2, [[4.5, 1.5]] * 2, [0, 1], [0, 0])
        array([ True, False])
        """
        import shapely
        ends = np.stack([np.asarray(p0, float), np.asarray(p1, float)], axis=1)
        segments = shapely.linestrings(ends)
        cols, rows = np.asarray(cols, float), np.asarray(rows, float)
        return shapely.intersects(segments, shapely.box(cols, rows, cols + 1, rows + 1))

    def segments_meet(self, p0, p1, q0, q1) -> np.ndarray:
        """For each i: do the closed segments ``p0[i]``-``p1[i]`` and ``q0[i]``-``q1[i]``
        ((x, y) points) have a point in common?

        >>> ShapelyOracle().segments_meet([[0, 0], [0, 0], [1, 1]], [[2, 2], [2, 2], [1, 1]],
        ...                               [[1, 0], [3, 0], [1, 0]], [[1, 2], [3, 2], [1, 2]])
        array([ True, False,  True])
        """
        import shapely

        def segments(a, b):
            # A zero-length segment is its point: GEOS finds no intersection with a degenerate
            # two-point line string.
            a, b = np.asarray(a, float), np.asarray(b, float)
            lines = shapely.linestrings(np.stack([a, b], 1))
            same = np.all(a == b, axis=1)
            lines[same] = shapely.points(a[same])
            return lines
        return shapely.intersects(segments(p0, p1), segments(q0, q1))

    def pixels_adjacent(self, rows_a, cols_a, rows_b, cols_b) -> np.ndarray:
        """For each pair: are the two pixels' closed squares distinct and touching, by a side
        or a corner (8-adjacency as the squares' geometry sees it)?

        >>> ShapelyOracle().pixels_adjacent([0, 0, 0], [0, 0, 0], [1, 0, 2], [1, 0, 0])
        array([ True, False, False])
        """
        import shapely
        a = [np.asarray(v, float) for v in (rows_a, cols_a)]
        b = [np.asarray(v, float) for v in (rows_b, cols_b)]
        square_a = shapely.box(a[1], a[0], a[1] + 1, a[0] + 1)
        square_b = shapely.box(b[1], b[0], b[1] + 1, b[0] + 1)
        return shapely.intersects(square_a, square_b) & ~shapely.equals(square_a, square_b)

    def cell_areas(self, vertices, shape: tuple[int, int], k: int) -> np.ndarray:
        """Exact area of a simple polygon in every cell of side 1/k of a ``shape`` image:
        cell (i, j) is [j/k, (j+1)/k] x [i/k, (i+1)/k]; returns (rows * k, cols * k).

        >>> ShapelyOracle().cell_areas([(0, 0), (1, 0), (0, 1)], (1, 1), 2) * 4
        array([[1. , 0.5],
               [0.5, 0. ]])
        """
        import shapely
        rows, cols = shape
        ii, jj = np.mgrid[0:rows * k, 0:cols * k]
        cells = shapely.box(jj.ravel() / k, ii.ravel() / k, (jj.ravel() + 1) / k,
                            (ii.ravel() + 1) / k)
        polygon = shapely.Polygon(vertices)
        return shapely.area(shapely.intersection(cells, polygon)).reshape(ii.shape)

    def boundary_meets_boxes(self, vertices, boxes) -> np.ndarray:
        """Whether the polygon's boundary meets each box ``(xmin, ymin, xmax, ymax)`` (closed
        boxes: touching counts).

        >>> ShapelyOracle().boundary_meets_boxes([(0, 0), (1, 0), (0, 1)],
        ...                                      [(0.2, 0.2, 0.3, 0.3), (0.4, 0.4, 0.6, 0.6)])
        array([False,  True])
        """
        import shapely
        boxes = np.asarray(boxes, float).reshape(-1, 4)
        cells = shapely.box(boxes[:, 0], boxes[:, 1], boxes[:, 2], boxes[:, 3])
        return shapely.intersects(shapely.Polygon(vertices).boundary, cells)

    def distances(self, points_a, points_b) -> np.ndarray:
        """Euclidean distance between ``points_a[i]`` and ``points_b[i]`` ((x, y) points).

        >>> ShapelyOracle().distances([[0, 0]], [[3, 4]])
        array([5.])
        """
        import shapely
        return shapely.distance(shapely.points(np.asarray(points_a, float)),
                                shapely.points(np.asarray(points_b, float)))

    def point_in_polygon(self, points, vertices) -> np.ndarray:
        """Strictly inside (points on the boundary are reported apart, see ``on_boundary``)."""
        import shapely
        polygon = shapely.Polygon(vertices)
        pts = shapely.points(np.asarray(points, float))
        return shapely.contains(polygon, pts)

    def is_valid(self, vertices) -> bool:
        """A simple polygon: no self-intersection (GEOS's validity)."""
        import shapely
        return bool(shapely.Polygon(vertices).is_valid)

    def is_ccw(self, vertices) -> bool:
        """Counter-clockwise in (x, y) with y up."""
        import shapely
        return bool(shapely.Polygon(vertices).exterior.is_ccw)

    def is_convex(self, vertices) -> bool:
        """Equal to its convex hull (for a valid polygon)."""
        import shapely
        polygon = shapely.Polygon(vertices)
        return bool(polygon.equals(polygon.convex_hull))

    def on_boundary(self, points, vertices) -> np.ndarray:
        import shapely
        polygon = shapely.Polygon(vertices)
        return shapely.touches(polygon, shapely.points(np.asarray(points, float)))
