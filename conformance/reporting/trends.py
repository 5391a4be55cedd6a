"""Regressions over time: speed steps located to a commit, accuracy that got worse; and the
report's charts of them (each case's value over the runs, each benchmark over the commits,
drawn by ``conformance.reporting.charts``).

Speed is judged as asv judges it, on a noisy shared machine:

- **on the ratio reference / oracle** of each benchmark group, not on seconds. Both sides run in
  the same pytest session, so a machine that is slower today slows both; each reference round is
  divided by the median of the oracle's rounds of the same run (pairing round *i* with round *i*
  would mean nothing: the two sides do not run at the same moment);
- **per commit**: the rounds of every run at one commit are pooled (asv pools its samples too);
- **a step** is located as asv locates it: a piecewise-constant fit of the per-commit medians
  with an L1 cost and a penalty a piece (solved exactly), whose every boundary is kept only when
  - the **two-sample Mann-Whitney U test** (:func:`mann_whitney_u`) on the pooled rounds of the
    piece before against the piece after gives a two-sided p below :data:`ALPHA`, and
  - the **effect** (median after / median before) is at least :data:`MIN_EFFECT` or at most its
    inverse: on rounds of 15, the U test calls a 3 % shift significant, which on a shared machine
    is only the load of the neighbours changing between two runs (measured below).

The step is reported at the first commit of the segment after: the commit where it started.
The oracles' own speed is tracked the same way, on their seconds, with each commit labelled
by the oracle's version (a renderer that gets slower across its versions is news too).

Accuracy: a case regresses when its status gets worse between two runs (pass or
known-divergence, then quality-warning, then fail / crash / timeout; skipped and not-supported
say nothing about accuracy and are left out). When today's criterion, applied to the previous
value, passes it, the value itself worsened past the criterion (and the report says so); when it
does not, the criterion changed.
"""
from __future__ import annotations

import json
import math
import os
import pathlib
import sqlite3
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from markupsafe import Markup

from conformance.judging.statuses import (
    CRASH,
    FAIL,
    KNOWN_DIVERGENCE,
    PASS,
    QUALITY_WARNING,
    TIMEOUT,
)
from conformance.reporting.charts import chart_svg, sparkline_svg
from conformance.reporting.templating import generated, macro

# Two-sided significance of the U test. One benchmark group gives a handful of candidate splits a
# run; 0.01 keeps the test's own false alarms to about one in a hundred splits, and the effect
# threshold below does the rest of the work on this machine.
ALPHA = 0.01
# Minimum effect: the reference/oracle ratio must move by at least this factor. Measured with
# scripts/false_alarms.py on this 2-core machine shared with 5 other jobs (load average 8 to 9):
# over 10 unchanged runs of a cheap benchmark pair (15 rounds a side, the reference's rounds
# then the oracle's, as pytest-benchmark runs them) the per-run median ratio spread by a factor
# of 1.65, and two consecutive unchanged runs differed by up to 1.56 (a burst of load during one
# side's block, which the ratio cannot cancel). With 1.1 or 1.25, 2 false alarms in 9
# decisions; with 1.5, 0 in 9; a planted slowdown (x2.95 on the ratio) is caught at its commit.
# A quiet CI machine can lower it (--min-effect): asv's default is 1.1.
MIN_EFFECT = 1.5
# Exact U distribution below this many arrangements' cells (m * n); the normal approximation
# with tie correction above (it is within 0.005 of the exact p from m = n = 8 on).
EXACT_CELLS = 400

# Accuracy: how bad a judged status is (skipped and not-supported are not judgements).
RANK = {PASS: 0, KNOWN_DIVERGENCE: 0, QUALITY_WARNING: 1, FAIL: 2, CRASH: 2, TIMEOUT: 2}


# ----------------------------------------------------------------------------- the U test

