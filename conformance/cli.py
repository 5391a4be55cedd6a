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
"""
from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

from conformance.judging.statuses import FAILING, STATUSES


class _Parser(argparse.ArgumentParser):
    """argparse with its errors in one line (no usage block): what is wrong and where to look.

    Subcommands' parsers are of the same class (``add_subparsers`` makes them so).
    """

    def error(self, message):
        from reference_impl.errors import one_line
        self.exit(2, f"conformance: error: {one_line(f'{self.prog}: {message}')} (see "
                     f"`{self.prog} --help`)\n")


def main(argv=None) -> int:
    """The command line: parse ``argv`` (``sys.argv[1:]`` by default), run the command, and
    return its exit status; every failure is one line on stderr.

    >>> main(["run", "--shard", "0/2"])
    Traceback (most recent call last):
    ...
    SystemExit: 2
    """
    parser = _Parser(prog="conformance", description=__doc__.split("\n")[0])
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
    _tracking_options(run)
    _scale_out_options(run)
    mutants = commands.add_parser("mutants", help="plant the mutant catalogue's bugs in copies "
                                                  "of the reference and run the cases on each")
    mutants.add_argument("--only", action="append",
                         help="only the mutants of this algorithm ID or family (repeatable)")
    mutants.add_argument("--out", type=Path, default=Path("reports"),
                         help="output folder: mutants.json, and the report's mutation pages")
    mutants.add_argument("--jobs", type=int, default=2, help="mutants run at once")
    _scheduler_option(mutants)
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
    _report_parser(commands)
    costs = commands.add_parser("hsr-costs", help="HSR-09: time and memory of each hidden-"
                                                  "surface algorithm at 100, 2,500 and 60,000 "
                                                  "polygons (pytest-benchmark, a few minutes)")
    costs.add_argument("--out", type=Path, default=Path("reports"),
                       help="output folder: hsr_costs.json, drawn by the report there")
    _history_parser(commands)
    _render_parser(commands)
    _merge_parser(commands)
    _bisect_parser(commands)
    index = commands.add_parser("where", help="an algorithm ID's functions, cases, tests and "
                                              "mutants")
    index.add_argument("algorithm", nargs="+", help="catalogue IDs, such as LIGHT-07")
    index.add_argument("--json", action="store_true", help="print one JSON object an ID")
    args = parser.parse_args(argv)
    from conformance.running.workers import die_with_launcher
    die_with_launcher()
    from conformance.recording.healing import FolderNotWritable
    from conformance.recording.records import ResultsError
    from conformance.recording.store import StoreError
    from conformance.registry import CaseModuleError
    from conformance.running.dask_executor import SchedulerError
    from oracles import OracleEntryPointError
    command = {"run": _run, "compare": _compare, "check": _check, "doctor": _doctor,
               "report": _report, "mutants": _mutants, "render": _render,
               "history": _history, "hsr-costs": _hsr_costs, "merge": _merge,
               "bisect": _bisect, "where": _where}[args.command]
    try:
        return command(args)
    except KeyboardInterrupt:
        return _error("interrupted", code=130)
    except MemoryError:
        return _error("out of memory")
    except (FolderNotWritable, StoreError, CaseModuleError, ResultsError,
            OracleEntryPointError, SchedulerError) as exc:  # each names what is wrong in a line
        return _error(str(exc))
    except OSError as exc:       # a file of the tool's own state: name it, and what failed
        where = f"{exc.filename}: " if exc.filename else ""
        return _error(f"{args.command}: {where}{exc.strerror or type(exc).__name__}; check that "
                      f"path (its folder, its rights, the space left)")
    except Exception as exc:   # the last guard: one line, never a traceback, for any input
        return _error(f"internal error in {args.command}: {type(exc).__name__}: {exc}")


def seconds(text: str) -> float:
    """An argparse type: a finite number of seconds, greater than 0.

    >>> seconds("2.5")
    2.5
    >>> seconds("nan")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a finite number of seconds > 0, got 'nan'
    """
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite number of seconds > 0, got "
                                         f"{text[:40]!r}")
    return value


def _run(args) -> int:
    """Run the cases into ``args.out``, which stays locked until the report is written too: a
    second run into the same folder is refused at once (conformance.running.runner.FolderBusy)."""
    from conformance.recording.healing import warn
    from oracles import ORACLES, OracleEntryPointError, entry_point_oracles, oracle_class
    for name in args.oracle or []:
        if name not in ORACLES:
            return _error(f"unknown oracle {name!r}; known: {', '.join(ORACLES)}")
        oracle_class(name)          # a broken entry point: its one line, before any case
    # An entry point that cannot be loaded has no cases; say so rather than leave it out quietly.
    for name in entry_point_oracles():
        try:
            oracle_class(name)
        except OracleEntryPointError as exc:
            warn(f"{exc}; its cases are left out")
    if args.in_process and args.workers > 1:
        return _error("--in-process runs one oracle's queue at a time: leave out --workers")
    if args.scheduler and (args.in_process or args.workers > 1):
        return _error("--scheduler runs the cases on a Dask cluster: leave out --in-process "
                      "and --workers")
    if args.subject is not None:
        refused = _subject_problem(args.subject, args.oracle or [])
        if refused:
            return _error(refused, code=3 if "not available" in refused else 2)
    return _locked(args.out, _run_locked, args)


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


def _locked(out: Path, work, *arguments) -> int:
    """``work(*arguments)`` with the output folder ``out`` locked: a second command writing into
    the same folder is refused at once (conformance.running.runner.FolderBusy), with its one
    line."""
    from conformance.running.runner import FolderBusy, folder_lock
    try:
        with folder_lock(out):
            return work(*arguments)
    except FolderBusy as exc:
        return _error(str(exc))


def _run_locked(args) -> int:
    from conformance.recording.history import append_history, read_history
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
        return _error(str(exc))
    counts = _tally(results)
    if args.no_report:
        print(_summary(counts))
        return 1 if any(counts[s] for s in FAILING) else 0
    # A resumed run whose line is in the history already (killed after writing it, or resumed
    # once complete) is the same run: compared with the run before it, and not appended twice.
    run = results["run"]
    history = read_history(args.out / "history.jsonl")
    before = [h for h in history if (h.get("commit"), h.get("date")) != (run["commit"],
                                                                          run["date"])]
    index = _publish(args, results, before[-1] if before else None)
    _record(args, results)           # the run itself is in the store already, case by case
    if len(before) == len(history):
        append_history(results, args.out / "history.jsonl")
    from reference_impl.errors import one_line
    for change in results["run"]["changes"]:
        print(one_line(f"{'REGRESSION' if change['regression'] else 'changed'}: "
                       f"{change['key']} {change['before']} -> {change['after']}"))
    return _verdict(args, counts, index, _summary(counts))


def _tally(results) -> dict[str, int]:
    """How many cases of ``results`` have each status."""
    return {s: sum(c["status"] == s for c in results["cases"]) for s in STATUSES}


def _summary(counts) -> str:
    """``"12 pass, 1 fail"``: the statuses that occur, with their counts."""
    return ", ".join(f"{n} {s}" for s, n in counts.items() if n)


def _publish(args, results, previous) -> Path:
    """The run's changes since ``previous`` (the history line before it, or None), its report
    and its JUnit file; the path of the report's index page."""
    from conformance.recording.history import changes_since
    from conformance.recording.junit import write_junit
    from conformance.reporting.report import write_report
    results["run"]["changes"] = changes_since(previous, results)
    index = write_report(results, args.out)
    write_junit(results, args.out / "conformance-junit.xml")
    return index


