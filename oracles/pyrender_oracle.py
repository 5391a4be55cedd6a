"""Oracle: pyrender (OpenGL 3.3 core) on OSMesa, or on EGL where OSMesa is missing.

pyrender's conventions and the conversions this adapter makes, each stated in full where the
adapter makes it and pinned in ``tests/oracles/test_pyrender_oracle.py``; the measured facts they
rest on are in docs/oracles.md (pyrender):

- Platform: OSMesa where libOSMesa is installed, else EGL (4-sample MSAA there), chosen before
  PyOpenGL is imported; numpy 2's missing ``np.infty`` restored (``PyrenderOracle._import``).
- Scene graph: the adapter walks the scene itself and builds a pyrender node tree, one node an
  occurrence (``PyrenderOracle._build``, :func:`local_matrix`); a local matrix that is not
  translation-rotation-scale is refused (``_trs_node``, :data:`TRS_TOLERANCE`).
- float32: a scene whose projected corners float32 may misplace by more than 1/256 px is
  refused with the bound (``_check_float32_reach``).
- Camera: the adapter's own look-at pose; oblique cameras by an explicit projection
  (``PyrenderOracle._camera``, ``_camera_pose``).
- Depth: pyrender's linearisation, undone for orthographic and oblique cameras
  (``_affine_from_perspective_depth``); background inf.
- Ids: ``RenderFlags.SEG``, id + 1 in 24 bits (``PyrenderOracle.render``); triangle ids: a pass
  of face-coded meshes, OSMesa only (``PyrenderOracle._triangle_pass``).
- Colour: the unlit base colour in 8 bits; lit (PBR) colour is not supported (``_mesh``).
- Textures: uploaded rounded to 8 bits, RGBA, with the scene's filters and wraps (``_texture``);
  transparency and clip regions are not supported.
- Faces: back faces culled, counter-clockwise front (``PyrenderOracle._renderer``).
"""
from __future__ import annotations

import os
from typing import Any

import numpy as np

from oracles.base import NotSupported
from oracles.id_colours import id_to_rgb, ids_to_rgb, rgb_to_id
from oracles.projections import affine_depth, oblique_projection
from oracles.traversal import walk
from reference_impl.framebuffer import RenderResult
from reference_impl.scene.model import Node, Scene

# pyrender's TRS decomposition rebuilds a TRS matrix to float64 rounding (measured: 3.9e-16 on the
# suite's nodes); a shear leaves an error of the order of the shear itself (0.47 for the steps
# [scale [2, 1, 1], rotate_z 30], the rotation acting first). 1e-9, relative to the matrix's
# size, tells them apart.
TRS_TOLERANCE = 1e-9
# Faces a mesh may have for the triangle pass: 24 bits of colour code index + 1, 0 is none.
MAX_CODED_FACES = (1 << 24) - 1


# pyrender's node matrices reach its shaders as float32 uniforms.
FLOAT32 = np.finfo(np.float32)


