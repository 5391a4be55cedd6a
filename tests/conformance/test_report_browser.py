"""The report in a real browser: headless Chromium (Debian's ``chromium``, installed by
scripts/bootstrap.sh) opens every page from file://, and a harness page checks that each loads,
that every image resolves, that no page logs to the console, and that the filters work.
Screenshots of the index, the trends page and a case page (after three recorded runs) are kept
under reports/screenshots/ as CI artefacts."""
from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from conformance.recording.store import open_store, record_results
from conformance.recording.store_benchmarks import record_benchmark_rounds
from conformance.reporting.report import COLOURS, write_report
from oracles import ORACLES
from tests.conformance.test_report import make_case, make_results
from tests.conftest import ROOT

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed here "
                                "(scripts/bootstrap.sh installs Debian's chromium)")
SCREENSHOTS = ROOT / "reports" / "screenshots"

# Loads each page in an iframe in turn; on the index, drives the filters. Writes one JSON
# object into <pre id="out">, which --dump-dom prints.
HARNESS = """<!DOCTYPE html><html><body><iframe id="f" width="1200" height="800"></iframe>
<pre id="out">pending</pre><script>
var pages = PAGES, results = {}, i = 0, frame = document.getElementById("f");
function visible(doc, selector) {
  return Array.prototype.filter.call(doc.querySelectorAll(selector),
    function (e) { return !e.hidden; }).map(function (e) { return e.dataset.case ||
    e.dataset.algorithm || e.dataset.col; });
}
function set(doc, id, value) {
  var e = doc.getElementById(id); e.value = value;
  e.dispatchEvent(new Event("input")); e.dispatchEvent(new Event("change"));
}
function filters(doc) {
  var out = {all: visible(doc, "tr[data-case]").length};
  set(doc, "f-status", "fail"); out.fail = visible(doc, "tr[data-case]");
  out.fail_matrix = visible(doc, "tr[data-algorithm]"); set(doc, "f-status", "");
  set(doc, "f-family", "LINE"); out.family = visible(doc, "tr[data-case]");
  set(doc, "f-family", "");
  set(doc, "f-oracle", "skimage"); out.oracle = visible(doc, "tr[data-case]");
  out.columns = visible(doc, "th[data-col]"); set(doc, "f-oracle", "");
  set(doc, "f-search", "hsr-07"); out.search = visible(doc, "tr[data-case]");
  out.search_matrix = visible(doc, "tr[data-algorithm]"); set(doc, "f-search", "");
  out.count = doc.getElementById("f-count").textContent;
  return out;
}
function next() {
  if (i >= pages.length) { document.getElementById("out").textContent = JSON.stringify(results);
                           return; }
  frame.onload = function () {
    var doc = frame.contentDocument, page = pages[i], images = [];
    Array.prototype.forEach.call(doc.images, function (img) {
      images.push([img.getAttribute("src"), img.complete && img.naturalWidth > 0]); });
    results[page] = {title: doc.title, images: images, svgs: doc.querySelectorAll("svg").length,
                     filters: page === "index.html" ? filters(doc) : null};
    i += 1; next();
  };
  frame.src = pages[i];
}
next();
</script></body></html>"""


def _chromium(tmp_path, *args, timeout=120):
    env = dict(os.environ, HOME=str(tmp_path / "home"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               XDG_CACHE_HOME=str(tmp_path / "cache"))
    command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-breakpad",
               "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}",
               "--allow-file-access-from-files", "--enable-logging=stderr", "--v=0", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env)


def _report_after_three_runs(out):
    results = make_results(out)
    results["cases"] += [
        make_case("line-01-skimage-dda", "LINE-01", "skimage", "fail", 3, reason="off by one"),
        make_case("fill-01-skimage-scan", "FILL-01", "skimage", "pass", 0)]
    store = open_store(out / "history.sqlite")
    rng = np.random.default_rng(0)
    for run, (commit, level) in enumerate([("a" * 40, 1.0), ("b" * 40, 1.0), ("c" * 40, 2.2)]):
        cases = [dict(c, value=c["value"] * (1 + run) if isinstance(c["value"], (int, float))
                      else c["value"]) for c in results["cases"]]
        record_results(store, {"run": {"commit": commit, "date": f"2024-05-0{run + 1}"},
                               "cases": cases})
        record_benchmark_rounds(store, {"commit": commit, "date": f"2024-05-0{run + 1}"}, {
            ("zbuffer-icosphere-512", "reference"): list(0.1 * level * rng.lognormal(0, .03, 9)),
            ("zbuffer-icosphere-512", "oracle:pyrender"): list(0.05 * rng.lognormal(0, .03, 9))})
    store.close()
    write_report(results, out)
    return results


