"""Oracle: OpenGL's fixed-function pipeline (Mesa llvmpipe), through PyOpenGL on OSMesa or EGL.

OpenGL 1.x's lighting and shading is the course's model in production: per-vertex lighting with
emission, global and per-light ambient, Lambert diffuse, Blinn-Phong specular, attenuation, spot
lights, local or infinite viewer, flat and Gouraud shading, texture mapping, blending, scissor
and stencil. Mesa still implements it (the compatibility profile). The adapter receives the scene
as data and builds everything with GL's own API; what GL cannot draw raises ``NotSupported``.

GL's conventions and the conversions this adapter makes, each stated in full where the adapter
makes it and pinned in ``tests/oracles/test_opengl_fixed.py``; the measured facts they rest on
are in docs/oracles.md (OpenGL fixed function):

- Context: OSMesa or EGL, chosen before PyOpenGL is imported, drawing into the adapter's own
  framebuffer object (``OpenGLFixedOracle._gl``).
- Camera: ``glFrustum``, ``glOrtho``, an oblique shear, ``gluLookAt``; back faces culled,
  counter-clockwise front (``OpenGLFixedOracle._begin``).
- Precision: float32 matrices and lighting, 24-bit depth; scenes past 1/256 px or a depth step
  of 1e-4 are refused (``_check_float32_reach``, :data:`DEPTH_STEP_TOLERANCE`).
- Hierarchy: the adapter walks the scene with GL's matrix stack (``_traverse``).
- Lights and viewer: world-space GL lights, ambient lights summed into the light model, local
  or infinite viewer (``_lights``).
- Materials: GL materials, Blinn-Phong specular only (``OpenGLFixedOracle._material``).
- Shading: per-vertex lighting; flat shading by centroid fans, Gouraud with the adapter's
  vertex normals; Phong is not fixed-function (``_NodeArrays``).
- Colour sum and textures: separate specular colour, ``GL_MODULATE``, float textures
  (``OpenGLFixedOracle._texture``).
- Transparency: sorted back to front and blended (``OpenGLFixedOracle._colour_pass``); clip
  regions by scissor or stencil (``OpenGLFixedOracle._clip_region``).
- Readback: 8-bit colour, depth linearised (``_linear_depth``); ids and triangle ids in passes
  of their own (``OpenGLFixedOracle._id_pass``, ``OpenGLFixedOracle._triangle_pass``).
"""
from __future__ import annotations

import ctypes
import itertools
import os

import numpy as np

from oracles.base import NotSupported
from oracles.id_colours import id_to_rgb, ids_to_rgb, rgb_to_id
from reference_impl.framebuffer import RenderResult
from reference_impl.scene.model import Node, Scene

MAX_SHININESS = 128.0        # GL_SHININESS must lie in [0, 128] (GL 2.1, table 2.11)
MAX_SPOT_EXPONENT = 128.0    # GL_SPOT_EXPONENT likewise
PLATFORMS = ("osmesa", "egl")
# Faces one node may code in the triangle pass: 24 bits of colour hold the index + 1.
MAX_CODED_FACES = (1 << 24) - 1

_WRAPS = {"repeat": "GL_REPEAT", "clamp": "GL_CLAMP_TO_EDGE", "mirror": "GL_MIRRORED_REPEAT"}
_FILTERS = {"nearest": "GL_NEAREST", "bilinear": "GL_LINEAR"}


