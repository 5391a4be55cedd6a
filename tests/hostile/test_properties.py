"""Property tests over the loader and the rasterisers: no input gives a traceback, a pixel
outside the image, or a silently wrong image."""
from __future__ import annotations

import copy
import math

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.pipeline import render
from reference_impl.scene.loader import SceneError, parse_scene
from reference_impl.visibility.zbuffer import zbuffer, zbuffer_simple
from tests.hostile.corpus import H, W, base, square, square_pixels

# Any JSON-like value, including the awkward ones: NaN, infinities, huge integers, nesting.
json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-2 ** 80, 2 ** 80)
    | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=8),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=6),
                                                                      children, max_size=3),
    max_leaves=12)


def _paths(document, prefix=()):
    """Every (path, value) inside a document, so that a property can replace any of them."""
    yield prefix
    if isinstance(document, dict):
        for key, value in document.items():
            yield from _paths(value, prefix + (key,))
    elif isinstance(document, list):
        for index, value in enumerate(document):
            yield from _paths(value, prefix + (index,))


BASE = base()
BASE["lights"] = [{"type": "spot", "position": [0, 0, 2], "direction": [0, 0, -1]}]
PATHS = [p for p in _paths(BASE) if p]


def _replace(document, path, value):
    document = copy.deepcopy(document)
    target = document
    for part in path[:-1]:
        target = target[part]
    target[path[-1]] = value
    return document


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(PATHS), json_values)
def test_parse_scene_any_field_any_value_is_a_scene_or_one_line_error(path, value):
    try:
        scene = parse_scene(_replace(BASE, path, value))
    except SceneError as exc:
        message = str(exc)
        assert message.isprintable() and "\n" not in message and len(message) <= 400
        return
    try:
        result = render(scene)
    except InvalidInputError as exc:
        assert str(exc).isprintable() and len(str(exc)) <= 400
        return
    assert result.color.shape == (scene.height, scene.width, 3)
    assert np.isfinite(result.color).all() and (result.ids >= -1).all()


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(-40, 72), st.floats(-40, 72)), min_size=3, max_size=3),
       st.floats(0.1, 10))
@example([(1.0, 0.0), (1.0, 1.0), (4.56e-69, 0.0)], 1.0)
def test_zbuffer_pixels_inside_the_image_and_same_as_the_course_version(corners, depth):
    screen = np.array([corners], dtype=np.float64)
    inv_w, depth_over_w = np.ones((1, 3)), np.full((1, 3), depth)
    fast = zbuffer(screen, inv_w, depth_over_w, 32, 24)
    simple = zbuffer_simple(screen, inv_w, depth_over_w, 32, 24)
    assert fast.triangle.shape == (24, 32)
    np.testing.assert_array_equal(fast.triangle, simple.triangle)
    # Every covered pixel's centre is inside the triangle (or on a top-left edge): checked with
    # the exact sign of the edge functions computed in rationals, up to the rounding of their
    # float64 evaluation, dx (py - y) - dy (px - x) from either end with each difference and
    # product rounded (at most 4 units of 2**-53 of its terms' magnitude, both ends' counted).
    # Hypothesis found a centre 2.3e-69 px outside an edge, which float64 puts on it
    # (0.5 - 4.6e-69 rounds to 0.5).
    from fractions import Fraction
    (ax, ay), (bx, by), (cx, cy) = [(Fraction(x), Fraction(y)) for x, y in corners]
    area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    for r, c in zip(*np.nonzero(fast.triangle == 0)):
        px, py = Fraction(2 * int(c) + 1, 2), Fraction(2 * int(r) + 1, 2)
        edges = (((ax, ay), (bx, by)), ((bx, by), (cx, cy)), ((cx, cy), (ax, ay)))
        for (x0, y0), (x1, y1) in edges:
            value = (x1 - x0) * (py - y0) - (y1 - y0) * (px - x0)
            rounding = Fraction(4, 2 ** 53) * (abs(x1 - x0) * (abs(py - y0) + abs(py - y1))
                                               + abs(y1 - y0) * (abs(px - x0) + abs(px - x1)))
            assert value * (1 if area > 0 else -1) >= -rounding


@settings(max_examples=60, deadline=None)
@given(st.floats(-1.5, 1.5), st.floats(0.05, 1.0), st.floats(-1.5, 1.5), st.floats(0.05, 1.0),
       st.sampled_from(["unlit", "flat", "gouraud", "phong"]))
def test_render_axis_aligned_square_covers_exactly_the_centres_inside(x0, dx, y0, dy, shading):
    # An independent expectation: in an orthographic view an axis-aligned square covers the
    # pixel centres strictly inside it (centres exactly on an edge are avoided).
    x1, y1 = x0 + dx, y0 + dy
    centres = [(k + 0.5 - W / 2) / (H / 2) for k in range(W)]
    if any(math.isclose(v, e, abs_tol=1e-9) for v in centres for e in (x0, x1, y0, y1)):
        return
    document = _replace(base(), ("meshes", "sq"), square(x0, x1, y0, y1))
    document["nodes"][0]["shading"] = shading
    document["lights"] = [{"type": "directional", "direction": [0, 0, -1]}]
    result = render(parse_scene(document))
    assert int((result.ids == 0).sum()) == square_pixels(x0, x1, y0, y1)
    assert np.isfinite(result.color).all()