def _verdict(args, counts, index, summary: str) -> int:
    """Print the summary, the report's path and the regressions; the exit status: 1 when a case
    fails, or a regression does with ``--fail-on-regression``."""
    print(summary)
    print(f"report: {index}")
    regressed = _regressions(args)
    return 1 if any(counts[s] for s in FAILING) or regressed else 0


def _load_and_render(name: str, lit_and_unlit: bool):
    """(scene, reference, unlit reference or None, the TOML of a mesh file's scene or None), or
    a one-line error message."""
    from conformance.judging.compare import unlit
    from conformance.mesh_scene import is_mesh_file, mesh_scene
    from conformance.scenes import scene_path
    from reference_impl.errors import InvalidInputError, one_line
    from reference_impl.pipeline import render
    from reference_impl.scene.loader import SceneError, load_scene
    text = None
    path = Path(name) if is_mesh_file(name) else scene_path(name)
    try:
        if is_mesh_file(name):
            scene, text = mesh_scene(path)
        else:
            scene = load_scene(path)
    except SceneError as exc:
        return str(exc)
    except (RecursionError, MemoryError) as exc:
        return f"{one_line(os.fspath(path), 200)}: {type(exc).__name__} while loading"
    try:
        reference = render(scene)
        return scene, reference, render(unlit(scene)) if lit_and_unlit else None, text
    except (SceneError, InvalidInputError) as exc:
        return str(exc)
    except MemoryError:
        return f"{scene.source}: render: out of memory"