class OpenGLFixedOracle:
    name = "opengl"
    capabilities = frozenset({"depth", "ids", "unlit-color", "lit-color", "flat", "gouraud",
                              "perspective", "orthographic", "oblique", "ambient", "directional",
                              "point", "spot", "attenuation", "blinn-phong", "emission",
                              "texture", "transparency", "clip-region"})

    def __init__(self, platform: str | None = None, triangle_ids: bool = True):
        self.platform = platform or os.environ.get("PYOPENGL_PLATFORM") or "osmesa"
        self.triangle_pass = triangle_ids     # False: no triangle pass (a timing of the rest)
        self._context = None

    # ------------------------------------------------------------------ context
    def _gl(self):
        """Context: ``PYOPENGL_PLATFORM`` is chosen before PyOpenGL is first imported (``osmesa``
        unless the environment chose, e.g. ``egl`` for Mesa >= 25.1, which removed OSMesa). On
        OSMesa the context is ``OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, None)`` ("4.5
        (Compatibility Profile)"); on EGL a compatibility-profile context without a surface, on the
        default display or else Mesa's surfaceless platform (``EGL_PLATFORM_SURFACELESS_MESA``).
        Either way the adapter draws into its own framebuffer object (RGBA8 colour, 24-bit depth +
        8-bit stencil), so both platforms have the same buffers. ``available()`` names the platform
        and GL version. ``MESA_SHADER_CACHE_DISABLE=true`` keeps Mesa out of ``~/.cache``.
        """
        os.environ.setdefault("PYOPENGL_PLATFORM", self.platform)
        os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
        from OpenGL import GL
        platform = os.environ["PYOPENGL_PLATFORM"]
        if platform not in PLATFORMS:
            raise NotSupported(f"PYOPENGL_PLATFORM={platform!r}: the adapter knows "
                               f"{', '.join(PLATFORMS)}")
        if self._context is None:
            self._context = _OSMesaContext() if platform == "osmesa" else _EGLContext()
        self._context.make_current()     # another adapter (pyrender) may have made its own
        return GL

    def available(self) -> tuple[bool, str]:
        try:
            GL = self._gl()
            version = GL.glGetString(GL.GL_VERSION).decode()
            renderer = GL.glGetString(GL.GL_RENDERER).decode()
            if "Compatibility" not in version and not version.startswith(("1.", "2.", "3.0")):
                return False, (f"GL {version} has no fixed-function pipeline "
                               f"(no compatibility profile)")
        except Exception as exc:  # any import or context failure means "cannot render here"
            return False, (f"OpenGL fixed-function cannot start on "
                           f"{os.environ.get('PYOPENGL_PLATFORM', self.platform)}: "
                           f"{type(exc).__name__}: {exc}")
        import OpenGL
        return True, (f"OpenGL {version} on {renderer}, {os.environ['PYOPENGL_PLATFORM']} "
                      f"(PyOpenGL {OpenGL.__version__})")

    # ------------------------------------------------------------------ render
    def render(self, scene: Scene) -> RenderResult:
        self._check(scene)
        GL = self._gl()
        width, height = scene.width, scene.height
        target = _Framebuffer(GL, width, height)
        try:
            self._begin(GL, scene)
            _check_float32_reach(GL, scene)
            _clear(GL, scene.background)
            self._clip_region(GL, scene)
            _lights(GL, scene)
            drawn = self._colour_pass(GL, scene)
            color = target.read_rgb().astype(np.float32) / 255.0
            _clear(GL, (0.0, 0.0, 0.0))
            self._id_pass(GL, drawn)
            ids = rgb_to_id(target.read_rgb())
            depth = _linear_depth(target.read_depth(), scene.camera)
            triangle_ids = None
            if self.triangle_pass and all(len(arrays.faces) <= MAX_CODED_FACES
                                          for _, _, arrays in drawn):
                _clear(GL, (0.0, 0.0, 0.0))
                self._triangle_pass(GL, drawn)
                triangle_ids = rgb_to_id(target.read_rgb())
        finally:
            for texture in getattr(self, "_textures", {}).values():
                GL.glDeleteTextures([texture])
            self._textures: dict[int, int] = {}     # id(texture) -> its GL texture name
            target.delete()
        return RenderResult(color, depth.astype(np.float32), ids, triangle_ids=triangle_ids)

    def _check(self, scene: Scene):
        direct = [light for light in scene.lights if light.type != "ambient"]
        if len(direct) > 8:
            raise NotSupported(f"{len(direct)} direct lights: GL_MAX_LIGHTS is 8")
        for light in direct:
            if light.type == "spot" and light.exponent > MAX_SPOT_EXPONENT:
                raise NotSupported(f"spot exponent {light.exponent} > GL's {MAX_SPOT_EXPONENT}")
        for node in _mesh_nodes(scene.root):
            material = scene.materials[node.material]
            if node.shading == "phong":
                raise NotSupported(f"node {node.name!r}: Phong shading lights each fragment, "
                                   "which the fixed-function pipeline cannot")
            if node.shading == "unlit":
                continue
            if material.shininess > MAX_SHININESS:
                raise NotSupported(f"material {material.name!r}: shininess {material.shininess}"
                                   f" > GL's {MAX_SHININESS}")
            if material.specular > 0 and direct:
                if material.specular_model != "blinn-phong":
                    raise NotSupported(f"material {material.name!r}: GL's specular term is "
                                       "Blinn-Phong's half vector, not Phong's reflection vector")
                if scene.camera.type == "oblique":
                    raise NotSupported("specular under an oblique camera: GL's viewer is the eye "
                                       "or +z, not the oblique projectors' direction")
            if material.texture is not None and any(material.emission):
                raise NotSupported(f"material {material.name!r}: GL_MODULATE would multiply "
                                   "the emission by the texture too")

    def _begin(self, GL, scene: Scene):
        """Projection, view matrix and the fixed state every pass shares.

        Camera: projection with ``glFrustum(-t a, t a, -t, t, n, f)``, ``t = n tan(yfov / 2)``;
        ``glOrtho(-ymag a, ymag a, -ymag, ymag, n, f)``; oblique: ``glOrtho`` times the scene's
        shear (``glMultTransposeMatrixd``): a point ``s = -z - focus`` behind the focus plane
        (focus: the distance from the camera to its target) shifts by ``s / tan(angle)`` along the
        screen direction ``oblique_direction_deg``. Modelview: ``gluLookAt`` (or, where GLU is
        missing, the same matrix built and loaded with ``glMultTransposeMatrixd``).

        Faces: ``GL_CULL_FACE`` with ``GL_BACK`` and ``GL_CCW``, as the reference.
        """
        camera, aspect = scene.camera, scene.width / scene.height
        GL.glViewport(0, 0, scene.width, scene.height)
        GL.glMatrixMode(GL.GL_PROJECTION)
        GL.glLoadIdentity()
        n, f = camera.near, camera.far
        if camera.type == "perspective":
            top = n * np.tan(np.radians(camera.yfov_deg) / 2)
            GL.glFrustum(-top * aspect, top * aspect, -top, top, n, f)
        else:
            GL.glOrtho(-camera.ymag * aspect, camera.ymag * aspect, -camera.ymag, camera.ymag,
                       n, f)
            if camera.type == "oblique":
                GL.glMultTransposeMatrixd(_oblique_shear(camera))
        GL.glMatrixMode(GL.GL_MODELVIEW)
        GL.glLoadIdentity()
        _look_at(GL, camera)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthFunc(GL.GL_LESS)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glEnable(GL.GL_CULL_FACE)
        GL.glCullFace(GL.GL_BACK)
        GL.glFrontFace(GL.GL_CCW)
        GL.glDisable(GL.GL_DITHER)
        GL.glDisable(GL.GL_BLEND)
        GL.glEnable(GL.GL_NORMALIZE)
        GL.glProvokingVertex(GL.GL_FIRST_VERTEX_CONVENTION)
        GL.glLightModeli(GL.GL_LIGHT_MODEL_TWO_SIDE, GL.GL_FALSE)
        local = camera.type == "perspective" and camera.viewer == "local"
        GL.glLightModeli(GL.GL_LIGHT_MODEL_LOCAL_VIEWER, GL.GL_TRUE if local else GL.GL_FALSE)

    def _clip_region(self, GL, scene: Scene):
        """CLIP-06 during conversion: a scissor rectangle or a stencil mask (see ``clip``).

        Clip regions (CLIP-06): ``glScissor`` for a rectangle, the stencil buffer for a polygon.
        """
        region = getattr(scene, "clip_region", None)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glDisable(GL.GL_STENCIL_TEST)
        if region is None:
            return
        if region.kind == "rectangle":
            c0, r0, c1, r1 = (int(v) for v in region.rectangle)
            GL.glEnable(GL.GL_SCISSOR_TEST)              # GL's rows count from the bottom
            GL.glScissor(c0, scene.height - r1, c1 - c0, r1 - r0)
            return
        _stencil_polygon(GL, scene, np.asarray(region.polygon, float))

    # ------------------------------------------------------------------ passes
    def _colour_pass(self, GL, scene: Scene):
        """Opaque nodes in traversal order, then transparent triangles back to front.

        Transparency (LIGHT-08): opaque nodes first; then every triangle of the transparent nodes,
        sorted back to front by the eye depth of its centroid, drawn with
        ``glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA)`` (``dst = t src + (1 - t) dst``, the
        course's formula) and ``glDepthMask(GL_FALSE)``. Each blend is rounded to 8 bits in the
        framebuffer.
        """
        drawn, see_through = [], []
        for node, modelview, index in _traverse(GL, scene.root):
            mesh, material = scene.meshes[node.mesh], scene.materials[node.material]
            arrays = _NodeArrays(mesh, modelview, node.shading)
            drawn.append((index, modelview, arrays))
            if material.transparency > 0:
                see_through.append((node, material, modelview, arrays))
                continue
            self._material(GL, scene, node, material)
            arrays.draw(GL, node.shading, arrays.all_faces)
        if see_through:
            GL.glEnable(GL.GL_BLEND)
            GL.glBlendFunc(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA)
            GL.glDepthMask(GL.GL_FALSE)
            order = sorted(((depth, k, face) for k, (_, _, _, arrays) in enumerate(see_through)
                            for face, depth in enumerate(arrays.centroid_depth)))
            # runs of consecutive triangles of one node share its state
            for k, run in itertools.groupby(order, key=lambda item: item[1]):
                node, material, modelview, arrays = see_through[k]
                GL.glLoadMatrixd(modelview.T)
                self._material(GL, scene, node, material)
                arrays.draw(GL, node.shading, np.array([face for _, _, face in run]))
            GL.glDepthMask(GL.GL_TRUE)
            GL.glDisable(GL.GL_BLEND)
        return drawn

    def _id_pass(self, GL, drawn):
        """Ids: a second pass of every node unlit, ``GL_FLAT``, no blending, no texture,
        ``glColor3ub`` encoding id + 1 in 24 bits, on black: 0 decodes to -1. Depth and ids are
        those of the nearest surface, transparent or not (the reference's contract).
        """
        GL.glDisable(GL.GL_LIGHTING)
        GL.glDisable(GL.GL_TEXTURE_2D)
        GL.glDisable(GL.GL_BLEND)
        for index, modelview, arrays in drawn:
            GL.glLoadMatrixd(modelview.T)
            GL.glColor3ub(*id_to_rgb(index))
            arrays.draw(GL, "unlit", arrays.all_faces)

    def _triangle_pass(self, GL, drawn):
        """Every node again as the id pass, each face in the colour coding its index in the
        mesh (a colour array, the same code at its three corners).

        Triangle ids (``RenderResult.triangle_ids``): a third pass, the id pass again with a colour
        array (``glColorPointer``, ``GL_UNSIGNED_BYTE``) giving each face's three corners the code
        of its index in the mesh (faces without area, which the adapter does not draw, keep their
        indices out of it), ``GL_FLAT``, lighting, texturing, blending and dithering off, into the
        RGBA8 target: each pixel holds one face's code exactly. ``OpenGLFixedOracle(
        triangle_ids=False)`` leaves the pass out (for the speed benchmarks).
        """
        GL.glDisable(GL.GL_LIGHTING)
        GL.glDisable(GL.GL_TEXTURE_2D)
        GL.glDisable(GL.GL_BLEND)
        for _, modelview, arrays in drawn:
            GL.glLoadMatrixd(modelview.T)
            arrays.draw(GL, "unlit", arrays.all_faces, codes=ids_to_rgb(arrays.face_index))

    def _material(self, GL, scene: Scene, node: Node, material):
        """Materials (``GL_FRONT_AND_BACK``): ``GL_EMISSION = E``, ``GL_AMBIENT = pa C``,
        ``GL_DIFFUSE = pd C`` with alpha ``1 - transparency``, ``GL_SPECULAR = ps``
        (white), ``GL_SHININESS = n`` (GL's range is [0, 128]: beyond, not supported).
        GL's specular is always Blinn-Phong, ``f (N . H)^n`` with ``H = normalize(L +
        V)`` and f = 1 only where ``N . L > 0`` (Mesa's LIT instruction): a material
        with ``specular_model = "phong"`` and ``ps > 0`` under a direct light is not
        supported. Unlit nodes draw ``glColor(C, alpha)`` with lighting off.
        """
        colour = np.asarray(material.color, float)
        alpha = 1.0 - material.transparency
        self._texture(GL, material)
        if node.shading == "unlit":
            GL.glDisable(GL.GL_LIGHTING)
            GL.glColor4d(*colour, alpha)
            return
        GL.glEnable(GL.GL_LIGHTING)
        face = GL.GL_FRONT_AND_BACK
        GL.glMaterialfv(face, GL.GL_EMISSION, [*material.emission, 1.0])
        GL.glMaterialfv(face, GL.GL_AMBIENT, [*(material.ambient * colour), 1.0])
        GL.glMaterialfv(face, GL.GL_DIFFUSE, [*(material.diffuse * colour), alpha])
        GL.glMaterialfv(face, GL.GL_SPECULAR, [material.specular] * 3 + [1.0])
        GL.glMaterialf(face, GL.GL_SHININESS, material.shininess)
        GL.glLightModeli(GL.GL_LIGHT_MODEL_COLOR_CONTROL,
                         GL.GL_SEPARATE_SPECULAR_COLOR if material.texture is not None
                         else GL.GL_SINGLE_COLOR)

    def _texture(self, GL, material):
        """Colour sum: one colour (``GL_SINGLE_COLOR``) for untextured materials: GL clamps each
        vertex's colour to [0, 1] and interpolates it. Textured (SHADE-04) lit materials use
        ``GL_SEPARATE_SPECULAR_COLOR`` and ``GL_MODULATE``: ``clamp(primary) * texel +
        clamp(specular)``, primary being ambient + diffuse (+ emission, which GL would modulate
        too: emission on a textured material is not supported). Textures are uploaded as
        ``GL_RGB32F`` (no 8-bit rounding of the image), rows bottom first (GL's t = 0 is the first
        row, the scene's v = 0 the image's bottom), ``GL_NEAREST`` or ``GL_LINEAR`` for both
        magnification and minification (no mipmaps), wraps ``GL_REPEAT``, ``GL_CLAMP_TO_EDGE``,
        ``GL_MIRRORED_REPEAT``. llvmpipe interpolates texture coordinates perspective-correctly.
        """
        if material.texture is None:
            GL.glDisable(GL.GL_TEXTURE_2D)
            return
        if not hasattr(self, "_textures"):
            self._textures = {}
        key = id(material.texture)
        if key not in self._textures:
            texture = material.texture
            name = GL.glGenTextures(1)
            GL.glBindTexture(GL.GL_TEXTURE_2D, name)
            image = np.ascontiguousarray(texture.image[::-1], np.float32)   # bottom row first
            GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
            GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_RGB32F, image.shape[1], image.shape[0],
                            0, GL.GL_RGB, GL.GL_FLOAT, image)
            gl_filter = getattr(GL, _FILTERS[texture.filter])
            gl_wrap = getattr(GL, _WRAPS[texture.wrap])
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, gl_filter)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAG_FILTER, gl_filter)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_S, gl_wrap)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_T, gl_wrap)
            self._textures[key] = name
        GL.glBindTexture(GL.GL_TEXTURE_2D, self._textures[key])
        GL.glTexEnvi(GL.GL_TEXTURE_ENV, GL.GL_TEXTURE_ENV_MODE, GL.GL_MODULATE)
        GL.glEnable(GL.GL_TEXTURE_2D)


