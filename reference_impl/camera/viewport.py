"""VIEW-06: from NDC to the screen (viewport) transform.

Screen coordinates put pixel (row r, col c)'s centre at x = c + 0.5, y = r + 0.5 with y down;
NDC y points up, so the viewport flips y: x = (x_ndc + 1) W / 2, y = (1 - y_ndc) H / 2.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, integer_scalar


def screen_from_ndc(width: int, height: int) -> np.ndarray:
    """4x4 viewport matrix; screen z keeps NDC z (the depth test uses eye depth instead).

    >>> (screen_from_ndc(4, 2) @ [-1, 1, 0, 1]).tolist()   # NDC top-left corner
    [0.0, 0.0, 0.0, 1.0]
    """
    width, height = integer_scalar(width, "width"), integer_scalar(height, "height")
    for size, name in ((width, "width"), (height, "height")):
        if size < 1:
            raise InvalidInputError(f"{name}: expected a positive number of pixels, got {size}")
    return np.array([[width / 2, 0, 0, width / 2],
                     [0, -height / 2, 0, height / 2],
                     [0, 0, 1, 0],
                     [0, 0, 0, 1]], dtype=np.float64)
