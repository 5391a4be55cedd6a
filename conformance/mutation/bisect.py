"""``conformance bisect``: the first commit between a good one and a bad one where a case's
status changes, or where the reference's render time against an oracle's steps.

Each commit probed is checked out into a git worktree of its own (in a temporary folder, removed
after) and run with this interpreter, so that every commit sees the same installed packages and
only the project's code differs; the oracle cache is shared (its keys hold each adapter's source
and versions, so an answer is never reused across a change of the oracle). A probe is:

- for a case (``KEY``): the commit's ``conformance run --algorithm ID --oracle NAME
  --no-report``, and the status and value of the record ``KEY`` in its results (``absent``
  where the commit has no such case);
- for a speed step (``--scene NAME``): ``ROUNDS`` interleaved renders of the scene by the
  reference and by the oracle in one process of the commit, the reference/oracle ratio of each
  round (after one unmeasured round of each: imports, shader compilation).

The search is git bisect's: the good and the bad commit are probed first and must differ (a
case's status; for speed a step by ``conformance.reporting.trends``' rule: Mann-Whitney's U at ALPHA
and a factor of at least MIN_EFFECT between their ratios); then each probe halves the commits
between, a commit counting as good where its status is the good one's (for speed, where its median
ratio is nearer the good one's than the bad one's, on a log scale). It assumes one change, as git
bisect does: with several, it names one of them.
"""
from __future__ import annotations

import contextlib
import json
import math
import os
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from statistics import median

ROUNDS = 7              # speed rounds a commit: the U test's exact p for 7 against 7 reaches 3e-4

# The speed probe, run by the commit's own interpreter in its worktree; prints the ratios.
_SPEED_PROBE = """
import json, sys, time
from conformance import scenes
from oracles import get_oracle
from reference_impl.pipeline import render
scene, oracle = scenes.scene(sys.argv[1]), get_oracle(sys.argv[2])
ok, why = oracle.available()
if not ok:
    sys.exit(f"{sys.argv[2]} is not available: {why}")
ratios = []
for round in range(int(sys.argv[3]) + 1):
    started = time.perf_counter()
    render(scene)
    reference = time.perf_counter() - started
    started = time.perf_counter()
    oracle.render(scene)
    if round:
        ratios.append(reference / (time.perf_counter() - started))
print(json.dumps(ratios))
"""


@dataclass(frozen=True)
class Probe:
    """What one commit gave: ``verdict`` (a status, or for speed the median ratio as text),
    ``evidence`` (one line), and for speed the ``rounds``."""
    commit: str
    subject: str
    verdict: str
    evidence: str
    rounds: tuple[float, ...] = ()


def _git(root: Path, *args: str) -> str:
    done = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True)
    if done.returncode != 0:
        raise ValueError(f"git {' '.join(args)}: {done.stderr.strip() or done.returncode}")
    return done.stdout.strip()


def commits_between(root: Path, good: str, bad: str) -> tuple[str, list[str]]:
    """The good commit's hash, and the commits after it up to ``bad`` (included), oldest
    first, along the first parents: those the search may name.

    >>> commits_between(Path(__file__).resolve().parents[2], "HEAD", "HEAD")
    Traceback (most recent call last):
    ...
    ValueError: HEAD and HEAD are the same commit
    """
    good_hash, bad_hash = (_git(root, "rev-parse", "--verify", f"{rev}^{{commit}}")
                           for rev in (good, bad))
    if subprocess.run(["git", "merge-base", "--is-ancestor", good_hash, bad_hash],
                      cwd=root).returncode != 0:
        raise ValueError(f"{good} is not an ancestor of {bad}: nothing to bisect between them")
    listed = _git(root, "rev-list", "--first-parent", "--reverse", f"{good_hash}..{bad_hash}")
    after = listed.split()
    if not after:
        raise ValueError(f"{good} and {bad} are the same commit")
    return good_hash, after


@contextlib.contextmanager
def checked_out(root: Path, commit: str) -> Iterator[Path]:
    """A worktree of ``commit`` (detached, in a temporary folder), removed afterwards."""
    with tempfile.TemporaryDirectory(prefix="bisect-") as folder:
        tree = Path(folder) / "tree"
        _git(root, "worktree", "add", "--detach", "--quiet", str(tree), commit)
        try:
            yield tree
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=root,
                           capture_output=True)


def _environment(tree: Path) -> dict[str, str]:
    from conformance.running.oracle_cache import ENVIRONMENT, cache_dir
    environment = {**os.environ, "PYTHONPATH": str(tree), "MESA_SHADER_CACHE_DISABLE": "true"}
    cache = cache_dir()
    environment[ENVIRONMENT] = str(cache.resolve()) if cache else "off"
    return environment


