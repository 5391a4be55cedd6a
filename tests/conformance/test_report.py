"""The HTML report: index with verdict, totals, matrix and case table; one page a case."""
import copy
import json
import re

import numpy as np
import pytest

from conformance import catalogue
from conformance.judging.statuses import STATUSES
from conformance.reporting.images import encode_png
from conformance.reporting.report import format_number, write_report


def make_case(key, algorithm, oracle, status, value, **extra):
    entry = {"key": key, "algorithm": algorithm, "scene": "icosphere", "oracle": oracle,
             "metric": "depth.max_rel", "value": value, "threshold": 1e-4,
             "criterion": {"kind": "at_most", "bound": 1e-4, "text": "<= 0.0001"},
             "status": status, "reason": "", "description": "",
             "metrics": {}, "details": {}, "images": {}, "seconds": 0.5}
    entry.update(extra)
    return entry


def make_results(tmp_path):
    images = {}
    for name in ("reference", "oracle", "difference", "coverage"):
        path = tmp_path / "images" / "hsr-07-pyrender-zbuffer" / f"{name}.png"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(encode_png(np.full((4, 6, 3), 25 * len(name), np.uint8)))
        images[name] = f"images/hsr-07-pyrender-zbuffer/{name}.png"
    cases = [
        make_case("hsr-07-pyrender-zbuffer", "HSR-07", "pyrender", "pass", 3.1e-5,
                  description="Z-buffer against pyrender's depth.",
                  metrics={"depth.max_abs": 1e-4, "silhouette.iou": 0.999, "pixels": 4096},
                  details={"seed": 7, "divergence_rules": {"tie at midpoint": 12}},
                  images=images),
        make_case("line-02-skimage-bresenham", "LINE-02", "skimage", "known-divergence", 3.0,
                  threshold=[2, 4], reason="rounding of .5 differs",
                  criterion={"kind": "known_divergence", "low": 2, "high": 4,
                             "text": "known divergence in [2, 4]"}),
        make_case("line-02-skimage-bresenham-steep", "LINE-02", "skimage", "quality-warning",
                  0.97, threshold=0.99, reason="looser bound met",
                  criterion={"kind": "at_least", "bound": 0.99, "loose": 0.95,
                             "text": ">= 0.99 (loose 0.95)"}),
        make_case("fill-05-shapely-scanline", "FILL-05", "shapely", "skipped", None,
                  reason="shapely is not installed"),
    ]
    return {"schema": 1,
            "run": {"commit": "abc123", "date": "2026-12-14T17:00:00+00:00", "duration_s": 12.3,
                    "machine": {"hostname": "ci-1", "platform": "Linux", "python": "3.11.9",
                                "cpu_count": 2},
                    "oracles": {"pyrender": {"available": True, "reason": "pyrender 0.1.45"},
                                "skimage": {"available": True, "reason": "skimage 0.26"},
                                "shapely": {"available": False, "reason": "not installed"}}},
            "cases": cases}


def read_index(results, tmp_path):
    index = write_report(results, tmp_path)
    return index, index.read_text(encoding="utf-8")


def test_write_report_index_exists(tmp_path):
    index, _ = read_index(make_results(tmp_path), tmp_path)
    assert index == tmp_path / "index.html" and index.is_file()


