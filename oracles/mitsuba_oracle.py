"""Oracle: Mitsuba 3 (3.9.1), a physically based ray tracer, driven through its Python API.

Mitsuba's conventions and the conversions this adapter makes, each stated in full where the
adapter makes it and pinned in ``tests/oracles/test_mitsuba_oracle.py``; the measured facts they
rest on are in docs/oracles.md (Mitsuba 3):

- Variant: ``llvm_ad_rgb``, else ``scalar_rgb``, the first that works here
  (:func:`choose_variant`); Dr.Jit's kernel cache kept in the work tree (``_mitsuba``).
- Scene: ``mi.load_dict`` from the scene data alone; the adapter walks the scene graph itself,
  each occurrence's transform built with Mitsuba's own API (:func:`node_transform`), each mesh
  one shape group and each occurrence an instance of it (:meth:`MitsubaOracle.scene_dict`).
- float32: a scene whose hits Mitsuba's float32 geometry may misplace by more than 1/256 px is
  refused with the bound (:func:`float32_geometry_error_px`).
- Camera: ``look_at`` and perspective or orthographic sensors; oblique cameras and clip regions
  (CLIP-06) are not supported (:meth:`MitsubaOracle.sensor_dict`).
- Rays: one unjittered ray per pixel centre, starting on the near plane (:func:`_sensor_rays`);
  depth is positive eye z along the view axis, misses ``inf`` (:func:`_front_hits`).
- Back faces: Mitsuba intersects both sides; the adapter culls back faces by tracing on past
  them (:func:`_front_hits`, :data:`BACKFACE_STEP`).
- Hits: the preliminary intersection only (:func:`_intersect`); ids from the instance hit
  (:func:`_instance_ids`), triangle ids from ``prim_index``; normals of the hit facet in world
  space (:func:`world_face_normals`).
- Colour: :meth:`MitsubaOracle.render` paints the base colour (times the texel Mitsuba looks up
  for a textured material); lit colour comes from :meth:`MitsubaOracle.render_direct`, the
  ``direct`` integrator one light at a time, each light mapped by :func:`light_emitter` (emitters
  scaled by pi for Mitsuba's ``rho / pi``). Emission, specular, spot lights, attenuations other
  than the inverse square and lights' own ambient are not supported.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from oracles.base import NotSupported
from oracles.traversal import mesh_key, walk
from reference_impl.framebuffer import RenderResult
from reference_impl.scene.model import Light, Node, Scene

_ROOT = Path(__file__).resolve().parent.parent
VARIANTS = ("llvm_ad_rgb", "scalar_rgb")

# A ray that hit a back face is traced again from this far beyond the hit (relative to 1 + t):
# float32 t is good to 6e-8 relative, so 1e-5 clears the culled triangle's plane (no re-hit)
# while skipping only surfaces closer than 1e-5 (1 + t) behind it (none in the suite).
BACKFACE_STEP = 1e-5
# Back faces one ray may cross before giving up: more than any suite scene stacks (measured 4).
MAX_BACKFACE_CROSSINGS = 64

# Emitters whose direct-integrator kernel aborts the whole process in llvm_ad_rgb here (with the
# system's libLLVM 15: "LLVM ERROR: Cannot select: f32 = fmaximum" while
# compiling a render with a directional emitter; point, area and the aov integrator compile).
# The adapter renders them with scalar_rgb (same BSDF and emitter code, one ray at a time).
LLVM_ABORTS = frozenset({"directional"})

_variant_choice: tuple[str | None, str] | None = None


def _mitsuba():
    """Caches: Dr.Jit writes compiled kernels into ``$DRJIT_CACHE_DIR`` (default ``$HOME/.drjit``);
    the adapter sets it to ``<work tree>/.cache/drjit`` unless the environment chose, before
    Mitsuba is first imported (the path is read when the LLVM backend starts). Nothing else is
    written (tested with ``HOME`` pointed at an empty folder).
    """
    os.environ.setdefault("DRJIT_CACHE_DIR", str(_ROOT / ".cache" / "drjit"))
    import mitsuba
    return mitsuba


def choose_variant() -> tuple[str | None, str]:
    """The first of VARIANTS that loads a scene and intersects a ray here, and why not others.

    Variant: chosen at run time, the first of ``llvm_ad_rgb`` (vectorised, JIT-compiled through
    libLLVM) and ``scalar_rgb`` (one ray at a time) that loads a scene and intersects a ray here;
    :meth:`MitsubaOracle.available` says which and why the other was refused. A variant is global
    to the process (``mi.set_variant``).
    """
    global _variant_choice
    if _variant_choice is None:
        mi = _mitsuba()
        refused: list[str] = []
        for variant in VARIANTS:
            try:
                mi.set_variant(variant)
                scene = mi.load_dict({"type": "scene", "ball": {"type": "sphere"}})
                hit = scene.ray_intersect(mi.Ray3f(mi.Point3f(0, 0, 5), mi.Vector3f(0, 0, -1)))
                if abs(float(np.asarray(hit.t).ravel()[0]) - 4.0) > 1e-5:
                    raise RuntimeError(f"a unit sphere 5 away was hit at t = {hit.t}")
                reason = "; ".join(refused)
                _variant_choice = (variant, f"{variant}" + (f" ({reason})" if reason else ""))
                break
            except Exception as exc:  # a variant that cannot start here is refused, with why
                refused.append(f"{variant} refused: {type(exc).__name__}: {exc}")
        else:
            _variant_choice = (None, "; ".join(refused))
    return _variant_choice


@dataclass
class Hits:
    """What one ray per sample position saw, as numpy arrays over the positions."""
    depth: np.ndarray       # (N,) positive eye z, inf for a miss
    ids: np.ndarray         # (N,) instance id in depth-first order, -1 for a miss
    normals: np.ndarray     # (N, 3) world geometric normal, 0 for a miss
    points: np.ndarray      # (N, 3) world hit position
    t: np.ndarray           # (N,) distance along the ray from the eye (not the near plane)
    directions: np.ndarray  # (N, 3) unit ray directions
    triangles: np.ndarray | None = None  # (N,) index of the triangle hit in its mesh, -1: miss


@dataclass(frozen=True)
class DrawnInstance:
    """One node with a mesh, found by the adapter's own traversal."""
    id: int
    node: Node
    world_from_node: Any        # mi.ScalarTransform4f (Mitsuba is imported lazily: no stub here)


