"""Scale-out of a conformance run: shards of a CI matrix, oracle workers side by side, the merge.

Every list of cases and of results is kept in one order, :func:`case_order` (oracle, algorithm,
key), so that however a run is split or scheduled its ``results.json`` reads the same:

- ``conformance run --shard i/n`` runs the i-th of n deterministic parts of the cases: the
  sorted cases dealt round-robin (:func:`shard_cases`), so each shard holds its share of every
  oracle's cases, give or take one, and of the whole run;
- ``conformance run --workers N`` runs each oracle's queue of cases in that oracle's worker
  process, up to N queues at once (:func:`run_queues`): one worker per oracle, as in a serial
  run, so a case meets the same process state however many run beside it;
- ``conformance merge DIR... --out DIR`` puts the shards' ``results.json`` back together
  (:func:`merge_results`), with their images, into one run that differs from an unsharded run
  only in its timings and in the list of its shards.
"""
from __future__ import annotations

import argparse
import bisect
import shutil
import threading
from pathlib import Path
from queue import SimpleQueue
from typing import Any

from conformance.recording.results import CaseResult, Results


def case_order(item) -> tuple[str, str, str]:
    """The one order of cases and of their records: oracle, then algorithm ID, then key.

    >>> case_order({"oracle": "vtk", "algorithm": "HSR-07", "key": "HSR-07/vtk/cube"})
    ('vtk', 'HSR-07', 'HSR-07/vtk/cube')
    """
    if isinstance(item, dict):
        return item["oracle"], item["algorithm"], item["key"]
    return item.oracle, item.algorithm, item.key


def insert_record(records: list, record: dict) -> None:
    """Put ``record`` into ``records`` (kept in :func:`case_order`) where it belongs.

    >>> records = [{"oracle": "a", "algorithm": "X", "key": "1"}]
    >>> insert_record(records, {"oracle": "a", "algorithm": "W", "key": "2"})
    >>> [r["key"] for r in records]
    ['2', '1']
    """
    bisect.insort(records, record, key=case_order)


def parse_shard(text: str) -> tuple[int, int]:
    """An argparse type: ``"i/n"``, the i-th of n shards, counted from 1 as CI matrices count.

    >>> parse_shard("2/3")
    (2, 3)
    >>> parse_shard("0/2")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected i/n with 1 <= i <= n (the i-th of n shards), got '0/2'
    """
    index_text, _, count_text = text.partition("/")
    try:
        index, count = int(index_text), int(count_text)
    except ValueError:
        index = count = 0
    if not 1 <= index <= count:
        raise argparse.ArgumentTypeError(f"expected i/n with 1 <= i <= n (the i-th of n "
                                         f"shards), got {text[:40]!r}")
    return index, count


def worker_count(text: str) -> int:
    """An argparse type: how many oracles' queues run at once, a whole number >= 1.

    >>> worker_count("2")
    2
    >>> worker_count("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a whole number of workers >= 1, got '0'
    """
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of workers >= 1, got "
                                         f"{text[:40]!r}")
    return value


def shard_cases(cases, index: int, count: int) -> list:
    """The ``index``-th of ``count`` shards (from 1): the sorted cases dealt round-robin.

    Sorted by :func:`case_order`, each oracle's cases are consecutive, so dealing them in turn
    gives every shard its share of each oracle, within one case, and of the run: the shards of a
    CI matrix take about the same time and each starts every oracle's worker once at most.

    >>> cases = [{"oracle": o, "algorithm": "A", "key": f"{o}{k}"} for o in "ab" for k in range(3)]
    >>> [c["key"] for c in shard_cases(cases, 1, 2)], [c["key"] for c in shard_cases(cases, 2, 2)]
    (['a0', 'a2', 'b1'], ['a1', 'b0', 'b2'])
    """
    return [case for position, case in enumerate(sorted(cases, key=case_order))
            if position % count == index - 1]


