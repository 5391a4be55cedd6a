"""Oracle: VTK 9 (OpenGL2 backend) through pyvista, offscreen on EGL (or OSMesa).

VTK's conventions and the conversions this adapter makes, each stated in full where the
adapter makes it and pinned in ``tests/oracles/test_vtk_oracle.py``; the measured facts they
rest on are in docs/oracles.md (VTK):

- Window: EGL chosen before VTK is imported (no X display), caches kept in the work tree
  (``VtkOracle._import``); one window kept between renders and emptied, because it holds the
  compiled shaders (``VtkOracle._emptied_plotter``); no MSAA, no FXAA, no headlight
  (``VtkOracle._plotter``).
- float32: a scene VTK's float32 vertex buffers may misplace by more than 1/256 px is refused
  with the bound (``_check_float32_reach``, ``oracles.float32_reach``).
- Camera: VTK's look-at, vertical view angle, parallel scale; an oblique projection passed as
  an explicit matrix (``VtkOracle._camera``).
- Scene graph: the adapter walks the scene itself (``oracles.traversal``); each occurrence gets
  a ``vtkTransform`` of its own (``node_transform``), a node reached twice two actors sharing
  one ``PolyData``.
- Depth: the window z-buffer read and linearised by the adapter (``_linear_depth``).
- Depth test: VTK's is ``GL_LEQUAL`` (its renderer expects it), so an exact depth tie goes to
  the last triangle drawn, not the first: a known divergence (docs/oracles.md).
- Ids: a second pass, unlit, each actor's id + 1 in 24 bits of colour (``VtkOracle.render``);
  triangle ids: a third pass of per-cell colour codes (``_face_codes``).
- Colour: 8-bit RGB divided by 255 (``_read_rgb``).
- Lighting: VTK's per-fragment Phong (reflection vector), onto which the course's model is
  mapped: ambient and emission folded into the property (``_lit``, ``total_ambient``), each
  light a scene light (``_vtk_light``). Specular under an orthographic camera is a known
  divergence (VTK's viewer is at the camera position).
- Shading: flat with face normals; Gouraud and Phong both lit per fragment from VTK's own
  point normals (``_smooth_polydata``, ``VtkOracle._actors``): Gouraud's vertex colours are a
  known divergence.
- Faces: back faces culled, counter-clockwise front; transparency, textures, lights' own
  ambient and attenuation, Blinn-Phong and the infinite viewer are refused
  (``_refuse_unmapped``).
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from oracles.base import NotSupported
from oracles.id_colours import id_to_rgb, ids_to_rgb, rgb_to_id
from oracles.projections import affine_depth, oblique_projection
from oracles.traversal import mesh_key, walk
from reference_impl.framebuffer import RenderResult
from reference_impl.scene.model import Node, Scene

_ROOT = Path(__file__).resolve().parent.parent

# VTK makes a light a spot only for a cone angle strictly under 90 degrees (at 90 it lights the
# whole sphere, as a point light: a 90-degree spot lit the floor behind it, 233/255 off); the
# course's half-angle may be 90 (a hemisphere).
MAX_SPOT_CONE_DEG = 90.0 - 1e-4


class VtkOracle:
    name = "vtk"
    capabilities = frozenset({"depth", "ids", "unlit-color", "lit-color", "flat", "perspective",
                              "orthographic", "oblique", "ambient", "directional", "point", "spot"})

    def __init__(self, window: str | None = None, triangle_ids: bool = True):
        self.window = window or os.environ.get("VTK_DEFAULT_OPENGL_WINDOW") or "vtkEGLRenderWindow"
        self.triangle_pass = triangle_ids     # False: no triangle pass (a timing of the rest)
        self._open = None                     # the plotter kept between renders

    def _import(self):
        """pyvista, imported with ``VTK_DEFAULT_OPENGL_WINDOW`` set first to
        ``vtkEGLRenderWindow`` (unless the environment chose, e.g. ``vtkOSOpenGLRenderWindow``
        for OSMesa), so no X display is ever opened (without it pyvista first tries an X window
        and warns "bad X server connection"). ``MESA_SHADER_CACHE_DISABLE=true`` keeps Mesa out
        of ``~/.cache``, and ``MPLCONFIGDIR`` (default ``<work tree>/.cache/matplotlib``) keeps
        the font cache of the matplotlib that pyvista imports inside the work tree. VTK itself
        writes no cache."""
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", self.window)
        os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
        # pyvista imports matplotlib, which writes a font cache into ~/.cache and ~/.config.
        os.environ.setdefault("MPLCONFIGDIR", str(_ROOT / ".cache" / "matplotlib"))
        import pyvista
        return pyvista

    def available(self) -> tuple[bool, str]:
        try:
            pv = self._import()
            plotter = self._plotter(pv, 8, 6, (0.0, 0.0, 0.0))
            plotter.add_mesh(pv.Triangle([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]]),
                             color="white", lighting=False)
            plotter.render_window.Render()
            seen = np.count_nonzero(_read_rgb(plotter.render_window, 8, 6))
            window = plotter.render_window.GetClassName()
            plotter.close()
            if not seen:
                return False, f"VTK rendered an empty image on {window}"
        except Exception as exc:  # any import or context failure means "cannot render here"
            return False, (f"VTK cannot render offscreen on {self.window}: "
                           f"{type(exc).__name__}: {exc}")
        import vtkmodules
        return True, f"vtk {vtkmodules.__version__} / pyvista {pv.__version__} on {window}"

    def render(self, scene: Scene) -> RenderResult:
        pv = self._import()
        camera = scene.camera
        if camera.type not in self.capabilities:
            raise NotSupported(f"VTK has no {camera.type} camera")
        _refuse_unmapped(scene)
        width, height = scene.width, scene.height
        plotter = self._emptied_plotter(pv, width, height, scene.background)
        try:
            direct = [light for light in scene.lights if light.type != "ambient"]
            for light in direct:
                plotter.renderer.AddLight(_vtk_light(pv, light))
            actors = self._actors(pv, plotter, scene, has_direct_light=bool(direct))
            self._camera(plotter, camera, width / height)
            _check_float32_reach(pv, plotter, actors, scene)
            plotter.render_window.Render()
            color = _read_rgb(plotter.render_window, width, height).astype(np.float32) / 255.0
            depth = _linear_depth(_read_z(plotter.render_window, width, height), camera,
                                  width / height)
            # second pass: lighting off, ambient 0, diffuse 1 and the diffuse colour encoding
            # id + 1 in 24 bits (background black decodes to -1); VTK's unlit output is
            # ambient * ambient_colour + diffuse * diffuse_colour, written exactly in 8 bits
            for index, actor in actors:
                _unlit(actor.GetProperty(), np.array(id_to_rgb(index), np.float64) / 255.0)
            plotter.renderer.SetBackground(0.0, 0.0, 0.0)
            plotter.render_window.Render()
            ids = rgb_to_id(_read_rgb(plotter.render_window, width, height))
            triangle_ids = None
            faces = [len(scene.meshes[mesh_key(node)].faces) for node in _drawn_nodes(scene)]
            if self.triangle_pass and all(_face_codes(actor, count)
                                          for (_, actor), count in zip(actors, faces)):
                # third pass: each face's code
                plotter.render_window.Render()
                triangle_ids = rgb_to_id(_read_rgb(plotter.render_window, width, height))
        except NotSupported:
            raise               # refused before drawing: the window is as the next render needs
        except BaseException:
            self.close()        # the next render starts from a new window
            raise
        return RenderResult(color, depth.astype(np.float32), ids, triangle_ids=triangle_ids)

    def close(self) -> None:
        """Close the window kept between renders (the next render opens a new one)."""
        if self._open is not None:
            self._open.close()
            self._open = None

    def _emptied_plotter(self, pv, width: int, height: int, background):
        """The kept plotter with nothing of the last scene in it, or a new one.

        One ``pyvista.Plotter`` per adapter, emptied before each render (actors, lights, a new
        ``vtkCamera``, size and background set anew), because the window holds VTK's shader
        cache: a new window compiles every shader program again on llvmpipe (about 0.1 s a
        pass; 4 ms a pass in a warm window). A test pins that renders through one window equal
        fresh windows' to the bit, and after another oracle's OSMesa context in the same
        process; a render that raises closes the window."""
        if self._open is None:
            self._open = self._plotter(pv, width, height, background)
            return self._open
        from vtkmodules.vtkRenderingCore import vtkCamera
        plotter = self._open
        plotter.renderer.clear_actors()
        plotter.renderer.remove_all_lights()
        plotter.renderer.SetActiveCamera(vtkCamera())
        plotter.renderer.SetBackground(*background)
        plotter.render_window.SetSize(width, height)
        # Another oracle in this process (GL, pyrender) may have made its OSMesa context current
        # since: Mesa's dispatch then follows it, while glvnd still holds this EGL context as
        # current and would skip making it current again. Released first, the switch is real.
        plotter.render_window.ReleaseCurrent()
        plotter.render_window.SetForceMakeCurrent()
        plotter.render_window.MakeCurrent()
        return plotter

    def _plotter(self, pv, width: int, height: int, background):
        """A new offscreen plotter, ``lighting='none'`` (no light kit) and no automatic light
        creation, two-sided lighting off (the reference lights front faces only). VTK's default
        8x MSAA shifts depth and blends edges, so ``disable_anti_aliasing()`` and FXAA off:
        coverage is sampled at pixel centres, as in the reference."""
        plotter = pv.Plotter(off_screen=True, lighting="none", window_size=(width, height))
        plotter.disable_anti_aliasing()
        plotter.render_window.SetMultiSamples(0)
        renderer = plotter.renderer
        renderer.SetUseFXAA(False)
        renderer.SetAutomaticLightCreation(False)
        renderer.SetTwoSidedLighting(False)
        renderer.SetBackground(*background)
        renderer.SetUseDepthPeeling(False)
        return plotter

    def _actors(self, pv, plotter, scene: Scene, has_direct_light: bool):
        ambient = total_ambient(scene.lights)
        polydata, actors = {}, []

        def enter(node: Node, parent):
            return node_transform(node.steps, parent)

        for index, node, world in walk(scene.root, enter):
            smooth, key = node.shading in ("gouraud", "phong"), mesh_key(node)
            if smooth:       # vertex normals of the world-space mesh, as the reference's
                data = _smooth_polydata(pv, scene.meshes[key], world)
            elif key not in polydata:       # one PolyData per mesh: real instancing
                polydata[key] = _polydata(pv, scene.meshes[key])
            actor = plotter.add_mesh(data if smooth else polydata[key], scalars=None,
                                     smooth_shading=False, show_scalar_bar=False,
                                     reset_camera=False)
            actor.GetMapper().SetScalarVisibility(False)
            if not smooth:
                actor.SetUserTransform(world)
            material = scene.materials[node.material]
            prop = actor.GetProperty()
            prop.SetBackfaceCulling(True)
            prop.SetFrontfaceCulling(False)
            if node.shading == "unlit":
                _unlit(prop, material.color)
            else:
                _lit(prop, material, ambient, has_direct_light)
                if smooth:      # VTK's Gouraud and Phong both light each fragment
                    prop.SetInterpolationToPhong()
            actors.append((index, actor))
        return actors

    def _camera(self, plotter, camera, aspect: float):
        """VTK's own look-at from the scene camera's position (``SetPosition``), target
        (``SetFocalPoint``) and up (``SetViewUp``); ``view_angle`` is the vertical field of view
        in degrees; ``clipping_range`` is (near, far). Orthographic cameras use
        ``parallel_projection`` with ``parallel_scale = ymag`` (half-height).

        Oblique cameras (VIEW-04): VTK's view transform as above, and the projection given
        explicitly (``SetExplicitProjectionTransformMatrix`` with
        ``SetUseExplicitProjectionTransformMatrix(True)``) as the matrix of
        ``oracles.projections.oblique_projection``. VTK uses that matrix as it is, for any
        aspect and depth range (``GetProjectionTransformMatrix(aspect, nearz, farz)`` returns it
        unchanged), so it must map to OpenGL's NDC, z in [-1, 1], as the adapter's matrix does.
        VTK's own oblique camera (``SetObliqueAngles``, a shear about the focal plane) gives the
        same matrix: a test pins it."""
        vtk_camera = plotter.renderer.GetActiveCamera()
        vtk_camera.SetPosition(*camera.position)
        vtk_camera.SetFocalPoint(*camera.target)
        vtk_camera.SetViewUp(*camera.up)
        vtk_camera.SetClippingRange(camera.near, camera.far)
        if camera.type == "perspective":
            vtk_camera.SetParallelProjection(False)
            vtk_camera.SetUseHorizontalViewAngle(False)
            vtk_camera.SetViewAngle(camera.yfov_deg)
        else:
            vtk_camera.SetParallelProjection(True)
            vtk_camera.SetParallelScale(camera.ymag)
        if camera.type == "oblique":
            from vtkmodules.vtkCommonMath import vtkMatrix4x4
            matrix = vtkMatrix4x4()
            matrix.DeepCopy(oblique_projection(camera, aspect).ravel().tolist())
            vtk_camera.SetExplicitProjectionTransformMatrix(matrix)
            vtk_camera.SetUseExplicitProjectionTransformMatrix(True)


def _check_float32_reach(pv, plotter, actors, scene: Scene):
    """NotSupported, with the bound, where VTK's float32 vertex buffers and transforms may place
    a projected corner farther than ``oracles.float32_reach.TOLERANCE_PX`` from its exact
    position; VTK's own matrices (each actor's, the camera's view and projection) and its
    mappers' points and triangles."""
    from oracles.float32_reach import TOLERANCE_PX, worst_error_px
    vtk_camera = plotter.renderer.GetActiveCamera()

    def array(matrix) -> np.ndarray:
        return np.array([[matrix.GetElement(r, c) for c in range(4)] for r in range(4)])

    def instance(actor):
        data = pv.wrap(actor.GetMapper().GetInput())
        return (array(actor.GetMatrix()), np.asarray(data.points, np.float64),
                np.asarray(data.faces).reshape(-1, 4)[:, 1:])
    error, where = worst_error_px(
        (instance(actor) for _, actor in actors), array(vtk_camera.GetViewTransformMatrix()),
        array(vtk_camera.GetProjectionTransformMatrix(scene.width / scene.height, -1, 1)),
        scene.camera.near if scene.camera.type == "perspective" else 1.0,
        scene.width, scene.height)
    if not error <= TOLERANCE_PX:
        name = [node.name for _, node, _ in walk(scene.root, lambda node, parent: None)][where]
        raise NotSupported(f"VTK draws in float32: a projected corner of node {name!r} may be "
                           f"off by {error:.3g} px, over {TOLERANCE_PX:g} px (the harness's "
                           f"edge band); bring the geometry nearer the view")