def _check_float32_reach(GL, scene: Scene):
    """NotSupported, with the bound, where Mesa's float32 transforms may place a projected
    corner farther than ``oracles.float32_reach.TOLERANCE_PX`` from its exact position. The
    matrices are GL's own, read back (the projection, each node's modelview, from a walk of
    the matrix stack that draws nothing); the modelview stack is as it was after.

    Precision: Mesa keeps its matrix stacks and lighting in float32 (a product read back with
    ``glGetDoublev`` differs from double precision by about 1e-7). A scene whose projected corners
    float32 may misplace by more than 1/256 px (the harness's edge band) is refused with the bound
    (``oracles.float32_reach``, from GL's own matrices read back): past it Mesa drew a triangle
    reaching 1e8 around a 64 x 48 view with 1,152 of the view's 3,072 pixels. Depth is kept in 24
    bits: a scene whose drawn depths the buffer steps by more than 1e-4 of the depth
    (``DEPTH_STEP_TOLERANCE``, the harness's depth bound) is refused with the step.
    """
    from oracles.float32_reach import TOLERANCE_PX, worst_error_px
    projection = np.array(GL.glGetDoublev(GL.GL_PROJECTION_MATRIX), np.float64).reshape(4, 4).T
    found = [(node, modelview) for node, modelview, _ in _traverse(GL, scene.root)]
    error, where = worst_error_px(
        ((modelview, scene.meshes[node.mesh].vertices, scene.meshes[node.mesh].faces)
         for node, modelview in found), np.eye(4), projection,
        scene.camera.near if scene.camera.type == "perspective" else 1.0,
        scene.width, scene.height)
    _check_depth_steps(GL, scene, found)
    if not error <= TOLERANCE_PX:
        raise NotSupported(f"GL transforms in float32 (Mesa): a projected corner of node "
                           f"{found[where][0].name!r} may be off by {error:.3g} px, over "
                           f"{TOLERANCE_PX:g} px (the harness's edge band); bring the geometry "
                           f"nearer the view")


