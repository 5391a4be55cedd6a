"""The ``conformance`` command: run the suite, compare one scene, check the oracles.

    conformance run [--oracle NAME]... [--algorithm ID]... [--out DIR] [--timeout S] [--resume]
                    [--subject NAME]   (that 3D renderer judged in the reference's place)
    conformance compare SCENE|MESH_FILE --oracle NAME... | --all-oracles [--json] [--timeout S]
                        [--print-scene]
    conformance check SCENE [--json]      (the reference alone: load and render)
    conformance mutants [--only ID]... [--out DIR] [--jobs N] [--timeout S]
    conformance mutants --sample N [--seed S] [--module PATH]   (generated operator mutants)
    conformance doctor
    conformance report [--out DIR]        (rebuild the HTML from DIR/results.json)
    conformance report --format markdown|csv|json [--algorithm ID]... [--oracle NAME]...
    conformance history [--case KEY] [--since REV] [--out DIR]   (trends from DIR/history.sqlite)
    conformance render SCENE --oracle NAME --out FILE   (FILE.png: colour; FILE.npz: all buffers)
    conformance hsr-costs [--out DIR]     (HSR-09 benchmark: DIR/hsr_costs.json, a few minutes)
    conformance merge DIR... --out DIR    (the shards of `run --shard i/n` into one report)
    conformance bisect KEY --good REV --bad REV   (the first commit where the case's status
                                                   changes; --scene S --oracle O for speed)

The commands live beside this module, a few to a module: ``_runs`` (run, merge, history),
``_compares`` (compare, check, render), ``_mutations`` (mutants, bisect), ``_reports`` (report,
doctor, hsr-costs, where); ``_common`` holds what they share.
"""
from __future__ import annotations

from pathlib import Path

from conformance.cli._common import Parser, count, error, seconds
from conformance.cli._compares import check_command, compare_command, render_command, render_parser
from conformance.cli._mutations import bisect_command, bisect_parser, mutants_command
from conformance.cli._reports import (
    doctor_command,
    hsr_costs_command,
    report_command,
    report_parser,
    where_command,
)
from conformance.cli._runs import (
    history_command,
    history_parser,
    merge_command,
    merge_parser,
    run_command,
    scale_out_options,
    scheduler_option,
    tracking_options,
)