def mann_whitney_u(before, after) -> tuple[float, float]:
    """Mann-Whitney U of ``after`` against ``before`` and the one-sided p that after is larger.

    U counts the pairs (x in before, y in after) with y > x, a tie counting one half. p is the
    probability, with both samples from one distribution, of a U at least this large:
    ``scipy.stats.mannwhitneyu``, exact (counting orderings) for small samples without ties,
    else the normal approximation with the tie and continuity corrections.

    Parameters
    ----------
    before, after : array_like
        The two samples (one benchmark's rounds at two commits).

    Returns
    -------
    (float, float)
        U and the one-sided p-value.

    >>> mann_whitney_u([1, 2, 3], [4, 5, 6])
    (9.0, 0.05)
    >>> mann_whitney_u([4, 5, 6], [1, 2, 3])
    (0.0, 1.0)
    """
    from scipy.stats import mannwhitneyu
    x, y = np.asarray(before, float), np.asarray(after, float)
    m, n = len(x), len(y)
    if m == 0 or n == 0:
        return 0.0, 1.0
    ties = len(np.unique(np.concatenate([x, y]))) < m + n
    exact = not ties and m * n <= EXACT_CELLS
    result = mannwhitneyu(y, x, alternative="greater",
                          method="exact" if exact else "asymptotic")
    p = float(result.pvalue)
    return float(result.statistic), (1.0 if math.isnan(p) else p)


# ----------------------------------------------------------------------------- steps

@dataclass
class Point:
    """One commit of a series: its pooled samples and what labels it."""
    commit: str
    date: str
    samples: list[float]
    label: str = ""              # the oracle's version, for an oracle's own speed

    @property
    def median(self) -> float:
        return float(np.median(self.samples))


@dataclass
class Step:
    """A change of level in a series, starting at ``commit`` (the first point after it)."""
    index: int
    commit: str
    before: float                # median of the segment before
    after: float                 # median of the segment after
    p: float
    regression: bool = field(init=False)

    def __post_init__(self):
        self.regression = self.after > self.before

    @property
    def factor(self) -> float:
        return self.after / self.before


def _segments(medians: list[float], penalty: float) -> list[int]:
    """Boundaries of the piecewise-constant fit of ``medians`` minimising the L1 deviation of each
    piece from its median plus ``penalty`` a piece (asv's step detection solves the same
    problem); exact, by dynamic programming over the last piece's start."""
    n = len(medians)
    best, start = [0.0] + [math.inf] * n, [0] * (n + 1)
    for end in range(1, n + 1):
        for begin in range(end):
            piece = np.asarray(medians[begin:end])
            cost = best[begin] + float(np.abs(piece - np.median(piece)).sum()) + penalty
            if cost < best[end]:
                best[end], start[end] = cost, begin
    boundaries, end = [], n
    while end > 0:
        end = start[end]
        if end > 0:
            boundaries.append(end)
    return sorted(boundaries)


def _test_boundary(points: list[Point], lo: int, j: int, hi: int) -> tuple[float, float, float]:
    """Pooled medians before and after ``j`` (within lo..hi) and the two-sided U-test p."""
    before = np.concatenate([p.samples for p in points[lo:j]])
    after = np.concatenate([p.samples for p in points[j:hi]])
    p = min(1.0, 2 * min(mann_whitney_u(before, after)[1], mann_whitney_u(after, before)[1]))
    return float(np.median(before)), float(np.median(after)), p


def detect_steps(points: list[Point], alpha: float = ALPHA,
                 min_effect: float = MIN_EFFECT) -> list[Step]:
    """The steps of a series, located at the commit where each starts.

    Candidate steps come from the L1 piecewise-constant fit of the log per-commit medians, with
    a penalty a piece of half the log of the minimum effect (a candidate needs to be no more
    than half as large as a real step: the tests below decide). Each boundary is then tested
    between its neighbouring pieces (U test below ``alpha``, effect at least ``min_effect``);
    the weakest failing one is merged away and the rest tested again until all pass.

    >>> rng = np.random.default_rng(0)
    >>> points = [Point(c, "", list(rng.normal(level, 0.02, 15)))
    ...           for c, level in [("a", 1.0), ("b", 1.0), ("c", 2.0), ("d", 2.0)]]
    >>> [(s.commit, s.regression) for s in detect_steps(points)]
    [('c', True)]
    >>> detect_steps(points[:2])
    []
    """
    medians = [math.log(p.median) if p.median > 0 else 0.0 for p in points]
    boundaries = _segments(medians, 0.5 * math.log(min_effect)) if len(points) > 1 else []
    while True:
        edges = [0, *boundaries, len(points)]
        tested = []
        for k, j in enumerate(boundaries, start=1):
            before, after, p = _test_boundary(points, edges[k - 1], j, edges[k + 1])
            factor = after / before if before > 0 else 1.0
            tested.append((p < alpha and max(factor, 1 / factor) >= min_effect,
                           abs(math.log(factor)) if factor > 0 else 0.0, j, before, after, p))
        failing = [t for t in tested if not t[0]]
        if not failing:
            return [Step(j, points[j].commit, before, after, p)
                    for _, _, j, before, after, p in tested]
        boundaries.remove(min(failing, key=lambda t: t[1])[2])


