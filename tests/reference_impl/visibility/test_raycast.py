"""HSR-08: Moller-Trumbore, the course's per-ray loop, the BVH version, and ray casting in the
Z-buffer's place."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.visibility.raycast import (
    build_bvh,
    camera_rays,
    moller_trumbore,
    nearest_hits,
    nearest_hits_simple,
    raycast,
)
from reference_impl.visibility.zbuffer import zbuffer
from tests.properties import examples

UNIT = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]      # counter-clockwise seen from +z


def test_moller_trumbore_literal_hit_and_barycentrics():
    assert moller_trumbore([0.2, 0.5, 3], [0, 0, -1], *UNIT) == (3.0, 0.2, 0.5)
    # A slanted ray: o + t d = (0.25, 0.25, 0) at t = 2 for d = (0.1, 0, -0.5) from (0.05, .25, 1)
    t, u, v = moller_trumbore([0.05, 0.25, 1.0], [0.1, 0.0, -0.5], *UNIT)
    assert (t, u, v) == pytest.approx((2.0, 0.25, 0.25))


def test_moller_trumbore_culls_back_faces_and_keeps_exits_on_request():
    assert moller_trumbore([0.2, 0.2, -3], [0, 0, 1], *UNIT) is None            # back face
    assert moller_trumbore([0.2, 0.2, -3], [0, 0, 1], *UNIT, cull="front") == (3.0, 0.2, 0.2)
    assert moller_trumbore([0.2, 0.2, 3], [0, 0, -1], *UNIT, cull="front") is None
    assert moller_trumbore([0.2, 0.2, -3], [0, 0, 1], *UNIT, cull="none") == (3.0, 0.2, 0.2)


def test_moller_trumbore_edges_inclusive_parallel_and_range():
    assert moller_trumbore([0.5, 0.0, 1], [0, 0, -1], *UNIT) == (1.0, 0.5, 0.0)  # on an edge
    assert moller_trumbore([0.5, 0.5, 1], [0, 0, -1], *UNIT) == (1.0, 0.5, 0.5)  # hypotenuse
    assert moller_trumbore([0.6, 0.5, 1], [0, 0, -1], *UNIT) is None
    assert moller_trumbore([0.2, 0.2, 1], [1, 0, 0], *UNIT, cull="none") is None  # parallel
    assert moller_trumbore([0.2, 0.2, 1], [0, 0, -1], *UNIT, t_min=1.5) is None
    assert moller_trumbore([0.2, 0.2, 1], [0, 0, -1], *UNIT, t_max=0.5) is None


# A sliver seen edge-on: a and b differ by 5e-163 across the ray x = y = 0.5 (and by 1 along it),
# so the ray runs within 2.5e-163 of the triangle from t = 3 (0.5 b + 0.5 c) to t = 3.5
# (0.5 a + 0.5 c), and det = 5e-163. s = o - a rounds a's x away: u = 0, v = 0.5, whose point
# 0.5 a + 0.5 c gives t = 3.5. The course's t = (e2 . q) / det was a cancellation to noise: 0.5
# with one order of the sum, 0.0 with another (the vectorised form), below the triangle, whose
# corners lie at t = 3, 2 and 4.
SLIVER = [[5e-163, 0.0, 2.0], [0.0, 0.0, 1.0], [1.0, 1.0, 3.0]]


def test_moller_trumbore_grazing_sliver_hits_on_the_triangle():
    assert moller_trumbore([0.5, 0.5, -1], [0, 0, 1], *SLIVER, cull="none") == (3.5, 0.0, 0.5)
    for function in (nearest_hits, nearest_hits_simple):
        hits = function([[0.5, 0.5, -1]], [[0, 0, 1]], [SLIVER], cull="none")
        assert hits.t.tolist() == [3.5] and hits.uv.tolist() == [[0.0, 0.5]]


def test_raycast_grazing_sliver_depth_is_the_bvh_t():
    # The failing example of the grid/BVH property below, with round numbers: the same sliver
    # in screen space (w = 1, depth q + 1), its pixel ray from q = -1 is the ray above.
    sliver = np.array([SLIVER])
    buffers = raycast(sliver[..., :2], np.ones((1, 3)), sliver[..., 2] + 1.0, 1, 1)
    assert buffers.triangle.tolist() == [[0]] and buffers.depth.tolist() == [[3.5]]
    np.testing.assert_array_equal(buffers.weights[0, 0], [0.5, 0.0, 0.5])


@settings(max_examples=examples(60), deadline=None)
@given(st.integers(0, 2 ** 31), st.integers(0, 200))
def test_moller_trumbore_grazing_rays_hit_on_the_triangle(seed, exponent):
    """Rays almost in the triangle's plane (d's normal part 2**-exponent of the normal) through a
    point of it: a hit's t lies between the corners' own (read on the same axis, as a point of
    the triangle does), and the vectorised form gives the same numbers bit for bit."""
    import reference_impl.visibility.raycast as module
    rng = np.random.default_rng(seed)
    corners = rng.uniform(-2, 2, (3, 3))
    e1, e2 = corners[1] - corners[0], corners[2] - corners[0]
    d = rng.normal(size=2) @ np.array([e1, e2]) + rng.choice([-1.0, 1.0]) * 2.0 ** -exponent \
        * np.cross(e1, e2)
    o = rng.dirichlet(np.ones(3)) @ corners - rng.uniform(0.5, 3.0) * d
    hit = moller_trumbore(o, d, *corners, cull="none")
    t, u, v, ok = module._moller_trumbore_many(o[None], d[None], corners[None], np.zeros(1),
                                               np.full(1, np.inf), "none")
    assert ok.tolist() == [hit is not None]
    if hit is not None:
        assert hit == (t[0], u[0], v[0])
        k = np.argmax(np.abs(d))
        corner_t = (corners[:, k] - o[k]) / d[k]
        slack = 1e-12 * (1 + np.abs(corner_t).max())
        assert corner_t.min() - slack <= hit[0] <= corner_t.max() + slack


def test_nearest_hits_simple_literal():
    # Two triangles one behind the other; the second is larger: ray 1 only meets it.
    tri = np.array([UNIT, [[0, 0, -1], [2, 0, -1], [0, 2, -1]]], float)
    rays = np.array([[0.2, 0.2, 5], [0.9, 0.9, 5], [3, 3, 5]], float)
    hits = nearest_hits_simple(rays, [[0, 0, -1]] * 3, tri)
    np.testing.assert_array_equal(hits.t, [5.0, 6.0, np.inf])
    np.testing.assert_array_equal(hits.triangle, [0, 1, -1])
    np.testing.assert_allclose(hits.weights, [[0.6, 0.2, 0.2], [0.1, 0.45, 0.45], [1, 0, 0]])


def test_nearest_hits_tie_goes_to_the_lowest_index():
    tri = np.array([UNIT, UNIT], float)
    for function in (nearest_hits, nearest_hits_simple):
        assert function([[0.2, 0.2, 1]], [[0, 0, -1]], tri).triangle.tolist() == [0]


def test_build_bvh_boxes_contain_their_triangles_and_children():
    rng = np.random.default_rng(1)
    tri = rng.uniform(-5, 5, (37, 3, 3))
    bvh = build_bvh(tri, leaf_size=3)
    assert len(bvh.lo[-1]) == 16 and sorted(bvh.leaves[bvh.leaves >= 0]) == list(range(37))
    for leaf, members in enumerate(bvh.leaves):
        for t in members[members >= 0]:
            assert (tri[t].min(axis=0) >= bvh.lo[-1][leaf]).all()
            assert (tri[t].max(axis=0) <= bvh.hi[-1][leaf]).all()
    for level in range(len(bvh.lo) - 1):
        child_lo = np.fmin(bvh.lo[level + 1][0::2], bvh.lo[level + 1][1::2])
        np.testing.assert_array_equal(bvh.lo[level], child_lo)


rays_and_triangles = st.tuples(st.integers(1, 40), st.integers(1, 25), st.integers(0, 2 ** 31),
                               st.sampled_from(["back", "front", "none"]))


@settings(max_examples=examples(40), deadline=None)
@given(rays_and_triangles)
def test_nearest_hits_vectorised_equals_simple(case):
    n_tri, n_rays, seed, cull = case
    rng = np.random.default_rng(seed)
    tri = rng.uniform(-2, 2, (n_tri, 3, 3))
    origins = rng.uniform(-3, 3, (n_rays, 3))
    directions = rng.normal(size=(n_rays, 3))
    directions[rng.random(n_rays) < 0.3, rng.integers(0, 3)] = 0.0     # axis-parallel rays
    directions[np.all(directions == 0, axis=1)] = [0, 0, 1]
    a = nearest_hits_simple(origins, directions, tri, 0.0, 10.0, cull)
    b = nearest_hits(origins, directions, tri, 0.0, 10.0, cull, bvh=build_bvh(tri, 2))
    # Bit for bit: the two forms do the same operations in the same order.
    np.testing.assert_array_equal(a.triangle, b.triangle)
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.uv, b.uv)


def test_nearest_hits_chunks_give_the_same_result(monkeypatch):
    import reference_impl.visibility.raycast as module
    rng = np.random.default_rng(5)
    tri, origins = rng.uniform(-2, 2, (60, 3, 3)), rng.uniform(-1, 1, (300, 3)) + [0, 0, 5]
    directions = np.broadcast_to([0.0, 0.0, -1.0], origins.shape)
    whole = nearest_hits(origins, directions, tri, cull="none")
    monkeypatch.setattr(module, "RAYS_PER_CHUNK", 7)
    chunked = module.nearest_hits(origins, directions, tri, cull="none")
    np.testing.assert_array_equal(whole.triangle, chunked.triangle)
    assert (whole.triangle >= 0).sum() > 50


def test_nearest_hits_bad_input_says_which_argument():
    with pytest.raises(InvalidInputError, match="cull"):
        nearest_hits([[0, 0, 0]], [[0, 0, 1]], [UNIT], cull="sideways")
    with pytest.raises(InvalidInputError, match="directions"):
        nearest_hits([[0, 0, 0]], [[0, 0, np.nan]], [UNIT])


def test_raycast_pixel_centres_literal():
    # Right triangle (0,0)-(4,0)-(0,4) at depth 2 (w = 1): centres with c + r + 1 <= 4 are inside;
    # the hypotenuse through the centres c + r = 3 counts as inside (the test is inclusive),
    # where the Z-buffer's top-left rule leaves that bottom-right edge out.
    screen = np.array([[[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]])
    buffers = raycast(screen, np.ones((1, 3)), np.full((1, 3), 2.0), 4, 4)
    expected = np.array([[0, 0, 0, 0],
                         [0, 0, 0, -1],
                         [0, 0, -1, -1],
                         [0, -1, -1, -1]])
    np.testing.assert_array_equal(buffers.triangle, expected)
    np.testing.assert_array_equal(buffers.depth[expected == 0], 2.0)
    assert np.isinf(buffers.depth[expected < 0]).all()


def test_raycast_nearest_wins_with_perspective_depth():
    # Two overlapping screen triangles; the second is nearer (eye depth 1 against 3): w = d.
    screen = np.array([[[0, 0], [8, 0], [0, 8]], [[0, 0], [8, 0], [0, 8]]], float)
    depth = np.array([[3.0] * 3, [1.0] * 3])
    buffers = raycast(screen, 1 / depth, np.ones((2, 3)), 4, 4)
    assert (buffers.triangle[buffers.triangle >= 0] == 1).all()
    np.testing.assert_allclose(buffers.depth[buffers.triangle >= 0], 1.0)


def _on_an_edge(screen, width, height, tolerance=1e-9):
    """Pixels whose centre lies within ``tolerance`` of a triangle's edge line segment."""
    from reference_impl.geometry.polygon import distance_to_segments
    rows, cols = np.mgrid[0:height, 0:width]
    centres = np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5], axis=1)
    edges = np.stack([screen, np.roll(screen, -1, axis=1)], axis=2).reshape(-1, 2, 2)
    near = distance_to_segments(centres, edges[:, 0], edges[:, 1]) <= tolerance
    return near.reshape(height, width)


