"""Writes the scenes/gl_*.toml files (the fixed-function oracle's lit, textured, transparent and
clipped scenes); tessellated floors are generated here because per-vertex lighting needs them."""
import json
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "scenes"


def value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(value(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


def table(name, data, array=False):
    lines = [f"[[{name}]]" if array else f"[{name}]"]
    lines += [f"{k} = {value(v)}" for k, v in data.items()]
    return "\n".join(lines) + "\n"


def grid(n, size, y=0.0, uv_repeat=None):
    """An n x n grid of squares on the plane y, two CCW (seen from +y) triangles each."""
    vertices, faces, uv = [], [], []
    for i in range(n + 1):
        for j in range(n + 1):
            x, z = -size + 2 * size * j / n, -size + 2 * size * i / n
            vertices.append([round(x, 6), y, round(z, 6)])
            if uv_repeat:
                uv.append([round(uv_repeat * j / n, 6), round(uv_repeat * (1 - i / n), 6)])
    for i in range(n):
        for j in range(n):
            a, b = i * (n + 1) + j, i * (n + 1) + j + 1
            c, d = a + n + 1, b + n + 1
            faces += [[a, c, d], [a, d, b]]
    mesh = {"primitive": "triangles", "vertices": vertices, "faces": faces}
    if uv_repeat:
        mesh["uv"] = uv
    return mesh


def write(name, comment, image, camera, lights, materials, meshes, nodes):
    text = "".join(f"# {line}\n" for line in comment.strip().splitlines())
    text += table("image", image) + "\n" + table("camera", camera) + "\n"
    text += "".join(table("lights", light, True) + "\n" for light in lights)
    text += "".join(table(f"materials.{k}", m) + "\n" for k, m in materials.items())
    text += "".join(table(f"meshes.{k}", m) + "\n" for k, m in meshes.items())
    text += "\n".join(table("nodes", n, True) for n in nodes)
    (OUT / f"{name}.toml").write_text(text)


IMAGE = {"width": 200, "height": 150, "background": [0.05, 0.05, 0.08]}
CAMERA = {"type": "perspective", "position": [0.0, 2.5, 5.0], "target": [0.0, 0.0, 0.0],
          "yfov_deg": 45.0, "near": 1.0, "far": 20.0}
SPHERE = {"primitive": "icosphere", "subdivisions": 3, "radius": 0.7}
FLOOR = grid(16, 3.0, -0.7)
# The cube beside the sphere (gl_flat_directional, gl_emission): its mesh and its node.
BOX = {"primitive": "cube", "size": 0.9}
BOX_NODE = {"name": "box", "mesh": "box", "material": "box", "shading": "flat",
            "transform": [{"translate": [-1.0, 0.0, -0.5]}, {"rotate_y": 30.0}]}

write("gl_flat_directional", """
SHADE-01 flat shading under directional lights (and LIGHT-06 Blinn-Phong, local viewer): one
colour per facet, the model evaluated at its centre; GL_FLAT with the adapter's centroid fans.""",
      IMAGE, CAMERA,
      [{"type": "ambient", "intensity": 0.2},
       {"type": "directional", "direction": [-0.5, -1.0, -0.6], "intensity": 0.8},
       {"type": "directional", "direction": [1.0, -0.2, -0.3], "color": [0.4, 0.5, 1.0],
        "intensity": 0.5}],
      {"clay": {"color": [0.8, 0.5, 0.3], "ambient": 0.5, "diffuse": 0.8, "specular": 0.4,
                "shininess": 24.0, "specular_model": "blinn-phong"},
       "box": {"color": [0.3, 0.7, 0.4], "ambient": 0.4, "diffuse": 0.7}},
      {"sphere": SPHERE, "box": BOX},
      [{"name": "ball", "mesh": "sphere", "material": "clay", "shading": "flat",
        "transform": [{"translate": [0.6, 0.0, 0.0]}]}, BOX_NODE])

for viewer in ("local", "infinite"):
    write(f"gl_blinn_phong_{viewer}", f"""
LIGHT-06 Blinn-Phong specular (half vector, (N.H)^n), {viewer} viewer, under a point and a
directional light; SHADE-02 Gouraud (per-vertex lighting, perspective-correct interpolation).""",
          IMAGE, dict(CAMERA, viewer=viewer),
          [{"type": "ambient", "intensity": 0.15},
           {"type": "point", "position": [1.5, 2.0, 2.0], "intensity": 0.9},
           {"type": "directional", "direction": [0.3, -1.0, -0.5], "intensity": 0.4}],
          {"glossy": {"color": [0.2, 0.4, 0.9], "ambient": 0.4, "diffuse": 0.7, "specular": 0.6,
                      "shininess": 16.0, "specular_model": "blinn-phong"},
           "floor": {"color": [0.7, 0.7, 0.6], "ambient": 0.3, "diffuse": 0.8, "specular": 0.3,
                     "shininess": 8.0, "specular_model": "blinn-phong"}},
          {"sphere": dict(SPHERE, subdivisions=4), "floor": FLOOR},
          [{"name": "ball", "mesh": "sphere", "material": "glossy", "shading": "gouraud"},
           {"name": "floor", "mesh": "floor", "material": "floor", "shading": "gouraud"}])

write("gl_attenuation", """
LIGHT-07 the complete model with attenuation Fd = 1 / (k0 + k1 d + k2 d^2): two point lights
over a tessellated floor, one with every term, one quadratic only; Gouraud.""",
      IMAGE, CAMERA,
      [{"type": "ambient", "intensity": 0.1},
       {"type": "point", "position": [-1.2, 0.3, 0.5], "intensity": 1.5,
        "attenuation": [0.5, 0.6, 0.3]},
       {"type": "point", "position": [1.3, 0.0, -0.8], "color": [1.0, 0.8, 0.5],
        "intensity": 1.0, "attenuation": [0.0, 0.0, 1.2]}],
      {"floor": {"color": [0.8, 0.8, 0.8], "ambient": 0.4, "diffuse": 0.9, "specular": 0.3,
                 "shininess": 10.0, "specular_model": "blinn-phong"},
       "ball": {"color": [0.9, 0.3, 0.3], "ambient": 0.4, "diffuse": 0.8}},
      {"floor": FLOOR, "sphere": dict(SPHERE, radius=0.4)},
      [{"name": "floor", "mesh": "floor", "material": "floor", "shading": "gouraud"},
       {"name": "ball", "mesh": "sphere", "material": "ball", "shading": "gouraud",
        "transform": [{"translate": [0.0, -0.3, 0.0]}]}])

write("gl_spot", """
LIGHT-01 a spot light with concentration cos(alpha)^exponent and a cut-off cone, attenuated,
with its own ambient colour (LIGHT-03 per light), over a finely tessellated floor; Gouraud.""",
      IMAGE, CAMERA,
      [{"type": "ambient", "intensity": 0.1},
       {"type": "spot", "position": [0.3, 1.5, 0.2], "direction": [-0.2, -1.0, -0.1],
        "cutoff_deg": 35.0, "exponent": 6.0, "color": [1.0, 0.9, 0.7], "intensity": 1.2,
        "attenuation": [0.8, 0.2, 0.05], "ambient": [0.3, 0.3, 0.3]}],
      {"floor": {"color": [0.8, 0.8, 0.8], "ambient": 0.4, "diffuse": 0.9, "specular": 0.2,
                 "shininess": 12.0, "specular_model": "blinn-phong"}},
      {"floor": grid(40, 3.0, -0.7)},
      [{"name": "floor", "mesh": "floor", "material": "floor", "shading": "gouraud"}])

write("gl_emission", """
LIGHT-02 emission and LIGHT-03 ambient, global and per light: an emissive sphere, a matte cube,
a directional light carrying its own ambient colour; flat and Gouraud.""",
      IMAGE, CAMERA,
      [{"type": "ambient", "color": [0.6, 0.7, 1.0], "intensity": 0.3},
       {"type": "directional", "direction": [-0.4, -1.0, -0.5], "intensity": 0.6,
        "ambient": [0.5, 0.2, 0.1]}],
      {"lamp": {"color": [0.9, 0.9, 0.5], "ambient": 0.3, "diffuse": 0.5,
                "emission": [0.4, 0.3, 0.0]},
       "box": {"color": [0.4, 0.6, 0.8], "ambient": 0.6, "diffuse": 0.6}},
      {"sphere": SPHERE, "box": BOX},
      [{"name": "lamp", "mesh": "sphere", "material": "lamp", "shading": "gouraud",
        "transform": [{"translate": [0.7, 0.0, 0.0]}]}, BOX_NODE])

TEX_CAMERA = {"type": "perspective", "position": [0.0, 1.2, 3.2], "target": [0.0, -0.2, -1.0],
              "yfov_deg": 50.0, "near": 0.5, "far": 20.0}
for filt in ("nearest", "bilinear"):
    write(f"gl_texture_{filt}", f"""
SHADE-04 texture mapping, {filt} lookup: a checkerboard on a receding floor (perspective-correct
coordinates, repeated four times, wrap = repeat) and a lit Gouraud quad with a mirrored,
magnified board (wrap = mirror).""",
          {"width": 200, "height": 150, "background": [0.1, 0.1, 0.2]}, TEX_CAMERA,
          [{"type": "ambient", "intensity": 0.3},
           {"type": "directional", "direction": [-0.3, -0.6, -1.0], "intensity": 0.8}],
          {"board": {"color": [1.0, 1.0, 1.0],
                     "texture": {"checkerboard": {"size": [64, 64], "squares": [8, 8],
                                                  "colors": [[0.95, 0.9, 0.2], [0.1, 0.2, 0.6]]},
                                 "filter": filt, "wrap": "repeat"}},
           "poster": {"color": [1.0, 0.9, 0.9], "ambient": 0.5, "diffuse": 0.8,
                      "specular": 0.3, "shininess": 10.0, "specular_model": "blinn-phong",
                      "texture": {"checkerboard": {"size": [6, 6], "squares": [3, 3],
                                                   "colors": [[1.0, 0.2, 0.2], [0.9, 0.9, 0.9]]},
                                  "filter": filt, "wrap": "mirror"}}},
          {"floor": {"primitive": "triangles",
                     "vertices": [[-3.0, -1.0, -6.0], [-3.0, -1.0, 2.0], [3.0, -1.0, 2.0],
                                  [3.0, -1.0, -6.0]],
                     "faces": [[0, 1, 2], [0, 2, 3]],
                     "uv": [[0.0, 4.0], [0.0, 0.0], [4.0, 0.0], [4.0, 4.0]]},
           "quad": {"primitive": "triangles",
                    "vertices": [[-0.8, -0.6, 0.0], [0.8, -0.6, 0.0], [0.8, 0.6, 0.0],
                                 [-0.8, 0.6, 0.0]],
                    "faces": [[0, 1, 2], [0, 2, 3]],
                    "uv": [[-0.5, -0.5], [1.5, -0.5], [1.5, 1.5], [-0.5, 1.5]]}},
          [{"name": "floor", "mesh": "floor", "material": "board", "shading": "unlit"},
           {"name": "poster", "mesh": "quad", "material": "poster", "shading": "gouraud",
            "transform": [{"translate": [0.9, 0.3, -1.5]}, {"rotate_y": -35.0}]}])

# gl_transparency: three panes in front of the cube (the base of gl_clip_star, below), then a
# fourth behind the cube (amber), added to gl_transparency alone.
TRANSPARENCY_LIGHTS = [{"type": "ambient", "intensity": 0.3},
                       {"type": "directional", "direction": [-0.3, -0.5, -1.0], "intensity": 0.8}]
TRANSPARENCY_MATERIALS = {
    "box": {"color": [0.9, 0.8, 0.2], "ambient": 0.5, "diffuse": 0.8},
    "red": {"color": [1.0, 0.1, 0.1], "ambient": 0.5, "diffuse": 0.7, "transparency": 0.5},
    "green": {"color": [0.1, 0.9, 0.2], "ambient": 0.5, "diffuse": 0.7, "transparency": 0.6},
    "blue": {"color": [0.2, 0.3, 1.0], "transparency": 0.3}}
TRANSPARENCY_MESHES = {
    "box": {"primitive": "cube", "size": 1.0},
    "pane": {"primitive": "triangles",
             "vertices": [[-0.8, -0.6, 0.0], [0.8, -0.6, 0.0], [0.8, 0.6, 0.0], [-0.8, 0.6, 0.0]],
             "faces": [[0, 1, 2], [0, 2, 3]]}}
TRANSPARENCY_NODES = [
    {"name": "box", "mesh": "box", "material": "box", "shading": "flat",
     "transform": [{"translate": [0.0, 0.0, -1.5]}, {"rotate_y": 30.0}]},
    {"name": "red", "mesh": "pane", "material": "red", "shading": "flat",
     "transform": [{"translate": [-0.5, 0.2, -0.5]}]},
    {"name": "green", "mesh": "pane", "material": "green", "shading": "gouraud",
     "transform": [{"translate": [0.3, -0.1, 0.3]}]},
    {"name": "blue", "mesh": "pane", "material": "blue", "shading": "unlit",
     "transform": [{"translate": [0.0, 0.4, 1.0]}, {"scale": 0.6}]}]
write("gl_transparency", """
LIGHT-08 transparency I = t I(P) + (1 - t) I(behind P): three overlapping transparent panes in
front of an opaque cube and the background, drawn back to front (t = 1 - transparency).""",
      IMAGE, dict(CAMERA, position=[0.5, 1.0, 5.0]), TRANSPARENCY_LIGHTS, TRANSPARENCY_MATERIALS,
      TRANSPARENCY_MESHES, TRANSPARENCY_NODES)


def write_with_clip(name, comment, clip, base="gl_flat_directional"):
    """A copy of a scene above with a clip region added to its [image] table."""
    text = (OUT / f"{base}.toml").read_text()
    body = text[text.index("[image]"):]
    head = "".join(f"# {line}\n" for line in comment.strip().splitlines())
    body = body.replace("[camera]", f"clip = {value(clip)}\n\n[camera]", 1)
    (OUT / f"{name}.toml").write_text(head + body)


write_with_clip("gl_clip_rectangle", """
CLIP-06 the three moments of clipping with a rectangle (GL's scissor): the lit scene of
gl_flat_directional confined to columns 70..139 and rows 45..94.""",
                {"rectangle": [70, 45, 140, 95]})
write_with_clip("gl_clip_convex", """
CLIP-06 with a convex polygon (a pentagon, vertices off the pixel centres): analytic clipping
before conversion, a mask during it (GL's stencil), a window copied after it.""",
                {"polygon": [[80.3, 40.2], [140.7, 50.1], [150.2, 90.6], [100.1, 110.3],
                             [65.6, 85.4]]})
write_with_clip("gl_clip_star", """
CLIP-06 with a non-convex, self-intersecting region (a five-pointed star, even-odd rule): only
a mask (during conversion, GL's stencil with GL_INVERT) or a window copy (after) can clip to it.""",
                {"polygon": [[100.2, 5.3], [158.9, 140.1], [20.4, 50.7], [179.6, 50.2],
                             [41.3, 140.4]]}, base="gl_transparency")
write("gl_transparency", """
LIGHT-08 transparency I = t I(P) + (1 - t) I(behind P): three overlapping transparent panes in
front of an opaque cube and the background, and a fourth behind the cube, hidden where the cube
covers it, drawn back to front (t = 1 - transparency).""",
      IMAGE, dict(CAMERA, position=[0.5, 1.0, 5.0]), TRANSPARENCY_LIGHTS,
      {**{k: v for k, v in TRANSPARENCY_MATERIALS.items() if k != "blue"},
       "amber": {"color": [1.0, 0.7, 0.1], "ambient": 0.6, "diffuse": 0.6, "transparency": 0.4},
       "blue": TRANSPARENCY_MATERIALS["blue"]},
      TRANSPARENCY_MESHES,
      TRANSPARENCY_NODES + [{"name": "amber", "mesh": "pane", "material": "amber",
                             "shading": "flat", "transform": [{"translate": [0.9, -0.4, -2.6]},
                                                              {"scale": 1.3}]}])