# The adapter's framebuffer keeps depth in 24 bits (see _Framebuffer).
DEPTH_BITS = 24
# The largest relative depth step the adapter lets through: the harness's depth bound
# (conformance.judging.compare's depth.max_rel, at most 1e-4), which a depth read back through a
# coarser step cannot meet wherever it falls. Measured with a square 3 units away (far 10):
# near 1e-3 predicts 1.8e-4 and GL read back 1.9e-4 (refused); near 1e-2 predicts 1.8e-5
# (drawn; read back 4e-7). The suite's largest step is 1.3e-6 (gl_gouraud_perspective).
DEPTH_STEP_TOLERANCE = 1e-4


def depth_step(near: float, far: float, depth: float, perspective: bool) -> float:
    """The relative step, at eye depth ``depth``, of a DEPTH_BITS window depth read back as eye
    z: ``2^-24 (f - n) z / (f n)`` for a perspective camera (window z is affine in 1 / z),
    ``2^-24 (f - n) / z`` for an affine one.

    >>> round(depth_step(1e-3, 10.0, 3.0, True), 6)
    0.000179
    """
    unit = 2.0 ** -DEPTH_BITS
    if perspective:
        return unit * (far - near) * depth / (far * near)
    return unit * (far - near) / depth


def _check_depth_steps(GL, scene: Scene, found):
    """NotSupported, with the step, where GL's 24-bit depth cannot hold the drawn geometry's
    depth within DEPTH_STEP_TOLERANCE: the worst place is the farthest drawn depth (a
    perspective camera) or the nearest (an affine one), inside [near, far]."""
    camera = scene.camera
    depths = [-(np.c_[scene.meshes[node.mesh].vertices,
                      np.ones(len(scene.meshes[node.mesh].vertices))] @ modelview.T)[:, 2]
              for node, modelview in found if len(scene.meshes[node.mesh].vertices)]
    if not depths:
        return
    every = np.clip(np.concatenate(depths), camera.near, camera.far)
    perspective = camera.type == "perspective"
    worst = float(every.max() if perspective else every.min())
    step = depth_step(camera.near, camera.far, worst, perspective)
    if not step <= DEPTH_STEP_TOLERANCE:
        raise NotSupported(f"GL's {DEPTH_BITS}-bit depth buffer steps by {step:.3g} of the depth "
                           f"at {worst:.3g} (near {camera.near:g}, far {camera.far:g}), over "
                           f"{DEPTH_STEP_TOLERANCE:g}; bring near and far closer together")


