"""The mutant catalogue, and the planted bugs that the case contract must catch.

The full mutation run (``conformance mutants``) takes tens of minutes and is kept apart from the
test command, and so are the issue's planted bugs below (``pytest -m mutation``: about 8
project copies run against every oracle). Here every mutant is checked to still apply and the
catalogue to cover every algorithm ID that has a case; the bugs named in the case-contract issue
must be killed by a case of the ID they break, against every oracle that judges that ID.
"""
from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from conformance.mutation.mutants import ROOT, Mutant, apply, catalogue, score
from conformance.pytest_plugin import available_oracle
from conformance.registry import all_cases

# Under pytest-xdist the module's tests share one worker, so that its fixture
# (the mutants' runs) is made once per test run.
pytestmark = pytest.mark.xdist_group(__name__)

MUTANTS = {m.id: m for m in catalogue()}


@pytest.mark.parametrize("mutant", list(MUTANTS.values()), ids=list(MUTANTS))
def test_apply_changes_exactly_one_place(mutant, tmp_path):
    copy = apply(mutant, into=tmp_path / "copy")
    original = (ROOT / mutant.file).read_text()
    mutated = (copy / mutant.file).read_text()
    assert mutated != original and mutated == original.replace(mutant.find, mutant.replace)


def test_catalogue_has_two_mutants_for_every_algorithm_with_a_case():
    with_cases = {c.algorithm for c in all_cases()}
    counts = {algorithm: 0 for algorithm in with_cases}
    for mutant in MUTANTS.values():
        if mutant.algorithm in counts and not mutant.equivalent:
            counts[mutant.algorithm] += 1
    assert {a: n for a, n in counts.items() if n < 2} == {}


def test_catalogue_reads_toml_tables(tmp_path):
    (tmp_path / "f.toml").write_text("[[mutant]]\nid = 'X-01-a'\nalgorithm = 'X-01'\n"
                                     "file = 'a.py'\nfind = 'a'\nreplace = 'b'\n"
                                     "description = 'd'\n")
    assert catalogue(tmp_path) == [Mutant("X-01-a", "X-01", "a.py", "a", "b", "d")]


@pytest.mark.parametrize("table, named", [
    ("id = 'X-01-a'\nalgorithm = 'X-01'\nfile = 'a.py'\nfind = 'a'\nreplace = 'b'\n", "missing"),
    ("id = 'X-01-a'\nalgorithm = 'X-01'\nfile = 'a.py'\nfind = 'a'\nreplace = 'b'\n"
     "description = 'd'\nwhy = 'e'\n", "unknown ['why']"),
    ("id = 'X-01-a'\nalgorithm = 'X-01'\nfile = 'a.py'\nfind = 1\nreplace = 'b'\n"
     "description = 'd'\n", "must be strings"),
])
def test_catalogue_refuses_malformed_table(tmp_path, table, named):
    (tmp_path / "f.toml").write_text("[[mutant]]\n" + table)
    with pytest.raises(ValueError, match=r"f\.toml: mutant 'X-01-a'") as refused:
        catalogue(tmp_path)
    assert named in str(refused.value)


def test_score_tallies_killed_and_equivalent():
    records = [{"algorithm": "HSR-01", "status": "killed", "equivalent": ""},
               {"algorithm": "HSR-01", "status": "survived", "equivalent": ""},
               {"algorithm": "HSR-07", "status": "survived", "equivalent": "changes nothing"}]
    tally = score(records)
    assert tally["all"] == {"killed": 1, "total": 2, "equivalent": 1, "score": 0.5}
    assert tally["families"]["HSR"]["total"] == 2


# The planted bugs of the case-contract issue, each with the algorithm whose cases must kill it.
ISSUE_MUTANTS = [("HSR-01-culling-disabled", "HSR-01"), ("HSR-01-culling-inverted", "HSR-01"),
                 ("VIEW-02-look-at-roll", "VIEW-02"), ("SCENE-01-parent-child-order", "SCENE-01"),
                 ("SCENE-01-parent-child-order", "SCENE-02"),
                 ("SCENE-01-parent-child-order", "SCENE-03"),
                 ("LIGHT-03-ambient-without-intensity", "LIGHT-03"),
                 ("SHADE-02-vertex-colours-halved", "SHADE-02")]
JUDGES = sorted({(mutant, algorithm, c.oracle) for mutant, algorithm in ISSUE_MUTANTS
                 for c in all_cases() if c.algorithm == algorithm})


@pytest.fixture(scope="module")
def issue_runs(tmp_path_factory):
    """Each planted bug's cases of the algorithm it breaks, run once for every oracle (one
    subprocess a (mutant, algorithm) pair), memoised: ``runs(mutant, algorithm) -> records``."""
    done = {}

    def runs(mutant_id, algorithm):
        if (mutant_id, algorithm) not in done:
            folder = tmp_path_factory.mktemp(f"{mutant_id}-{algorithm}")
            copy = apply(MUTANTS[mutant_id], into=folder / "copy")
            out = folder / "out"
            completed = subprocess.run(
                [sys.executable, "-m", "conformance.cli", "run", "--algorithm", algorithm,
                 "--out", str(out), "--quiet", "--no-report"],
                cwd=copy, env={"PYTHONPATH": str(copy), "MESA_SHADER_CACHE_DISABLE": "true",
                               "PATH": "/usr/bin:/bin", "HOME": str(folder)},
                capture_output=True, text=True, timeout=900)
            records = json.loads((out / "results.json").read_text())["cases"]
            shutil.rmtree(copy, ignore_errors=True)
            done[(mutant_id, algorithm)] = (records, completed.stderr[-500:])
        return done[(mutant_id, algorithm)]
    return runs


@pytest.mark.mutation
@pytest.mark.parametrize("mutant_id, algorithm, oracle", JUDGES,
                         ids=[f"{m}-by-{a}-{o}" for m, a, o in JUDGES])
def test_issue_mutant_killed_by_each_oracle(mutant_id, algorithm, oracle, issue_runs):
    available_oracle(oracle)
    records, stderr = issue_runs(mutant_id, algorithm)
    mine = [c for c in records if c["oracle"] == oracle]
    failing = [c["key"] for c in mine if c["status"] in ("fail", "crash", "timeout")]
    assert failing, (f"{mutant_id} survives every {algorithm} case against {oracle}: "
                     f"{[(c['key'], c['status']) for c in mine]} {stderr}")


def test_changed_files_names_what_differs_from_the_commit(tmp_path):
    from conformance.mutation.mutants import changed_files

    def git(*arguments):
        subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *arguments],
                       cwd=tmp_path, check=True, capture_output=True)
    (tmp_path / "reference_impl").mkdir()
    for name in ("kept.py", "edited.py"):
        (tmp_path / "reference_impl" / name).write_text("x = 1\n")
    (tmp_path / "README.md").write_text("a\n")
    git("init", "-q")
    git("add", ".")
    git("commit", "-q", "-m", "start")
    (tmp_path / "reference_impl" / "edited.py").write_text("x = 2\n")   # not committed
    (tmp_path / "README.md").write_text("b\n")                          # outside reference_impl
    assert changed_files("HEAD", root=tmp_path) == {"reference_impl/edited.py"}
    with pytest.raises(ValueError, match="--changed-since nowhere: fatal"):
        changed_files("nowhere", root=tmp_path)
