"""The visibility stage's contract: what ``pipeline.render`` calls in its ``rasterize`` place.

Every hidden-surface algorithm is a :class:`VisibilityStage` (the arguments are described in
``reference_impl.visibility.buffers``) and returns :class:`DepthBuffers`. A stage that decides
fragment by fragment, or ray by ray, can check CLIP-06's mask itself at each one and reuse the
triangles' pixel boxes that the pipeline has already computed: it is a :class:`FragmentStage`,
declared so with :func:`fragment_stage`, and the pipeline calls it with ``mask=`` and
``bounds=``. Any other stage is called with the five arguments alone, and its buffers are
cleared outside the mask after: each pixel is decided alone, so the buffers are the same.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, TypeGuard

import numpy as np


@dataclass
class DepthBuffers:
    """What the depth test leaves: per pixel, the nearest triangle and where it was hit."""
    depth: np.ndarray          # (H, W) float64 eye depth, inf where nothing was hit
    triangle: np.ndarray       # (H, W) int64 index of the visible triangle, -1 for background
    weights: np.ndarray        # (H, W, 3) perspective-correct barycentric weights of its corners

    def weights_at(self, pixels) -> np.ndarray:
        """(N, 3) weights at flat pixel indices ``r * width + c``."""
        return self.weights.reshape(-1, 3)[pixels]


class VisibilityStage(Protocol):
    """``stage(screen, inv_w, depth_over_w, width, height) -> DepthBuffers``."""

    def __call__(self, screen, inv_w, depth_over_w, width: int, height: int) -> DepthBuffers: ...


class FragmentStage(Protocol):
    """A stage that also takes CLIP-06's ``mask`` (H, W) and the pixel boxes ``bounds``
    (``pipeline.screen.check_fragments``), either of them None."""
    per_fragment: bool

    def __call__(self, screen, inv_w, depth_over_w, width: int, height: int, mask=None,
                 bounds=None) -> DepthBuffers: ...


def fragment_stage(stage):
    """Declare ``stage`` a :class:`FragmentStage` (it takes ``mask=`` and ``bounds=``).

    >>> @fragment_stage
    ... def stage(screen, inv_w, depth_over_w, width, height, mask=None, bounds=None):
    ...     pass
    >>> is_fragment_stage(stage), is_fragment_stage(print)
    (True, False)
    """
    stage.per_fragment = True
    return stage


def is_fragment_stage(stage) -> TypeGuard[FragmentStage]:
    """Whether ``stage`` was declared with :func:`fragment_stage`."""
    return bool(getattr(stage, "per_fragment", False))
