"""A small numpy rasteriser, judged by cg-conformance as a third-party oracle, with one flaw.

It is written from the scene format's conventions alone (docs/conventions.md of cg-conformance):
look-at viewing, OpenGL's projections (eye looking along -z, NDC z in [-1, 1]), the oblique
projection as a shear about the picture plane through the camera's target then orthographic,
the viewport with row 0 at the top and pixel centres at +0.5, homogeneous clipping against the
near and far planes, back faces culled (counter-clockwise is front), the depth test strict so
that the first triangle drawn wins a tie, ids numbering the occurrences of drawn nodes depth
first. Only the data types come from cg-conformance (``reference_impl.scene.model``,
``RenderResult``) and its ``NotSupported``; nothing of its reference renderer is used.

The planted flaw: the depth written at each pixel is the corners' eye depths interpolated
linearly in screen space, not perspective-correctly (``1 / sum(l / d)`` with screen weights
``l``). The visibility test itself compares NDC z, which is affine in screen space and so
exact: coverage and which surface is seen stay right; the depth read back is wrong wherever a
perspective camera sees a triangle whose corners lie at different depths. Orthographic and
oblique projections are affine, and there screen-space interpolation is exact.

As a subject (``conformance run --subject example``) it also provides two 2D functions of the
subject protocol (``screen_depth.drawing``): a correct line, and a circle with a second planted
flaw (its octants stop one step before the diagonal).

>>> import numpy as np
>>> from reference_impl.scene.model import Camera, Material, Mesh, Node, Scene
>>> mesh = Mesh("t", np.array([[-1.0, -1, 0], [1, -1, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
>>> scene = Scene(8, 8, Camera("orthographic", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0)),
...               Node("root", children=[Node("t", mesh="t")]), {"t": mesh},
...               {"default": Material()})
>>> result = ScreenDepthRenderer().render(scene)
>>> int((result.ids == 0).sum()), float(result.depth[4, 4])
(32, 5.0)
"""
from __future__ import annotations

import math

import numpy as np

from oracles.base import NotSupported
from reference_impl.framebuffer import RenderResult
from reference_impl.scene.model import Camera, Node, Scene
from screen_depth import drawing

__version__ = "0.1.0"


class ScreenDepthRenderer:
    """The oracle ``example``: :func:`rasterise` behind the oracle protocol."""

    name = "example"
    # No "lit-color": it paints each surface in its material's base colour, so the harness
    # compares its colour with the reference's unlit render.
    capabilities = frozenset({"depth", "ids", "triangle-ids", "unlit-color", "perspective",
                              "orthographic", "oblique"})

    def available(self) -> tuple[bool, str]:
        """Always available: numpy is all it needs."""
        return True, f"screen-depth-example {__version__} (numpy {np.__version__})"

    def render(self, scene: Scene) -> RenderResult:
        """The render of ``scene``; a clip region, a transparent or a textured material is
        refused (painting the base colour there would be a fake answer)."""
        if scene.clip_region is not None:
            raise NotSupported("screen-depth-example has no clip region (CLIP-06)")
        for material in scene.materials.values():
            if material.transparency > 0:
                raise NotSupported(f"material {material.name!r}: screen-depth-example blends "
                                   f"nothing (transparency)")
            if material.texture is not None:
                raise NotSupported(f"material {material.name!r}: screen-depth-example has no "
                                   f"textures (SHADE-04)")
        return rasterise(scene)

    # The 2D functions of cg-conformance's subject protocol (``run --subject example``).
    def line(self, r0: int, c0: int, r1: int, c1: int):
        """:func:`screen_depth.drawing.line`."""
        return drawing.line(r0, c0, r1, c1)

    def circle_perimeter(self, r: int, c: int, radius: int):
        """:func:`screen_depth.drawing.circle_perimeter` (with its planted flaw)."""
        return drawing.circle_perimeter(r, c, radius)


