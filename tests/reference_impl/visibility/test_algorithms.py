"""Every hidden-surface algorithm as the pipeline's visibility stage, against the Z-buffer."""
from __future__ import annotations

from functools import partial

import numpy as np
import pytest
from hypothesis import given, settings

from conformance.scenes import scene
from reference_impl.pipeline import render
from reference_impl.visibility.algorithms import VISIBILITY, against_zbuffer
from reference_impl.visibility.bsp import bsp, bsp_simple
from reference_impl.visibility.painter import painter, painter_simple
from reference_impl.visibility.warnock import warnock
from reference_impl.visibility.watkins import watkins
from tests.properties import examples
from tests.reference_impl.visibility.hsr_cases import (
    TWO,
    TWO_FRONT_0,
    TWO_FRONT_1,
    assert_like_zbuffer,
    orthographic,
    tied_triangle_sets,
    triangle_sets,
)

COMPLETE = ("painter", "bsp", "bsp_front_to_back", "warnock", "watkins", "scanline_zbuffer")
# The list-priority and subdivision stages, each course form beside its vectorised one, and the
# BSP tree drawn both ways; the test ids name them.
STAGES = {"painter": painter, "painter_simple": painter_simple,
          "bsp": bsp, "bsp_simple": bsp_simple,
          "bsp_front_to_back": partial(bsp, front_to_back=True),
          "bsp_simple_front_to_back": partial(bsp_simple, front_to_back=True),
          "warnock": warnock, "watkins": watkins}
# Those whose property tests are the Z-buffer's contract alone (bsp's also draws front to back,
# in test_bsp.py); the tie tests are Warnock's and Watkins' (the others order whole polygons).
LIKE_ZBUFFER = {"painter": painter, "warnock": warnock, "watkins": watkins}
TIES = {"warnock": warnock, "watkins": watkins}


@pytest.mark.parametrize("stage", STAGES.values(), ids=STAGES.keys())
@pytest.mark.parametrize("depth, expected", [([[1.0] * 3, [2.0] * 3], TWO_FRONT_0),
                                             ([[2.0] * 3, [1.0] * 3], TWO_FRONT_1)])
def test_visibility_two_triangles_literal(stage, depth, expected):
    np.testing.assert_array_equal(stage(TWO, *orthographic(depth), 6, 6).triangle, expected)


@pytest.mark.parametrize("stage", LIKE_ZBUFFER.values(), ids=LIKE_ZBUFFER.keys())
@settings(max_examples=examples(40), deadline=None)
@given(triangle_sets())
def test_visibility_like_zbuffer(stage, case):
    assert_like_zbuffer(stage(*case), *case)


@pytest.mark.parametrize("stage", TIES.values(), ids=TIES.keys())
@settings(max_examples=examples(30), deadline=None)
@given(tied_triangle_sets())
def test_visibility_ties_classified(stage, case):
    assert_like_zbuffer(stage(*case), *case)


def test_against_zbuffer_incomplete_variants_fail_where_the_course_says():
    assert against_zbuffer(scene("cyclic_overlap"), ["painter_no_split"])[
        "painter_no_split"]["unexplained"] > 100
    assert against_zbuffer(scene("interpenetrating"), ["watkins_no_crossings"])[
        "watkins_no_crossings"]["unexplained"] > 1000


def test_visibility_stages_share_the_signature():
    screen = np.array([[[0, 0], [4, 0], [0, 4]]], float)
    for name, stage in VISIBILITY.items():
        buffers = stage(screen, np.ones((1, 3)), np.full((1, 3), 2.0), 4, 4)
        assert buffers.triangle.shape == (4, 4) and buffers.weights.shape == (4, 4, 3), name
        assert (buffers.triangle == 0).sum() == 6, name


@pytest.mark.parametrize("name", sorted(VISIBILITY))
def test_visibility_clip_region_during_conversion(name):
    # CLIP-06 during conversion: a stage without a mask has its buffers cleared outside it,
    # which gives the Z-buffer's own masked buffers.
    subject = scene("gl_clip_star")
    expected = render(subject, rasterize=VISIBILITY["zbuffer"])
    result = render(subject, rasterize=VISIBILITY[name])
    np.testing.assert_array_equal(result.ids, expected.ids)
    np.testing.assert_array_equal(result.depth, expected.depth)
