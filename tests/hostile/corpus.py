"""A corpus of hostile scene inputs, each with its expected outcome.

Every input is a small folder of files (a scene file, perhaps mesh files, links, FIFOs) built by
:func:`materialise`, and an expectation: ``Error(pattern)``, a clear one-line error whose text
matches ``pattern`` (a regular expression), or ``Render(pixels)``, a render that covers exactly
``pixels`` pixels, counted independently of the reference (the squares below are axis-aligned
in an orthographic view, so the covered pixel centres are counted with integers), and, when
``oracle`` is set, that pyrender agrees (``compare --json`` says pass).
"""
from __future__ import annotations

import copy
import json
import os
import struct
from dataclasses import dataclass

from tests.reference_impl.scene.documents import doubling, toml_text

W = H = 32          # the base image; orthographic, half-height 1: pixel = 1/16 world unit


@dataclass
class Error:
    pattern: str


@dataclass
class Render:
    pixels: int
    oracle: bool = False


@dataclass
class Hostile:
    name: str
    category: str
    files: dict                       # relative path -> bytes | str | ("fifo",) | ("dir",) | ("link", target)
    expect: Error | Render
    scene: str = "scene.json"         # relative to the folder, or an absolute path
    slow: bool = False


def square(x0=-0.5, x1=0.5, y0=-0.5, y1=0.5, z=0.0):
    """Two counter-clockwise triangles covering [x0, x1] x [y0, y1] at depth z."""
    return {"primitive": "triangles",
            "vertices": [[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]],
            "faces": [[0, 1, 2], [0, 2, 3]]}


def square_pixels(x0=-0.5, x1=0.5, y0=-0.5, y1=0.5, width=W, height=H, ymag=1.0):
    """Pixel centres strictly inside the square (none of the corpus's edges meets a centre)."""
    scale = height / (2 * ymag)
    cols = [c for c in range(width) if x0 < (c + 0.5 - width / 2) / scale < x1]
    rows = [r for r in range(height) if y0 < (height / 2 - r - 0.5) / scale < y1]
    return len(cols) * len(rows)


def base() -> dict:
    return {"image": {"width": W, "height": H, "background": [0, 0, 0]},
            "camera": {"type": "orthographic", "position": [0, 0, 3], "target": [0, 0, 0],
                       "up": [0, 1, 0], "ymag": 1.0, "near": 0.5, "far": 10.0},
            "materials": {"red": {"color": [1, 0, 0]}},
            "meshes": {"sq": square()},
            "nodes": [{"name": "a", "mesh": "sq", "material": "red", "shading": "unlit"}]}


SQUARE_PIXELS = square_pixels()     # 256


def with_(path: str, value, document=None) -> dict:
    """``document`` (the base) with the field at dotted ``path`` set (lists by index)."""
    document = copy.deepcopy(document or base())
    *parents, last = [int(p) if p.isdigit() else p for p in path.split(".")]
    target = document
    for part in parents:
        target = target[part]
    if value is DELETE:
        del target[last]
    else:
        target[last] = value
    return document


DELETE = object()


def js(document) -> str:
    return json.dumps(document)       # NaN and Infinity are written as JSON's extensions


def json_case(name, category, document, expect, **options) -> Hostile:
    return Hostile(name, category, {"scene.json": js(document)}, expect, **options)


