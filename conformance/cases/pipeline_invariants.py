"""Cases: what the pipeline's framebuffer must hold whatever the renderer, judged exactly.

LIGHT-08's world triangles (``pipeline.world``) carry, beside each triangle's colour terms and
its t = 1 - transparency, the instance it belongs to and its index among its mesh's faces. Two
inputs of that stage no suite scene reaches, judged against the scene's definition:

- a scene with no object: every pixel shows the background, with no id and infinite depth
  (the course's framebuffer before anything is drawn);
- the face seen at each pixel (``triangle_ids``, and ``triangle_keys`` of the rasterised
  triangles): an orthographic view straight down onto a grid of faces in the plane z = 0,
  stored in a seeded random order after one degenerate face (no area: culled, or dropped by
  Gouraud shading before its normals, so the indices after it must not shift). Every pixel
  centre strictly inside a face
  must show that face's index in the mesh (exact integers: the corners are at multiples of
  16/3 pixels); a centre on an edge is left to the top-left rule. The same grid again after
  50,000 vertices no face uses, turned about z: the modelling transform goes through the
  vertices in blocks, and every face is in the second.

LIGHT-07's complete model as its own function (``extended.illuminate_attenuated``) against the
course's formula written out term by term. And LIGHT-01's degenerate point: a surface point at
a light's own position, which gets nothing of that light (no direction towards it), its own
ambient term included.
"""
from __future__ import annotations

import numpy as np

from conformance.judging.criteria import AtLeast, AtMost, Exact
from conformance.judging.measurement import Measurement
from conformance.registry import case
from reference_impl.pipeline import render
from reference_impl.scene.model import Camera, Light, Material, Mesh, Node, Scene

BACKGROUND = (0.25, 0.5, 0.75)
CAMERAS = {"orthographic": Camera("orthographic", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0), ymag=1.0),
           "perspective": Camera("perspective", (1.0, 2.0, 6.0), (0.0, 0.0, 0.0))}


@case("LIGHT-08", scene="a scene with no object, orthographic and perspective, 24x16, "
      f"background {BACKGROUND}", oracle="exact", metric="pixels.not_background",
      criterion=Exact(0), covers=("empty-scene",),
      description="LIGHT-08 a scene with no object: every pixel the background colour, no id, "
                  "infinite depth.")
def empty_scene_background(oracle) -> Measurement:
    wrong = 0
    for name, camera in CAMERAS.items():
        scene = Scene(24, 16, camera, Node("root"), {}, {}, [Light("ambient", intensity=0.5)],
                      background=BACKGROUND, name=f"empty_{name}")
        result = render(scene)
        wrong += int(np.sum(np.any(result.color != np.asarray(BACKGROUND, np.float32), axis=2)
                            | (result.ids != -1) | (result.depth != np.inf)))
    return Measurement({"pixels.not_background": wrong}, {}, {"cameras": list(CAMERAS)}, {},
                       f"{wrong} pixels of the two empty renders not the background")


GRID_SEED, GRID_CELLS, GRID_SIZE = 8, 6, 32     # 6 x 6 cells over [-1, 1]^2, 32 x 32 pixels


def face_grid(seed: int = GRID_SEED, cells: int = GRID_CELLS):
    """Vertices (z = 0) and faces of the grid, counter-clockwise seen from +z, in a seeded
    random order after one degenerate face (three times the same corner)."""
    ticks = np.linspace(-1.0, 1.0, cells + 1)
    xs, ys = np.meshgrid(ticks, ticks)
    vertices = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)
    at = np.arange((cells + 1) ** 2).reshape(cells + 1, cells + 1)
    faces = []
    for i in range(cells):
        for j in range(cells):
            a, b, c, d = at[i, j], at[i, j + 1], at[i + 1, j + 1], at[i + 1, j]
            faces += [(a, b, c), (a, c, d)] if (i + j) % 2 else [(a, b, d), (b, c, d)]
    order = np.random.default_rng(seed).permutation(len(faces))
    return vertices, np.array([(0, 0, 0)] + [faces[k] for k in order], np.int64)