def _clear(GL, colour):
    """Clear colour and depth everywhere: glClear obeys the scissor, so it is lifted meanwhile
    (the course's clipping after conversion leaves the background outside the window)."""
    scissor = GL.glIsEnabled(GL.GL_SCISSOR_TEST)
    GL.glDisable(GL.GL_SCISSOR_TEST)
    GL.glClearColor(*colour, 1.0)
    GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
    if scissor:
        GL.glEnable(GL.GL_SCISSOR_TEST)


# ---------------------------------------------------------------------- scene graph
def _mesh_nodes(root: Node) -> list[Node]:
    """Nodes with a mesh, depth first in file order (the instance ids' order)."""
    found, stack = [], [root]
    while stack:
        node = stack.pop()
        if node.mesh is not None:
            found.append(node)
        stack.extend(reversed(node.children))
    return found


def _traverse(GL, root: Node):
    """Yield (node, camera_from_object as GL holds it, id) depth first, with GL's matrix stack.

    Entering a node pushes the modelview and applies the node's steps (:func:`_apply_steps`);
    leaving it (after its children) pops. A node shared by two parents (a DAG) is met once per
    path, and each meeting with a mesh is an occurrence with its own id: mesh-carrying nodes
    numbered depth first, a node before its children, children in file order (the scene
    format's contract). The stack of the walk is explicit (a deep hierarchy cannot exhaust
    Python's recursion limit); past GL's modelview stack depth, the saved matrix lives on a
    Python list instead and is reloaded with ``glLoadMatrixd``.

    Hierarchy: the adapter walks ``scene.root`` itself, depth first in file order, with GL's matrix
    stack: ``glPushMatrix``, then the node's transform steps (``node.steps``, the scene file's
    data) in the order written, each one GL call: ``glTranslated``, ``glScaled``,
    ``glRotated(degrees, axis)`` (``rotate_x/y/z`` about the unit axes), ``glMultMatrixd`` of a
    ``matrix`` step transposed (GL is column-major); ``glPopMatrix`` after the node's children.
    Past GL's stack depth (32) the matrix is kept on a Python list and reloaded with
    ``glLoadMatrixd``. The reference's ``parent_from_node`` is never read. Instance ids are
    mesh-carrying nodes numbered in that order, the scene format's definition.
    """
    limit = int(GL.glGetIntegerv(GL.GL_MAX_MODELVIEW_STACK_DEPTH))
    saved: list = []
    count = 0
    stack: list = [("enter", root, 0)]
    while stack:
        event, node, depth = stack.pop()
        if event == "leave":
            if depth < limit - 1:
                GL.glPopMatrix()
            else:
                GL.glLoadMatrixd(saved.pop())
            continue
        if depth < limit - 1:
            GL.glPushMatrix()
        else:
            saved.append(GL.glGetDoublev(GL.GL_MODELVIEW_MATRIX))
        _apply_steps(GL, node)
        if node.mesh is not None:
            modelview = np.array(GL.glGetDoublev(GL.GL_MODELVIEW_MATRIX),
                                 np.float64).reshape(4, 4).T
            yield node, modelview, count
            count += 1
        stack.append(("leave", node, depth))
        stack.extend(("enter", child, depth + 1) for child in reversed(node.children))


def _apply_steps(GL, node: Node):
    """The node's transform steps as GL calls, in the order written.

    Each call multiplies the modelview on the right (``M = M @ step``), so the last step acts
    first on the vertices, as in the scene format (``[A, B]`` means ``A @ B``). GL's
    ``glRotated`` turns counter-clockwise seen from the axis' tip and normalises the axis, as
    the scene format; a ``matrix`` step is row-major, which ``glMultMatrixd`` reads transposed
    (GL is column-major).
    """
    assert node.steps is not None, "Node.__post_init__ gives every node its steps"
    for kind, value in node.steps:
        if kind == "translate":
            GL.glTranslated(*value)
        elif kind == "scale":
            GL.glScaled(*value)
        elif kind in _AXES:
            GL.glRotated(value, *_AXES[kind])
        elif kind == "rotate":
            axis, degrees = value
            GL.glRotated(degrees, *axis)
        elif kind == "matrix":
            GL.glMultMatrixd(np.ascontiguousarray(np.asarray(value, np.float64).T))
        else:
            raise NotSupported(f"node {node.name!r}: unknown transform step {kind!r}")


_AXES = {"rotate_x": (1.0, 0.0, 0.0), "rotate_y": (0.0, 1.0, 0.0), "rotate_z": (0.0, 0.0, 1.0)}


