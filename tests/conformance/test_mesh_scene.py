"""A bare mesh file framed as a scene: the automatic camera, the printed TOML, bad files."""
from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

from conformance.judging.scene_checks import scene_digest
from conformance.mesh_scene import SHADINGS, mesh_scene, mesh_scene_toml, shipped_meshes
from reference_impl.pipeline import render
from reference_impl.scene.loader import load_scene
from reference_impl.scene.mesh_files import read_mesh
from reference_impl.scene.reading import SceneError

MESHES = shipped_meshes()
pytestmark = pytest.mark.skipif(not MESHES, reason="pyvista's example meshes are not installed")


def test_mesh_scene_camera_at_the_issue_s_first_viewpoint():
    scene, _ = mesh_scene(MESHES["airplane"])
    vertices, _ = read_mesh(MESHES["airplane"])
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    diagonal = np.linalg.norm(high - low)
    direction = np.array([0.6, 0.9, 1.4]) / np.linalg.norm([0.6, 0.9, 1.4])
    expected = (low + high) / 2 + 1.3 * diagonal * direction
    assert np.allclose(scene.camera.position, expected, rtol=0, atol=1e-9 * diagonal)
    assert np.allclose(scene.camera.target, (low + high) / 2)
    assert scene.camera.yfov_deg == pytest.approx(math.degrees(2 * math.asin(1 / 2.6)))


@pytest.mark.parametrize("shading", SHADINGS)
def test_mesh_scene_toml_reproduces_it_through_the_scene_loader(tmp_path, shading):
    copy = tmp_path / "nut.ply"
    shutil.copy(MESHES["nut"], copy)
    scene, text = mesh_scene(copy, direction=(-1.0, 0.2, 0.5), shading=shading)
    saved = tmp_path / "my_nut.toml"
    saved.write_text(text)
    loaded = load_scene(saved)
    assert scene_digest(loaded) == scene_digest(scene)
    ours, theirs = render(scene), render(loaded)
    assert np.array_equal(ours.color, theirs.color) and np.array_equal(ours.depth, theirs.depth)


@pytest.mark.parametrize("name, content, message", [
    ("broken.ply", b"ply\nformat nonsense\n", "expected a mesh file trimesh can read"),
    ("empty.obj", b"# nothing\n", "expected a mesh"),
    ("absent.stl", None, "expected an existing mesh file"),
])
def test_mesh_scene_bad_file_is_one_line(tmp_path, name, content, message):
    path = tmp_path / name
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(SceneError) as error:
        mesh_scene(path)
    assert str(error.value).startswith(f"{path}: {message}")
    assert "\n" not in str(error.value)


def test_mesh_scene_toml_refuses_a_camera_inside_the_bounding_sphere():
    with pytest.raises(SceneError, match="expected a camera distance > 0.5 diagonals"):
        mesh_scene_toml(MESHES["ant"], distance=0.5)
    with pytest.raises(SceneError, match="expected a camera direction of length > 0"):
        mesh_scene_toml(MESHES["ant"], direction=(0.0, 0.0, 0.0))


@pytest.mark.parametrize("suffix", ["obj", "stl", "off", "glb"])
def test_mesh_scene_every_mesh_format_frames_the_same_geometry(tmp_path, suffix):
    # The sphere exported by trimesh in each format: the same framing, pixels and depths (STL
    # keeps no shared vertices, which the geometry does not see).
    trimesh = pytest.importorskip("trimesh")
    exported = tmp_path / f"sphere.{suffix}"
    trimesh.load(MESHES["sphere"], force="mesh", process=False).export(exported)
    ply, other = render(mesh_scene(MESHES["sphere"])[0]), render(mesh_scene(exported)[0])
    assert np.array_equal(ply.coverage, other.coverage)
    assert np.array_equal(ply.depth, other.depth)
