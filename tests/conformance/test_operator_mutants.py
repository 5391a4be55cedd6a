"""Operator mutants: generation, ids, the data file, the score, and a run on a tiny function."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from conformance.mutation.mutants import catalogue
from conformance.mutation.operator_mutants import (
    DATA,
    FAMILIES,
    ROOT,
    OperatorMutant,
    draw,
    generate,
    load_data,
    mutated_source,
    sites,
    unmapped,
)
from conformance.mutation.operator_run import RESULTS, score, stages, wilson
from conformance.reporting import operator_report

SNIPPET = '''"""A docstring with 1 + 2 in it."""
LIMIT: int = 3


def f(a, b: int = 2):
    """Docstring: 4 < 5."""
    if a < b and not a == 0:
        raise ValueError(f"{a} < {b + 1}")
    assert a != 7
    total = -a
    total += a * b
    for i in range(a):
        if i >= 9:
            break
        continue
    return a[1:b] or True
'''


def _changes(source):
    return [(s.function, s.operator, s.before, s.after) for s in sites(source)]


def test_sites_snippet_every_family():
    found = _changes(SNIPPET)
    assert {operator for _, operator, _, _ in found} == set(FAMILIES)
    for change in [("f", "comparison", "<", "<="), ("f", "boolean", "and", "or"),
                   ("f", "boolean", "not", ""), ("f", "comparison", "==", "!="),
                   ("f", "unary", "-", ""), ("f", "augmented", "+=", "-="),
                   ("f", "augmented", "+=", "="), ("f", "arithmetic", "*", "/"),
                   ("f", "comparison", ">=", ">"), ("f", "loop", "break", "continue"),
                   ("f", "loop", "continue", "break"), ("f", "slice", "1", ""),
                   ("f", "slice", "b", "(b) + 1"), ("f", "boolean", "or", "and"),
                   ("f", "boolean", "True", "False"), ("f", "number", "2", "3"),
                   ("<module>", "number", "3", "4")]:
        assert change in found, change


def test_sites_skip_messages_docstrings_annotations():
    found = _changes(SNIPPET)
    # the raise's f-string (b + 1) and the assert's 7 are messages and checks of the code itself
    assert ("f", "arithmetic", "+", "-") not in found
    assert not [c for c in found if c[2] == "7"]
    assert not [c for c in found if c[2] in ("4", "5")]          # the docstrings
    assert ("<module>", "arithmetic", "+", "-") not in found


def test_sites_keep_the_column_of_the_token():
    site = [s for s in sites(SNIPPET) if s.before == "*"][0]
    line = SNIPPET.splitlines()[site.line - 1]
    assert line[site.column:site.end_column] == "*"


def test_generate_reproducible_ids_and_draw():
    first, second = generate(), generate()
    assert first == second
    assert len({m.id for m in first}) == len(first)
    assert draw(first, 30, seed=1) == draw(second, 30, seed=1)
    assert draw(first, 30, seed=1) != draw(first, 30, seed=2)
    assert len(draw(first, 30, seed=1)) == 30


def test_generate_ids_stable_when_code_above_moves(tmp_path):
    moved = tmp_path / "moved"
    (moved / "reference_impl" / "geometry").mkdir(parents=True)
    (moved / "conformance").symlink_to(ROOT / "conformance")
    source = (ROOT / "reference_impl/geometry/frames.py").read_text()
    (moved / "reference_impl/geometry/frames.py").write_text(
        source.replace("import numpy as np\n", "import numpy as np\n\n# a comment\n\n", 1))
    here = generate(module="reference_impl/geometry/frames.py")
    there = generate(moved, module="reference_impl/geometry/frames.py")
    assert [m.id for m in here] == [m.id for m in there]
    assert {m.line + 3 for m in here} == {m.line for m in there}


def test_generate_maps_function_to_catalogue_ids():
    mutants = generate(module="reference_impl/geometry/frames.py")
    assert {m.algorithms for m in mutants} == {("MATH-06",)}
    screen = generate(module="reference_impl.pipeline.screen")
    assert screen and set(screen[0].algorithms) == set(load_data()["modules"][
        "reference_impl/pipeline/screen.py"])
    assert generate(module="reference_impl/errors.py") == []


def test_generate_function_table_adds_ids_to_the_catalogue_ones():
    extra = load_data()["functions"]
    for name, ids in extra.items():
        file, function = name.split(":")
        mutants = [m for m in generate(module=file) if m.function.split(".")[0] == function]
        assert mutants, f"[functions] names {name}, where no operator mutant lies"
        assert all(set(ids) < set(m.algorithms) for m in mutants), name


def test_generate_unknown_module_refused():
    with pytest.raises(ValueError, match="no such file"):
        generate(module="reference_impl/nowhere.py")


@pytest.mark.parametrize("module", ["reference_impl/camera/viewport.py",
                                    "reference_impl/geometry/frames.py",
                                    "reference_impl/raster/lines.py"])
def test_mutated_source_every_mutant_of_a_module_parses_and_changes(module):
    text = (ROOT / module).read_text()
    for mutant in generate(module=module):
        changed = mutated_source(mutant, text)
        assert changed != text and len(changed.splitlines()) == len(text.splitlines())


def test_mutated_source_refuses_moved_code():
    mutant = generate(module="reference_impl/camera/viewport.py")[0]
    text = (ROOT / mutant.file).read_text()
    lines = text.splitlines(keepends=True)
    lines[mutant.line - 1] = "#" * (len(lines[mutant.line - 1]) - 1) + "\n"
    with pytest.raises(ValueError, match="the code moved on"):
        mutated_source(mutant, "".join(lines))


def test_data_file_equivalents_name_real_mutants_and_lines():
    population = {m.id: m for m in generate()}
    data = load_data()
    assert data["equivalent"], "the equivalents file lists none"
    for mutant_id, entry in data["equivalent"].items():
        assert mutant_id in population, f"{DATA.name}: {mutant_id} is no mutant any more"
        mutant = population[mutant_id]
        assert (mutant.file, mutant.source) == (entry["file"], entry["line"].strip())
        assert mutant.equivalent == entry["reason"] and len(entry["reason"]) > 20


def test_data_file_every_file_mapped_or_excused():
    data = load_data()
    left_out = unmapped()
    assert sorted(left_out) == sorted(data["unmapped"]), "a file with no ID and no reason"
    touched = {m.file for m in catalogue()}
    assert not touched & set(data["modules"]), "[modules] names a file the catalogue maps"


def test_wilson_and_score():
    low, high = wilson(30, 30)
    assert high == pytest.approx(1.0) and 0.88 < low < 0.89
    tally = score([{"algorithms": ["A-01"], "status": "killed"},
                   {"algorithms": ["A-01"], "status": "survived"},
                   {"algorithms": ["A-01"], "status": "stale"}])
    assert tally["all"]["total"] == 2 and tally["all"]["other"] == 1
    assert tally["algorithms"]["A-01"]["score"] == 0.5


def test_stages_own_ids_then_family():
    mutant = OperatorMutant("x", "f.py", "g", 1, 0, 1, 1, "number", "1", "2", "x = 1",
                            ("CLIP-07",))
    assert stages(mutant, {"CLIP-07": 8, "CLIP-01": 1, "LINE-02": 2}) == [["CLIP-07"],
                                                                         ["CLIP-01"]]


def _one(mutants, function, before, after, source_part):
    found = [m for m in mutants if (m.function, m.before, m.after) == (function, before, after)
             and source_part in m.source]
    assert len(found) == 1, found
    return found[0]


def test_mutants_sample_of_a_tiny_function_killed_and_survivor_listed(tmp_path):
    """frame_matrix (MATH-06): stacking the axes as rows transposes the frame, which the
    change-of-frame case sees; the determinant's bound taken as inclusive changes only an
    input whose determinant is exactly 1e-12, which no case gives: it survives, listed."""
    mutants = generate(module="reference_impl/geometry/frames.py")
    killed = _one(mutants, "frame_matrix", "1", "0", "axis=1")
    survivor = _one(mutants, "frame_matrix", "<", "<=", "< 1e-12")
    completed = subprocess.run(
        [sys.executable, "-m", "conformance.cli", "mutants", "--sample", "5", "--seed", "3",
         "--module", "reference_impl/geometry/frames.py", "--mutant", killed.id,
         "--mutant", survivor.id, "--out", str(tmp_path), "--jobs", "2"],
        capture_output=True, text=True, cwd=ROOT, timeout=600,
        env={"PYTHONPATH": str(ROOT), "MESA_SHADER_CACHE_DISABLE": "true",
             "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)})
    assert completed.returncode == 0, completed.stderr
    result = json.loads((tmp_path / RESULTS).read_text())
    status = {r["id"]: r["status"] for r in result["mutants"]}
    assert status == {killed.id: "killed", survivor.id: "survived"}
    assert result["summary"]["algorithms"]["MATH-06"]["total"] == 2
    assert f"survived: {survivor.id} MATH-06 {survivor.where}" in completed.stdout
    assert survivor.source in completed.stdout
    page = operator_report.body(result)
    assert survivor.id in page.split("<h2>Equivalent</h2>")[0].split("<h2>Survivors</h2>")[1]


def test_write_report_operator_column_and_page(tmp_path):
    from conformance.reporting.report import write_report
    from tests.conformance.test_report import make_results
    records = [{"id": "aaa", "algorithms": ["HSR-07"], "where": "reference_impl/x.py:3:9",
                "function": "f", "operator": "comparison", "before": "<", "after": "<=",
                "source": "if a < b:", "status": "survived", "killed_by": None,
                "reason": "", "seconds": 4.0},
               {"id": "bbb", "algorithms": ["HSR-07"], "where": "reference_impl/x.py:4:9",
                "function": "f", "operator": "number", "before": "1", "after": "2",
                "source": "n = 1", "status": "killed", "killed_by": "hsr-07-vtk-x",
                "reason": "fail", "seconds": 2.0}]
    (tmp_path / RESULTS).write_text(json.dumps(
        {"schema": 1, "sample": 2, "seed": 1, "module": None, "population": 10,
         "duration_s": 6.0, "summary": score(records), "mutants": records}))
    index = write_report(make_results(tmp_path), tmp_path).read_text()
    assert 'href="operator_mutants.html#HSR-07">1/2 (' in index
    page = (tmp_path / "operator_mutants.html").read_text()
    survivors = page.split("<h2>Survivors</h2>")[1].split("<h2>Equivalent</h2>")[0]
    assert "if a &lt; b:" in survivors and "n = 1" not in survivors


def test_generate_leaves_out_harness_functions():
    data = load_data()
    left_out = {key.split(":")[1] for key in data["unmapped_functions"]}
    functions = {m.function.split(".")[0]
                 for m in generate(module="reference_impl/geometry/polygon.py")}
    assert left_out and not left_out & functions and "polygon_area" in functions
    for key in data["unmapped_functions"]:
        file, function = key.split(":")
        assert f"def {function}(" in (ROOT / file).read_text(), key


def test_mutants_sample_unmapped_module_says_why(capsys):
    from conformance.cli import main
    assert main(["mutants", "--sample", "2", "--module", "reference_impl.errors"]) == 2
    assert "maps to no ID: input checks" in capsys.readouterr().err


def test_run_sample_update_keeps_the_draw_and_drops_the_gone(tmp_path):
    from conformance.mutation.operator_run import run_sample
    old = [{"id": i, "algorithms": ["MATH-06"], "status": "survived", "seconds": 1.0}
           for i in ("kept", "gone")]
    (tmp_path / RESULTS).write_text(json.dumps(
        {"schema": 1, "sample": 30, "seed": 1, "module": None, "population": 100,
         "duration_s": 50.0, "mutants": old}))
    result = run_sample([], tmp_path, sample=1, seed=9, population=1, update=True,
                        current={"kept"}, progress=lambda line: None)
    assert [r["id"] for r in result["mutants"]] == ["kept"] and result["dropped"] == ["gone"]
    assert (result["seed"], result["population"], result["duration_s"]) == (1, 100, 50.0)
    shown = operator_report.read(tmp_path)
    assert shown is not None and shown["summary"]["all"]["total"] == 1