class _NodeArrays:
    """A node's mesh as per-corner arrays for glDrawArrays, with the normals GL needs.

    Per-vertex lighting: GL lights the vertices (in eye space, with ``GL_NORMALIZE`` on) and
    interpolates the colours across a triangle, perspective-correctly on llvmpipe. Flat shading
    (SHADE-01): ``GL_FLAT`` colours a triangle with its provoking vertex's colour, the last vertex
    by default; the adapter sets ``glProvokingVertex(GL_FIRST_VERTEX_CONVENTION)`` and draws each
    triangle as the fan (m, a, b), (m, b, c), (m, c, a) around its centroid m, every vertex with
    the face normal: each piece's provoking vertex is m, so GL evaluates its own lighting once per
    facet at its centre, the course's flat shading ("au point milieu de la facette"). The pieces
    cover exactly the triangle's pixels (GL's fill rule gives each interior edge's pixels to one
    piece). Gouraud (SHADE-02): ``GL_SMOOTH``, vertex normals the normalised mean of the unit
    normals of the faces that share a vertex index (computed by the adapter in eye space, handed to
    GL as object normals ``M^T n`` so that GL's inverse-transpose gives them back), a vertex whose
    normals cancel takes its face's. Phong shading (per fragment) is not fixed-function: not
    supported.
    """

    def __init__(self, mesh, camera_from_object: np.ndarray, shading: str):
        corners = mesh.vertices[mesh.faces]                           # (F, 3, 3) object space
        eye = np.c_[mesh.vertices, np.ones(len(mesh.vertices))] @ camera_from_object.T
        eye = (eye[:, :3] / eye[:, 3:])[mesh.faces]
        cross = np.cross(eye[:, 1] - eye[:, 0], eye[:, 2] - eye[:, 0])
        length = np.linalg.norm(cross, axis=1, keepdims=True)
        keep = length[:, 0] > 0                 # zero-area faces cover nothing, light nothing
        self.faces = mesh.faces[keep]
        self.face_index = np.flatnonzero(keep)        # each drawn face's index in the mesh
        self.corners = corners[keep]
        face_normals = cross[keep] / length[keep]                     # eye space, unit
        self.centroid_depth = eye[keep].mean(axis=1)[:, 2]           # eye z: farther = smaller
        self.all_faces = np.arange(len(self.faces))
        corner_normals = np.repeat(face_normals[:, None], 3, axis=1)
        if shading == "gouraud":
            total = np.zeros((len(mesh.vertices), 3))
            for k in range(3):
                np.add.at(total, self.faces[:, k], face_normals)
            norm = np.linalg.norm(total, axis=1, keepdims=True)
            vertex = np.divide(total, norm, out=np.zeros_like(total), where=norm > 1e-12)
            smooth = vertex[self.faces]
            corner_normals = np.where(np.any(smooth != 0, axis=2, keepdims=True), smooth,
                                      corner_normals)
        # GL maps object normals by the inverse transpose of the modelview's 3x3: M^T n comes
        # back as n (then GL_NORMALIZE), whatever the node's scale or mirror.
        self.normals = corner_normals @ camera_from_object[:3, :3]
        self.uv = None if mesh.uv is None else mesh.uv[self.faces]

    def draw(self, GL, shading: str, faces: np.ndarray, codes: np.ndarray | None = None):
        """Draw ``faces``; ``codes`` (F, 3) uint8, one colour a face, as a colour array (the
        triangle pass: unlit, flat)."""
        corners, normals = self.corners[faces], self.normals[faces]
        uv = None if self.uv is None else self.uv[faces]
        if shading == "flat":       # a fan around each centroid, centroid first (provoking)
            corners, normals, uv = _centroid_fans(corners, normals, uv)
            GL.glShadeModel(GL.GL_FLAT)
        else:
            GL.glShadeModel(GL.GL_FLAT if shading == "unlit" else GL.GL_SMOOTH)
        positions = np.ascontiguousarray(corners.reshape(-1, 3), np.float64)
        GL.glEnableClientState(GL.GL_VERTEX_ARRAY)
        GL.glVertexPointer(3, GL.GL_DOUBLE, 0, positions)
        normal_array = np.ascontiguousarray(normals.reshape(-1, 3), np.float64)
        GL.glEnableClientState(GL.GL_NORMAL_ARRAY)
        GL.glNormalPointer(GL.GL_DOUBLE, 0, normal_array)
        if uv is not None:
            uv_array = np.ascontiguousarray(uv.reshape(-1, 2), np.float64)
            GL.glEnableClientState(GL.GL_TEXTURE_COORD_ARRAY)
            GL.glTexCoordPointer(2, GL.GL_DOUBLE, 0, uv_array)
        else:
            GL.glDisableClientState(GL.GL_TEXTURE_COORD_ARRAY)
        if codes is not None:
            colour_array = np.ascontiguousarray(np.repeat(codes[faces], 3, axis=0), np.uint8)
            GL.glEnableClientState(GL.GL_COLOR_ARRAY)
            GL.glColorPointer(3, GL.GL_UNSIGNED_BYTE, 0, colour_array)
        GL.glDrawArrays(GL.GL_TRIANGLES, 0, len(positions))
        GL.glDisableClientState(GL.GL_COLOR_ARRAY)
        GL.glDisableClientState(GL.GL_TEXTURE_COORD_ARRAY)
        GL.glDisableClientState(GL.GL_NORMAL_ARRAY)
        GL.glDisableClientState(GL.GL_VERTEX_ARRAY)


def _centroid_fans(corners, normals, uv):
    """Triangles (m, a, b), (m, b, c), (m, c, a) around each centroid m, m first."""
    def fan(values):
        centre = values.mean(axis=1)
        nxt = np.roll(values, -1, axis=1)
        return np.stack([np.repeat(centre[:, None], 3, axis=1), values, nxt], axis=2)
    normal_fans = np.repeat(normals[:, :1], 3, axis=1)               # the face normal
    normal_fans = np.stack([normal_fans] * 3, axis=2)
    return (fan(corners).reshape(-1, 3, 3), normal_fans.reshape(-1, 3, 3),
            None if uv is None else fan(uv).reshape(-1, 3, 2))


# ---------------------------------------------------------------------- camera, lights
def _look_at(GL, camera):
    try:
        from OpenGL import GLU
        GLU.gluLookAt(*camera.position, *camera.target, *camera.up)
    except Exception:  # no libGLU here: the same matrix, built as gluLookAt documents it
        GL.glMultTransposeMatrixd(_look_at_matrix(camera.position, camera.target, camera.up))


def _look_at_matrix(position, target, up) -> np.ndarray:
    """gluLookAt's matrix: rows s, u, -f (f towards the target, s = f x up), then -position."""
    f = np.subtract(target, position).astype(float)
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    rotation = np.eye(4)
    rotation[0, :3], rotation[1, :3], rotation[2, :3] = s, u, -f
    translation = np.eye(4)
    translation[:3, 3] = -np.asarray(position, float)
    return rotation @ translation


def _oblique_shear(camera) -> np.ndarray:
    """x += L cos(phi) s, y += L sin(phi) s with s = -z - focus and L = 1 / tan(angle)."""
    angle = camera.oblique_angle_deg
    length = 0.0 if angle == 90 else 1.0 / np.tan(np.radians(angle))
    phi = np.radians(camera.oblique_direction_deg)
    focus = float(np.linalg.norm(np.subtract(camera.target, camera.position)))
    shear = np.eye(4)
    for row, factor in ((0, np.cos(phi)), (1, np.sin(phi))):
        shear[row, 2] = -length * factor
        shear[row, 3] = -length * factor * focus
    return shear