def node_transform(steps, parent=None):
    """The ``vtkTransform`` of one occurrence: its parent's matrix, then the node's steps.

    VTK's default PreMultiply mode multiplies each new step on the right (``M = M @ step``), so
    calling the steps in the order written gives ``world_from_parent @ step_1 @ ... @ step_k``:
    the last step acts first, as in the scene format. The steps are ``Concatenate``,
    ``Translate``, ``RotateX``/``Y``/``Z``, ``RotateWXYZ`` and ``Scale``; the actor takes the
    transform as its ``UserTransform``.

    >>> t = node_transform([("translate", (1.0, 0.0, 0.0)), ("rotate_z", 90.0)])
    >>> [round(x, 12) for x in t.TransformPoint(1.0, 0.0, 0.0)]
    [1.0, 1.0, 0.0]
    """
    from vtkmodules.vtkCommonMath import vtkMatrix4x4
    from vtkmodules.vtkCommonTransforms import vtkTransform
    transform = vtkTransform()
    transform.PreMultiply()
    if parent is not None:
        transform.Concatenate(parent.GetMatrix())
    for kind, value in steps:
        if kind == "translate":
            transform.Translate(*value)
        elif kind == "scale":
            transform.Scale(*value)
        elif kind == "rotate_x":
            transform.RotateX(value)
        elif kind == "rotate_y":
            transform.RotateY(value)
        elif kind == "rotate_z":
            transform.RotateZ(value)
        elif kind == "rotate":
            axis, degrees = value
            transform.RotateWXYZ(degrees, *axis)      # VTK normalises the axis
        elif kind == "matrix":
            matrix = vtkMatrix4x4()
            matrix.DeepCopy([x for row in value for x in row])    # row-major, as the scene's
            transform.Concatenate(matrix)
        else:
            raise NotSupported(f"VTK adapter: unknown transform step {kind!r}")
    return transform