def drawn_instances(mi, scene: Scene) -> list[DrawnInstance]:
    """Nodes with a mesh in the contract's id order (``oracles.traversal.walk``: depth first,
    children in file order, a shared node once per path), each with its world transform built
    by Mitsuba from the node's steps: ``world_from_parent`` then each step in the order written
    (:func:`node_transform`)."""
    def enter(node: Node, world_from_parent):
        return node_transform(mi, node.steps, world_from_parent)
    return [DrawnInstance(index, node, world_from_node)
            for index, node, world_from_node in walk(scene.root, enter)]


def float32_geometry_error_px(scene: Scene, world_vertices) -> float:
    """A bound, in pixels, on where Mitsuba's float32 geometry and rays may put a hit: its
    positions, instance transforms, ray origins and hit distances are float32, each rounded to
    a few units of ``eps = 2^-24`` of the largest coordinate involved (the camera's, a world
    vertex's); ``8 eps M`` bounds their sum in world units, divided by the world size of a pixel
    at the nearest drawn depth (the nearest point of a triangle along the view axis is one of
    its corners; no nearer than the near plane). ``world_vertices``: each drawn instance's
    (N, 3) world-space vertices.

    >>> from types import SimpleNamespace
    >>> camera = SimpleNamespace(type="orthographic", position=(4e4, 0, 3), target=(4e4, 0, 0),
    ...                          ymag=1.0, near=0.5, far=10.0)
    >>> scene = SimpleNamespace(camera=camera, width=32, height=32)
    >>> round(float32_geometry_error_px(scene, [np.array([[4e4, 0.0, 0.0]])]), 3)
    0.305

    float32: Mitsuba's positions, transforms, rays and hit distances are float32; a scene whose
    hits may land more than 1/256 px (the harness's edge band) from their exact place is refused
    with the bound (:func:`float32_geometry_error_px`): moved 3.9e4 from the origin, Mitsuba
    covered 16 pixel centres an edge passes 1/64 px from, which the reference leaves out.
    """
    camera = scene.camera
    eye = np.asarray(camera.position, np.float64)
    forward = np.asarray(camera.target, np.float64) - eye
    forward /= np.linalg.norm(forward)
    magnitude, nearest = float(np.max(np.abs(eye))), np.inf
    for vertices in world_vertices:
        if len(vertices):
            magnitude = max(magnitude, float(np.max(np.abs(vertices))))
            nearest = min(nearest, float(np.min((vertices - eye) @ forward)))
    if camera.type == "perspective":
        depth = max(min(nearest, camera.far), camera.near)
        pixel = 2 * depth * np.tan(np.radians(camera.yfov_deg) / 2) / scene.height
    else:
        pixel = 2 * camera.ymag / scene.height
    return 8 * 2.0 ** -24 * magnitude / pixel


def _check_float32_geometry(mi, scene: Scene):
    """NotSupported, with the bound, where Mitsuba's float32 geometry may put a hit farther
    than ``oracles.float32_reach.TOLERANCE_PX`` from its exact place (world vertices from
    Mitsuba's own instance transforms)."""
    from oracles.float32_reach import TOLERANCE_PX
    world = []
    for instance in drawn_instances(mi, scene):
        vertices = scene.meshes[mesh_key(instance.node)].vertices
        matrix = np.array(instance.world_from_node.matrix, np.float64)
        world.append(vertices @ matrix[:3, :3].T + matrix[:3, 3])
    error = float32_geometry_error_px(scene, world)
    if not error <= TOLERANCE_PX:
        raise NotSupported(f"Mitsuba's geometry and rays are float32: a hit may be off by "
                           f"{error:.3g} px, over {TOLERANCE_PX:g} px (the harness's edge band); "
                           f"bring the scene nearer the origin")


def node_transform(mi, steps, parent=None):
    """``world_from_node`` as a ``mi.ScalarTransform4f``: the parent's transform, then the
    node's steps in the order written.

    Mitsuba's chained calls multiply on the right (``T.translate(v)`` is ``T @ translate(v)``,
    measured), so ``parent.translate(a).rotate(axis, angle)`` is ``parent @ T(a) @ R``: the last
    step acts first, as in the scene format. ``rotate`` takes degrees, counter-clockwise about
    its axis seen from the tip; Mitsuba's ``rotate`` takes the axis as unit (measured: about
    (0, 0, 2) it also scales by 2 across the axis), so the adapter normalises it (the scene's
    axis need not be unit length); ``scale`` takes three factors; a
    ``matrix`` step is a row-major 4x4 (``mi.ScalarTransform4f(rows)``).

    >>> mi = _mitsuba(); mi.set_variant(choose_variant()[0] or "scalar_rgb")
    >>> t = node_transform(mi, [("translate", (1.0, 0.0, 0.0)), ("rotate_z", 90.0)])
    >>> [round(float(x), 6) for x in t @ mi.ScalarPoint3f(1.0, 0.0, 0.0)]
    [1.0, 1.0, 0.0]
    """
    axes = {"rotate_x": [1.0, 0.0, 0.0], "rotate_y": [0.0, 1.0, 0.0],
            "rotate_z": [0.0, 0.0, 1.0]}
    transform = mi.ScalarTransform4f() if parent is None else parent
    for kind, value in steps:
        if kind == "translate":
            transform = transform.translate([float(x) for x in value])
        elif kind == "scale":
            transform = transform.scale([float(x) for x in value])
        elif kind in axes:
            transform = transform.rotate(axes[kind], float(value))
        elif kind == "rotate":
            axis, degrees = value
            axis = np.asarray(axis, np.float64)
            transform = transform.rotate((axis / np.linalg.norm(axis)).tolist(), float(degrees))
        elif kind == "matrix":
            transform = transform @ mi.ScalarTransform4f([[float(x) for x in row]
                                                          for row in value])
        else:
            raise NotSupported(f"Mitsuba adapter: unknown transform step {kind!r}")
    return transform


def _mesh(mi, name: str, vertices: np.ndarray, faces: np.ndarray, uv: np.ndarray | None = None):
    mesh = mi.Mesh(name, len(vertices), len(faces), has_vertex_normals=False,
                   has_vertex_texcoords=uv is not None)
    params = mi.traverse(mesh)
    # The buffers' own types: mi.Float in llvm, a dynamic array in scalar.
    params["vertex_positions"] = type(params["vertex_positions"])(
        np.ascontiguousarray(vertices, np.float32).ravel())
    params["faces"] = type(params["faces"])(np.ascontiguousarray(faces, np.uint32).ravel())
    if uv is not None:
        params["vertex_texcoords"] = type(params["vertex_texcoords"])(
            np.ascontiguousarray(mitsuba_uv(uv), np.float32).ravel())
    params.update()
    return mesh


