"""Regression tracking: the U test, steps located to their commit, accuracy regressions, and
``conformance run --fail-on-regression`` / ``conformance history`` on recorded runs."""
from __future__ import annotations

import json
import time

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from conformance.cli import main
from conformance.recording.store import open_store, record_results
from conformance.recording.store_benchmarks import record_benchmark_rounds
from conformance.reporting.trends import (
    MIN_EFFECT,
    Point,
    accuracy_regressions,
    benchmark_series,
    detect_steps,
    format_history,
    mann_whitney_u,
    speed_regressions,
    timed_rounds,
)
from tests.conformance.test_store import saved_benchmark

GROUP = "g"


def test_mann_whitney_u_separated_samples():
    # 3 against 3, all after above all before: U = 9, one ordering of C(6, 3) = 20.
    assert mann_whitney_u([1, 2, 3], [4, 5, 6]) == (9.0, 0.05)
    assert mann_whitney_u([1, 2, 3], [1, 2, 3])[0] == 4.5


def test_mann_whitney_u_exact_small_untied_else_asymptotic():
    """The method rule: exact without ties up to EXACT_CELLS, else the normal approximation."""
    stats = pytest.importorskip("scipy.stats")
    rng = np.random.default_rng(7)
    for m, n, decimals, method in [(5, 7, None, "exact"), (15, 15, None, "exact"),
                                   (15, 15, 1, "asymptotic"), (30, 40, None, "asymptotic")]:
        x, y = rng.normal(0, 1, m), rng.normal(0.6, 1, n)
        if decimals is not None:
            x, y = np.round(x, decimals), np.round(y, decimals)
        u, p = mann_whitney_u(x, y)
        expected = stats.mannwhitneyu(y, x, alternative="greater", method=method)
        assert u == expected.statistic
        assert p == pytest.approx(expected.pvalue, rel=1e-9, abs=1e-12)


@given(st.lists(st.floats(0, 10), min_size=1, max_size=12),
       st.lists(st.floats(0, 10), min_size=1, max_size=12))
def test_mann_whitney_u_symmetry(before, after):
    # U(after > before) + U(before > after) = m n, ties counted one half each way.
    assert mann_whitney_u(before, after)[0] + mann_whitney_u(after, before)[0] == (
        len(before) * len(after))


def _points(levels, rounds=15, noise=0.03, seed=0):
    rng = np.random.default_rng(seed)
    return [Point(f"c{i}", f"2024-01-{i + 1:02d}", list(level * rng.lognormal(0, noise, rounds)))
            for i, level in enumerate(levels)]


def test_detect_steps_located_at_the_commit_it_started():
    steps = detect_steps(_points([1.0, 1.0, 1.02, 1.6, 1.6, 1.59]))
    assert [(s.commit, s.regression) for s in steps] == [("c3", True)]
    assert steps[0].factor == pytest.approx(1.6, rel=0.05)


def test_detect_steps_two_steps_up_and_down():
    steps = detect_steps(_points([1.0, 1.0, 2.0, 2.0, 1.0, 1.0]))
    assert [(s.commit, s.regression) for s in steps] == [("c2", True), ("c4", False)]


def test_detect_steps_below_min_effect_ignored():
    # A 10 % shift on rounds of 15 is highly significant, but below the minimum effect.
    steps = detect_steps(_points([1.0, 1.1], noise=0.01))
    assert steps == []
    assert detect_steps(_points([1.0, 1.1], noise=0.01), min_effect=1.05)[0].commit == "c1"


def test_detect_steps_unchanged_runs_flag_nothing():
    for seed in range(20):
        assert detect_steps(_points([1.0] * 10, noise=0.08, seed=seed)) == []


def _record(connection, commit, date, reference, oracle):
    record_benchmark_rounds(connection, {"commit": commit, "date": date,
                                         "machine": {"hostname": "m"}},
                            {(GROUP, "reference"): reference, (GROUP, "oracle:numpy"): oracle})


