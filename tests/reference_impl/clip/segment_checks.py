"""What the tests of the segment clippers share (CLIP-02, CLIP-04): the window, the point
strategies and the literal form of a scalar clipper's result."""
from __future__ import annotations

from hypothesis import strategies as st

WINDOW = (0, 0, 2, 2)
coordinate = st.floats(-5, 5, allow_nan=False)
point = st.tuples(coordinate, coordinate)


def as_lists(result):
    """A scalar clipper's ``(q0, q1)`` as nested lists, None kept (literal comparisons)."""
    return None if result is None else [q.tolist() for q in result]