class PyrenderOracle:
    name = "pyrender"
    capabilities = frozenset({"depth", "ids", "unlit-color", "perspective", "orthographic",
                              "oblique", "texture"})

    def __init__(self, platform: str | None = None, triangle_ids: bool = True):
        self.platform = platform or os.environ.get("PYOPENGL_PLATFORM") or default_platform()
        self.triangle_pass = triangle_ids     # False: no triangle pass (a timing of the rest)
        self._renderers: dict[tuple[int, int], Any] = {}     # pyrender.OffscreenRenderer

    def _import(self):
        """Platform: ``PYOPENGL_PLATFORM`` must be chosen before PyOpenGL is first imported, so the
        adapter sets it unless the environment already did: ``osmesa`` where libOSMesa is
        installed, else ``egl`` (Mesa 25.1 removed OSMesa; its EGL renders offscreen without a
        display too). On EGL, pyrender draws into a 4-sample MSAA framebuffer (hard-coded in
        ``Renderer._configure_main_framebuffer``) and resolves it by blitting: colour is averaged
        at edges and depth comes from one sample, off the pixel centre. Measured here against
        OSMesa: the same visible object at every pixel, depth different by up to 2 % on steep
        slopes. The depth and colour thresholds of the cases assume OSMesa's pixel-centre sampling.
        ``MESA_SHADER_CACHE_DISABLE=true`` keeps Mesa from writing ``~/.cache``.

        numpy 2 removed ``np.infty``, which pyrender 0.1.45 still uses in ``Mesh.bounds``: the
        adapter restores the alias before importing pyrender.
        """
        os.environ.setdefault("PYOPENGL_PLATFORM", self.platform)
        os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
        if not hasattr(np, "infty"):
            np.infty = np.inf               # pyrender 0.1.45 predates numpy 2
        import pyrender
        return pyrender

    def available(self) -> tuple[bool, str]:
        try:
            pyrender = self._import()
            renderer = pyrender.OffscreenRenderer(8, 8)
            renderer.delete()
        except Exception as exc:  # any import or context failure means "cannot render here"
            return False, f"pyrender cannot render on {self.platform}: {type(exc).__name__}: {exc}"
        import OpenGL
        return True, (f"pyrender {pyrender.__version__} on {os.environ['PYOPENGL_PLATFORM']} "
                      f"(PyOpenGL {OpenGL.__version__})")

    def render(self, scene: Scene) -> RenderResult:
        """The scene's colour, depth, ids and (where the platform allows) triangle ids.

        Ids: ``RenderFlags.SEG`` with ``seg_node_map`` paints each node a flat colour; the
        adapter encodes id + 1 in the 24 bits of RGB and decodes it, background (black) becomes
        -1.
        """
        pyrender = self._import()
        if scene.camera.type not in self.capabilities:
            raise NotSupported(f"pyrender has no {scene.camera.type} camera")
        if scene.clip_region is not None:
            raise NotSupported("pyrender has no scissor or stencil mask for the image's clip "
                               "region (CLIP-06)")
        for material in scene.materials.values():
            if material.transparency > 0:
                raise NotSupported(f"material {material.name!r}: transparency is not mapped to "
                                   "pyrender")
        gl_scene, nodes, camera = self._build(pyrender, scene)
        _check_float32_reach(gl_scene, nodes, camera, scene)
        renderer = self._renderer(pyrender, scene.width, scene.height)
        color, depth = renderer.render(gl_scene, flags=pyrender.RenderFlags.FLAT)
        seg_map = {node: np.array(id_to_rgb(index), np.uint8) for index, node in nodes}
        seg, _ = renderer.render(gl_scene, flags=pyrender.RenderFlags.SEG, seg_node_map=seg_map)
        ids = rgb_to_id(seg)
        triangle_ids = (self._triangle_pass(pyrender, scene, renderer) if self.triangle_pass
                        else None)
        if scene.camera.type != "perspective":
            depth = _affine_from_perspective_depth(
                depth, scene.camera.near, scene.camera.far,
                camera.get_projection_matrix(scene.width, scene.height))
        depth = np.where(depth > 0, depth, np.inf).astype(np.float32)
        return RenderResult(color[..., :3].astype(np.float32) / 255.0, depth, ids,
                            triangle_ids=triangle_ids)

    def _triangle_pass(self, pyrender, scene: Scene, renderer) -> np.ndarray | None:
        """Each pixel's face index from the per-face colours (module docstring), or None where
        they cannot be exact (EGL's multisampling, more faces than 24 bits hold).

        Triangle ids (``RenderResult.triangle_ids``): a third pass over the same node tree, each
        mesh drawn once more with its vertices unshared (three a face, the face's corners in
        float32 as in the colour pass) and ``color_0`` the 8-bit colour encoding the face's index +
        1 (``oracles.id_colours``) at its three corners, under ``RenderFlags.FLAT``: ``flat.frag``
        writes ``baseColorFactor * color_0`` (factor white), unlit and without gamma, and a value
        interpolated between three equal colours rounds back to the same 8-bit step. pyrender
        blends with ``GL_ONE, GL_ZERO`` (a copy) for an opaque material, and OSMesa has no
        multisampling, so every pixel holds one face's colour exactly. On EGL pyrender's FLAT pass
        is 4-sample MSAA (SEG alone turns it off), whose resolve would average two faces' codes at
        every edge: there the adapter gives no triangle ids (None), and the harness judges by
        instance. A mesh of more than 2^24 - 1 faces has no code for each: no triangle ids either.
        ``PyrenderOracle( triangle_ids=False)`` leaves the pass out (the speed benchmarks time the
        render without it, as the reference's, which makes its triangle ids only when they are
        read).
        """
        if os.environ["PYOPENGL_PLATFORM"] != "osmesa":
            return None
        if any(len(mesh.faces) > MAX_CODED_FACES for mesh in scene.meshes.values()):
            return None
        coded: dict[str, Any] = {}

        def mesh_of(node: Node):
            assert node.mesh is not None, "called for the nodes that draw a mesh"
            if node.mesh not in coded:
                coded[node.mesh] = _face_coded_mesh(pyrender, scene.meshes[node.mesh])
            return coded[node.mesh]
        gl_scene, _, _ = self._build(pyrender, scene, mesh_of, background=(0.0, 0.0, 0.0))
        faces, _ = renderer.render(gl_scene, flags=pyrender.RenderFlags.FLAT)
        return rgb_to_id(faces)

    def _build(self, pyrender, scene: Scene, mesh_of=None, background=None):
        """The pyrender scene, its (id, node) pairs and camera; ``mesh_of(node)`` gives the
        pyrender mesh of a node (default: its mesh in its material's base colour).

        Scene graph: the adapter walks the scene model itself (``oracles.traversal``: ids in
        depth-first order of drawable occurrences) and builds a pyrender node tree: one
        ``pyrender.Node(matrix=parent_from_node)`` per occurrence, added below its parent's
        pyrender node (``Scene.add_node(child, parent_node=...)``), so pyrender multiplies the path
        itself (``Scene.get_pose``). The local matrix comes from the node's transform steps, built
        with ``trimesh.transformations`` (``translation_matrix``, ``rotation_matrix`` in radians
        about the given axis; a scale as a diagonal matrix), multiplied in the order written. A
        node reached by two paths (``instance``) becomes two pyrender nodes sharing one
        ``pyrender.Mesh``.
        """
        background = scene.background if background is None else background
        gl_scene = pyrender.Scene(bg_color=[*background, 1.0], ambient_light=[0, 0, 0])
        meshes = {}

        def enter(node: Node, parent):
            mesh = None
            if node.mesh is not None and mesh_of is not None:
                mesh = mesh_of(node)
            elif node.mesh is not None:
                key = (node.mesh, node.material)
                if key not in meshes:   # one pyrender mesh per (mesh, material): real instancing
                    meshes[key] = _mesh(pyrender, scene.meshes[node.mesh],
                                        scene.materials[node.material])
                mesh = meshes[key]
            gl_node = _trs_node(pyrender, node, mesh)
            gl_scene.add_node(gl_node, parent_node=parent)
            return gl_node

        nodes = [(index, gl_node) for index, _, gl_node in walk(scene.root, enter)]
        camera = self._camera(pyrender, scene)
        gl_scene.add(camera, pose=_camera_pose(scene.camera.position, scene.camera.target,
                                               scene.camera.up))
        return gl_scene, nodes, camera

    def _camera(self, pyrender, scene: Scene):
        """Camera: pyrender takes the camera pose ``world_from_camera`` and has no look-at; the
        adapter writes its own (``_camera_pose``): the camera's +Z axis points from the target to
        the position, +X is ``up x Z`` normalised, +Y is ``Z x X``, the origin is the position
        (OpenGL: the camera looks along -Z, +Y up). ``yfov`` in radians; ``aspectRatio`` W / H.
        Orthographic cameras take ``xmag = ymag * aspect``. Oblique cameras (VIEW-04): a
        ``pyrender.Camera`` subclass whose ``get_projection_matrix`` returns the matrix of
        ``oracles.projections.oblique_projection`` (a shear along depth, then the orthographic
        projection).
        """
        camera, aspect = scene.camera, scene.width / scene.height
        if camera.type == "perspective":
            return pyrender.PerspectiveCamera(yfov=np.radians(camera.yfov_deg), znear=camera.near,
                                              zfar=camera.far, aspectRatio=aspect)
        if camera.type == "oblique":
            return _explicit_camera(pyrender, oblique_projection(camera, aspect), camera.near,
                                    camera.far)
        return pyrender.OrthographicCamera(xmag=camera.ymag * aspect, ymag=camera.ymag,
                                           znear=camera.near, zfar=camera.far)

    def _renderer(self, pyrender, width: int, height: int):
        """Faces: back faces are culled (OpenGL's CCW front, as in the reference); OSMesa gives no
        antialiasing, so coverage is sampled at pixel centres like the reference.
        """
        if (width, height) not in self._renderers:
            renderer = pyrender.OffscreenRenderer(width, height)
            renderer._renderer._program_cache = _one_context_programs()
            self._renderers[(width, height)] = renderer
        return self._renderers[(width, height)]