def test_speed_regressions_real_sleep_flagged_at_its_commit(tmp_path):
    # Real rounds: the "reference" sorts like the oracle, then at commit b sleeps 150 ms more than
    # the sort's few milliseconds: a factor of several, far above MIN_EFFECT, and above the noise
    # of a loaded machine too (with 20 ms, two suites run at once on 2 cores hid the step).
    data = np.random.default_rng(0).random(200_000)
    connection = open_store(tmp_path / "h.sqlite")
    for commit, date, extra in [("a", "1", 0.0), ("b", "2", 0.15)]:
        def reference():        # timed within this iteration, so extra is the current one
            np.sort(data)
            time.sleep(extra)   # noqa: B023
        _record(connection, commit, date, timed_rounds(reference, 7),
                timed_rounds(lambda: np.sort(data), 7))
    found = speed_regressions(connection)
    assert [(r["group"], r["oracle"], r["commit"]) for r in found] == [(GROUP, "numpy", "b")]
    assert found[0]["factor"] > MIN_EFFECT


def test_speed_regressions_only_at_latest_commit(tmp_path):
    connection = open_store(tmp_path / "h.sqlite")
    rng = np.random.default_rng(3)
    for i, level in enumerate([1.0, 1.0, 2.0, 2.0]):
        _record(connection, f"c{i}", str(i), list(level * rng.lognormal(0, 0.02, 9)),
                list(rng.lognormal(0, 0.02, 9)))
    assert speed_regressions(connection) == []          # the step at c2 was news at c2
    assert [s.commit for s in detect_steps(benchmark_series(connection)[(GROUP, "numpy")]
                                           ["ratio"])] == ["c2"]


def test_benchmark_series_ratio_cancels_a_slower_machine(tmp_path):
    # Both sides twice as slow (a loaded machine): the ratio does not move, nothing is flagged.
    connection = open_store(tmp_path / "h.sqlite")
    rng = np.random.default_rng(4)
    for commit, speed in [("a", 1.0), ("b", 2.0)]:
        _record(connection, commit, commit, list(0.5 * speed * rng.lognormal(0, 0.02, 9)),
                list(speed * rng.lognormal(0, 0.02, 9)))
    series = benchmark_series(connection)[(GROUP, "numpy")]
    assert [round(p.median, 1) for p in series["ratio"]] == [0.5, 0.5]
    assert [round(p.median, 1) for p in series["reference"]] == [0.5, 1.0]
    assert speed_regressions(connection) == []


CRITERION = {"kind": "at_most", "bound": 1.0, "loose": 2.0, "text": "<= 1 (loose 2)"}


def _case(key, status, value, criterion=CRITERION):
    return {"key": key, "status": status, "value": value, "criterion": criterion}


def test_accuracy_regressions_kinds():
    connection = open_store(":memory:")
    strict = dict(CRITERION, bound=0.1, loose=None)
    record_results(connection, {"run": {"commit": "a", "date": "1"}, "cases": [
        _case("worse", "pass", 0.5), _case("warned", "pass", 0.5), _case("same", "fail", 5),
        _case("better", "fail", 5), _case("tightened", "pass", 0.5),
        _case("unavailable", "pass", 0.5)]})
    record_results(connection, {"run": {"commit": "b", "date": "2"}, "cases": [
        _case("worse", "fail", 3), _case("warned", "quality-warning", 1.5),
        _case("same", "fail", 6), _case("better", "pass", 0.5),
        _case("tightened", "fail", 0.5, strict), _case("unavailable", "skipped", None)]})
    found = {r["key"]: (r["before"], r["after"], r["why"])
             for r in accuracy_regressions(connection)}
    assert found == {"worse": ("pass", "fail", "value worsened past its criterion"),
                     "warned": ("pass", "quality-warning", "value worsened past its criterion"),
                     "tightened": ("pass", "fail", "the criterion changed")}


# ----------------------------------------------------------------------------- the command

def _write_benchmarks(folder, commits_and_levels):
    rng = np.random.default_rng(5)
    folder.mkdir(parents=True, exist_ok=True)
    for i, (commit, level) in enumerate(commits_and_levels):
        saved = saved_benchmark(commit, f"2024-05-0{i + 1}T10:00:00", {
            (GROUP, "reference"): list(0.1 * level * rng.lognormal(0, 0.03, 11)),
            (GROUP, "oracle:pyrender"): list(0.2 * rng.lognormal(0, 0.03, 11))})
        (folder / f"000{i + 1}_{commit}.json").write_text(json.dumps(saved))


