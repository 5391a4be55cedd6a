"""Measurements of the reference against Mitsuba 3, ready for cases (conformance/cases/).

Each function takes the Mitsuba adapter and a scene and returns a flat dict of named numbers
(and, for the statistical ones, a :class:`conformance.judging.stats.WelchResult`). The reference
side uses only the reference: its ray casting (HSR-08) at the same pixel centres, its camera, its
lighting functions.

- :func:`lambert` (LIGHT-04, -07 Fd, -08 sum, -03 as a constant emitter): Mitsuba's ``direct``
  integrator against the course's model (``lighting.illumination_terms``, with the lights'
  own attenuation: Mitsuba's point light is Fd = 1 / d^2) at each pixel's own surface point,
  relative error over the pixels away from edges (both renders see the same instance in the
  whole 3x3 neighbourhood).
- :func:`area_light` (LIGHT-01 extended): Welch per pixel, Sidak-corrected.
- :func:`halo` (LIGHT-08): thickness from entry and exit hits, and the halo colour.
- :func:`antialiasing` (AA-01 with AA-02 jitter): the reference's supersampled render against
  Mitsuba's many-sample box-filtered render, Welch per pixel.
- :func:`line_coverage` (AA-04): a width-1 band seen face on by an orthographic camera, the
  reference's exact area coverage (``line_aa_area``) against Mitsuba's box-filtered render.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from conformance.judging.stats import WelchResult, sample_moments, welch_test
from reference_impl.pipeline import camera_matrices
from reference_impl.raster.antialias import jittered_pattern
from reference_impl.scene.graph import instances
from reference_impl.scene.model import Scene
from reference_impl.shading import extended
from reference_impl.shading.lighting import illumination_terms
from reference_impl.visibility.raycast import build_bvh, camera_rays, entry_exit, nearest_hits

# Mitsuba computes in float32: one rounding of a value is 6e-8 relative, and a hit point found
# in float32 moves a point light's 1/d^2 and cos(theta) by about 1e-6 (measured 2e-6 at most
# on the scenes below). 1e-3 is the bound; a 1 % error in the intensity fails it tenfold.
LAMBERT_MAX_REL = 1e-3
ALPHA = 0.01


@dataclasses.dataclass
class ReferenceHits:
    points: np.ndarray      # (N, 3) world
    normals: np.ndarray     # (N, 3) unit face normals
    ids: np.ndarray         # (N,) instance id, -1 background
    directions: np.ndarray  # (N, 3)
    t: np.ndarray           # (N,) from the ray origin (the near plane)
    origins: np.ndarray


def world_geometry(scene: Scene):
    """All triangles in world space, their unit normals and instance ids (the reference's)."""
    per_instance, ids = [], []
    for instance in instances(scene):
        mesh = scene.meshes[instance.mesh]
        h = np.c_[mesh.vertices, np.ones(len(mesh.vertices))] @ instance.world_from_object.T
        per_instance.append((h[:, :3] / h[:, 3:])[mesh.faces])
        ids.append(np.full(len(mesh.faces), instance.id))
    corners = np.concatenate(per_instance) if per_instance else np.zeros((0, 3, 3))
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    keep = length[:, 0] > 0
    return corners[keep], normals[keep] / length[keep], np.concatenate(ids)[keep]


def reference_hits(scene: Scene, positions: np.ndarray, hits_of=nearest_hits) -> ReferenceHits:
    """The reference's ray casting (HSR-08) through film positions (N, 2), back faces culled;
    ``hits_of`` is the reference's search for the nearest hits, the BVH's by default
    (``nearest_hits_simple``, every ray against every triangle, is the course's form)."""
    camera_from_world, ndc_from_camera = camera_matrices(scene.camera, scene.width, scene.height)
    origins, directions, far = camera_rays(camera_from_world, ndc_from_camera, positions,
                                           scene.width, scene.height)
    corners, normals, ids = world_geometry(scene)
    hits = hits_of(origins, directions, corners, 0.0, far, "back")
    hit = hits.triangle >= 0
    tri = np.where(hit, hits.triangle, 0)
    points = origins + np.where(hit, hits.t, 0.0)[:, None] * directions
    return ReferenceHits(points, np.where(hit[:, None], normals[tri], 0.0),
                         np.where(hit, ids[tri], -1), directions, hits.t, origins)


def pixel_centres(width: int, height: int) -> np.ndarray:
    rows, cols = np.mgrid[0:height, 0:width]
    return np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5], axis=1).astype(np.float64)


