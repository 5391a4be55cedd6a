"""Scale-out: shards, oracle queues side by side, and the merge give a serial run's results."""
from __future__ import annotations

import json
import threading
import time

import pytest
from hypothesis import given
from hypothesis import strategies as st

from conformance.cli import main
from conformance.registry import all_cases
from conformance.running.runner import run_all
from conformance.running.scheduling import (
    case_order,
    merge_results,
    parse_shard,
    run_queues,
    shard_cases,
)

# Under pytest-xdist the tests of the module's fixture (the serial and the sharded runs) share
# one worker, so that it is made once per test run; the other tests go to either worker.
RUNS_GROUP = pytest.mark.xdist_group(f"{__name__}:runs")

# Instant cases of two oracles (skimage, shapely), several each: enough for each shard to hold
# both oracles, and for two queues to run at once.
CASE_MODULE = "tests.conformance.scheduling_cases"


def _cases(spec):
    return [{"oracle": oracle, "algorithm": "A", "key": f"{oracle}/{k}"}
            for oracle, n in spec for k in range(n)]


def test_shard_cases_deals_the_sorted_cases_round_robin():
    cases = _cases([("b", 2), ("a", 3)])
    assert [c["key"] for c in shard_cases(cases, 1, 2)] == ["a/0", "a/2", "b/1"]
    assert [c["key"] for c in shard_cases(cases, 2, 2)] == ["a/1", "b/0"]


@given(st.lists(st.tuples(st.sampled_from("abcd"), st.integers(0, 12)), max_size=4,
                unique_by=lambda t: t[0]), st.integers(1, 5))
def test_shard_cases_partitions_and_balances_every_oracle(spec, count):
    cases = _cases(spec)
    shards = [shard_cases(cases, i, count) for i in range(1, count + 1)]
    keys = [c["key"] for shard in shards for c in shard]
    assert sorted(keys) == sorted(c["key"] for c in cases) and len(set(keys)) == len(keys)
    for oracle, n in spec:
        held = [sum(c["oracle"] == oracle for c in shard) for shard in shards]
        assert max(held) - min(held) <= 1 and sum(held) == n
    sizes = [len(shard) for shard in shards]
    assert max(sizes) - min(sizes) <= 1


def test_parse_shard_rejects_an_index_past_the_count():
    assert parse_shard("3/3") == (3, 3)
    with pytest.raises(Exception, match="1 <= i <= n"):
        parse_shard("4/3")


def _timed_run(cases, workers):
    """run_queues with a case that sleeps, recording how many run at once, and per oracle."""
    lock, running, peak, order = threading.Lock(), {}, {"all": 0}, []

    def run_case(case):
        with lock:
            running[case["oracle"]] = running.get(case["oracle"], 0) + 1
            peak["all"] = max(peak["all"], sum(running.values()))
            peak[case["oracle"]] = max(peak.get(case["oracle"], 0), running[case["oracle"]])
        time.sleep(0.02)
        with lock:
            running[case["oracle"]] -= 1
        return dict(case)
    run_queues(cases, run_case, workers, lambda case, record: order.append(record["key"]))
    return peak, order


def test_run_queues_one_case_per_oracle_at_most_workers_oracles():
    cases = _cases([("a", 4), ("b", 3), ("c", 2)])
    peak, order = _timed_run(cases, 2)
    assert peak["all"] == 2 and peak["a"] == peak["b"] == peak["c"] == 1
    assert sorted(order) == sorted(c["key"] for c in cases)
    for oracle in "abc":       # each oracle's queue in case order
        mine = [k for k in order if k.startswith(oracle)]
        assert mine == [c["key"] for c in sorted(cases, key=case_order) if c["oracle"] == oracle]


def test_run_queues_one_worker_is_the_serial_order():
    cases = _cases([("b", 2), ("a", 3)])
    peak, order = _timed_run(cases, 1)
    assert peak["all"] == 1
    assert order == [c["key"] for c in sorted(cases, key=case_order)]


def test_run_queues_starts_nothing_after_stop():
    cases = _cases([("a", 5)])
    started = []
    run_queues(cases, lambda case: case, 2, lambda case, record: None,
               on_start=lambda case: started.append(case["key"]),
               stop=lambda record: record["key"] == "a/1")
    assert started == ["a/0", "a/1"]


