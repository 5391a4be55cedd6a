"""One classification of the pixels of two renders, by the geometry of what each one shows.

Every pixel where the two renders differ in what they see (coverage, the instance, or the
triangle of its mesh) falls in exactly one class, decided by the rules the silhouette check
uses (``conformance.judging.metrics``):

- ``same``: both see the same primitive (or both see nothing); depth and colour must agree
  tightly there, and only there are they compared pixel by pixel;
- ``edge band``: the pixel centre lies within ``EDGE_EPSILON_PX`` (1/256 px, Mesa's sub-pixel
  step) of an edge of either primitive shown (the reference's screen triangle at the pixel, or
  the reference's projection of the triangle the oracle shows): sub-pixel snapping decides
  which side wins, so either answer is right;
- ``depth tie``: two surfaces cover the pixel centre at one depth (coplanar, or crossing
  there), so which one wins is the depth test's rounding or order. At the triangle level the
  geometry decides it: the triangle the oracle shows covers the centre in the reference's
  screen geometry, at the reference's depth there within ``DEPTH_TIE_REL`` relative, and the
  oracle's depth is that depth. At the instance level (no triangle to evaluate), the ids
  metric's rule: the same depth within ``DEPTH_TIE_REL`` and each render's primitive shown in
  the other's image within one pixel;
- ``unexplained``: none of these (a failure).

The level of the judgement is ``triangle`` where both renders give triangle ids
(``RenderResult.triangle_ids``) and the reference its rasterised triangles' keys, else
``instance``: then a different triangle of the same instance cannot be seen, the edge band is
that of any projected edge, and :attr:`PixelClasses.level_reason` says why.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from conformance.judging.metrics import EDGE_EPSILON_PX, depth_ties, near_edges
from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline.screen import triangle_edges

# Relative depth under which two different surfaces seen at one pixel are a tie: the ids
# metric's (``conformance.judging.metrics.ids``), the depth bound of the depth-buffer oracles (their
# depth at a pixel is off by up to 2.4e-5 on the suite, so a tie they break may read that far
# apart). Measured: the ties of scenes/ties/coplanar_decals.toml are exact (depth 10 on every
# side: Mitsuba's 29, VTK's 58); a surface 1 % deeper is no tie (tests/conformance/
# test_pixel_classes.py).
DEPTH_TIE_REL = 1e-4

CLASSES = ("same", "edge band", "depth tie", "unexplained")

# An instance id and a triangle index packed in one int64 key: the triangle in the low 32 bits.
_TRIANGLE_BITS = 32


@dataclass
class PixelClasses:
    """Boolean (H, W) masks, one a class, disjoint, covering the image; and the level.

    ``coverage_differs`` marks the pixels covered by one render only (a subset of the
    differing ones), ``instance_differs`` those both cover with another instance.
    """
    same: np.ndarray
    edge_band: np.ndarray
    depth_tie: np.ndarray
    unexplained: np.ndarray
    coverage_differs: np.ndarray
    instance_differs: np.ndarray
    level: str                  # "triangle" or "instance"
    level_reason: str           # why the level (what was missing for the triangle level)

    def counts(self) -> dict[str, int]:
        """Pixels in each class but ``same``, under ``pixels.<class>``, and the level (1 for the
        triangle level, 0 for the instance level) as ``pixels.triangle_level``.

        >>> empty = np.zeros((1, 2), bool)
        >>> PixelClasses(~empty, empty, empty, empty, empty, empty, "triangle", "").counts()
        ... # doctest: +NORMALIZE_WHITESPACE
        {'pixels.differing': 0, 'pixels.edge_band': 0, 'pixels.depth_tie': 0,
         'pixels.unexplained': 0, 'pixels.triangle_level': 1}
        """
        return {"pixels.differing": int((~self.same).sum()),
                "pixels.edge_band": int(self.edge_band.sum()),
                "pixels.depth_tie": int(self.depth_tie.sum()),
                "pixels.unexplained": int(self.unexplained.sum()),
                "pixels.triangle_level": int(self.level == "triangle")}


def primitive_keys(render: RenderResult, triangles: bool) -> np.ndarray:
    """(H, W) int64: the instance id, with the triangle index beside it where ``triangles``;
    -1 where nothing is seen.

    >>> r = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[1, -1]], np.int32),
    ...                  triangle_ids=np.array([[5, -1]], np.int32))
    >>> primitive_keys(r, True).tolist(), primitive_keys(r, False).tolist()
    ([[4294967301, -1]], [[1, -1]])
    """
    ids = np.asarray(render.ids, np.int64)
    if not triangles:
        return np.where(ids >= 0, ids, -1)
    assert render.triangle_ids is not None, "the triangle level needs triangle ids"
    return np.where(ids >= 0, (ids << _TRIANGLE_BITS) | np.asarray(render.triangle_ids, np.int64),
                    -1)


def triangle_level(reference: RenderResult, oracle: RenderResult) -> tuple[bool, str]:
    """Whether the two renders can be judged triangle by triangle, and if not, why not.

    >>> r = RenderResult(np.zeros((1, 1, 3)), np.ones((1, 1)), np.zeros((1, 1), np.int32))
    >>> triangle_level(r, r)
    (False, "instance ids: the reference's render has no triangle ids")
    """
    for side, render in (("the reference's", reference), ("the oracle's", oracle)):
        if render.triangle_ids is None:
            return False, f"instance ids: {side} render has no triangle ids"
    if reference.triangles is None or reference.triangle_keys is None:
        return False, "instance ids: the reference's render has no screen triangles"
    return True, "triangle ids of both renders"


def classify(reference: RenderResult, oracle: RenderResult, epsilon: float = EDGE_EPSILON_PX,
             depth_tolerance: float = DEPTH_TIE_REL) -> PixelClasses:
    """Every pixel of ``oracle`` against ``reference`` in one of :data:`CLASSES`.

    Examples
    --------
    >>> from reference_impl.pipeline import render
    >>> from reference_impl.scene.examples import one_triangle
    >>> mine = render(one_triangle())
    >>> classes = classify(mine, mine)
    >>> classes.level, classes.counts()["pixels.differing"]
    ('triangle', 0)
    """
    at_triangles, reason = triangle_level(reference, oracle)
    mine, theirs = primitive_keys(reference, at_triangles), primitive_keys(oracle, at_triangles)
    differ = mine != theirs
    rows, cols = np.nonzero(differ)
    if at_triangles:
        on_edge = _in_edge_band(reference, mine[rows, cols], theirs[rows, cols], rows, cols,
                                epsilon)
    else:
        on_edge = near_edges(differ, reference.edges, epsilon)[0]
    if at_triangles and reference.triangle_planes is not None:
        tie = ~on_edge & _coplanar(reference, oracle, mine, theirs, rows, cols, depth_tolerance)
    else:
        tie = ~on_edge & depth_ties(mine, theirs, reference.depth, oracle.depth, rows, cols,
                                    depth_tolerance)
    band, coplanar, unexplained = (np.zeros(differ.shape, bool) for _ in range(3))
    for mask, which in ((band, on_edge), (coplanar, tie), (unexplained, ~on_edge & ~tie)):
        mask[rows[which], cols[which]] = True
    covered_mine, covered_theirs = reference.ids >= 0, oracle.ids >= 0
    return PixelClasses(~differ, band, coplanar, unexplained,
                        coverage_differs=covered_mine != covered_theirs,
                        instance_differs=covered_mine & covered_theirs
                        & (reference.ids != oracle.ids),
                        level="triangle" if at_triangles else "instance", level_reason=reason)


def _rows_of(reference: RenderResult, wanted: np.ndarray):
    """The reference's rows of ``triangles`` with each key of ``wanted`` (every row of it:
    clipping may cut one triangle into several; -1, nothing seen, has none), as pairs: the
    index into ``wanted`` and the row."""
    keys = np.asarray(reference.triangle_keys, np.int64)
    row_keys = (keys[:, 0] << _TRIANGLE_BITS) | keys[:, 1]
    order = np.argsort(row_keys, kind="stable")
    sorted_keys = row_keys[order]
    low = np.searchsorted(sorted_keys, wanted, side="left")
    count = np.where(wanted >= 0, np.searchsorted(sorted_keys, wanted, side="right") - low, 0)
    which = np.repeat(np.arange(len(wanted)), count)
    offset = np.arange(len(which)) - np.repeat(np.cumsum(count) - count, count)
    return which, order[np.repeat(low, count) + offset]


def _in_edge_band(reference: RenderResult, mine, theirs, rows, cols, epsilon: float):
    """Whether each pixel centre lies within ``epsilon`` of an edge of the reference's screen
    triangle with key ``mine`` or with key ``theirs``."""
    centres = np.stack([cols + 0.5, rows + 0.5], axis=1).astype(np.float64)
    near = np.zeros(len(rows), bool)
    triangles = np.asarray(reference.triangles, np.float64)
    for wanted in (mine, theirs):
        pixel, row = _rows_of(reference, wanted)
        if not len(pixel):
            continue
        edges = triangle_edges(triangles[row])
        distance = np.full(len(pixel), np.inf)
        for k in range(3):
            distance = np.minimum(distance, _distance(centres[pixel], edges[k::3]))
        np.logical_or.at(near, pixel, distance <= epsilon)
    return near


def edge_band_depth(reference: RenderResult, oracle: RenderResult,
                    classes: PixelClasses) -> dict[str, float]:
    """What bounds the edge band: over its pixels that both renders cover, at the triangle
    level, the largest relative difference between the oracle's depth and the depth of the
    triangle the oracle shows there as the reference's geometry gives it at the pixel centre
    (that triangle's screen plane, extended past its edge where the centre lies just outside).
    Another triangle may win a pixel of the band, but at that triangle's own depth.

    Returns ``depth.edge_band_pixels`` (the pixels measured) and ``depth.edge_band_max_rel``:
    0 where there is none, NaN at the instance level (no triangle to measure against).

    >>> from reference_impl.pipeline import render
    >>> from reference_impl.scene.examples import one_triangle
    >>> mine = render(one_triangle())
    >>> edge_band_depth(mine, mine, classify(mine, mine))
    {'depth.edge_band_pixels': 0, 'depth.edge_band_max_rel': 0.0}
    """
    if classes.level != "triangle" or reference.triangle_planes is None:
        return {"depth.edge_band_pixels": 0, "depth.edge_band_max_rel": float("nan")}
    rows, cols = np.nonzero(classes.edge_band & (reference.ids >= 0) & (oracle.ids >= 0))
    if not len(rows):
        return {"depth.edge_band_pixels": 0, "depth.edge_band_max_rel": 0.0}
    depth, _ = plane_depth(reference, primitive_keys(oracle, True)[rows, cols], rows, cols)
    seen = oracle.depth[rows, cols].astype(np.float64)
    error = np.abs(seen - depth) / np.abs(depth)
    return {"depth.edge_band_pixels": int(len(rows)),
            "depth.edge_band_max_rel": float(np.nanmax(error)) if np.isfinite(error).any()
            else float("nan")}


def plane_depth(reference: RenderResult, keys: np.ndarray, rows: np.ndarray, cols: np.ndarray):
    """The eye depth at each pixel centre (rows, cols) of the triangle ``keys`` names (the
    reference's screen triangle and its planes, the Z-buffer's perspective-correct formula,
    extended past the edges), and the smallest barycentric weight of the centre in it (>= 0:
    the centre is inside); of a triangle cut into several rows by clipping, the row the centre
    is most inside of. NaN (and -inf) where the reference rasterised no such triangle.

    >>> from reference_impl.pipeline import render
    >>> from reference_impl.scene.examples import one_triangle
    >>> mine = render(one_triangle())
    >>> depth, inside = plane_depth(mine, np.array([0, 0]), np.array([1, 0]), np.array([2, 0]))
    >>> depth.tolist(), bool(inside[0] >= 0), bool(inside[1] >= 0)
    ([5.0, 5.0], True, False)
    """
    pixel, row = _rows_of(reference, keys)
    corners = np.asarray(reference.triangles, np.float64)[row]
    planes = np.asarray(reference.triangle_planes, np.float64)[row]
    weights = _barycentric(np.stack([cols[pixel] + 0.5, rows[pixel] + 0.5], axis=1), corners)
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = (weights * planes[..., 1]).sum(axis=1) / (weights * planes[..., 0]).sum(axis=1)
    inside = np.where(np.isfinite(weights).all(axis=1), weights.min(axis=1), -np.inf)
    best = np.full(len(keys), -np.inf)
    np.maximum.at(best, pixel, inside)
    out = np.full(len(keys), np.nan)
    chosen = (inside == best[pixel]) & np.isfinite(inside)
    out[pixel[chosen]] = depth[chosen]
    return out, best


def _barycentric(points: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """(N, 3) barycentric weights of points (N, 2) in screen triangles (N, 3, 2); NaN for a
    triangle without area.

    >>> _barycentric(np.array([[1.0, 1.0]]), np.array([[[0, 0], [4, 0], [0, 4]]], float)).tolist()
    [[0.5, 0.25, 0.25]]
    """
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]

    def cross(u, v):
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    area = cross(b - a, c - a)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.stack([cross(b - points, c - points), cross(c - points, a - points),
                         cross(a - points, b - points)], axis=1) / area[:, None]


def _distance(points: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Distance from each point (N, 2) to its own segment (N, 2, 2), by the arithmetic of
    :func:`reference_impl.geometry.polygon.distance_to_segments` (the projection's parameter
    clamped to [0, 1]; a segment of no length is its point).

    >>> _distance(np.array([[0.0, 1.0], [3.0, 0.0]]), np.array([[[0, 0], [2, 0]]] * 2, float))
    array([1., 1.])
    """
    edge = edges[:, 1] - edges[:, 0]
    length2 = np.sum(edge * edge, axis=1)
    offset = points - edges[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.clip(np.sum(offset * edge, axis=1) / length2, 0, 1)
    t = np.where(length2 > 0, t, 0.0)
    away = offset - t[:, None] * edge
    return np.sqrt(np.sum(away * away, axis=1))


def _coplanar(reference: RenderResult, oracle: RenderResult, mine, theirs, rows, cols,
              tolerance: float):
    """Which of the pixels (rows, cols) are a depth tie by the geometry: the triangle the oracle
    shows covers the pixel centre in the reference's geometry (inside or on its edges), at the
    depth of the reference's triangle there within ``tolerance`` (relative), and the oracle's
    depth is that depth too. Two triangles cover the centre at one depth (coplanar, or crossing
    there): which one wins is the depth test's rounding or order. A triangle shown where it
    does not reach, or at another depth, is no tie."""
    both = (mine[rows, cols] >= 0) & (theirs[rows, cols] >= 0)
    at = np.flatnonzero(both)
    tie = np.zeros(len(rows), bool)
    if not len(at):
        return tie
    depth, inside = plane_depth(reference, theirs[rows[at], cols[at]], rows[at], cols[at])
    mine_depth = reference.depth[rows[at], cols[at]].astype(np.float64)
    seen = oracle.depth[rows[at], cols[at]].astype(np.float64)
    with np.errstate(invalid="ignore"):
        tie[at] = ((inside >= 0) & (np.abs(depth - mine_depth) <= tolerance * mine_depth)
                   & (np.abs(seen - depth) <= tolerance * np.abs(depth)))
    return tie