# ----------------------------------------------------------------------------- series

def _machine_filter(machine: str | None) -> tuple[str, tuple]:
    return ("AND r.hostname = ?", (machine,)) if machine else ("", ())


def _order_points(rows) -> list[Point]:
    """Pool rows (commit, date, samples, label) per commit, in order of first appearance."""
    points: dict[str, Point] = {}
    for commit, date, samples, label in rows:
        point = points.setdefault(commit, Point(commit, date, [], label))
        point.samples.extend(samples)
        point.label = label or point.label
    return list(points.values())


def _rounds(connection: sqlite3.Connection, benchmark_id: int) -> list[float]:
    return [s for (s,) in connection.execute(
        "SELECT seconds FROM benchmark_rounds WHERE benchmark_id = ? ORDER BY round",
        (benchmark_id,))]


def benchmark_series(connection: sqlite3.Connection, machine: str | None = None,
                     since: str | None = None) -> dict[tuple[str, str], dict[str, list[Point]]]:
    """Per (group, oracle): the series ``ratio``, ``reference`` (s) and ``oracle`` (s, labelled
    with the oracle's version), one point a commit, in run order."""
    where, args = _machine_filter(machine)
    runs = connection.execute(
        f"SELECT r.id, r.commit_id, r.date FROM runs r WHERE r.kind = 'benchmark' "
        f"AND r.complete = 1 AND r.date >= ? {where} ORDER BY r.date, r.id",
        (since_date(connection, since), *args)).fetchall()
    rows: dict[tuple[str, str], dict[str, list]] = {}
    for run_id, commit, date in runs:
        benches = connection.execute(
            "SELECT id, group_name, side, version FROM benchmarks WHERE run_id = ?",
            (run_id,)).fetchall()
        reference = {g: bid for bid, g, side, _ in benches if side == "reference"}
        for bid, group, side, version in benches:
            if not side or not side.startswith("oracle:") or group not in reference:
                continue
            oracle_rounds, reference_rounds = _rounds(connection, bid), _rounds(
                connection, reference[group])
            if not oracle_rounds or not reference_rounds:
                continue
            yardstick = float(np.median(oracle_rounds))
            series = rows.setdefault((group, side.split(":", 1)[1]),
                                     {"ratio": [], "reference": [], "oracle": []})
            series["ratio"].append((commit, date, [r / yardstick for r in reference_rounds], ""))
            series["reference"].append((commit, date, reference_rounds, ""))
            series["oracle"].append((commit, date, oracle_rounds, version or ""))
    return {key: {name: _order_points(values) for name, values in series.items()}
            for key, series in sorted(rows.items())}


def since_date(connection: sqlite3.Connection, since: str | None) -> str:
    """The date of the first recorded run (of any kind) at a commit starting with ``since``."""
    if not since:
        return ""
    row = connection.execute("SELECT min(date) FROM runs WHERE commit_id LIKE ? || '%'",
                             (since,)).fetchone()
    if row[0] is None:
        raise LookupError(f"no recorded run at a commit starting with {since!r}")
    return row[0]


def timed_rounds(function: Callable[[], object], rounds: int) -> list[float]:
    """Seconds of each of ``rounds`` calls of ``function``, after one warm-up call (as
    pytest-benchmark times its rounds): rounds as :func:`speed_regressions` judges them.

    >>> len(timed_rounds(lambda: None, 3))
    3
    """
    function()
    seconds = []
    for _ in range(rounds):
        started = time.perf_counter()
        function()
        seconds.append(time.perf_counter() - started)
    return seconds


def speed_regressions(connection: sqlite3.Connection, machine: str | None = None,
                      alpha: float = ALPHA, min_effect: float = MIN_EFFECT) -> list[dict]:
    """Ratio steps that are regressions starting at the latest benchmarked commit.

    A step further back was news at its own commit (its run failed then); the latest level is
    what ``--fail-on-regression`` judges, so one slowdown fails one build, not every later one.
    """
    found = []
    for (group, oracle), series in benchmark_series(connection, machine).items():
        points = series["ratio"]
        for step in detect_steps(points, alpha, min_effect):
            if step.regression and step.index == len(points) - 1:
                found.append({"group": group, "oracle": oracle, "commit": step.commit,
                              "before": step.before, "after": step.after, "factor": step.factor,
                              "p": step.p})
    return found