def total_ambient(lights) -> np.ndarray:
    """Ia of the course's ambient term: the scene's ambient lights, colour times intensity,
    summed (what the adapter folds into VTK's ambient colour).

    >>> from reference_impl.scene.model import Light
    >>> total_ambient([Light("ambient", (1.0, 0.5, 0.0), 0.5), Light("point", position=(0, 0, 1)),
    ...                Light("ambient", (0.0, 0.0, 1.0), 0.25)]).tolist()
    [0.5, 0.25, 0.25]
    """
    total = np.zeros(3)
    for light in lights:
        if light.type == "ambient":
            total += np.asarray(light.color, dtype=np.float64) * light.intensity
    return total


def _refuse_unmapped(scene: Scene):
    """Scene features this adapter does not map (yet): VTK would draw something else silently.

    Its specular is Phong's reflection vector; lights' own ambient, attenuation, textures,
    transparency, an infinite viewer and a clip region (CLIP-06) are not passed to VTK.
    """
    if scene.clip_region is not None:
        raise NotSupported("the image's clip region (CLIP-06) is not mapped to VTK")
    for light in scene.lights:
        if any(light.ambient) or tuple(light.attenuation) != (1.0, 0.0, 0.0):
            raise NotSupported("a light's own ambient or attenuation is not mapped to VTK")
    for _, node, _ in walk(scene.root, lambda node, parent: None):
        material = scene.materials[node.material]
        if material.texture is not None or material.transparency > 0:
            raise NotSupported(f"material {material.name!r}: textures and transparency are "
                               "not mapped to VTK")
        if node.shading != "unlit" and material.specular > 0 and (
                material.specular_model != "phong" or scene.camera.viewer != "local"):
            raise NotSupported("VTK's specular is Phong's reflection vector seen from the "
                               "camera position")