@settings(max_examples=examples(40), deadline=None)
@given(st.lists(st.tuples(*[st.floats(-4, 20, allow_nan=False)] * 6), min_size=1, max_size=12),
       st.integers(0, 2 ** 31), st.booleans())
def test_raycast_equals_zbuffer_away_from_edges(corners, seed, perspective):
    """The property: same visible triangle, depth and weights at every centre not on an edge,
    for the pipeline's two kinds of w (the eye depth, or 1 for a parallel projection)."""
    screen = np.array(corners, float).reshape(-1, 3, 2)
    rng = np.random.default_rng(seed)
    screen = np.where(rng.random(screen.shape) < 0.3, np.round(screen * 2) / 2, screen)
    depth = rng.uniform(1.0, 4.0, (len(screen), 3))
    inv_w = 1 / depth if perspective else np.ones_like(depth)
    a = zbuffer(screen, inv_w, depth * inv_w, 16, 12)
    b = raycast(screen, inv_w, depth * inv_w, 16, 12)
    off_edge = ~_on_an_edge(screen, 16, 12)
    np.testing.assert_array_equal(a.triangle[off_edge], b.triangle[off_edge])
    same = off_edge & (a.triangle >= 0)
    np.testing.assert_allclose(a.depth[same], b.depth[same], rtol=1e-12)
    np.testing.assert_allclose(a.weights[same], b.weights[same], atol=1e-9)


