"""JUnit XML of a conformance run."""
from __future__ import annotations


def test_write_junit_statuses(tmp_path):
    from xml.etree import ElementTree

    from conformance.recording.junit import write_junit

    def record(key, oracle, status):
        return {"key": key, "algorithm": "HSR-07", "scene": "s", "oracle": oracle,
                "metric": "m", "value": 1, "threshold": 0,
                "criterion": {"kind": "exact", "expected": 0, "text": "== 0"},
                "status": status, "reason": "why" if status != "pass" else "", "seconds": 0.5}
    results = {"cases": [record("a", "vtk", "pass"), record("b", "vtk", "crash"),
                         record("c", "pyrender", "not-supported"), record("d", "vtk", "fail")]}
    root = ElementTree.parse(write_junit(results, tmp_path / "j.xml")).getroot()
    suites = {s.get("name"): s for s in root}
    assert suites["vtk"].get("tests") == "3" and suites["vtk"].get("failures") == "2"
    assert suites["pyrender"].get("skipped") == "1"
    failure = suites["vtk"].find("testcase[@classname='HSR-07']/failure")
    assert failure is not None and failure.get("type") == "crash"