def _one_context_programs():
    """A shader-program cache for one pyrender renderer (one GL context), keyed by the shaders
    and their defines alone.

    pyrender keys its cache by ``OpenGL.contextdata.getContext()`` too, and on OSMesa PyOpenGL
    returns a new ``OSMesaContext_pointer`` object at each call (equal hashes, never equal:
    ctypes compares pointers by identity), so the key never matched: every primitive drawn
    compiled and linked its program again, and llvmpipe compiled each one's code at its first
    draw (measured: 216 programs for the 72 nodes x 3 passes of many_small, 48 ms a draw, 11.7
    s the render). The same shaders with the same defines: the pixels are unchanged.
    """
    from pyrender.shader_program import ShaderProgramCache

    class OneContextPrograms(ShaderProgramCache):
        def __init__(self):
            super().__init__()
            self._by_shaders: dict[tuple, Any] = {}

        def get_program(self, vertex_shader, fragment_shader, geometry_shader=None,
                        defines=None):
            key = (vertex_shader, fragment_shader, geometry_shader,
                   tuple(sorted((defines or {}).items())))
            if key not in self._by_shaders:
                self._by_shaders[key] = super().get_program(vertex_shader, fragment_shader,
                                                            geometry_shader, defines)
            return self._by_shaders[key]

        def clear(self):
            super().clear()
            self._by_shaders = {}
    return OneContextPrograms()


