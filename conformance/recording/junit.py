"""JUnit XML of a conformance run, for CI systems that show test results.

One ``testsuite`` per oracle, one ``testcase`` per case (``classname`` the algorithm ID). fail,
crash and timeout are failures; skipped and not-supported are skipped, with their reasons;
pass, quality-warning and known-divergence pass, their measurement in ``system-out``.
"""
from __future__ import annotations

from pathlib import Path
from xml.etree import ElementTree

from conformance.judging.statuses import FAILING, NOT_SUPPORTED, SKIPPED
from conformance.recording.results import CaseResult, Results, cases_of


def write_junit(results: Results | dict, path: Path) -> Path:
    """Write the JUnit XML of ``results`` (:class:`conformance.recording.results.Results`, or
    its JSON) to ``path``; return ``path``.

    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "junit.xml"
    >>> case = {"key": "k", "algorithm": "MATH-01", "scene": "s", "oracle": "numpy",
    ...         "metric": "m", "value": 0, "criterion": {"text": "== 0"}, "status": "pass",
    ...         "reason": "", "seconds": 0.1}
    >>> write_junit({"run": {}, "cases": [case]}, path).read_text().count("<testcase")
    1
    """
    root = ElementTree.Element("testsuites", name="conformance")
    by_oracle: dict[str, list[CaseResult]] = {}
    for record in cases_of(results):
        by_oracle.setdefault(str(record.oracle), []).append(record)
    for oracle, records in sorted(by_oracle.items()):
        suite = ElementTree.SubElement(
            root, "testsuite", name=oracle, tests=str(len(records)),
            failures=str(sum(r.status in FAILING for r in records)),
            skipped=str(sum(r.status in (SKIPPED, NOT_SUPPORTED) for r in records)),
            time=f"{sum(r.seconds or 0 for r in records):.3f}")
        for record in records:
            _testcase(suite, record)
    ElementTree.indent(root)
    ElementTree.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    return path


def _testcase(suite, record: CaseResult):
    element = ElementTree.SubElement(suite, "testcase", classname=str(record.algorithm),
                                     name=f"{record.key} [{record.scene}]",
                                     time=f"{record.seconds or 0:.3f}")
    measured = (f"{record.status}: {record.metric} = {record.value} "
                f"({record.criterion_text}) {record.reason}").strip()
    if record.status in FAILING:
        ElementTree.SubElement(element, "failure", message=measured, type=record.status)
    elif record.status in (SKIPPED, NOT_SUPPORTED):
        ElementTree.SubElement(element, "skipped", message=f"{record.status}: "
                                                           f"{record.reason}")
    else:
        ElementTree.SubElement(element, "system-out").text = measured
