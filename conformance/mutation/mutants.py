"""The mutation score: plausible bugs planted in ``reference_impl/``, and whether a case sees them.

A mutant is one exact text replacement in one file of the reference (a sign, an order of
multiplication, an off-by-one, a tie rule, a missing clamp, a wrong plane). ``conformance
mutants`` applies each in a temporary copy of the project and runs the conformance cases of its
family there, in the run's own worker processes and timeouts, stopping at the first failing
case: the mutant is *killed* when a case fails, crashes or times out, and *survives* otherwise.
Unit tests are not counted: the score measures the conformance cases alone.

A survivor is either a defect of the cases (fix the case) or an equivalent mutant, which
changes no result the course defines (its ``equivalent`` field says why); the report lists
every survivor with that reason.

The catalogue is data: ``conformance/mutation/mutant_catalogue/``, one TOML file a family of
algorithms, each a list of ``[[mutant]]`` tables with the fields of :class:`Mutant`.
"""
from __future__ import annotations

import functools
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from conformance.running.executor import Executor, LocalExecutor
from conformance.running.workers import run_command

ROOT = Path(__file__).resolve().parents[2]
CATALOGUE = Path(__file__).resolve().parent / "mutant_catalogue"
# What a mutant's copy of the project needs: the three packages and the scene suite.
COPIED = ("reference_impl", "oracles", "conformance", "scenes")


@dataclass(frozen=True)
class Mutant:
    """One planted bug: ``find`` (which must occur exactly once in ``file``) becomes ``replace``."""
    id: str
    algorithm: str
    file: str
    find: str
    replace: str
    description: str
    equivalent: str = ""       # why no case can see it, when it changes nothing the course defines

    @property
    def family(self) -> str:
        return self.algorithm.split("-")[0]


def catalogue(folder: Path = CATALOGUE) -> list[Mutant]:
    """Every mutant of every ``*.toml`` file of the catalogue ``folder``, in ID order.

    A table with a field missing, unknown or not a string is refused in one line naming the
    file and the mutant.
    """
    names = [f.name for f in fields(Mutant)]
    required = [f.name for f in fields(Mutant) if f.name != "equivalent"]
    mutants = []
    for path in sorted(folder.glob("*.toml")):
        for index, table in enumerate(tomllib.loads(path.read_text()).get("mutant", [])):
            where = f"{path.name}: mutant {table.get('id', index)!r}"
            unknown = sorted(set(table) - set(names))
            missing = [name for name in required if name not in table]
            if unknown or missing or not all(isinstance(v, str) for v in table.values()):
                raise ValueError(f"{where}: fields must be strings, {', '.join(required)} "
                                 f"(and optionally equivalent); unknown {unknown}, missing "
                                 f"{missing}")
            mutants.append(Mutant(**table))
    ids = [m.id for m in mutants]
    duplicates = sorted({i for i in ids if ids.count(i) > 1})
    if duplicates:
        raise ValueError(f"mutant ids used twice: {', '.join(duplicates)}")
    return sorted(mutants, key=lambda m: (m.algorithm, m.id))


def apply(mutant: Mutant, root: Path = ROOT, into: Path | None = None) -> Path:
    """A copy of the project under ``into`` (a new temporary folder) with ``mutant`` applied.

    Raises ``ValueError`` when the mutant's text does not occur exactly once (the code moved on
    and the mutant must be rewritten).
    """
    into = copy_project(root, into, prefix=f"mutant-{mutant.id}-")
    target = into / mutant.file
    text = target.read_text() if target.is_file() else ""
    count = text.count(mutant.find)
    if count != 1:
        shutil.rmtree(into, ignore_errors=True)
        raise ValueError(f"mutant {mutant.id}: its text occurs {count} times in {mutant.file} "
                         f"(expected exactly once)")
    target.write_text(text.replace(mutant.find, mutant.replace))
    return into


