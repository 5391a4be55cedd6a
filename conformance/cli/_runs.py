"""``conformance run``, ``merge`` and ``history``: a run, its shards joined, its history."""
from __future__ import annotations

import os
from pathlib import Path

from conformance.cli._common import error, locked
from conformance.judging.statuses import FAILING, STATUSES


def run_command(args) -> int:
    """Run the cases into ``args.out``, which stays locked until the report is written too: a
    second run into the same folder is refused at once (conformance.running.runner.FolderBusy)."""
    from conformance.recording.healing import warn
    from oracles import ORACLES, OracleEntryPointError, entry_point_oracles, oracle_class
    for name in args.oracle or []:
        if name not in ORACLES:
            return error(f"unknown oracle {name!r}; known: {', '.join(ORACLES)}")
        oracle_class(name)          # a broken entry point: its one line, before any case
    # An entry point that cannot be loaded has no cases; say so rather than leave it out quietly.
    for name in entry_point_oracles():
        try:
            oracle_class(name)
        except OracleEntryPointError as exc:
            warn(f"{exc}; its cases are left out")
    if args.in_process and args.workers > 1:
        return error("--in-process runs one oracle's queue at a time: leave out --workers")
    if args.scheduler and (args.in_process or args.workers > 1):
        return error("--scheduler runs the cases on a Dask cluster: leave out --in-process "
                      "and --workers")
    if args.subject is not None:
        refused = _subject_problem(args.subject, args.oracle or [])
        if refused:
            return error(refused, code=3 if "not available" in refused else 2)
    return locked(args.out, _run_locked, args)


def _subject_problem(name: str, oracles: list[str]) -> str | None:
    """Why ``--subject name`` cannot be judged (with ``--oracle oracles``), or None."""
    from conformance.running.workers import oracle_status
    from oracles import ORACLES, oracle_class
    if name not in ORACLES:
        return f"--subject: unknown oracle {name!r}; known: {', '.join(ORACLES)}"
    if not callable(getattr(oracle_class(name), "render", None)):
        return f"--subject {name}: a 2D oracle renders no scenes; a subject is a 3D renderer"
    if name in oracles:
        return (f"--subject {name} is judged against the other oracles; leave it out of "
                f"--oracle")
    status = oracle_status([name])[name]
    if not status["available"]:
        return f"--subject {name} is not available: {status['reason']}"
    return None


def _run_locked(args) -> int:
    from conformance.registry import CaseModuleError
    from conformance.running.oracle_cache import cache_dir as oracle_cache_dir
    from conformance.running.progress import Progress
    from conformance.running.runner import run_all
    try:
        with Progress("cases", quiet=args.quiet) as progress:
            results = run_all(args.out, args.oracle, args.timeout, progress=progress,
                              algorithms=args.algorithm, stop_on_failure=args.stop_on_failure,
                              case_modules=args.case_module, resume=args.resume,
                              history=not args.no_report, parallel_oracles=args.workers,
                              shard=args.shard,
                              oracle_cache=None if args.no_cache else oracle_cache_dir(),
                              in_process=args.in_process, subject=args.subject,
                              scheduler=args.scheduler)
    except CaseModuleError as exc:
        return error(str(exc))
    counts = _tally(results)
    if args.no_report:
        print(_summary(counts))
        return 1 if any(counts[s] for s in FAILING) else 0
    index, published = _publish(args, results)
    _record(args, results)           # the run itself is in the store already, case by case
    from reference_impl.errors import one_line
    for change in published.run.changes or []:
        print(one_line(f"{'REGRESSION' if change['regression'] else 'changed'}: "
                       f"{change['key']} {change['before']} -> {change['after']}"))
    return _verdict(args, counts, index, _summary(counts))


def _tally(results) -> dict[str, int]:
    """How many cases of ``results`` (:class:`conformance.recording.results.Results`, or its
    JSON) have each status."""
    from conformance.recording.results import cases_of
    cases = cases_of(results)
    return {s: sum(c.status == s for c in cases) for s in STATUSES}


def _summary(counts) -> str:
    """``"12 pass, 1 fail"``: the statuses that occur, with their counts."""
    return ", ".join(f"{n} {s}" for s, n in counts.items() if n)


def _publish(args, results):
    """The run's changes since the previous run in the folder's store, its report and its JUnit
    file; the path of the report's index page and the results with their changes
    (:class:`conformance.recording.results.Results`)."""
    from conformance.recording.changes import changes_since, previous_statuses
    from conformance.recording.junit import write_junit
    from conformance.recording.results import as_results
    from conformance.recording.store import open_folder_store
    from conformance.reporting.report import write_report
    results = as_results(results)
    connection = open_folder_store(args.out)
    try:
        previous = previous_statuses(connection, results.run)
    finally:
        connection.close()
    results = results.updated(run=results.run.updated(
        changes=changes_since(previous, results)))
    index = write_report(results, args.out)
    write_junit(results, args.out / "conformance-junit.xml")
    return index, results


def _verdict(args, counts, index, summary: str) -> int:
    """Print the summary, the report's path and the regressions; the exit status: 1 when a case
    fails, or a regression does with ``--fail-on-regression``."""
    print(summary)
    print(f"report: {index}")
    regressed = _regressions(args)
    return 1 if any(counts[s] for s in FAILING) or regressed else 0