def exact_faces(vertices, faces, size: int, cells: int = GRID_CELLS) -> np.ndarray:
    """(size, size) index of the face whose interior holds each pixel centre, -1 where the
    centre is on an edge or outside every face (orthographic, half-height 1, square image:
    x = (X + 1) size / 2, y = (1 - Y) size / 2 in pixels).

    Exact in integers: corner k of the ticks is at k size / cells pixels and a centre at
    (2c + 1) / 2, so in units of 1 / (2 cells) pixel both are integers.
    """
    ticks = np.rint((vertices[:, :2] + 1) * cells / 2).astype(np.int64)   # tick indices
    x, y = 2 * size * ticks[:, 0], 2 * size * (cells - ticks[:, 1])
    centre = (2 * np.arange(size) + 1) * cells
    px, py = centre[None, :, None], centre[:, None, None]               # (row, col, face)
    crosses = []
    for i, j in ((0, 1), (1, 2), (2, 0)):
        ox, oy, qx, qy = x[faces[:, i]], y[faces[:, i]], x[faces[:, j]], y[faces[:, j]]
        crosses.append((qx - ox) * (py - oy) - (qy - oy) * (px - ox))
    signs = np.stack(crosses)
    inside = np.all(signs < 0, axis=0) | np.all(signs > 0, axis=0)    # (row, col, face)
    return np.where(inside.any(axis=2), inside.argmax(axis=2), -1)


def _face_index_measurement(vertices, faces, expected, parent_from_node, name) -> Measurement:
    """Flat and Gouraud renders of the mesh under one node, each pixel's face against
    ``expected`` (``exact_faces``) where a centre is strictly inside a face."""
    inside = expected >= 0
    wrong = judged = wrong_keys = 0
    for shading in ("flat", "gouraud"):
        node = Node("grid", parent_from_node, mesh="grid", material="clay", shading=shading)
        scene = Scene(GRID_SIZE, GRID_SIZE, CAMERAS["orthographic"], Node("root", children=[node]),
                      {"grid": Mesh("grid", vertices, faces)},
                      {"clay": Material("clay", color=(1.0, 0.5, 0.0), ambient=1.0)},
                      [Light("ambient", intensity=0.5)], name=f"{name}_{shading}")
        result = render(scene)
        wrong += int(np.sum(np.asarray(result.triangle_ids)[inside] != expected[inside]))
        judged += int(inside.sum())
        keys = np.asarray(result.triangle_keys)
        seen = set(np.unique(expected[inside]).tolist())
        # every face seen inside is a rasterised triangle of instance 0, and no key names a
        # face that is not one of the mesh's (the degenerate face 0 is never rasterised)
        wrong_keys += int(np.sum((keys[:, 0] != 0) | (keys[:, 1] < 1)
                                 | (keys[:, 1] >= len(faces))))
        wrong_keys += len(seen - set(keys[:, 1].tolist()))
    return Measurement({"pixels.wrong_face": wrong, "pixels.judged": judged,
                        "keys.wrong": wrong_keys}, {},
                       {"seed": GRID_SEED, "faces": int(len(faces)),
                        "vertices": int(len(vertices))}, {},
                       f"{wrong} of {judged} pixel centres inside a face show another face; "
                       f"{wrong_keys} wrong (instance, face) keys")


@case("LIGHT-08", scene=f"a {GRID_CELLS}x{GRID_CELLS} grid of faces in z = 0 in a random order "
      f"(seed {GRID_SEED}) after a degenerate face, flat and Gouraud, orthographic from +z, "
      f"{GRID_SIZE}x{GRID_SIZE}", oracle="exact", metric="pixels.wrong_face",
      criterion=Exact(0),
      # centres strictly inside a face (measured: 960 of the 1,024 of each render;
      # the others on an edge), so that the comparison is never empty
      expect={"keys.wrong": Exact(0), "pixels.judged": AtLeast(1)},
      covers=("face-index",),
      description="LIGHT-08 the face seen at each pixel centre strictly inside a face, "
                  "(instance, face) of the rasterised triangles, against the mesh's own faces "
                  "in exact integers.")
def face_index_of_each_pixel(oracle) -> Measurement:
    vertices, faces = face_grid()
    return _face_index_measurement(vertices, faces, exact_faces(vertices, faces, GRID_SIZE),
                                   np.eye(4), "face_grid")


