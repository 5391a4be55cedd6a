"""The limits of reference_impl.limits, each tested at its edge: just inside gives the right
result, just outside a one-line error naming the limit."""
from __future__ import annotations

import time
import tracemalloc

import numpy as np
import pytest

from reference_impl import limits
from reference_impl.errors import InvalidInputError
from reference_impl.pipeline import render
from reference_impl.scene.graph import instances
from reference_impl.scene.loader import SceneError, parse_scene

CAMERA = {"type": "perspective", "position": [0, 0, 3], "target": [0, 0, 0]}


def _sliver(reach: float) -> dict:
    """A triangle reaching ``reach`` from an orthographic 64 x 64 view of half-height 1, whose
    only edge through the view is the line x + y = 0.3 (the two corners that define it are
    both ``reach`` away: clipping must compute it from far-away corners)."""
    x = reach
    return {"image": {"width": 64, "height": 64},
            "camera": {"type": "orthographic", "position": [0, 0, 3], "target": [0, 0, 0],
                       "ymag": 1.0},
            "meshes": {"t": {"primitive": "triangles",
                             "vertices": [[-x, -x, 0], [x, -x + 0.3, 0], [-x, x + 0.3, 0]]}},
            "nodes": [{"name": "a", "mesh": "t", "shading": "unlit"}]}


def _sliver_expected() -> np.ndarray:
    # Pixel centre (c + 0.5, r + 0.5) is world (x, y) = ((c + 0.5) / 32 - 1, 1 - (r + 0.5) / 32);
    # inside when x + y < 0.3, i.e. c - r < 9.6: never a tie, whole pixels from the line.
    rows, cols = np.mgrid[0:64, 0:64]
    return cols - rows < 9.6


def test_render_precision_just_inside_the_limit_is_exact():
    np.testing.assert_array_equal(render(parse_scene(_sliver(5e10))).ids == 0,
                                  _sliver_expected())


def test_render_precision_just_outside_the_limit_is_refused():
    with pytest.raises(InvalidInputError, match=r"^<scene>: render: coordinates too large for "
                                                r"exact float64 arithmetic: .* over PRECISION_PX"):
        render(parse_scene(_sliver(6e10)))


def test_render_precision_check_is_what_stops_a_wrong_image(monkeypatch):
    # The check is needed: without it the same triangle at 1e16 silently loses pixels (the
    # crossings computed from corners 1e16 away are off by hundreds of pixels).
    monkeypatch.setattr(limits, "PRECISION_PX", np.inf)
    wrong = render(parse_scene(_sliver(1e16))).ids == 0
    assert (wrong != _sliver_expected()).sum() > 100


@pytest.mark.parametrize("reach", [1e20, 1e50, 1e99])
def test_render_precision_half_image_case_is_refused(reach):
    # The case: a triangle covering the view from 1e20 once drew 1,536 of 3,072 pixels.
    document = {"image": {"width": 64, "height": 48}, "camera": CAMERA,
                "meshes": {"t": {"primitive": "triangles",
                                 "vertices": [[-reach, -reach, 0], [reach, -reach, 0],
                                              [0, reach, 0]]}},
                "nodes": [{"name": "a", "mesh": "t"}]}
    with pytest.raises(InvalidInputError, match="over PRECISION_PX"):
        render(parse_scene(document))


def test_render_one_far_corner_is_exact_not_refused():
    # A single far corner is clipped from the inside corners: nothing cancels, nothing refused.
    document = _sliver(1.0)
    document["meshes"]["t"]["vertices"] = [[-0.5, -0.5, 0], [1e90, -0.5, 0], [-0.5, 0.5, 0]]
    assert (render(parse_scene(document)).ids == 0).any()


def _image(width: int, height: int, nodes: int = 1, mesh=None) -> dict:
    return {"image": {"width": width, "height": height}, "camera": CAMERA,
            "meshes": {"t": mesh or {"primitive": "triangles",
                                     "vertices": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]}},
            "nodes": [{"name": f"n{i}", "mesh": "t"} for i in range(nodes)]}


