"""``conformance run --subject NAME``: which cases judge a subject, its grades, its errors.

The end-to-end run of a subject (the worked example against OpenGL) is in
``tests/oracles/test_example_oracle.py``, which installs the example package.
"""
from __future__ import annotations

import json

import pytest

from conformance.cases.geometry_3d import SUBJECT_MEASURES
from conformance.cli import main
from conformance.registry import all_cases
from conformance.running import runner
from conformance.running.resume import kept_records
from conformance.running.subject import (
    FUNCTIONS,
    grades,
    subject_cases,
    subject_environment,
    subject_name,
)


def test_subject_cases_only_scene_comparisons_against_others():
    chosen = subject_cases(all_cases(), "vtk", SUBJECT_MEASURES)
    scenes = [case for case in chosen if case.measure in SUBJECT_MEASURES]
    functions = [case for case in chosen if case.measure not in SUBJECT_MEASURES]
    # beside the scene comparisons, only the cases judging a function of the protocol
    assert scenes and functions and all(case.judges for case in functions)
    assert {name for case in functions for name in case.judges} == set(FUNCTIONS)
    assert "vtk" not in {case.oracle for case in chosen}      # never judged against itself
    assert {case.oracle for case in scenes} == {"pyrender", "opengl", "mitsuba"}
    # The reference's own stages (culling alone) have no subject counterpart.
    assert not any(case.name.startswith("culling_alone") for case in chosen)
    assert {"HSR-07", "VIEW-05", "CLIP-07", "SCENE-01"} <= {case.algorithm for case in chosen}


@pytest.mark.parametrize("statuses, grade", [
    (["pass", "fail", "not-supported"], "fail"),
    (["pass", "crash"], "fail"),
    (["pass", "known-divergence", "not-supported"], "pass"),
    (["not-supported", "not-supported"], "not provided"),
    (["skipped", "not-supported"], "skipped"),
])
def test_grades_per_algorithm(statuses, grade):
    records = [{"algorithm": "HSR-07", "status": status, "key": f"k{i}"}
               for i, status in enumerate(statuses)]
    entry = grades(records)["HSR-07"]
    assert entry["grade"] == grade
    assert sum(entry["counts"].values()) == len(statuses)
    assert [r["status"] for r in entry["failures"]] == [s for s in statuses
                                                        if s in ("fail", "crash")]


def test_subject_environment_restores():
    with subject_environment("example"):
        assert subject_name() == "example"
        with subject_environment(None):
            assert subject_name() is None
        assert subject_name() == "example"
    assert subject_name() is None


@pytest.mark.parametrize("argv, message", [
    (["--subject", "no-such"], "--subject: unknown oracle 'no-such'"),
    (["--subject", "skimage"], "--subject skimage: a 2D oracle renders no scenes"),
    (["--subject", "opengl", "--oracle", "opengl"],
     "--subject opengl is judged against the other oracles; leave it out of --oracle"),
])
def test_run_subject_refused_one_line(tmp_path, capsys, argv, message):
    assert main(["run", *argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"conformance: error: {message}") and err.count("\n") == 1


def test_resume_other_subject_runs_every_case(tmp_path):
    run = runner.run_metadata(0.0, {})
    path = tmp_path / "results.json"
    path.write_text(json.dumps({"schema": 1, "run": {**run, "subject": "example"},
                                "cases": []}))
    said: list[str] = []
    assert kept_records(path, dict(run), [], said.append) == {}
    assert said == [f"resume: {path} judged example, not the reference; running every case"]
