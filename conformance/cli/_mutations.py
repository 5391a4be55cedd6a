"""``conformance mutants`` (the catalogue and ``--sample``) and ``conformance bisect``."""
from __future__ import annotations

from pathlib import Path

from conformance.cli._common import error, locked, results_or_error, seconds
from conformance.cli._runs import min_effect_option


def mutants_command(args) -> int:
    """``conformance mutants``: the catalogue's planted bugs (or ``--sample``'s operator
    mutants), each in a copy of the project, against the cases; the score and the report."""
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
            return error(str(exc))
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
        return error(f"no mutant of {', '.join(args.only)} in the catalogue")
    # The mutants' own runs write into their copies; this folder gets mutants.json and the
    # report, so a `conformance run` into it must not write at the same time.
    return locked(args.out, _mutants_locked, args, mutants)


def _mutants_locked(args, mutants) -> int:

    from conformance.mutation.mutants import run_mutants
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
    return _report_and_stale(args, result, "mutants (their text no longer occurs once)")


def _operator_mutants(args) -> int:
    """``mutants --sample N``: a seeded draw of the generated operator mutants."""
    from conformance.mutation.operator_mutants import draw, generate
    from conformance.mutation.operator_run import CASE_TIMEOUT_S
    args.timeout = args.timeout or CASE_TIMEOUT_S
    if args.sample is None:
        return error("--module and --mutant need --sample N (operator mutants are drawn)")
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
        return error(str(exc))
    if not population:
        from conformance.mutation.operator_mutants import load_data
        name = str(args.module or "")
        why = load_data()["unmapped"].get(name if name.endswith(".py") else
                                          name.replace(".", "/") + ".py")
        return error("no operator mutant matches --module, --mutant and --only"
                      + (f" ({args.module} maps to no ID: {why})" if why else ""))
    drawn = draw(population, args.sample, args.seed)
    if args.list:
        for mutant in drawn:
            print(f"{mutant.id}  {','.join(mutant.algorithms):<18} {mutant.describe()}")
        return 0
    return locked(args.out, _operator_mutants_locked, args, drawn, len(population),
                   {m.id for m in everything})


def _operator_mutants_locked(args, drawn, population: int, current: set[str]) -> int:

    from conformance.mutation.operator_mutants import load_data
    from conformance.mutation.operator_run import run_sample, with_known_equivalents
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
    return _report_and_stale(args, result, "operator mutants (their text no longer matches)")


def bisect_parser(commands):
    """The ``bisect`` subcommand's arguments."""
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
    min_effect_option(bisect)


def bisect_command(args) -> int:
    """``conformance bisect``: the first commit between ``--good`` and ``--bad`` where the
    case's status (or a render-time ratio) changes."""
    from conformance.mutation.bisect import bisect, case_probe, describe, speed_probe
    root = Path(__file__).resolve().parent.parent
    if args.scene:
        if not args.oracle or args.key:
            return error("bisect --scene SCENE --oracle NAME: a scene and an oracle, no case key")
        probe = speed_probe(args.scene, args.oracle, max(2, args.rounds), args.timeout)
    else:
        if not args.key:
            return error("bisect: give a case key, or --scene and --oracle for a speed step")
        algorithm, oracle = args.algorithm, args.oracle
        if not (algorithm and oracle):
            from conformance.registry import find_case
            try:
                found = find_case(args.key)
            except KeyError:
                return error(f"bisect: no case {args.key!r} in this checkout; give its "
                              f"--algorithm and --oracle")
            algorithm, oracle = algorithm or found.algorithm, oracle or found.oracle
        probe = case_probe(args.key, algorithm, oracle, args.timeout)
    try:
        changed, before = bisect(root, args.good, args.bad, probe, speed=bool(args.scene),
                                 min_effect=args.min_effect)
    except ValueError as exc:
        return error(f"bisect: {exc}")
    print(describe(changed, before, bool(args.scene), args.min_effect))
    return 0


def _report_and_stale(args, result: dict, stale_what: str) -> int:
    """The report rebuilt where DIR/results.json exists (checked first, as ``report`` reads
    it), then the exit status: 2 with one line naming the stale mutants, if any."""
    from conformance.reporting.report import write_report
    results_path = args.out / "results.json"
    if results_path.exists():
        print(f"report: {write_report(results_or_error(results_path), args.out)}")
    stale = [r["id"] for r in result["mutants"] if r["status"] == "stale"]
    if stale:
        return error(f"stale {stale_what}: {', '.join(stale)}")
    return 0
