"""The example's 2D functions, written to the subject protocol of cg-conformance
(``conformance.running.subject.FUNCTIONS``): a line and a circle, skimage.draw's coordinates (r the
row, c the column), with one planted flaw in the circle.

- :func:`line`: Bresenham's line in the first octant from (0, 0) to (major, minor), the minor
  coordinate stepped where the decision ``e = 2 minor k - major (2 m - 1)`` is positive, so that
  an exact midpoint tie keeps the row (the course's ``e > 0``), then mirrored into the
  segment's octant.
- :func:`circle_perimeter`: the midpoint circle, with the flaw: its octant stops while
  ``x < y``, one step short, so that where the circle passes through a pixel of the diagonal
  (``x == y``) the eight points there are missing; elsewhere it is the midpoint circle.

>>> rr, cc = line(0, 0, 1, 3)
>>> list(zip(rr.tolist(), cc.tolist()))
[(0, 0), (0, 1), (1, 2), (1, 3)]
"""
from __future__ import annotations

import numpy as np


def line(r0: int, c0: int, r1: int, c1: int) -> tuple[np.ndarray, np.ndarray]:
    """The 8-connected pixels from (r0, c0) to (r1, c1), in order.

    >>> [a.tolist() for a in line(2, 2, 2, 2)]
    [[2], [2]]
    """
    dr, dc = r1 - r0, c1 - c0
    steep = abs(dr) > abs(dc)
    major, minor = (abs(dr), abs(dc)) if steep else (abs(dc), abs(dr))
    along, across = [], []
    m, e = 0, 2 * minor - major           # the decision at the first step, k = 1
    for k in range(major + 1):
        along.append(k)
        across.append(m)
        if e > 0:
            m += 1
            e -= 2 * major
        e += 2 * minor
    along_a, across_a = np.array(along), np.array(across)
    if steep:
        rr, cc = np.sign(dr) * along_a, np.sign(dc) * across_a
    else:
        rr, cc = np.sign(dr) * across_a, np.sign(dc) * along_a
    return r0 + rr.astype(np.int64), c0 + cc.astype(np.int64)


def circle_perimeter(r: int, c: int, radius: int) -> tuple[np.ndarray, np.ndarray]:
    """The circle of ``radius`` about (r, c), each octant by the midpoint decision
    ``h = 1 - radius`` (E: ``h += 2x + 3``; SE: ``h += 2(x - y) + 5``); the planted flaw: the
    loop ends while ``x < y``, one step before the diagonal.

    >>> sorted(zip(*(a.tolist() for a in circle_perimeter(0, 0, 1))))
    [(-1, 0), (0, -1), (0, 1), (1, 0)]
    """
    x, y, h = 0, radius, 1 - radius
    xs, ys = [], []
    while x < y:                          # the midpoint circle runs while x <= y
        xs.append(x)
        ys.append(y)
        if h < 0:
            h += 2 * x + 3
        else:
            h += 2 * (x - y) + 5
            y -= 1
        x += 1
    if radius == 0:
        xs, ys = [0], [0]
    ox, oy = np.array(xs, np.int64), np.array(ys, np.int64)
    octants = [(ox, oy), (oy, ox), (-ox, oy), (-oy, ox), (ox, -oy), (oy, -ox), (-ox, -oy),
               (-oy, -ox)]
    return (r + np.concatenate([b for _, b in octants]),
            c + np.concatenate([a for a, _ in octants]))