def mitsuba_uv(uv) -> np.ndarray:
    """The scene's texture coordinates (v up: v = 1 is the image's top row) as Mitsuba's
    ``bitmap`` reads them (row 0 of its data at v = 0): ``(u, 1 - v)``.

    >>> mitsuba_uv([[0.25, 1.0], [0.5, -0.5]]).tolist()
    [[0.25, 0.0], [0.5, 1.5]]
    """
    uv = np.asarray(uv, np.float64)
    return np.stack([uv[:, 0], 1.0 - uv[:, 1]], axis=1)


def bitmap_dict(mi, texture) -> dict:
    """Mitsuba's ``bitmap`` texture of a scene texture: its linear RGB as data (``raw``: no sRGB
    decoding), the scene's filter (``nearest`` or ``bilinear``) and wrap (``repeat``, ``clamp``,
    ``mirror``: Mitsuba's names are the scene's)."""
    return {"type": "bitmap", "data": mi.TensorXf(np.ascontiguousarray(texture.image, np.float32)),
            "raw": True, "filter_type": texture.filter, "wrap_mode": texture.wrap}


class MitsubaOracle:
    name = "mitsuba"
    capabilities = frozenset({"depth", "ids", "normals", "perspective", "orthographic", "texture",
                              "ambient", "directional", "point", "area", "ray-queries"})

    def __init__(self):
        self._built = None      # (scene object, variant, bsdf key) -> (mi scene, id map)

    # -- setting up -------------------------------------------------------------------------
    def _import(self):
        variant, why = choose_variant()
        if variant is None:
            raise NotSupported(f"no Mitsuba variant works here: {why}")
        mi = _mitsuba()
        mi.set_variant(variant)
        return mi

    @property
    def variant(self) -> str | None:
        return choose_variant()[0]

    def available(self) -> tuple[bool, str]:
        try:
            mi = _mitsuba()
            variant, why = choose_variant()
        except Exception as exc:  # import failure: not installed or broken here
            return False, f"mitsuba cannot be imported: {type(exc).__name__}: {exc}"
        if variant is None:
            return False, f"no Mitsuba variant works here: {why}"
        return True, f"mitsuba {mi.__version__}, variant {why}"

    def sensor_dict(self, mi, scene: Scene, spp: int = 1, jitter: bool = False,
                    sampler: str = "stratified") -> dict:
        """Mitsuba's sensor for the scene's camera.

        Camera: the sensor's ``to_world`` is Mitsuba's ``look_at(origin=position, target, up)``,
        whose local frame looks along +Z with +X to the image's left (the OpenGL pose times
        diag(-1, 1, -1)); the image is not mirrored: film u grows to the right, v downwards, as the
        framebuffer's rows. Perspective: ``fov = yfov_deg`` with ``fov_axis = 'y'``, ``near_clip``,
        ``far_clip``. Orthographic: Mitsuba's ``orthographic`` sensor spans x in [-1, 1] and y in
        [-1/aspect, 1/aspect] of its local frame, so ``to_world = look_at @ scale(ymag * aspect,
        ymag * aspect, 1)`` gives the half-height ``ymag``. Oblique cameras: Mitsuba has no sheared
        sensor, not supported. A scene's 2D clip region (CLIP-06: a window or polygon on the image)
        has no Mitsuba counterpart either: :meth:`MitsubaOracle.render` refuses it.
        """
        camera = scene.camera
        look = mi.ScalarTransform4f().look_at(origin=list(camera.position),
                                              target=list(camera.target), up=list(camera.up))
        film = {"type": "hdrfilm", "width": scene.width, "height": scene.height,
                "rfilter": {"type": "box"}, "pixel_format": "rgb", "sample_border": False}
        if sampler == "stratified":
            sampler_dict = {"type": "stratified", "sample_count": spp, "jitter": jitter}
        else:
            sampler_dict = {"type": sampler, "sample_count": spp}
        common = {"near_clip": camera.near, "far_clip": camera.far, "film": film,
                  "sampler": sampler_dict}
        if camera.type == "perspective":
            return {"type": "perspective", "fov": camera.yfov_deg, "fov_axis": "y",
                    "to_world": look, **common}
        if camera.type == "orthographic":
            half_width = camera.ymag * scene.width / scene.height
            return {"type": "orthographic", "to_world": look @ mi.ScalarTransform4f().scale(
                [half_width, half_width, 1.0]), **common}
        raise NotSupported(f"Mitsuba has no {camera.type} camera (no sheared sensor)")

    def scene_dict(self, mi, scene: Scene, bsdf=None, extra=None, spp: int = 1,
                   jitter: bool = False, sampler: str = "stratified",
                   only: int | None = None) -> tuple[dict, dict]:
        """``mi.load_dict``'s dictionary, and the map from instance keys to ids.

        ``bsdf(instance) -> dict`` gives each instance's BSDF (a black ``diffuse`` by default:
        geometry only). Mitsuba puts BSDFs on shapes, so a mesh drawn with several BSDFs gets one
        shape group per (mesh, BSDF) pair. ``only``: the one instance with that id, alone.

        Scene: built with ``mi.load_dict`` from the scene data alone. The adapter walks the scene
        graph itself (``oracles.traversal.walk``: ids in the contract's depth-first order of
        drawable occurrences) and builds each occurrence's ``world_from_node`` with Mitsuba's own
        transform API from the node's steps (``Node.steps``, never the reference's
        ``parent_from_node``): ``world_from_parent.translate(...)``, ``.rotate(axis, degrees)``,
        ``.scale(...)`` and ``@ mi.ScalarTransform4f(matrix)``, called in the order written
        (Mitsuba's chained calls multiply on the right, so the last step acts first, as in the
        scene format). Every mesh becomes one ``mi.Mesh`` (float32 positions, uint32 faces, no
        vertex normals) inside one ``shapegroup``; every node that draws it is an ``instance`` of
        that group with ``to_world = world_from_node``, so instancing is Mitsuba's own. A mesh
        without faces draws nothing but still takes its id.
        """
        document = {"type": "scene", "sensor": self.sensor_dict(mi, scene, spp, jitter, sampler)}
        groups: dict[tuple[str | None, str, str], str] = {}    # (mesh, BSDF, material): group
        keys: dict[str, int] = {}
        for instance in drawn_instances(mi, scene):
            mesh = scene.meshes[mesh_key(instance.node)]
            if len(mesh.faces) == 0 or (only is not None and instance.id != only):
                continue
            material = bsdf(instance) if bsdf else {"type": "diffuse", "reflectance": {
                "type": "rgb", "value": [0.0, 0.0, 0.0]}}
            # The material's name too: a bitmap's repr does not tell two textures apart.
            group_key = (instance.node.mesh, repr(material), instance.node.material)
            if group_key not in groups:
                name = f"group_{len(groups)}"
                shape = _mesh(mi, f"{name}_mesh", mesh.vertices, mesh.faces, mesh.uv)
                document[name] = {"type": "shapegroup", "mesh": shape}
                shape.set_bsdf(mi.load_dict(material))
                groups[group_key] = name
            key = f"instance_{instance.id}"
            document[key] = {"type": "instance", "to_world": instance.world_from_node,
                             "shapegroup": {"type": "ref", "id": groups[group_key]}}
            keys[key] = instance.id
        document.update(extra or {})
        return document, keys

    def load(self, scene: Scene, **kwargs):
        """The Mitsuba scene, and a function from ``si.instance`` to the framebuffer's ids."""
        mi = self._import()
        document, keys = self.scene_dict(mi, scene, **kwargs)
        mi_scene = mi.load_dict(document)
        return mi_scene, _Lookup(_instance_ids(mi, mi_scene, keys),
                                 world_face_normals(drawn_instances(mi, scene), scene))

    # -- geometry: rays at pixel centres -----------------------------------------------------
    def render(self, scene: Scene) -> RenderResult:
        """Depth, ids, normals from one ray per pixel centre (colour: below).

        Colour of :meth:`MitsubaOracle.render`: Mitsuba computes visibility here, not colour: the
        adapter paints each pixel with the base colour of the material of the instance Mitsuba hit
        (the background elsewhere), so colour says nothing beyond ids; a textured material
        (SHADE-04) is painted ``C`` times the texel Mitsuba's ``bitmap`` texture gives at the pixel
        centre (:meth:`MitsubaOracle.texture_colour`: ``filter_type`` nearest or bilinear, the
        scene's wrap, uv from the mesh's per-vertex texcoords with v flipped, :func:`mitsuba_uv`,
        because Mitsuba's bitmap puts its data's row 0 at v = 0 and the scene's image has it at v =
        1; texel centres at ((j + 0.5) / W, (i + 0.5) / H) of Mitsuba's uv, as the scene's; pinned
        by tests). Lit colour comes from :meth:`MitsubaOracle.render_direct` (below).
        """
        if scene.clip_region is not None:
            raise NotSupported("Mitsuba's film has no clip window or polygon (CLIP-06): it would "
                               "draw the whole image")
        width, height = scene.width, scene.height
        _check_float32_geometry(self._import(), scene)
        hits = self.trace(scene, pixel_centres(width, height))
        ids = hits.ids.reshape(height, width).astype(np.int32)
        colour = np.empty((height, width, 3), np.float32)
        colour[:] = scene.background
        materials = {i.id: scene.materials[i.node.material].color
                     for i in drawn_instances(_mitsuba(), scene)}
        for index, base in materials.items():
            colour[ids == index] = base
        textured = {i.id: scene.materials[i.node.material]
                    for i in drawn_instances(_mitsuba(), scene)
                    if scene.materials[i.node.material].texture is not None}
        if textured:
            texels = self.texture_colour(scene)
            for index, material in textured.items():
                colour[ids == index] = (np.asarray(material.color, np.float32)
                                        * texels[ids == index])
        assert hits.triangles is not None, "trace gives the triangles hit"
        return RenderResult(colour, hits.depth.reshape(height, width).astype(np.float32), ids,
                            hits.normals.reshape(height, width, 3).astype(np.float32),
                            triangle_ids=hits.triangles.reshape(height, width).astype(np.int32))

    def texture_colour(self, scene: Scene) -> np.ndarray:
        """(H, W, 3) texel at each pixel centre: Mitsuba's ``aov`` integrator (``albedo``) with a
        ``diffuse`` BSDF whose reflectance is the material's ``bitmap`` (:func:`bitmap_dict`)
        looked up at Mitsuba's interpolated uv (:func:`mitsuba_uv`), one unjittered sample a
        pixel; white for an untextured material. The aov integrator does not cull back faces:
        :meth:`render` uses it only at pixels whose culled hit is a textured instance."""
        mi = self._import()

        def bsdf(instance):
            texture = scene.materials[instance.node.material].texture
            reflectance = (bitmap_dict(mi, texture) if texture is not None
                           else {"type": "rgb", "value": [1.0, 1.0, 1.0]})
            return {"type": "diffuse", "reflectance": reflectance}
        document, _ = self.scene_dict(mi, scene, bsdf=bsdf, extra={
            "integrator": {"type": "aov", "aovs": "albedo:albedo"}})
        return np.asarray(mi.render(mi.load_dict(document), spp=1), np.float32)[..., :3]

    def trace(self, scene: Scene, positions: np.ndarray, mi_scene=None, to_id=None) -> Hits:
        """Nearest front-face hit of the sensor's ray through each film position (N, 2) in
        pixels (x right, y down), back faces crossed as :func:`_front_hits` says."""
        mi = self._import()
        if mi_scene is None:
            mi_scene, to_id = self.load(scene)
        uv = np.asarray(positions, np.float64) / [scene.width, scene.height]
        origins, directions, maxt = _sensor_rays(mi, mi_scene.sensors()[0], uv)
        eye, forward = _sensor_frame(mi_scene.sensors()[0])
        far = (origins - eye) @ forward + maxt * (directions @ forward)    # eye z of the end
        rays = _Rays(origins, directions, far, eye, forward)
        depth, ids, normals, points, crossed, prims = _front_hits(mi, mi_scene, to_id, rays)
        crossed = np.flatnonzero(crossed)
        if len(crossed):
            # A culled back face may be coplanar with another object's front face (a box on a
            # floor): the step beyond it would skip that face. Those rays are traced again in one
            # scene per instance, where a back face can only hide its own mesh, and the nearest
            # front face over the instances wins (the lowest id on a tie, as the Z-buffer's
            # first-drawn).
            subset = rays.subset(crossed)
            best = np.full(len(crossed), np.inf)
            found = [np.full(len(crossed), -1, np.int64), np.zeros((len(crossed), 3)),
                     np.zeros((len(crossed), 3)), np.full(len(crossed), -1, np.int64)]
            for instance in drawn_instances(mi, scene):
                one, one_to_id = self.load(scene, only=instance.id)
                z, i, n, p, _, f = _front_hits(mi, one, one_to_id, subset)
                better = z < best
                best[better] = z[better]
                for column, value in zip(found, (i, n, p, f)):
                    column[better] = value[better]
            (depth[crossed], ids[crossed], normals[crossed], points[crossed],
             prims[crossed]) = best, *found
        t_eye = np.where(np.isfinite(depth), np.linalg.norm(points - eye, axis=1), np.inf)
        return Hits(depth, ids, normals, points, t_eye, directions, prims)

    def thickness(self, scene: Scene, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Entry and exit distances (along each ray, from the eye) through the first closed
        object the ray enters: the front-face hit, then the next hit with a back face beyond it
        (Mitsuba's ray queries; ``inf`` where there is none). For the halo (LIGHT-08)."""
        mi = self._import()
        mi_scene, to_id = self.load(scene)
        entry = self.trace(scene, positions, mi_scene, to_id)
        sensor = mi_scene.sensors()[0]
        eye, _ = _sensor_frame(sensor)
        exit_t = np.full(len(entry.t), np.inf)
        todo = np.flatnonzero(np.isfinite(entry.t))
        d = entry.directions[todo]
        start = entry.t[todo] * (1.0 + BACKFACE_STEP) + BACKFACE_STEP
        origins = eye + start[:, None] * d
        travelled = start.copy()
        for _ in range(MAX_BACKFACE_CROSSINGS):
            if not len(todo):
                break
            t, _, normal, _ = _intersect(mi, mi_scene, to_id, origins, d,
                                         np.full(len(todo), np.inf))
            hit = np.isfinite(t)
            back = hit & (np.einsum("ij,ij->i", normal, d) >= 0)
            exit_t[todo[back]] = travelled[back] + t[back]
            again = hit & ~back             # another front face first: an inner surface
            step = t[again] + BACKFACE_STEP * (1.0 + t[again])
            origins, d = origins[again] + step[:, None] * d[again], d[again]
            travelled, todo = travelled[again] + step, todo[again]
        return entry.t, exit_t

    # -- lighting ------------------------------------------------------------------------------
    def render_direct(self, scene: Scene, extra_lights: tuple[dict, ...] = ()) -> np.ndarray:
        """(H, W, 3) linear RGB from Mitsuba's ``direct`` integrator, one light at a time, summed
        (each light's mapping: :func:`light_emitter`). ``extra_lights`` are Mitsuba
        emitter dictionaries added as lights of their own (e.g. an area light)."""
        mi = self._import()
        renders = [self._direct_one(mi, scene, emitter, samples)
                   for emitter, samples in self._emitters(mi, scene)]
        renders += [self._direct_one(mi, scene, emitter, samples)
                    for emitter, samples in extra_lights]
        if not renders:
            return np.zeros((scene.height, scene.width, 3))
        return np.sum(renders, axis=0)

    def direct_samples(self, scene: Scene, emitter: dict, count: int, seed: int = 0):
        """Per-sample direct light of one emitter at each pixel centre: ``(H * W, count, 3)``
        values and the ``(H * W,)`` ids Mitsuba hit. Each value is one step of the ``direct``
        integrator's emitter sampling, made by Mitsuba's own calls -- ``sample_emitter_direction``
        (uniform on the emitter's area, with the shadow ray) times ``bsdf.eval`` (``rho / pi
        cos(theta)``) -- called here so that every sample is kept (the per-pixel variance a
        statistical test needs) and the primary ray stays on the pixel centre. Random numbers:
        numpy's PCG64 seeded with ``seed``. Needs a vectorised variant."""
        mi = self._import()
        if mi.variant().startswith("scalar"):
            raise NotSupported("per-sample estimates need Mitsuba's llvm variant here")
        import drjit as dr
        document, keys = self.scene_dict(mi, scene, bsdf=self._bsdf(scene),
                                         extra={"light": emitter})
        mi_scene = mi.load_dict(document)
        to_id = _instance_ids(mi, mi_scene, keys)
        uv = np.repeat(pixel_centres(scene.width, scene.height) / [scene.width, scene.height],
                       count, axis=0)
        position = mi.Point2f(*(mi.Float(c.astype(np.float32)) for c in uv.T))
        ray, _ = mi_scene.sensors()[0].sample_ray(0.0, 0.5, position, mi.Point2f(0.5, 0.5))
        si = mi_scene.ray_intersect(ray)
        random = np.random.default_rng(seed).random((2, len(uv))).astype(np.float32)
        ds, weight = mi_scene.sample_emitter_direction(
            si, mi.Point2f(mi.Float(random[0]), mi.Float(random[1])), True)
        value = si.bsdf(ray).eval(mi.BSDFContext(), si, si.to_local(ds.d)) * weight
        value = dr.select(si.is_valid(), value, 0.0)
        values = np.array(value, np.float64).T.reshape(-1, count, 3)
        ids = to_id(np.array(dr.reinterpret_array(mi.UInt32, si.instance), np.int64))
        return values, ids.reshape(-1, count)[:, 0]

    def albedo_renders(self, scene: Scene, spp: int, renders: int,
                       sampler: str = "independent") -> np.ndarray:
        """``(renders, H, W, 3)`` antialiased base colours: Mitsuba's ``aov`` integrator
        (``albedo``: the diffuse reflectance, set to the material colour) with the
        ``independent`` sampler, ``spp`` samples a pixel and the ``box`` filter (the mean over
        the pixel square: the exact area coverage in the limit), seeds 0 .. renders - 1.
        ``sampler="stratified"``: the ``stratified`` sampler without jitter, whose ``spp = k^2``
        samples sit at the centres of the pixel's k x k sub-squares (a regular grid: the
        course's supersampling, deterministic). Background 0 (no albedo). No culling: for closed
        objects seen from outside only."""
        mi = self._import()

        def bsdf(instance):
            colour = scene.materials[instance.node.material].color
            return {"type": "diffuse", "reflectance": {"type": "rgb", "value": list(colour)}}
        document, _ = self.scene_dict(mi, scene, bsdf=bsdf, spp=spp, sampler=sampler,
                                      extra={"integrator": {"type": "aov",
                                                            "aovs": "albedo:albedo"}})
        mi_scene = mi.load_dict(document)
        return np.stack([np.asarray(mi.render(mi_scene, spp=spp, seed=k), np.float64)[..., :3]
                         for k in range(renders)])

    def _bsdf(self, scene: Scene):
        def bsdf(instance):
            material = scene.materials[instance.node.material]
            if instance.node.shading == "unlit":
                raise NotSupported("unlit nodes are drawn by render(), not by the direct "
                                   "integrator")
            if material.specular > 0 or any(material.emission):
                raise NotSupported("Mitsuba's diffuse BSDF has no Phong specular or emission "
                                   "term here")
            rho = material.diffuse * np.asarray(material.color, float)
            if np.any(rho > 1.0):
                raise NotSupported(f"reflectance pd C = {rho.tolist()} exceeds 1")
            return {"type": "diffuse", "reflectance": {"type": "rgb", "value": rho.tolist()}}
        return bsdf

    def _emitters(self, mi, scene: Scene):
        """Each light as (Mitsuba emitter dict, (emitter_samples, bsdf_samples))."""
        emitters = []
        for light in scene.lights:
            emitters.append(light_emitter(light, scene))
        return emitters

    def _direct_one(self, mi, scene: Scene, emitter: dict, samples) -> np.ndarray:
        emitter_samples, bsdf_samples = samples
        integrator = {"type": "direct", "emitter_samples": emitter_samples,
                      "bsdf_samples": bsdf_samples}
        variant = mi.variant()
        if emitter["type"] in LLVM_ABORTS and not variant.startswith("scalar"):
            mi.set_variant("scalar_rgb")
        try:
            document, _ = self.scene_dict(mi, scene, bsdf=self._bsdf(scene),
                                          extra={"light": _rebuilt(mi, emitter),
                                                 "integrator": integrator})
            image = mi.render(mi.load_dict(document), spp=1, seed=0)
            return np.asarray(image, np.float64)[..., :3]
        finally:
            mi.set_variant(variant)


def _rebuilt(mi, emitter: dict) -> dict:
    """The emitter dict with its transforms made again in the current variant."""
    out = {}
    for key, value in emitter.items():
        if key == "to_world":
            value = mi.ScalarTransform4f(np.array(value.matrix, np.float64).reshape(4, 4).tolist())
        out[key] = value
    return out


def light_emitter(light: Light, scene: Scene) -> tuple[dict, tuple[int, int]]:
    """The Mitsuba emitter of one course light, and the (emitter, bsdf) sample counts of the
    ``direct`` integrator that make it deterministic.

    Lighting (``render_direct``), Mitsuba's ``direct`` integrator, ``diffuse`` BSDF with
    ``reflectance = pd C``, one pixel-centre sample (``stratified``, ``sample_count = 1``, ``jitter
    = false``), ``box`` reconstruction filter, 1 spp. Mitsuba's Lambertian BSDF is ``rho / pi``, so
    the course's ``pd Il C cos(theta)`` needs the emitter scaled by pi:
      * ``directional``: ``irradiance = pi Il colour``, ``direction`` as the course's (where the
        light goes): radiance ``pd C / pi * pi Il cos = pd Il C cos(theta)``, the course's value.
      * ``point``: ``intensity = pi Il colour / k2``: radiance ``pd Il C cos(theta) / (k2 d^2)`` --
        Mitsuba's point light always falls off with the square of the distance, the course's
        attenuation ``Fd = 1 / (k0 + k1 d + k2 d^2)`` with ``k0 = k1 = 0``
        (``reference_impl.shading.lighting.attenuation``); other attenuations are not supported. A
        light's own ambient colour (``Light.ambient``) has no emitter either.
      * ``ambient``: a ``constant`` environment emitter of radiance ``pa Ia / pd`` (so that ``rho L
        = pa Ia C``) rendered with ``emitter_samples = 0, bsdf_samples = 1``: a cosine-weighted
        BSDF sample that escapes weighs exactly ``rho L`` whatever its direction, so the value is
        deterministic where every direction of the hemisphere escapes -- on a convex object alone
        (elsewhere Mitsuba computes ambient occlusion, not the course's constant).
      * ``area`` (an extended source, :func:`area_light_samples`): a ``rectangle`` with an ``area``
        emitter of radiance ``L = pi Il / A`` (``Il`` the total intensity, ``A`` its area): ``pd C
        / pi * integral L cos cos' / d^2 dA = pd C Il mean(cos cos' / d^2)``, the reference's
        extended light.

    Mitsuba picks one emitter at random per sample when a scene has several: to stay
    deterministic, ``render_direct`` renders one light at a time and sums the images (direct
    lighting is linear in the lights, LIGHT-08). Mitsuba also traces shadow rays (the course's
    local model has no shadows): compare where nothing stands between a point and its lights.
    Directional emitters are rendered in ``scalar_rgb`` (``LLVM_ABORTS``: llvm aborts the
    process compiling them here). Emission (LIGHT-02) and specular are not converted
    (``NotSupported``). Spot lights: not converted (Mitsuba's spot has a smooth falloff between
    two angles, not the course's ``cos^n``): not supported.
    """
    radiance = np.asarray(light.color, float) * light.intensity
    if light.type != "ambient" and any(light.ambient):
        raise NotSupported("a light's own ambient colour has no Mitsuba emitter")
    if light.type == "directional":
        assert light.direction is not None, "the loader gives a directional light its direction"
        return ({"type": "directional", "direction": list(light.direction),
                 "irradiance": {"type": "rgb", "value": (np.pi * radiance).tolist()}}, (1, 0))
    if light.type == "point":
        k0, k1, k2 = (float(k) for k in light.attenuation)
        if k0 != 0 or k1 != 0 or k2 <= 0:
            raise NotSupported(f"Mitsuba's point light falls off as 1/d^2: the course's Fd = "
                               f"1/(k0 + k1 d + k2 d^2) needs k0 = k1 = 0, got "
                               f"{(k0, k1, k2)}")
        assert light.position is not None, "the loader gives a point light its position"
        return ({"type": "point", "position": list(light.position),
                 "intensity": {"type": "rgb", "value": (np.pi * radiance / k2).tolist()}},
                (1, 0))
    if light.type == "ambient":
        # rho L = pa Ia C with rho = pd C: one diffuse coefficient for the whole scene is needed.
        used = {node.material for node in _nodes(scene.root) if node.mesh is not None}
        ratios = {scene.materials[m].ambient / scene.materials[m].diffuse for m in used
                  if scene.materials[m].diffuse > 0}
        if len(ratios) != 1:
            raise NotSupported("a constant emitter gives rho L = pd C L: every material needs "
                               "the same pa / pd ratio")
        return ({"type": "constant", "radiance": {
            "type": "rgb", "value": (radiance * ratios.pop()).tolist()}}, (0, 1))
    raise NotSupported(f"no Mitsuba emitter for the course's {light.type} light")


def area_emitter(mi, corner, edge_u, edge_v, color, intensity) -> tuple[dict, tuple[int, int]]:
    """Mitsuba's ``area`` emitter on a ``rectangle`` with corner ``corner`` and edges ``edge_u``,
    ``edge_v`` (emitting towards ``edge_u x edge_v``), radiance ``pi Il / A``
    (:func:`light_emitter`).

    Mitsuba's rectangle is [-1, 1]^2 in its local xy plane with normal +z: ``to_world`` maps its
    local x, y to half the edges and its origin to the centre.
    """
    corner, u, v = (np.asarray(a, float) for a in (corner, edge_u, edge_v))
    normal = np.cross(u, v)
    area = float(np.linalg.norm(normal))
    matrix = np.eye(4)
    matrix[:3, 0], matrix[:3, 1] = u / 2, v / 2
    matrix[:3, 2] = normal / area
    matrix[:3, 3] = corner + (u + v) / 2
    radiance = np.pi * np.asarray(color, float) * intensity / area
    return ({"type": "rectangle", "to_world": mi.ScalarTransform4f(matrix.tolist()),
             "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0, 0, 0]}},
             "emitter": {"type": "area", "radiance": {"type": "rgb", "value": radiance.tolist()}}},
            (1, 0))


@dataclass
class _Rays:
    """Rays as numpy arrays, with the eye-z limit where each ends (the far plane)."""
    origins: np.ndarray
    directions: np.ndarray
    far: np.ndarray
    eye: np.ndarray
    forward: np.ndarray

    def subset(self, index) -> "_Rays":
        return _Rays(self.origins[index], self.directions[index], self.far[index], self.eye,
                     self.forward)


def _front_hits(mi, mi_scene, to_id, rays: _Rays):
    """Nearest front-face hit of each ray: depth, id, normal, point, whether it crossed a
    back face on the way (see BACKFACE_STEP), and the triangle's index in its mesh (-1: none).

    Depth: positive eye z along the view axis, ``z = (o - eye) . forward + t (d . forward)``, in
    float64 from Mitsuba's float32 ``o``, ``d`` and ``t``; for the sensor's own rays the first term
    is the near plane (pinned), so ``z = near + t cos(theta)``. ``eye`` and ``forward`` are the
    sensor's ``world_transform()`` translation and +Z axis. Misses are ``inf``.

    Back faces: Mitsuba intersects both sides of a triangle; the course culls back faces
    (counter-clockwise is front). A hit whose facet normal (:func:`world_face_normals`) does not
    face the ray (``n . d >= 0``) is rejected and the ray is traced again from just beyond it, ``o'
    = o + (t + BACKFACE_STEP (1 + t)) d``, until a front face or nothing is hit. A back face may
    lie in the plane of another object's front face (a box standing on a floor, seen from inside
    the box where the near plane cuts it: measured on near_plane, 13 pixels lost): every ray that
    crossed a back face is traced again in one scene per instance and the nearest front face over
    the instances wins (lowest id on a tie, as the Z-buffer's first-drawn). Within one mesh,
    surfaces closer than the step behind a culled back face are skipped.
    """
    n = len(rays.origins)
    depth, ids, prims = np.full(n, np.inf), np.full(n, -1, np.int64), np.full(n, -1, np.int64)
    normals, points, crossed = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n, bool)
    origins, cos_theta = rays.origins.copy(), rays.directions @ rays.forward
    todo = np.arange(n)
    for _ in range(MAX_BACKFACE_CROSSINGS):
        if not len(todo):
            return depth, ids, normals, points, crossed, prims
        o, d = origins[todo], rays.directions[todo]
        start = (o - rays.eye) @ rays.forward
        limit = (rays.far[todo] - start) / cos_theta[todo]
        t, instance_ids, normal, prim = _intersect(mi, mi_scene, to_id, o, d,
                                                   np.maximum(limit, 0.0))
        hit = np.isfinite(t) & (limit > 0)
        front = hit & (np.einsum("ij,ij->i", normal, d) < 0)
        done = todo[front]
        depth[done] = start[front] + t[front] * cos_theta[done]
        ids[done], normals[done], prims[done] = instance_ids[front], normal[front], prim[front]
        points[done] = o[front] + t[front, None] * d[front]
        back = hit & ~front
        crossed[todo[back]] = True
        step = t[back] + BACKFACE_STEP * (1.0 + t[back])
        origins[todo[back]] = o[back] + step[:, None] * d[back]
        todo = todo[back]
    raise RuntimeError(f"{len(todo)} rays crossed more than {MAX_BACKFACE_CROSSINGS} back faces")


def _nodes(node: Node):
    yield node
    for child in node.children:
        yield from _nodes(child)


def pixel_centres(width: int, height: int) -> np.ndarray:
    """(H * W, 2) film positions (x, y) of the pixel centres, row by row."""
    rows, cols = np.mgrid[0:height, 0:width]
    return np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5], axis=1).astype(np.float64)


