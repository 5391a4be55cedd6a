"""The 2D cases' seeded inputs (conformance/inputs/): kinds, determinism, literal helpers."""
from __future__ import annotations

import numpy as np

from conformance.inputs import antialiasing, clipping, fill
from reference_impl.raster.polygon_shape import is_convex, polygon_orientation

WINDOW = (-1.5, 0.25, 3.0, 2.75)


def test_convex_hull_drops_collinear_and_inner_points():
    hull = fill.convex_hull([[0, 0], [2, 0], [4, 0], [4, 4], [2, 2], [0, 4], [0, 0]])
    np.testing.assert_array_equal(hull, [[0, 0], [4, 0], [4, 4], [0, 4]])
    assert is_convex(hull) and polygon_orientation(hull) == 1


def test_window_polygon_literal():
    assert clipping.window_polygon((0, 1, 2, 3)).tolist() == [[0, 1], [2, 1], [2, 3], [0, 3]]


def test_window_segments_same_seed_same_segments():
    first = clipping.window_segments(3, 100, WINDOW)
    second = clipping.window_segments(3, 100, WINDOW)
    for a, b in zip(first, second):
        np.testing.assert_array_equal(a, b)


def test_window_segments_zero_length_kind():
    p0, p1 = clipping.window_segments(3, 100, WINDOW)
    # after 20 generic and a tenth each inside, beyond, through a corner, ending on an edge and
    # along one come the zero-length segments
    np.testing.assert_array_equal(p0[70:80], p1[70:80])
    assert np.all(np.any(p0[:70] != p1[:70], axis=1))


def test_window_points_some_exactly_on_the_edges():
    points = clipping.window_points(1, WINDOW, n=200)
    xmin, ymin, xmax, ymax = WINDOW
    on_edge = np.isin(points[:, 0], (xmin, xmax)) | np.isin(points[:, 1], (ymin, ymax))
    assert len(points) == 800 and on_edge.sum() > 100


def test_box_segments_zero_length_kind():
    p0, p1 = clipping.box_segments(2, 80, (0, 0, 0, 1, 1, 1))
    np.testing.assert_array_equal(p0[60:70], p1[60:70])


def test_grid_polygons_on_the_quarter_grid_and_valid():
    found = clipping.grid_polygons(lambda v: len(v) > 5, 4, 10, WINDOW)
    assert len(found) == 10
    assert all(len(p) > 5 and np.all(p * 4 == np.round(p * 4)) for p in found)


def test_fill_polygons_kinds_in_turn_and_integers():
    polygons = fill.fill_polygons(5, 12, 64)
    assert [k for k, _, _ in polygons[:3]] == list(fill.POLYGON_KINDS)
    for _, integer, vertices in polygons:
        assert not integer or np.all(vertices == np.round(vertices))


def test_flood_images_nine_int16():
    images = fill.flood_images(1, 16)
    assert len(images) == 9 and all(image.dtype == np.int16 for _, image in images)


def test_nested_rings_one_corridor():
    rings = fill.nested_rings(8)
    assert rings[0].tolist() == [1] * 8 and rings[1].tolist() == [1, 0, 0, 0, 0, 0, 0, 1]


def test_float_segments_every_tenth_horizontal():
    segments = antialiasing.float_segments(2, 21, 0.0, 10.0)
    assert all(segments[i][0] == segments[i][2] for i in (0, 10, 20))
    assert all(segments[i][1] == segments[i][3] for i in (1, 11))


def test_line_drawings_positive_length():
    assert all((r0, c0) != (r1, c1) for r0, c0, r1, c1 in antialiasing.line_drawings(3, 50))


def test_star_polygon_alternates_radii():
    star = antialiasing.star_polygon(3, 1.0, 2.0, (0.0, 0.0), 0.0)
    np.testing.assert_allclose(np.hypot(*star.T), [2, 1, 2, 1, 2, 1])