def away_from_edges(ref_ids: np.ndarray, oracle_ids: np.ndarray) -> np.ndarray:
    """Pixels covered by the same instance in both, with the same id in all 8 neighbours."""
    same = (ref_ids == oracle_ids) & (ref_ids >= 0)
    padded = np.pad(ref_ids, 1, constant_values=-2)
    h, w = ref_ids.shape
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            same &= padded[1 + dr:1 + dr + h, 1 + dc:1 + dc + w] == ref_ids
    return same


def reference_lighting(scene: Scene, hits: ReferenceHits) -> np.ndarray:
    """The course's model (``lighting.illumination_terms``, the pipeline's: Fd = 1 / (k0 + k1 d
    + k2 d^2) from each light's attenuation) at each hit with its facet normal, unclipped (N, 3)."""
    colour = np.zeros((len(hits.ids), 3))
    material_of = {i.id: scene.materials[i.material] for i in instances(scene)}
    for index, material in material_of.items():
        mine = hits.ids == index
        if mine.any():
            reflected, added = illumination_terms(hits.points[mine], hits.normals[mine],
                                                  -hits.directions[mine], material, scene.lights)
            colour[mine] = reflected + added
    return colour


def lambert(oracle, scene: Scene, images: dict | None = None) -> dict[str, float]:
    """Mitsuba's direct lighting against the course's model, per pixel away from edges.
    ``images``: a dict to receive the two renders and the relative error map."""
    h, w = scene.height, scene.width
    hits = reference_hits(scene, pixel_centres(w, h))
    expected = reference_lighting(scene, hits).reshape(h, w, 3)
    mitsuba = oracle.render_direct(scene)
    mitsuba_ids = oracle.trace(scene, pixel_centres(w, h)).ids.reshape(h, w)
    mask = away_from_edges(hits.ids.reshape(h, w), mitsuba_ids)
    error = np.abs(mitsuba[mask] - expected[mask]) / np.maximum(np.abs(expected[mask]), 1e-3)
    if images is not None:
        relative = np.zeros((h, w))
        relative[mask] = error.max(axis=1)
        images.update({"reference": np.clip(expected, 0, 1), "mitsuba": np.clip(mitsuba, 0, 1),
                       "compared": mask, "relative_error_x1000": np.clip(relative * 1e3, 0, 1)})
    if not mask.any():
        return {"lambert.pixels": 0, "lambert.max_rel": float("nan"),
                "lambert.mean_rel": float("nan"), "lambert.max_abs": float("nan")}
    return {"lambert.pixels": int(mask.sum()), "lambert.max_rel": float(error.max()),
            "lambert.mean_rel": float(error.mean()),
            "lambert.max_abs": float(np.abs(mitsuba[mask] - expected[mask]).max())}


def area_light(oracle, scene: Scene, light: extended.AreaLight, samples: int = 1024,
               seed: int = 0, oracle_light: extended.AreaLight | None = None
               ) -> tuple[dict[str, float], WelchResult]:
    """The reference's sampled extended source against Mitsuba's ``area`` emitter (Welch).
    ``oracle_light``: a different light for Mitsuba (to show that a wrong one fails)."""
    mitsuba_light = oracle_light or light
    from oracles.mitsuba_oracle import area_emitter
    h, w = scene.height, scene.width
    hits = reference_hits(scene, pixel_centres(w, h))
    material_of = {i.id: scene.materials[i.material] for i in instances(scene)}
    ref = np.zeros((h * w, samples, 3))
    for index, material in material_of.items():
        mine = hits.ids == index
        ref[mine] = extended.area_light_samples(hits.points[mine], hits.normals[mine], material,
                                                light, samples, seed)
    emitter = area_emitter(oracle._import(), mitsuba_light.corner, mitsuba_light.edge_u,
                           mitsuba_light.edge_v, mitsuba_light.color, mitsuba_light.intensity)
    values, ids = oracle.direct_samples(scene, emitter[0], samples, seed + 1)
    mask = away_from_edges(hits.ids.reshape(h, w), ids.reshape(h, w)).reshape(-1)
    ma, va, na = sample_moments(values, axis=1)
    mb, vb, nb = sample_moments(ref, axis=1)
    result = welch_test(ma, va, na, mb, vb, nb, ALPHA, np.repeat(mask[:, None], 3, axis=1))
    rel = np.abs(ma[mask] - mb[mask]) / np.maximum(mb[mask], 1e-6)
    return {"area.pixels": int(mask.sum()), "area.mean_rel": float(rel.mean()),
            "area.max_rel": float(rel.max()), **result.summary()}, result