def _polydata(pv, mesh):
    """The mesh as VTK triangles, with its face normals as cell normals (flat shading)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    corners = mesh.vertices[mesh.faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
    cells = np.hstack([np.full((len(mesh.faces), 1), 3), mesh.faces]).ravel()
    data = pv.PolyData(mesh.vertices.astype(np.float64), cells)
    vtk_normals = numpy_to_vtk(np.ascontiguousarray(normals, np.float32), deep=True)
    vtk_normals.SetName("Normals")
    data.GetCellData().SetNormals(vtk_normals)      # normals, not scalars: nothing colour-mapped
    return data


def _smooth_polydata(pv, mesh, world):
    """The mesh in world space with point normals computed by VTK itself (vtkPolyDataNormals:
    the normalised sum of the unit normals of the polygons around each point, no splitting
    at sharp edges, no reorientation), so that the vertex normals are VTK's, not the reference's.
    VTK moves the vertices to world space first (vtkTransformFilter with the
    occurrence's transform) because the course averages world-space face normals (under a
    non-uniform scale that differs from transforming object normals)."""
    from vtkmodules.vtkFiltersCore import vtkPolyDataNormals
    from vtkmodules.vtkFiltersGeneral import vtkTransformFilter
    cells = np.hstack([np.full((len(mesh.faces), 1), 3), mesh.faces]).ravel()
    moved = vtkTransformFilter()    # VTK 9.7 folds vtkTransformPolyDataFilter into it
    moved.SetInputData(pv.PolyData(mesh.vertices.astype(np.float64), cells))
    moved.SetTransform(world)
    moved.SetOutputPointsPrecision(1)      # vtkAlgorithm::DOUBLE_PRECISION
    normals = vtkPolyDataNormals()
    normals.SetInputConnection(moved.GetOutputPort())
    normals.SetSplitting(False)
    normals.SetConsistency(False)
    normals.SetAutoOrientNormals(False)
    normals.SetComputePointNormals(True)
    normals.SetComputeCellNormals(False)
    normals.Update()
    return pv.wrap(normals.GetOutput())


def _drawn_nodes(scene: Scene) -> list[Node]:
    """The nodes of the drawn occurrences, in the order of ``_actors``."""
    return [node for _, node, _ in walk(scene.root, lambda node, parent: None)]


# Faces one actor may code: 24 bits of colour hold the index + 1, 0 is the background.
MAX_CODED_FACES = (1 << 24) - 1


def _face_codes(actor, faces: int) -> bool:
    """Make the actor draw each cell in the 8-bit colour coding its index (``oracles.id_colours``),
    unlit: a ``triangle_codes`` cell array shown as direct scalars (no lookup table), the cell's
    colour taken as the diffuse colour of an unlit property (ambient 0, diffuse 1), so each
    fragment is the code exactly. False where the actor's cells are not the mesh's faces one to
    one (a filter that changed their number) or too many to code: no triangle ids then.

    VTK's cells are the mesh's faces in order (``vtkPolyDataNormals`` keeps them, checked by
    their count), so the code is the face's index; without MSAA or FXAA each pixel holds one
    cell's code exactly. ``VtkOracle(triangle_ids=False)`` leaves the pass out (for the speed
    benchmarks)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    mapper = actor.GetMapper()
    data = mapper.GetInput()
    if data.GetNumberOfCells() != faces or faces > MAX_CODED_FACES:
        return False
    codes = numpy_to_vtk(ids_to_rgb(np.arange(faces)), deep=True)
    codes.SetName("triangle_codes")
    data.GetCellData().AddArray(codes)
    mapper.SetScalarVisibility(True)
    mapper.SetScalarModeToUseCellFieldData()
    mapper.SelectColorArray("triangle_codes")
    mapper.SetColorModeToDirectScalars()
    mapper.Modified()
    _unlit(actor.GetProperty(), (1.0, 1.0, 1.0))
    return True


