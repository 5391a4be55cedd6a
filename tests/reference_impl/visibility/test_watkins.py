"""HSR-05: Watkins' scan-line: spans, intervals cut at ends and crossings, depth per interval."""
from __future__ import annotations

import numpy as np

from reference_impl.visibility.watkins import span_intervals, watkins
from tests.reference_impl.visibility.hsr_cases import (
    CROSS,
    CROSS_DEPTH,
    CROSS_IDS,
    orthographic,
)


def test_span_intervals_course_figure():
    # the course's line: spans 1 and 2 overlapping (2 in front), then 4 and 3 overlapping
    start, end = np.array([3, 6, 25, 24]), np.array([21, 11, 35, 38])
    depth = np.array([1.0, 0.5, 2.0, 1.5])
    ends, visible = span_intervals(depth, np.zeros(4), start, end)
    assert ends.tolist() == [3, 6, 11, 21, 24, 25, 35, 38]
    assert visible.tolist() == [0, 1, 0, -1, 3, 3, 3]


def test_watkins_crossing_points_needed():
    np.testing.assert_array_equal(watkins(CROSS, *orthographic(CROSS_DEPTH), 8, 8).triangle,
                                  CROSS_IDS)
    ignored = watkins(CROSS, *orthographic(CROSS_DEPTH), 8, 8, crossings=False)
    assert (ignored.triangle != CROSS_IDS).sum() >= 8


def test_span_intervals_crossing_at_a_column_goes_right():
    ends, visible = span_intervals(np.array([0.0, 4.0]), np.array([1.0, -1.0]),
                                   np.array([0, 0]), np.array([4, 4]))
    assert ends.tolist() == [0.0, 2.0, 4.0] and visible.tolist() == [0, 1]