def halo(oracle, scene: Scene, density: float, colour, background) -> dict[str, float]:
    """Thickness crossed at each pixel centre, reference ray casting against Mitsuba's entry and
    exit hits, and the halo colours made from each."""
    h, w = scene.height, scene.width
    camera_from_world, ndc_from_camera = camera_matrices(scene.camera, w, h)
    origins, directions, far = camera_rays(camera_from_world, ndc_from_camera,
                                           pixel_centres(w, h), w, h)
    corners, _, _ = world_geometry(scene)
    t_in, t_out = entry_exit(origins, directions, corners, 0.0, far, build_bvh(corners))
    m_in, m_out = oracle.thickness(scene, pixel_centres(w, h))
    ref_thick, mit_thick = np.zeros(len(t_in)), np.zeros(len(m_in))
    # A ray that misses has inf at both ends (inf - inf warns): only hits are subtracted.
    hit, mit_hit = np.isfinite(t_out), np.isfinite(m_out)
    ref_thick[hit] = t_out[hit] - t_in[hit]
    mit_thick[mit_hit] = m_out[mit_hit] - m_in[mit_hit]
    both = np.isfinite(t_out) & np.isfinite(m_out)
    size = float(np.ptp(corners.reshape(-1, 3), axis=0).max())
    # A negative thickness (an exit before the entry) is counted, and its colour not asked for.
    ref_colour = extended.halo(np.maximum(ref_thick, 0.0), colour, background, density)
    mit_colour = extended.halo(np.maximum(mit_thick, 0.0), colour, background, density)
    return {"halo.pixels": int(both.sum()),
            "halo.negative_thickness": int((ref_thick < 0).sum() + (mit_thick < 0).sum()),
            "halo.coverage_mismatch": int((np.isfinite(t_out) != np.isfinite(m_out)).sum()),
            "halo.thickness_max_abs_over_size": float(np.abs(ref_thick - mit_thick)[both].max()
                                                      / size),
            "halo.colour_max_abs": float(np.abs(ref_colour - mit_colour)[both].max())}


def antialiasing(oracle, scene: Scene, samples: int = 64, spp: int = 256, renders: int = 8,
                 seed: int = 0) -> tuple[dict[str, float], WelchResult]:
    """AA-01: the reference's supersampled render (``samples`` jittered rays a pixel, AA-02,
    cast by HSR-08, box filter) against Mitsuba's (``renders`` images of ``spp`` samples),
    per-pixel Welch on the base colour (background 0)."""
    h, w = scene.height, scene.width
    pattern = jittered_pattern((h, w), samples, seed)
    hits = reference_hits(scene, np.stack([pattern.x, pattern.y], axis=1))
    base = {i.id: scene.materials[i.material].color for i in instances(scene)}
    colours = np.zeros((len(hits.ids), 3))
    for index, colour in base.items():
        colours[hits.ids == index] = colour
    order = np.lexsort((pattern.cc, pattern.rr))     # pixel by pixel, row-major
    values = colours[order].reshape(h, w, samples, 3)
    mb, vb, nb = sample_moments(values, axis=2)
    images = oracle.albedo_renders(scene, spp, renders)
    ma, va, na = sample_moments(images, axis=0)
    result = welch_test(ma, va, na, mb, vb, nb, ALPHA)
    edge = (vb > 0).any(axis=2) | (va > 0).any(axis=2)
    return {"aa.pixels": h * w, "aa.edge_pixels": int(edge.sum()),
            "aa.max_abs": float(np.abs(ma - mb).max()), **result.summary()}, result


def screen_points(scene: Scene, points) -> np.ndarray:
    """World points (N, 3) to film positions (N, 2) in pixels (x right, y down), through the
    reference's camera (the inverse of ``camera_rays``)."""
    camera_from_world, ndc_from_camera = camera_matrices(scene.camera, scene.width, scene.height)
    h = np.c_[np.asarray(points, np.float64), np.ones(len(points))] @ \
        (ndc_from_camera @ camera_from_world).T
    ndc = h[:, :3] / h[:, 3:]
    return np.stack([(ndc[:, 0] + 1) / 2 * scene.width, (1 - ndc[:, 1]) / 2 * scene.height], 1)