# ----------------------------------------------------------------------------- accuracy

def _rejudge(criterion_json: str | None, value) -> str | None:
    """The status today's criterion gives to ``value`` (None when it cannot be rebuilt, as a
    predicted divergence, whose band the measurement gave)."""
    from conformance.judging import criteria
    if not criterion_json or value is None:
        return None
    data = json.loads(criterion_json)
    kinds: dict[str, Callable[[dict], criteria.ValueCriterion]] = {
        "at_most": lambda d: criteria.AtMost(d["bound"], d.get("loose")),
        "at_least": lambda d: criteria.AtLeast(d["bound"], d.get("loose")),
        "within": lambda d: criteria.Within(d["low"], d["high"]),
        "exact": lambda d: criteria.Exact(d["expected"]),
        "known_divergence": lambda d: criteria.KnownDivergence(d["low"], d["high"],
                                                                d.get("reason", ""))}
    build = kinds.get(data.get("kind"))
    return build(data).judge(value)[0] if build else None


def accuracy_regressions(connection: sqlite3.Connection, current: int | None = None,
                         previous: int | None = None) -> list[dict]:
    """Cases whose status got worse from run ``previous`` to run ``current`` (the latest two).

    >>> from conformance.recording.store import open_store, record_results
    >>> c = open_store(":memory:")
    >>> crit = {"kind": "at_most", "bound": 1.0, "loose": None, "text": "<= 1"}
    >>> for date, value, status in [("1", 0.5, "pass"), ("2", 2.0, "fail")]:
    ...     _ = record_results(c, {"run": {"commit": date, "date": date}, "cases": [
    ...         {"key": "k", "status": status, "value": value, "criterion": crit}]})
    >>> [(r["key"], r["why"]) for r in accuracy_regressions(c)]
    [('k', 'value worsened past its criterion')]
    """
    if current is None or previous is None:
        from conformance.recording.changes import latest_runs
        latest = latest_runs(connection)
        if len(latest) < 2:
            return []
        current, previous = latest
    rows = connection.execute(
        "SELECT n.key, p.status, n.status, p.value, n.value, n.criterion FROM case_results n "
        "JOIN case_results p ON p.key = n.key AND p.run_id = ? WHERE n.run_id = ? "
        "ORDER BY n.key", (previous, current)).fetchall()
    found = []
    for key, before, after, old, new, criterion in rows:
        if before in RANK and after in RANK and RANK[after] > RANK[before]:
            rejudged = _rejudge(criterion, old)
            why = ("value worsened past its criterion" if rejudged in (PASS, KNOWN_DIVERGENCE)
                   else "newly fails" if rejudged is None else "the criterion changed")
            found.append({"key": key, "before": before, "after": after, "old_value": old,
                          "new_value": new, "why": why})
    return found


def case_series(connection: sqlite3.Connection, key: str, since: str | None = None) -> list:
    """``(commit, date, status, value)`` of one case in every complete run, oldest first."""
    return connection.execute(
        "SELECT r.commit_id, r.date, c.status, c.value FROM case_results c "
        "JOIN runs r ON r.id = c.run_id WHERE c.key = ? AND r.complete = 1 AND r.date >= ? "
        "ORDER BY r.date, r.id", (key, since_date(connection, since))).fetchall()


# ----------------------------------------------------------------------------- printing