def _lit(prop, material, ambient, has_direct_light: bool):
    """The course's material on VTK's lit property (the tests pin it against
    ``reference_impl.shading.lighting.illuminate``).

    VTK computes, per fragment, ``ambient * ambient_colour + diffuse_colour * sum_l diffuse *
    L_l max(0, N.l) + specular_colour * sum_l specular * L_l sign(N.l) max(0, R.V)^power``
    with ``L_l = light diffuse colour * intensity`` and ``R = reflect(-l, N)`` (Phong's
    reflection vector, not Blinn's half vector); a light behind the face gives neither diffuse
    nor specular. ``V`` points from the fragment to the camera position, with parallel
    projection too (the course's orthographic viewer is at infinity): a known divergence of
    specular under an orthographic camera, left as VTK draws it.

    The mapping: VTK's OpenGL2 shader ignores lights' ambient colours, so the whole ambient and
    emission term goes into the property, ``ambient = 1``, ``ambient_colour = E + pa * Ia *
    C`` (``Ia``: :func:`total_ambient`); ``diffuse = pd``, ``diffuse_colour = C``;
    ``specular = ps``, ``specular_colour = white``, ``specular_power = n``. Without any direct
    light VTK drops to its unlit shader, which adds ``diffuse * diffuse_colour`` unlit: then
    ``diffuse = specular = 0``, the course's empty sum.

    Flat shading (SHADE-01) is ``interpolation='flat'`` with explicit per-cell normals (the
    face normals), so every fragment of a face has the face normal; VTK still evaluates the
    light and view vectors per fragment, where the course's flat shading evaluates the whole
    model once at the facet's centre: for point and spot lights, and for specular seen in
    perspective, VTK's colour varies across a face."""
    colour = np.asarray(material.color, float)
    prop.SetLighting(True)
    prop.SetInterpolationToFlat()
    prop.SetAmbient(1.0)
    prop.SetAmbientColor(*(np.asarray(material.emission) + material.ambient * ambient * colour))
    prop.SetDiffuse(material.diffuse if has_direct_light else 0.0)
    prop.SetDiffuseColor(*colour)
    prop.SetSpecular(material.specular if has_direct_light else 0.0)
    prop.SetSpecularColor(1.0, 1.0, 1.0)
    prop.SetSpecularPower(material.shininess)


