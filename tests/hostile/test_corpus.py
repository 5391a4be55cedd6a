"""The hostile corpus (tests/hostile/corpus.py): every input gives its expected outcome, through
the API and the CLI, in subprocesses capped at 2 GiB of address space and 60 s an input.

The inputs are split between two driver processes run side by side (one per core); each input
is then checked by its own test, so that a failure names the input.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest

from tests.conftest import ROOT
from tests.hostile.corpus import Error, Render, corpus, materialise

# Under pytest-xdist the module's tests share one worker, so that its fixture
# (the corpus's driver processes) is made once per test run.
pytestmark = pytest.mark.xdist_group(__name__)

CASES = corpus()
GROUPS = 2


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hostile")
    jobs = [{"name": case.name, "scene": materialise(case, folder / case.name),
             "oracle": isinstance(case.expect, Render) and case.expect.oracle}
            for case in CASES]
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "MESA_SHADER_CACHE_DISABLE": "true",
           "PYTHONPATH": str(ROOT)}
    processes = []
    for group in range(GROUPS):
        jobs_path, results_path = folder / f"jobs{group}.json", folder / f"results{group}.json"
        jobs_path.write_text(json.dumps(jobs[group::GROUPS]), encoding="utf-8")
        processes.append((subprocess.Popen([sys.executable, "-m", "tests.hostile.drive",
                                            str(jobs_path), str(results_path)], cwd=ROOT, env=env,
                                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT),
                          results_path))
    results = {}
    for process, results_path in processes:
        output, _ = process.communicate(timeout=900)
        assert process.returncode == 0, output.decode(errors="replace")[-3000:]
        data = json.loads(results_path.read_text(encoding="utf-8"))
        assert data["peak_rss_bytes"] < 2 << 30
        results.update({r["name"]: r for r in data["results"]})
    return results


def _one_error_line(record: dict, key: str, pattern: str):
    run = record[key]
    assert run["rc"] == 2, run
    assert run["stdout"] == ""
    lines = run["stderr"].splitlines()
    assert len(lines) == 1, run["stderr"][:2000]
    line = lines[0]
    assert line.startswith("conformance: error: ") and "Traceback" not in line
    assert len(line) <= 420 and line.isprintable(), line
    assert re.search(pattern, line[len("conformance: error: "):]), (pattern, line)


def _strict(text: str):
    def refuse(constant):
        raise ValueError(f"non-standard JSON constant {constant}")
    return json.loads(text, parse_constant=refuse)


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_hostile_input_gives_its_expected_outcome(outcomes, case):
    record = outcomes[case.name]
    assert "crash" not in record, record["crash"]
    assert record["seconds"] < 60
    if isinstance(case.expect, Error):
        api = record["api"]
        assert "error" in api, f"expected an error, the reference rendered {api}"
        assert api["error"].isprintable() and len(api["error"]) <= 400, api["error"]
        assert re.search(case.expect.pattern, api["error"]), (case.expect.pattern, api["error"])
        _one_error_line(record, "check", case.expect.pattern)
        return
    assert "error" not in record["api"], record["api"]
    assert record["api"]["covered"] == case.expect.pixels
    assert record["api"]["finite_color"]
    check = record["check"]
    assert check["rc"] == 0 and check["stderr"] == "", check
    assert _strict(check["stdout"])["covered_pixels"] == case.expect.pixels
    if case.expect.oracle:
        compare = record["compare"]
        assert compare["stderr"] == "" and compare["rc"] == 0, compare
        assert _strict(compare["stdout"])["status"] == "pass"


def test_hostile_corpus_covers_every_category():
    from collections import Counter
    counts = Counter(case.category for case in CASES)
    assert len(CASES) >= 150
    assert set(counts) == {"files", "types", "nonfinite", "sizes", "degenerate", "graph",
                           "meshes", "strings", "json"}