def _sensor_frame(sensor):
    """Eye position and unit view axis (+Z of the sensor's to_world), float64."""
    matrix = np.array(sensor.world_transform().matrix, np.float64).reshape(4, 4)
    forward = matrix[:3, 2] / np.linalg.norm(matrix[:3, 2])
    return matrix[:3, 3], forward


def _sensor_rays(mi, sensor, uv: np.ndarray):
    """Origins, unit directions and maxt of the sensor's rays at film positions uv in [0, 1]^2.

    Rays at pixel centres: ``sensor.sample_ray(time=0, wavelength=0.5, film position ((c + 0.5) /
    W, (r + 0.5) / H), aperture (0.5, 0.5))`` -- no sampler, so no jitter. Mitsuba's rays start on
    the near plane, not at the eye: ``o = eye + d near / cos(theta)`` with ``cos(theta) = d .
    forward``, and ``maxt`` ends on the far plane. ``scene.ray_intersect`` measures ``t`` from that
    origin (measured: a sphere 2.559 from the eye gave t = 2.458 with near 0.1).
    """
    if mi.variant().startswith("scalar"):
        rays = [sensor.sample_ray(0.0, 0.5, mi.Point2f(*p), mi.Point2f(0.5, 0.5))[0] for p in uv]
        return (np.array([list(r.o) for r in rays]), np.array([list(r.d) for r in rays]),
                np.array([r.maxt for r in rays], np.float64))
    position = mi.Point2f(mi.Float(uv[:, 0].astype(np.float32)),
                          mi.Float(uv[:, 1].astype(np.float32)))
    ray, _ = sensor.sample_ray(0.0, 0.5, position, mi.Point2f(0.5, 0.5))
    # A quantity equal for every ray (an orthographic sensor's direction and maxt) comes back
    # as an array of width 1: broadcast it.
    n = len(uv)
    vector = [np.broadcast_to(np.array(ray.o, np.float64).reshape(3, -1), (3, n)).T,
              np.broadcast_to(np.array(ray.d, np.float64).reshape(3, -1), (3, n)).T]
    return (vector[0].copy(), vector[1].copy(),
            np.broadcast_to(np.array(ray.maxt, np.float64).ravel(), (n,)).copy())