def main(argv=None) -> int:
    """The command line: parse ``argv`` (``sys.argv[1:]`` by default), run the command, and
    return its exit status; every failure is one line on stderr.

    >>> main(["run", "--shard", "0/2"])
    Traceback (most recent call last):
    ...
    SystemExit: 2
    """
    parser = Parser(prog="conformance", description=__doc__.split("\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run every case, write DIR/index.html, results.json "
                                          "and conformance-junit.xml")
    run.add_argument("--oracle", action="append", help="only this oracle's cases (repeatable)")
    run.add_argument("--out", type=Path, default=Path("reports"), help="output folder (reports/)")
    run.add_argument("--timeout", type=seconds, default=None,
                     help="seconds allowed for a case's oracle calls, and apart for its "
                          "measurement (default: each oracle's own, measured: "
                          "conformance.running.executor.DEFAULT_TIMEOUTS, 300 for the measurement)")
    run.add_argument("--algorithm", action="append",
                     help="only the cases of this algorithm ID or family (repeatable)")
    run.add_argument("--stop-on-failure", action="store_true",
                     help="end the run at the first failing case")
    run.add_argument("--quiet", action="store_true", help="print only the summary")
    run.add_argument("--in-process", action="store_true",
                     help="run the cases in this process, not in a worker process per oracle: "
                          "no crash containment, a timeout by alarm; for a run that a process "
                          "of its own contains (each mutant's)")
    run.add_argument("--no-cache", action="store_true",
                     help="compute every oracle answer anew, neither reading nor writing the "
                          "oracle cache (.cache/oracle, or $CONFORMANCE_ORACLE_CACHE)")
    run.add_argument("--no-report", action="store_true",
                     help="write results.json only (no HTML, JUnit or history)")
    run.add_argument("--resume", action="store_true",
                     help="keep the cases DIR/results.json measured at this commit (same keys "
                          "and criteria) and run the rest")
    run.add_argument("--subject", metavar="NAME",
                     help="judge this 3D renderer (an oracle's name, built-in or an entry "
                          "point's) instead of the reference: its render in the reference's "
                          "place in the 3D scene cases, against the other oracles")
    run.add_argument("--case-module", action="append", default=[], metavar="MODULE",
                     help="also import this module, which registers cases kept outside the "
                          "package (repeatable)")
    tracking_options(run)
    scale_out_options(run)
    mutants = commands.add_parser("mutants", help="plant the mutant catalogue's bugs in copies "
                                                  "of the reference and run the cases on each")
    mutants.add_argument("--only", action="append",
                         help="only the mutants of this algorithm ID or family (repeatable)")
    mutants.add_argument("--out", type=Path, default=Path("reports"),
                         help="output folder: mutants.json, and the report's mutation pages")
    mutants.add_argument("--jobs", type=int, default=2, help="mutants run at once")
    scheduler_option(mutants)
    mutants.add_argument("--timeout", type=seconds, default=None,
                         help="seconds allowed per case (120; 60 with --sample)")
    mutants.add_argument("--list", action="store_true", help="list the catalogue and stop")
    mutants.add_argument("--quiet", action="store_true", help="print only the summary")
    mutants.add_argument("--new", action="store_true",
                         help="only the mutants that DIR/mutants.json has no record of, or whose "
                              "definition changed since (an incremental run)")
    mutants.add_argument("--changed-since", metavar="REV",
                         help="only the mutants in files of reference_impl/ that differ from "
                              "the commit REV (committed or not): those a change touched")
    mutants.add_argument("--sample", type=count, metavar="N",
                         help="operator mutants instead of the catalogue: N drawn at random "
                              "from every operator mutant of reference_impl/")
    mutants.add_argument("--seed", type=int, default=1,
                         help="the seed of the --sample draw (the same seed, the same draw)")
    mutants.add_argument("--module", metavar="PATH",
                         help="with --sample: draw from this file or folder of reference_impl "
                              "only (a path or a dotted module name)")
    mutants.add_argument("--mutant", action="append", metavar="MUTANT_ID",
                         help="with --sample: only this operator mutant (its id; repeatable), "
                              "e.g. to run a survivor again")
    compare = commands.add_parser("compare", help="one scene against one oracle, or several "
                                                  "(and which of them side with which)")
    compare.add_argument("scene", help="a scene file, the name of one in scenes/, or a mesh "
                                       "file (.ply, .obj, .stl, .off, .glb), framed "
                                       "automatically")
    compare.add_argument("--oracle", action="append",
                         help="a 3D oracle (repeatable: with several, where the reference and "
                              "an oracle disagree, which others side with which)")
    compare.add_argument("--all-oracles", action="store_true",
                         help="every 3D oracle (those missing here are reported and left out)")
    compare.add_argument("--json", action="store_true", help="print one JSON object")
    compare.add_argument("--timeout", type=seconds, default=None,
                         help="seconds allowed for the oracle's render (default: the oracle's "
                              "own, conformance.running.executor.DEFAULT_TIMEOUTS)")
    compare.add_argument("--print-scene", action="store_true",
                         help="a mesh file: print the TOML of the scene it is framed in first")
    check = commands.add_parser("check", help="load and render one scene with the reference only")
    check.add_argument("scene", help="a scene file, the name of one in scenes/, or a mesh file")
    check.add_argument("--json", action="store_true", help="print one JSON object")
    commands.add_parser("doctor", help="say which oracles are available here, and why not")
    report_parser(commands)
    costs = commands.add_parser("hsr-costs", help="HSR-09: time and memory of each hidden-"
                                                  "surface algorithm at 100, 2,500 and 60,000 "
                                                  "polygons (pytest-benchmark, a few minutes)")
    costs.add_argument("--out", type=Path, default=Path("reports"),
                       help="output folder: hsr_costs.json, drawn by the report there")
    history_parser(commands)
    render_parser(commands)
    merge_parser(commands)
    bisect_parser(commands)
    index = commands.add_parser("where", help="an algorithm ID's functions, cases, tests and "
                                              "mutants")
    index.add_argument("algorithm", nargs="+", help="catalogue IDs, such as LIGHT-07")
    index.add_argument("--json", action="store_true", help="print one JSON object an ID")
    args = parser.parse_args(argv)
    from conformance.running.workers import die_with_launcher
    die_with_launcher()
    from conformance.recording.healing import FolderNotWritable
    from conformance.recording.records import ResultsError
    from conformance.recording.store_schema import StoreError
    from conformance.registry import CaseModuleError
    from conformance.running.dask_executor import SchedulerError
    from oracles import OracleEntryPointError
    command = {"run": run_command, "compare": compare_command, "check": check_command,
               "doctor": doctor_command, "report": report_command, "mutants": mutants_command,
               "render": render_command, "history": history_command,
               "hsr-costs": hsr_costs_command, "merge": merge_command, "bisect": bisect_command,
               "where": where_command}[args.command]
    try:
        return command(args)
    except KeyboardInterrupt:
        return error("interrupted", code=130)
    except MemoryError:
        return error("out of memory")
    except (FolderNotWritable, StoreError, CaseModuleError, ResultsError,
            OracleEntryPointError, SchedulerError) as exc:  # each names what is wrong in a line
        return error(str(exc))
    except OSError as exc:       # a file of the tool's own state: name it, and what failed
        where = f"{exc.filename}: " if exc.filename else ""
        return error(f"{args.command}: {where}{exc.strerror or type(exc).__name__}; check that "
                      f"path (its folder, its rights, the space left)")
    except Exception as exc:   # the last guard: one line, never a traceback, for any input
        return error(f"internal error in {args.command}: {type(exc).__name__}: {exc}")