def _lights(GL, scene: Scene):
    """Every light in world coordinates: the modelview holds the view matrix now.

    Lights (at most ``GL_MAX_LIGHTS`` = 8 direct ones), given while the modelview holds the view
    matrix, so in world coordinates: directional ``GL_POSITION = (-d, 0)``; point and spot ``(p,
    1)``; ``GL_DIFFUSE = GL_SPECULAR = colour * intensity``; ``GL_AMBIENT = ambient * intensity``
    (a light's own ambient, which GL attenuates and spots with the light, as the reference).
    Ambient lights are summed into ``GL_LIGHT_MODEL_AMBIENT`` (GL's default 0.2 grey is replaced).
    Spot: ``GL_SPOT_DIRECTION = d`` (normalised), ``GL_SPOT_CUTOFF = cutoff_deg`` (GL's cut-off is
    the half-angle, as the scene's, in [0, 90]; the factor is 0 outside, ``max(-L . d,
    0)^exponent`` inside or on the cone), ``GL_SPOT_EXPONENT = exponent`` (GL caps it at 128:
    beyond, not supported). Attenuation ``GL_CONSTANT/LINEAR/QUADRATIC_ATTENUATION = k0, k1, k2``:
    GL's ``1 / (k0 + k1 d + k2 d^2)``, unclamped, only for positional lights, exactly the scene's
    Fd. Two-sided lighting off: the back faces are culled anyway.

    Viewer: ``GL_LIGHT_MODEL_LOCAL_VIEWER`` true for a perspective camera with ``viewer = "local"``
    (V from the vertex to the eye), false otherwise (V = eye +z). Under a parallel projection the
    course's centre of projection is at infinity along the view axis, which is GL's infinite
    viewer; an oblique camera's lies along its projectors, which no GL viewer can express: specular
    under an oblique camera is not supported.
    """
    ambient = np.zeros(3)
    direct = []
    for light in scene.lights:
        if light.type == "ambient":
            ambient += np.asarray(light.color, float) * light.intensity
        else:
            direct.append(light)
    GL.glLightModelfv(GL.GL_LIGHT_MODEL_AMBIENT, [*ambient, 1.0])
    for index in range(8):
        GL.glDisable(GL.GL_LIGHT0 + index)
    for index, light in enumerate(direct):
        name = GL.GL_LIGHT0 + index
        radiance = np.asarray(light.color, float) * light.intensity
        GL.glLightfv(name, GL.GL_DIFFUSE, [*radiance, 1.0])
        GL.glLightfv(name, GL.GL_SPECULAR, [*radiance, 1.0])
        GL.glLightfv(name, GL.GL_AMBIENT, [*(np.asarray(light.ambient, float) * light.intensity),
                                           1.0])
        if light.type == "directional":
            GL.glLightfv(name, GL.GL_POSITION, [*(-np.asarray(light.direction, float)), 0.0])
        else:
            assert light.position is not None, "the loader gives a point or spot light its position"
            GL.glLightfv(name, GL.GL_POSITION, [*light.position, 1.0])
        k0, k1, k2 = light.attenuation if light.type in ("point", "spot") else (1.0, 0.0, 0.0)
        GL.glLightf(name, GL.GL_CONSTANT_ATTENUATION, k0)
        GL.glLightf(name, GL.GL_LINEAR_ATTENUATION, k1)
        GL.glLightf(name, GL.GL_QUADRATIC_ATTENUATION, k2)
        if light.type == "spot":
            axis = np.asarray(light.direction, float)
            GL.glLightfv(name, GL.GL_SPOT_DIRECTION, [*(axis / np.linalg.norm(axis))])
            GL.glLightf(name, GL.GL_SPOT_CUTOFF, light.cutoff_deg)
            GL.glLightf(name, GL.GL_SPOT_EXPONENT, light.exponent)
        else:
            GL.glLightf(name, GL.GL_SPOT_CUTOFF, 180.0)          # GL's "no spot"
            GL.glLightf(name, GL.GL_SPOT_EXPONENT, 0.0)
        GL.glEnable(name)


def _stencil_polygon(GL, scene: Scene, polygon: np.ndarray):
    """Draw a polygon given in pixel coordinates (x right, y down) into the stencil buffer with
    the parity trick (GL_INVERT over a fan: pixels covered an odd number of times are inside,
    the even-odd rule, for any simple or self-intersecting polygon), then keep only those."""
    GL.glClearStencil(0)
    GL.glClear(GL.GL_STENCIL_BUFFER_BIT)
    GL.glEnable(GL.GL_STENCIL_TEST)
    GL.glColorMask(GL.GL_FALSE, GL.GL_FALSE, GL.GL_FALSE, GL.GL_FALSE)
    GL.glDepthMask(GL.GL_FALSE)
    GL.glDisable(GL.GL_DEPTH_TEST)
    GL.glDisable(GL.GL_CULL_FACE)
    GL.glDisable(GL.GL_LIGHTING)
    GL.glStencilFunc(GL.GL_ALWAYS, 0, 1)
    GL.glStencilOp(GL.GL_KEEP, GL.GL_KEEP, GL.GL_INVERT)
    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glPushMatrix()
    GL.glLoadIdentity()
    GL.glOrtho(0, scene.width, scene.height, 0, -1, 1)      # pixel coordinates, y down
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glPushMatrix()
    GL.glLoadIdentity()
    GL.glBegin(GL.GL_TRIANGLES)
    for k in range(1, len(polygon) - 1):
        for x, y in (polygon[0], polygon[k], polygon[k + 1]):
            GL.glVertex2d(x, y)
    GL.glEnd()
    GL.glPopMatrix()
    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glPopMatrix()
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glColorMask(GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE)
    GL.glDepthMask(GL.GL_TRUE)
    GL.glEnable(GL.GL_DEPTH_TEST)
    GL.glEnable(GL.GL_CULL_FACE)
    GL.glStencilFunc(GL.GL_EQUAL, 1, 1)
    GL.glStencilOp(GL.GL_KEEP, GL.GL_KEEP, GL.GL_KEEP)


