"""Running a sample of operator mutants (``conformance mutants --sample N --seed S``).

Each drawn mutant (:mod:`conformance.mutation.operator_mutants`) is made in a temporary copy of the
project (as the catalogue's are, :func:`conformance.mutation.mutants.copy_project`), and the
conformance cases of its IDs run there, then the cases of the other IDs of their families, stopping
at the first failing case: *killed* when a case fails, crashes or times out, *survived* otherwise. A
mutant the equivalents file marks is not run (*equivalent*, with its reason); one whose text no
longer matches the source is *stale*.

The score is killed / judged (equivalent and stale mutants apart), overall and per ID (a mutant
counts for each of its IDs), each with its 95 % Wilson interval (``scipy.stats.binomtest``): a
sample of n mutants estimates the share of the whole population, and the interval says how far
that estimate can be from it.
"""
from __future__ import annotations

import functools
import json
import shutil
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from conformance.mutation.mutants import ROOT, copy_project, mutant_executor, run_stages
from conformance.mutation.operator_mutants import OperatorMutant, mutated_source

RESULTS = "operator_mutants.json"
CONFIDENCE = 0.95
# A whole run of a mutant's cases stops after two minutes of start-up (the oracles' worker
# processes), four cases' timeouts and 3 s a case: a full HSR-07 run, the largest ID (458 cases),
# took 101 s on this shared 2-core machine, 0.22 s a case, so 3 s a case is a margin of x13.
STARTUP_S, PER_CASE_S = 120.0, 3.0
# A case's timeout: the slowest case of that HSR-07 run took 13.7 s (hsr-07-pyrender-coverage-
# many-small), so 60 s is a margin of x4; a mutant that loops for ever costs 60 s, not 120.
CASE_TIMEOUT_S = 60.0


def stages(mutant: OperatorMutant, cases_by_id: dict[str, int]) -> list[list[str]]:
    """The selections run one after the other: the mutant's IDs that have cases, then the other
    IDs with cases of the same families (``cases_by_id``: ID -> number of cases; an ID with no
    case, HSR-09 here, is skipped but its family still runs).

    >>> m = OperatorMutant("x", "f.py", "g", 1, 0, 1, 1, "arithmetic", "+", "-", "a + b",
    ...                    ("LINE-02", "HSR-09"))
    >>> stages(m, {"LINE-01": 3, "LINE-02": 2, "HSR-07": 400})
    [['LINE-02'], ['HSR-07', 'LINE-01']]
    """
    own = [a for a in mutant.algorithms if cases_by_id.get(a)]
    families = set(mutant.families)
    others = sorted(a for a in cases_by_id
                    if a.split("-")[0] in families and a not in own and cases_by_id[a])
    return [stage for stage in (own, others) if stage]


def run_operator_mutant(mutant: OperatorMutant, cases_by_id: dict[str, int],
                        timeout: float = CASE_TIMEOUT_S, root: Path = ROOT) -> dict:
    """Make ``mutant`` in a copy of the project, run its stages, return the outcome record
    (``status``: killed, survived, equivalent, stale or no-case; ``killed_by``, ``reason``,
    ``cases_run``, ``seconds``). An equivalent mutant is not run.

    >>> m = OperatorMutant("x", "f.py", "g", 1, 0, 1, 1, "number", "1", "2", "n = 1",
    ...                    ("MATH-06",), equivalent="a block size")
    >>> run_operator_mutant(m, {"MATH-06": 1})["status"]
    'equivalent'
    """
    record: dict[str, Any] = {**asdict(mutant), "where": mutant.where, "status": "survived",
                              "killed_by": None, "reason": "", "cases_run": 0, "seconds": 0.0}
    if mutant.equivalent:
        return {**record, "status": "equivalent", "reason": mutant.equivalent}
    started = time.perf_counter()
    try:
        changed = mutated_source(mutant, (root / mutant.file).read_text())
    except ValueError as exc:
        return {**record, "status": "stale", "reason": str(exc)}
    copy = copy_project(root, prefix=f"operator-{mutant.id}-")
    try:
        (copy / mutant.file).write_text(changed)
        limited = [(selection, STARTUP_S + 4 * timeout
                    + PER_CASE_S * sum(cases_by_id[a] for a in selection))
                   for selection in stages(mutant, cases_by_id)]
        if not run_stages(copy, limited, timeout, record) and not record["cases_run"]:
            record.update(status="no-case", reason="no ID of this mutant has a case")
    finally:
        shutil.rmtree(copy, ignore_errors=True)
    record["seconds"] = round(time.perf_counter() - started, 2)
    return record


def wilson(killed: int, total: int, confidence: float = CONFIDENCE) -> tuple[float, float] | None:
    """The Wilson score interval of a killed share (``None`` with nothing judged).

    >>> [round(x, 3) for x in wilson(27, 30)]
    [0.744, 0.965]
    >>> wilson(0, 0) is None
    True
    """
    if total == 0:
        return None
    from scipy.stats import binomtest
    interval = binomtest(killed, total).proportion_ci(confidence, method="wilson")
    return float(interval.low), float(interval.high)


