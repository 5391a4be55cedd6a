"""The distribution of the per-pixel error of a render against an oracle's: what the accuracy
pages draw beside each case's single figure (its largest error, its SSIM), so that a reader sees
whether a case's worst pixel is alone or the tail of a spread.

Two histograms a comparison, over logarithmic bins (an error spans orders of magnitude):

- ``colour_255``: the largest channel's |difference| in 8-bit steps, at the pixels both renders
  cover; bins from 0 (equal colours) through half a step (the rounding of one 8-bit value) to
  128 steps and above.
- ``depth_rel``: |reference - oracle| / reference depth at the pixels where both see the same
  object; bins from 0 (equal) through 1e-9 to 1e-1 and above.

A histogram is ``{"edges": [lower bounds], "counts": [...]}``: bin i holds the values from
``edges[i]`` up to ``edges[i + 1]`` (excluded), the last one every value from its edge on, so
that the JSON holds no infinity. :func:`summed` adds the histograms of several cases.
"""
from __future__ import annotations

from collections.abc import Iterable

import numpy as np

COLOUR_EDGES_255 = (0.0, 1e-6, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0)
DEPTH_EDGES = (0.0, 1e-12, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1)
KINDS = {"colour_255": "|colour difference|, 8-bit steps (largest channel)",
         "depth_rel": "relative depth difference (same object)"}


def histogram(values, edges) -> dict:
    """``values`` counted in the bins of ``edges`` (lower bounds, the last bin open above).

    >>> histogram([0.0, 0.3, 0.3, 7.0, 500.0], (0.0, 0.5, 8.0))
    {'edges': [0.0, 0.5, 8.0], 'counts': [3, 1, 1]}
    """
    values = np.asarray(values, float).ravel()
    values = values[np.isfinite(values)]
    index = np.searchsorted(np.asarray(edges, float), values, side="right") - 1
    counts = np.bincount(np.clip(index, 0, len(edges) - 1), minlength=len(edges))
    return {"edges": [float(e) for e in edges], "counts": [int(c) for c in counts]}


def error_histograms(reference, theirs, colour_reference=None) -> dict[str, dict]:
    """The two histograms of the module's docstring for ``theirs`` against ``reference``
    (``RenderResult``s); ``colour_reference`` (the unlit render, for an oracle that draws
    base colours) stands in for the reference's colour.

    >>> from reference_impl.framebuffer import RenderResult
    >>> ids = np.array([[0, -1]])
    >>> a = RenderResult(np.zeros((1, 2, 3), np.float32), np.array([[2.0, np.inf]]), ids)
    >>> b = RenderResult(np.full((1, 2, 3), 3 / 255, np.float32), np.array([[2.0, np.inf]]), ids)
    >>> found = error_histograms(a, b)                  # 3 steps: the bin [2, 4)
    >>> found["colour_255"]["counts"][4], found["depth_rel"]["counts"][0]
    (1, 1)
    """
    colour = (colour_reference if colour_reference is not None else reference).color
    both = (reference.ids >= 0) & (theirs.ids >= 0)
    difference = np.abs(np.asarray(colour, float) - np.asarray(theirs.color, float))
    steps = difference.max(axis=-1)[both] * 255
    same = both & (reference.ids == theirs.ids)
    with np.errstate(divide="ignore", invalid="ignore"):
        relative = np.abs(reference.depth - theirs.depth)[same] / np.abs(reference.depth[same])
    return {"colour_255": histogram(steps, COLOUR_EDGES_255),
            "depth_rel": histogram(relative, DEPTH_EDGES)}


def summed(histograms: Iterable[dict | None]) -> dict | None:
    """The bin-by-bin sum of histograms with the same edges (None where there is none).

    >>> summed([{"edges": [0, 1], "counts": [1, 2]}, None, {"edges": [0, 1], "counts": [3, 0]}])
    {'edges': [0, 1], 'counts': [4, 2]}
    """
    total: dict | None = None
    for entry in histograms:
        if not entry:
            continue
        if total is None:
            total = {"edges": list(entry["edges"]), "counts": list(entry["counts"])}
        elif list(entry["edges"]) == total["edges"]:
            total["counts"] = [a + b for a, b in zip(total["counts"], entry["counts"])]
    return total