def test_report_in_chromium_pages_images_console_filters(tmp_path):
    out = tmp_path / "report"
    results = _report_after_three_runs(out)
    pages = ["index.html", "trends.html"] + sorted(
        f"{p.parent.name}/{p.name}" for p in [*(out / "cases").glob("*.html"),
                                               *(out / "algorithms").glob("*.html")])
    algorithms = {c["algorithm"] for c in results["cases"]}
    assert len(pages) == 2 + len(results["cases"]) + len(algorithms)
    (out / "_harness.html").write_text(HARNESS.replace("PAGES", json.dumps(pages)))
    completed = _chromium(tmp_path, "--virtual-time-budget=20000", "--dump-dom",
                          (out / "_harness.html").as_uri())
    found = re.search(r'<pre id="out">(.*?)</pre>', completed.stdout, re.S)
    assert found and found.group(1) != "pending", completed.stderr[-2000:]
    seen = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    assert sorted(seen) == sorted(pages)
    for page, facts in seen.items():
        assert facts["title"], page
        assert all(ok for _, ok in facts["images"]), (page, facts["images"])
    assert len(seen["cases/hsr-07-pyrender-zbuffer.html"]["images"]) == 4
    assert len(seen["algorithms/HSR-07.html"]["images"]) == 3       # its pictures, side by side
    assert seen["trends.html"]["svgs"] == 2                 # time and ratio charts
    assert seen["cases/hsr-07-pyrender-zbuffer.html"]["svgs"] == 1      # its sparkline
    # The report's pages log nothing (an uncaught script error would show here).
    console = [line for line in completed.stderr.splitlines()
               if "CONSOLE" in line and "_harness" not in line]
    assert console == []
    got = seen["index.html"]["filters"]
    assert got["all"] == len(results["cases"]) and got["count"] == f"{got['all']} cases shown"
    assert got["fail"] == ["line-01-skimage-dda"] and got["fail_matrix"] == ["LINE-01"]
    line = {c["key"] for c in results["cases"] if c["algorithm"].startswith("LINE")}
    assert set(got["family"]) == line and len(got["family"]) == 3
    assert set(got["oracle"]) == line | {"fill-01-skimage-scan"}
    assert got["columns"] == ["skimage"]
    assert got["search"] == ["hsr-07-pyrender-zbuffer"] and got["search_matrix"] == ["HSR-07"]
    # Screenshots for the CI artefacts: the index, the trends after three runs, a case page.
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    for name, page, height in [("index", "index.html", 1400), ("trends", "trends.html", 700),
                               ("case", "cases/hsr-07-pyrender-zbuffer.html", 1400)]:
        target = SCREENSHOTS / f"report-{name}.png"
        shot = _chromium(tmp_path, f"--screenshot={target}", f"--window-size=1200,{height}",
                         "--hide-scrollbars", (out / page).as_uri())
        assert target.is_file() and target.stat().st_size > 5000, shot.stderr[-1000:]


# Opens the index in a 1280 px wide frame and reads the matrix back: every cell's status,
# statuses, text and drawn colour, and the boxes of the matrix's container and its last column.
MATRIX_HARNESS = """<!DOCTYPE html><html><body style="margin:0">
<iframe id="f" width="1280" height="800" style="border:0"></iframe>
<pre id="out">pending</pre><script>
var frame = document.getElementById("f");
frame.onload = function () {
  var doc = frame.contentDocument, view = frame.contentWindow;
  var box = doc.querySelector("div.matrix"), heads = box.querySelectorAll("tr:first-child th");
  var last = heads[heads.length - 1].getBoundingClientRect(), rect = box.getBoundingClientRect();
  var cells = Array.prototype.map.call(box.querySelectorAll("td.counts"), function (td) {
    return {id: td.parentNode.dataset.algorithm, col: td.dataset.col, status: td.dataset.status,
            statuses: td.dataset.statuses, text: td.textContent,
            colour: view.getComputedStyle(td.querySelector("a")).backgroundColor};
  });
  document.getElementById("out").textContent = JSON.stringify({
    viewport: doc.documentElement.clientWidth, box: [rect.left, rect.right],
    last: [heads[heads.length - 1].textContent, last.left, last.right],
    scroll: [box.scrollWidth, box.clientWidth], overflow: view.getComputedStyle(box).overflowX,
    cells: cells});
};
frame.src = "index.html";
</script></body></html>"""