def _compare(args) -> int:
    """One scene (or mesh file) against one oracle, or several, judged as the run judges its
    cases; with several, where the reference and an oracle disagree, which oracles side with
    which (``conformance.recording.agreement``)."""
    from oracles import ORACLES, get_oracle
    names = list(dict.fromkeys(args.oracle or []))
    for name in names:
        if name not in ORACLES:
            return _error(f"unknown oracle {name!r}; known: {', '.join(ORACLES)}")
        if not hasattr(get_oracle(name), "render"):
            return _error(f"oracle {name!r} is a 2D oracle and renders no scenes")
    if args.all_oracles:
        from conformance.recording.agreement import ordered
        names = [n for n in ordered(ORACLES) if hasattr(get_oracle(n), "render")]
    if not names:
        return _error("compare: expected --oracle NAME (repeatable) or --all-oracles")
    loaded = _load_and_render(args.scene, lit_and_unlit=True)
    if isinstance(loaded, str):
        return _error(loaded)
    scene, reference, unlit_reference, scene_text = loaded
    if args.print_scene and scene_text is not None and not args.json:
        print(scene_text)
    if len(names) == 1:
        code, result, judged, _ = _compare_one(args, names[0], scene, reference,
                                               unlit_reference)
        if judged is None:
            return _error(result["reason"], code=code)
        if scene_text is not None:
            result["scene_toml"] = scene_text
        _print_comparison(args, result, judged)
        return code
    return _compare_several(args, names, scene, reference, unlit_reference, scene_text)


def _compare_one(args, name: str, scene, reference, unlit_reference):
    """``name``'s render of the scene, measured and judged: (exit status, the result object,
    the judgement, the render), or (exit status, {"status", "reason"}, None, None) where the
    oracle gave no render to judge."""
    from conformance.judging.compare import judge, measure, visibility_level
    from conformance.judging.statuses import CRASH, NOT_SUPPORTED, SKIPPED
    from conformance.running.executor import LocalExecutor, default_timeout
    from oracles import get_oracle
    # The oracle renders in a worker process, stopped after --timeout seconds: a hanging or
    # crashing renderer costs one line, never the command.
    kind, value = LocalExecutor().render(name, scene, args.timeout or default_timeout(name))
    failed = {"unavailable": (3, SKIPPED, f"oracle {name} is not available: {value}"),
              "not-supported": (4, NOT_SUPPORTED,
                                f"{scene.source}: not supported by {name}: {value}")}
    if kind != "ok":
        code, status, reason = failed.get(kind, (5, CRASH, f"{scene.source}: oracle {name}: "
                                                           f"{value}"))
        return code, {"oracle": name, "status": status, "reason": reason}, None, None
    # An oracle that lights with the course's model is compared with the lit reference; one that
    # only draws base colours (pyrender's FLAT) with the unlit one.
    lit = "lit-color" in get_oracle(name).capabilities
    try:
        measured = measure(scene, name, reference, value, None if lit else unlit_reference)
    except Exception as exc:       # a render of the wrong shape or type from the oracle
        return 5, {"oracle": name, "status": CRASH,
                   "reason": f"{scene.source}: compare: the {name} render cannot be compared "
                             f"({type(exc).__name__}: {exc})"}, None, None
    judged = judge(scene, name, measured)
    result: dict = {"scene": scene.name, "oracle": name, "status": judged.status,
                    "color_reference": "lit" if lit else "unlit",
                    "visibility_level": visibility_level(reference, value),
                    "checks": judged.to_json()}
    for metric, number in measured.metrics.items():
        group, field = metric.split(".", 1)
        result.setdefault(group, {})[field] = number
    return (1 if judged.status in FAILING else 0), result, judged, value


def _print_comparison(args, result: dict, judged) -> None:
    """One oracle's comparison: its JSON object, or its lines."""
    from conformance.recording import jsonsafe
    if args.json:
        print(jsonsafe.dumps(result, indent=1))
        return
    for group in ("silhouette", "ids", "depth", "color", "pixels"):
        print(f"{group:<11}" + "  ".join(f"{k}={v:.4g}" for k, v in result[group].items()))
    print(f"visibility {result['visibility_level']}")
    for check, verdict in judged.verdicts:
        shown = verdict.value if isinstance(verdict.value, (int, float)) else math.nan
        print(f"{check.name:<15}{verdict.status:<17}{check.metric} = "
              f"{shown:.6g} ({check.criterion.text()})"
              + (f": {verdict.reason}" if verdict.reason else ""))
    print(f"status     {judged.status}")


