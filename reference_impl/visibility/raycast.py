"""HSR-08: ray casting (Whitted), one ray per pixel, the nearest hit.

The course's image-space algorithm: for each pixel, cast the ray from the eye through the pixel's
centre, intersect it with every object and keep the nearest intersection. Each ray-triangle test
is Moller and Trumbore's (1997): solve ``o + t d = a + u (b - a) + v (c - a)`` by Cramer's rule,

    p = d x e2,  det = e1 . p,  u = (s . p) / det,  q = s x e1,  v = (d . q) / det,
    t = (u e1_k + v e2_k - s_k) / d_k,   with e1 = b - a, e2 = c - a, s = o - a,

a hit when ``u >= 0, v >= 0, u + v <= 1`` and ``t_min <= t <= t_max``. t is not the course's
third ratio ``(e2 . q) / det`` (the same number in exact arithmetic) but is read off the hit point
``a + u e1 + v e2`` on the axis k along which the ray moves fastest (the largest ``|d_k|``, never
0). Near grazing incidence (the ray almost in the triangle's plane, det tiny against
``|e1| |e2| |d|``) ``e2 . q`` cancels to below the rounding errors of its terms and the ratio lands
anywhere on the ray: for corners (5e-163, 0, 2), (0, 0, 1), (1, 1, 3) and the ray from
(0.5, 0.5, -1) along +z, det = 5e-163, ``e2 . q = -0.5 + 0.5 + 2.5e-163`` and t came out 0.5, or
0.0 summed in another order, where the triangle spans t = 2 to 4. The computed (u, v) (here 0 and
0.5, a's x lost in ``s = o - a``) still name a point of the triangle within rounding of the ray,
so the t read off it is a hit on the triangle (3.5), the one that the screen-space ray casting's
depth, interpolated from the same weights, gives.

``det = -d . (e1 x e2)`` is positive when the ray meets the counter-clockwise (front) side: back
faces are culled by ``det > 0`` (``cull='back'``), exit hits kept by ``det < 0``
(``cull='front'``). ``u, v`` are the hit's barycentric weights of corners b and c in the
triangle's own plane, so they need no perspective correction.

Two versions: :func:`nearest_hits_simple` follows the course (ray after ray, triangle after
triangle); :func:`nearest_hits` tests many rays at once, against a bounding volume hierarchy
(:func:`build_bvh`) so that a ray meets only the triangles whose boxes it crosses. They give the
same hits (tested). A tie in t goes to the lowest triangle index, as the Z-buffer's first-drawn.

Two uses:

- :func:`raycast` has the Z-buffer's signature (``pipeline.render(scene, rasterize=raycast)``):
  it casts the pixel rays in screen space, where every ray through the eye is the line ``x =
  c + 0.5, y = r + 0.5``. With the third coordinate ``q = d/w - 1/w`` (affine in screen space,
  increasing with eye depth d for w = d and for w = 1, the pipeline's two kinds of projection:
  perspective, and parallel), each clipped triangle stays a plane triangle and the nearest hit
  is the smallest q: the pipeline's culling, clipping and shading are kept, only visibility
  changes. (For another w, q's order could differ from depth's.) These rays are parallel and
  one a pixel, so their acceleration structure is the pixel grid itself
  (:func:`grid_candidates`: each triangle binned into the cells its screen box spans), which
  gives the candidates that the BVH's leaves would give them without the descent (measured on
  the icosphere at 512x512: 1.1 s for the whole render, against 10 s through the BVH).
- :func:`camera_rays` + :func:`nearest_hits` cast rays in world space from the eye (the near
  plane for a parallel projection) through any film positions: supersampling, thickness.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array
from reference_impl.visibility.buffers import show
from reference_impl.visibility.stage import DepthBuffers, fragment_stage
from reference_impl.visibility.zbuffer import empty_buffers

CULL_MODES = ("back", "front", "none")
LEAF_SIZE = 4                 # triangles per BVH leaf (measured on the icosphere: 4 is fastest)
RAYS_PER_CHUNK = 1 << 15      # rays traced together (bounds the candidate pairs in memory)
# (pixel, triangle) pairs tested together by the screen-space ray casting (bounds the memory of
# one batch, about 25 float64 columns). Measured on the icosphere at 512x512 (the whole render):
# 1.06 s and a 147 MB process with 2**18, 1.2 s with 2**17, 2**19 and 2**20.
PAIRS_PER_BATCH = 1 << 18


@dataclass
class Hits:
    """The nearest accepted hit of each ray."""
    t: np.ndarray              # (N,) ray parameter, inf for a miss
    triangle: np.ndarray       # (N,) index of the triangle hit, -1 for a miss
    uv: np.ndarray             # (N, 2) barycentric weights of corners 1 and 2 (0 for a miss)

    @property
    def weights(self) -> np.ndarray:
        """(N, 3) barycentric weights of the three corners."""
        return np.concatenate([1.0 - self.uv.sum(axis=1, keepdims=True), self.uv], axis=1)


@dataclass
class BVH:
    """A complete binary tree over triangles sorted along a Morton curve.

    Level k holds ``2**k`` boxes (``lo``, ``hi``, (2**k, 3)); the children of node i are 2i and
    2i + 1 on the next level; leaf j holds triangles ``leaves[j]`` (-1 pads). An empty box is
    nan, which every comparison of the slab test rejects.
    """
    lo: list
    hi: list
    leaves: np.ndarray         # (2**depth, LEAF_SIZE) triangle indices, -1 for none


def moller_trumbore(origin, direction, a, b, c, t_min=0.0, t_max=np.inf, cull="back"):
    """One ray against one triangle: ``(t, u, v)`` of the hit, or None.

    The course's test, transcribed (its vectorised form, for many pairs at once, is
    ``_moller_trumbore_many``: the same numbers, bit for bit). t is read off the hit point
    ``a + u e1 + v e2`` on the ray's main axis (the module docstring says why).

    Parameters
    ----------
    origin, direction : (3,) array_like
        The ray ``o + t d``.
    a, b, c : (3,) array_like
        The corners, counter-clockwise on the front side.
    t_min, t_max : float
        The accepted range of t, bounds included.
    cull : {'back', 'front', 'none'}
        Which side's hits are refused.

    Returns
    -------
    tuple of float or None
        ``(t, u, v)``: the ray parameter and the barycentric weights of corners b and c.

    Examples
    --------
    >>> moller_trumbore([0.25, 0.25, 5], [0, 0, -1], [0, 0, 0], [1, 0, 0], [0, 1, 0])
    (5.0, 0.25, 0.25)
    >>> moller_trumbore([0.25, 0.25, -5], [0, 0, 1], [0, 0, 0], [1, 0, 0], [0, 1, 0]) is None
    True
    """
    o, d, a, b, c = (np.asarray(x, np.float64) for x in (origin, direction, a, b, c))
    e1, e2 = b - a, c - a
    p = np.cross(d, e2)
    det = float(_dot(e1, p))
    if (cull == "back" and det <= 0) or (cull == "front" and det >= 0) or det == 0:
        return None                     # culled, or the ray is parallel to the plane
    s = o - a
    u = float(_dot(s, p)) / det
    if u < 0 or u > 1:
        return None
    q = np.cross(s, e1)
    v = float(_dot(d, q)) / det
    if v < 0 or u + v > 1:
        return None
    # Not (e2 . q) / det, which cancels to noise near grazing incidence: where the hit point
    # a + u e1 + v e2 is along the axis the ray moves fastest on.
    k = int(np.argmax(np.abs(d)))
    t = (u * float(e1[k]) + v * float(e2[k]) - float(s[k])) / float(d[k])
    if t < t_min or t > t_max:
        return None
    return t, u, v


def nearest_hits_simple(origins, directions, triangles, t_min=0.0, t_max=np.inf,
                        cull="back") -> Hits:
    """The course's ray casting: for each ray, every triangle, the nearest hit kept.

    Examples
    --------
    >>> tri = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, -1], [2, 0, -1], [0, 2, -1]]])
    >>> hits = nearest_hits_simple([[0.2, 0.2, 5], [0.9, 0.9, 5]], [[0, 0, -1]] * 2, tri)
    >>> hits.t.tolist(), hits.triangle.tolist()
    ([5.0, 6.0], [0, 1])
    """
    origins, directions, triangles, t_min, t_max = _check(origins, directions, triangles,
                                                          t_min, t_max, cull)
    n = len(origins)
    hits = Hits(np.full(n, np.inf), np.full(n, -1, np.int64), np.zeros((n, 2)))
    for i in range(n):
        for k, (a, b, c) in enumerate(triangles):
            found = moller_trumbore(origins[i], directions[i], a, b, c, t_min[i], t_max[i], cull)
            if found is not None and found[0] < hits.t[i]:     # strict: the first wins a tie
                hits.t[i], hits.triangle[i], hits.uv[i] = found[0], k, found[1:]
    return hits


def build_bvh(triangles, leaf_size: int = LEAF_SIZE) -> BVH:
    """A BVH over (T, 3, 3) triangles: sort by the Morton code of their centroids, cut the
    sorted list into leaves of ``leaf_size``, and pair neighbours level by level up to the root.

    Examples
    --------
    >>> tri = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[5, 5, 5], [6, 5, 5], [5, 6, 5]]])
    >>> bvh = build_bvh(tri, leaf_size=1)
    >>> len(bvh.lo), bvh.lo[0].tolist(), bvh.hi[0].tolist()
    (2, [[0.0, 0.0, 0.0]], [[6.0, 6.0, 5.0]])
    """
    triangles = np.asarray(triangles, np.float64)
    count = len(triangles)
    order = np.argsort(_morton(triangles.mean(axis=1)), kind="stable") if count else \
        np.zeros(0, np.int64)
    n_leaves = max(1, -(-count // leaf_size))
    depth = int(np.ceil(np.log2(n_leaves)))
    leaves: np.ndarray = np.full((1 << depth) * leaf_size, -1, np.int64)
    leaves[:count] = order
    leaves = leaves.reshape(1 << depth, leaf_size)
    # Index -1 picks the padding row: +inf corners for the minimum, -inf for the maximum.
    lo = np.concatenate([triangles, np.full((1, 3, 3), np.inf)])[leaves].min(axis=(1, 2))
    hi = np.concatenate([triangles, np.full((1, 3, 3), -np.inf)])[leaves].max(axis=(1, 2))
    empty = leaves[:, 0] < 0
    lo[empty], hi[empty] = np.nan, np.nan
    lo, hi = [lo], [hi]
    while len(lo[0]) > 1:       # fmin, fmax: an empty child (nan) leaves its sibling's box
        lo.insert(0, np.fmin(lo[0][0::2], lo[0][1::2]))
        hi.insert(0, np.fmax(hi[0][0::2], hi[0][1::2]))
    return BVH(lo, hi, leaves)


def nearest_hits(origins, directions, triangles, t_min=0.0, t_max=np.inf, cull="back",
                 bvh: BVH | None = None) -> Hits:
    """Vectorised ray casting: same inputs and result as :func:`nearest_hits_simple`.

    The (ray, node) pairs whose box the ray crosses within [t_min, t_max] go down the tree one
    level at a time; at the leaves each (ray, triangle) pair is a Moller-Trumbore test, and the
    nearest hit of each ray wins (lowest triangle index on a tie).

    Examples
    --------
    >>> tri = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, -1], [2, 0, -1], [0, 2, -1]]])
    >>> nearest_hits([[0.2, 0.2, 5], [0.9, 0.9, 5]], [[0, 0, -1]] * 2, tri).triangle.tolist()
    [0, 1]
    """
    origins, directions, triangles, t_min, t_max = _check(origins, directions, triangles,
                                                          t_min, t_max, cull)
    n = len(origins)
    hits = Hits(np.full(n, np.inf), np.full(n, -1, np.int64), np.zeros((n, 2)))
    if not len(triangles) or not n:
        return hits
    bvh = bvh or build_bvh(triangles)
    for start in range(0, n, RAYS_PER_CHUNK):
        rays = slice(start, start + RAYS_PER_CHUNK)
        t, tri, uv = _chunk_hits(bvh, triangles, origins[rays], directions[rays], t_min[rays],
                                 t_max[rays], cull)
        hits.t[rays], hits.triangle[rays], hits.uv[rays] = t, tri, uv
    return hits


def _chunk_hits(bvh: BVH, triangles, origins, directions, t_min, t_max, cull):
    n = len(origins)
    parallel = directions == 0
    inv = 1.0 / np.where(parallel, 1.0, directions)
    ray: np.ndarray = np.arange(n)
    node: np.ndarray = np.zeros(n, np.int64)
    for level, (lo, hi) in enumerate(zip(bvh.lo, bvh.hi)):
        if level:
            ray, node = np.repeat(ray, 2), (2 * node[:, None] + [0, 1]).ravel()
        box_lo, box_hi, start = lo[node], hi[node], origins[ray]
        with np.errstate(over="ignore", invalid="ignore"):
            t1, t2 = (box_lo - start) * inv[ray], (box_hi - start) * inv[ray]
        # A ray parallel to a slab is inside it for every t or for none, boundary included (a
        # product by 1/0 would make a ray on the boundary inside for t <= 0 only, and miss).
        inside = (box_lo <= start) & (start <= box_hi)
        t1 = np.where(parallel[ray], np.where(inside, -np.inf, np.inf), t1)
        t2 = np.where(parallel[ray], np.inf, t2)
        near = np.minimum(t1, t2).max(axis=1)
        far = np.maximum(t1, t2).min(axis=1)
        keep = (near <= far) & (far >= t_min[ray]) & (near <= t_max[ray])
        ray, node = ray[keep], node[keep]
    width = bvh.leaves.shape[1]
    ray, tri = np.repeat(ray, width), bvh.leaves[node].ravel()
    ray, tri = ray[tri >= 0], tri[tri >= 0]
    t, u, v, ok = _moller_trumbore_many(origins[ray], directions[ray], triangles[tri],
                                        t_min[ray], t_max[ray], cull)
    ray, tri, t, u, v = ray[ok], tri[ok], t[ok], u[ok], v[ok]
    best_t, best_tri, best_uv = np.full(n, np.inf), np.full(n, -1, np.int64), np.zeros((n, 2))
    first = _nearest_per_ray(ray, t, tri)
    best_t[ray[first]], best_tri[ray[first]] = t[first], tri[first]
    best_uv[ray[first]] = np.stack([u[first], v[first]], axis=1)
    return best_t, best_tri, best_uv


def _moller_trumbore_many(o, d, corners, t_min, t_max, cull):
    """Moller-Trumbore for N (ray, triangle) pairs at once: t, u, v and which are hits.

    :func:`moller_trumbore`'s operations in its order, so the same numbers bit for bit (t, u, v
    are meaningless where ``ok`` is False).
    """
    a = corners[:, 0]
    e1, e2 = corners[:, 1] - a, corners[:, 2] - a
    p = np.cross(d, e2)
    det = _dot(e1, p)
    ok = det > 0 if cull == "back" else det < 0 if cull == "front" else det != 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        s = o - a
        u = _dot(s, p) / det
        q = np.cross(s, e1)
        v = _dot(d, q) / det
        # t read off the hit point a + u e1 + v e2 on the ray's main axis (see moller_trumbore):
        # the first largest |d_k|, as moller_trumbore's np.argmax. Two comparisons and np.where:
        # measured at 2**18 pairs, 8 ms where argmax over the axis of 3 and a gather take 14.
        ax, ay, az = np.abs(d[:, 0]), np.abs(d[:, 1]), np.abs(d[:, 2])
        on_x, on_y = (ax >= ay) & (ax >= az), ay >= az
        e1_k, e2_k, s_k, d_k = (np.where(on_x, x[:, 0], np.where(on_y, x[:, 1], x[:, 2]))
                                for x in (e1, e2, s, d))
        t = (u * e1_k + v * e2_k - s_k) / d_k
        # Inside: where det is 0 or tiny (no hit), u + v may be inf - inf.
        ok &= (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= t_min) & (t <= t_max)
    return t, u, v, ok


def _dot(x, y):
    """``x . y`` over the last axis, its three products summed left to right: the same rounding
    for one vector as for (N, 3) rows (``@`` and ``einsum`` sum in orders of their own, which
    made the two forms of Moller-Trumbore differ)."""
    return x[..., 0] * y[..., 0] + x[..., 1] * y[..., 1] + x[..., 2] * y[..., 2]


def _morton(points: np.ndarray) -> np.ndarray:
    """30-bit Morton codes (10 bits an axis) of points in the cube around their bounding box.

    One scale for the three axes: normalising each axis to its own extent would give a thin
    axis (screen-space depth) as many bits as the others and scatter neighbours along the curve.
    """
    lo = points.min(axis=0)
    extent = float((points.max(axis=0) - lo).max())
    cells = ((points - lo) / (extent if extent > 0 else 1.0) * 1023).astype(np.int64)
    code = np.zeros(len(points), np.int64)
    for bit in range(10):
        for axis in range(3):
            code |= ((cells[:, axis] >> bit) & 1) << (3 * bit + (2 - axis))
    return code


def _check(origins, directions, triangles, t_min, t_max, cull):
    if cull not in CULL_MODES:
        raise InvalidInputError(f"cull: expected one of {CULL_MODES}, got {cull!r}")
    origins = finite_array(origins, "origins", shape=(None, 3))
    directions = finite_array(directions, "directions", shape=(len(origins), 3))
    triangles = finite_array(triangles, "triangles", shape=(None, 3, 3))
    t_min = np.broadcast_to(finite_array(t_min, "t_min"), (len(origins),))
    t_max = np.broadcast_to(np.asarray(t_max, np.float64), (len(origins),))
    if np.any(np.isnan(t_max)):
        raise InvalidInputError("t_max: expected numbers or inf, got nan")
    return origins, directions, triangles, t_min, t_max


@fragment_stage
def raycast(screen, inv_w, depth_over_w, width: int, height: int, mask=None,
            bounds=None) -> DepthBuffers:
    """HSR-08 in the Z-buffer's place: one ray per pixel centre, the nearest hit.

    Same inputs and result as ``zbuffer.zbuffer`` (see the module docstring for the screen-space
    rays), ``mask`` included (CLIP-06: no ray is cast where it is unset); ``bounds`` is not
    read (a ray a pixel needs no pixel box). A pixel centre exactly
    on an edge is inside both triangles that share it (the test is inclusive, where the
    Z-buffer's top-left rule gives it to one).

    Examples
    --------
    >>> screen = np.array([[[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]])
    >>> buffers = raycast(screen, np.ones((1, 3)), np.full((1, 3), 2.0), 4, 4)
    >>> (buffers.triangle[:2, :2] == 0).all(), buffers.depth[0, 0]
    (np.True_, np.float64(2.0))
    """
    screen = finite_array(screen, "screen", shape=(None, 3, 2))
    inv_w = finite_array(inv_w, "inv_w", shape=(len(screen), 3))
    depth_over_w = finite_array(depth_over_w, "depth_over_w", shape=(len(screen), 3))
    q = depth_over_w - inv_w
    triangles = np.concatenate([screen, q[..., None]], axis=2)
    start = (q.min() - 1.0) if len(q) else 0.0
    best_t, best_tri = np.full(width * height, np.inf), np.full(width * height, -1, np.int64)
    best_uv = np.zeros((width * height, 2))
    for pixel, tri in grid_candidates(screen, width, height, mask, PAIRS_PER_BATCH):
        origins = np.stack([pixel % width + 0.5, pixel // width + 0.5,
                            np.full(len(pixel), start)], axis=1)
        directions = np.broadcast_to([0.0, 0.0, 1.0], origins.shape)
        # The pipeline has culled back faces (HSR-01) and clipped to the view volume already; in
        # screen space (y down) a triangle's winding says nothing more, so no culling here.
        t, u, v, ok = _moller_trumbore_many(origins, directions, triangles[tri], 0.0, np.inf,
                                            "none")
        pixel, tri, t, u, v = pixel[ok], tri[ok], t[ok], u[ok], v[ok]
        first = _nearest_per_ray(pixel, t, tri)
        # Batches come in triangle order: an earlier batch keeps a tie (strict <).
        better = t[first] < best_t[pixel[first]]
        won, where = first[better], pixel[first[better]]
        best_t[where], best_tri[where] = t[won], tri[won]
        best_uv[where] = np.stack([u[won], v[won]], axis=1)
    buffers = empty_buffers(width, height)
    hit = np.flatnonzero(best_tri >= 0)
    lam = np.concatenate([1.0 - best_uv[hit].sum(axis=1, keepdims=True), best_uv[hit]], axis=1)
    show(buffers, *np.divmod(hit, width), best_tri[hit], lam, inv_w, depth_over_w)
    return buffers


def grid_candidates(screen, width: int, height: int, mask=None,
                    pairs_per_batch: int = 1 << 18):
    """Yield (pixel index, triangle index) pairs: the screen-space rays' acceleration structure.

    Every screen-space ray is the line through a pixel centre along the depth axis, so the
    pixel grid is a uniform grid of cells one ray wide: a ray can meet only the triangles whose
    bounding box contains its centre (the BVH's leaf boxes would say the same of these rays,
    after a descent from the root that parallel rays through a grid do not need). Each triangle
    is binned into the cells its box spans, bounds inclusive as the intersection test is;
    batches of whole triangles, in index order, of about ``pairs_per_batch`` pairs.

    >>> screen = np.array([[[0.2, 0.2], [1.8, 0.2], [0.2, 1.8]]])
    >>> [p.tolist() for p in next(grid_candidates(screen, 3, 3))]
    [[0, 1, 3, 4], [0, 0, 0, 0]]
    """
    lo, hi = screen.min(axis=1), screen.max(axis=1)
    c0 = np.clip(np.ceil(lo[:, 0] - 0.5), 0, width).astype(np.int64)
    c1 = np.clip(np.floor(hi[:, 0] - 0.5) + 1, 0, width).astype(np.int64)
    r0 = np.clip(np.ceil(lo[:, 1] - 0.5), 0, height).astype(np.int64)
    r1 = np.clip(np.floor(hi[:, 1] - 0.5) + 1, 0, height).astype(np.int64)
    box_w, box_h = np.maximum(c1 - c0, 0), np.maximum(r1 - r0, 0)
    counts = box_w * box_h
    ends = np.cumsum(counts)
    first = 0
    while first < len(screen):
        # Whole triangles up to about pairs_per_batch pairs (at least one triangle).
        last = max(first + 1, int(np.searchsorted(ends, (ends[first] - counts[first])
                                                  + pairs_per_batch, side="right")))
        tris = np.arange(first, last)
        n = counts[tris]
        tri = np.repeat(tris, n)
        local = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
        col = c0[tri] + local % np.maximum(box_w[tri], 1)
        row = r0[tri] + local // np.maximum(box_w[tri], 1)
        pixel = row * width + col
        if mask is not None:             # CLIP-06: no ray where the mask is unset
            keep = np.asarray(mask, bool).reshape(-1)[pixel]
            pixel, tri = pixel[keep], tri[keep]
        if len(pixel):
            yield pixel, tri
        first = last


def _nearest_per_ray(ray, t, tri) -> np.ndarray:
    """Indices of each ray's nearest hit among hits (ray, t, tri): the lowest triangle on a tie."""
    order = np.lexsort((tri, t, ray))                 # by ray, then t, then triangle index
    return order[np.r_[True, ray[order][1:] != ray[order][:-1]]] if len(order) else order


def camera_rays(camera_from_world, ndc_from_camera, positions, width: int, height: int):
    """World-space rays through film positions (N, 2) (pixels, x right, y down): origins on the
    near plane, unit directions, and the ray parameter at the far plane.

    The ray through a film point joins its unprojections at NDC z = -1 (near) and +1 (far): for
    a perspective camera it passes through the eye, for a parallel one it is a projector.

    Examples
    --------
    >>> from reference_impl.camera import projection, viewing
    >>> view = viewing.look_at([0, 0, 5], [0, 0, 0])
    >>> o, d, far = camera_rays(view, projection.orthographic(1, 1, 1, 10), [[1, 1]], 2, 2)
    >>> o.round(12).tolist(), d.tolist(), float(far[0])
    ([[0.0, 0.0, 4.0]], [[0.0, 0.0, -1.0]], 9.0)
    """
    positions = finite_array(positions, "positions", shape=(None, 2))
    world_from_ndc = np.linalg.inv(ndc_from_camera @ camera_from_world)
    x = 2.0 * positions[:, 0] / width - 1.0
    y = 1.0 - 2.0 * positions[:, 1] / height
    ends = []
    for z in (-1.0, 1.0):
        h = np.stack([x, y, np.full_like(x, z), np.ones_like(x)], axis=1) @ world_from_ndc.T
        ends.append(h[:, :3] / h[:, 3:])
    span = ends[1] - ends[0]
    length = np.linalg.norm(span, axis=1)
    return ends[0], span / length[:, None], length


def entry_exit(origins, directions, triangles, t_min=0.0, t_max=np.inf, bvh: BVH | None = None):
    """Where each ray enters a closed object (its nearest front face) and leaves it (the next
    back face beyond the entry): ray parameters, inf where there is none. Their difference is
    the thickness crossed (the halo, LIGHT-08).

    Examples
    --------
    >>> from reference_impl.scene.primitives import cube
    >>> vertices, faces = cube(2.0)
    >>> t_in, t_out = entry_exit([[0.1, 0.2, 5]], [[0, 0, -1]], vertices[faces])
    >>> t_in.tolist(), t_out.tolist()
    ([4.0], [6.0])
    """
    triangles = finite_array(triangles, "triangles", shape=(None, 3, 3))
    bvh = bvh or build_bvh(triangles)
    entry = nearest_hits(origins, directions, triangles, t_min, t_max, "back", bvh)
    leaving = nearest_hits(origins, directions, triangles, np.where(np.isfinite(entry.t),
                                                                    entry.t, 0.0),
                           np.where(np.isfinite(entry.t), t_max, -1.0), "front", bvh)
    return entry.t, leaving.t
