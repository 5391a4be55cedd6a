"""scripts/compare_reports.py: two report folders of the same results compare identical; a page
that shows something else is named with its line."""
import doctest
import shutil

from conformance.reporting.report import write_report
from scripts import compare_reports
from tests.conformance.test_report import make_results


def test_doctests():
    result = doctest.testmod(compare_reports)
    assert result.attempted > 0 and result.failed == 0


def test_same_results_identical_and_a_changed_page_named(tmp_path, capsys):
    before, after = tmp_path / "before", tmp_path / "after"
    before.mkdir()
    results = make_results(before)
    write_report(results, before)
    shutil.copytree(before, after)
    results["run"]["date"], results["run"]["duration_s"] = "2027-01-01T00:00:00+00:00", 99.0
    results["cases"][0]["seconds"] = 7.5
    write_report(results, after)
    assert compare_reports.main([str(before), str(after)]) == 0
    assert capsys.readouterr().out.startswith("identical: ")
    page = after / "cases" / "line-02-skimage-bresenham.html"
    page.write_text(page.read_text().replace("rounding of .5", "rounding of .6"))
    assert compare_reports.main([str(before), str(after)]) == 1
    assert capsys.readouterr().out.startswith("cases/line-02-skimage-bresenham.html line ")
    (after / "extra.html").write_text("")
    assert compare_reports.main([str(before), str(after)]) == 1
    assert capsys.readouterr().out == "extra.html: only in after\n"


def test_runs_of_two_commits_masked_by_their_own_results(tmp_path):
    """Two runs compared are of two commits: each folder's own commit and date (from its
    results.json) and the render times in a case's details are masked; a value is not."""
    import json
    folders = []
    for commit, date, seconds in (("aaaaaaa", "2026-01-01T00:00:00+00:00", 0.5),
                                  ("bbbbbbb", "2027-02-02T11:11:11+00:00", 1.5)):
        folder = tmp_path / commit
        folder.mkdir()
        results = make_results(folder)
        results["run"].update(commit=commit, date=date)
        results["cases"][0].setdefault("details", {})["render_seconds"] = {
            "reference": seconds, "oracle": seconds}
        write_report(results, folder)
        (folder / "results.json").write_text(json.dumps(results))
        folders.append(folder)
    assert "aaaaaaa" in (folders[0] / "index.html").read_text()
    assert compare_reports.main([str(f) for f in folders]) == 0
    page = folders[1] / "cases" / "line-02-skimage-bresenham.html"
    page.write_text(page.read_text().replace("rounding of .5", "rounding of .6"))
    assert compare_reports.main([str(f) for f in folders]) == 1