_FILTERS = {"nearest": "GL_NEAREST", "bilinear": "GL_LINEAR"}
_WRAPS = {"repeat": "GL_REPEAT", "clamp": "GL_CLAMP_TO_EDGE", "mirror": "GL_MIRRORED_REPEAT"}


def _mesh(pyrender, mesh, material):
    """Colour: ``RenderFlags.FLAT`` writes the material's base colour unlit and without gamma, in 8
    bits (so colour is quantised to 1/255). pyrender's lit shading is PBR metallic-roughness with a
    1/2.2 gamma, not the course's Phong model: lit colour is not supported.
    """
    texture, uv = None, None
    if material.texture is not None:
        texture, uv = _texture(pyrender, material.texture), mesh.uv.astype(np.float32)
    gl_material = pyrender.MetallicRoughnessMaterial(baseColorFactor=[*material.color, 1.0],
                                                     baseColorTexture=texture, doubleSided=False)
    primitive = pyrender.Primitive(positions=mesh.vertices.astype(np.float32),
                                   indices=mesh.faces.astype(np.uint32), texcoord_0=uv,
                                   material=gl_material)
    return pyrender.Mesh([primitive])


def _face_coded_mesh(pyrender, mesh):
    """The mesh with unshared vertices, each face's three corners coloured with the 8-bit code
    of its index (``oracles.id_colours``), opaque, for the FLAT triangle pass."""
    corners = np.asarray(mesh.vertices, np.float32)[np.asarray(mesh.faces, np.int64)]
    codes = ids_to_rgb(np.arange(len(mesh.faces)))
    colours = np.repeat(np.c_[codes, np.full(len(codes), 255, np.uint8)], 3, axis=0)
    material = pyrender.MetallicRoughnessMaterial(baseColorFactor=[1.0, 1.0, 1.0, 1.0],
                                                  doubleSided=False)
    primitive = pyrender.Primitive(positions=corners.reshape(-1, 3),
                                   indices=np.arange(3 * len(corners), dtype=np.uint32).reshape(
                                       -1, 3), color_0=colours, material=material)
    return pyrender.Mesh([primitive])