def _compare_several(args, names, scene, reference, unlit_reference, scene_text) -> int:
    """Every oracle of ``names`` against the reference, then the agreement of all their renders:
    for each oracle the splits where it leaves the reference's camp (``sides``), and the
    renderer x renderer matrix. An oracle without a render (missing here, a feature it lacks,
    a crash) is reported and left out of the agreement. Exit status 1 when an oracle fails, 5
    when none fails and one crashed, else 0."""
    from conformance.judging.statuses import CRASH, FAIL, worst_status
    from conformance.recording import jsonsafe
    from conformance.recording.agreement import REFERENCE, oracle_sides, scene_agreement
    results, renders, judgements = {}, {REFERENCE: reference}, {}
    for name in names:
        _, result, judged, render = _compare_one(args, name, scene, reference, unlit_reference)
        result.pop("scene", None)
        results[name] = result
        if judged is not None:
            renders[name], judgements[name] = render, judged
    agreement = scene_agreement(renders) if len(renders) > 1 else None
    for name, result in results.items():
        if name in judgements:
            result["sides"] = oracle_sides(agreement, name) if agreement else []
    statuses = [result["status"] for result in results.values()]
    status = worst_status(statuses)
    out: dict = {"scene": scene.name, "status": status, "oracles": results,
                 "agreement": agreement}
    if scene_text is not None:
        out["scene_toml"] = scene_text
    if args.json:
        print(jsonsafe.dumps(out, indent=1))
    else:
        for name, result in results.items():
            print(f"== {name}: {result['status']}")
            if name in judgements:
                _print_comparison(args, result, judgements[name])
                for side in result["sides"]:
                    print(f"sides      {side['line']}")
            else:
                print(f"reason     {result['reason']}")
        if agreement:
            _print_agreement(agreement)
        print(f"status     {status}")
    return 1 if FAIL in statuses else 5 if CRASH in statuses else 0


def _print_agreement(agreement: dict) -> None:
    """The renderer x renderer matrix and every split, as lines."""
    names = agreement["names"]
    width = max(len(name) for name in names) + 2
    print(f"agreement  {agreement['pixels']} px where some renderer differs from the reference "
          f"({agreement['level']} level)")
    print(" " * (11 + width) + "".join(f"{name:>{width}}" for name in names))
    for name, row in zip(names, agreement["counts"]):
        print(" " * 11 + f"{name:<{width}}" + "".join(f"{count:>{width}}" for count in row))
    for split in agreement["splits"]:
        print(f"split      {split['line']}")


def _check(args) -> int:
    """The reference alone: the scene loads and renders, and what the render holds."""
    import numpy as np

    from conformance.recording import jsonsafe
    from reference_impl.scene.graph import instances
    loaded = _load_and_render(args.scene, lit_and_unlit=False)
    if isinstance(loaded, str):
        return _error(loaded)
    scene, reference, _, _ = loaded
    found = instances(scene)
    hit = np.isfinite(reference.depth)
    result = {"scene": scene.name, "width": scene.width, "height": scene.height,
              "instances": len(found),
              "triangles": sum(len(scene.meshes[i.mesh].faces) for i in found),
              "covered_pixels": int(reference.coverage.sum()),
              "depth_min": float(reference.depth[hit].min()) if hit.any() else None,
              "depth_max": float(reference.depth[hit].max()) if hit.any() else None,
              "color_min": float(reference.color.min()), "color_max": float(reference.color.max())}
    if args.json:
        print(jsonsafe.dumps(result, indent=1))
    else:
        print("  ".join(f"{k}={v}" for k, v in result.items()))
    return 0


def count(text: str) -> int:
    """An argparse type: a whole number > 0.

    >>> count("30")
    30
    >>> count("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a whole number > 0, got '0'
    """
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a whole number > 0, got {text[:40]!r}")
    return value


def _mutants(args) -> int:
    if args.sample is not None or args.module or args.mutant:
        return _operator_mutants(args)
    from conformance.mutation.mutants import catalogue, changed_files
    args.timeout = args.timeout or 120.0
    mutants = [m for m in catalogue()
               if not args.only or m.algorithm in args.only or m.family in args.only]
    if args.changed_since:
        try:
            changed = changed_files(args.changed_since)
        except ValueError as exc:
            return _error(str(exc))
        mutants = [m for m in mutants if m.file in changed]
        if not mutants:
            print(f"no catalogue mutant lies in a file changed since {args.changed_since}")
            return 0
    if args.new:
        from conformance.mutation.mutants import recorded
        known = recorded(args.out / "mutants.json")
        mutants = [m for m in mutants if known.get(m.id) != m]
    if args.list:
        for mutant in mutants:
            print(f"{mutant.algorithm:<8} {mutant.id:<36} {mutant.description}")
        return 0
    if not mutants:
        return _error(f"no mutant of {', '.join(args.only)} in the catalogue")
    # The mutants' own runs write into their copies; this folder gets mutants.json and the
    # report, so a `conformance run` into it must not write at the same time.
    return _locked(args.out, _mutants_locked, args, mutants)