def _unlit(prop, colour):
    """Lighting off, ambient 0, diffuse 1: VTK writes ``colour`` itself (unlit nodes, the id
    passes)."""
    prop.SetLighting(False)
    prop.SetInterpolationToFlat()
    prop.SetAmbient(0.0)
    prop.SetDiffuse(1.0)
    prop.SetSpecular(0.0)
    prop.SetDiffuseColor(*(float(c) for c in colour))


def _vtk_light(pv, light):
    """One scene light (world coordinates) as a ``vtkLight``: ``diffuse_colour =
    specular_colour = colour``, ``intensity``, no ambient colour, attenuation (1, 0, 0) =
    none, as in the course.

    Directional: not positional, ``position = -d`` and ``focal_point = 0`` (VTK's direction is
    focal point minus position: where light goes). Point: positional, ``cone_angle = 180``
    (VTK treats any cone angle >= 90 as no spot; its default is 30). Spot: positional,
    ``focal_point = position + d``, ``cone_angle = cutoff_deg`` (VTK's cone angle is the
    half-angle), ``exponent``: VTK's factor is ``cos(alpha)^exponent`` inside the cone and 0
    outside, the course's, with a hard edge; a cone of 90 degrees or more is no cone at all, so
    a 90-degree cutoff is passed as :data:`MAX_SPOT_CONE_DEG`."""
    from vtkmodules.vtkRenderingCore import vtkLight
    vtk_light = vtkLight()
    vtk_light.SetLightTypeToSceneLight()
    vtk_light.SetColor(*light.color)               # sets diffuse and specular colours
    vtk_light.SetAmbientColor(0.0, 0.0, 0.0)
    vtk_light.SetIntensity(light.intensity)
    vtk_light.SetAttenuationValues(1.0, 0.0, 0.0)
    if light.type == "directional":
        vtk_light.SetPositional(False)
        vtk_light.SetPosition(*(-np.asarray(light.direction, float)))
        vtk_light.SetFocalPoint(0.0, 0.0, 0.0)
    else:
        vtk_light.SetPositional(True)
        vtk_light.SetPosition(*light.position)
        if light.type == "spot":
            vtk_light.SetFocalPoint(*(np.asarray(light.position) + light.direction))
            vtk_light.SetConeAngle(min(light.cutoff_deg, MAX_SPOT_CONE_DEG))
            vtk_light.SetExponent(light.exponent)
        else:
            vtk_light.SetFocalPoint(*(np.asarray(light.position) + (0.0, 0.0, -1.0)))
            vtk_light.SetConeAngle(180.0)
    return vtk_light


