"""Accuracy reports as text: ``conformance.reporting.accuracy`` and ``conformance report
--format``."""
from __future__ import annotations

import json

import pytest

from conformance.cli import main
from conformance.reporting.accuracy import band, build, render
from tests.conformance.test_report import make_case, make_results

PREDICTED = {"kind": "predicted_divergence", "prediction": "per_pixel.predicted", "slack": 1.0,
             "reason": "VTK lights each fragment",
             "text": "known divergence predicted by per_pixel.predicted +- 1"}


def test_render_markdown_one_algorithm(tmp_path):
    text = render(build(make_results(tmp_path), ["LINE-02"]), "markdown")
    assert text == """\
Commit abc123, 2026-12-14T17:00:00+00:00: 2 cases.

## Cases

| Algorithm | Oracle | Case | Scene | Metric | Value | Criterion | Band | Status | Reason |
| --- | --- | --- | --- | --- | ---: | --- | --- | --- | --- |
| LINE-02 | skimage | line-02-skimage-bresenham | icosphere | depth.max_rel | 3 | known \
divergence in [2, 4] | [2, 4] | known-divergence | rounding of .5 differs |
| LINE-02 | skimage | line-02-skimage-bresenham-steep | icosphere | depth.max_rel | 0.97 | >= \
0.99 (loose 0.95) |  | quality-warning | looser bound met |

## Summary

| Algorithm | Oracle | quality-warning | known-divergence | Cases |
| --- | --- | ---: | ---: | ---: |
| LINE-02 | skimage | 1 | 1 | 2 |"""


def test_render_csv_oracles_and_summary(tmp_path):
    text = render(build(make_results(tmp_path), oracles=["skimage", "shapely"]), "csv")
    assert text == """\
algorithm,oracle,key,scene,metric,value,criterion,band_low,band_high,status,reason
FILL-05,shapely,fill-05-shapely-scanline,icosphere,depth.max_rel,,<= 0.0001,,,skipped,shapely \
is not installed
LINE-02,skimage,line-02-skimage-bresenham,icosphere,depth.max_rel,3.0,"known divergence in \
[2, 4]",2,4,known-divergence,rounding of .5 differs
LINE-02,skimage,line-02-skimage-bresenham-steep,icosphere,depth.max_rel,0.97,>= 0.99 (loose \
0.95),,,quality-warning,looser bound met

algorithm,oracle,quality-warning,known-divergence,skipped,total
FILL-05,shapely,0,0,1,1
LINE-02,skimage,1,1,0,2
"""


def test_render_json_family(tmp_path):
    parsed = json.loads(render(build(make_results(tmp_path), ["FILL"]), "json"))
    assert parsed == {
        "run": {"commit": "abc123", "date": "2026-12-14T17:00:00+00:00"},
        "cases": [{"algorithm": "FILL-05", "oracle": "shapely", "key": "fill-05-shapely-scanline",
                   "scene": "icosphere", "metric": "depth.max_rel", "value": None,
                   "criterion": "<= 0.0001", "band": None, "status": "skipped",
                   "reason": "shapely is not installed"}],
        "summary": [{"algorithm": "FILL-05", "oracle": "shapely", "counts": {"skipped": 1},
                     "total": 1}]}


def test_build_summary_worst_first(tmp_path):
    results = make_results(tmp_path)
    results["cases"] = [make_case(f"k{i}", "HSR-07", "vtk", status, 0.0)
                        for i, status in enumerate(["not-supported", "pass", "crash", "pass"])]
    table = build(results)
    assert table.summary == [{"algorithm": "HSR-07", "oracle": "vtk", "total": 4,
                              "counts": {"crash": 1, "pass": 2, "not-supported": 1}}]
    assert table.statuses == ["crash", "pass", "not-supported"]


def test_band_predicted_from_the_records_metrics():
    entry = make_case("k", "SHADE-02", "vtk", "known-divergence", 40.6, criterion=PREDICTED,
                      metrics={"per_pixel.predicted": 40.0})
    assert band(entry) == [39.0, 41.0]


def test_band_predicted_unmeasured_is_none():
    entry = make_case("k", "SHADE-02", "vtk", "fail", None, criterion=PREDICTED, metrics={})
    assert band(entry) is None


def test_band_damaged_criterion_is_none():
    entry = make_case("k", "SHADE-02", "vtk", "known-divergence", 3.0,
                      criterion={"kind": "known_divergence", "text": "known divergence"})
    assert band(entry) is None


def test_main_report_format_markdown_algorithm(tmp_path, capsys):
    results = make_results(tmp_path)
    results["cases"] += [
        make_case("shade-02-vtk-gouraud", "SHADE-02", "vtk", "known-divergence", 40.6049,
                  scene="lit_gouraud", metric="flat.max_abs_255", criterion=PREDICTED,
                  metrics={"per_pixel.predicted": 40.0}, reason="VTK lights each fragment"),
        make_case("shade-02-opengl-gouraud", "SHADE-02", "opengl", "pass", 0.5,
                  scene="gl_gouraud", metric="lit.max_abs_255",
                  criterion={"kind": "at_most", "bound": 1.0, "text": "<= 1"})]
    (tmp_path / "results.json").write_text(json.dumps(results))
    assert main(["report", "--out", str(tmp_path), "--format", "markdown",
                 "--algorithm", "SHADE-02"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[6:8] == [
        "| SHADE-02 | opengl | shade-02-opengl-gouraud | gl_gouraud | lit.max_abs_255 | 0.5 | "
        "<= 1 |  | pass |  |",
        "| SHADE-02 | vtk | shade-02-vtk-gouraud | lit_gouraud | flat.max_abs_255 | 40.6049 | "
        "known divergence predicted by per_pixel.predicted +- 1 | [39, 41] | known-divergence | "
        "VTK lights each fragment |"]
    assert lines[-2:] == ["| SHADE-02 | opengl | 0 | 1 | 1 |", "| SHADE-02 | vtk | 1 | 0 | 1 |"]
    assert not (tmp_path / "index.html").exists()        # text only: the HTML is left alone


@pytest.mark.parametrize("selection", [["--algorithm", "SHADE-99"], ["--oracle", "nope"]])
def test_main_report_format_nothing_selected(tmp_path, capsys, selection):
    (tmp_path / "results.json").write_text(json.dumps(make_results(tmp_path)))
    assert main(["report", "--out", str(tmp_path), "--format", "csv", *selection]) == 2
    assert capsys.readouterr().err == (f"conformance: error: {tmp_path / 'results.json'}: no "
                                       f"case of {selection[1]}\n")


def test_main_report_selection_without_format(tmp_path, capsys):
    (tmp_path / "results.json").write_text(json.dumps(make_results(tmp_path)))
    assert main(["report", "--out", str(tmp_path), "--algorithm", "LINE-02"]) == 2
    assert "--algorithm and --oracle select the cases of --format" in capsys.readouterr().err
    assert not (tmp_path / "index.html").exists()