def _mutants_locked(args, mutants) -> int:

    from conformance.mutation.mutants import run_mutants
    from conformance.reporting.report import write_report
    from conformance.running.progress import Progress
    with Progress("mutants", quiet=args.quiet) as progress:
        result = run_mutants(mutants, args.out, args.timeout, args.jobs, progress=progress,
                             keep_others=bool(args.only) or args.new, scheduler=args.scheduler)
    total = result["summary"]["all"]
    for family, tally in result["summary"]["families"].items():
        print(f"{family:<6} {tally['killed']}/{tally['total']} killed"
              + (f" ({tally['equivalent']} equivalent)" if tally["equivalent"] else ""))
    print(f"mutation score: {total['killed']}/{total['total']} killed in "
          f"{result['duration_s']:g} s")
    results_path = args.out / "results.json"
    if results_path.exists():
        print(f"report: {write_report(_results_or_error(results_path), args.out)}")
    stale = [r["id"] for r in result["mutants"] if r["status"] == "stale"]
    if stale:
        return _error(f"stale mutants (their text no longer occurs once): {', '.join(stale)}")
    return 0


def _operator_mutants(args) -> int:
    """``mutants --sample N``: a seeded draw of the generated operator mutants."""
    from conformance.mutation.operator_mutants import draw, generate
    from conformance.mutation.operator_run import CASE_TIMEOUT_S
    args.timeout = args.timeout or CASE_TIMEOUT_S
    if args.sample is None:
        return _error("--module and --mutant need --sample N (operator mutants are drawn)")
    try:
        everything = generate(module=args.module)
        population = [m for m in everything
                      if (not args.only or set(args.only) & {*m.algorithms, *m.families})
                      and (not args.mutant or m.id in args.mutant)]
        if args.changed_since:
            from conformance.mutation.mutants import changed_files
            changed = changed_files(args.changed_since)
            population = [m for m in population if m.file in changed]
    except ValueError as exc:
        return _error(str(exc))
    if not population:
        from conformance.mutation.operator_mutants import load_data
        name = str(args.module or "")
        why = load_data()["unmapped"].get(name if name.endswith(".py") else
                                          name.replace(".", "/") + ".py")
        return _error("no operator mutant matches --module, --mutant and --only"
                      + (f" ({args.module} maps to no ID: {why})" if why else ""))
    drawn = draw(population, args.sample, args.seed)
    if args.list:
        for mutant in drawn:
            print(f"{mutant.id}  {','.join(mutant.algorithms):<18} {mutant.describe()}")
        return 0
    return _locked(args.out, _operator_mutants_locked, args, drawn, len(population),
                   {m.id for m in everything})


def _operator_mutants_locked(args, drawn, population: int, current: set[str]) -> int:
    import json

    from conformance.mutation.operator_mutants import load_data
    from conformance.mutation.operator_run import run_sample, with_known_equivalents
    from conformance.reporting.report import write_report
    from conformance.running.progress import Progress
    with Progress("mutants", quiet=args.quiet) as progress:
        result = run_sample(drawn, args.out, sample=args.sample, seed=args.seed,
                            population=population, timeout=args.timeout, jobs=args.jobs,
                            progress=progress, module=args.module,
                            update=bool(args.mutant), current=current,
                            scheduler=args.scheduler)
    # As the report shows it: survivors listed as equivalent since the run counted so.
    result = with_known_equivalents(result, load_data()["equivalent"])
    for algorithm, tally in result["summary"]["algorithms"].items():
        if tally["total"]:
            low, high = tally["interval"]
            print(f"{algorithm:<9} {tally['killed']}/{tally['total']} killed "
                  f"(95% {low:.0%}-{high:.0%})")
    for record in result["mutants"]:
        if record["status"] not in ("killed", "equivalent"):
            print(f"{record['status']}: {record['id']} {','.join(record['algorithms'])} "
                  f"{record['where']} {record['before']!r} -> {record['after']!r} in "
                  f"`{record['source']}` {record['reason']}"[:240])
    total = result["summary"]["all"]
    interval = total["interval"] or [0.0, 0.0]
    print(f"operator mutants: {total['killed']}/{total['total']} killed "
          f"(95% {interval[0]:.0%}-{interval[1]:.0%}; {total['equivalent']} equivalent) of "
          f"{len(result['mutants'])} drawn from {result['population']}, seed {result['seed']}, in "
          f"{result['duration_s']:g} s ({result['seconds_per_judged']} s a mutant)")
    results_path = args.out / "results.json"
    if results_path.exists():
        print(f"report: {write_report(json.loads(results_path.read_text()), args.out)}")
    stale = [r["id"] for r in result["mutants"] if r["status"] == "stale"]
    if stale:
        return _error(f"stale operator mutants (their text no longer matches): "
                      f"{', '.join(stale)}")
    return 0