def _read_rgb(window, width: int, height: int) -> np.ndarray:
    """The back buffer's RGB as uint8 (H, W, 3), row 0 at the top.

    VTK writes linear values (no gamma, no tone mapping), rounded to the nearest 1/255 step; a
    float read (``GetRGBAPixelData``) gives values on the same grid, within 8e-6: the
    framebuffer is 8 bits a channel."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
    pixels = vtkUnsignedCharArray()
    window.GetPixelData(0, 0, width - 1, height - 1, 0, pixels, 0)
    return vtk_to_numpy(pixels).reshape(height, width, 3)[::-1].copy()


def _read_z(window, width: int, height: int) -> np.ndarray:
    """The window z-buffer (w in [0, 1]) as float64 (H, W), row 0 at the top."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkFloatArray
    z = vtkFloatArray()
    window.GetZbufferData(0, 0, width - 1, height - 1, z)
    return vtk_to_numpy(z).reshape(height, width)[::-1].astype(np.float64)


def _linear_depth(window_z: np.ndarray, camera, aspect: float = 1.0) -> np.ndarray:
    """Positive eye z from window z; the cleared value 1 (nothing drawn) becomes inf.

    The window z-buffer (``GetZbufferData``, w in [0, 1], row 0 at the bottom, flipped by
    :func:`_read_z`) is linearised with ``z_ndc = 2 w - 1``: perspective ``d = 2 n f / (f + n -
    z_ndc (f - n))``, orthographic ``d = n + w (f - n)``, oblique from the explicit matrix's
    depth row (affine in eye z, ``oracles.projections.affine_depth``). pyvista's
    ``get_image_depth`` does the same but returns negative z and NaN, resets the clipping range
    unless told not to, and calls any depth within ``np.isclose`` of the far plane
    background."""
    near, far = camera.near, camera.far
    hit = window_z < 1.0
    z_ndc = 2.0 * window_z - 1.0
    if camera.type == "orthographic":
        depth = near + window_z * (far - near)
    elif camera.type == "oblique":
        depth = affine_depth(z_ndc, oblique_projection(camera, aspect))
    else:
        depth = 2.0 * near * far / (far + near - z_ndc * (far - near))
    return np.where(hit, depth, np.inf)
