"""False-alarm rate of the speed-regression test on this machine, and a real slowdown caught.

Runs a cheap benchmark pair RUNS times, unchanged: the reference batch Bresenham
(``reference_impl.raster.lines.line``) on SEGMENTS random segments against a Python loop of
``skimage.draw.line`` over the same segments (the LINE-02 benchmark, made small), ROUNDS rounds a
side, the reference's rounds then the oracle's as pytest-benchmark runs them. Each run is
recorded as its own commit in a throwaway history store, and after each run from the second on,
the judgement ``conformance run --fail-on-regression`` makes (:func:`speed_regressions`) is
taken: any flag is a false alarm. Then one more run with a slowdown planted in the reference
(a sleep of SLOWDOWN_S a round) must be flagged at its commit.

    .venv/bin/python scripts/false_alarms.py [--runs 10] [--rounds 15]

Prints one JSON object: the decisions, the false alarms (with and without the minimum effect),
the run-to-run spread of the median ratio, and whether the slowdown was caught.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from conformance.recording.store import open_store  # noqa: E402
from conformance.recording.store_benchmarks import record_benchmark_rounds  # noqa: E402
from conformance.reporting.trends import (  # noqa: E402
    benchmark_series,
    detect_steps,
    speed_regressions,
    timed_rounds,
)

SEGMENTS = 2000
GROUP = "bresenham-batch-2k"
VARIANTS = (1.0, 1.1, 1.25, 1.5)      # minimum effects compared in the output


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--slowdown", type=float, default=1.0,
                        help="planted slowdown, as a fraction of the reference's median round")
    args = parser.parse_args(argv)
    from skimage import draw

    from reference_impl.raster.lines import line
    segments = np.random.default_rng(2024).integers(0, 512, (SEGMENTS, 4))
    rows = segments.tolist()

    def reference():
        line(segments)

    def oracle():
        [draw.line(r0, c0, r1, c1) for r0, c0, r1, c1 in rows]

    with tempfile.TemporaryDirectory() as folder:
        connection = open_store(Path(folder) / "h.sqlite")
        decisions, medians = [], []
        variants = {f"min_effect={e}": 0 for e in VARIANTS}
        medians_ref: list[float] = []      # the unplanted runs' reference medians
        for run in range(args.runs + 1):
            planted = run == args.runs
            extra = args.slowdown * float(np.median(medians_ref)) if planted else 0.0

            def slowed():                 # called in this iteration only: extra is current
                reference()
                if extra:                 # noqa: B023
                    time.sleep(extra)     # noqa: B023
            ref = timed_rounds(slowed if planted else reference, args.rounds)
            ora = timed_rounds(oracle, args.rounds)
            if not planted:
                medians_ref = medians_ref + [float(np.median(ref))]
            record_benchmark_rounds(connection, {"commit": f"run-{run:02d}",
                                                 "date": f"{run:04d}",
                                                 "machine": {"hostname": "here"}},
                                    {(GROUP, "reference"): ref, (GROUP, "oracle:skimage"): ora})
            medians.append(float(np.median(ref) / np.median(ora)))
            if run == 0:
                continue
            flagged = [r["commit"] for r in speed_regressions(connection)]
            if planted:
                caught = flagged == [f"run-{run:02d}"]
                continue
            decisions.append(bool(flagged))
            for effect in VARIANTS:
                variants[f"min_effect={effect}"] += bool(speed_regressions(connection,
                                                                           min_effect=effect))
        series = benchmark_series(connection)[(GROUP, "skimage")]["ratio"]
        unchanged = series[:args.runs]
        print(json.dumps({
            "runs": args.runs, "rounds": args.rounds, "segments": SEGMENTS,
            "decisions": len(decisions), "false_alarms": sum(decisions),
            "false_alarm_rate": sum(decisions) / len(decisions),
            "false_alarms_by_rule": variants,
            "steps_in_unchanged_series": [s.commit for s in detect_steps(unchanged)],
            "median_ratio_per_run": [round(m, 3) for m in medians],
            "unchanged_spread_factor": round(max(medians[:args.runs])
                                             / min(medians[:args.runs]), 3),
            "planted_slowdown_factor": round(medians[-1] / float(np.median(medians[:-1])), 3),
            "planted_slowdown_caught_at_its_commit": caught}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
