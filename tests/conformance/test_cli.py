"""The ``conformance`` command line: compare, doctor, report, and its errors."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from conformance.cli import main
from conformance.pytest_plugin import available_oracle
from tests.conftest import SHARES_CLI_SERVER


def test_compare_json_has_the_promised_fields(pyrender_oracle, capsys):
    assert main(["compare", "triangle", "--oracle", "pyrender", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["status"] == "pass"
    for group, field in [("silhouette", "mismatch"), ("silhouette", "mismatch_outside_edge"),
                         ("silhouette", "iou"), ("depth", "max_abs"), ("depth", "max_rel"),
                         ("depth", "rmse"), ("color", "ssim")]:
        assert isinstance(result[group][field], (int, float)), (group, field)
    assert result["silhouette"]["mismatch_outside_edge"] == 0
    assert result["visibility_level"] == "triangle"
    assert result["pixels"]["unexplained"] == 0 and result["pixels"]["triangle_level"] == 1
    assert isinstance(result["depth"]["edge_band_max_rel"], (int, float))


BAD_SCENES = {
    "wrong_type.toml": ('[image]\nwidth = "big"\nheight = 4\n[camera]\ntype = "perspective"\n'
                        'position = [0, 0, 1]\ntarget = [0, 0, 0]\n[[nodes]]\nname = "a"\n',
                        "image.width: expected an integer, got 'big'"),
    "no_camera.toml": ('[image]\nwidth = 4\nheight = 4\n[[nodes]]\nname = "a"\n',
                       "camera: expected this section to be present"),
    "nan_vertex.toml": ('[image]\nwidth = 4\nheight = 4\n[camera]\ntype = "perspective"\n'
                        'position = [0, 0, 1]\ntarget = [0, 0, 0]\n[meshes.t]\n'
                        'primitive = "triangles"\nvertices = [[0, 0, 0], [1, 0, nan], [0, 1, 0]]\n'
                        '[[nodes]]\nname = "a"\nmesh = "t"\n',
                        "meshes.t.vertices[1][2]: expected a finite number, got nan"),
}


@SHARES_CLI_SERVER
@pytest.mark.parametrize("name", sorted(BAD_SCENES))
def test_compare_malformed_scene_one_line_error(tmp_path, name, cli_server):
    text, message = BAD_SCENES[name]
    path = tmp_path / name
    path.write_text(text)
    completed = cli_server.run(["compare", str(path), "--oracle", "pyrender", "--json"])
    assert completed.returncode == 2
    assert completed.stdout == ""
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in completed.stderr
    assert lines[0] == f"conformance: error: {path}: {message}"


def test_compare_unknown_oracle_and_missing_file(tmp_path, capsys):
    assert main(["compare", "triangle", "--oracle", "nope"]) == 2
    assert "unknown oracle 'nope'" in capsys.readouterr().err
    assert main(["compare", str(tmp_path / "absent.toml"), "--oracle", "pyrender"]) == 2
    assert "cannot read the file" in capsys.readouterr().err


def test_compare_without_an_oracle_one_line_error(capsys):
    assert main(["compare", "triangle"]) == 2
    assert capsys.readouterr().err == ("conformance: error: compare: expected --oracle NAME "
                                       "(repeatable) or --all-oracles\n")


def test_compare_all_oracles_json_says_which_oracles_side_with_which(
        pyrender_oracle, vtk_oracle, opengl_oracle, mitsuba_oracle, capsys):
    assert main(["compare", "triangle", "--all-oracles", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["status"] == "pass" and list(result["oracles"]) == ["pyrender", "vtk",
                                                                        "opengl", "mitsuba"]
    agreement = result["agreement"]
    assert agreement["names"] == ["reference", "pyrender", "vtk", "opengl", "mitsuba"]
    line = f"pyrender, vtk and opengl against reference and mitsuba, {agreement['pixels']} px"
    assert [split["line"] for split in agreement["splits"]] == [line]
    for name in ("pyrender", "vtk", "opengl"):
        assert [side["line"] for side in result["oracles"][name]["sides"]] == [line]
        # The sides are of the pixels the oracle's own comparison found differing.
        assert result["oracles"][name]["pixels"]["differing"] == agreement["pixels"]
    assert result["oracles"]["mitsuba"]["sides"] == []


def test_compare_two_oracles_text_prints_each_side_and_the_matrix(pyrender_oracle,
                                                                  mitsuba_oracle, capsys):
    assert main(["compare", "triangle", "--oracle", "pyrender", "--oracle", "mitsuba"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "== pyrender: pass" in lines and "== mitsuba: pass" in lines
    sides = [line for line in lines if line.startswith("sides ")]
    assert len(sides) == 1 and "pyrender against reference and mitsuba" in sides[0]
    assert any(line.startswith("split      pyrender against reference and mitsuba")
               for line in lines)
    assert lines[-1] == "status     pass"


def test_compare_not_supported_feature(pyrender_oracle, capsys, tmp_path):
    # pyrender's nodes hold translation, rotation and scale only: a sheared node is refused
    scene = tmp_path / "sheared.toml"
    scene.write_text('[image]\nwidth = 8\nheight = 8\n[camera]\ntype = "perspective"\n'
                     'position = [0, 0, 5]\ntarget = [0, 0, 0]\n[meshes.box]\n'
                     'primitive = "cube"\n[[nodes]]\nname = "skewed"\nmesh = "box"\n'
                     'transform = [{ scale = [2, 1, 1] }, { rotate_z = 30 }]\n', encoding="utf-8")
    assert main(["compare", str(scene), "--oracle", "pyrender"]) == 4
    assert "node 'skewed'" in capsys.readouterr().err


@SHARES_CLI_SERVER
def test_doctor_lists_every_oracle(cli_server):
    completed = cli_server.run(["doctor"])
    assert completed.returncode == 0
    from oracles import ORACLES
    names = [line.split()[0] for line in completed.stdout.splitlines()]
    assert names == list(ORACLES)


def test_report_rebuilds_from_results(tmp_path, capsys):
    assert main(["report", "--out", str(tmp_path)]) == 2
    (tmp_path / "results.json").write_text(json.dumps({"schema": 1, "run": {}, "cases": []}))
    assert main(["report", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "index.html").exists()


def test_run_rejects_unknown_oracle(capsys):
    assert main(["run", "--oracle", "nope", "--out", "unused"]) == 2
    assert not Path("unused").exists()


@pytest.mark.parametrize("value", ["nan", "inf", "0", "-1", "soon"])
def test_run_rejects_a_timeout_that_is_not_finite_and_positive(tmp_path, capsys, value):
    with pytest.raises(SystemExit) as exit_:
        main(["run", "--timeout", value, "--out", str(tmp_path / "out")])
    assert exit_.value.code == 2
    assert (f"argument --timeout: expected a finite number of seconds > 0, got {value!r}"
            in capsys.readouterr().err)
    assert not (tmp_path / "out").exists()


@SHARES_CLI_SERVER
def test_run_unknown_case_module_one_line_error(tmp_path, cli_server):
    completed = cli_server.run(["run", "--case-module", "tests.no_such_cases", "--out",
                                str(tmp_path)])
    assert completed.returncode == 2
    assert completed.stderr.splitlines() == [
        "conformance: error: --case-module tests.no_such_cases: no module named "
        "'tests.no_such_cases'; check the name and PYTHONPATH"]


def test_compare_lit_oracle_uses_the_lit_reference(capsys):
    vtk = available_oracle("vtk")
    assert "lit-color" in vtk.capabilities
    assert main(["compare", "lit_directional", "--oracle", "vtk", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["color_reference"] == "lit" and result["color"]["ssim"] > 0.99


def test_compare_lit_gouraud_vtk_is_known_divergence_with_the_run_s_band(capsys):
    available_oracle("vtk")
    from conformance.registry import all_cases
    run, = [c for c in all_cases() if c.algorithm == "SHADE-02" and c.oracle == "vtk"
            and c.scene == "lit_gouraud"]
    assert main(["compare", "scenes/lit_gouraud.toml", "--oracle", "vtk", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["status"] == "known-divergence"
    colour = {check["check"]: check for check in result["checks"]}["colour"]
    assert colour["status"] == "known-divergence"
    assert colour["metric"] == run.metric and colour["criterion"] == run.criterion.to_json()
    assert "[115.831, 117.831]" in colour["reason"]


def test_compare_mesh_file_prints_the_scene_that_reproduces_it(tmp_path, capsys):
    available_oracle("pyrender")
    from conformance.mesh_scene import shipped_meshes
    mesh = shipped_meshes()["sphere"]
    assert main(["compare", str(mesh), "--oracle", "pyrender", "--json"]) == 0
    direct = json.loads(capsys.readouterr().out)
    assert direct["status"] == "pass" and direct["scene"] == "sphere"
    assert main(["compare", str(mesh), "--oracle", "pyrender", "--print-scene"]) == 0
    printed = capsys.readouterr().out
    assert printed.startswith("# sphere.ply framed by conformance")
    assert printed.rstrip().endswith("status     pass")
    shutil.copy(mesh, tmp_path / "sphere.ply")
    (tmp_path / "sphere.toml").write_text(direct["scene_toml"])
    assert main(["compare", str(tmp_path / "sphere.toml"), "--oracle", "pyrender", "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    for group in ("silhouette", "ids", "depth", "color"):
        assert again[group] == direct[group], group


@SHARES_CLI_SERVER
def test_compare_bad_mesh_file_one_line_error(tmp_path, cli_server):
    path = tmp_path / "broken.stl"
    path.write_bytes(b"solid nothing\nendsolid\n")
    completed = cli_server.run(["compare", str(path), "--oracle", "pyrender"])
    assert completed.returncode == 2 and completed.stdout == ""
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"conformance: error: {path}: expected a mesh")


def test_mutants_sample_damaged_results_json_is_one_line(tmp_path, capsys):
    """The operator-mutant run rebuilds the report from DIR/results.json as the catalogue run
    does: a damaged file is its one line (the equivalent mutant drawn is not run)."""
    (tmp_path / "results.json").write_text('{"schema": 1, "run": "x"}')
    code = main(["mutants", "--sample", "1", "--seed", "1", "--mutant", "bd601ba48c9a",
                 "--out", str(tmp_path), "--quiet"])
    assert code == 2
    assert capsys.readouterr().err.strip() == (f"conformance: error: {tmp_path}/results.json: "
                                               f"run: expected an object, got 'x'")