def test_budget_largest_square_image_inside_is_accepted():
    side = int((limits.MAX_RENDER_BYTES // limits.BYTES_PER_PIXEL) ** 0.5) - 1
    assert parse_scene(_image(side, side)).width == side


def test_budget_over_the_memory_limit_is_refused_before_any_work():
    start = time.perf_counter()
    with pytest.raises(SceneError, match=r"^<scene>: image: expected a render within the memory "
                                         r"budget: an image of 8192 x 8192 pixels .* over "
                                         r"MAX_RENDER_BYTES \(1024 MiB"):
        parse_scene(_image(8192, 8192))
    assert time.perf_counter() - start < 1.0


def test_budget_triangles_times_instances_counts():
    # 327,680 faces an instance at BYTES_PER_TRIANGLE: 29 instances fit in 1 GiB, 31 do not
    ball = {"primitive": "icosphere", "subdivisions": 7}
    assert parse_scene(_image(16, 16, nodes=29, mesh=ball))
    with pytest.raises(SceneError, match="10,158,080 triangle instances.*MAX_RENDER_BYTES"):
        parse_scene(_image(16, 16, nodes=31, mesh=ball))


def test_budget_render_refuses_a_model_built_without_the_loader():
    scene = parse_scene(_image(16, 16))
    scene.width = scene.height = 8192
    with pytest.raises(InvalidInputError, match="render: an image of 8192 x 8192 pixels"):
        render(scene)


def _doubling(links: int) -> dict:
    """n_k draws n_(k-1) twice (instancing): 2^links - 1 drawn triangles from 3 links nodes."""
    nodes = [{"name": "n0", "mesh": "t"}]
    for k in range(1, links):
        nodes += [{"name": f"n{k}"}, {"name": f"a{k}", "parent": f"n{k}", "instance": f"n{k - 1}"},
                  {"name": f"b{k}", "parent": f"n{k}", "instance": f"n{k - 1}"}]
    return {**_image(8, 8), "nodes": nodes}


def test_instances_limit_is_named():
    assert parse_scene(_doubling(16))                    # 65,535 drawn meshes: inside
    with pytest.raises(SceneError, match=r"^<scene>: nodes: expected at most MAX_INSTANCES "
                                         r"\(100,000\) drawn meshes once instances are expanded, "
                                         r"got 131071$"):
        parse_scene(_doubling(17))


def test_deep_chain_is_linear_in_time_and_memory():
    def chain(depth):
        nodes = [{"name": "n0", "mesh": "t"}] + [
            {"name": f"n{i}", "parent": f"n{i - 1}", "transform": [{"translate": [0, 0, 1e-4]}]}
            for i in range(1, depth)]
        nodes[-1]["mesh"] = "t"
        return {**_image(8, 8), "nodes": nodes}

    def cost(depth):
        document = chain(depth)
        tracemalloc.start()
        start = time.perf_counter()
        scene = parse_scene(document)
        found = instances(scene)
        render(scene)
        elapsed = time.perf_counter() - start
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert len(found[-1].path) == depth
        return elapsed, peak

    small, large = cost(1000), cost(10_000)
    assert large[1] < 15 * small[1]          # memory linear: 10x the depth, not 100x
    assert large[0] < 30 * small[0] + 1.0    # time linear (with slack for a shared machine)


# --- The coordinate limits derived from MAX_COORDINATE -----------------------------------------

def test_coordinate_limits_derived_and_ordered():
    # 2**53 is the largest integer below which every integer is a float64; 2**52 its half
    assert limits.MAX_INTEGER_COORDINATE == 2 ** 53
    assert isinstance(limits.MAX_INTEGER_COORDINATE, int)
    assert float(limits.MAX_INTEGER_COORDINATE - 1) == limits.MAX_INTEGER_COORDINATE - 1
    assert float(limits.MAX_INTEGER_COORDINATE + 1) != limits.MAX_INTEGER_COORDINATE + 1
    assert limits.MAX_EXACT_COORDINATE == 2.0 ** 52
    assert (limits.MAX_EXACT_COORDINATE < limits.MAX_INTEGER_COORDINATE < limits.MAX_COORDINATE
            < limits.MAX_CLIP_COORDINATE)
    # differences of clipping coordinates stay finite
    edge = np.float64(limits.MAX_CLIP_COORDINATE)
    assert np.isfinite(edge - (-edge))


def test_max_integer_coordinate_edge_of_the_lines():
    from reference_impl.raster.lines import line_simple
    edge = limits.MAX_INTEGER_COORDINATE
    rr, cc = line_simple(edge, 0, edge, 1)
    assert rr.tolist() == [edge, edge] and cc.tolist() == [0, 1]
    with pytest.raises(InvalidInputError, match=r"r0: expected a coordinate within ±2\*\*53"):
        line_simple(edge + 1, 0, edge + 1, 1)


def test_max_exact_coordinate_edge_of_the_fill():
    from reference_impl.raster.point_in_polygon import crossing_count
    edge = limits.MAX_EXACT_COORDINATE
    square = [(edge - 4, 0), (edge, 0), (edge, 4), (edge - 4, 4)]
    assert crossing_count([(edge - 2, 2)], square).tolist() == [1]
    with pytest.raises(InvalidInputError, match=r"coordinates must not exceed 2\*\*52"):
        crossing_count([(edge + 2, 2)], square)


def test_max_clip_coordinate_edge_of_the_window():
    from reference_impl.clip import point_in_window
    edge = limits.MAX_CLIP_COORDINATE
    assert point_in_window([[edge, 0]], (0, -1, edge, 1)).tolist() == [True]
    with pytest.raises(InvalidInputError, match=r"points: coordinates must not exceed 1e\+300"):
        point_in_window([[np.nextafter(edge, np.inf), 0]], (0, -1, edge, 1))