def _texture(pyrender, texture):
    """A pyrender texture of the scene's image: 8-bit texels rounded to the nearest step, rows
    as given (pyrender flips them on upload), the scene's filter for both magnification and
    minification, and its wrap on both axes.

    Textures (SHADE-04): the material's image becomes ``baseColorTexture`` and the mesh's uv
    ``texcoord_0``; ``flat.frag`` draws ``baseColorFactor * texture(base_color_texture, uv_0)``
    with no sRGB conversion (the lit ``mesh.frag`` would convert the texel from sRGB), which is the
    reference's unlit ``C * texel``. pyrender flips the image rows on upload (``np.flip(source,
    axis=0)``), so its t = 0 is the image's bottom row, the scene's v = 0: uv pass unchanged.
    pyrender stores textures in 8 bits and would truncate a float image (``np.array(texture *
    255.0, dtype=np.uint8)``): the adapter rounds the texels to the nearest step itself and hands
    pyrender uint8 RGBA with an opaque alpha (4 bytes a texel: pyrender leaves GL's unpack
    alignment at 4, which skews RGB rows of a width not a multiple of 4), so a texel is within half
    a step of the scene's. The sampler's ``magFilter = minFilter = GL_NEAREST`` or ``GL_LINEAR``
    (pyrender's default minification, ``GL_LINEAR_MIPMAP_LINEAR``, would read its mipmaps:
    replaced), wraps ``GL_REPEAT``, ``GL_CLAMP_TO_EDGE``, ``GL_MIRRORED_REPEAT``. A textured mesh
    without uv is refused by the scene loader already. Transparency is not mapped (pyrender sorts
    and blends whole meshes): not supported; nor is a clip region (CLIP-06: pyrender has no scissor
    or stencil).
    """
    from OpenGL import GL
    gl_filter = getattr(GL, _FILTERS[texture.filter])
    gl_wrap = getattr(GL, _WRAPS[texture.wrap])
    sampler = pyrender.Sampler(magFilter=gl_filter, minFilter=gl_filter, wrapS=gl_wrap,
                               wrapT=gl_wrap)
    texels = np.round(np.clip(texture.image, 0.0, 1.0) * 255.0).astype(np.uint8)
    # RGBA, opaque: 4 bytes a texel keep every row 4-byte aligned, GL's default unpack
    # alignment, which pyrender leaves as it is (an RGB image 6 texels wide is read skewed)
    texels = np.dstack([texels, np.full(texels.shape[:2], 255, np.uint8)])
    return pyrender.Texture(source=texels, source_channels="RGBA", sampler=sampler)


def local_matrix(steps) -> np.ndarray:
    """``parent_from_node`` from a node's steps, with ``trimesh.transformations``.

    Steps multiply in the order written (the last acts first); angles are degrees in the scene
    and radians for trimesh; ``rotate`` turns counter-clockwise about its axis seen from the tip.

    >>> local_matrix([("translate", (1.0, 0.0, 0.0)), ("rotate_z", 90.0)]).round(12) @ [1, 0, 0, 1]
    array([1., 1., 0., 1.])
    """
    from trimesh import transformations as tt
    axes = {"rotate_x": (1, 0, 0), "rotate_y": (0, 1, 0), "rotate_z": (0, 0, 1)}
    matrix = np.eye(4)
    for kind, value in steps:
        if kind == "translate":
            step = tt.translation_matrix(value)
        elif kind == "scale":
            step = np.diag([*value, 1.0])      # trimesh's scale_matrix is uniform or one axis
        elif kind in axes:
            step = tt.rotation_matrix(np.radians(value), axes[kind])
        elif kind == "rotate":
            axis, degrees = value
            # trimesh normalises the axis by its norm, whose square underflows to 0 for an axis
            # as short as 1e-200 (or overflows): divided by its largest component first, any
            # non-zero axis has a norm in [1, sqrt(3)], and the direction is the same.
            axis = np.asarray(axis, dtype=np.float64)
            step = tt.rotation_matrix(np.radians(degrees), axis / np.max(np.abs(axis)))
        elif kind == "matrix":
            step = np.array(value, dtype=np.float64)
        else:
            raise NotSupported(f"pyrender adapter: unknown transform step {kind!r}")
        matrix = matrix @ step
    return matrix


