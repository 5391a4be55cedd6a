"""Triangulation across oracles: the key-level matrix and splits, the renders a run saves, the
agreement of a run (its results.json, merge and resume) and the report's page a scene."""
from __future__ import annotations

import json

import numpy as np
import pytest

from conformance.judging import triangulation
from conformance.recording import agreement
from conformance.recording.records import ResultsError, case_slug, check_results
from conformance.reporting.report import write_report
from conformance.running.scheduling import merge_results
from reference_impl.framebuffer import RenderResult

# The run-level tests run every 3D oracle's worker: one pytest-xdist worker holds them.
pytestmark = pytest.mark.xdist_group(__name__)

MESA = ("pyrender", "vtk", "opengl")


def _render(ids, triangles=None) -> RenderResult:
    ids = np.array(ids, np.int32)
    return RenderResult(np.zeros(ids.shape + (3,), np.float32),
                        np.where(ids >= 0, 1.0, np.inf).astype(np.float32), ids,
                        triangle_ids=None if triangles is None else np.array(triangles, np.int32))


def test_key_matrix_counts_the_pixels_each_pair_sees_differently():
    names, counts = triangulation.key_matrix({"reference": np.array([[0, 1, -1]]),
                                              "a": np.array([[0, 2, 3]]),
                                              "b": np.array([[0, 1, 3]])})
    assert names == ["reference", "a", "b"]
    assert counts.tolist() == [[0, 2, 1], [2, 0, 1], [1, 1, 0]]


def test_key_splits_groups_renderers_by_key_with_the_reference_camp_first():
    keys = {"a": np.array([[7, 7, 7, 7]]), "reference": np.array([[7, 8, 8, 9]]),
            "b": np.array([[7, 8, 8, 7]])}
    assert triangulation.key_splits(keys) == {(("reference", "b"), ("a",)): 2,
                                              (("reference",), ("a", "b")): 1}


def test_key_splits_identical_keys_no_split():
    same = np.array([[1, -1], [2, 2]])
    assert triangulation.key_splits({"reference": same, "a": same.copy()}) == {}


def test_key_splits_agrees_with_camps_at_every_pixel():
    rng = np.random.default_rng(3)
    renders = {name: _render(rng.integers(-1, 3, (4, 5))) for name in ("reference", *MESA)}
    expected: dict = {}
    for row in range(4):
        for col in range(5):
            camps = tuple(triangulation.camps(renders, row, col))
            if len(camps) > 1:
                expected[camps] = expected.get(camps, 0) + 1
    assert triangulation.disagreements(renders) == expected


def test_scene_agreement_orders_renderers_and_describes_each_split():
    reference = _render([[0, 0, 0]], [[0, 1, 1]])
    mesa = _render([[0, 0, 0]], [[0, 1, 2]])
    found = agreement.scene_agreement({"mitsuba": reference, "vtk": mesa, "reference": reference,
                                       "opengl": mesa, "pyrender": mesa})
    assert found["names"] == ["reference", "pyrender", "vtk", "opengl", "mitsuba"]
    assert found["level"] == "triangle" and found["pixels"] == 1
    assert found["counts"][0] == [0, 1, 1, 1, 0]
    assert [split["line"] for split in found["splits"]] == [
        "pyrender, vtk and opengl against reference and mitsuba, 1 px"]
    assert agreement.oracle_sides(found, "vtk") == found["splits"]
    assert agreement.oracle_sides(found, "mitsuba") == []


def test_scene_agreement_instance_level_where_a_render_has_no_triangle_ids():
    found = agreement.scene_agreement({"reference": _render([[0, 1]], [[0, 5]]),
                                       "vtk": _render([[0, 0]])})
    assert found["level"] == "instance"
    assert [split["line"] for split in found["splits"]] == ["vtk against reference, 1 px"]


def test_save_renders_round_trip_keeps_ids_and_triangle_ids(tmp_path):
    reference, theirs = _render([[0, -1]], [[4, -1]]), _render([[1, 0]])
    agreement.save_renders(tmp_path, {"ties/coplanar_decals": {"reference": reference,
                                                               "vtk": theirs}})
    loaded = agreement.load_renders(tmp_path)["ties/coplanar_decals"]
    assert loaded["reference"].ids.tolist() == [[0, -1]]
    assert loaded["reference"].triangle_ids.tolist() == [[4, -1]]
    assert loaded["vtk"].ids.tolist() == [[1, 0]] and loaded["vtk"].triangle_ids is None
    assert agreement.render_path(tmp_path, "ties/coplanar_decals", "vtk").is_file()
    assert not list(tmp_path.rglob("*.tmp"))


def _record(key, scene, oracle, status="pass", **extra):
    return {"key": key, "scene": scene, "oracle": oracle, "algorithm": "HSR-07",
            "status": status, **extra}