def field_cases() -> list[Hostile]:
    """Wrong types and values in every field of the format."""
    E = Error
    cases = [
        ("image_width_string", "image.width", "big", E(r"image\.width: expected an integer, got 'big'")),
        ("image_width_float", "image.width", 1.5, E(r"image\.width: expected an integer, got 1\.5")),
        ("image_width_bool", "image.width", True, E(r"image\.width: expected an integer, got True")),
        ("image_width_zero", "image.width", 0, E(r"image\.width: expected a number in \[1, 8192\], got 0")),
        ("image_width_negative", "image.width", -4, E(r"image\.width: expected a number in \[1, 8192\]")),
        ("image_width_huge_int", "image.width", 10 ** 400, E(r"image\.width: expected an integer, got 1000")),
        ("image_width_8193", "image.width", 8193, E(r"image\.width: expected a number in \[1, 8192\], got 8193")),
        ("image_height_list", "image.height", [4], E(r"image\.height: expected an integer, got \[4\]")),
        ("image_height_null", "image.height", None, E(r"image\.height: expected an integer")),
        ("image_background_4", "image.background", [0, 0, 0, 0], E(r"image\.background: expected a list of 3 numbers")),
        ("image_background_2", "image.background", [2, 0, 0], E(r"image\.background\[0\]: expected a number in \[0, 1\], got 2")),
        ("image_not_table", "image", [1, 2], E(r"image: expected a table, got \[1, 2\]")),
        ("image_unknown_key", "image.depth", 3, E(r"image\.depth: expected a known key")),
        ("camera_type", "camera.type", "fisheye", E(r"camera\.type: expected one of 'perspective', 'orthographic', 'oblique', got 'fisheye'")),
        ("camera_position_string", "camera.position", "here", E(r"camera\.position: expected a list of 3 numbers, got 'here'")),
        ("camera_position_two", "camera.position", [0, 3], E(r"camera\.position: expected a list of 3 numbers")),
        ("camera_position_bool", "camera.position", [0, True, 3], E(r"camera\.position\[1\]: expected a finite number, got True")),
        ("camera_target_same", "camera.target", [0, 0, 3], E(r"camera\.target: expected a point different from camera\.position")),
        ("camera_up_parallel", "camera.up", [0, 0, 2], E(r"camera\.up: expected a direction not parallel to the viewing direction")),
        ("camera_up_zero", "camera.up", [0, 0, 0], E(r"camera\.up: expected a non-zero direction")),
        ("camera_near_zero", "camera.near", 0, E(r"camera\.near: expected a number in \[1e-09, 1e\+100\], got 0")),
        ("camera_far_below_near", "camera.far", 0.25, E(r"camera\.far: expected a number greater than camera\.near \(0\.5\), got 0\.25")),
        ("camera_yfov_180", "camera.yfov_deg", 180, E(r"camera\.yfov_deg: expected a number in \[0\.001, 179\.0\], got 180")),
        ("camera_ymag_zero", "camera.ymag", 0, E(r"camera\.ymag: expected a number in \[1e-09")),
        ("camera_oblique_angle", "camera.oblique_angle_deg", 0, E(r"camera\.oblique_angle_deg: expected a number in \[1, 90\]")),
        ("camera_missing", "camera", DELETE, E(r"camera: expected this section to be present")),
        ("lights_not_list", "lights", {"a": 1}, E(r"lights: expected a list of tables")),
        ("light_type", "lights", [{"type": "laser"}], E(r"lights\[0\]\.type: expected one of 'ambient'")),
        ("light_missing_direction", "lights", [{"type": "directional"}], E(r"lights\[0\]\.direction: expected a list of 3 numbers for a directional light")),
        ("light_zero_direction", "lights", [{"type": "spot", "position": [0, 0, 1], "direction": [0, 0, 0]}], E(r"lights\[0\]\.direction: expected a non-zero direction")),
        ("light_negative_intensity", "lights", [{"type": "ambient", "intensity": -1}], E(r"lights\[0\]\.intensity: expected a number in \[0, 1000000\.0\], got -1")),
        ("light_cutoff_91", "lights", [{"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -1], "cutoff_deg": 91}], E(r"lights\[0\]\.cutoff_deg: expected a number in \[0, 90\]")),
        ("material_color_range", "materials.red.color", [1, 2, 3], E(r"materials\.red\.color\[1\]: expected a number in \[0, 1\], got 2")),
        ("material_ambient_string", "materials.red.ambient", "a", E(r"materials\.red\.ambient: expected a finite number, got 'a'")),
        ("material_shininess_big", "materials.red.shininess", 1e5, E(r"materials\.red\.shininess: expected a number in \[0, 10000\.0\]")),
        ("material_unknown_key", "materials.red.gloss", 1, E(r"materials\.red\.gloss: expected a known key")),
        ("materials_not_table", "materials", [1], E(r"materials: expected a table")),
        ("mesh_primitive", "meshes.sq.primitive", "sphere", E(r"meshes\.sq\.primitive: expected one of 'triangles', 'cube', 'icosphere', 'file', got 'sphere'")),
        ("mesh_unknown_key", "meshes.sq.radius", 1, E(r"meshes\.sq\.radius: expected a known key")),
        ("mesh_face_out_of_range", "meshes.sq.faces", [[0, 1, 4]], E(r"meshes\.sq\.faces: expected vertex indices in \[0, 3\], got 4")),
        ("mesh_face_negative", "meshes.sq.faces", [[0, -1, 2]], E(r"meshes\.sq\.faces: expected vertex indices in \[0, 3\], got -1")),
        ("mesh_face_float", "meshes.sq.faces", [[0, 1.5, 2]], E(r"meshes\.sq\.faces\[0\]\[1\]: expected an integer, got 1\.5")),
        ("mesh_face_2_70", "meshes.sq.faces", [[0, 2 ** 70, 2]], E(r"meshes\.sq\.faces\[0\]\[1\]: expected an integer, got 1180591620717411303424")),
        ("mesh_vertices_empty", "meshes.sq.vertices", [], E(r"meshes\.sq\.vertices: expected a non-empty list of 3-number lists")),
        ("mesh_vertices_ragged", "meshes.sq.vertices", [[0, 0, 0], [1, 0], [0, 1, 0]], E(r"meshes\.sq\.vertices\[1\]: expected a list of 3 numbers")),
        ("mesh_vertices_string", "meshes.sq.vertices", [[0, 0, "0"], [1, 0, 0], [0, 1, 0]], E(r"meshes\.sq\.vertices\[0\]\[2\]: expected a finite number, got '0'")),
        ("mesh_icosphere_9", "meshes.sq", {"primitive": "icosphere", "subdivisions": 9}, E(r"meshes\.sq\.subdivisions: expected a number in \[0, 8\], got 9")),
        ("mesh_cube_zero", "meshes.sq", {"primitive": "cube", "size": 0}, E(r"meshes\.sq\.size: expected a number in \[1e-09")),
        ("meshes_not_table", "meshes", [], E(r"meshes: expected a table")),
        ("nodes_empty", "nodes", [], E(r"nodes: expected at least one node")),
        ("nodes_not_list", "nodes", {"a": {}}, E(r"nodes: expected a list of tables")),
        ("node_not_table", "nodes", [3], E(r"nodes\[0\]: expected a table, got 3")),
        ("node_name_empty", "nodes.0.name", "", E(r"nodes\[0\]\.name: expected a non-empty string")),
        ("node_name_number", "nodes.0.name", 7, E(r"nodes\[0\]\.name: expected a non-empty string, got 7")),
        ("node_parent_unknown", "nodes.0.parent", "ghost", E(r"nodes\[0\]\.parent: expected the name of a node defined before this one, got 'ghost'")),
        ("node_parent_self", "nodes.0.parent", "a", E(r"nodes\[0\]\.parent: expected the name of a node defined before this one, got 'a'")),
        ("node_mesh_unknown", "nodes.0.mesh", "ball", E(r"nodes\[0\]\.mesh: expected one of the meshes \(sq\), got 'ball'")),
        ("node_material_unknown", "nodes.0.material", "gold", E(r"nodes\[0\]\.material: expected one of the materials \(default, red\), got 'gold'")),
        ("node_shading", "nodes.0.shading", "toon", E(r"nodes\[0\]\.shading: expected one of 'unlit', 'flat', 'gouraud', 'phong', got 'toon'")),
        ("transform_not_list", "nodes.0.transform", {"scale": 2}, E(r"nodes\[0\]\.transform: expected a list of tables")),
        ("transform_two_keys", "nodes.0.transform", [{"scale": 2, "translate": [0, 0, 0]}], E(r"nodes\[0\]\.transform\[0\]: expected exactly one of translate")),
        ("transform_unknown", "nodes.0.transform", [{"shear": 2}], E(r"nodes\[0\]\.transform\[0\]\.shear: expected one of translate")),
        ("transform_scale_zero", "nodes.0.transform", [{"scale": [1, 0, 1]}], E(r"nodes\[0\]\.transform\[0\]\.scale: expected non-zero factors")),
        ("transform_rotate_axis_zero", "nodes.0.transform", [{"rotate": {"axis": [0, 0, 0], "degrees": 3}}], E(r"nodes\[0\]\.transform\[0\]\.rotate\.axis: expected a non-zero axis")),
        ("transform_rotate_degrees_string", "nodes.0.transform", [{"rotate_z": "x"}], E(r"nodes\[0\]\.transform\[0\]\.rotate_z: expected a finite number, got 'x'")),
        ("transform_matrix_3x3", "nodes.0.transform", [{"matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}], E(r"nodes\[0\]\.transform\[0\]\.matrix\[0\]: expected a list of 4 numbers")),
        ("transform_matrix_singular", "nodes.0.transform", [{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]]}], E(r"nodes\[0\]\.transform\[0\]\.matrix: expected an invertible 4x4 matrix")),
        ("transform_matrix_string", "nodes.0.transform", [{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, "1", 0], [0, 0, 0, 1]]}], E(r"nodes\[0\]\.transform\[0\]\.matrix\[2\]\[2\]: expected a finite number")),
        ("unknown_section", "extra", {}, E(r": extra: expected a known key")),
    ]
    return [json_case(name, "types", with_(path, value), expect) for name, path, value, expect
            in cases] + [
        json_case("node_duplicate_name", "types",
                  with_("nodes", base()["nodes"] * 2), E(r"nodes\[1\]\.name: expected a name not used by another node, got 'a'")),
        json_case("node_parent_later", "types",
                  with_("nodes", [{"name": "a", "parent": "b"}, {"name": "b"}]), E(r"nodes\[0\]\.parent: expected the name of a node defined before this one, got 'b'")),
    ]


def non_finite_cases() -> list[Hostile]:
    """NaN, +inf and -inf in every numeric field."""
    fields = ["meshes.sq.vertices.1.2", "camera.position.2", "camera.target.0", "camera.up.1",
              "camera.near", "camera.far", "camera.ymag", "image.background.0",
              "materials.red.color.1", "materials.red.shininess", "nodes.0.transform"]
    values = {"nan": float("nan"), "inf": float("inf"), "-inf": float("-inf")}
    cases = []
    for path in fields:
        for spelled, value in values.items():
            if path == "nodes.0.transform":
                document = with_(path, [{"translate": [0, value, 0]}])
                where = r"nodes\[0\]\.transform\[0\]\.translate\[1\]"
            else:
                document = with_(path, value)
                parts = path.split(".")
                where = r"\.".join(p if not p.isdigit() else "" for p in parts)
                where = "".join(f"\\[{p}\\]" if p.isdigit() else ("\\." if i else "") + p
                                for i, p in enumerate(parts))
            cases.append(json_case(f"nonfinite_{path.replace('.', '_')}_{spelled}", "nonfinite",
                                   document, Error(where + r": expected a (finite number|.*), got "
                                                   + {"nan": "nan", "inf": "inf",
                                                      "-inf": "-inf"}[spelled])))
    lights = [({"type": "point", "position": [0, float("nan"), 1]}, r"lights\[0\]\.position\[1\]"),
              ({"type": "directional", "direction": [0, 0, float("-inf")]}, r"lights\[0\]\.direction\[2\]"),
              ({"type": "ambient", "intensity": float("inf")}, r"lights\[0\]\.intensity")]
    for i, (light, where) in enumerate(lights):
        cases.append(json_case(f"nonfinite_light_{i}", "nonfinite", with_("lights", [light]),
                               Error(where + r": expected a finite number, got (nan|inf|-inf)")))
    toml = TOML_BASE.replace("target = [0, 0, 0]", "target = [0, nan, 0]")
    cases.append(Hostile("nonfinite_toml_nan", "nonfinite", {"scene.toml": toml},
                         Error(r"camera\.target\[1\]: expected a finite number, got nan"),
                         scene="scene.toml"))
    toml = TOML_BASE.replace("ymag = 1.0", "ymag = -inf")
    cases.append(Hostile("nonfinite_toml_inf", "nonfinite", {"scene.toml": toml},
                         Error(r"camera\.ymag: expected a finite number, got -inf"),
                         scene="scene.toml"))
    return cases


TOML_BASE = toml_text(base())      # the base scene, written as a TOML file


def size_cases() -> list[Hostile]:
    ball = {"primitive": "icosphere", "subdivisions": 8}
    small = {**base(), "image": {"width": 1, "height": 1}}
    small["meshes"]["sq"] = square(-5, 5, -5, 5)
    tiny = with_("image", {"width": 6, "height": 5})
    far = 1e20
    return [
        json_case("image_8192_square", "sizes", with_("image", {"width": 8192, "height": 8192}),
                  Error(r"image: expected a render within the memory budget: an image of 8192 x "
                        r"8192 pixels .*over MAX_RENDER_BYTES")),
        json_case("image_8192_by_1", "sizes", with_("image", {"width": 8192, "height": 1}),
                  Render(0)),
        json_case("image_1x1", "sizes", small, Render(1, oracle=True)),
        json_case("image_6x5", "sizes", tiny, Render(square_pixels(width=6, height=5),
                                                     oracle=True)),
        json_case("triangle_instances_budget", "sizes",
                  {**with_("meshes.sq", ball), "nodes": [{"name": f"n{i}", "mesh": "sq"}
                                                         for i in range(9)],
                   "image": {"width": 1024, "height": 1024}},
                  Error(r"image: expected a render within the memory budget: .*11,796,480 "
                        r"triangle instances.*MAX_RENDER_BYTES")),
        json_case("mesh_faces_budget", "sizes",
                  with_("meshes", {f"b{i}": ball for i in range(4)}),
                  Error(r"meshes\.b3\.subdivisions: expected meshes of at most MAX_MESH_FACES "
                        r"\(4,000,000\) faces in all")),
        json_case("instances_doubling_131071", "sizes", with_("nodes", doubling(17, "sq")),
                  Error(r"nodes: expected at most MAX_INSTANCES \(100,000\) drawn meshes once "
                        r"instances are expanded, got 131071")),
        json_case("nodes_100001", "sizes",
                  with_("nodes", [{"name": f"n{i}"} for i in range(100_001)]),
                  Error(r"nodes: expected at most MAX_NODES \(100,000\) nodes, got 100001")),
        json_case("lights_101", "sizes", with_("lights", [{"type": "ambient"}] * 101),
                  Error(r"lights: expected at most MAX_LIGHTS \(100\) lights, got 101")),
        json_case("coordinates_1e20_precision", "sizes",
                  with_("meshes.sq", square(-far, far, -far, far)),
                  Error(r"render: coordinates too large for exact float64 arithmetic.*over "
                        r"PRECISION_PX")),
        json_case("coordinates_5e10_exact", "sizes",
                  with_("meshes.sq", {"primitive": "triangles",
                                      "vertices": [[-5e10, -5e10, 0], [5e10, -5e10 + 0.3, 0],
                                                   [-5e10, 5e10 + 0.3, 0]]}),
                  Render(sum(1 for r in range(H) for c in range(W) if c - r < 4.8))),
        json_case("vertex_1e101", "sizes", with_("meshes.sq.vertices.0.0", 1e101),
                  Error(r"meshes\.sq\.vertices\[0\]\[0\]: expected a number in "
                        r"\[-MAX_COORDINATE, MAX_COORDINATE\] \(1e\+100\)")),
        json_case("scale_product_beyond", "sizes",
                  with_("nodes.0.transform", [{"scale": 1e60}, {"scale": 1e60}]),
                  Error(r"render: node a: mesh 'sq' has world coordinates beyond 1e\+100")),
        json_case("camera_1e200", "sizes", with_("camera.position", [0, 0, 1e200]),
                  Error(r"camera\.position\[2\]: expected a number in \[-1e\+100, 1e\+100\]")),
        json_case("camera_1e99_far", "sizes",
                  with_("camera", {"type": "orthographic", "position": [0, 0, 1e99],
                                   "target": [0, 0, 0], "near": 1e98, "far": 2e99}),
                  Error(r"render: ndc_from_world: singular, it defines no centre of projection "
                        r"\(condition number .*too far apart in scale\)")),
        json_case("light_direction_1e-170", "sizes",
                  {**with_("lights", [{"type": "directional", "direction": [0, 0, -1e-170]}]),
                   "nodes": [{"name": "a", "mesh": "sq", "material": "red", "shading": "flat"}]},
                  Render(SQUARE_PIXELS)),
        json_case("up_1e-200", "sizes", with_("camera.up", [0, 1e-200, 0]),
                  Render(SQUARE_PIXELS, oracle=True)),
        json_case("scale_1e-300", "sizes", with_("nodes.0.transform", [{"scale": 1e-300}]),
                  Render(0)),
        json_case("fragments_budget", "sizes",
                  {**with_("image", {"width": 1400, "height": 1400}),
                   "nodes": [{"name": f"n{i}", "mesh": "sq"} for i in range(400)],
                   "meshes": {"sq": square(-5, 5, -5, 5)}},
                  Error(r"render: .* candidate pixels to rasterise, over MAX_FRAGMENTS")),
    ]


def degenerate_cases() -> list[Hostile]:
    tri = lambda vertices, faces=None: with_("meshes.sq", {"primitive": "triangles",  # noqa
                                                           "vertices": vertices,
                                                           **({"faces": faces} if faces else {})})
    one_real = with_("meshes.sq", {**square(), "faces": [[0, 1, 2], [0, 2, 3], [1, 1, 1],
                                                           [0, 1, 1], [0, 0, 2]]})
    doubled = with_("meshes.sq", {**square(), "faces": [[0, 1, 2], [0, 2, 3]] * 2})
    gouraud_cancel = {**with_("meshes.sq", {"primitive": "triangles",
                                            "vertices": [[-0.5, -0.5, 0], [0.5, -0.5, 0],
                                                         [0.5, 0.5, 0], [-0.5, 0.5, 0]],
                                            "faces": [[0, 1, 2], [0, 2, 3], [0, 2, 1]]}),
                      "lights": [{"type": "directional", "direction": [0, 0, -1]}]}
    gouraud_cancel["nodes"][0]["shading"] = "gouraud"
    return [
        json_case("zero_area_point", "degenerate", tri([[0.1, 0.1, 0]] * 3), Render(0)),
        json_case("collinear", "degenerate", tri([[-0.5, 0, 0], [0, 0, 0], [0.5, 0, 0]]),
                  Render(0)),
        json_case("duplicate_vertex_face", "degenerate", tri([[-0.5, -0.5, 0], [0.5, -0.5, 0],
                                                              [0, 0.5, 0]], [[0, 0, 1]]),
                  Render(0)),
        json_case("degenerate_faces_beside_real", "degenerate", one_real,
                  Render(SQUARE_PIXELS, oracle=True)),
        json_case("duplicate_triangles", "degenerate", doubled,
                  Render(SQUARE_PIXELS, oracle=True)),
        # A full turn about an axis 1e-200 long: the reference and pyrender draw the square as
        # unturned (pyrender once refused it as sheared, after seven RuntimeWarnings).
        json_case("rotation_axis_1e-200", "degenerate",
                  with_("nodes.0.transform", [{"rotate": {"axis": [1e-200, 0, 0],
                                                          "degrees": 360}}]),
                  Render(SQUARE_PIXELS, oracle=True)),
        json_case("clockwise_backface", "degenerate",
                  with_("meshes.sq", {**square(), "faces": [[0, 2, 1], [0, 3, 2]]}), Render(0)),
        json_case("edge_on", "degenerate", tri([[-0.5, 0, -1], [0.5, 0, -1], [0, 0, 1]]),
                  Render(0)),
        json_case("behind_camera", "degenerate",
                  with_("meshes.sq", square(z=5.0)), Render(0)),
        json_case("beyond_far", "degenerate", with_("meshes.sq", square(z=-20.0)), Render(0)),
        json_case("subpixel_between_centres", "degenerate",
                  with_("meshes.sq", square(0.001, 0.01, 0.001, 0.01)), Render(0)),
        json_case("gouraud_cancelling_normals", "degenerate", gouraud_cancel,
                  Render(SQUARE_PIXELS)),
        json_case("projective_matrix", "degenerate",
                  with_("nodes.0.transform", [{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0],
                                                          [0, 0, 1, 0], [0, 0, 0.5, 1]]}]),
                  Render(SQUARE_PIXELS)),
        json_case("unused_vertices", "degenerate",
                  with_("meshes.sq", {**square(), "vertices": square()["vertices"]
                                      + [[1e99, 1e99, 1e99]]}),
                  Render(SQUARE_PIXELS)),
    ]