def format_history(connection: sqlite3.Connection, case: str | None = None,
                   since: str | None = None, machine: str | None = None,
                   min_effect: float = MIN_EFFECT) -> str:
    """The text ``conformance history`` prints: benchmark trends, then case trends."""
    lines = []
    since_date(connection, since)           # an unknown commit is an error, not an empty list
    if case is None:
        for (group, oracle), series in benchmark_series(connection, machine, since).items():
            points = series["ratio"]
            steps = {s.index: s for s in detect_steps(points, min_effect=min_effect)}
            lines.append(f"benchmark {group} vs {oracle}: ratio reference/oracle by commit")
            for index, point in enumerate(points):
                oracle_point = series["oracle"][index]
                mark = ""
                if index in steps:
                    s = steps[index]
                    mark = (f"  <- {'REGRESSION' if s.regression else 'improvement'} x"
                            f"{s.factor:.2f} (p = {s.p:.2g})")
                lines.append(f"  {point.commit[:10]:<10} {point.date[:19]:<19} ratio "
                             f"{point.median:8.3f}  oracle {oracle_point.median * 1e3:9.2f} ms"
                             f"{' ' + oracle_point.label if oracle_point.label else ''}{mark}")
            for s in detect_steps(series["oracle"], min_effect=min_effect):
                lines.append(f"  oracle {oracle} itself x{s.factor:.2f} from {s.commit[:10]}"
                             f" ({series['oracle'][s.index].label or 'same version'})")
    keys = ([case] if case else [k for (k,) in connection.execute(
        "SELECT DISTINCT key FROM case_results ORDER BY key")])
    for key in keys:
        rows = case_series(connection, key, since)
        if not rows:
            continue
        statuses = [row[2] for row in rows]
        values = [row[3] for row in rows]
        changed = len(set(statuses)) > 1 or len({v for v in values if v is not None}) > 1
        if case is None and not changed:
            continue
        lines.append(f"case {key}: " + ", ".join(
            f"{commit[:7]} {status}" + ("" if value is None else f" {value:.4g}")
            for commit, _, status, value in rows))
    if case and not lines:
        lines.append(f"case {case}: no recorded result")
    return "\n".join(lines) or "no change recorded (fewer than two runs, or nothing moved)"


# ----------------------------------------------------------------------------- the report's charts

def case_trends(out_dir: pathlib.Path) -> dict[str, str]:
    """Per case key, the sparkline of its value over the complete runs in the store (only
    for cases with two runs or more); {} when there is no store."""
    path = pathlib.Path(out_dir) / "history.sqlite"
    if not os.path.lexists(path):
        return {}
    from conformance.recording.store import open_folder_store
    connection = open_folder_store(out_dir)
    try:
        rows = connection.execute(
            "SELECT c.key, r.commit_id, r.date, c.status, c.value FROM case_results c "
            "JOIN runs r ON r.id = c.run_id WHERE r.complete = 1 ORDER BY r.date, r.id"
        ).fetchall()
    finally:
        connection.close()
    by_key: dict[str, list] = {}
    for key, commit, date, status, value in rows:
        by_key.setdefault(key, []).append((commit, date, status, value))
    return {key: sparkline_svg([v for *_, v in runs], [s for _, _, s, _ in runs],
                               [f"{c[:7]} {d[:19]}" for c, d, _, _ in runs])
            for key, runs in by_key.items() if len(runs) > 1}


def benchmark_charts(out_dir: pathlib.Path, benchmarks_dir: pathlib.Path | None = None) -> Markup:
    """The HTML of the benchmark section: per group and oracle, a chart of the reference's and
    the oracle's median time and one of the ratio, across commits, steps marked (the macro
    ``benchmarks`` of ``templates/benchmark_macros.html``); empty without a store.

    >>> benchmark_charts(pathlib.Path("/nonexistent"))
    Markup('')
    """
    path = pathlib.Path(out_dir) / "history.sqlite"
    if not os.path.lexists(path):
        return Markup()
    from conformance.recording.store import open_folder_store
    connection = open_folder_store(out_dir)
    try:
        all_series = benchmark_series(connection)
    finally:
        connection.close()
    blocks = []
    for (group, oracle), series in all_series.items():
        ratio = series["ratio"]
        commits = [p.commit for p in ratio]
        found = detect_steps(ratio)
        steps = {s.index: s.regression for s in found}
        blocks.append({
            "group": group, "oracle": oracle,
            "time_chart": generated(chart_svg(
                "median time per commit (ms)", commits,
                {"reference": [p.median * 1e3 for p in series["reference"]],
                 oracle: [p.median * 1e3 for p in series["oracle"]]}, steps)),
            "ratio_chart": generated(chart_svg("ratio reference / oracle (median)", commits,
                                               {"ratio": [p.median for p in ratio]}, steps)),
            "versions": sorted({p.label for p in series["oracle"] if p.label}),
            "steps": found})
    return macro("benchmark_macros.html", "benchmarks")(blocks)