def view_matrix(camera: Camera) -> np.ndarray:
    """``eye_from_world`` of a look-at camera: the eye at the origin looking along -z.

    >>> cam = Camera("perspective", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    >>> (view_matrix(cam) @ [0, 0, 0, 1]).tolist()
    [0.0, 0.0, -5.0, 1.0]
    """
    eye, target = np.asarray(camera.position, float), np.asarray(camera.target, float)
    forward = (target - eye) / np.linalg.norm(target - eye)
    side = np.cross(forward, camera.up)
    side /= np.linalg.norm(side)
    up = np.cross(side, forward)
    rotation = np.array([side, up, -forward])
    matrix = np.eye(4)
    matrix[:3, :3], matrix[:3, 3] = rotation, -rotation @ eye
    return matrix


def projection_matrix(camera: Camera, aspect: float) -> np.ndarray:
    """``clip_from_eye`` of the camera's projection (OpenGL's; ``aspect`` = width / height).

    >>> cam = Camera("orthographic", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0), near=1.0, far=3.0)
    >>> (projection_matrix(cam, 1.0) @ [0, 0, -3, 1]).tolist()
    [0.0, 0.0, 1.0, 1.0]
    """
    near, far = camera.near, camera.far
    if camera.type == "perspective":
        f = 1.0 / math.tan(math.radians(camera.yfov_deg) / 2)
        return np.array([[f / aspect, 0, 0, 0], [0, f, 0, 0],
                         [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
                         [0, 0, -1, 0]])
    orthographic = np.array([[1 / (camera.ymag * aspect), 0, 0, 0], [0, 1 / camera.ymag, 0, 0],
                             [0, 0, -2 / (far - near), -(far + near) / (far - near)],
                             [0, 0, 0, 1]])
    if camera.type == "orthographic":
        return orthographic
    # Oblique: a point t = depth - focus behind the picture plane moves t L (cos a, sin a) on
    # the screen, L = 1 / tan(oblique angle) (cavalier 1, cabinet 1/2), then orthographic.
    angle = camera.oblique_angle_deg
    length = 0.0 if angle == 90 else 1 / math.tan(math.radians(angle))
    direction = math.radians(camera.oblique_direction_deg)
    dx, dy = length * math.cos(direction), length * math.sin(direction)
    focus = math.dist(camera.position, camera.target)
    shear = np.array([[1, 0, -dx, -dx * focus], [0, 1, -dy, -dy * focus], [0, 0, 1, 0],
                      [0, 0, 0, 1]], float)
    return orthographic @ shear


def pixel_matrix(camera: Camera, width: int, height: int) -> np.ndarray:
    """``pixel_from_eye`` (3 x 4): homogeneous pixel coordinates (x w, y w, w) of an eye-space
    point, the projection and the viewport in one, built from the pixels a unit spans
    (``height / 2 ymag`` or ``height f / 2``) so that a vertex meant to land on a pixel centre
    lands there exactly (dividing by ``ymag`` first would round).

    >>> cam = Camera("orthographic", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0), ymag=24.0)
    >>> (pixel_matrix(cam, 64, 48) @ [-18.5, 3.5, -5.0, 1.0]).tolist()
    [13.5, 20.5, 1.0]
    """
    half_w, half_h = width / 2, height / 2
    if camera.type == "perspective":
        scale = half_h / math.tan(math.radians(camera.yfov_deg) / 2)
        return np.array([[scale, 0, -half_w, 0], [0, -scale, -half_h, 0], [0, 0, -1, 0]])
    scale = height / (2 * camera.ymag)
    dx = dy = focus = 0.0
    if camera.type == "oblique":       # the shear of projection_matrix, in pixels
        angle = camera.oblique_angle_deg
        length = 0.0 if angle == 90 else 1 / math.tan(math.radians(angle))
        direction = math.radians(camera.oblique_direction_deg)
        dx, dy = length * math.cos(direction), length * math.sin(direction)
        focus = math.dist(camera.position, camera.target)
    return np.array([[scale, 0, -scale * dx, half_w - scale * dx * focus],
                     [0, -scale, scale * dy, half_h + scale * dy * focus], [0, 0, 0, 1]])


def occurrences(root: Node) -> list[tuple[np.ndarray, Node]]:
    """(world_from_node, node) of each occurrence of a node with a mesh: depth first, a node
    before its children, children in file order, a shared node once per path (its id is its
    index here).

    >>> leaf = Node("leaf", mesh="m")
    >>> root = Node("root", children=[Node("a", children=[leaf]), Node("b", children=[leaf])])
    >>> len(occurrences(root))
    2
    """
    found = []
    stack = [(root, np.eye(4))]
    while stack:
        node, parent = stack.pop()
        world = parent @ np.asarray(node.parent_from_node, float)
        if node.mesh is not None:
            found.append((world, node))
        stack.extend((child, world) for child in reversed(node.children))
    return found


def clip_polygon(corners: np.ndarray) -> np.ndarray:
    """``corners`` (N x K: clip z and w, then any attributes affine in eye space: pixel
    coordinates, eye depth) clipped to the near (z >= -w) and far (z <= w) planes,
    Sutherland-Hodgman; every column is interpolated along the cut edges alike.

    >>> clip_polygon(np.array([[-2, 1, 7], [0, 1, 7], [0, 1, 7.0]])).shape
    (4, 3)
    """
    for sign in (1.0, -1.0):        # near: w + z >= 0; far: w - z >= 0
        if len(corners) == 0:
            break
        distance = corners[:, 1] + sign * corners[:, 0]
        kept = []
        for i in range(len(corners)):
            j = (i + 1) % len(corners)
            if distance[i] >= 0:
                kept.append(corners[i])
            if (distance[i] >= 0) != (distance[j] >= 0):
                t = distance[i] / (distance[i] - distance[j])
                kept.append(corners[i] + t * (corners[j] - corners[i]))
        corners = np.array(kept).reshape(-1, corners.shape[1])
    return corners


class _Buffers:
    """The framebuffer being drawn: NDC z for the test, and what the render returns."""

    def __init__(self, width: int, height: int, background):
        self.width, self.height = width, height
        self.z = np.full((height, width), np.inf)
        self.depth = np.full((height, width), np.inf)
        self.ids = np.full((height, width), -1, np.int32)
        self.triangle_ids = np.full((height, width), -1, np.int32)
        self.color = np.empty((height, width, 3))
        self.color[:] = background

    def draw(self, screen: np.ndarray, z: np.ndarray, depth: np.ndarray, instance: int,
             face: int, colour) -> None:
        """One triangle: ``screen`` 3 x 2 pixel coordinates, ``z`` NDC z, ``depth`` eye
        depth at its corners. A centre on an edge is covered for a top or a left edge only."""
        area = _edge(screen[0], screen[1], screen[2])
        if area == 0:
            return
        if area < 0:                # one orientation (positive area) for the top-left rule
            order = [0, 2, 1]
            screen, z, depth, area = screen[order], z[order], depth[order], -area
        (x0, y0), (x1, y1), (x2, y2) = screen
        c0 = max(0, math.ceil(min(x0, x1, x2) - 0.5))
        c1 = min(self.width - 1, math.floor(max(x0, x1, x2) - 0.5))
        r0 = max(0, math.ceil(min(y0, y1, y2) - 0.5))
        r1 = min(self.height - 1, math.floor(max(y0, y1, y2) - 0.5))
        if c0 > c1 or r0 > r1:
            return
        x = np.arange(c0, c1 + 1)[None, :] + 0.5
        y = np.arange(r0, r1 + 1)[:, None] + 0.5
        # Each edge's function, positive inside; weight i is that of the edge facing corner i.
        inside = np.ones((len(y), x.shape[1]), bool)
        weights = []
        for a, b in ((1, 2), (2, 0), (0, 1)):
            (ax, ay), (bx, by) = screen[a], screen[b]
            w = (bx - ax) * (y - ay) - (by - ay) * (x - ax)
            # Positive area with y down: a top edge runs in +x along a row, a left edge upwards.
            top_left = (by == ay and bx > ax) or by < ay
            inside &= (w > 0) | ((w == 0) & top_left)
            weights.append(w / area)
        _, l1, l2 = weights
        # From corner 0, so that a triangle of one depth gives exactly that depth everywhere
        # (coplanar triangles then tie exactly, and the first drawn wins).
        fragment_z = z[0] + l1 * (z[1] - z[0]) + l2 * (z[2] - z[0])
        window = (slice(r0, r1 + 1), slice(c0, c1 + 1))
        wins = inside & (fragment_z < self.z[window])
        self.z[window][wins] = fragment_z[wins]
        # THE FLAW: eye depth interpolated in screen space (perspective-correct would be
        # 1 / (l0 / d0 + l1 / d1 + l2 / d2) for a perspective camera).
        self.depth[window][wins] = (depth[0] + l1 * (depth[1] - depth[0])
                                    + l2 * (depth[2] - depth[0]))[wins]
        self.ids[window][wins] = instance
        self.triangle_ids[window][wins] = face
        self.color[window][wins] = colour


def _edge(a, b, p) -> float:
    """Twice the signed area of (a, b, p) in pixel coordinates (y down): > 0 when ``p`` lies
    on the side of a -> b that a positive triangle's inside is."""
    return float((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]))


