"""``conformance bisect``: a throw-away clone with a regression planted three commits back."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from conformance.mutation.bisect import speed_step
from tests.conftest import SHARES_CLI_SERVER

ROOT = Path(__file__).resolve().parents[2]
KEY = "line-01-exact-line-equation-x-against-definition"
PLANTED = "reference_impl/raster/line_equation.py"
CORRECT = "yy = _rounded_ordinate(y1, dy * offset, dx, rounding)"
WRONG = "yy = _rounded_ordinate(y1, dy * offset + 1, dx, rounding)"     # off by 1/dx


def _commit(repo: Path, message: str, environment: dict) -> str:
    subprocess.run(["git", "commit", "--quiet", "-am", message], cwd=repo, env=environment,
                   check=True)
    return subprocess.run(["git", "rev-parse", "HEAD"], cwd=repo, capture_output=True,
                          text=True, check=True).stdout.strip()


def test_bisect_names_the_commit_that_planted_a_regression(tmp_path):
    repo = tmp_path / "repo"
    # (depth 1: the checkout's own history may be shallow; the commits made here are enough)
    subprocess.run(["git", "clone", "--quiet", "--depth", "1", f"file://{ROOT}", str(repo)],
                   check=True)
    environment = {**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.org",
                   "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@example.org",
                   "TMPDIR": str(tmp_path), "PYTHONPATH": str(repo)}
    readme = repo / "README.md"
    source = repo / PLANTED
    assert CORRECT in source.read_text()
    source.write_text(source.read_text().replace(CORRECT, WRONG))
    planted = _commit(repo, "A harmless-looking change of the first line", environment)
    for n in range(3):
        readme.write_text(readme.read_text() + f"\n<!-- {n} -->\n")
        _commit(repo, f"Documentation {n}", environment)
    done = subprocess.run([sys.executable, "-m", "conformance.cli", "bisect", KEY,
                           "--good", "HEAD~4", "--bad", "HEAD"], cwd=repo, env=environment,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert f"first changed commit: {planted} A harmless-looking change of the first line" in lines
    assert any(line.startswith("  before (") and ": pass: " in line for line in lines)
    assert any(line.startswith("  at it: fail: first_version.pixels_differing = ")
               for line in lines)
    # four probes (the good and bad ends, then two halvings), each a worktree removed after
    assert sum(bool(re.match(r"[0-9a-f]{10} (pass|fail) ", line)) for line in lines) == 4
    worktrees = subprocess.run(["git", "worktree", "list"], cwd=repo, capture_output=True,
                               text=True).stdout.splitlines()
    assert len(worktrees) == 1


@SHARES_CLI_SERVER
def test_bisect_refuses_ends_that_agree(tmp_path, cli_server):
    done = cli_server.run(["bisect", KEY, "--good", "HEAD", "--bad", "HEAD"])
    assert done.returncode == 2
    assert done.stderr == "conformance: error: bisect: HEAD and HEAD are the same commit\n"


def test_speed_step_needs_both_significance_and_effect():
    before = (1.0, 1.02, 0.98, 1.01, 0.99, 1.03, 0.97)
    assert speed_step(before, tuple(2 * x for x in before), 1.5)[0]
    assert not speed_step(before, tuple(1.2 * x for x in before), 1.5)[0]    # too small
    assert not speed_step(before, (0.5, 3.0, 1.0, 2.5, 0.7), 1.5)[0]         # not significant
