"""``conformance report``, ``doctor``, ``hsr-costs`` and ``where``."""
from __future__ import annotations

import os
import sys
from pathlib import Path

from conformance.cli._common import error, results_or_error


def doctor_command(args) -> int:
    """``conformance doctor``: each oracle, available or not here, and why not."""
    from conformance.running.workers import oracle_status
    from oracles import ORACLES, oracle_origin
    for name, status in oracle_status(list(ORACLES)).items():
        origin = oracle_origin(name)
        print(f"{name:<10} {'available' if status['available'] else 'MISSING':<10} "
              f"{status['reason']}" + ("" if origin == "built-in" else f" ({origin})"))
    return 0


def report_parser(commands):
    """The ``report`` subcommand's arguments."""
    from conformance.reporting.accuracy import FORMATS
    report = commands.add_parser("report", help="rebuild the HTML report from results.json, "
                                                "or print its cases as text (--format)")
    report.add_argument("--out", type=Path, default=Path("reports"),
                        help="the folder of results.json, and of the report (reports/)")
    report.add_argument("--format", choices=FORMATS, default=None,
                        help="print every case's value, criterion, band and status, and the "
                             "counts of each algorithm x oracle, instead of writing the HTML")
    report.add_argument("--algorithm", action="append",
                        help="with --format: only this algorithm ID or family (repeatable)")
    report.add_argument("--oracle", action="append",
                        help="with --format: only this oracle's cases (repeatable)")


def report_command(args) -> int:
    """``conformance report``: the HTML rebuilt from DIR/results.json, or with ``--format``
    the accuracy report on stdout."""
    from conformance.recording.healing import check_writable
    from conformance.recording.records import ResultsError
    from conformance.recording.results import Results
    from conformance.reporting.report import write_report
    if args.format is None and (args.algorithm or args.oracle):
        return error("report: --algorithm and --oracle select the cases of --format "
                      "markdown|csv|json; the HTML report holds every case")
    try:
        results = Results.load(args.out / "results.json")
    except ResultsError as exc:
        return error(str(exc))
    if args.format is not None:
        return _accuracy(results, args)
    check_writable(args.out)
    print(f"report: {write_report(results, args.out)}")
    return 0


def _accuracy(results, args) -> int:
    """Print the selected cases of ``results`` in ``args.format``; none selected is an error,
    for a misspelt ID or oracle would otherwise print an empty table that looks like news."""
    from conformance.reporting.accuracy import build, render
    table = build(results, args.algorithm, args.oracle)
    if not table.cases:
        chosen = ", ".join((args.algorithm or []) + (args.oracle or []))
        return error(f"{args.out / 'results.json'}: no case of {chosen}")
    sys.stdout.write(render(table, args.format))
    if args.format == "markdown":
        sys.stdout.write("\n")
    return 0


def hsr_costs_command(args) -> int:
    """Run the HSR-09 benchmark module with pytest, its data written to DIR/hsr_costs.json."""
    import subprocess

    from conformance.reporting.hsr_costs import FILE_NAME
    from conformance.reporting.report import write_report
    root = Path(__file__).resolve().parent.parent
    out = args.out.resolve()
    environment = {**os.environ, "HSR_COSTS_JSON": str(out / FILE_NAME),
                   "MESA_SHADER_CACHE_DISABLE": "true"}
    command = [sys.executable, "-m", "pytest", "tests/benchmarks/test_bench_hsr_costs.py",
               "-m", "benchmark_suite", "-p", "no:cacheprovider", "-q", "-s",
               f"--benchmark-storage=file://{out / 'benchmarks'}"]
    code = subprocess.run(command, cwd=root, env=environment).returncode
    if code != 0:
        return error(f"the HSR-09 benchmark failed (pytest exit code {code})", code)
    results_path = out / "results.json"
    if results_path.exists():
        print(f"report: {write_report(results_or_error(results_path), out)}")
    return 0


def where_command(args) -> int:
    """``conformance where``: each ID's functions, cases, tests and mutants."""
    import json

    from conformance.where import format_place, places
    try:
        found = places(args.algorithm)
    except ValueError as exc:
        return error(str(exc))
    for place in found.values():
        print(json.dumps(place.to_json()) if args.json else format_place(place) + "\n")
    return 0