def score(records: list[dict]) -> dict:
    """Killed / judged with the Wilson interval, overall and per algorithm ID (a mutant counts
    for each of its IDs); equivalent, stale and no-case mutants are counted apart.

    >>> tally = score([{"algorithms": ["A-01"], "status": "killed"},
    ...                {"algorithms": ["A-01", "A-02"], "status": "survived"},
    ...                {"algorithms": ["A-02"], "status": "equivalent"}])
    >>> tally["all"]["killed"], tally["all"]["total"], tally["algorithms"]["A-02"]["total"]
    (1, 2, 1)
    """
    def tally(group: list[dict]) -> dict:
        judged = [r for r in group if r["status"] in ("killed", "survived")]
        killed = sum(r["status"] == "killed" for r in judged)
        interval = wilson(killed, len(judged))
        return {"killed": killed, "total": len(judged),
                "equivalent": sum(r["status"] == "equivalent" for r in group),
                "other": sum(r["status"] not in ("killed", "survived", "equivalent")
                             for r in group),
                "score": killed / len(judged) if judged else None,
                "interval": list(interval) if interval else None}
    algorithms: dict[str, list[dict]] = {}
    for record in records:
        for algorithm in record["algorithms"]:
            algorithms.setdefault(algorithm, []).append(record)
    return {"all": tally(records), "confidence": CONFIDENCE,
            "algorithms": {k: tally(v) for k, v in sorted(algorithms.items())}}


def run_sample(mutants: list[OperatorMutant], out_dir: Path, *, sample: int, seed: int,
               population: int, timeout: float = CASE_TIMEOUT_S, jobs: int = 1, progress=print,
               module: str | None = None, root: Path = ROOT, update: bool = False,
               current: set[str] | None = None, scheduler: str | None = None) -> dict:
    """Run the drawn ``mutants`` (``jobs`` at a time, or on the Dask ``scheduler``) and write
    ``out_dir/operator_mutants.json`` (how they were drawn, each record, the score); return
    what it wrote.

    With ``update`` (a survivor run again, ``--mutant``), the previous file's draw is kept: its
    records of these mutants are replaced, the others kept (only those whose id is in
    ``current``, the population now, when it is given), and its description of the draw
    (sample, seed, module, population) stays.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     result = run_sample([], Path(folder), sample=0, seed=1, population=0,
    ...                         progress=lambda line: None)
    ...     (Path(folder) / RESULTS).is_file(), result["summary"]["all"]["total"]
    (True, 0)
    """
    from conformance.registry import all_cases
    from conformance.running.progress import call_if_any, finished_callback
    cases_by_id: dict[str, int] = {}
    for declared in all_cases():
        cases_by_id[declared.algorithm] = cases_by_id.get(declared.algorithm, 0) + 1
    out_dir.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    call_if_any(progress, "begin", len(mutants))
    finished = finished_callback(progress)

    # The project's own root is each worker's own (ROOT, checked to be this commit): a Dask
    # worker has no path of this machine's.
    run_one = functools.partial(run_operator_mutant, cases_by_id=cases_by_id, timeout=timeout)
    if root != ROOT:
        run_one = functools.partial(run_one, root=root)

    def lost(mutant, reason):
        return {**asdict(mutant), "where": mutant.where, "status": "crash", "killed_by": None,
                "reason": reason, "cases_run": 0, "seconds": 0.0}
    records: list[dict] = []
    width = len(str(len(mutants)))

    def on_outcome(mutant, record):
        records.append(record)
        finished(mutant, f"[{len(records):>{width}}/{len(mutants)}] {record['status']:<10} "
                 f"{','.join(mutant.algorithms):<18} {mutant.where} "
                 f"{mutant.before!r}->{mutant.after!r} "
                 f"{record['killed_by'] or record['reason']}"[:200])
    with mutant_executor(scheduler, jobs, progress) as executor:
        executor.run_mutants(mutants, run_one, on_outcome, lost=lost,
                             on_start=lambda mutant: call_if_any(progress, "started", mutant))
    head: dict[str, Any] = {"sample": sample, "seed": seed, "module": module,
                            "population": population,
                            "duration_s": round(time.perf_counter() - started, 1)}
    previous = _previous(out_dir / RESULTS) if update else None
    if previous:
        ran = {r["id"] for r in records}
        kept = [r for r in previous["mutants"] if r["id"] not in ran
                and (current is None or r["id"] in current)]
        records = sorted(records + kept, key=lambda r: r["id"])
        head = {**{k: previous[k] for k in ("sample", "seed", "module", "population")},
                "duration_s": round(previous.get("duration_s", 0.0) + head["duration_s"], 1),
                "updated": sorted(ran),
                "dropped": sorted(r["id"] for r in previous["mutants"]
                                  if r["id"] not in ran and current is not None
                                  and r["id"] not in current)}
    judged = [r for r in records if r["status"] in ("killed", "survived")]
    result = {"schema": 1, **head,
              "seconds_per_judged": round(sum(r["seconds"] for r in judged) / len(judged), 1)
              if judged else None,
              "summary": score(records), "mutants": records}
    (out_dir / RESULTS).write_text(json.dumps(result, indent=1, allow_nan=False))
    return result


def _previous(path: Path) -> dict | None:
    try:
        previous = json.loads(path.read_text())
        return previous if previous.get("schema") == 1 and "mutants" in previous else None
    except (OSError, ValueError):
        return None


def with_known_equivalents(result: dict, equivalents: dict[str, dict]) -> dict:
    """``result`` (an ``operator_mutants.json``) with the survivors that ``equivalents`` (the
    data file's, by id) now lists shown as equivalent, with their reason, and the score
    counted again; the records as run are otherwise kept.

    >>> run = {"mutants": [{"id": "a", "algorithms": ["X-01"], "status": "survived"}]}
    >>> shown = with_known_equivalents(run, {"a": {"reason": "a block size"}})
    >>> shown["mutants"][0]["status"], shown["summary"]["all"]["equivalent"], shown["marked"]
    ('equivalent', 1, ['a'])
    """
    marked = [r["id"] for r in result["mutants"]
              if r["status"] == "survived" and r["id"] in equivalents]
    if not marked:
        return result
    records = [{**r, "status": "equivalent", "reason": equivalents[r["id"]]["reason"]}
               if r["id"] in marked else r for r in result["mutants"]]
    return {**result, "mutants": records, "summary": score(records), "marked": marked}
