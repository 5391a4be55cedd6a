"""JUnit XML of a conformance run, for CI systems that show test results.

One ``testsuite`` per oracle, one ``testcase`` per case (``classname`` the algorithm ID). fail,
crash and timeout are failures; skipped and not-supported are skipped, with their reasons;
pass, quality-warning and known-divergence pass, their measurement in ``system-out``.
"""
from __future__ import annotations

from pathlib import Path
from xml.etree import ElementTree

from conformance.judging.statuses import FAILING, NOT_SUPPORTED, SKIPPED


def write_junit(results: dict, path: Path) -> Path:
    root = ElementTree.Element("testsuites", name="conformance")
    by_oracle: dict[str, list[dict]] = {}
    for record in results["cases"]:
        by_oracle.setdefault(record["oracle"], []).append(record)
    for oracle, records in sorted(by_oracle.items()):
        suite = ElementTree.SubElement(
            root, "testsuite", name=oracle, tests=str(len(records)),
            failures=str(sum(r["status"] in FAILING for r in records)),
            skipped=str(sum(r["status"] in (SKIPPED, NOT_SUPPORTED) for r in records)),
            time=f"{sum(r['seconds'] for r in records):.3f}")
        for record in records:
            _testcase(suite, record)
    ElementTree.indent(root)
    ElementTree.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    return path


def _testcase(suite, record: dict):
    element = ElementTree.SubElement(suite, "testcase", classname=record["algorithm"],
                                     name=f"{record['key']} [{record['scene']}]",
                                     time=f"{record['seconds']:.3f}")
    measured = (f"{record['status']}: {record['metric']} = {record['value']} "
                f"({record['criterion']['text']}) {record['reason']}").strip()
    if record["status"] in FAILING:
        ElementTree.SubElement(element, "failure", message=measured, type=record["status"])
    elif record["status"] in (SKIPPED, NOT_SUPPORTED):
        ElementTree.SubElement(element, "skipped", message=f"{record['status']}: "
                                                           f"{record['reason']}")
    else:
        ElementTree.SubElement(element, "system-out").text = measured