def copy_project(root: Path = ROOT, into: Path | None = None, prefix: str = "mutant-") -> Path:
    """A copy of the project's packages and scenes (``COPIED``) under ``into``, by default a new
    temporary folder named ``prefix...`` under ``root/.cache/mutants``; returns its path.

    >>> with tempfile.TemporaryDirectory() as folder:
    ...     copy = copy_project(into=Path(folder) / "copy")
    ...     sorted(p.name for p in copy.iterdir()) == sorted(COPIED)
    True
    """
    into = Path(into or tempfile.mkdtemp(prefix=prefix, dir=_scratch(root)))
    for name in COPIED:
        shutil.copytree(root / name, into / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return into


def changed_files(since: str, root: Path = ROOT) -> set[str]:
    """The files of ``reference_impl/`` that differ between the commit ``since`` and the work
    tree (committed or not), as paths from ``root``: the files whose mutants a change touched.
    ``ValueError`` with git's one line for a revision git does not know.

    >>> changed_files("HEAD") <= {str(p) for p in Path("reference_impl").rglob("*")}
    True
    """
    done = subprocess.run(["git", "diff", "--name-only", since, "--", "reference_impl"],
                          cwd=root, capture_output=True, text=True)
    if done.returncode:
        lines = (done.stderr or done.stdout).strip().splitlines()
        raise ValueError(f"--changed-since {since}: {lines[0] if lines else 'git diff failed'}")
    return {line.strip() for line in done.stdout.splitlines() if line.strip()}


def _scratch(root: Path) -> Path:
    folder = root / ".cache" / "mutants"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def run_mutant(mutant: Mutant, timeout: float = 120.0, root: Path = ROOT) -> dict:
    """Apply ``mutant`` in a copy, run its algorithm's cases then the rest of its family's,
    and return the outcome: ``killed``, the killing case and its reason, the cases run."""
    started = time.perf_counter()
    record: dict[str, Any] = {**asdict(mutant), "status": "survived", "killed_by": None,
                              "reason": "", "cases_run": 0}
    try:
        copy = apply(mutant, root)
    except ValueError as exc:
        return {**record, "status": "stale", "reason": str(exc), "seconds": 0.0}
    try:
        run_stages(copy, [([mutant.algorithm], None), ([mutant.family], None)], timeout, record)
    finally:
        shutil.rmtree(copy, ignore_errors=True)
    record["seconds"] = round(time.perf_counter() - started, 2)
    return record


def run_stages(copy: Path, stages, timeout: float, record: dict) -> bool:
    """Run each stage's cases in the mutated copy, ``stages`` a sequence of ``(selections,
    limit)`` for :func:`run_cases`, until a case fails, crashes or times out: the mutant is then
    ``killed`` by it (``record`` updated, True returned). ``record["cases_run"]`` counts the
    cases run."""
    for selections, limit in stages:
        results = run_cases(copy, selections, timeout, limit)
        record["cases_run"] += len(results)
        failing = [c for c in results if c["status"] in ("fail", "crash", "timeout")]
        if failing:
            record.update(status="killed", killed_by=failing[0]["key"],
                          reason=f"{failing[0]['status']}: {failing[0]['reason']}"[:300])
            return True
    return False


def run_cases(copy: Path, selections: list[str], timeout: float,
              limit: float | None = None) -> list[dict]:
    """The cases of ``selections`` (IDs or families), run by ``conformance run --in-process``
    in the copy (this subprocess contains the mutant: no worker per oracle to start), stopping
    at the first failure, into the copy's own folder (its lock is the copy's, never
    the main report folder's); the records of ``results.json``. The run dies with this process
    (:func:`conformance.running.workers.run_command`: a killed ``conformance mutants`` leaves no run
    behind, and the run's workers die with the run), and after ``limit`` seconds (by default
    four cases' ``timeout`` and two minutes of start-up), when it counts as a timeout."""
    selection = selections[0] if len(selections) == 1 else \
        f"{selections[0]}+{len(selections) - 1}"
    limit = timeout * 4 + 120 if limit is None else limit
    out = copy / "out" / selection
    from conformance.running.oracle_cache import ENVIRONMENT, cache_dir
    # The copy reads the project's oracle cache: a mutant changes the reference alone, so every
    # oracle answer it asks for is found there (conformance.running.oracle_cache).
    environment = {**os.environ, "PYTHONPATH": str(copy), "MESA_SHADER_CACHE_DISABLE": "true",
                   ENVIRONMENT: str(cache_dir() or "off")}
    command = [sys.executable, "-m", "conformance.cli", "run",
               *(part for name in selections for part in ("--algorithm", name)),
               "--out", str(out), "--timeout", str(timeout), "--stop-on-failure", "--quiet",
               "--no-report", "--in-process"]
    if not run_command(command, cwd=copy, environment=environment, timeout=limit):
        return [{"key": f"(the whole {selection} run)", "status": "timeout",
                 "reason": "the mutant's run did not finish"}]
    try:
        return json.loads((out / "results.json").read_text())["cases"]
    except (OSError, ValueError, KeyError):
        return [{"key": f"(the {selection} run)", "status": "crash",
                 "reason": "the mutant's run wrote no results (it failed to start)"}]


def run_mutants(mutants: list[Mutant], out_dir: Path, timeout: float = 120.0, jobs: int = 2,
                progress=print, keep_others: bool = False, scheduler: str | None = None) -> dict:
    """Run every mutant (``jobs`` at a time, or on the Dask ``scheduler``:
    :func:`mutant_executor`) and write ``out_dir/mutants.json``.

    With ``keep_others``, the records of catalogue mutants not run this time are kept from the
    previous ``mutants.json`` in ``out_dir`` (an incremental run, e.g. ``--only HSR-08``), so
    that the report always shows the whole catalogue. ``progress`` is called with one line a
    mutant, or is a ``conformance.running.progress.Progress`` (told which mutants are in hand).
    """
    from conformance.running.progress import call_if_any, finished_callback
    out_dir.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    records = []
    call_if_any(progress, "begin", len(mutants))
    finished = finished_callback(progress)

    def lost(mutant, reason):
        return {**asdict(mutant), "status": "crash", "killed_by": None, "reason": reason,
                "cases_run": 0, "seconds": 0.0}

    def on_outcome(mutant, record):
        records.append(record)
        finished(mutant, f"[{len(records):>{len(str(len(mutants)))}}/{len(mutants)}] "
                 f"{record['status']:<8} {record['algorithm']:<8} {record['id']:<32} "
                 f"{record['killed_by'] or record['equivalent'] or record['reason']}"[:160])
    with mutant_executor(scheduler, jobs, progress) as executor:
        executor.run_mutants(mutants, functools.partial(run_mutant, timeout=timeout), on_outcome,
                             on_start=lambda mutant: call_if_any(progress, "started", mutant),
                             lost=lost)
    duration = round(time.perf_counter() - started, 1)
    if keep_others:
        records = _with_previous(records, out_dir / "mutants.json")
    summary = score(records)
    # duration_s: this run's wall time; mutant_seconds: every mutant's own time, kept ones too.
    result = {"schema": 1, "duration_s": duration,
              "mutant_seconds": round(sum(r.get("seconds", 0.0) for r in records), 1),
              "summary": summary, "mutants": records}
    (out_dir / "mutants.json").write_text(json.dumps(result, indent=1, allow_nan=False))
    return result


def mutant_executor(scheduler: str | None, jobs: int, progress=print) -> Executor:
    """Where a mutation run's mutants run: ``jobs`` at a time here, or on the Dask scheduler
    ``scheduler`` (``tcp://HOST:PORT`` or ``local:N``, :mod:`conformance.running.dask_executor`)."""
    if scheduler is None:
        return LocalExecutor(jobs=jobs)
    from conformance.running.dask_executor import DaskExecutor
    return DaskExecutor(scheduler, progress=progress)


def recorded(path: Path) -> dict[str, Mutant]:
    """The mutants a previous run recorded in ``path`` (``mutants.json``), by id."""
    try:
        records = json.loads(path.read_text())["mutants"]
    except (OSError, ValueError, KeyError):
        return {}
    fields = Mutant.__dataclass_fields__
    return {r["id"]: Mutant(**{k: r[k] for k in fields if k in r}) for r in records}


def _with_previous(records: list[dict], path: Path) -> list[dict]:
    """This run's records plus the previous run's records of the other catalogue mutants."""
    try:
        previous = json.loads(path.read_text())
    except (OSError, ValueError):
        return records
    current = {m.id for m in catalogue()}
    ran = {r["id"] for r in records}
    kept = [r for r in previous.get("mutants", []) if r["id"] in current and r["id"] not in ran]
    return sorted(records + kept, key=lambda r: (r["algorithm"], r["id"]))


def score(records: list[dict]) -> dict:
    """Killed / total, overall, per family and per algorithm ID (equivalent mutants apart)."""
    def tally(group):
        # A mutant whose run was lost (its Dask workers died) judged nothing.
        judged = [r for r in group if not r.get("equivalent") and r["status"] != "crash"]
        killed = sum(r["status"] == "killed" for r in judged)
        return {"killed": killed, "total": len(judged),
                "equivalent": len(group) - len(judged),
                "score": killed / len(judged) if judged else None}
    families: dict[str, list[dict]] = {}
    algorithms: dict[str, list[dict]] = {}
    for record in records:
        families.setdefault(record["algorithm"].split("-")[0], []).append(record)
        algorithms.setdefault(record["algorithm"], []).append(record)
    return {"all": tally(records),
            "families": {k: tally(v) for k, v in sorted(families.items())},
            "algorithms": {k: tally(v) for k, v in sorted(algorithms.items())}}