def test_run_fail_on_regression_exits_non_zero_on_a_slowdown(tmp_path, capsys):
    _write_benchmarks(tmp_path / "benchmarks", [("a" * 40, 1.0), ("b" * 40, 1.8)])
    args = ["run", "--algorithm", "MATH-01", "--oracle", "trimesh", "--out", str(tmp_path)]
    assert main(args) == 0                                  # reported, not failed
    assert "SPEED REGRESSION: g vs pyrender from bbbbbbbbbb" in capsys.readouterr().out
    assert main(args + ["--fail-on-regression"]) == 1
    out = capsys.readouterr().out
    assert "SPEED REGRESSION" in out and "ACCURACY REGRESSION" not in out
    assert main(["history", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "bbbbbbbbbb" in out and "REGRESSION x1.7" in out
    assert main(["history", "--out", str(tmp_path), "--since", "bbbb"]) == 0
    assert "aaaaaaaaaa" not in capsys.readouterr().out


def test_run_fail_on_regression_nothing_without_slowdown(tmp_path, capsys):
    _write_benchmarks(tmp_path / "benchmarks", [("a" * 40, 1.0), ("b" * 40, 1.0)])
    args = ["run", "--algorithm", "MATH-01", "--oracle", "trimesh", "--out", str(tmp_path),
            "--fail-on-regression"]
    assert main(args) == 0
    assert "REGRESSION" not in capsys.readouterr().out
    connection = open_store(tmp_path / "history.sqlite")
    assert connection.execute("SELECT kind, count(*) FROM runs GROUP BY kind ORDER BY kind"
                              ).fetchall() == [("benchmark", 2), ("conformance", 1)]
    assert main(["history", "--out", str(tmp_path), "--case",
                 "MATH-01/trimesh/nope"]) == 0
    assert "no recorded result" in capsys.readouterr().out


def test_history_without_store_one_line_error(tmp_path, capsys):
    assert main(["history", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_format_history_case_trend():
    connection = open_store(":memory:")
    for commit, value in [("aaaaaaa1", 0.5), ("bbbbbbb2", 0.7)]:
        record_results(connection, {"run": {"commit": commit, "date": commit},
                                    "cases": [_case("k", "pass", value)]})
    assert format_history(connection, case="k") == "case k: aaaaaaa pass 0.5, bbbbbbb pass 0.7"
    with pytest.raises(LookupError):
        format_history(connection, since="zzz")



def _run_with_render_times(out, commit, date, reference, oracle):
    """What a run's store gets at its end from records whose details carry render times."""
    from conformance.running.runner import _Store
    run = {"commit": commit, "date": date, "duration_s": 1.0,
           "machine": {"hostname": "ci-1", "python": "3.11"},
           "oracles": {"vtk": {"available": True, "reason": "vtk 9.7"}}}
    store = _Store(out, run, resumed=False)
    cases = [{"key": f"hsr-07-vtk-{n}", "scene": "cube", "oracle": "vtk", "status": "pass",
              "details": {"render_seconds": {"reference": r, "oracle": oracle}}}
             for n, r in enumerate(reference)]
    cases.append({"key": "hsr-07-vtk-cube-again", "scene": "cube", "oracle": "vtk",
                  "status": "pass",
                  "details": {"render_seconds": {"reference": 9.0, "oracle": 9.0}}})
    store.finish(run, cases)
    store.finish(run, cases)                    # a resumed run: recorded once
    store.close()


def test_run_render_times_become_benchmark_series(tmp_path):
    """The main job's render times, one series a scene and oracle, from its first run: a
    scene's records give one round each (every oracle worker renders the reference once),
    the same scene and oracle counted once."""
    from conformance.recording.store import open_folder_store
    _run_with_render_times(tmp_path, "a" * 40, "2026-12-24T10:00:00", [0.02], 0.01)
    _run_with_render_times(tmp_path, "b" * 40, "2026-12-25T10:00:00", [0.04], 0.01)
    connection = open_folder_store(tmp_path)
    try:
        series = benchmark_series(connection)[("render cube", "vtk")]
    finally:
        connection.close()
    assert [p.commit for p in series["ratio"]] == ["a" * 40, "b" * 40]
    assert [p.median for p in series["ratio"]] == pytest.approx([2.0, 4.0])
    assert series["oracle"][0].label == "vtk 9.7"