def _shard(folder, shard, key, commit="abc"):
    folder.mkdir(parents=True)
    record = {"key": key, "oracle": "o", "algorithm": "A", "status": "pass"}
    run = {"commit": commit, "date": "2026", "duration_s": 1.0, "oracles": {}}
    if shard:
        run["shard"] = shard
    (folder / "results.json").write_text(json.dumps({"schema": 1, "run": run,
                                                     "cases": [record]}))
    return folder


def test_merge_results_refuses_a_missing_shard(tmp_path):
    shards = [_shard(tmp_path / "1", "1/3", "k1"), _shard(tmp_path / "3", "3/3", "k3")]
    with pytest.raises(ValueError, match="shard 2/3 is missing"):
        merge_results(shards, tmp_path / "out")


def test_merge_results_refuses_a_case_in_two_shards(tmp_path):
    shards = [_shard(tmp_path / "1", "1/2", "k"), _shard(tmp_path / "2", "2/2", "k")]
    with pytest.raises(ValueError, match="case k is in two shards"):
        merge_results(shards, tmp_path / "out")


def test_merge_results_refuses_two_commits(tmp_path):
    shards = [_shard(tmp_path / "1", "1/2", "k1"), _shard(tmp_path / "2", "2/2", "k2", "def")]
    with pytest.raises(ValueError, match="different commits: abc, def"):
        merge_results(shards, tmp_path / "out")


def test_merge_cli_unreadable_shard_is_one_line(tmp_path, capsys):
    assert main(["merge", str(tmp_path / "nothing"), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def _without_timings(results):
    results = json.loads(json.dumps(results))
    for key in ("date", "duration_s", "shard", "shards", "changes"):
        results["run"].pop(key, None)
    for oracle in results["run"]["oracles"].values():
        oracle.pop("startup_s", None)       # the worker's start-up time
    for record in results["cases"]:
        del record["seconds"]
        del record["checksum"]              # a digest of the record, its seconds included
    return results


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """One serial run of the subset, and the same as two shards, each with two workers, merged."""
    import importlib
    out = tmp_path_factory.mktemp("scale-out")
    importlib.import_module(CASE_MODULE)
    # Those cases only: other test modules register theirs (crashes, hangs) in the same process.
    keys = [c.key for c in all_cases() if c.module == CASE_MODULE]
    serial = run_all(out / "serial", progress=lambda line: None, case_keys=keys,
                     case_modules=[CASE_MODULE])
    for index in (1, 2):
        run_all(out / f"shard{index}", progress=lambda line: None, case_keys=keys,
                case_modules=[CASE_MODULE], parallel_oracles=2, shard=(index, 2))
    code = main(["merge", str(out / "shard1"), str(out / "shard2"), "--out", str(out / "merged")])
    return out, serial, code


@RUNS_GROUP
def test_run_all_shards_and_workers_merged_equal_the_serial_run(runs):
    out, serial, code = runs
    merged = json.loads((out / "merged" / "results.json").read_text())
    assert code == 1 and len(serial["cases"]) >= 8      # 1: the merged run has a fail
    assert len({c["oracle"] for c in serial["cases"]}) >= 2       # several oracles' queues
    assert {"pass", "fail", "not-supported"} <= {c["status"] for c in serial["cases"]}
    assert _without_timings(merged) == _without_timings(serial)
    assert [s["shard"] for s in merged["run"]["shards"]] == ["1/2", "2/2"]


@RUNS_GROUP
def test_run_all_shard_holds_its_part_of_each_oracle(runs):
    out, serial, _ = runs
    parts = [json.loads((out / f"shard{i}" / "results.json").read_text()) for i in (1, 2)]
    from collections import Counter
    counts = Counter(c["oracle"] for c in serial["cases"])
    shared = {oracle for oracle, n in counts.items() if n >= 2}   # one case a shard at least
    assert len(shared) >= 2
    assert all(shared <= {c["oracle"] for c in part["cases"]} for part in parts)
    assert sum(len(part["cases"]) for part in parts) == len(serial["cases"])


@RUNS_GROUP
def test_merge_cli_writes_the_report_junit_and_images(runs):
    out, serial, _ = runs
    merged = out / "merged"
    assert (merged / "index.html").is_file() and (merged / "conformance-junit.xml").is_file()
    for record in serial["cases"]:
        for path in record["images"].values():
            assert (merged / path).read_bytes().startswith(b"\x89PNG")