def test_run_agreement_reads_only_the_oracles_whose_cases_were_judged(tmp_path):
    reference, other = _render([[0, 0]], [[0, 1]]), _render([[0, 0]], [[0, 2]])
    agreement.save_renders(tmp_path, {"cube": {"reference": reference, "vtk": other,
                                               "opengl": other, "pyrender": other},
                                      "lonely": {"vtk": other}})
    cases = [_record("a", "cube", "vtk"), _record("b", "cube", "opengl", "crash"),
             _record("c", "lonely", "vtk")]
    found = agreement.run_agreement(tmp_path, cases)
    assert list(found) == ["cube"]                   # no reference's render for "lonely"
    assert found["cube"]["names"] == ["reference", "vtk"]


def test_run_agreement_render_of_another_size_left_out_and_named(tmp_path):
    agreement.save_renders(tmp_path, {"cube": {"reference": _render([[0, 0]]),
                                               "vtk": _render([[0, 1]]),
                                               "opengl": _render([[0, 0, 0]])}})
    found = agreement.run_agreement(tmp_path, [_record("a", "cube", "vtk"),
                                               _record("b", "cube", "opengl")])
    assert found["cube"]["names"] == ["reference", "vtk"]
    assert found["cube"]["left_out"] == {"opengl": "3x1 px, the reference's 2x1"}


def _shard_folder(folder, renders, cases):
    folder.mkdir()
    agreement.save_renders(folder / agreement.FOLDER, renders)
    results = {"schema": 1, "run": {"commit": "abc", "date": "2026", "duration_s": 1.0,
                                    "oracles": {}}, "cases": cases}
    results["agreement"] = agreement.run_agreement(folder / agreement.FOLDER, cases)
    (folder / "results.json").write_text(json.dumps(results))
    return folder


def test_merge_results_agreement_from_the_union_of_the_shards_renders(tmp_path):
    reference, mesa = _render([[0, 0]], [[0, 1]]), _render([[0, 0]], [[0, 2]])
    first = _shard_folder(tmp_path / "1", {"cube": {"reference": reference, "pyrender": mesa,
                                                    "vtk": mesa}},
                          [_record("p", "cube", "pyrender"), _record("v", "cube", "vtk")])
    second = _shard_folder(tmp_path / "2", {"cube": {"reference": reference, "mitsuba": reference,
                                                     "opengl": mesa}},
                           [_record("m", "cube", "mitsuba"), _record("o", "cube", "opengl")])
    merged = merge_results([first, second], tmp_path / "out")
    assert [s["line"] for s in merged.agreement["cube"]["splits"]] == [
        "pyrender, vtk and opengl against reference and mitsuba, 1 px"]
    written = json.loads((tmp_path / "out" / "results.json").read_text())
    assert written["agreement"] == merged.agreement


def test_check_results_malformed_agreement_names_the_field():
    results = {"run": {}, "cases": [], "agreement": {"cube": {"names": ["reference", "vtk"],
                                                             "counts": [[0, 1]], "splits": []}}}
    with pytest.raises(ResultsError, match=r"agreement.cube.counts: expected 2 rows"):
        check_results(results)


def test_write_report_agreement_page_shows_matrix_splits_and_rules(tmp_path):
    found = agreement.scene_agreement({"reference": _render([[0, 0]], [[0, 1]]),
                                       "vtk": _render([[0, 0]], [[0, 2]]),
                                       "mitsuba": _render([[0, 0]], [[0, 1]])})
    rules = {"ids: another triangle of the instance, centre within 1/256 px of an edge of "
             "either": 1}
    cases = [_record("hsr-07-vtk-ids-scene", "a <scene>", "vtk", rules=rules,
                     metrics={"pixels.edge_band": 1, "pixels.unexplained": 0}),
             _record("hsr-07-mitsuba-ids-scene", "a <scene>", "mitsuba", rules={},
                     metrics={"pixels.edge_band": 0})]
    write_report({"run": {}, "cases": cases, "agreement": {"a <scene>": found}}, tmp_path)
    page = (tmp_path / "agreement" / f"{case_slug('a <scene>')}.html").read_text()
    assert "vtk against reference and mitsuba, 1 px" in page
    assert "a &lt;scene&gt;" in page and "<scene>" not in page
    assert "another triangle of the instance" in page and "pixels.edge_band" in page
    assert "../cases/hsr-07-vtk-ids-scene.html" in page
    index = (tmp_path / "index.html").read_text()
    assert f'href="agreement/{case_slug("a <scene>")}.html"' in index
    assert 'href="#agreement"' in index