def float32_range_problem(matrix: np.ndarray) -> str | None:
    """Why pyrender's float32 node matrices cannot hold ``matrix``, or None: an entry that is
    not zero must be a normal float32 (magnitude in [1.2e-38, 3.4e38]); a uniform scale of
    1e-300 becomes 0 there, and its decomposition divides by a norm that underflows.

    >>> float32_range_problem(np.diag([1e-300, 1e-300, 1e-300, 1.0]))
    "an entry of 1e-300, outside float32's normal range [1.18e-38, 3.4e+38]"
    >>> float32_range_problem(np.diag([1e-30, 1e-30, 1e-30, 1.0])) is None
    True
    """
    magnitudes = np.abs(matrix[matrix != 0])
    if magnitudes.size == 0:
        return None
    worst = next((m for m in (magnitudes.min(), magnitudes.max())
                  if not FLOAT32.tiny <= m <= FLOAT32.max), None)
    if worst is None:
        return None
    return (f"an entry of {worst:.3g}, outside float32's normal range "
            f"[{FLOAT32.tiny:.3g}, {FLOAT32.max:.3g}]")


def _trs_node(pyrender, node: Node, mesh):
    """A pyrender node for ``node``, or NotSupported where pyrender's TRS cannot hold its matrix.

    pyrender keeps node matrices in float32 (its shaders' uniforms): a local matrix past
    float32's range is refused with the entry (:func:`float32_range_problem`). The TRS
    decomposition runs with numpy's floating-point errors raised, so that nothing leaks to
    the console as a RuntimeWarning: an error there is this node's NotSupported.

    TRS only: pyrender's ``Node.matrix`` setter decomposes the matrix into translation, rotation (a
    quaternion of the column-normalised 3x3) and per-axis scale, and ``Node.matrix`` returns their
    product T R S, so a local matrix that is not of that form (a shear: a non-uniform scale written
    before a rotation in one node's steps, a ``matrix`` step with shear, a mirror) is drawn as
    another transform. The adapter re-reads the node's matrix and raises NotSupported, naming the
    node, where it differs (``TRS_TOLERANCE``). A shear built along a path (a rotated child of a
    non-uniformly scaled parent) is fine: pyrender multiplies full 4x4 matrices along the path.
    The float32 range (a uniform scale of 1e-300 is refused) and the ``rotate`` axis (divided by
    its largest component, :func:`local_matrix`) are checked above.
    """
    local = local_matrix(node.steps)
    why = f"pyrender nodes hold translation, rotation and scale only: node {node.name!r}"
    outside = float32_range_problem(local)
    if outside:
        raise NotSupported(f"pyrender holds node matrices in float32: node {node.name!r}: "
                           f"its local matrix has {outside}")
    if np.array_equal(local[:3, :3], np.eye(3)) and np.array_equal(local[3], (0, 0, 0, 1)):
        # A translation (or nothing): the node from its translation, the decomposition's own
        # result, without decomposing (an eigen-decomposition a node: a chain of 10,000 nodes
        # took 3.5 s a pass).
        return pyrender.Node(name=node.name, translation=local[:3, 3], mesh=mesh)
    try:
        with np.errstate(divide="raise", invalid="raise", over="raise", under="ignore"):
            gl_node = pyrender.Node(name=node.name, matrix=local, mesh=mesh)
    except ValueError as exc:        # the decomposed quaternion is not unit: not a rotation
        raise NotSupported(f"{why} has a sheared or projective local matrix ({exc})") from None
    except FloatingPointError as exc:
        raise NotSupported(f"{why}: its TRS decomposition fails in float64 ({exc})") from None
    error = np.max(np.abs(gl_node.matrix - local))
    if not error <= TRS_TOLERANCE * max(1.0, np.max(np.abs(local))):
        raise NotSupported(f"{why} has a local matrix with shear or a mirror (pyrender would "
                           f"draw it off by {error:.3g})")
    return gl_node