def _intersect(mi, mi_scene, lookup: "_Lookup", origins, directions, maxt):
    """t (inf for a miss), ids, world facet normals (0 for a miss) and the index of the
    triangle hit in its mesh (``pi.prim_index``; -1 for a miss) of rays (numpy).

    Mitsuba's preliminary intersection (``ray_intersect_preliminary``: t, the instance and the
    triangle's index in its mesh) is all the adapter asks for: the full surface interaction is
    a virtual call over every shape, whose kernel (2,700 operations on many_small) Dr.Jit builds
    again for every scene loaded (3.5 s on many_small; the shapes' addresses are in it, so its
    cache never hits), where the preliminary one takes 0.08 s. The normal is then the facet's
    (:func:`world_face_normals`).
    """
    import drjit as dr
    if mi.variant().startswith("scalar"):
        t, instance = np.full(len(origins), np.inf), np.full(len(origins), None, dtype=object)
        prim = np.zeros(len(origins), np.int64)
        for k, (o, d, m) in enumerate(zip(origins, directions, maxt)):
            ray = mi.Ray3f(mi.Point3f(*o), mi.Vector3f(*d))
            ray.maxt = float(m)         # (a third positional argument binds to time, not maxt)
            pi = mi_scene.ray_intersect_preliminary(ray)
            if pi.is_valid():
                t[k], instance[k], prim[k] = pi.t, pi.instance, pi.prim_index
    else:
        f32 = [np.ascontiguousarray(a, np.float32) for a in (origins, directions)]
        ray = mi.Ray3f(mi.Point3f(*(mi.Float(c) for c in f32[0].T)),
                       mi.Vector3f(*(mi.Float(c) for c in f32[1].T)))
        # Set by name: Ray3f(o, d, x) binds x to the time, and the ray would run past the far
        # plane (measured on ortho_near_far: 2,022 hits up to eye depth 10.5 beyond far = 7).
        ray.maxt = mi.Float(np.minimum(maxt, np.finfo(np.float32).max).astype(np.float32))
        pi = mi_scene.ray_intersect_preliminary(ray, True)
        outputs = (pi.is_valid(), pi.t, dr.reinterpret_array(mi.UInt32, pi.instance),
                   pi.prim_index)
        # One kernel for the four: read one by one, each would be a kernel of its own.
        dr.eval(*outputs)
        valid = np.array(outputs[0], bool)
        t = np.where(valid, np.array(outputs[1], np.float64), np.inf)
        instance, prim = np.array(outputs[2], np.int64), np.array(outputs[3], np.int64)
    hit = np.isfinite(t)
    ids = np.where(hit, lookup(instance), -1)
    return t, ids, lookup.normals(ids, prim), np.where(ids >= 0, prim, -1)


