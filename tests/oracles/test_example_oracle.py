"""The worked example, examples/screen_depth: a third-party 3D oracle installed by pip.

The package is installed into a folder of the test's own (``pip install --target``, never into
the project's environment) and that folder is put on the path of each command: its entry point
alone makes the oracle ``example`` known. The command lines are forked from one server
(tests/cli_server.py) started with that path, so that each costs its own work, not the start-up
of a fresh interpreter. Its planted flaw is the depth written at each pixel,
interpolated in screen space instead of perspective-correctly, so the run must fail exactly the
depth cases, and only under a perspective camera (an orthographic or oblique projection is
affine, where the flaw vanishes); coverage and ids must pass, and a scene it cannot draw
(a clip region, transparency, textures) is not-supported.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from markupsafe import escape

from oracles import BUILTIN_ORACLES
from reference_impl.scene.loader import load_scene
from tests.cli_server import Server
from tests.conftest import ROOT

# Under pytest-xdist the module's tests share one worker, so that its fixtures (the installed
# package, the server) are made once per test run.
pytestmark = pytest.mark.xdist_group(__name__)
EXAMPLE = ROOT / "examples" / "screen_depth"


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The folder the example package is installed into (from a copy of its source, so that
    the build leaves nothing in the work tree)."""
    folder = tmp_path_factory.mktemp("example")
    source = shutil.copytree(EXAMPLE, folder / "source")
    target = folder / "site"
    completed = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet",
                                "--no-build-isolation", "--no-deps", "--no-index",
                                "--target", str(target), str(source)],
                               capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    return target


def _environment(site: Path) -> dict[str, str]:
    """Every command's: the package's folder on the path, no oracle cache (each command
    renders with the oracle)."""
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(site)]),
            "CONFORMANCE_ORACLE_CACHE": "off"}


def _run(site: Path, *command: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *command], capture_output=True, text=True, cwd=cwd,
                          env=_environment(site), timeout=600)


@pytest.fixture(scope="module")
def cli(tmp_path_factory, site) -> Iterator[Server]:
    """``python -m conformance.cli`` in every command's environment, each command line forked
    from one server that imported the command line once."""
    server = Server(tmp_path_factory.mktemp("server"), ROOT, _environment(site), timeout=600)
    yield server
    server.close()


def test_example_not_named_by_the_project():
    assert "example" not in BUILTIN_ORACLES
    for path in (ROOT / "pyproject.toml", ROOT / "oracles" / "__init__.py"):
        assert "screen_depth" not in path.read_text(), path


def test_example_doctests(site):
    completed = _run(site, "-c", "import doctest, screen_depth; "
                                 "raise SystemExit(doctest.testmod(screen_depth).failed)")
    assert completed.returncode == 0, completed.stdout + completed.stderr


def test_doctor_lists_example(cli):
    completed = cli.run(["doctor"])
    assert completed.returncode == 0, completed.stderr
    line = next(line for line in completed.stdout.splitlines() if line.split()[0] == "example")
    assert line.split()[1] == "available"
    assert line.endswith("(entry point of screen-depth-example 0.1.0)")


def _perspective(scene: str) -> bool:
    from conformance.scenes import scene_path
    return load_scene(scene_path(scene)).camera.type == "perspective"


def test_run_example_hsr07_fails_its_flaw(cli, tmp_path):
    out = tmp_path / "out"
    completed = cli.run(["run", "--oracle", "example", "--algorithm", "HSR-07", "--out",
                         str(out), "--quiet"])
    assert completed.returncode == 1, completed.stdout + completed.stderr   # its cases fail
    results = json.loads((out / "results.json").read_text())
    cases = results["cases"]
    assert cases and {c["oracle"] for c in cases} == {"example"}
    assert {c["algorithm"] for c in cases} == {"HSR-07"}
    assert results["run"]["oracles"]["example"]["available"]
    by_status: dict[str, list[dict]] = {}
    for record in cases:
        by_status.setdefault(record["status"], []).append(record)
    assert set(by_status) == {"pass", "fail", "not-supported"}
    # The flaw breaks depth alone, and only where the projection is not affine.
    for record in by_status["fail"]:
        assert record["metric"] == "depth.max_rel", record["key"]
        assert _perspective(record["scene"]), record["key"]
        assert "> 0.0001" in record["reason"], record["reason"]
    depth_ok = {r["scene"] for r in by_status["pass"] if r["metric"] == "depth.max_rel"}
    assert {s for s in depth_ok if not _perspective(s)} >= {"ortho_cubes", "oblique_cube"}
    # What it cannot draw is refused with the reason, every check of that scene alike.
    for record in by_status["not-supported"]:
        assert any(word in record["reason"] for word in ("clip region", "transparency",
                                                           "textures")), record["reason"]
    assert {r["scene"] for r in by_status["not-supported"]} == {
        "gl_clip_convex", "gl_clip_rectangle", "gl_clip_star", "gl_transparency",
        "gl_texture_bilinear", "gl_texture_nearest"}
    # The report: the oracle's column, a page a case with the reason of its failure.
    assert "example" in (out / "index.html").read_text()
    failed = by_status["fail"][0]
    page = (out / "cases" / f"{failed['key']}.html").read_text()
    assert str(escape(failed["reason"])) in page      # as the report's templates escape it
    assert f"conformance compare {failed['scene']} --oracle example --json" in page