def test_write_report_every_status_shown(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    for status in STATUSES:
        assert status in text


def test_write_report_matrix_row_for_every_catalogue_id(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    for algorithm in catalogue.ALGORITHMS:
        assert f'<tr id="{algorithm}"' in text
    for name in catalogue.FAMILIES.values():
        assert name in text
    assert "no case yet" in re.search(r'<tr id="HSR-01".*?</tr>', text).group(0)


def test_write_report_matrix_row_no_oracle_reason(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    row = re.search(r'<tr id="HSR-09".*?</tr>', text).group(0)
    assert "no oracle: a cost measurement" in row and "&mdash; no case yet" not in row


def _cell(text, algorithm, oracle):
    row = re.search(rf'<tr id="{algorithm}".*?</tr>', text).group(0)
    return re.search(rf'<td class="cell counts" data-col="{oracle}".*?</td>', row).group(0)


def test_write_report_matrix_cell_worst_status_and_counts(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    cell = _cell(text, "LINE-02", "skimage")
    # One known-divergence and one quality-warning: the colour is the worse, the counts both.
    assert 'data-status="quality-warning"' in cell and "background:#f9a825" in cell
    assert ('<span class="count">1 warn</span>&nbsp;&middot; <span class="count">1 div</span>'
            in cell)
    assert 'href="#cell-LINE-02-skimage"' in cell
    assert 'id="cell-LINE-02-skimage"' in text


def test_write_report_matrix_cell_not_supported_below_pass(tmp_path):
    results = make_results(tmp_path)
    results["cases"] += [make_case(f"hsr-07-pyrender-{i}", "HSR-07", "pyrender", status, 0.0)
                         for i, status in enumerate(["not-supported"] * 2 + ["pass"])]
    _, text = read_index(results, tmp_path)
    cell = _cell(text, "HSR-07", "pyrender")
    assert 'data-status="pass"' in cell and 'data-statuses="not-supported pass"' in cell
    assert ('<span class="count">2 pass</span>&nbsp;&middot; <span class="count">2 n/s</span>'
            in cell)
    # The bar's segments: as wide as their counts, in the counts' order and colours.
    assert ('<span class="bar"><span style="flex-grow:2;background:#2e7d32"></span>'
            '<span style="flex-grow:2;background:#757575"></span></span>' in cell)


def test_write_report_matrix_cell_failures_first(tmp_path):
    results = make_results(tmp_path)
    results["cases"] += [make_case(f"hsr-07-pyrender-{status}", "HSR-07", "pyrender", status,
                                   0.0) for status in ["not-supported", "crash", "fail"]]
    _, text = read_index(results, tmp_path)
    cell = _cell(text, "HSR-07", "pyrender")
    assert re.findall(r'<span class="count">([^<]*)</span>', cell) == [
        "1 crash", "1 fail", "1 pass", "1 n/s"]
    assert 'data-status="crash"' in cell


def test_write_report_matrix_cell_only_not_supported(tmp_path):
    results = make_results(tmp_path)
    results["cases"].append(make_case("clip-02-shapely-x", "CLIP-02", "shapely",
                                      "not-supported", None))
    _, text = read_index(results, tmp_path)
    cell = _cell(text, "CLIP-02", "shapely")
    assert 'data-status="not-supported"' in cell and '<span class="count">1 n/s</span>' in cell


def test_write_report_links_to_existing_case_pages(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    links = re.findall(r'href="(cases/[^"#]+)"', text)
    assert len(set(links)) == 4
    for link in links:
        assert (tmp_path / link).is_file(), link


def test_write_report_case_page_images_exist(tmp_path):
    write_report(make_results(tmp_path), tmp_path)
    page = tmp_path / "cases" / "hsr-07-pyrender-zbuffer.html"
    text = page.read_text(encoding="utf-8")
    sources = re.findall(r'<img src="([^"]+)"', text)
    assert [s.rsplit("/", 1)[1] for s in sources] == [
        "reference.png", "oracle.png", "difference.png", "coverage.png"]
    for source in sources:
        assert (page.parent / source).resolve().is_file(), source
    assert "image-rendering: pixelated" in text
    assert "(file missing)" not in text


def test_write_report_case_page_content(tmp_path):
    write_report(make_results(tmp_path), tmp_path)
    text = (tmp_path / "cases" / "hsr-07-pyrender-zbuffer.html").read_text(encoding="utf-8")
    assert "HSR-07 Z-buffer" in text and "pyrender" in text and "icosphere" in text
    assert "3.1e-05</span> &lt;= 0.0001" in text
    assert "silhouette.iou" in text and ">4096<" in text
    assert "<td>tie at midpoint</td>" in text and "&#34;seed&#34;: 7" in text
    assert 'href="../index.html#case-hsr-07-pyrender-zbuffer"' in text


def test_write_report_states_the_criterion(tmp_path):
    write_report(make_results(tmp_path), tmp_path)
    text = (tmp_path / "cases" / "line-02-skimage-bresenham-steep.html").read_text("utf-8")
    assert "0.970</span> &gt;= 0.99 (loose 0.95)" in text


def test_write_report_missing_image_flagged(tmp_path):
    results = make_results(tmp_path)
    results["cases"][1]["images"] = {"reference": "images/nowhere/reference.png"}
    write_report(results, tmp_path)
    text = (tmp_path / "cases" / "line-02-skimage-bresenham.html").read_text("utf-8")
    assert "reference (file missing)" in text


def test_write_report_passed_verdict(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    assert "PASSED" in text and "FAILED" not in text


@pytest.mark.parametrize("status", ["fail", "crash", "timeout"])
def test_write_report_failed_verdict(tmp_path, status):
    results = make_results(tmp_path)
    results["cases"].append(make_case("clip-02-shapely-cs", "CLIP-02", "shapely", status, None,
                                      reason="boom"))
    _, text = read_index(results, tmp_path)
    assert "FAILED" in text and "PASSED" not in text


def test_write_report_escapes_reason(tmp_path):
    results = make_results(tmp_path)
    results["cases"][0]["reason"] = "<script>alert(1)</script>"
    results["cases"][0]["details"]["note"] = "</pre><script>x</script>"
    _, text = read_index(results, tmp_path)
    page = (tmp_path / "cases" / "hsr-07-pyrender-zbuffer.html").read_text("utf-8")
    from conformance.reporting.report import FILTER_SCRIPT
    assert "<script>" not in text.replace(FILTER_SCRIPT, "")     # the filters' script only
    assert "<script>" not in page
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in text


def test_write_report_value_none(tmp_path):
    results = make_results(tmp_path)
    results["cases"].append(make_case("clip-02-shapely-cs", "CLIP-02", "shapely", "crash", None,
                                      reason="ZeroDivisionError", metrics={}, seconds=None))
    _, text = read_index(results, tmp_path)
    row = re.search(r'<tr id="case-clip-02-shapely-cs".*?</tr>', text).group(0)
    assert "—" in row
    assert (tmp_path / "cases" / "clip-02-shapely-cs.html").is_file()


def test_write_report_minimal_entries(tmp_path):
    # A crashed case may carry only its identity; the report must still be written.
    results = {"schema": 1, "run": {}, "cases": [{"key": "x", "algorithm": "MATH-01",
                                                 "oracle": "numpy", "status": "crash"}]}
    _, text = read_index(results, tmp_path)
    assert '<th data-col="numpy"><a href="oracles/numpy.html"' in text and "FAILED" in text


def test_write_report_unknown_id_and_oracle_kept(tmp_path):
    results = make_results(tmp_path)
    results["cases"].append(make_case("hsr-99-vtk-new", "HSR-99", "vtk", "pass", 0.0))
    _, text = read_index(results, tmp_path)
    assert '<tr id="HSR-99"' in text and '<th data-col="vtk"><a href="oracles/vtk.html"' in text


def test_write_report_does_not_modify_results(tmp_path):
    results = make_results(tmp_path)
    before = copy.deepcopy(results)
    write_report(results, tmp_path)
    assert results == before


def test_write_report_no_network_references(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    from conformance.reporting.report import FILTER_SCRIPT
    assert "http://" not in text and "https://" not in text
    # the one script is the filters', inline: nothing is fetched
    assert "<script" not in text.replace(FILTER_SCRIPT, "") and " src=" not in FILTER_SCRIPT


def test_format_number_cases():
    assert format_number(3.1e-5) == "3.1e-05"
    assert format_number(0.0) == "0"
    assert format_number(2.5e7) == "2.5e+07"
    assert format_number(-0.5) == "-0.500"
    assert format_number(12) == "12"
    assert format_number(float("nan")) == "nan"
    assert format_number(True) == "True"
    assert format_number("n/a") == "n/a"
    assert format_number(float("-inf")) == "-inf"
    assert format_number(0.9995) == "0.9995"
    assert format_number(99.97) == "99.97"
    assert format_number(1999.7) == "2000"


def test_write_report_changes_since_previous_run(tmp_path):
    from conformance.recording.changes import changes_since
    from conformance.reporting.report import write_report
    previous = {"a": "pass", "b": "fail", "c": "pass"}
    results = {"schema": 1, "run": {}, "cases": [
        {"key": "a", "algorithm": "HSR-07", "oracle": "pyrender", "status": "fail"},
        {"key": "b", "algorithm": "HSR-07", "oracle": "pyrender", "status": "pass"},
        {"key": "c", "algorithm": "HSR-07", "oracle": "pyrender", "status": "pass"},
        {"key": "d", "algorithm": "HSR-07", "oracle": "pyrender", "status": "fail"}]}
    changes = changes_since(previous, results)
    assert changes == [{"key": "a", "before": "pass", "after": "fail", "regression": True},
                       {"key": "b", "before": "fail", "after": "pass", "regression": False}]
    results["run"]["changes"] = changes
    page = write_report(results, tmp_path).read_text()
    assert "Changes since the previous run" in page and "<b>regression</b>" in page
    assert changes_since(None, results) == []


def test_previous_statuses_from_the_store_skip_the_run_itself(tmp_path):
    """The run's changes are read from the store: the latest complete run that is not this
    one (a resumed run keeps its commit and date), not an incomplete one."""
    from conformance.recording.changes import previous_statuses
    from conformance.recording.store import begin_run, open_store, record_case, record_results
    store = open_store(tmp_path / "history.sqlite")
    for date, status in [("2026-01-01", "pass"), ("2026-01-02", "fail")]:
        record_results(store, {"run": {"commit": "c1", "date": date},
                               "cases": [{"key": "a", "status": status, "value": 1.0}]})
    killed = begin_run(store, {"commit": "c2", "date": "2026-01-03"})
    record_case(store, killed, {"key": "a", "status": "crash", "value": None})
    assert previous_statuses(store, {"commit": "c2", "date": "2026-01-04"}) == {"a": "fail"}
    assert previous_statuses(store, {"commit": "c1", "date": "2026-01-02"}) == {"a": "pass"}


def test_read_history_legacy_file(tmp_path):
    from conformance.recording.history import read_history
    line = '{"commit": "abc", "date": "d", "cases": {"a": ["pass", 0.5, 0.1]}}\n'
    (tmp_path / "h.jsonl").write_text(line * 2)
    history = read_history(tmp_path / "h.jsonl")
    assert len(history) == 2 and history[-1]["cases"]["a"] == ["pass", 0.5, 0.1]


def test_write_report_algorithm_page_linked_from_matrix(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    row = re.search(r'<tr id="LINE-02".*?</tr>', text).group(0)
    assert '<td><a href="algorithms/LINE-02.html"' in row
    assert "algorithms/" not in re.search(r'<tr id="HSR-01".*?</tr>', text).group(0)
    assert sorted(p.name for p in (tmp_path / "algorithms").iterdir()) == [
        "FILL-05.html", "HSR-07.html", "LINE-02.html"]


def test_write_report_algorithm_page_cases_and_bands(tmp_path):
    write_report(make_results(tmp_path), tmp_path)
    page = tmp_path / "algorithms" / "LINE-02.html"
    text = page.read_text(encoding="utf-8")
    assert "<h1>LINE-02 Bresenham" in text and 'href="../index.html#LINE-02"' in text
    bands = re.search(r"<h2>Known divergences</h2>.*?</table>", text, re.S).group(0)
    assert "line-02-skimage-bresenham</a>" in bands and "-steep" not in bands
    assert '[<span title="2">2</span>, <span title="4">4</span>]' in bands
    assert "rounding of .5 differs" in bands
    every = re.search(r"<h2>Every case</h2>.*?</table>", text, re.S).group(0)
    assert every.count("<tr>") == 3 and "&gt;= 0.99 (loose 0.95)" in every
    for link in re.findall(r'href="(\.\./cases/[^"]+)"', text):
        assert (page.parent / link).resolve().is_file(), link
    assert "Mutation score" not in text and "<h2>Pictures</h2>" not in text


def test_write_report_algorithm_page_pictures(tmp_path):
    write_report(make_results(tmp_path), tmp_path)
    page = tmp_path / "algorithms" / "HSR-07.html"
    sources = re.findall(r'<img class="thumb" loading="lazy" src="([^"]+)"',
                         page.read_text(encoding="utf-8"))
    assert [s.rsplit("/", 1)[1] for s in sources] == ["reference.png", "oracle.png",
                                                      "difference.png"]
    for source in sources:
        assert (page.parent / source).resolve().is_file(), source


def test_write_report_algorithm_page_mutation_score(tmp_path):
    from conformance.mutation import mutants
    records = [{"algorithm": "HSR-07", "id": f"m{i}", "description": "a bug", "file": "f.py",
                "status": status, "seconds": 1.0} for i, status in enumerate(["killed",
                                                                             "survived"])]
    (tmp_path / "mutants.json").write_text(json.dumps(
        {"mutants": records, "summary": mutants.score(records), "duration_s": 2.0}))
    write_report(make_results(tmp_path), tmp_path)
    text = (tmp_path / "algorithms" / "HSR-07.html").read_text(encoding="utf-8")
    assert ('<p>Mutation score: <a href="../mutants.html#HSR-07">planted bugs</a>: '
            "<strong>1/2</strong> killed by the conformance cases (0 equivalent apart).</p>"
            in text)


def test_write_report_says_which_cases_used_the_oracle_cache(tmp_path):
    results = make_results(tmp_path)
    for entry, outcome in zip(results["cases"], ("hit", "hit", "miss", "partial")):
        entry["oracle_cache"] = outcome
    _, text = read_index(results, tmp_path)
    assert ("2 cases read their oracle answers from .cache/oracle, 1 computed them (1 in part)"
            in text)
    page = (tmp_path / "cases" / "hsr-07-pyrender-zbuffer.html").read_text(encoding="utf-8")
    assert "every oracle answer read from the oracle cache" in page


def test_write_report_without_the_oracle_cache_says_nothing_of_it(tmp_path):
    _, text = read_index(make_results(tmp_path), tmp_path)
    assert "Oracle cache" not in text