def world_face_normals(drawn: list[DrawnInstance], scene: Scene) -> dict[int, np.ndarray]:
    """Per instance id, the (F, 3) unit normals ``cross(p1 - p0, p2 - p0)`` of its mesh's
    facets in world space, the corners moved by the instance's Mitsuba transform (the matrix
    Mitsuba holds, in float64 here). The course's orientation: counter-clockwise seen from the
    front, also under a mirroring transform (where the inverse transpose that Mitsuba's
    ``si.n`` uses would point the other way). Degenerate facets get 0.

    Normals: the world-space normal ``cross(p1 - p0, p2 - p0)`` of the triangle Mitsuba hit, its
    corners moved by the instance's Mitsuba transform (no vertex normals: the reference's flat
    shading). It equals Mitsuba's geometric ``si.n`` (pinned) except under a mirroring transform,
    where ``si.n`` (the inverse transpose of ``to_world``) keeps the local orientation and the
    course's counter-clockwise rule, applied to the world triangle, gives the other side.
    """
    normals = {}
    for instance in drawn:
        mesh = scene.meshes[mesh_key(instance.node)]
        matrix = np.array(instance.world_from_node.matrix, np.float64).reshape(4, 4)
        corners = (np.asarray(mesh.vertices, np.float64) @ matrix[:3, :3].T
                   + matrix[:3, 3])[np.asarray(mesh.faces, np.int64).reshape(-1, 3)]
        n = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        length = np.linalg.norm(n, axis=1, keepdims=True)
        normals[instance.id] = np.where(length > 0, n / np.where(length > 0, length, 1.0), 0.0)
    return normals


