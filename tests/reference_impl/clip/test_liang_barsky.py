"""CLIP-04: Liang-Barsky parametric clipping."""
import numpy as np
import pytest

from reference_impl.clip import liang_barsky_simple
from reference_impl.errors import InvalidInputError
from tests.reference_impl.clip.segment_checks import WINDOW, as_lists


@pytest.mark.parametrize("p0, p1, expected", [
    ((-1, 0.5), (3, 0.5), [[0, 0.5], [2, 0.5]]),          # horizontal: left then right
    ((3, 0.5), (-1, 0.5), [[2, 0.5], [0, 0.5]]),          # direction kept
    ((1, -1), (1, 3), [[1, 0], [1, 2]]),                  # vertical: bottom then top
    ((-1, -1), (3, 3), [[0, 0], [2, 2]]),                 # bottom = left = 1/4, top = right = 3/4
    ((0.5, -1), (2.5, 1), [[1.5, 0], [2, 0.5]]),          # bottom (t = 1/2), right (t = 3/4)
    ((0.5, 0.5), (1.5, 1), [[0.5, 0.5], [1.5, 1]]),       # no cut
    ((-1, 0), (3, 0), [[0, 0], [2, 0]]),                  # along the bottom edge (p = 0, q = 0)
    ((-1, 1), (1, 3), [[0, 2], [0, 2]]),                  # t_enter == t_exit: a corner, kept
    ((-1, 1), (0, 1), [[0, 1], [0, 1]]),                  # ends on the left edge
    ((1, 1), (1, 1), [[1, 1], [1, 1]]),                   # zero length inside: all p = 0
    ((3, 3), (3, 3), None),                               # zero length outside: some q < 0
    ((-1, 3), (3, 3), None),                              # parallel to the top, above it
    ((-1, 1.5), (1.5, 4), None),                          # t_enter (left, 0.4) > t_exit (top, 0.2)
    ((3, 1.5), (1.5, 3), None),                           # misses the corner (2, 2)
    ((0.5, 0.5), (0.5, -3), [[0.5, 0.5], [0.5, 0]]),      # starts inside
])
def test_liang_barsky_simple_literal(p0, p1, expected):
    assert as_lists(liang_barsky_simple(p0, p1, WINDOW)) == expected


def test_liang_barsky_simple_ends_exactly_on_the_boundary():
    # 0.1 is not a binary fraction: p0 + t d misses x = 0.3 by an ulp without the snap.
    q0, q1 = liang_barsky_simple((0.0, 0.1), (1.0, 0.7), (0.3, 0.0, 0.7, 1.0))
    assert q0[0] == 0.3 and q1[0] == 0.7


def test_liang_barsky_simple_huge_coordinates():
    # axis-parallel and diagonal huge segments: test_segment_clippers
    with pytest.raises(InvalidInputError, match="p0: coordinates must not exceed"):
        liang_barsky_simple((-1e301, 0), (1, 0), WINDOW)


def test_liang_barsky_simple_nearly_parallel_no_overflow():
    with np.errstate(all="raise"):
        assert liang_barsky_simple((-1, 3), (3, 3 + 5e-324), WINDOW) is None
        assert (as_lists(liang_barsky_simple((-1, 1), (3, 1 + 5e-324), WINDOW))
                == [[0, 1], [2, 1]])