# ---------------------------------------------------------------------- buffers
class _Framebuffer:
    """An FBO with RGBA8 colour and 24-bit depth + 8-bit stencil, bound for drawing and reading."""

    def __init__(self, GL, width: int, height: int):
        self.GL, self.width, self.height = GL, width, height
        limit = int(GL.glGetIntegerv(GL.GL_MAX_RENDERBUFFER_SIZE))
        if max(width, height) > limit:
            raise NotSupported(f"{width}x{height}: GL's renderbuffers stop at {limit}")
        self.fbo = GL.glGenFramebuffers(1)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self.fbo)
        self.buffers = GL.glGenRenderbuffers(2)
        for buffer, fmt, attachment in ((self.buffers[0], GL.GL_RGBA8, GL.GL_COLOR_ATTACHMENT0),
                                        (self.buffers[1], GL.GL_DEPTH24_STENCIL8,
                                         GL.GL_DEPTH_STENCIL_ATTACHMENT)):
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, buffer)
            GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, fmt, width, height)
            GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, attachment, GL.GL_RENDERBUFFER, buffer)
        status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
        if status != GL.GL_FRAMEBUFFER_COMPLETE:
            self.delete()
            raise RuntimeError(f"framebuffer incomplete (status {status:#x})")
        GL.glDrawBuffer(GL.GL_COLOR_ATTACHMENT0)
        GL.glReadBuffer(GL.GL_COLOR_ATTACHMENT0)

    def read_rgb(self) -> np.ndarray:
        GL = self.GL
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        data = GL.glReadPixels(0, 0, self.width, self.height, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
        return np.frombuffer(data, np.uint8).reshape(self.height, self.width, 3)[::-1].copy()

    def read_depth(self) -> np.ndarray:
        GL = self.GL
        data = GL.glReadPixels(0, 0, self.width, self.height, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT)
        return np.asarray(data, np.float64).reshape(self.height, self.width)[::-1].copy()

    def delete(self):
        GL = self.GL
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
        GL.glDeleteRenderbuffers(2, self.buffers)
        GL.glDeleteFramebuffers(1, [self.fbo])


class _OSMesaContext:
    def __init__(self):
        from OpenGL import osmesa
        self.osmesa = osmesa
        self.context = osmesa.OSMesaCreateContextExt(osmesa.OSMESA_RGBA, 24, 0, 0, None)
        if not self.context:
            raise RuntimeError("OSMesaCreateContextExt failed")
        self.buffer = (ctypes.c_ubyte * 4)()      # 1x1: drawing goes to the adapter's FBO

    def make_current(self):
        from OpenGL import GL
        if not self.osmesa.OSMesaMakeCurrent(self.context, self.buffer, GL.GL_UNSIGNED_BYTE, 1, 1):
            raise RuntimeError("OSMesaMakeCurrent failed")


class _EGLContext:
    """A desktop-GL compatibility context without any window: Mesa's surfaceless platform (or
    the default display where one exists), no surface at all (EGL_KHR_surfaceless_context):
    drawing goes to the adapter's FBO."""

    SURFACELESS_MESA = 0x31DD          # EGL_PLATFORM_SURFACELESS_MESA

    def __init__(self):
        from OpenGL import EGL
        self.EGL = EGL
        major, minor = EGL.EGLint(), EGL.EGLint()
        self.display = None
        for display in self._displays(EGL):
            try:
                if display and EGL.eglInitialize(display, ctypes.pointer(major),
                                                 ctypes.pointer(minor)):
                    self.display = display
                    break
            except Exception:  # PyOpenGL raises EGLError for EGL_NOT_INITIALIZED: try the next
                continue
        if self.display is None:
            raise RuntimeError("no EGL display initialises (default, surfaceless)")
        # EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which a windowless display has no config
        # for; the pbuffer bit is only asked for to find a config, no pbuffer is made
        attributes = (EGL.EGLint * 5)(EGL.EGL_RENDERABLE_TYPE, EGL.EGL_OPENGL_BIT,
                                      EGL.EGL_SURFACE_TYPE, EGL.EGL_PBUFFER_BIT, EGL.EGL_NONE)
        config, count = EGL.EGLConfig(), EGL.EGLint()
        if not EGL.eglChooseConfig(self.display, attributes, ctypes.pointer(config), 1,
                                   ctypes.pointer(count)) or count.value < 1:
            raise RuntimeError("no EGL config renders desktop OpenGL")
        EGL.eglBindAPI(EGL.EGL_OPENGL_API)
        context_attributes = (EGL.EGLint * 3)(EGL.EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                              EGL.EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                              EGL.EGL_NONE)
        self.context = EGL.eglCreateContext(self.display, config, EGL.EGL_NO_CONTEXT,
                                            context_attributes)
        if not self.context:
            raise RuntimeError("eglCreateContext (compatibility profile) failed")

    def _displays(self, EGL):
        yield EGL.eglGetDisplay(EGL.EGL_DEFAULT_DISPLAY)
        address = EGL.eglGetProcAddress(b"eglGetPlatformDisplayEXT")
        if address:
            get_platform_display = ctypes.CFUNCTYPE(EGL.EGLDisplay, ctypes.c_int,
                                                    ctypes.c_void_p, ctypes.c_void_p)(address)
            yield get_platform_display(self.SURFACELESS_MESA, None, None)

    def make_current(self):
        EGL = self.EGL
        if not EGL.eglMakeCurrent(self.display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE,
                                  self.context):
            raise RuntimeError("eglMakeCurrent failed")


def _linear_depth(window_z: np.ndarray, camera) -> np.ndarray:
    """Positive eye z from window z; the cleared value 1 (nothing drawn) becomes inf.

    Readback: ``glReadPixels`` of RGB as ``GL_UNSIGNED_BYTE`` / 255 (8-bit: llvmpipe rounds to the
    nearest step), rows flipped to put row 0 at the top. Depth from the id pass as ``GL_FLOAT``
    window z in [0, 1], linearised: perspective ``d = 2 n f / (f + n - z_ndc (f - n))``, ``z_ndc =
    2 z - 1``; parallel ``d = n + z (f - n)``; the cleared 1 becomes inf.
    """
    near, far = camera.near, camera.far
    hit = window_z < 1.0
    if camera.type == "perspective":
        z_ndc = 2.0 * window_z - 1.0
        depth = 2.0 * near * far / (far + near - z_ndc * (far - near))
    else:
        depth = near + window_z * (far - near)
    return np.where(hit, depth, np.inf)
