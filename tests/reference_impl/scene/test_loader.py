"""The scene file format: valid TOML and JSON scenes, and one SceneError for each malformed file
naming the file, the field and the expectation in one line."""
import json
from pathlib import Path

import numpy as np
import pytest

from reference_impl.geometry.transforms import compose, rotation, scaling, translation
from reference_impl.scene.graph import instances
from reference_impl.scene.loader import MAX_IMAGE_SIDE, SceneError, load_scene, parse_scene
from reference_impl.scene.model import SHADING_MODES
from tests.reference_impl.scene.documents import doubling, toml_text

SCENES_DIR = Path(__file__).resolve().parents[3] / "scenes"

def minimal_document():
    return {"image": {"width": 4, "height": 3},
            "camera": {"type": "perspective", "position": [0.0, 0.0, 3.0],
                       "target": [0.0, 0.0, 0.0], "near": 0.5, "far": 20.0},
            "meshes": {"tri": {"primitive": "triangles",
                               "vertices": [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                               "faces": [[0, 1, 2]]}},
            "nodes": [{"name": "a", "mesh": "tri"}]}


# The same scene in TOML, and two of its sections as they stand in it.
MINIMAL_TOML = toml_text(minimal_document())
CAMERA_BLOCK = toml_text({"camera": minimal_document()["camera"]})
NODES_BLOCK = toml_text({"nodes": minimal_document()["nodes"]})


def write(tmp_path, text, name="scene.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def scene_error(path) -> str:
    with pytest.raises(SceneError) as info:
        load_scene(path)
    message = str(info.value)
    assert "\n" not in message, "a scene error is one line"
    assert message.startswith(f"{path}: "), "a scene error starts with the file"
    return message


# -------------------------------------------------------------------------------- valid files
def test_load_scene_minimal_toml(tmp_path):
    scene = load_scene(write(tmp_path, MINIMAL_TOML, "tiny.toml"))
    assert (scene.width, scene.height, scene.name) == (4, 3, "tiny")
    assert scene.background == (0.0, 0.0, 0.0)
    camera = scene.camera
    assert (camera.type, camera.position, camera.target, camera.up) == \
        ("perspective", (0.0, 0.0, 3.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert (camera.near, camera.far, camera.yfov_deg) == (0.5, 20.0, 45.0)
    mesh = scene.meshes["tri"]
    assert mesh.vertices.dtype == np.float64 and mesh.faces.dtype == np.int64
    np.testing.assert_array_equal(mesh.triangles, [[[0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    assert set(scene.materials) == {"default"} and scene.lights == []
    [node] = scene.root.children
    assert (node.name, node.mesh, node.material, node.shading) == ("a", "tri", "default", "flat")
    np.testing.assert_array_equal(node.parent_from_node, np.eye(4))


def test_load_scene_json_same_as_toml(tmp_path):
    from_json = load_scene(write(tmp_path, json.dumps(minimal_document()), "tiny.json"))
    from_toml = load_scene(write(tmp_path, MINIMAL_TOML, "tiny.toml"))
    assert from_json.camera == from_toml.camera
    assert (from_json.width, from_json.height, from_json.name) == (4, 3, "tiny")
    np.testing.assert_array_equal(from_json.meshes["tri"].vertices,
                                  from_toml.meshes["tri"].vertices)


def test_load_scene_full_toml(tmp_path):
    text = MINIMAL_TOML.replace("height = 3", "height = 3\nbackground = [0.1, 0.2, 0.3]") + """
[[nodes]]
name = "b"
parent = "a"
mesh = "box"
material = "clay"
shading = "unlit"
transform = [{ translate = [1, 0, 0] }, { rotate_z = 90 }, { scale = 2 },
             { rotate = { axis = [0, 0, 1], degrees = 0 } },
             { matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] }]

[materials.clay]
color = [0.8, 0.5, 0.3]
specular = 0.5
shininess = 10

[meshes.box]
primitive = "cube"
size = 2.0

[meshes.ball]
primitive = "icosphere"
subdivisions = 1
radius = 0.5

[[lights]]
type = "ambient"
intensity = 0.2

[[lights]]
type = "spot"
position = [0, 5, 0]
direction = [0, -1, 0]
cutoff_deg = 30
exponent = 2
"""
    scene = load_scene(write(tmp_path, text))
    assert scene.background == (0.1, 0.2, 0.3)
    assert scene.materials["clay"].specular == 0.5 and scene.materials["clay"].shininess == 10
    assert len(scene.meshes["box"].faces) == 12 and len(scene.meshes["ball"].faces) == 80
    assert [light.type for light in scene.lights] == ["ambient", "spot"]
    assert scene.lights[1].direction == (0.0, -1.0, 0.0) and scene.lights[1].cutoff_deg == 30
    node_b = scene.root.children[0].children[0]
    # steps multiply in the order written: the last acts first (scale, rotate, translate)
    expected = compose(translation([1, 0, 0]), rotation("z", 90), scaling(2))
    np.testing.assert_allclose(node_b.parent_from_node, expected, atol=1e-15)
    np.testing.assert_allclose(node_b.parent_from_node @ [1, 0, 0, 1], [1, 2, 0, 1], atol=1e-15)
    assert node_b.shading == "unlit" and node_b.material == "clay"


def test_load_scene_repository_scenes():
    paths = sorted(SCENES_DIR.glob("*.toml"))
    assert paths, "the scene suite exists"
    for path in paths:
        scene = load_scene(path)
        assert instances(scene), f"{path.name} draws something"


def test_parse_scene_without_a_file():
    scene = parse_scene(minimal_document())
    assert scene.name == "scene" and scene.width == 4
    with pytest.raises(SceneError, match=r"^<scene>: image\.width"):
        parse_scene({**minimal_document(), "image": {"width": 0, "height": 3}})


# -------------------------------------------------------------------------------- malformed
APPEND = ""          # the ``old`` of an edit that appends its ``new`` line(s) to the file's end


def edited(text: str, old: str, new: str) -> str:
    """``text`` with its one ``old`` replaced by ``new``; ``old = APPEND`` adds ``new`` at the
    end, which is the minimal scene's node (or a new section, where ``new`` opens one)."""
    if old == APPEND:
        return text + new + "\n"
    assert text.count(old) == 1, f"the edit's text {old!r} occurs once"
    return text.replace(old, new)


MALFORMED = {
    # name: (the text of MINIMAL_TOML edited, its replacement, the field, the expectation)
    "wrong type": ("width = 4", 'width = "big"',
                   "image.width", "expected an integer, got 'big'"),
    "non-integral width": ("width = 4", "width = 4.5",
                           "image.width", "expected an integer, got 4.5"),
    "boolean width": ("width = 4", "width = true",
                      "image.width", "expected an integer, got True"),
    "missing width": ("width = 4\n", "",
                      "image.width", "expected an integer"),
    "missing camera": (CAMERA_BLOCK, "",
                       "camera", "expected this section to be present"),
    "missing nodes": (NODES_BLOCK, "",
                      "nodes", "expected this section to be present"),
    "no nodes": (MINIMAL_TOML, "nodes = []\n" + MINIMAL_TOML.replace(NODES_BLOCK, ""),
                 "nodes", "expected at least one node"),
    "NaN vertex": ("[0.0, 1.0, 0.0]]", "[0.0, 1.0, nan]]",
                   "meshes.tri.vertices[2][2]", "expected a finite number, got nan"),
    "inf position": ("position = [0.0, 0.0, 3.0]", "position = [0.0, -inf, 3.0]",
                     "camera.position[1]", "expected a finite number, got -inf"),
    "short vertex": ("[1.0, 0.0, 0.0],", "[1.0, 0.0],",
                     "meshes.tri.vertices[1]", "expected a list of 3 numbers"),
    "unknown key": ("height = 3", "height = 3\ncolour = 1",
                    "image.colour", "expected a known key (background, clip, height, width)"),
    "unknown section": ("[image]", "lighting = 1\n[image]",
                        "lighting", "expected a known key"),
    "unknown camera key": ("near = 0.5", "near = 0.5\nfocal = 2",
                           "camera.focal", "expected a known key"),
    "face index too large": ("faces = [[0, 1, 2]]", "faces = [[0, 1, 3]]",
                             "meshes.tri.faces", "expected vertex indices in [0, 2], got 3"),
    "negative face index": ("faces = [[0, 1, 2]]", "faces = [[0, -1, 2]]",
                            "meshes.tri.faces", "expected vertex indices in [0, 2], got -1"),
    "fractional face index": ("faces = [[0, 1, 2]]", "faces = [[0, 1.5, 2]]",
                              "meshes.tri.faces[0][1]", "expected an integer, got 1.5"),
    "far below near": ("far = 20.0", "far = 0.25",
                       "camera.far", "expected a number greater than camera.near (0.5), got 0.25"),
    "far equal to near": ("far = 20.0", "far = 0.5",
                          "camera.far", "expected a number greater than camera.near"),
    "zero near": ("near = 0.5", "near = 0.0",
                  "camera.near", "expected a number in"),
    "target is position": ("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 3.0]",
                           "camera.target", "expected a point different from camera.position"),
    "up parallel to view": ("near = 0.5", "up = [0.0, 0.0, -2.0]\nnear = 0.5",
                            "camera.up", "expected a direction not parallel to the viewing"),
    "unknown camera type": ('type = "perspective"', 'type = "fisheye"', "camera.type",
                            "expected one of 'perspective', 'orthographic', "
                            "'oblique', got 'fisheye'"),
    "yfov 180": ("near = 0.5", "yfov_deg = 180\nnear = 0.5",
                 "camera.yfov_deg", "expected a number in [0.001, 179.0], got 180"),
    "unknown mesh": ('mesh = "tri"', 'mesh = "trio"',
                     "nodes[0].mesh", "expected one of the meshes (tri), got 'trio'"),
    "unknown material": (APPEND, 'material = "gold"', "nodes[0].material",
                         "expected one of the materials (default), got 'gold'"),
    "unknown parent": (APPEND, 'parent = "ghost"', "nodes[0].parent",
                       "expected the name of a node defined before this one, got 'ghost'"),
    "parent defined later": (NODES_BLOCK, NODES_BLOCK.replace('"a"', '"a"\nparent = "b"')
                             + '[[nodes]]\nname = "b"\n', "nodes[0].parent",
                             "expected the name of a node defined before this one, got 'b'"),
    "duplicate node names": (APPEND, '[[nodes]]\nname = "a"',
                             "nodes[1].name", "expected a name not used by another node, got 'a'"),
    "empty node name": ('name = "a"', 'name = ""',
                        "nodes[0].name", "expected a non-empty string"),
    "unknown shading": (APPEND, 'shading = "toon"', "nodes[0].shading",
                        "expected one of " + ", ".join(map(repr, SHADING_MODES)) + ", got 'toon'"),
    "zero scale": (APPEND, "transform = [{ scale = [1.0, 0.0, 1.0] }]",
                   "nodes[0].transform[0].scale", "expected non-zero factors"),
    "zero isotropic scale": (APPEND, "transform = [{ scale = 0 }]",
                             "nodes[0].transform[0].scale", "expected non-zero factors"),
    "zero rotate axis": (APPEND, "transform = [{ rotate = { axis = [0, 0, 0], degrees = 30 } }]",
                         "nodes[0].transform[0].rotate.axis", "expected a non-zero axis"),
    "short rotate axis": (APPEND, "transform = [{ rotate = { axis = [0, 1], degrees = 30 } }]",
                          "nodes[0].transform[0].rotate.axis", "expected a list of 3 numbers"),
    "rotate without degrees": (APPEND, "transform = [{ rotate = { axis = [0, 1, 0] } }]",
                               "nodes[0].transform[0].rotate.degrees", "expected a finite number"),
    "unknown transform step": (APPEND, "transform = [{ rotate_w = 30 }]",
                               "nodes[0].transform[0].rotate_w",
                               "expected one of translate, scale"),
    "two steps in one": (APPEND, "transform = [{ rotate_x = 30, rotate_y = 10 }]",
                         "nodes[0].transform[0]", "expected exactly one of translate"),
    "transform not a list": (APPEND, "transform = { translate = [1, 0, 0] }",
                             "nodes[0].transform", "expected a list of tables"),
    "singular matrix": (APPEND, "transform = [{ matrix = [[1, 0, 0, 0], [0, 1, 0, 0], "
                                "[0, 0, 0, 0], [0, 0, 0, 1]] }]",
                        "nodes[0].transform[0].matrix", "expected an invertible 4x4 matrix"),
    "3x4 matrix": (APPEND, "transform = [{ matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }]",
                   "nodes[0].transform[0].matrix", "expected an invertible 4x4 matrix"),
    "image too large": ("width = 4", "width = 10000",
                        "image.width", f"expected a number in [1, {MAX_IMAGE_SIDE}], got 10000"),
    "zero height": ("height = 3", "height = 0",
                    "image.height", "expected a number in [1, 8192], got 0"),
    "background out of range": ("height = 3", "height = 3\nbackground = [0, 2, 0]",
                                "image.background[1]", "expected a number in [0, 1], got 2"),
    "unknown primitive": ('primitive = "triangles"', 'primitive = "torus"',
                          "meshes.tri.primitive", "expected one of 'triangles', 'cube'"),
    "key of another primitive": ('primitive = "triangles"', 'primitive = "triangles"\nradius = 2',
                                 "meshes.tri.radius", "expected a known key"),
    "no vertices": ("[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]", "[]",
                    "meshes.tri.vertices", "expected a non-empty list of 3-number lists"),
    "too many subdivisions": (APPEND, '[meshes.ball]\nprimitive = "icosphere"\nsubdivisions = 9',
                              "meshes.ball.subdivisions", "expected a number in [0, 8], got 9"),
    "missing mesh file": (APPEND, '[meshes.bunny]\nprimitive = "file"\npath = "no_such_bunny.obj"',
                          "meshes.bunny.path", "expected"),
    "material colour out of range": (APPEND, "[materials.red]\ncolor = [1.5, 0, 0]",
                                     "materials.red.color[0]", "expected a number in [0, 1]"),
    "negative shininess": (APPEND, "[materials.red]\nshininess = -1",
                           "materials.red.shininess", "expected a number in [0, 10000.0]"),
    "unknown light type": (APPEND, '[[lights]]\ntype = "laser"',
                           "lights[0].type", "expected one of 'ambient', 'directional'"),
    "point light without position": (APPEND, '[[lights]]\ntype = "point"', "lights[0].position",
                                     "expected a list of 3 numbers for a point light"),
    "zero light direction": (APPEND, '[[lights]]\ntype = "directional"\ndirection = [0, 0, 0]',
                             "lights[0].direction", "expected a non-zero direction"),
    "spot cutoff above 90": (APPEND, '[[lights]]\ntype = "spot"\nposition = [0, 1, 0]\n'
                                     'direction = [0, -1, 0]\ncutoff_deg = 120',
                             "lights[0].cutoff_deg", "expected a number in [0, 90]"),
    "ambient light with a position": (APPEND, '[[lights]]\ntype = "ambient"\nposition = [0, 1, 0]',
                                      "lights[0].position", "expected a known key"),
}


@pytest.mark.parametrize("old, new, field, expectation", MALFORMED.values(),
                         ids=MALFORMED.keys())
def test_load_scene_malformed(tmp_path, old, new, field, expectation):
    message = scene_error(write(tmp_path, edited(MINIMAL_TOML, old, new)))
    assert f": {field}: {expectation}" in message


def test_load_scene_invalid_toml_syntax(tmp_path):
    path = write(tmp_path, MINIMAL_TOML.replace("width = 4", "width = = 4"))
    assert "not valid TOML" in scene_error(path)


def test_load_scene_invalid_json_syntax(tmp_path):
    path = write(tmp_path, json.dumps(minimal_document())[:-5], "bad.json")
    assert "not valid JSON" in scene_error(path)


def test_load_scene_json_not_a_table(tmp_path):
    path = write(tmp_path, "[1, 2, 3]", "list.json")
    assert ": scene: expected a table, got [1, 2, 3]" in scene_error(path)


def test_load_scene_json_nan(tmp_path):
    document = minimal_document()
    document["camera"]["near"] = float("nan")
    path = write(tmp_path, json.dumps(document), "nan.json")      # json writes the NaN literal
    assert ": camera.near: expected a finite number, got nan" in scene_error(path)


def test_load_scene_missing_file(tmp_path):
    assert "cannot read the file (No such file or directory)" in scene_error(tmp_path / "no.toml")


def test_load_scene_directory(tmp_path):
    (tmp_path / "dir.toml").mkdir()
    assert scene_error(tmp_path / "dir.toml").endswith("expected a regular file, got a directory")


def test_load_scene_not_utf8(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes(MINIMAL_TOML.replace('"a"', '"\xe9t\xe9"').encode("latin-1"))
    assert scene_error(path).endswith("not UTF-8 text (byte 274)")


def test_parse_scene_camera_up_parallel_in_json_structure():
    document = minimal_document()
    document["camera"]["up"] = [0, 0, 5]
    with pytest.raises(SceneError, match=r"^<scene>: camera\.up: expected a direction not "
                                         r"parallel"):
        parse_scene(document)


def test_parse_scene_camera_zero_up():
    document = minimal_document()
    document["camera"]["up"] = [0, 0, 0]
    with pytest.raises(SceneError, match=r"camera\.up"):
        parse_scene(document)


@pytest.mark.parametrize("key, value", [("parent", ["a"]), ("mesh", ["tri"]),
                                        ("material", {"name": "x"})])
def test_parse_scene_unhashable_reference(key, value):
    document = minimal_document()
    document["nodes"].append({"name": "b", key: value})
    with pytest.raises(SceneError, match=rf"nodes\[1\]\.{key}"):
        parse_scene(document)


# -------------------------------------------------------------------------------- steps as data
def test_parse_scene_steps_kept_as_data_in_order():
    document = minimal_document()
    document["nodes"][0]["transform"] = [
        {"translate": [1, 2, 3]}, {"scale": 2}, {"scale": [1, 2, 3]}, {"rotate_x": 10},
        {"rotate_y": 20}, {"rotate_z": 30}, {"rotate": {"axis": [0, 1, 1], "degrees": 40}},
        {"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]
    node = parse_scene(document).root.children[0]
    assert node.steps == (
        ("translate", (1.0, 2.0, 3.0)), ("scale", (2.0, 2.0, 2.0)), ("scale", (1.0, 2.0, 3.0)),
        ("rotate_x", 10.0), ("rotate_y", 20.0), ("rotate_z", 30.0),
        ("rotate", ((0.0, 1.0, 1.0), 40.0)),
        ("matrix", ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0),
                    (0.0, 0.0, 0.0, 1.0))))


def test_parse_scene_no_transform_no_steps():
    assert parse_scene(minimal_document()).root.children[0].steps == ()


def test_node_built_from_a_matrix_has_one_matrix_step():
    from reference_impl.scene.model import Node
    node = Node("n", translation([1, 2, 3]))
    (kind, value), = node.steps
    assert kind == "matrix"
    np.testing.assert_array_equal(np.array(value), translation([1, 2, 3]))


# -------------------------------------------------------------------------------- instance (DAG)
def _dag_document(*extra):
    document = minimal_document()
    document["nodes"] = [
        {"name": "axle", "transform": [{"translate": [0, 1, 0]}]},
        {"name": "left", "parent": "axle", "mesh": "tri"},
        {"name": "right", "parent": "axle", "mesh": "tri", "transform": [{"translate": [2, 0, 0]}]},
        {"name": "again", "instance": "axle", "transform": [{"scale": [1, 3, 1]}]}, *extra]
    return document


def test_parse_scene_instance_shares_the_node_object():
    root = parse_scene(_dag_document()).root
    axle, again = root.children
    assert again.children == [axle] and again.children[0] is axle
    assert again.mesh is None and again.steps == (("scale", (1.0, 3.0, 1.0)),)


def test_parse_scene_instance_is_drawn_twice_below_its_own_transform():
    found = instances(parse_scene(_dag_document()))
    assert [i.path for i in found] == [("axle", "left"), ("axle", "right"),
                                       ("again", "axle", "left"), ("again", "axle", "right")]
    assert [i.id for i in found] == [0, 1, 2, 3]
    np.testing.assert_allclose(found[3].world_from_object,
                               scaling([1, 3, 1]) @ translation([0, 1, 0]) @ translation([2, 0, 0]))


def test_parse_scene_child_added_after_instancing_appears_in_both():
    found = instances(parse_scene(_dag_document({"name": "late", "parent": "axle",
                                                 "mesh": "tri"})))
    assert [i.path[-1] for i in found] == ["left", "right", "late", "left", "right", "late"]


@pytest.mark.parametrize("extra, field, expectation", [
    ({"name": "x", "instance": "nobody"}, "nodes[4].instance",
     "expected the name of a node defined before this one, got 'nobody'"),
    ({"name": "x", "instance": 3}, "nodes[4].instance", "expected the name of a node"),
    ({"name": "x", "instance": "<root>"}, "nodes[4].instance", "expected the name of a node"),
    ({"name": "x", "instance": "x"}, "nodes[4].instance", "expected the name of a node"),
    ({"name": "x", "instance": "axle", "mesh": "tri"}, "nodes[4].mesh",
     "expected no mesh on a node that instances another"),
    ({"name": "x", "parent": "left", "instance": "axle"}, "nodes[4].instance",
     "expected a node that is not above this one (instancing 'axle' under 'left' makes a cycle)"),
    ({"name": "x", "parent": "again", "instance": "again"}, "nodes[4].instance",
     "expected a node that is not above this one (instancing 'again' under 'again'"),
])
def test_parse_scene_bad_instance(extra, field, expectation):
    with pytest.raises(SceneError) as info:
        parse_scene(_dag_document(extra), source="dag.toml")
    assert str(info.value).startswith(f"dag.toml: {field}: {expectation}")
    assert "\n" not in str(info.value)


def test_parse_scene_cycle_through_a_second_parent_is_found():
    # "left" sits below "axle" and, through the instance, below "again" too: instancing "again"
    # under "left" would close a loop through the second path.
    with pytest.raises(SceneError, match="makes a cycle"):
        parse_scene(_dag_document({"name": "x", "parent": "left", "instance": "again"}))


def test_parse_scene_instance_doubling_chain_is_limited():
    from reference_impl.scene.loader import MAX_OCCURRENCES
    document = minimal_document()
    document["nodes"] = doubling(20, "tri")     # the root holds n0 .. n19: 2^20 - 1 occurrences
    with pytest.raises(SceneError) as info:
        parse_scene(document, source="chain.toml")
    assert str(info.value) == (f"chain.toml: nodes: expected at most MAX_INSTANCES "
                               f"({MAX_OCCURRENCES:,}) drawn meshes once instances are expanded, "
                               f"got {2 ** 20 - 1}")