def band_of(scene: Scene) -> tuple[np.ndarray, np.ndarray, float]:
    """The segment and width of the scene's one quad seen as a band (AA-04): the quad's four
    corners projected, the midpoints of its two short edges, and their mean length."""
    (mesh,) = scene.meshes.values()
    (instance,) = instances(scene)
    corners = np.c_[mesh.vertices, np.ones(len(mesh.vertices))] @ instance.world_from_object.T
    quad = screen_points(scene, corners[:, :3] / corners[:, 3:])
    if len(quad) != 4:
        raise ValueError("the band scene needs one quad (four vertices)")
    edges = [(quad[k], quad[(k + 1) % 4]) for k in range(4)]
    lengths = [float(np.linalg.norm(b - a)) for a, b in edges]
    short = sorted(range(4), key=lambda k: lengths[k])[:2]
    ends = [(edges[k][0] + edges[k][1]) / 2 for k in sorted(short)]
    return ends[0], ends[1], float(np.mean([lengths[k] for k in short]))


def line_coverage(oracle, scene: Scene, spp: int = 1024, renders: int = 8
                  ) -> tuple[dict[str, float], WelchResult, dict]:
    """AA-04: the exact area of each pixel covered by the band (``line_aa_area`` from the
    band's projected end points and width) against Mitsuba's albedo renders of the white quad
    (``renders`` images of ``spp`` samples, box filter), per-pixel Welch."""
    from reference_impl.raster.antialiased_lines import line_aa_area
    h, w = scene.height, scene.width
    (x0, y0), (x1, y1), width = band_of(scene)
    # line_aa_area's integer coordinates are pixel centres: (x, y) = (c + 0.5, r + 0.5).
    rr, cc, val = line_aa_area(y0 - 0.5, x0 - 0.5, y1 - 0.5, x1 - 0.5, width)
    exact = np.zeros((h, w))
    inside = (rr >= 0) & (rr < h) & (cc >= 0) & (cc < w)
    exact[rr[inside], cc[inside]] = val[inside]
    images = oracle.albedo_renders(scene, spp, renders)[..., 0]
    ma, va, na = sample_moments(images, axis=0)
    # Tested where either side sees the band: elsewhere both are exactly 0, and testing those
    # pixels too would only tighten the Sidak level.
    result = welch_test(ma, va, na, exact, np.zeros_like(exact), 1, ALPHA,
                        (exact > 0) | (ma > 0))
    partial = (exact > 0) & (exact < 1)
    return ({"aa.pixels": h * w, "aa.partial_pixels": int(partial.sum()),
             "aa.band_width_px": width, "aa.max_abs": float(np.abs(ma - exact).max()),
             "aa.area_total_reference": float(exact.sum()),
             "aa.area_total_mitsuba": float(ma.sum()), **result.summary()}, result,
            {"exact_area": exact, "mitsuba_mean": np.clip(ma, 0, 1)})


def regular_supersampling(oracle, scene: Scene, k: int = 5) -> tuple[dict[str, float], dict]:
    """AA-01 with the course's regular grid: ``supersampling.supersample`` (k x k samples at
    the sub-squares' centres, box filter) of the coverage of each object, seen by HSR-08 rays,
    weighted by its base colour, against Mitsuba's box-filtered render with the ``stratified``
    sampler without jitter (its k^2 samples at the same centres). Deterministic: both average
    the same samples; a difference is a whole sample (1 / k^2) where one lies on an edge."""
    from reference_impl.raster.antialias import supersample
    h, w = scene.height, scene.width
    cache = {}

    def ids_at(x, y):
        key = (x.shape, x.tobytes(), y.tobytes())
        if key not in cache:
            cache[key] = reference_hits(scene, np.stack([x.ravel(), y.ravel()], axis=1)
                                        ).ids.reshape(x.shape)
        return cache[key]

    colour = np.zeros((h, w, 3))
    for instance in instances(scene):
        def covered(x, y, index=instance.id):
            return (ids_at(x, y) == index).astype(np.float64)
        colour += supersample(covered, (h, w), k, "box")[..., None] * \
            np.asarray(scene.materials[instance.material].color, float)
    mitsuba = oracle.albedo_renders(scene, k * k, 1, sampler="stratified")[0]
    steps = np.abs(mitsuba - colour).max(axis=2) * k * k    # in samples of full colour
    return ({"aa.pixels": h * w, "aa.edge_pixels": int(((colour > 0) & (colour < 1)).any(axis=2)
                                                         .sum()),
             "aa.max_abs": float(np.abs(mitsuba - colour).max()),
             "aa.max_samples": float(steps.max()),
             "aa.pixels_over_half_sample": int((steps > 0.5).sum())},
            {"reference": np.clip(colour, 0, 1), "mitsuba": np.clip(mitsuba, 0, 1)})
