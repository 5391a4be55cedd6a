"""The hidden-surface algorithms side by side: each is a visibility stage of the pipeline.

Every entry of VISIBILITY has the signature of ``pipeline.render``'s ``rasterize`` argument::

    rasterize(screen, inv_w, depth_over_w, width, height) -> DepthBuffers

with ``screen`` (T, 3, 2) corners (x right, y down, pixel centres at +0.5), ``inv_w`` and
``depth_over_w`` (T, 3) per corner, and a ``DepthBuffers`` (depth (H, W) eye depth with inf for
background, triangle (H, W) index of the visible triangle or -1, weights (H, W, 3) perspective
correct barycentrics) as result: ``render(scene, rasterize=VISIBILITY["warnock"])``.

All sample pixel centres with the Z-buffer's top-left rule, and compute depth and weights as it
does, so their buffers can be compared pixel by pixel with its (:func:`compare_buffers`).
"""
from __future__ import annotations

import functools
import time

import numpy as np

from reference_impl.visibility.bsp import bsp, bsp_simple
from reference_impl.visibility.painter import painter, painter_simple
from reference_impl.visibility.scanline_zbuffer import scanline_zbuffer
from reference_impl.visibility.stage import DepthBuffers
from reference_impl.visibility.warnock import warnock
from reference_impl.visibility.watkins import watkins
from reference_impl.visibility.zbuffer import zbuffer, zbuffer_simple

VISIBILITY = {
    "zbuffer": zbuffer,                                                   # HSR-07
    "painter": painter,                                                   # HSR-02
    "painter_no_split": functools.partial(painter, split=False),
    "bsp": bsp,                                                           # HSR-03
    "bsp_front_to_back": functools.partial(bsp, front_to_back=True),
    "warnock": warnock,                                                   # HSR-04
    "watkins": watkins,                                                   # HSR-05
    "watkins_no_crossings": functools.partial(watkins, crossings=False),
    "scanline_zbuffer": scanline_zbuffer,                                 # HSR-06
}
# The course's form of an algorithm (pixel after pixel, piece after piece) beside VISIBILITY's
# optimised one of the same name: the same buffers, the specification of the other.
SIMPLE = {"zbuffer": zbuffer_simple, "painter": painter_simple, "bsp": bsp_simple,
          "bsp_front_to_back": functools.partial(bsp_simple, front_to_back=True)}
ALGORITHM_ID = {"zbuffer": "HSR-07", "painter": "HSR-02", "painter_no_split": "HSR-02",
                "bsp": "HSR-03", "bsp_front_to_back": "HSR-03", "warnock": "HSR-04",
                "watkins": "HSR-05", "watkins_no_crossings": "HSR-05",
                "scanline_zbuffer": "HSR-06"}

# Two algorithms may show different triangles at a pixel only where both triangles are at the
# same depth there: a tie, that the Z-buffer gives to the first triangle drawn and a painter to
# the last. Measured on the scene suite (19 scenes: no differing pixel at all) and on 1,500
# random triangle sets (none) and 800 sets of coplanar overlapping triangles (1,549 differing
# pixels, every one an exact tie, relative depth difference 0). The plane tests round at 1e-12
# of their terms (polygons.SIDE_TOLERANCE), so 1e-9 covers their rounding; a real visibility
# error (a wrong order, a missed crossing) differs by 1e-3 or more on the suite.
DEPTH_TIE = 1e-9


def compare_buffers(buffers: DepthBuffers, reference: DepthBuffers,
                    tie: float = DEPTH_TIE) -> dict:
    """Pixels where two visibility stages show different triangles, classified.

    ``coverage``: one shows a triangle, the other the background (no rule explains it);
    ``depth_tie``: both show a triangle at the same depth within ``tie`` (relative);
    ``unexplained``: the rest. ``mismatch`` is their sum.

    Examples
    --------
    >>> a = DepthBuffers(np.array([[1.0, 2.0, np.inf]]), np.array([[0, 1, -1]]), None)
    >>> b = DepthBuffers(np.array([[1.0, 1.5, 3.0]]), np.array([[1, 0, 2]]), None)
    >>> compare_buffers(a, b)
    {'mismatch': 3, 'coverage': 1, 'depth_tie': 1, 'unexplained': 1}
    """
    differ = buffers.triangle != reference.triangle
    coverage = differ & ((buffers.triangle < 0) | (reference.triangle < 0))
    both = differ & ~coverage
    with np.errstate(invalid="ignore"):          # inf - inf on background, masked out
        tied = both & (np.abs(buffers.depth - reference.depth)
                       <= tie * np.abs(np.where(both, reference.depth, 1.0)))
    return {"mismatch": int(differ.sum()), "coverage": int(coverage.sum()),
            "depth_tie": int(tied.sum()), "unexplained": int((both & ~tied).sum())}


def render_buffers(scene, rasterize):
    """Render ``scene`` with a visibility stage; returns (RenderResult, DepthBuffers, seconds)."""
    from reference_impl.pipeline import render
    kept = {}

    def stage(*args):
        start = time.perf_counter()
        kept["buffers"] = rasterize(*args)
        kept["seconds"] = time.perf_counter() - start
        return kept["buffers"]
    result = render(scene, rasterize=stage)
    return result, kept["buffers"], kept["seconds"]


def against_zbuffer(scene, names=tuple(VISIBILITY)) -> dict:
    """For each named algorithm: its triangle buffer against the Z-buffer's, classified
    (:func:`compare_buffers`), the seconds its visibility stage took, and its statistics.

    This is what the HSR cases measure: the ids of ``result`` are those of the triangles.
    """
    _, reference, reference_seconds = render_buffers(scene, zbuffer)
    rows = {}
    for name in names:
        result, buffers, seconds = render_buffers(scene, VISIBILITY[name])
        row = compare_buffers(buffers, reference)
        row.update(seconds=seconds, zbuffer_seconds=reference_seconds, result=result,
                   statistics=getattr(buffers, "statistics", {}))
        rows[name] = row
    return rows