def graph_cases() -> list[Hostile]:
    deep = [{"name": "n0"}] + [{"name": f"n{i}", "parent": f"n{i - 1}",
                                "transform": [{"translate": [1e-4, 0, 0]}]}
                               for i in range(1, 10_000)]
    deep[-1].update(mesh="sq", shading="unlit")
    fan = [{"name": "g"}] + [{"name": f"c{i}", "parent": "g", "mesh": "dot",
                              "transform": [{"translate": [-0.9 + 0.125 * (i % 15),
                                                           -0.9 + 0.125 * (i // 15), 0]}]}
                             for i in range(225)]
    dot = square(-0.03, 0.03, -0.03, 0.03)      # covers one pixel centre per copy
    fan_doc = {**base(), "meshes": {"dot": dot}, "nodes": fan}
    many = {**base(), "nodes": [{"name": f"n{i}", "mesh": "sq"} for i in range(10_000)]}
    groups = with_("nodes", [{"name": f"g{i}"} for i in range(50)])
    long_chain = [{"name": "r"}] + [{"name": f"x{i}", "parent": "r" if i == 0 else f"x{i - 1}"}
                                    for i in range(99_998)]
    long_chain[-1]["mesh"] = "sq"
    return [
        json_case("chain_10000_deep", "graph", {**base(), "nodes": deep},
                  Render(square_pixels(0.5, 1.5), oracle=True)),
        json_case("fan_225_children", "graph", fan_doc, Render(225)),   # pyrender: 107 s, see README
        json_case("instances_10000_same_place", "graph", many, Render(SQUARE_PIXELS),
                  slow=True),
        json_case("groups_only", "graph", groups, Render(0)),
        json_case("chain_99999_groups", "graph", {**base(), "nodes": long_chain},
                  Render(SQUARE_PIXELS)),
        json_case("parent_is_root_name", "graph", with_("nodes.0.parent", "<root>"),
                  Render(SQUARE_PIXELS)),
        # 63 coincident copies of one square: every pixel is a depth tie among them, so which id
        # wins is the renderers' draw order, not a difference of geometry (and a tie with no
        # crossing in sight is not excused: it looks like a relabelled object). The pixel count
        # is judged.
        json_case("instancing_doubling_63", "graph", with_("nodes", doubling(6, "sq")),
                  Render(SQUARE_PIXELS)),
        json_case("instance_cycle", "graph",
                  with_("nodes", [{"name": "a"}, {"name": "b", "parent": "a", "instance": "a"}]),
                  Error(r"nodes\[1\]\.instance: expected a node that is not above this one")),
        json_case("node_named_root", "graph", with_("nodes.0.name", "<root>"),
                  Error(r"nodes\[0\]\.name: expected a name not used by another node, "
                        r"got '<root>'")),
        json_case("transform_list_1000_steps", "graph",
                  with_("nodes.0.transform", [{"rotate_z": 0.36}] * 1000),
                  Render(SQUARE_PIXELS)),
    ]


OBJ_SQUARE = ("v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\n"
              "f 1 2 3\nf 1 3 4\n")


def mesh_document(path: str) -> dict:
    return with_("meshes.sq", {"primitive": "file", "path": path})


def mesh_case(name, path, files, expect) -> Hostile:
    return Hostile(name, "meshes", {"scene.json": js(mesh_document(path)), **files}, expect)


def mesh_cases() -> list[Hostile]:
    stl_lie = b"\0" * 80 + struct.pack("<I", 10 ** 9)               # claims 1e9 triangles
    ply_lie = (b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
               b"property float x\nproperty float y\nproperty float z\nend_header\n" + b"\0" * 64)
    E = Error
    where = r"meshes\.sq\.path: expected "
    return [
        mesh_case("obj_good", "square.obj", {"square.obj": OBJ_SQUARE},
                  Render(SQUARE_PIXELS, oracle=True)),
        mesh_case("obj_in_subfolder", "sub/square.obj", {"sub/square.obj": OBJ_SQUARE},
                  Render(SQUARE_PIXELS)),
        mesh_case("obj_link_inside", "link.obj", {"square.obj": OBJ_SQUARE,
                                                  "link.obj": ("link", "square.obj")},
                  Render(SQUARE_PIXELS)),
        mesh_case("path_absolute", "/etc/passwd", {}, E(where + r"a path relative to the scene's folder")),
        mesh_case("path_dotdot", "../outside.obj", {}, E(where + r"a path inside the scene's folder \(no '\.\.'\)")),
        mesh_case("path_dotdot_inner", "sub/../../x.obj", {}, E(where + r"a path inside the scene's folder \(no '\.\.'\)")),
        mesh_case("link_escaping", "out.obj", {"out.obj": ("link", "/etc/hostname")},
                  E(where + r"a path inside the scene's folder \(a symbolic link leads out of it\)")),
        mesh_case("mesh_link_to_dev_zero", "zero.obj", {"zero.obj": ("link", "/dev/zero")},
                  E(where + r"a path inside the scene's folder \(a symbolic link leads out")),
        mesh_case("link_loop", "loop.obj", {"loop.obj": ("link", "loop.obj")},
                  E(where + r"a (path that resolves|readable mesh file)")),
        mesh_case("mesh_fifo", "pipe.obj", {"pipe.obj": ("fifo",)},
                  E(where + r"a readable mesh file \(.*expected a regular file, got a FIFO\)")),
        mesh_case("mesh_directory", "d.obj", {"d.obj": ("dir",)},
                  E(where + r"a readable mesh file \(.*expected a regular file, got a directory\)")),
        mesh_case("mesh_missing", "absent.obj", {}, E(where + r"a readable mesh file \(.*cannot read the file")),
        mesh_case("mesh_oversize_sparse", "big.obj", {"big.obj": ("sparse", 65 << 20)},
                  E(where + r"a readable mesh file \(.*over MAX_MESH_FILE_BYTES \(64 MiB\)")),
        mesh_case("obj_truncated", "t.obj", {"t.obj": OBJ_SQUARE[:60] + "\nf 1 2 9\n"},
                  E(where + r"(a mesh file trimesh can read|a mesh with faces|face indices)")),
        mesh_case("obj_garbage", "g.obj", {"g.obj": bytes(range(256)) * 64},
                  E(where + r"(a mesh file trimesh can read|a mesh with faces)")),
        mesh_case("obj_empty", "e.obj", {"e.obj": ""},
                  E(where + r"(a mesh file trimesh can read|a mesh with faces)")),
        mesh_case("obj_nan_vertex", "n.obj", {"n.obj": OBJ_SQUARE.replace("v 0.5 0.5 0", "v nan 0.5 0")},
                  E(where + r"a mesh with faces and finite vertices")),
        mesh_case("obj_huge_vertex", "h.obj", {"h.obj": OBJ_SQUARE.replace("v 0.5 0.5 0", "v 1e200 0.5 0")},
                  E(where + r"vertices in \[-MAX_COORDINATE, MAX_COORDINATE\]")),
        mesh_case("stl_count_lie", "lie.stl", {"lie.stl": stl_lie},
                  E(where + r"(a mesh file trimesh can read|a mesh with faces)")),
        mesh_case("ply_count_lie", "lie.ply", {"lie.ply": ply_lie},
                  E(where + r"(a mesh file trimesh can read|a mesh with faces)")),
        mesh_case("stl_garbage", "g.stl", {"g.stl": os.urandom(0) + bytes(range(256)) * 8},
                  E(where + r"(a mesh file trimesh can read|a mesh with faces)")),
        mesh_case("suffix_unknown", "square.txt", {"square.txt": OBJ_SQUARE},
                  E(where + r"a mesh file named \*\.obj")),
        mesh_case("path_nul", "a\x00b.obj", {}, E(where + r"a (path that resolves|readable mesh file)")),
        mesh_case("path_empty", "", {}, E(r"meshes\.sq\.path: expected a non-empty string")),
        mesh_case("path_not_string", 3, {}, E(r"meshes\.sq\.path: expected a non-empty string, got 3")),
    ]


def string_cases() -> list[Hostile]:
    esc = "\x1b[2J\x1b[31mred"
    long = "n" * 200_000
    return [
        json_case("esc_in_name_renders", "strings", with_("nodes.0.name", esc),
                  Render(SQUARE_PIXELS)),
        json_case("esc_in_error", "strings", with_("nodes.0.parent", esc),
                  Error(r"nodes\[0\]\.parent: expected the name of a node defined before this "
                        r"one, got '\\x1b\[2J\\x1b\[31mred'")),
        json_case("esc_in_mesh_key", "strings",
                  with_("meshes", {esc: square()}, with_("nodes.0.mesh", "x")),
                  Error(r"nodes\[0\]\.mesh: expected one of the meshes \(\\x1b\[2J\\x1b\[31mred\)")),
        json_case("newline_in_name_error", "strings", with_("nodes.0.parent", "a\nb\rc"),
                  Error(r"got 'a\\nb\\rc'")),
        json_case("bidi_override_in_error", "strings", with_("nodes.0.parent", "\u202eevil"),
                  Error(r"got '\\u202eevil'")),
        json_case("long_parent_in_error", "strings", with_("nodes.0.parent", long),
                  Error(r"got 'n{10,60}\.\.\.n{10,60}'$")),
        json_case("long_unknown_key", "strings", with_("image." + long, 1),
                  Error(r"image\.n+ \.\.\. n+: expected a known key")),
        json_case("long_name_renders", "strings", with_("nodes.0.name", long),
                  Render(SQUARE_PIXELS)),
        json_case("many_meshes_listed", "strings",
                  with_("meshes", {f"m{i}": square() for i in range(2000)},
                        with_("nodes.0.mesh", "absent")),
                  Error(r"expected one of the meshes \(m0, m1, m10, m100, .*, \.\.\. 1992 more\)")),
        json_case("unicode_names", "strings",
                  with_("nodes", [{"name": "été 🎨", "mesh": "sq", "material": "red"}]),
                  Render(SQUARE_PIXELS, oracle=True)),
        Hostile("not_utf8", "strings", {"scene.toml": TOML_BASE.replace('"a"', '"\xe9t\xe9"')
                                        .encode("latin-1")},
                Error(r"not UTF-8 text \(byte \d+\)"), scene="scene.toml"),
        Hostile("nul_in_toml_string", "strings", {"scene.toml": TOML_BASE.replace('"a"', '"a\x00"')},
                Error(r"not valid TOML"), scene="scene.toml"),
        Hostile("esc_in_filename", "strings", {"s\x1b[31m.json": js(with_("image.width", 0))},
                Error(r"s\\x1b\[31m\.json: image\.width"), scene="s\x1b[31m.json"),
        Hostile("non_utf8_filename", "strings", {b"s\xff.json": js(with_("image.width", 0))},
                Error(r"s\\udcff\.json: image\.width"), scene=b"s\xff.json"),
    ]


def json_variant_cases() -> list[Hostile]:
    text = js(base())
    deep = "[" * 100_000 + "]" * 100_000
    variant = lambda name, body, expect: Hostile(name, "json", {"scene.json": body}, expect)  # noqa
    return [
        variant("json_nan_literal", text.replace('"ymag": 1.0', '"ymag": NaN'),
                Error(r"camera\.ymag: expected a finite number, got nan")),
        variant("json_infinity_literal", text.replace('"ymag": 1.0', '"ymag": Infinity'),
                Error(r"camera\.ymag: expected a finite number, got inf")),
        variant("json_minus_infinity", text.replace('"ymag": 1.0', '"ymag": -Infinity'),
                Error(r"camera\.ymag: expected a finite number, got -inf")),
        variant("json_1e400", text.replace('"ymag": 1.0', '"ymag": 1e400'),
                Error(r"camera\.ymag: expected a finite number, got inf")),
        variant("json_deep_nesting", text[:-1] + ', "x": ' + deep + "}",
                Error(r"not valid JSON: nested too deeply")),
        variant("json_5000_digits", text.replace('"width": 32', '"width": ' + "9" * 5000),
                Error(r"not valid JSON: .*(digits|integer string conversion)")),
        variant("json_duplicate_keys", text.replace('"width": 32', '"width": 0, "width": 32'),
                Render(SQUARE_PIXELS)),
        variant("json_top_level_list", "[1, 2]", Error(r"scene: expected a table, got \[1, 2\]")),
        variant("json_top_level_string", '"scene"', Error(r"scene: expected a table, got 'scene'")),
        variant("json_trailing_comma", text[:-1] + ",}", Error(r"not valid JSON")),
        variant("json_comment", "// a scene\n" + text, Error(r"not valid JSON")),
        variant("json_utf16", text.encode("utf-16"), Error(r"not UTF-8 text|not valid JSON")),
        variant("json_bom", "\ufeff" + text, Error(r"not valid JSON")),
        variant("json_empty", "", Error(r"not valid JSON")),
        variant("json_truncated", text[:len(text) // 2], Error(r"not valid JSON")),
        variant("json_null", "null", Error(r"scene: expected a table$")),
        Hostile("toml_deep_arrays", "json", {"scene.toml": TOML_BASE + "x = " + "[" * 5000
                                              + "]" * 5000 + "\n"},
                Error(r"not valid TOML: nested too deeply"), scene="scene.toml"),
        Hostile("toml_5000_digits", "json", {"scene.toml": TOML_BASE.replace("width = 32",
                                                                            "width = " + "9" * 5000)},
                Error(r"not valid TOML: .*(digits|integer string conversion)"), scene="scene.toml"),
        Hostile("toml_datetime_width", "json", {"scene.toml": TOML_BASE.replace(
            "width = 32", "width = 1979-05-27T07:32:00Z")},
                Error(r"image\.width: expected an integer, got datetime"), scene="scene.toml"),
        Hostile("toml_good", "json", {"scene.toml": TOML_BASE}, Render(SQUARE_PIXELS, oracle=True),
                scene="scene.toml"),
        Hostile("toml_wrong_suffix_is_toml", "json", {"scene.txt": js(base())},
                Error(r"not valid TOML"), scene="scene.txt"),
    ]


def file_cases() -> list[Hostile]:
    return [
        Hostile("dev_zero", "files", {}, Error(r"^/dev/zero: expected a regular file, got a "
                                               r"character device$"), scene="/dev/zero"),
        Hostile("dev_urandom", "files", {}, Error(r"expected a regular file, got a character "
                                                  r"device"), scene="/dev/urandom"),
        Hostile("dev_null", "files", {}, Error(r"expected a regular file, got a character device"),
                scene="/dev/null"),
        Hostile("fifo", "files", {"pipe.toml": ("fifo",)},
                Error(r"pipe\.toml: expected a regular file, got a FIFO"), scene="pipe.toml"),
        Hostile("directory", "files", {"d.toml": ("dir",)},
                Error(r"d\.toml: expected a regular file, got a directory"), scene="d.toml"),
        Hostile("missing", "files", {}, Error(r"absent\.toml: cannot read the file \(No such "
                                              r"file or directory\)"), scene="absent.toml"),
        Hostile("link_to_dev_zero", "files", {"z.toml": ("link", "/dev/zero")},
                Error(r"z\.toml: expected a regular file, got a character device"),
                scene="z.toml"),
        Hostile("dangling_link", "files", {"l.toml": ("link", "nowhere.toml")},
                Error(r"l\.toml: cannot read the file"), scene="l.toml"),
        Hostile("oversize_sparse", "files", {"big.toml": ("sparse", (16 << 20) + 1)},
                Error(r"big\.toml: the file is 16\.0 MiB, over MAX_SCENE_FILE_BYTES \(16 MiB\)"),
                scene="big.toml"),
        Hostile("oversize_real", "files", {"big.json": " " * (17 << 20) + js(base())},
                Error(r"big\.json: the file is 17\.0 MiB, over MAX_SCENE_FILE_BYTES"),
                scene="big.json"),
        Hostile("empty_toml", "files", {"e.toml": ""},
                Error(r"e\.toml: image: expected this section to be present"), scene="e.toml"),
        Hostile("nul_bytes_toml", "files", {"n.toml": b"\0" * 100},
                Error(r"n\.toml: not valid TOML"), scene="n.toml"),
        Hostile("unreadable", "files", {"u.toml": ("mode", 0)},
                # root reads a file of mode 000; anyone else is refused
                Render(SQUARE_PIXELS) if os.geteuid() == 0 else
                Error(r"u\.toml: cannot read the file \(Permission denied\)"), scene="u.toml"),
    ]


def corpus() -> list[Hostile]:
    cases = (file_cases() + field_cases() + non_finite_cases() + size_cases()
             + degenerate_cases() + graph_cases() + mesh_cases() + string_cases()
             + json_variant_cases())
    names = [c.name for c in cases]
    assert len(names) == len(set(names)), "corpus names must be unique"
    return cases


def materialise(case: Hostile, folder) -> bytes | str:
    """Write the case's files under ``folder``; return the scene path to give the loader."""
    folder = os.fsencode(folder)
    os.makedirs(folder, exist_ok=True)
    for relative, content in case.files.items():
        path = os.path.join(folder, os.fsencode(relative))
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if isinstance(content, tuple):
            kind = content[0]
            if kind == "fifo":
                os.mkfifo(path)
            elif kind == "dir":
                os.mkdir(path)
            elif kind == "link":
                os.symlink(content[1], path)
            elif kind == "sparse":
                with open(path, "wb") as stream:
                    stream.truncate(content[1])
            elif kind == "mode":
                with open(path, "w") as stream:
                    stream.write(TOML_BASE)
                os.chmod(path, content[1])
        else:
            with open(path, "wb") as stream:
                stream.write(content.encode("utf-8") if isinstance(content, str) else content)
    scene = os.fsencode(case.scene)
    return os.fsdecode(scene if os.path.isabs(scene) else os.path.join(folder, scene))