@settings(max_examples=examples(30), deadline=None)
@given(st.lists(st.tuples(*[st.floats(-4, 20, allow_nan=False)] * 6), min_size=1, max_size=12),
       st.integers(0, 2 ** 31), st.integers(1, 40))
def test_raycast_grid_equals_the_bvh_whatever_the_batches(corners, seed, batch):
    """The pixel-grid candidates give the hits that the BVH gives the same screen-space rays,
    in batches of any size (ties included: both keep the lowest index)."""
    import reference_impl.visibility.raycast as module
    screen = np.array(corners, float).reshape(-1, 3, 2)
    rng = np.random.default_rng(seed)
    screen = np.where(rng.random(screen.shape) < 0.3, np.round(screen * 2) / 2, screen)
    q = rng.uniform(0.0, 3.0, (len(screen), 3))
    rows, cols = np.mgrid[0:12, 0:16]
    origins = np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5, np.full(rows.size, -1.0)], 1)
    bvh = nearest_hits(origins, np.broadcast_to([0.0, 0.0, 1.0], origins.shape),
                       np.concatenate([screen, q[..., None]], axis=2), cull="none")
    default = module.PAIRS_PER_BATCH
    try:
        module.PAIRS_PER_BATCH = batch
        grid = raycast(screen, np.ones_like(q), q + 1.0, 16, 12)       # q = d/w - 1/w
    finally:
        module.PAIRS_PER_BATCH = default
    np.testing.assert_array_equal(grid.triangle.ravel(), bvh.triangle)
    hit = bvh.triangle >= 0
    # The rays start at q = -1 and w = 1, so the depth q + 1 is the BVH's t.
    np.testing.assert_allclose(grid.depth.ravel()[hit], bvh.t[hit], rtol=1e-12, atol=1e-12)