def _doctor(args) -> int:
    from conformance.running.workers import oracle_status
    from oracles import ORACLES, oracle_origin
    for name, status in oracle_status(list(ORACLES)).items():
        origin = oracle_origin(name)
        print(f"{name:<10} {'available' if status['available'] else 'MISSING':<10} "
              f"{status['reason']}" + ("" if origin == "built-in" else f" ({origin})"))
    return 0


def _report_parser(commands):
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


def _report(args) -> int:
    from conformance.recording.healing import check_writable
    from conformance.recording.records import ResultsError, read_results
    from conformance.reporting.report import write_report
    if args.format is None and (args.algorithm or args.oracle):
        return _error("report: --algorithm and --oracle select the cases of --format "
                      "markdown|csv|json; the HTML report holds every case")
    try:
        results = read_results(args.out / "results.json")
    except ResultsError as exc:
        return _error(str(exc))
    if args.format is not None:
        return _accuracy(results, args)
    check_writable(args.out)
    print(f"report: {write_report(results, args.out)}")
    return 0


def _accuracy(results: dict, args) -> int:
    """Print the selected cases of ``results`` in ``args.format``; none selected is an error,
    for a misspelt ID or oracle would otherwise print an empty table that looks like news."""
    from conformance.reporting.accuracy import build, render
    table = build(results, args.algorithm, args.oracle)
    if not table.cases:
        chosen = ", ".join((args.algorithm or []) + (args.oracle or []))
        return _error(f"{args.out / 'results.json'}: no case of {chosen}")
    sys.stdout.write(render(table, args.format))
    if args.format == "markdown":
        sys.stdout.write("\n")
    return 0


def _results_or_error(path: Path) -> dict:
    """``path``'s results, checked; a :class:`conformance.recording.records.ResultsError` (one line,
    naming the file and the field) otherwise, which :func:`main` prints."""
    from conformance.recording.records import read_results
    return read_results(path)


def _render_parser(commands):
    render = commands.add_parser("render", help="render one scene through one renderer (or the "
                                                "reference) into a PNG or an .npz")
    render.add_argument("scene", help="a scene file, or the name of one in scenes/")
    render.add_argument("--oracle", required=True,
                        help="a 3D oracle's name, or 'reference' for this project's pipeline")
    render.add_argument("--out", type=Path, required=True,
                        help="FILE.png (colour) or FILE.npz (color, depth, ids)")


def _render(args) -> int:
    import numpy as np

    from conformance.reporting.images import encode_png, to_rgb8
    from conformance.scenes import scene_path
    from oracles import ORACLES, NotSupported, get_oracle
    from reference_impl.errors import InvalidInputError
    from reference_impl.pipeline import render
    from reference_impl.scene.loader import SceneError, load_scene
    if args.out.suffix not in (".png", ".npz"):
        return _error(f"{args.out}: the output must end in .png or .npz")
    refused = output_file_problem(args.out)
    if refused:
        return _error(refused)
    if args.oracle != "reference" and args.oracle not in ORACLES:
        return _error(f"unknown oracle {args.oracle!r}; known: reference, {', '.join(ORACLES)}")
    try:
        scene = load_scene(scene_path(args.scene))
        if args.oracle == "reference":
            result = render(scene)
        else:
            oracle = get_oracle(args.oracle)
            if not hasattr(oracle, "render"):
                return _error(f"oracle {args.oracle!r} is a 2D oracle and renders no scenes")
            ok, why = oracle.available()
            if not ok:
                return _error(f"oracle {args.oracle} is not available: {why}", code=3)
            result = oracle.render(scene)
    except (SceneError, InvalidInputError) as exc:
        return _error(str(exc))
    except NotSupported as exc:
        return _error(f"not supported by {args.oracle}: {exc}", code=4)
    import io

    from conformance.recording.healing import write_bytes_atomically
    if args.out.suffix == ".png":
        data = encode_png(to_rgb8(result.color))
    else:
        buffer = io.BytesIO()
        np.savez_compressed(buffer, color=result.color, depth=result.depth, ids=result.ids)
        data = buffer.getvalue()
    try:
        write_bytes_atomically(data, args.out)
    except OSError as exc:
        return _error(f"{args.out}: cannot write the file ({exc.strerror or exc}); choose "
                      f"another --out")
    print(f"{args.out}: {result.color.shape[1]}x{result.color.shape[0]} from {args.oracle}")
    return 0