def test_compare_and_render_example(cli, tmp_path):
    affine = cli.run(["compare", "ortho_cubes", "--oracle", "example", "--json"])
    assert affine.returncode == 0, affine.stderr
    assert json.loads(affine.stdout)["status"] == "pass"
    perspective = cli.run(["compare", "triangle", "--oracle", "example"])
    assert perspective.returncode == 1
    assert "depth" in perspective.stdout and "fail" in perspective.stdout
    out = tmp_path / "triangle.npz"
    rendered = cli.run(["render", "triangle", "--oracle", "example", "--out", str(out)])
    assert rendered.returncode == 0, rendered.stderr
    assert rendered.stdout.strip().endswith("from example")


def test_pytest_plugin_example_oracle_fixture(site, tmp_path):
    test_file = tmp_path / "test_mine.py"
    test_file.write_text("from conformance.pytest_plugin import assert_conforms\n\n\n"
                         "def test_ortho(example_oracle):\n"
                         "    assert_conforms('ortho_cubes', example_oracle)\n")
    completed = _run(site, "-m", "pytest", "-p", "conformance.pytest_plugin", "-p",
                     "no:cacheprovider", "-q", str(test_file), cwd=tmp_path)
    assert completed.returncode == 0, completed.stdout + completed.stderr


# The IDs whose cases the planted flaw breaks when the example stands in the reference's place:
# each judges depth under a perspective camera (the Z-buffer's depth, the perspective
# projection's, the near-plane clip's).
FLAWED_IDS = {"HSR-07", "VIEW-05", "CLIP-07"}


def test_run_subject_example_fails_exactly_its_flaw(cli, tmp_path):
    out = tmp_path / "subject"
    completed = cli.run(["run", "--subject", "example", "--oracle", "opengl", "--out", str(out),
                         "--quiet"])
    assert completed.returncode == 1, completed.stdout + completed.stderr
    results = json.loads((out / "results.json").read_text())
    assert results["run"]["subject"] == "example"
    cases = results["cases"]
    assert {c["oracle"] for c in cases} == {"opengl"}
    from conformance.running.subject import grades
    graded = grades(cases)
    failing = {algorithm for algorithm, entry in graded.items() if entry["grade"] == "fail"}
    assert failing == FLAWED_IDS
    assert all(entry["grade"] == "pass" for algorithm, entry in graded.items()
               if algorithm not in FLAWED_IDS)
    for record in (r for entry in graded.values() for r in entry["failures"]):
        assert record["metric"] == "depth.max_rel" and _perspective(record["scene"]), record
    # A scene the subject refuses says so, apart from the oracle's own refusals.
    refused = [c for c in cases if c["status"] == "not-supported"]
    assert any(c["reason"].startswith("the subject example does not render") for c in refused)
    index = (out / "index.html").read_text()
    assert "<h1>Conformance report: subject example</h1>" in index
    assert "Subject example: grade per algorithm ID" in index


def test_run_subject_example_2d_functions_fail_exactly_the_circle(cli, tmp_path):
    """The example's 2D functions in the reference's place (the subject protocol): its line is
    Bresenham's with the course's tie rule and passes; its circle stops one step before the
    diagonal and fails, at the radii whose circle passes through a diagonal pixel."""
    out = tmp_path / "subject_2d"
    completed = cli.run(["run", "--subject", "example", "--oracle", "skimage", "--algorithm",
                         "LINE", "--algorithm", "CIRC", "--out", str(out), "--quiet"])
    assert completed.returncode == 1, completed.stdout + completed.stderr
    cases = json.loads((out / "results.json").read_text())["cases"]
    from conformance.running.subject import FUNCTIONS, grades
    judged = {algorithm for ids, _ in FUNCTIONS.values() for algorithm in ids}
    assert {c["algorithm"] for c in cases} == judged == {"LINE-02", "CIRC-01"}
    graded = grades(cases)
    assert graded["LINE-02"]["grade"] == "pass" and graded["CIRC-01"]["grade"] == "fail"
    [failure] = graded["CIRC-01"]["failures"]
    assert failure["metric"] == "differing_pixels" and failure["value"] > 0
    assert 3 in failure["details"]["radii_differing"]     # radius 3: the midpoint circle has (2, 2)