def test_raycast_casts_no_ray_outside_the_mask():
    screen = np.array([[[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]])
    mask = np.zeros((4, 4), bool)
    mask[0, :2] = True
    buffers = raycast(screen, np.ones((1, 3)), np.full((1, 3), 2.0), 4, 4, mask=mask)
    np.testing.assert_array_equal(buffers.triangle[0], [0, 0, -1, -1])
    assert (buffers.triangle[1:] == -1).all()


def test_raycast_renders_a_clipped_suite_scene_like_the_zbuffer():
    from conformance.scene_renders import reference_render
    from conformance.scenes import scene
    from reference_impl.pipeline import render
    ray_cast = render(scene("gl_clip_star"), rasterize=raycast)
    z_buffer = reference_render("gl_clip_star")
    same = ray_cast.ids == z_buffer.ids
    assert same.mean() > 0.999 and (ray_cast.ids >= 0).sum() > 500


def test_raycast_renders_a_suite_scene_like_the_zbuffer():
    from conformance.scene_renders import reference_render
    from conformance.scenes import scene
    from reference_impl.pipeline import render
    ray_cast = render(scene("scene_graph"), rasterize=raycast)
    z_buffer = reference_render("scene_graph")
    np.testing.assert_array_equal(ray_cast.ids, z_buffer.ids)
    np.testing.assert_array_equal(ray_cast.depth, z_buffer.depth)
    np.testing.assert_array_equal(ray_cast.color, z_buffer.color)


def test_camera_rays_perspective_pass_through_the_eye_and_start_on_the_near_plane():
    from reference_impl.camera import projection, viewing
    view = viewing.look_at([1, 2, 5], [1, 2, 0])
    ndc = projection.perspective(90, 2.0, 0.5, 10)
    origins, directions, far = camera_rays(view, ndc, [[2.0, 1.0], [0.0, 0.0]], 4, 2)
    np.testing.assert_allclose(origins[0], [1, 2, 4.5])                   # centre, near 0.5
    np.testing.assert_allclose(directions[1], np.array([-2, 1, -1]) / np.sqrt(6))  # corner
    back = origins - 0.5 / (-directions[:, 2:3]) * directions             # back to z = 5
    np.testing.assert_allclose(back, [[1, 2, 5]] * 2, atol=1e-12)
    np.testing.assert_allclose(origins[:, 2] + far * directions[:, 2], -5.0)   # far plane


def test_nearest_hits_ray_on_a_box_face_parallel_to_it():
    # The ray runs along x = 1.5 and y = 1.5, the faces of the triangle's bounding box, through
    # its vertex (1.5, 1.5): the inclusive test hits it, and the BVH must not lose it.
    triangle = np.array([[[0.0, 0.0, 2.0], [0.0, 1.0, 2.0], [1.5, 1.5, 2.0]]])
    hits = nearest_hits([[1.5, 1.5, -1.0]], [[0.0, 0.0, 1.0]], triangle, cull="none")
    assert hits.triangle.tolist() == [0] and hits.t.tolist() == [3.0]
    outside = nearest_hits([[1.5 + 1e-9, 1.5, -1.0]], [[0.0, 0.0, 1.0]], triangle, cull="none")
    assert outside.triangle.tolist() == [-1]