def output_file_problem(out: Path) -> str | None:
    """Why ``render`` may not write ``out``, or None: it writes a new or a regular file, in a
    folder that exists already (a typo must not make a tree of folders, nor write onto a
    device or replace a directory).

    >>> output_file_problem(Path("out.png")) is None
    True
    >>> output_file_problem(Path("no/such/folder/out.png"))
    'no/such/folder/out.png: the folder no/such/folder does not exist (from no on); make it first'
    >>> output_file_problem(Path("/dev/null"))
    '/dev/null: not a regular file (a device, a folder or a pipe); choose a file name'
    """
    if out.exists() and not out.is_file():
        return f"{out}: not a regular file (a device, a folder or a pipe); choose a file name"
    parent = out.parent
    if not parent.is_dir():
        if os.path.lexists(parent):
            return f"{out}: {parent} is not a folder; choose another --out"
        missing = parent
        while not os.path.lexists(missing.parent) and missing.parent != missing:
            missing = missing.parent
        since = f" (from {missing} on)" if missing != parent else ""
        return f"{out}: the folder {parent} does not exist{since}; make it first"
    return None


def _tracking_options(run):
    run.add_argument("--fail-on-regression", action="store_true",
                     help="exit non-zero on an accuracy regression (a case worse than in the "
                          "previous run) or a speed regression (a step of a benchmark's "
                          "reference/oracle ratio at the latest benchmarked commit)")
    run.add_argument("--benchmarks", type=Path, default=None,
                     help="pytest-benchmark's saved JSON folder imported into the history "
                          "(default DIR/benchmarks)")
    _min_effect_option(run)


def _min_effect_option(parser):
    from conformance.reporting.trends import MIN_EFFECT
    parser.add_argument("--min-effect", type=float, default=MIN_EFFECT,
                        help=f"smallest factor of the reference/oracle ratio counted as a speed "
                             f"step ({MIN_EFFECT:g}, measured on a loaded 2-core machine; "
                             f"conformance/reporting/trends.py says how)")


def _history_parser(commands):
    history = commands.add_parser("history", help="trends of the cases and benchmarks recorded "
                                                  "in DIR/history.sqlite")
    history.add_argument("--out", type=Path, default=Path("reports"))
    history.add_argument("--case", help="only this case key")
    history.add_argument("--since", help="only the runs from this commit on")
    history.add_argument("--machine", help="only the benchmarks of this host name")
    history.add_argument("--benchmarks", type=Path, default=None,
                         help="import this folder of saved benchmarks first "
                              "(default DIR/benchmarks)")
    _min_effect_option(history)


def _record(args, results):
    """The store after a run: the run and its cases were recorded as they ended (run_all's
    ``history``); the saved benchmarks not imported yet are added now."""
    from conformance.recording.store import import_benchmarks, open_folder_store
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


def _history(args) -> int:
    from conformance.recording.store import STORE_NAME, import_benchmarks, open_folder_store
    from conformance.reporting.trends import format_history
    path = args.out / STORE_NAME
    if not os.path.lexists(path):
        return _error(f"{path}: no history recorded yet (run `conformance run --out "
                      f"{args.out}` first)")
    connection = open_folder_store(args.out)
    try:
        import_benchmarks(connection, args.benchmarks or args.out / "benchmarks")
        print(format_history(connection, args.case, args.since, args.machine, args.min_effect))
    except LookupError as exc:
        return _error(str(exc).strip("'\""))
    finally:
        connection.close()
    return 0


def _hsr_costs(args) -> int:
    """Run the HSR-09 benchmark module with pytest, its data written to DIR/hsr_costs.json."""
    import os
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
        return _error(f"the HSR-09 benchmark failed (pytest exit code {code})", code)
    results_path = out / "results.json"
    if results_path.exists():
        print(f"report: {write_report(_results_or_error(results_path), out)}")
    return 0