def tracking_options(run):
    """The ``run`` options of the history: the regressions it fails on."""
    run.add_argument("--fail-on-regression", action="store_true",
                     help="exit non-zero on an accuracy regression (a case worse than in the "
                          "previous run) or a speed regression (a step of a benchmark's "
                          "reference/oracle ratio at the latest benchmarked commit)")
    run.add_argument("--benchmarks", type=Path, default=None,
                     help="pytest-benchmark's saved JSON folder imported into the history "
                          "(default DIR/benchmarks)")
    min_effect_option(run)


def min_effect_option(parser):
    """``--min-effect``: the smallest factor of the reference/oracle ratio counted as a step."""
    from conformance.reporting.trends import MIN_EFFECT
    parser.add_argument("--min-effect", type=float, default=MIN_EFFECT,
                        help=f"smallest factor of the reference/oracle ratio counted as a speed "
                             f"step ({MIN_EFFECT:g}, measured on a loaded 2-core machine; "
                             f"conformance/reporting/trends.py says how)")


def history_parser(commands):
    """The ``history`` subcommand's arguments."""
    history = commands.add_parser("history", help="trends of the cases and benchmarks recorded "
                                                  "in DIR/history.sqlite")
    history.add_argument("--out", type=Path, default=Path("reports"))
    history.add_argument("--case", help="only this case key")
    history.add_argument("--since", help="only the runs from this commit on")
    history.add_argument("--machine", help="only the benchmarks of this host name")
    history.add_argument("--benchmarks", type=Path, default=None,
                         help="import this folder of saved benchmarks first "
                              "(default DIR/benchmarks)")
    min_effect_option(history)


def _record(args, results):
    """The store after a run: the run and its cases were recorded as they ended (run_all's
    ``history``); the saved benchmarks not imported yet are added now."""
    from conformance.recording.store import open_folder_store
    from conformance.recording.store_benchmarks import import_benchmarks
    connection = open_folder_store(args.out)
    try:
        import_benchmarks(connection, args.benchmarks or args.out / "benchmarks")
    finally:
        connection.close()


def _regressions(args) -> bool:
    """Print the regressions of the run just recorded; true when it must fail for them."""
    from conformance.recording.store import open_folder_store
    from conformance.reporting.trends import accuracy_regressions, speed_regressions
    connection = open_folder_store(args.out)
    try:
        accuracy = accuracy_regressions(connection)
        speed = speed_regressions(connection, min_effect=args.min_effect)
    finally:
        connection.close()
    for r in accuracy:
        print(f"ACCURACY REGRESSION: {r['key']} {r['before']} -> {r['after']} ({r['why']}: "
              f"{r['old_value']} -> {r['new_value']})")
    for r in speed:
        print(f"SPEED REGRESSION: {r['group']} vs {r['oracle']} from {r['commit'][:10]}: ratio "
              f"{r['before']:.3g} -> {r['after']:.3g} (x{r['factor']:.2f}, p = {r['p']:.2g})")
    return bool(getattr(args, "fail_on_regression", False) and (accuracy or speed))


def history_command(args) -> int:
    """``conformance history``: trends and regressions from DIR/history.sqlite."""
    from conformance.recording.store import STORE_NAME, open_folder_store
    from conformance.recording.store_benchmarks import import_benchmarks
    from conformance.reporting.trends import format_history
    path = args.out / STORE_NAME
    if not os.path.lexists(path):
        return error(f"{path}: no history recorded yet (run `conformance run --out "
                      f"{args.out}` first)")
    connection = open_folder_store(args.out)
    try:
        import_benchmarks(connection, args.benchmarks or args.out / "benchmarks")
        print(format_history(connection, args.case, args.since, args.machine, args.min_effect))
    except LookupError as exc:
        return error(str(exc).strip("'\""))
    finally:
        connection.close()
    return 0


def scale_out_options(run):
    """The ``run`` options that spread the cases: ``--workers``, ``--shard``,
    ``--scheduler``."""
    from conformance.running.scheduling import parse_shard, worker_count
    run.add_argument("--workers", type=worker_count, default=1,
                     help="oracles whose cases run at once, each in its own worker (1)")
    run.add_argument("--shard", type=parse_shard, default=None, metavar="I/N",
                     help="only the I-th of N parts of the cases (from 1), for a CI matrix; "
                          "`conformance merge` joins the parts")
    scheduler_option(run)


def scheduler_option(parser):
    """``--scheduler``: a Dask scheduler's address, or ``local:N``."""
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="run on the Dask scheduler at ADDRESS (tcp://HOST:8786), or on a "
                             "local cluster of N worker processes (local:N); needs the dask "
                             "extra (conformance.running.dask_executor)")


def merge_parser(commands):
    """The ``merge`` subcommand's arguments."""
    merge = commands.add_parser("merge", help="join the results of `run --shard i/n` into one "
                                              "results.json, report, JUnit and history entry")
    merge.add_argument("shards", nargs="+", type=Path, metavar="DIR",
                       help="the shards' output folders")
    merge.add_argument("--out", type=Path, required=True, help="the merged run's folder")
    tracking_options(merge)


def merge_command(args) -> int:
    """``conformance merge``: the shards' results joined into one run and its report."""
    return locked(args.out, _merge_locked, args)


def _merge_locked(args) -> int:
    from conformance.recording.store import record_run
    from conformance.running.scheduling import merge_results
    try:
        results = merge_results(args.shards, args.out)
    except ValueError as exc:
        return error(str(exc))
    counts = _tally(results)
    record_run(args.out, results, args.benchmarks)    # the shards ran without a store
    index, _ = _publish(args, results)
    return _verdict(args, counts, index, f"merged {len(args.shards)} shards: " + _summary(counts))