def run_queues(cases, run_case, workers: int, on_record, on_start=None,
               stop=lambda record: False) -> None:
    """Run every case with ``run_case(case) -> record``, each oracle's queue in its own thread.

    Each oracle's cases run one after the other in :func:`case_order` (its worker process holds
    one case at a time); up to ``workers`` oracles' queues run at once, the longest first so
    that the last to finish is not a long one started late. The threads only wait on the
    workers' pipes (the work is in the oracles' processes) and hand each record to the calling
    thread, which alone calls ``on_record(case, record)`` and ``stop(record)``: the run's
    bookkeeping (results.json, the SQLite store) stays in one thread. A queue takes its next
    case once its record is handled, so once ``stop(record)`` is true no queue starts another.
    ``on_start(case)`` is called from the queues' threads, one at a time.

    >>> cases = [{"oracle": o, "algorithm": "A", "key": f"{o}{k}"} for o in "ab" for k in range(2)]
    >>> done = []
    >>> run_queues(cases, lambda c: c["key"], 2, lambda case, record: done.append(record))
    >>> sorted(done)
    ['a0', 'a1', 'b0', 'b1']
    """
    queues: dict[str, list] = {}
    for case in sorted(cases, key=case_order):
        queues.setdefault(case_order(case)[0], []).append(case)
    if workers <= 1:                 # in this thread, in case order: a serial run as it was
        for queue in queues.values():
            for case in queue:
                if on_start is not None:
                    on_start(case)
                record = run_case(case)
                on_record(case, record)
                if stop(record):
                    return
        return
    lock, stopping = threading.Lock(), threading.Event()
    # (case, record, handled) from a queue's thread, (None, exception, None) when it raised, and
    # None when it is done.
    handed: SimpleQueue[tuple[Any, Any, threading.Event | None] | None] = SimpleQueue()

    def drain(queue):
        try:
            for case in queue:
                if stopping.is_set():
                    return
                if on_start is not None:
                    with lock:
                        on_start(case)
                handled = threading.Event()
                handed.put((case, run_case(case), handled))
                handled.wait()
        except BaseException as exc:  # handed to the calling thread, which raises it
            handed.put((None, exc, None))
        finally:
            handed.put(None)
    longest_first = sorted(queues.values(), key=lambda queue: -len(queue))
    threads = [threading.Thread(target=drain, args=(queue,), daemon=True,
                                name=f"oracle-queue-{index}")
               for index, queue in enumerate(longest_first)]
    running = 0
    try:
        while threads or running:
            while threads and running < workers:
                threads.pop(0).start()
                running += 1
            item = handed.get()
            if item is None:         # a queue is done: the next may start
                running -= 1
                continue
            case, record, handled = item
            if handled is None:
                raise record
            try:
                on_record(case, record)
                if stop(record):
                    stopping.set()
            finally:
                handled.set()
    except BaseException:            # Ctrl-C, or a queue that raised: start nothing more
        stopping.set()
        raise


def merge_results(folders, out: Path) -> Results:
    """One run from the ``results.json`` of its shards (each folder one shard), with images.

    The shards must come from one commit, hold each case once and, when they say which shard
    they are, make up all n of them. The merged run keeps the first shard's machine, the union
    of the oracles' availability, the latest date and, as its duration, the longest shard's
    (the wall time of the CI matrix); ``run.shards`` lists each shard's own. Images are
    copied under ``out/images`` where the records' relative paths expect them, the saved
    renders under ``out/agreement``, and the agreement across oracles is computed from their
    union (``conformance.recording.agreement``: a scene whose oracles ran in different shards).
    Raises ``ValueError`` with one line on any inconsistency.
    """
    runs: list[tuple[Path, Results]] = []
    cases: list[CaseResult] = []
    seen: dict[str, Path] = {}
    for folder in map(Path, folders):
        results = Results.load(folder / "results.json")    # a ValueError naming the field
        for record in results.cases:
            if record.key in seen:
                raise ValueError(f"case {record.key} is in two shards: {seen[record.key]} "
                                 f"and {folder}")
            seen[record.key] = folder
        runs.append((folder, results))
        cases += results.cases
    if not runs:
        raise ValueError("no shard to merge")
    commits = sorted({results.run.commit for _, results in runs}, key=str)
    if len(commits) > 1:
        raise ValueError(f"the shards come from different commits: {', '.join(map(str, commits))}")
    _check_complete([results.run.shard for _, results in runs])
    first = runs[0][1]
    oracles: dict[str, dict] = {}
    for _, results in runs:
        for name, status in (results.run.oracles or {}).items():
            oracles.setdefault(name, status)
    run = first.run.updated(
        oracles=dict(sorted(oracles.items())),
        date=max(results.run.date or "" for _, results in runs),
        duration_s=max(results.run.duration_s or 0 for _, results in runs),
        shards=[{"folder": str(folder), "shard": results.run.shard,
                 "duration_s": results.run.duration_s,
                 "machine": results.run.machine} for folder, results in runs]).without("shard")
    ordered = tuple(sorted(cases, key=case_order))
    out.mkdir(parents=True, exist_ok=True)
    from conformance.recording.agreement import FOLDER, run_agreement
    for folder, _ in runs:
        for part in ("images", FOLDER):
            if (folder / part).is_dir() and folder.resolve() != out.resolve():
                shutil.copytree(folder / part, out / part, dirs_exist_ok=True)
    # Each shard saw some oracles of a scene: the agreement is computed again from the union of
    # their saved renders (the reference's, the same in every shard, once).
    merged = first.updated(run=run, cases=ordered,
                           agreement=run_agreement(out / FOLDER, ordered))
    merged.write(out / "results.json")
    return merged


def _check_complete(shards: list) -> None:
    """Shards that say "i/n" must be all n of them, once each (else a CI job's cases are lost).

    >>> _check_complete(["1/2", "2/2"])
    >>> _check_complete(["1/3", "3/3"])
    Traceback (most recent call last):
    ...
    ValueError: shard 2/3 is missing
    """
    named = [s for s in shards if s]
    if not named:
        return
    counts = {s.split("/")[1] for s in named}
    if len(counts) > 1 or len(named) != len(shards):
        raise ValueError(f"the folders are not shards of one split: {', '.join(map(str, shards))}")
    count = int(counts.pop())
    for index in range(1, count + 1):
        if f"{index}/{count}" not in named:
            raise ValueError(f"shard {index}/{count} is missing")
    if len(set(named)) != len(named):
        raise ValueError(f"a shard is given twice: {', '.join(named)}")