class _Lookup:
    """From Mitsuba's hit records to the framebuffer: ``lookup(instance)`` gives ids (-1: none),
    ``lookup.normals(ids, prim_index)`` the world facet normals (0 for a miss)."""

    def __init__(self, to_id, normals: dict[int, np.ndarray]):
        self.to_id, self.face_normals = to_id, normals

    def __call__(self, found) -> np.ndarray:
        return self.to_id(found)

    def normals(self, ids: np.ndarray, prim: np.ndarray) -> np.ndarray:
        out = np.zeros((len(ids), 3))
        for index, table in self.face_normals.items():
            mine = ids == index
            if mine.any() and len(table):
                out[mine] = table[np.clip(prim[mine], 0, len(table) - 1)]
        return out


def _instance_ids(mi, mi_scene, keys: dict):
    """A function from ``si.instance`` values to the framebuffer's ids (-1: no instance).

    Ids: the instance hit (``pi.instance``; in ``llvm`` an array of registry ids, in ``scalar`` the
    Python object) mapped back to the node's index in the depth-first order; -1 for a miss.
    Triangle ids: ``pi.prim_index``, the index of the triangle hit in its ``mi.Mesh``, whose faces
    are the scene mesh's in order (one mesh a shape group), -1 for a miss.
    """
    shapes = mi_scene.shapes()
    if mi.variant().startswith("scalar"):
        return lambda found: np.array([-1 if s is None else keys.get(s.id(), -1)
                                       for s in found], np.int64)
    import drjit as dr
    registry = np.array(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(shapes)), np.int64)
    table = np.full(int(registry.max(initial=0)) + 1, -1, np.int64)
    for shape, index in zip(shapes, registry):
        table[index] = keys.get(shape.id(), -1)
    return lambda found: table[np.clip(found, 0, len(table) - 1)] if len(table) else \
        np.full(len(found), -1, np.int64)
