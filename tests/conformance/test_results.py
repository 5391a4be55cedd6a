"""The results contract (conformance.recording.results): typed records read from results.json
and written back to the same bytes."""
from __future__ import annotations

import pytest

from conformance.recording import jsonsafe
from conformance.recording.records import ResultsError, seal
from conformance.recording.results import CaseResult, Results, Run, as_results


def _record(key="XX-01/vtk/cube", **fields):
    record = {"key": key, "algorithm": "XX-01", "scene": "cube", "oracle": "vtk",
              "metric": "color.psnr", "value": None,
              "value_note": "+inf: the colours are identical (no error to measure)",
              "threshold": 30, "criterion": {"kind": "at_least", "text": ">= 30"},
              "expect": [{"metric": "ids.mismatch", "criterion": {"text": "== 0"}}],
              "status": "pass", "reason": "", "notes": "", "description": "a cube",
              "module": "conformance.cases.geometry_3d", "metrics": {"color.psnr": None},
              "rules": {}, "details": {"seed": 3}, "images": {"diff": "images/k/diff.png"},
              "seconds": 0.25, **fields}
    return seal(record)


def _results():
    return {"schema": 1,
            "run": {"commit": "abc1234", "date": "2024-01-01T00:00:00+00:00", "duration_s": 3.5,
                    "machine": {"hostname": "ci"}, "oracles": {"vtk": {"available": True,
                                                                       "reason": "VTK 9.3"}},
                    "subject": "vtk", "resumed": [{"date": "d", "kept": 1}],
                    "changes": [{"key": "a", "before": "pass", "after": "fail",
                                 "regression": True}]},
            "cases": [_record(), _record("XX-01/vtk/ball", oracle_cache="hit", fault="crash")],
            "agreement": {"cube": {"names": ["reference"], "counts": [[0]], "splits": []}}}


def test_the_file_read_and_written_again_is_the_same_bytes(tmp_path):
    path = tmp_path / "results.json"
    path.write_text(jsonsafe.dumps(_results(), indent=1), encoding="utf-8")
    Results.load(path).write(tmp_path / "again.json")
    assert (tmp_path / "again.json").read_bytes() == path.read_bytes()


def test_every_field_is_an_attribute():
    results = Results.from_json(_results())
    first, second = results.cases
    assert (first.key, first.status, first.threshold, first.criterion_text) == \
        ("XX-01/vtk/cube", "pass", 30, ">= 30")
    assert first.note("value") == "+inf: the colours are identical (no error to measure)"
    assert (second.oracle_cache, second.fault, first.fault) == ("hit", "crash", None)
    assert results.run.subject == "vtk" and results.run.oracle_version("vtk") == "VTK 9.3"
    assert results.agreement["cube"]["names"] == ["reference"]
    assert all(case.seal_problem() is None for case in results.cases)


def test_a_wrong_field_names_the_case_key():
    with pytest.raises(ResultsError, match=r"cases\['XX-01/vtk/cube'\]\.images: expected an "
                                           r"object"):
        CaseResult.from_json(dict(_record(), images=["x.png"]))
    with pytest.raises(ResultsError, match=r"cases\[\?\]\.key: expected a string"):
        CaseResult.from_json({"status": "pass"})
    with pytest.raises(ResultsError, match=r"results.json: cases\[1\]\.status"):
        Results.from_json({"run": {}, "cases": [_record(), {"key": "b"}]})
    with pytest.raises(ResultsError, match=r"run\.machine: expected an object"):
        Run.from_json({"machine": "ci"})


def test_an_update_keeps_the_order_a_dict_would():
    record = _record()
    updated = CaseResult.from_json(record).updated(images={}, fault="timeout").sealed()
    expected = seal(dict(record, images={}, fault="timeout"))
    assert list(updated.to_json().items()) == list(expected.items())
    assert CaseResult.from_json(expected).without("fault").to_json() == \
        {k: v for k, v in expected.items() if k != "fault"}


def test_a_dict_and_the_results_are_one():
    results = Results.from_json(_results())
    assert as_results(results) is results
    assert as_results(_results()) == results