# The modelling transform goes through a mesh's vertices in blocks (world.VERTICES_PER_BLOCK,
# 49,152) when the node's transform is more than a translation: the grid's vertices placed
# after 50,000 that no face uses (a mesh file may hold such), under a quarter turn about z with
# a shift along z (exact in floating point: entries 0, 1, -1), so that every face's corners are
# in the second block.
UNUSED_VERTICES = 50_000
QUARTER_TURN = np.array([[0.0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0.25], [0, 0, 0, 1]])


@case("LIGHT-08", scene=f"the {GRID_CELLS}x{GRID_CELLS} grid of faces after {UNUSED_VERTICES:,} "
      f"unused vertices, a quarter turn about z, flat and Gouraud, orthographic from +z",
      oracle="exact", metric="pixels.wrong_face", criterion=Exact(0),
      expect={"keys.wrong": Exact(0), "pixels.judged": AtLeast(1)},
      covers=("vertex-blocks",),
      description="LIGHT-08 the face seen at each pixel of a mesh whose faces use only vertices "
                  "past the modelling transform's first block, turned about z, against the "
                  "turned grid's faces in exact integers.")
def face_index_past_one_block(oracle) -> Measurement:
    vertices, faces = face_grid()
    turned = np.stack([-vertices[:, 1], vertices[:, 0], vertices[:, 2]], axis=1)
    padded = np.concatenate([np.zeros((UNUSED_VERTICES, 3)), vertices])
    return _face_index_measurement(padded, faces + UNUSED_VERTICES,
                                   exact_faces(turned, faces, GRID_SIZE), QUARTER_TURN,
                                   "face_grid_past_one_block")


# A surface point at a light's own position has no direction towards it (L = 0/0): the course's
# model gives it nothing of that light, its own ambient term included (the light's terms are
# all weighted by its strength there, 0), so only the emission and the scene's ambient light
# remain. Point and spot lights with their own ambient colour, at the points and beside them.
AT_LIGHT = (Light("point", position=(0.5, -1.0, 2.0), intensity=0.8, ambient=(0.3, 0.2, 0.1)),
            Light("spot", position=(-1.0, 0.25, 0.0), direction=(0.0, 0.0, -1.0), cutoff_deg=80,
                  ambient=(0.1, 0.3, 0.2)),
            Light("ambient", intensity=0.25))


@case("LIGHT-01", scene="points at a point light's and a spot light's own positions, and beside "
      "them; each light with an ambient colour of its own", oracle="exact",
      metric="at_light.max_abs", criterion=AtMost(0.0),
      expect={"beside.lit": Exact(2), "matte_without_view.max_abs": AtMost(0.0)},
      covers=("light-at-point",),
      description="LIGHT-01 a surface point at a light's position: that light gives it nothing "
                  "(its own ambient included), only the emission and the scene's ambient light "
                  "remain; a point beside it is lit; a matte material needs no view vector.")
def point_at_the_light(oracle) -> Measurement:
    from reference_impl.shading.lighting import illuminate
    material = Material("m", color=(0.6, 0.5, 0.4), ambient=0.5, diffuse=0.8, specular=0.5,
                        shininess=8.0, emission=(0.05, 0.0, 0.02))
    lights = list(AT_LIGHT)
    expected = (np.asarray(material.emission)
                + material.ambient * 0.25 * np.asarray(material.color))   # scene ambient only
    worst, lit = 0.0, 0
    for light in lights[:2]:
        at = np.asarray([light.position], float)
        beside = at + [[0.0, 0.0, -0.5]]            # below it, in the spot's cone
        normals = np.array([[0.0, 0.0, 1.0]])
        # each light alone with the scene's ambient, so that the other cannot light the point
        alone = [light, lights[2]]
        colour = illuminate(at, normals, normals, material, alone)[0]
        worst = max(worst, float(np.abs(colour - expected).max()))
        lit += bool(np.any(illuminate(beside, normals, normals, material, alone)[0]
                           > expected + 1e-9))
    # A material without a specular term needs no view vector (to_viewer=None): the same colours.
    matte = Material("matte", color=material.color, ambient=0.5, diffuse=0.8)
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, -0.5]])
    normals = np.array([[0.0, 0.0, 1.0], [0.0, 0.6, 0.8]])
    matte_error = float(np.abs(illuminate(points, normals, None, matte, lights)
                               - illuminate(points, normals, normals, matte, lights)).max())
    return Measurement({"at_light.max_abs": worst, "beside.lit": lit,
                        "matte_without_view.max_abs": matte_error}, {}, {}, {},
                       f"a point at a light's position differs from emission plus the scene's "
                       f"ambient by {worst:.3g}; {lit} of 2 points beside a light are lit by it")


