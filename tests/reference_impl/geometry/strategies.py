"""Hypothesis strategies shared by the geometry tests."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st


def vectors3(bound: float) -> st.SearchStrategy[np.ndarray]:
    """3-vectors (float arrays) of finite coordinates in ``[-bound, bound]``.

    >>> from hypothesis import find
    >>> find(vectors3(2.0), lambda v: v.min() >= 2.0)      # the bound itself is drawn too
    array([2., 2., 2.])
    """
    coordinate = st.floats(-bound, bound, allow_nan=False, allow_infinity=False)
    return st.lists(coordinate, min_size=3, max_size=3).map(np.array)