def _check_float32_reach(gl_scene, nodes, camera, scene: Scene):
    """NotSupported, with the bound, where pyrender's float32 transforms may place a projected
    corner farther than ``oracles.float32_reach.TOLERANCE_PX`` from its exact position (the
    matrices and positions are pyrender's own: its poses, its camera, its primitives).

    float32: pyrender's vertex shader transforms in float32; a scene whose projected corners
    float32 may misplace by more than 1/256 px (the harness's edge band) is refused with the bound
    (``oracles.float32_reach``: its form is the reference's own, with float32's epsilon).
    """
    from oracles.float32_reach import TOLERANCE_PX, worst_error_px
    view = np.linalg.inv(gl_scene.get_pose(gl_scene.main_camera_node))
    drawn = [(gl_node, primitive) for _, gl_node in nodes for primitive in gl_node.mesh.primitives]
    instances = ((gl_scene.get_pose(gl_node), p.positions, _faces(p)) for gl_node, p in drawn)
    error, where = worst_error_px(instances, view,
                                  camera.get_projection_matrix(scene.width, scene.height),
                                  scene.camera.near if scene.camera.type == "perspective" else 1.0,
                                  scene.width, scene.height)
    if not error <= TOLERANCE_PX:
        raise NotSupported(f"pyrender transforms in float32: a projected corner of node "
                           f"{drawn[where][0].name!r} may be off by {error:.3g} px, over "
                           f"{TOLERANCE_PX:g} px (the harness's edge band); bring the geometry "
                           f"nearer the view")


def _faces(primitive) -> np.ndarray:
    """A pyrender primitive's triangles as (F, 3) vertex indices (consecutive vertices when it
    has no index buffer)."""
    if primitive.indices is None:
        return np.arange(len(primitive.positions)).reshape(-1, 3)
    return np.asarray(primitive.indices).astype(np.int64).reshape(-1, 3)


def _camera_pose(position, target, up) -> np.ndarray:
    """pyrender's camera pose ``world_from_camera``: a look-at of this adapter's own.

    Columns: the camera's axes in world coordinates, then its position. +Z points back from the
    target to the eye (the camera looks along -Z), +X = up x Z (to the right), +Y = Z x X.

    >>> _camera_pose((3, 0, 0), (0, 0, 0), (0, 1, 0)).round(12).tolist()   # looking along -X
    [[0.0, -0.0, 1.0, 3.0], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    """
    eye = np.asarray(position, dtype=np.float64)
    back = eye - np.asarray(target, dtype=np.float64)
    back /= np.linalg.norm(back)
    right = np.cross(np.asarray(up, dtype=np.float64), back)
    right /= np.linalg.norm(right)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, np.cross(back, right), back, eye
    return pose


def _explicit_camera(pyrender, projection: np.ndarray, near: float, far: float):
    """A pyrender camera whose projection matrix is given (pyrender's Camera is abstract in
    ``get_projection_matrix`` alone; znear, zfar only serve its depth read-back)."""
    class ExplicitCamera(pyrender.Camera):
        def get_projection_matrix(self, width=None, height=None):
            return projection.copy()
    return ExplicitCamera(znear=near, zfar=far)


def default_platform() -> str:
    """``osmesa`` where libOSMesa can be loaded, else ``egl``."""
    import ctypes.util
    return "osmesa" if ctypes.util.find_library("OSMesa") else "egl"


def _affine_from_perspective_depth(perspective_depth: np.ndarray, near: float, far: float,
                                   ndc_from_camera: np.ndarray) -> np.ndarray:
    """Undo pyrender's perspective linearisation and apply the camera's own depth row (affine
    in eye z: orthographic, oblique); 0 (background) stays 0.

    Depth: pyrender linearises its 24-bit depth buffer into positive eye z and writes 0 for the
    background; the adapter turns 0 into inf. pyrender applies the perspective formula ``d = 2 n f
    / (f + n - z_ndc (f - n))`` whatever the camera, so for an orthographic or oblique camera the
    adapter inverts it back to z_ndc and applies the camera's own projection matrix's depth row
    (affine in eye z: ``oracles.projections.affine_depth``).
    """
    d = perspective_depth.astype(np.float64)
    hit = d > 0
    z_ndc = (far + near - 2 * near * far / np.where(hit, d, 1.0)) / (far - near)
    return np.where(hit, affine_depth(z_ndc, ndc_from_camera), 0.0)