def case_probe(key: str, algorithm: str, oracle: str,
               timeout: float = 900.0) -> Callable[[Path], tuple[str, str, tuple]]:
    """A probe of the case ``key``: (status, evidence, ()) at a worktree."""
    def probe(tree: Path) -> tuple[str, str, tuple]:
        out = tree / ".bisect-run"
        command = [sys.executable, "-m", "conformance.cli", "run", "--out", str(out),
                   "--algorithm", algorithm, "--oracle", oracle, "--no-report", "--quiet"]
        try:
            done = subprocess.run(command, cwd=tree, env=_environment(tree), text=True,
                                  capture_output=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return "timeout", f"the run took over {timeout:g} s", ()
        try:
            cases = json.loads((out / "results.json").read_text())["cases"]
        except (OSError, ValueError, KeyError):
            lines = (done.stderr or done.stdout).strip().splitlines()
            return "crash", f"the run wrote no results (exit {done.returncode}: " \
                            f"{lines[-1] if lines else 'no output'})", ()
        record = next((c for c in cases if c.get("key") == key), None)
        if record is None:
            return "absent", f"no case {key} at this commit", ()
        value = record.get("value")
        criterion = (record.get("criterion") or {}).get("text", "")
        evidence = f"{record.get('metric')} = {value} ({criterion})"
        if record.get("reason"):
            evidence += f"; {record['reason']}"
        return record["status"], evidence, ()
    return probe


def speed_probe(scene: str, oracle: str, rounds: int = ROUNDS,
                timeout: float = 900.0) -> Callable[[Path], tuple[str, str, tuple]]:
    """A probe of the reference/oracle render-time ratio on ``scene``: (median as text,
    evidence, the rounds' ratios) at a worktree."""
    def probe(tree: Path) -> tuple[str, str, tuple]:
        command = [sys.executable, "-c", _SPEED_PROBE, scene, oracle, str(rounds)]
        try:
            done = subprocess.run(command, cwd=tree, env=_environment(tree), text=True,
                                  capture_output=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return "timeout", f"the renders took over {timeout:g} s", ()
        if done.returncode != 0:
            lines = done.stderr.strip().splitlines()
            return "crash", lines[-1] if lines else f"exit {done.returncode}", ()
        ratios = tuple(json.loads(done.stdout.strip().splitlines()[-1]))
        middle = median(ratios)
        return f"ratio {middle:.3g}", f"reference/{oracle} render time on {scene}: median " \
                                      f"{middle:.3g} over {len(ratios)} rounds", ratios
    return probe


def speed_step(before: tuple[float, ...], after: tuple[float, ...],
               min_effect: float) -> tuple[bool, float, float]:
    """(whether ``after``'s ratios step from ``before``'s, the factor of the medians, the
    two-sided p of Mann-Whitney's U), by the rule of ``conformance.reporting.trends``.

    >>> speed_step((1.0, 1.1, 0.9, 1.05, 0.95), (3.0, 3.1, 2.9, 3.2, 2.8), 1.5)[0]
    True
    """
    from conformance.reporting.trends import ALPHA, mann_whitney_u
    _, p_slower = mann_whitney_u(before, after)
    _, p_faster = mann_whitney_u(after, before)
    p = min(1.0, 2 * min(p_slower, p_faster))
    factor = median(after) / median(before)
    return (p < ALPHA and max(factor, 1 / factor) >= min_effect), factor, p


def bisect(root: Path, good: str, bad: str, probe: Callable[[Path], tuple[str, str, tuple]],
           speed: bool = False, min_effect: float = 1.5,
           progress: Callable[[str], None] = print) -> tuple[Probe, Probe]:
    """The first commit after ``good`` up to ``bad`` whose probe differs from ``good``'s, and
    the probe of the commit before it: (first changed, last unchanged).

    Raises ValueError where git cannot list the commits or the good and bad probes agree.
    """
    good_hash, after = commits_between(root, good, bad)

    def run(commit: str) -> Probe:
        subject = _git(root, "log", "-1", "--format=%s", commit)
        with checked_out(root, commit) as tree:
            verdict, evidence, rounds = probe(tree)
        found = Probe(commit, subject, verdict, evidence, rounds)
        progress(f"{commit[:10]} {verdict:<16} {subject[:60]}  [{evidence}]")
        return found

    first, last = run(good_hash), run(after[-1])
    if speed:
        stepped, factor, p = speed_step(first.rounds, last.rounds, min_effect) \
            if first.rounds and last.rounds else (False, math.nan, math.nan)
        if not stepped:
            raise ValueError(f"no speed step between {good} and {bad} (factor {factor:.3g}, "
                             f"p = {p:.2g}; a step needs p < 0.01 and a factor of "
                             f"{min_effect:g})")

        def like_good(probe_: Probe) -> bool:
            if not probe_.rounds:
                return False
            here = math.log(median(probe_.rounds))
            return abs(here - math.log(median(first.rounds))) < \
                abs(here - math.log(median(last.rounds)))
    else:
        if first.verdict == last.verdict:
            raise ValueError(f"the case is {first.verdict} at both {good} and {bad}: nothing "
                             f"to bisect")

        def like_good(probe_: Probe) -> bool:
            return probe_.verdict == first.verdict
    probes = {-1: first, len(after) - 1: last}
    lo, hi = -1, len(after) - 1         # lo is like the good commit, hi like the bad one
    while hi - lo > 1:
        mid = (lo + hi) // 2
        probes[mid] = run(after[mid])
        if like_good(probes[mid]):
            lo = mid
        else:
            hi = mid
    return probes[hi], probes[lo]


def describe(changed: Probe, before: Probe, speed: bool, min_effect: float) -> str:
    """The verdict's lines: the commit, its subject and the evidence on both sides."""
    lines = [f"first changed commit: {changed.commit} {changed.subject}",
             f"  before ({before.commit[:10]}): {before.verdict}: {before.evidence}",
             f"  at it: {changed.verdict}: {changed.evidence}"]
    if speed and before.rounds and changed.rounds:
        stepped, factor, p = speed_step(before.rounds, changed.rounds, min_effect)
        lines.append(f"  ratio x{factor:.3g} against its parent, Mann-Whitney p = {p:.2g}"
                     f"{'' if stepped else ' (not a step on its own: a gradual change?)'}")
    return "\n".join(lines)