def _scale_out_options(run):
    from conformance.running.scheduling import parse_shard, worker_count
    run.add_argument("--workers", type=worker_count, default=1,
                     help="oracles whose cases run at once, each in its own worker (1)")
    run.add_argument("--shard", type=parse_shard, default=None, metavar="I/N",
                     help="only the I-th of N parts of the cases (from 1), for a CI matrix; "
                          "`conformance merge` joins the parts")
    _scheduler_option(run)


def _scheduler_option(parser):
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="run on the Dask scheduler at ADDRESS (tcp://HOST:8786), or on a "
                             "local cluster of N worker processes (local:N); needs the dask "
                             "extra (conformance.running.dask_executor)")


def _merge_parser(commands):
    merge = commands.add_parser("merge", help="join the results of `run --shard i/n` into one "
                                              "results.json, report, JUnit and history entry")
    merge.add_argument("shards", nargs="+", type=Path, metavar="DIR",
                       help="the shards' output folders")
    merge.add_argument("--out", type=Path, required=True, help="the merged run's folder")
    _tracking_options(merge)


def _merge(args) -> int:
    return _locked(args.out, _merge_locked, args)


def _merge_locked(args) -> int:
    from conformance.recording.history import append_history, read_history
    from conformance.recording.store import record_run
    from conformance.running.scheduling import merge_results
    try:
        results = merge_results(args.shards, args.out)
    except ValueError as exc:
        return _error(str(exc))
    counts = _tally(results)
    history = read_history(args.out / "history.jsonl")
    index = _publish(args, results, history[-1] if history else None)
    record_run(args.out, results, args.benchmarks)    # the shards ran without a store
    append_history(results, args.out / "history.jsonl")
    return _verdict(args, counts, index, f"merged {len(args.shards)} shards: " + _summary(counts))


def _bisect_parser(commands):
    bisect = commands.add_parser("bisect", help="the first commit between --good and --bad "
                                                "where a case's status changes, or where the "
                                                "reference's render time steps (--scene)")
    bisect.add_argument("key", nargs="?", help="the case's key (as in results.json)")
    bisect.add_argument("--good", required=True, help="a commit where all was well")
    bisect.add_argument("--bad", default="HEAD", help="a later commit that differs (HEAD)")
    bisect.add_argument("--algorithm", help="the case's algorithm ID, where this checkout no "
                                            "longer has the case (read from it otherwise)")
    bisect.add_argument("--oracle", help="the case's oracle, likewise; for --scene, the oracle "
                                         "whose render time the reference's is divided by")
    bisect.add_argument("--scene", help="bisect a speed step instead: the reference/oracle "
                                        "render-time ratio on this suite scene")
    from conformance.mutation.bisect import ROUNDS
    bisect.add_argument("--rounds", type=int, default=ROUNDS,
                        help=f"timed renders of each side a commit, for --scene ({ROUNDS})")
    bisect.add_argument("--timeout", type=seconds, default=900.0,
                        help="seconds allowed for one commit's probe (900)")
    _min_effect_option(bisect)


def _bisect(args) -> int:
    from conformance.mutation.bisect import bisect, case_probe, describe, speed_probe
    root = Path(__file__).resolve().parent.parent
    if args.scene:
        if not args.oracle or args.key:
            return _error("bisect --scene SCENE --oracle NAME: a scene and an oracle, no case key")
        probe = speed_probe(args.scene, args.oracle, max(2, args.rounds), args.timeout)
    else:
        if not args.key:
            return _error("bisect: give a case key, or --scene and --oracle for a speed step")
        algorithm, oracle = args.algorithm, args.oracle
        if not (algorithm and oracle):
            from conformance.registry import find_case
            try:
                found = find_case(args.key)
            except KeyError:
                return _error(f"bisect: no case {args.key!r} in this checkout; give its "
                              f"--algorithm and --oracle")
            algorithm, oracle = algorithm or found.algorithm, oracle or found.oracle
        probe = case_probe(args.key, algorithm, oracle, args.timeout)
    try:
        changed, before = bisect(root, args.good, args.bad, probe, speed=bool(args.scene),
                                 min_effect=args.min_effect)
    except ValueError as exc:
        return _error(f"bisect: {exc}")
    print(describe(changed, before, bool(args.scene), args.min_effect))
    return 0


def _where(args) -> int:
    import json

    from conformance.where import format_place, places
    try:
        found = places(args.algorithm)
    except ValueError as exc:
        return _error(str(exc))
    for place in found.values():
        print(json.dumps(place.to_json()) if args.json else format_place(place) + "\n")
    return 0


def _error(message: str, code: int = 2) -> int:
    """One line on stderr: control characters escaped, the length capped."""
    from reference_impl.errors import one_line
    print(f"conformance: error: {one_line(message)}", file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main())
