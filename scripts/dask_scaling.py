"""Measure the mutation run on 1 and 2 Dask workers against the local executor, and fit the cost
model of docs/scaling.md.

    python scripts/dask_scaling.py [--only ID]... [--workers 1 2] [--json FILE]

For the catalogue mutants of the ``--only`` IDs or families (all without it): one run through
the local executor (two at a time) and one through ``--scheduler local:N`` for each N of
``--workers``, each timed; their scores must be equal. Then the model's terms: the Dask client's
start (a LocalCluster and the workers' identity check), its overhead per result (200 mutants that
do nothing), the seconds per mutant and per case, the longest mutant; and the predicted wall time
``start + mutant_seconds / W + overhead * M`` (at least ``start + longest``) for 1, 2, 10 and 100
workers.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

NOOP_MUTANTS = 200
PREDICTED = (1, 2, 10, 100)


def nothing(mutant):
    """A mutant that does nothing: what the client costs per result, alone."""
    return mutant


def timed_run(mutants, scheduler, folder: Path) -> dict:
    from conformance.mutation.mutants import run_mutants
    started = time.perf_counter()
    result = run_mutants(mutants, folder, timeout=120, jobs=2, progress=lambda line: None,
                         scheduler=scheduler)
    wall = time.perf_counter() - started
    records = result["mutants"]
    return {"scheduler": scheduler or "local executor, 2 jobs", "wall_s": round(wall, 1),
            "mutant_seconds": result["mutant_seconds"], "mutants": len(records),
            "cases": sum(r.get("cases_run", 0) for r in records),
            "longest_s": max((r.get("seconds", 0.0) for r in records), default=0.0),
            "summary": result["summary"]["all"]}


def client_costs(workers: int) -> dict:
    from conformance.running.dask_executor import DaskExecutor
    started = time.perf_counter()
    executor = DaskExecutor(f"local:{workers}", progress=lambda line: None)
    start = time.perf_counter() - started
    try:
        began = time.perf_counter()
        executor.run_mutants(list(range(NOOP_MUTANTS)), nothing, lambda mutant, outcome: None)
        per_result = (time.perf_counter() - began) / NOOP_MUTANTS
    finally:
        executor.close()
    return {"start_s": round(start, 2), "overhead_per_result_s": round(per_result, 4)}


def predicted(costs: dict, measured: dict, workers: int) -> float:
    """The model's wall time on ``workers`` workers for the measured run's mutants."""
    spread = measured["mutant_seconds"] / workers
    return round(costs["start_s"] + max(spread, measured["longest_s"])
                 + costs["overhead_per_result_s"] * measured["mutants"], 1)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", action="append", help="an algorithm ID or family")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--json", type=Path, help="write the measurements there too")
    args = parser.parse_args(argv)
    from conformance.mutation.mutants import catalogue
    mutants = [m for m in catalogue() if not args.only or m.algorithm in args.only
               or m.family in args.only]
    runs = []
    with tempfile.TemporaryDirectory(dir=ROOT / ".cache") as folder:
        runs.append(timed_run(mutants, None, Path(folder) / "local"))
        for count in args.workers:
            runs.append(timed_run(mutants, f"local:{count}", Path(folder) / f"dask{count}"))
    costs = client_costs(max(args.workers))
    reference = runs[0]
    model = {"per_mutant_s": round(reference["mutant_seconds"] / max(1, reference["mutants"]), 2),
             "per_case_s": round(reference["mutant_seconds"] / max(1, reference["cases"]), 3),
             **costs, "predicted_wall_s": {w: predicted(costs, reference, w) for w in PREDICTED}}
    for run in runs:
        tally = run["summary"]
        print(f"{run['scheduler']:<24} {run['mutants']} mutants, {run['cases']} cases: "
              f"{run['wall_s']} s wall, {run['mutant_seconds']} mutant-seconds, "
              f"{tally['killed']}/{tally['total']} killed")
    print(json.dumps(model, indent=1))
    equal = all(run["summary"] == reference["summary"] for run in runs)
    print("scores equal" if equal else "scores DIFFER")
    if args.json:
        args.json.write_text(json.dumps({"runs": runs, "model": model}, indent=1))
    return 0 if equal else 1


if __name__ == "__main__":
    sys.exit(main())