@pytest.fixture(scope="module")
def triangle_runs(tmp_path_factory, pyrender_oracle, vtk_oracle, opengl_oracle,
                  mitsuba_oracle):
    """The triangle scene's geometry cases as two runs, the Mesa renderers in one and Mitsuba
    in the other, merged: no run holds both sides of the split, the merge does."""
    from conformance.cli import main
    from conformance.registry import all_cases
    from conformance.running.runner import run_all
    out = tmp_path_factory.mktemp("agreement")
    keys = [c.key for c in all_cases() if c.scene == "triangle" and c.algorithm == "HSR-07"]
    mesa = run_all(out / "mesa", list(MESA), progress=lambda line: None, case_keys=keys,
                   parallel_oracles=2)
    mitsuba = run_all(out / "mitsuba", ["mitsuba"], progress=lambda line: None, case_keys=keys)
    code = main(["merge", str(out / "mesa"), str(out / "mitsuba"), "--out", str(out / "merged")])
    return out, mesa, mitsuba, code


def test_run_all_agreement_in_results_json_and_merged_across_runs(triangle_runs):
    out, mesa, mitsuba, code = triangle_runs
    assert code == 0
    written = json.loads((out / "mesa" / "results.json").read_text())
    assert written["agreement"] == mesa["agreement"]
    assert [s["camps"] for s in mesa["agreement"]["triangle"]["splits"]] == [
        [["reference"], list(MESA)]]
    assert mitsuba["agreement"]["triangle"]["splits"] == []       # it agrees with the reference
    merged = json.loads((out / "merged" / "results.json").read_text())["agreement"]["triangle"]
    assert merged["names"] == ["reference", *MESA, "mitsuba"]
    pixels = mesa["agreement"]["triangle"]["pixels"]
    assert pixels >= 1
    assert [s["line"] for s in merged["splits"]] == [
        f"pyrender, vtk and opengl against reference and mitsuba, {pixels} px"]


def test_write_report_agreement_page_of_a_run(triangle_runs):
    out, *_ = triangle_runs
    page = (out / "merged" / "agreement" / "triangle.html").read_text()
    assert "pyrender, vtk and opengl against reference and mitsuba" in page
    assert "coverage: centre within 1/256 px of an edge" in page
    assert 'href="agreement/triangle.html"' in (out / "merged" / "index.html").read_text()


def test_run_all_resume_keeps_the_saved_renders_and_the_agreement(triangle_runs):
    from conformance.running.runner import run_all
    out, mesa, *_ = triangle_runs
    keys = [record["key"] for record in mesa["cases"]]
    again = run_all(out / "mesa", list(MESA), progress=lambda line: None, case_keys=keys,
                    resume=True)
    assert again["run"]["resumed"][-1]["kept"] == len(keys)
    assert again["agreement"] == mesa["agreement"]


def test_run_agreement_airplane_three_mesa_renderers_against_reference_and_mitsuba(
        tmp_path, pyrender_oracle, vtk_oracle, opengl_oracle, mitsuba_oracle):
    """The issue's must-show, on the real-scene cases' airplane from their first viewpoint (the
    camera at the bounds' centre + 1.3 x diagonal x normalise(0.6, 0.9, 1.4)), through what a
    run saves and reads back."""
    from conformance.cases.real_meshes import case_scene, real_scene
    from conformance.judging.compare import compare_renders
    from reference_impl.pipeline import render
    scene, name = real_scene("airplane", 0), case_scene("airplane", 0)
    oracles = {"pyrender": pyrender_oracle, "vtk": vtk_oracle, "opengl": opengl_oracle,
               "mitsuba": mitsuba_oracle}
    reference = render(scene)
    renders = {oracle: adapter.render(scene) for oracle, adapter in oracles.items()}
    agreement.save_renders(tmp_path, {name: {"reference": reference, **renders}})
    found = agreement.run_agreement(tmp_path, [_record(f"k-{o}", name, o) for o in oracles])
    split = found[name]["splits"]
    assert [s["camps"] for s in split] == [[["reference", "mitsuba"], list(MESA)]]
    # Every pixel of the split is one each Mesa renderer's comparison explains by the edge band
    # at the triangle level, and Mitsuba differs from the reference nowhere.
    for oracle in MESA:
        measured = compare_renders(reference, renders[oracle])
        assert measured["pixels.differing"] == measured["pixels.edge_band"] == split[0]["pixels"]
    assert compare_renders(reference, renders["mitsuba"])["pixels.differing"] == 0
    assert split[0]["line"] == (f"pyrender, vtk and opengl against reference and mitsuba, "
                                f"{split[0]['pixels']} px")


def test_load_renders_unreadable_file_left_out(tmp_path):
    agreement.save_renders(tmp_path, {"cube": {"reference": _render([[0]])}})
    broken = agreement.render_path(tmp_path, "cube", "vtk")
    broken.write_bytes(b"PK\x03\x04 not a zip file")
    assert list(agreement.load_renders(tmp_path)["cube"]) == ["reference"]
