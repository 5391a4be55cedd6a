"""AA-01..AA-03: supersampling, sampling patterns and filters."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.geometry.polygon import (
    clip_convex_polygon,
    clip_convex_polygon_simple,
    polygon_area,
    polygon_area_simple,
)
from reference_impl.raster.antialias import (
    PixelSamples,
    adaptive_pattern,
    disk_scene,
    downsample,
    downsample_simple,
    estimate_coverage,
    filter_kernel,
    gaussian_sigma,
    jittered_pattern,
    poisson_disk_pattern,
    polygon_scene,
    regular_pattern,
    render_supersampled,
    sample_pattern,
    sample_weights,
    supersample,
    uniform_pattern,
    voronoi_weights,
)
from tests.properties import examples

SQUARE = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
TRIANGLE = polygon_scene([(0, 0), (2.1, 0), (0, 2.1)])


# ------------------------------------------------------------------ scenes
def test_polygon_scene_inside_outside_and_concave():
    notch = polygon_scene([(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)])   # concave at (2, 1)
    x = np.array([1.0, 2.0, 2.0, 5.0, 3.5])
    y = np.array([1.0, 0.5, 2.0, 1.0, 3.0])
    np.testing.assert_array_equal(notch(x, y), [1, 1, 0, 0, 1])


def test_polygon_scene_bad_input():
    with pytest.raises(InvalidInputError, match="vertices"):
        polygon_scene([(0, 0), (1, 1)])
    with pytest.raises(InvalidInputError, match="vertices"):
        polygon_scene([(0, 0), (1, np.nan), (2, 0)])


def test_disk_scene_values_and_bad_input():
    disk = disk_scene((1.0, 1.0), 0.5)
    np.testing.assert_array_equal(disk(np.array([1.0, 1.4, 1.6]), np.array([1.0, 1.0, 1.0])),
                                  [1, 1, 0])
    with pytest.raises(InvalidInputError, match="radius"):
        disk_scene((0, 0), -1)
    with pytest.raises(InvalidInputError, match="center"):
        disk_scene((0, np.inf), 1)


# ------------------------------------------------------------------ AA-01
def test_render_supersampled_literal():
    half = polygon_scene([(0, 0), (1.5, 0), (1.5, 1), (0, 1)])
    np.testing.assert_array_equal(render_supersampled(half, (1, 2), 2),
                                  [[1, 1, 1, 0], [1, 1, 1, 0]])


def test_supersample_literal_triangle():
    np.testing.assert_allclose(supersample(TRIANGLE, (2, 2), k=3),
                               [[1, 2 / 3], [2 / 3, 0]])


def test_supersample_converges_to_exact_coverage():
    # x < 0.3 + y / 2 over pixel [0,1]^2: exact area 0.3 + 0.25 = 0.55
    wedge = polygon_scene([(-1, -1), (-0.2, -1), (0.8, 1), (0.8, 3), (-1, 3)])
    errors = [abs(supersample(wedge, (1, 1), k)[0, 0] - 0.55) for k in (3, 9, 27)]
    assert errors[2] < errors[0] and errors[2] < 0.02


def test_supersample_bad_input():
    with pytest.raises(InvalidInputError, match="k"):
        supersample(TRIANGLE, (2, 2), k=0)
    with pytest.raises(InvalidInputError, match="k"):
        supersample(TRIANGLE, (2, 2), k=2.5)
    with pytest.raises(InvalidInputError, match="k"):
        supersample(TRIANGLE, (2, 2), k=np.nan)
    with pytest.raises(InvalidInputError, match="shape"):
        supersample(TRIANGLE, (0, 2), k=3)
    with pytest.raises(InvalidInputError, match="filter"):
        supersample(TRIANGLE, (2, 2), k=3, filter="lanczos")
    with pytest.raises(InvalidInputError, match="k"):
        supersample(TRIANGLE, (1000, 1000), k=100)          # refused, not a MemoryError


def test_render_supersampled_rejects_scene_of_wrong_shape():
    with pytest.raises(InvalidInputError, match="scene"):
        render_supersampled(lambda x, y: np.zeros(3), (2, 2), 2)


# ------------------------------------------------------------------ AA-03 kernels and downsample
def test_downsample_box_of_known_block():
    image = np.array([[1, 2, 3], [4, 5, 6], [7, 8, 9.0]])
    np.testing.assert_array_equal(downsample(image, 3), [[5.0]])
    np.testing.assert_allclose(downsample(np.kron([[0, 1], [1, 1.0]], np.ones((3, 3))), 3),
                               [[0, 1], [1, 1]])


def test_filter_kernel_box_literal():
    np.testing.assert_array_equal(filter_kernel("box", 3), np.full((3, 3), 1 / 9))


def test_filter_kernel_cone_decreases_with_distance():
    kernel = filter_kernel("cone", 5)
    assert kernel.sum() == pytest.approx(1.0)
    assert kernel[2, 2] > kernel[2, 3] > kernel[2, 4] > kernel[4, 4] > 0
    np.testing.assert_allclose(kernel, kernel.T)
    np.testing.assert_allclose(kernel, kernel[::-1, ::-1])


def test_filter_kernel_gaussian_literal():
    kernel = filter_kernel("gaussian", 3, sigma=1.0)
    g = np.exp(-0.5 * np.array([1, 0, 1.0]) ** 2)
    np.testing.assert_allclose(kernel, np.outer(g, g) / np.outer(g, g).sum())
    assert [gaussian_sigma(s) for s in (3, 5, 7)] == pytest.approx([0.8, 1.1, 1.4])


def test_filter_kernel_bad_input():
    with pytest.raises(InvalidInputError, match="filter"):
        filter_kernel("mitchell", 3)
    with pytest.raises(InvalidInputError, match="size"):
        filter_kernel("gaussian", 3, size=4)
    with pytest.raises(InvalidInputError, match="sigma"):
        filter_kernel("gaussian", 3, sigma=0)
    with pytest.raises(InvalidInputError, match="k"):
        filter_kernel("box", -1)


def test_downsample_bad_input():
    with pytest.raises(InvalidInputError, match="image"):
        downsample(np.zeros((4, 5)), 2)
    with pytest.raises(InvalidInputError, match="image"):
        downsample(np.full((3, 3), np.nan), 3)
    with pytest.raises(InvalidInputError, match="kernel"):
        downsample(np.zeros((6, 6)), 3, np.ones((2, 2)))


@settings(max_examples=examples(40), deadline=None)
@given(k=st.integers(1, 4), extra=st.integers(-1, 2),
       name=st.sampled_from(["box", "cone", "gaussian"]), seed=st.integers(0, 2**16))
def test_downsample_matches_simple_loop(k, extra, name, seed):
    size = max(k + 2 * extra, 1 if k % 2 else 2)
    image = np.random.default_rng(seed).random((3 * k, 2 * k))
    kernel = filter_kernel(name, k, size=size)
    np.testing.assert_allclose(downsample(image, k, kernel), downsample_simple(image, k, kernel),
                               atol=1e-14)


@settings(max_examples=examples(20), deadline=None)
@given(k=st.integers(1, 5), name=st.sampled_from(["box", "cone", "gaussian"]),
       value=st.floats(0, 1))
def test_downsample_keeps_a_uniform_image(k, name, value):
    np.testing.assert_allclose(downsample(np.full((2 * k, 3 * k), value), k,
                                          filter_kernel(name, k, size=k + 2)), value, atol=1e-14)


# ------------------------------------------------------------------ AA-02 patterns
def _inside_pixels(s: PixelSamples) -> bool:
    return bool(np.all((s.x >= s.cc) & (s.x < s.cc + 1) & (s.y >= s.rr) & (s.y < s.rr + 1)))


def test_regular_pattern_literal():
    s = regular_pattern((1, 2), 4)
    np.testing.assert_array_equal(s.x, [0.25, 0.75, 0.25, 0.75, 1.25, 1.75, 1.25, 1.75])
    np.testing.assert_array_equal(s.y, [0.25, 0.25, 0.75, 0.75] * 2)
    np.testing.assert_array_equal(s.cc, [0, 0, 0, 0, 1, 1, 1, 1])
    np.testing.assert_array_equal(s.weight, 0.25)


@settings(max_examples=examples(25), deadline=None)
@given(rows=st.integers(1, 5), cols=st.integers(1, 5), m=st.integers(1, 4),
       seed=st.integers(0, 2**31), pattern=st.sampled_from(["regular", "uniform", "jittered"]))
def test_fixed_count_patterns_counts_and_bounds(rows, cols, m, seed, pattern):
    s = sample_pattern(pattern, (rows, cols), n=m * m, seed=seed)
    assert len(s.x) == rows * cols * m * m
    assert _inside_pixels(s)
    np.testing.assert_array_equal(np.bincount(s.rr * cols + s.cc), m * m)
    np.testing.assert_allclose(np.bincount(s.rr * cols + s.cc, s.weight), 1.0)
    again = sample_pattern(pattern, (rows, cols), n=m * m, seed=seed)
    np.testing.assert_array_equal(s.x, again.x)
    np.testing.assert_array_equal(s.y, again.y)


def test_random_patterns_depend_on_the_seed():
    assert not np.array_equal(uniform_pattern((2, 2), 4, 1).x, uniform_pattern((2, 2), 4, 2).x)
    assert not np.array_equal(jittered_pattern((2, 2), 4, 1).x, jittered_pattern((2, 2), 4, 2).x)


def test_jittered_pattern_one_sample_per_stratum():
    s = jittered_pattern((2, 3), 9, seed=5)
    strata = np.floor((s.x - s.cc) * 3) + 3 * np.floor((s.y - s.rr) * 3)
    np.testing.assert_array_equal(strata.reshape(6, 9), np.tile(np.arange(9), (6, 1)))


@settings(max_examples=examples(10), deadline=None)
@given(radius=st.floats(0.15, 1.0), seed=st.integers(0, 2**31))
def test_poisson_disk_pattern_min_distance_respected(radius, seed):
    s = poisson_disk_pattern((4, 5), radius, seed, attempts=15)
    d = np.hypot(s.x[:, None] - s.x, s.y[:, None] - s.y) + np.eye(len(s.x)) * 9
    assert d.min() >= radius
    assert _inside_pixels(s)
    sums = np.bincount(s.rr * 5 + s.cc, s.weight)
    np.testing.assert_allclose(sums[sums > 0], 1.0)       # a pixel may stay empty when r ~ 1
    again = poisson_disk_pattern((4, 5), radius, seed, attempts=15)
    np.testing.assert_array_equal(s.x, again.x)


def test_poisson_disk_pattern_density():
    s = poisson_disk_pattern((6, 6), 0.25, seed=0)
    per_pixel = len(s.x) / 36
    assert 6 < per_pixel < 1 / (0.25 ** 2 * np.sqrt(3) / 2)    # below hexagonal packing


def test_poisson_disk_pattern_bad_input():
    with pytest.raises(InvalidInputError, match="min_distance"):
        poisson_disk_pattern((2, 2), 1.5, seed=0)
    with pytest.raises(InvalidInputError, match="min_distance"):
        poisson_disk_pattern((2, 2), 0.0, seed=0)
    with pytest.raises(InvalidInputError, match="min_distance"):
        poisson_disk_pattern((2, 2), np.nan, seed=0)
    with pytest.raises(InvalidInputError, match="attempts"):
        poisson_disk_pattern((2, 2), 0.3, seed=0, attempts=0)
    with pytest.raises(InvalidInputError, match="seed"):
        poisson_disk_pattern((2, 2), 0.3, seed=0.5)


def test_adaptive_pattern_literal():
    strip = polygon_scene([(0, 0), (0.3, 0), (0.3, 1), (0, 1)])
    s = adaptive_pattern(strip, (1, 1), initial=2, levels=2)
    assert len(s.x) == 40
    assert float(np.sum(s.weight * strip(s.x, s.y))) == 0.25
    assert s.weight.sum() == pytest.approx(1.0)


def test_adaptive_pattern_refines_only_edge_pixels():
    scene = polygon_scene([(0, 0), (1.5, 0), (1.5, 2), (0, 2)])     # edge through column 1
    s = adaptive_pattern(scene, (2, 3), initial=2, levels=2)
    counts = np.bincount(s.rr * 3 + s.cc, minlength=6).reshape(2, 3)
    np.testing.assert_array_equal(counts[:, [0, 2]], 4)
    assert np.all(counts[:, 1] > 4)
    assert _inside_pixels(s)
    np.testing.assert_allclose(np.bincount(s.rr * 3 + s.cc, s.weight), 1.0)
    np.testing.assert_allclose(estimate_coverage(scene, s, (2, 3)), [[1, 0.5, 0], [1, 0.5, 0]])


def test_adaptive_pattern_bad_input():
    with pytest.raises(InvalidInputError, match="levels"):
        adaptive_pattern(TRIANGLE, (2, 2), levels=-1)
    with pytest.raises(InvalidInputError, match="initial"):
        adaptive_pattern(TRIANGLE, (2, 2), initial=0)
    with pytest.raises(InvalidInputError, match="levels"):
        adaptive_pattern(lambda x, y: np.random.default_rng(0).random(x.shape), (300, 300),
                         initial=4, levels=6)          # noise refines everywhere: refused


def test_sample_pattern_bad_input():
    with pytest.raises(InvalidInputError, match="pattern"):
        sample_pattern("halton", (2, 2), n=4)
    with pytest.raises(InvalidInputError, match="n"):
        sample_pattern("uniform", (2, 2), n=-3)
    with pytest.raises(InvalidInputError, match="n"):
        sample_pattern("regular", (2, 2), n=5)              # not a perfect square
    with pytest.raises(InvalidInputError, match="n"):
        sample_pattern("jittered", (2, 2), n=-4)
    with pytest.raises(InvalidInputError, match="min_distance"):
        sample_pattern("poisson", (2, 2))
    with pytest.raises(InvalidInputError, match="scene"):
        sample_pattern("adaptive", (2, 2))
    with pytest.raises(InvalidInputError, match="shape"):
        sample_pattern("uniform", (2, np.inf), n=4)
    with pytest.raises(InvalidInputError, match="options"):
        sample_pattern("uniform", (2, 2), n=4, levels=3)


def test_sample_pattern_dispatches():
    assert len(sample_pattern("poisson", (2, 2), min_distance=0.4, seed=1).x) > 8
    assert len(sample_pattern("adaptive", (2, 2), scene=TRIANGLE, initial=2, levels=0).x) == 16


# ------------------------------------------------------------------ AA-03 scattered filters
def test_estimate_coverage_literal():
    np.testing.assert_allclose(estimate_coverage(TRIANGLE, regular_pattern((2, 2), 9), (2, 2)),
                               [[1, 2 / 3], [2 / 3, 0]])


def test_estimate_coverage_empty_pixel_is_zero():
    s = regular_pattern((1, 1), 1)
    np.testing.assert_array_equal(estimate_coverage(TRIANGLE, s, (1, 2)), [[1, 0]])


def test_sample_weights_literal():
    s = PixelSamples(np.array([0, 0]), np.array([0, 0]), np.array([0.5, 1.0 - 1e-12]),
                     np.array([0.5, 1.0 - 1e-12]), np.array([0.5, 0.5]))
    np.testing.assert_allclose(sample_weights(s, "cone"), [1.0, 0.0], atol=1e-11)
    np.testing.assert_allclose(sample_weights(s, "gaussian", sigma=1.0), [1.0, np.exp(-0.25)])
    np.testing.assert_array_equal(sample_weights(s, "box"), [0.5, 0.5])
    with pytest.raises(InvalidInputError, match="filter"):
        sample_weights(s, "triangle")
    with pytest.raises(InvalidInputError, match="sigma"):
        sample_weights(s, "gaussian", sigma=-1)


def test_voronoi_weights_regular_grid_is_uniform():
    np.testing.assert_allclose(voronoi_weights(regular_pattern((2, 2), 4)), 0.25)


def test_voronoi_weights_hand_computed():
    # samples (0.25, 0.25) and (0.75, 0.25): bisector x = 0.5, halves of the square
    # samples (0.2, 0.5) and (0.6, 0.5): bisector x = 0.4 -> areas 0.4 and 0.6
    s = PixelSamples(np.array([0, 0, 0, 0]), np.array([0, 0, 1, 1]),
                     np.array([0.25, 0.75, 1.2, 1.6]), np.array([0.25, 0.25, 0.5, 0.5]),
                     np.full(4, 0.5))
    np.testing.assert_allclose(voronoi_weights(s), [0.5, 0.5, 0.4, 0.6])


@settings(max_examples=examples(15), deadline=None)
@given(n=st.integers(1, 12), seed=st.integers(0, 2**31))
def test_voronoi_weights_tile_the_pixel_and_match_nearest_sample(n, seed):
    s = uniform_pattern((2, 2), n, seed)
    w = voronoi_weights(s)
    np.testing.assert_allclose(np.bincount(s.rr * 2 + s.cc, w), 1.0, atol=1e-12)
    # dense nearest-sample assignment in pixel (0, 0) estimates the same areas
    mine = (s.rr == 0) & (s.cc == 0)
    g = (np.arange(200) + 0.5) / 200
    gx, gy = (a.ravel() for a in np.meshgrid(g, g))
    nearest = np.argmin((gx[:, None] - s.x[mine]) ** 2 + (gy[:, None] - s.y[mine]) ** 2, axis=1)
    np.testing.assert_allclose(np.bincount(nearest, minlength=n) / g.size ** 2, w[mine], atol=0.01)


def test_voronoi_weights_varying_counts():
    s = poisson_disk_pattern((3, 3), 0.3, seed=2)
    np.testing.assert_allclose(np.bincount(s.rr * 3 + s.cc, voronoi_weights(s)), 1.0, atol=1e-12)


# ------------------------------------------------------------------ polygon clipping helpers
def test_polygon_area_simple_literal():
    assert polygon_area_simple(SQUARE) == 1.0
    assert polygon_area_simple([(0, 0), (3, 0), (0, 2)]) == 3.0
    assert polygon_area_simple([(0, 0), (1, 1)]) == 0.0


def test_clip_convex_polygon_simple_literal():
    clipped = clip_convex_polygon_simple(SQUARE, (1.0, 1.0), 1.0)      # x + y <= 1
    assert polygon_area_simple(clipped) == pytest.approx(0.5)
    assert len(clip_convex_polygon_simple(SQUARE, (1.0, 0.0), -1.0)) == 0


@settings(max_examples=examples(40), deadline=None)
@given(seed=st.integers(0, 2**31))
def test_clip_convex_polygon_matches_simple(seed):
    rng = np.random.default_rng(seed)
    angles = np.sort(rng.uniform(0, 2 * np.pi, 6))
    polygon = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    normals = rng.normal(size=(5, 2))
    offsets = rng.uniform(-1, 1, 5)
    vertices, count = clip_convex_polygon(np.repeat(polygon[None], 5, axis=0), np.full(5, 6),
                                           normals, offsets)
    areas = polygon_area(vertices, count)
    for i in range(5):
        expected = polygon_area_simple(clip_convex_polygon_simple(polygon, normals[i], offsets[i]))
        assert areas[i] == pytest.approx(expected, abs=1e-14)


# ------------------------------------------------- review fixes: bad input, budgets
def test_filter_kernel_huge_size_error():
    with pytest.raises(InvalidInputError, match="size"):       # used to hang in meshgrid
        filter_kernel("box", 3, size=10 ** 9 + 1)


def test_poisson_disk_pattern_attempts_budget():
    with pytest.raises(InvalidInputError, match="attempts"):   # used to loop 10**12 times
        poisson_disk_pattern((1, 1), 0.5, 0, attempts=10 ** 12)


def test_scene_values_must_be_finite_numbers():
    for scene in (lambda x, y: x * np.nan, lambda x, y: "abc"):
        with pytest.raises(InvalidInputError, match="scene"):
            render_supersampled(scene, (2, 2), 2)
        with pytest.raises(InvalidInputError, match="scene"):
            adaptive_pattern(scene, (2, 2))


def test_adaptive_pattern_budget_counts_every_level(monkeypatch):
    # the real limit takes seconds to reach
    monkeypatch.setattr("reference_impl.raster.antialias._checks.MAX_SAMPLES", 10_000)
    with pytest.raises(InvalidInputError, match="levels"):
        adaptive_pattern(disk_scene((1, 1), 1), (2, 2), 2, 10 ** 6)


@pytest.mark.parametrize("pattern", [uniform_pattern, jittered_pattern])
def test_pattern_negative_seed_error(pattern):
    with pytest.raises(InvalidInputError, match="seed"):
        pattern((2, 2), 4, -1)


def test_downsample_simple_validates_like_downsample():
    for image, kernel, name in ((np.zeros((6, 6)), np.ones((3, 5)), "kernel"),
                                (np.zeros((5, 6)), None, "image"),
                                (np.zeros((0, 0)), None, "image")):
        for down in (downsample, downsample_simple):
            with pytest.raises(InvalidInputError, match=name):
                down(image, 3, kernel)


def test_samples_must_be_pixel_samples():
    scene = disk_scene((1, 1), 1)
    for call in (lambda: estimate_coverage(scene, "abc", (2, 2)),
                 lambda: sample_weights("abc", "cone"), lambda: voronoi_weights("abc"),
                 lambda: voronoi_weights(PixelSamples(*(np.zeros(2),) * 4, np.zeros(3)))):
        with pytest.raises(InvalidInputError, match="samples"):
            call()


def test_polygon_helpers_bad_input():
    square = [(0, 0), (2, 0), (2, 2), (0, 2)]
    with pytest.raises(InvalidInputError, match="vertices"):
        polygon_area_simple([[np.nan, 0], [1, 0], [0, 1]])
    with pytest.raises(InvalidInputError, match="vertices"):
        polygon_area_simple("abc")
    with pytest.raises(InvalidInputError, match="offset"):
        clip_convex_polygon_simple(square, (1, 0), np.nan)
    with pytest.raises(InvalidInputError, match="normal"):
        clip_convex_polygon_simple(square, "ab", 1.0)
    with pytest.raises(InvalidInputError, match="count"):
        clip_convex_polygon([square], [5], [(1, 0)], [1.0])
    with pytest.raises(InvalidInputError, match="vertices"):
        polygon_area([[(0, 0, 0)]], [1])
    assert polygon_area_simple([]) == 0.0
    clipped, count = clip_convex_polygon([square], [4], [(1, 0)], [1.0])   # lists accepted
    assert polygon_area(clipped, count).tolist() == [2.0]