# LIGHT-07's complete model as a function of its own (extended.illuminate_attenuated: the
# pipeline lights through shading.lighting instead), against the course's formula written out
# here: I = E + pa Ia C + sum over the lights of Fd (pd C Il cos(theta1) + ps Il cos(theta2)^n),
# cos(theta1) = N.L, cos(theta2) = R.V with R = 2 (N.L) N - L, both terms only where N.L > 0,
# Fd = 1 / d^2 (quadratic) or 1 (none), a directional light at infinity keeping Fd = 1.
MODEL_SEED, MODEL_POINTS = 61, 200
# Measured 1.3e-15 at most (the same sums in another order); 1e-12 is rounding, a missing Fd,
# a squared distance taken once or a cosine of the wrong sign off by 1e-2 and more.
MODEL_BOUND = 1e-12


@case("LIGHT-07", scene=f"{MODEL_POINTS} random surface points (seed {MODEL_SEED}) under a "
      "point, a directional and an ambient light, both attenuation models", oracle="exact",
      metric="model.max_abs", criterion=AtMost(MODEL_BOUND), expect={"lit": AtLeast(1)},
      covers=("attenuation-models",),
      description="LIGHT-07 illuminate_attenuated, the complete model with Fd, against the "
                  "course's formula evaluated term by term at random points.")
def attenuated_model_against_formula(oracle) -> Measurement:
    from reference_impl.shading.extended import illuminate_attenuated
    rng = np.random.default_rng(MODEL_SEED)
    points = rng.uniform(-1, 1, (MODEL_POINTS, 3))
    normals = rng.normal(size=(MODEL_POINTS, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    to_viewer = rng.normal(size=(MODEL_POINTS, 3))
    to_viewer /= np.linalg.norm(to_viewer, axis=1, keepdims=True)
    material = Material("m", color=(0.7, 0.5, 0.3), ambient=0.3, diffuse=0.8, specular=0.4,
                        shininess=12.0, emission=(0.02, 0.01, 0.0))
    point = Light("point", position=(0.5, 2.0, 1.5), intensity=1.5, color=(1.0, 0.9, 0.8))
    sun = Light("directional", direction=(-0.3, -1.0, -0.2), intensity=0.6)
    lights = [point, sun, Light("ambient", intensity=0.2)]
    colour = np.asarray(material.color)
    worst, lit = 0.0, 0
    for model in ("none", "quadratic"):
        expected = np.tile(np.asarray(material.emission) + material.ambient * 0.2 * colour,
                           (MODEL_POINTS, 1))
        for light in lights[:2]:
            if light.type == "point":
                towards = np.asarray(light.position) - points
                distance = np.linalg.norm(towards, axis=1)
                towards = towards / distance[:, None]
                fd = 1 / distance ** 2 if model == "quadratic" else np.ones(MODEL_POINTS)
            else:
                direction = np.asarray(light.direction, float)
                direction = direction / np.linalg.norm(direction)
                towards, fd = np.tile(-direction, (MODEL_POINTS, 1)), np.ones(MODEL_POINTS)
            cos1 = np.sum(normals * towards, axis=1)
            reflected = 2 * cos1[:, None] * normals - towards
            cos2 = np.maximum(np.sum(reflected * to_viewer, axis=1), 0.0)
            front = cos1 > 0
            lit += int(front.sum())
            radiance = np.asarray(light.color) * light.intensity
            expected += (fd * front)[:, None] * radiance * (
                material.diffuse * np.maximum(cos1, 0)[:, None] * colour
                + (material.specular * cos2 ** material.shininess)[:, None])
        ours = illuminate_attenuated(points, normals, to_viewer, material, lights, model)
        worst = max(worst, float(np.abs(ours - expected).max()))
    return Measurement({"model.max_abs": worst, "lit": lit}, {}, {"seed": MODEL_SEED}, {},
                       f"illuminate_attenuated off the course's formula by {worst:.3g} at most "
                       f"over {MODEL_POINTS} points and both attenuation models")