def _full_matrix(out):
    """A report with a case in every oracle's column, cells of three-digit counts, and the
    two mutation columns: the widest matrix a full run draws."""
    from conformance.mutation import mutants, operator_run
    results = make_results(out)
    # HSR-07 x pyrender as a full run has it, 102 passing and 12 not supported: make_results
    # holds one of the passing cases.
    statuses = {"pyrender": [("pass", 101), ("not-supported", 12)]}
    for oracle in ORACLES:
        for status, count in statuses.get(oracle, [("pass", 78), ("known-divergence", 37)]):
            results["cases"] += [make_case(f"hsr-07-{oracle}-{status}-{i}", "HSR-07", oracle,
                                           status, 0.0) for i in range(count)]
        results["cases"] += [make_case(f"shade-02-{oracle}-{status}", "SHADE-02", oracle,
                                       status, None) for status in ("crash", "timeout", "skipped")]
    killed = [{"algorithm": "HSR-07", "id": f"hsr-07-m{i}", "description": "a planted bug",
               "file": "reference_impl/hsr.py", "status": "killed", "killed_by": "a case",
               "seconds": 1.0} for i in range(3)]
    (out / "mutants.json").write_text(json.dumps(
        {"mutants": killed, "summary": mutants.score(killed), "duration_s": 3.0}))
    drawn = [{"algorithms": ["HSR-07"], "id": f"op-{i}", "where": "reference_impl/hsr.py:1",
              "function": "zbuffer", "operator": "< to <=", "before": "a < b", "after": "a <= b",
              "source": "a < b", "status": "killed" if i else "survived", "seconds": 1.0}
             for i in range(30)]
    (out / operator_run.RESULTS).write_text(json.dumps(
        {"sample": 30, "seed": 1, "population": 900, "mutants": drawn,
         "summary": operator_run.score(drawn), "duration_s": 30.0}))
    write_report(results, out)
    return results


def _rgb(colour):
    return "rgb({}, {}, {})".format(*(int(colour[i:i + 2], 16) for i in (1, 3, 5)))


def test_report_in_chromium_matrix_counts_colours_fit_1280(tmp_path):
    out = tmp_path / "report"
    _full_matrix(out)
    (out / "_matrix.html").write_text(MATRIX_HARNESS)
    completed = _chromium(tmp_path, "--virtual-time-budget=20000", "--window-size=1400,900",
                          "--dump-dom", (out / "_matrix.html").as_uri())
    found = re.search(r'<pre id="out">(.*?)</pre>', completed.stdout, re.S)
    assert found and found.group(1) != "pending", completed.stderr[-2000:]
    seen = json.loads(html.unescape(found.group(1)))      # --dump-dom escapes the text
    cells = {(c["id"], c["col"]): c for c in seen["cells"]}
    # HSR-07 x pyrender shows both counts, and pass, not not-supported, as its colour.
    hsr = cells["HSR-07", "pyrender"]
    assert " ".join(hsr["text"].split()) == "102 pass · 12 n/s"
    assert hsr["status"] == "pass" and hsr["colour"] == _rgb(COLOURS["pass"][0])
    assert " ".join(cells["SHADE-02", "vtk"]["text"].split()) == "1 crash · 1 timeout · 1 skip"
    for cell in seen["cells"]:
        assert not (cell["status"] == "not-supported" and "pass" in cell["statuses"].split()), cell
        assert cell["colour"] == _rgb(COLOURS[cell["status"]][0]), cell
    # Every oracle's column and both mutation columns, none cut at 1280 px: the last header
    # ends inside the container, which ends inside the window and needs no scrolling.
    assert len(cells) == 2 * len(ORACLES) + 2         # + make_results' LINE-02 and FILL-05
    assert seen["last"][0] == "operator mutants" and seen["overflow"] == "auto"
    assert seen["box"][1] <= seen["viewport"] <= 1280
    assert seen["last"][2] <= seen["box"][1], seen
    assert seen["scroll"][0] <= seen["scroll"][1], seen
