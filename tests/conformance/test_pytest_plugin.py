"""The pytest plugin: oracle fixtures that skip with their reason, and assert_conforms."""
from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from conformance.pytest_plugin import assert_conforms

ROOT = Path(__file__).resolve().parents[2]

# Under pytest-xdist the module's tests share one worker, so that its fixture
# (the plugin user's pytest run) is made once per test run.
pytestmark = pytest.mark.xdist_group(__name__)

# Another project's tests, as the README shows them. PyOpenGL is pointed at a platform that does
# not exist, so the OpenGL oracle is really missing in that run; VTK renders through EGL.
EXAMPLE = '''
import dataclasses

from conformance.pytest_plugin import assert_conforms
from reference_impl.pipeline import render


def test_trimesh_fixture_is_the_adapter(trimesh_oracle):
    assert trimesh_oracle.name == "trimesh"


def test_opengl_fixture_skips_when_missing(opengl_oracle):
    raise AssertionError("unreachable: the OpenGL oracle cannot start here")


def test_triangle_geometry_conforms_to_vtk(vtk_oracle):
    measured = assert_conforms("triangle", vtk_oracle, metrics=[
        "silhouette.mismatch_outside_edge", "ids.mismatch_unexplained", "depth.max_rel"])
    assert measured["depth.pixels"] > 0


class FarRenderer:
    """A renderer of the user's that puts everything 1 % too far."""
    def render(self, scene):
        result = render(scene)
        return dataclasses.replace(result, depth=result.depth * 1.01)


def test_far_renderer_fails_on_depth():
    assert_conforms("triangle", FarRenderer())
'''


@pytest.fixture(scope="module")
def example_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("plugin-user")
    (folder / "test_example.py").write_text(EXAMPLE)
    (folder / "pytest.ini").write_text("[pytest]\n")
    environment = {**os.environ, "PYTHONPATH": str(ROOT), "PYOPENGL_PLATFORM": "no-such-platform"}
    completed = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "conformance.pytest_plugin", "-p",
         "no:cacheprovider", "-c", str(folder / "pytest.ini"), "--basetemp",
         str(folder / "tmp"), "-rs", "-q", str(folder / "test_example.py")],
        cwd=folder, env=environment, capture_output=True, text=True, timeout=300)
    return completed.stdout + completed.stderr


def test_plugin_fixtures_and_assert_conforms_in_another_project(example_run):
    assert "2 passed" in example_run and "1 failed" in example_run and "1 skipped" in example_run
    assert "oracle opengl not available: OpenGL fixed-function cannot start on " \
           "no-such-platform" in example_run


def test_assert_conforms_failure_names_the_criterion_and_value(example_run):
    assert "triangle rendered by FarRenderer does not conform" in example_run
    assert "depth.max_rel = 0.01 (criterion <= 0.0001)" in example_run


def test_assert_conforms_unknown_metric_is_refused():
    with pytest.raises(ValueError, match="no criterion of `conformance compare` for color.flop"):
        assert_conforms("triangle", "vtk", metrics=["color.flop"])


def test_pyproject_declares_the_pytest11_entry_point():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["entry-points"]["pytest11"] == {
        "conformance.pytest_plugin": "conformance.pytest_plugin"}


def test_assert_conforms_known_divergence_passes_and_own_criteria_judge(vtk_oracle):
    # The suite's checks: VTK's Gouraud is a known divergence, so the assertion holds, with the
    # divergence in the returned metrics; a criterion of the user's is judged instead.
    from conformance.judging.criteria import AtLeast
    measured = assert_conforms("lit_gouraud", vtk_oracle)
    assert 115.831 <= measured["flat.max_abs_255"] <= 117.831
    assert measured["per_pixel.max_abs_255"] <= 1.0
    with pytest.raises(pytest.fail.Exception, match=r"color.ssim = 0.978\d* \(criterion >= 0.99\)"):
        assert_conforms("lit_gouraud", vtk_oracle, metrics={"color.ssim": AtLeast(0.99)})