def rasterise(scene: Scene) -> RenderResult:
    """``scene``'s colour (base colours), depth, ids and triangle ids, every triangle of every
    occurrence drawn in order (the first drawn wins a tie of the strict depth test).

    >>> from reference_impl.scene.model import Material, Mesh
    >>> mesh = Mesh("t", np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 2, 1]]))
    >>> scene = Scene(4, 4, Camera("orthographic", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0)),
    ...               Node("root", children=[Node("t", mesh="t")]), {"t": mesh},
    ...               {"default": Material()})
    >>> int((rasterise(scene).ids >= 0).sum())        # clockwise: a back face, culled
    0
    """
    width, height = scene.width, scene.height
    eye_from_world = view_matrix(scene.camera)
    # Clip z and w (the near and far planes, NDC z for the depth test), the homogeneous pixel
    # coordinates and the eye depth: four rows of one matrix acting on each vertex.
    rows = np.vstack([projection_matrix(scene.camera, width / height)[2:],
                      pixel_matrix(scene.camera, width, height), [[0, 0, -1, 0]]])
    buffers = _Buffers(width, height, scene.background)
    for instance, (world, node) in enumerate(occurrences(scene.root)):
        mesh = scene.meshes[node.mesh]
        points = np.c_[mesh.vertices, np.ones(len(mesh.vertices))]
        corners = (points @ (rows @ eye_from_world @ world).T)[mesh.faces]      # F x 3 x 6
        colour = scene.materials[node.material].color
        for face, triangle in enumerate(corners):
            polygon = clip_polygon(triangle)
            if len(polygon) < 3:
                continue
            screen = polygon[:, 2:4] / polygon[:, 4:5]
            # Counter-clockwise in NDC (y up) is front: clockwise on the screen (y down), a
            # negative shoelace sum, which the clipped polygon keeps.
            x, y = screen[:, 0], screen[:, 1]
            if np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y) >= 0:
                continue
            z = polygon[:, 0] / polygon[:, 1]
            for k in range(1, len(polygon) - 1):          # a fan over the clipped polygon
                fan = [0, k, k + 1]
                buffers.draw(screen[fan], z[fan], polygon[fan, 5], instance, face, colour)
    return RenderResult(buffers.color.astype(np.float32), buffers.depth.astype(np.float32),
                        buffers.ids, triangle_ids=buffers.triangle_ids)
