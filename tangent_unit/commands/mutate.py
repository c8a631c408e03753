"""``tangent-unit mutate``: the source mutants of the datapath's code against the default test
run (:mod:`sim.source_mutants`, :mod:`sim.mutation_runner`)."""

import json
import sys

from tangent_unit.sim.mutation_runner import (DEFAULT_TIMEOUT_S, SELECTION, merge_report,
                                              render_markdown, run_mutants, score,
                                              stale_mutants)
from tangent_unit.sim.source_mutants import MUTANTS
from tangent_unit.jobs import add_jobs_arguments, executor_of
from ..cli import CommandError
from tangent_unit.models.files import check_writable
from ._common import atomic_write
from ._progress import add_quiet_argument, progress

__all__ = ["add_arguments", "run"]


def add_arguments(parser):
    parser.add_argument("--only", action="append", metavar="ID", default=[],
                        help="run only this mutant (repeat for several; default: all "
                             f"{len(MUTANTS)})")
    parser.add_argument("--tests", action="append", metavar="PATH", default=[],
                        help="a test file or folder every mutant runs against (repeat for "
                             f"several; default: the tests the table names for a mutant, "
                             f"else {' '.join(SELECTION)})")
    parser.add_argument("--timeout", type=int, default=DEFAULT_TIMEOUT_S, metavar="S",
                        help=f"seconds one mutant's tests may take (default: "
                             f"{DEFAULT_TIMEOUT_S}); past it the mutant counts as killed")
    parser.add_argument("--json", metavar="FILE", help="write the report as JSON to FILE")
    parser.add_argument("--update", metavar="FILE",
                        help="run only the mutants that FILE (an earlier --json report) holds "
                             "no run of as the table has them, and those of --only, and write "
                             "FILE back with their rows in place, each with its own date and "
                             "commit (the table's 67 datapath mutants take about an hour)")
    add_jobs_arguments(parser)
    parser.add_argument("--list", action="store_true",
                        help="list the mutants (id, file, kind, fault) and run nothing (with "
                             "--json, also as JSON to FILE)")
    add_quiet_argument(parser)


def _line(m, outcome):
    name = m.id if m is not None else "(unmutated tree)"
    where = f" by {outcome.killer}" if outcome.killer else ""
    return f"{name}: {outcome.status}{where} ({outcome.seconds:.0f} s)"


def _run(args, mutants, **options):
    """``run_mutants`` with one bar on stderr for the sweep (runs done of runs: the unmutated
    tree, then each mutant) where it is a terminal, and each run's line kept above it; where
    stderr is not a terminal (a log), the lines alone."""
    total = len(mutants) + 1
    with progress(args, total=total, desc=f"mutate, {len(mutants)} mutants") as bar:
        def tell(m, outcome):
            if bar.disable:
                print(_line(m, outcome), file=sys.stderr, flush=True)
            else:
                bar.write(_line(m, outcome), file=sys.stderr)
            bar.update(1)
        return run_mutants(mutants, timeout=args.timeout, workers=args.workers,
                           scheduler=args.scheduler, progress=tell, **options)


def run(args):
    known = {m.id: m for m in MUTANTS}
    for name in args.only:
        if name not in known:
            args._parser.error(f"argument --only: unknown mutant {name!r}; `tangent-unit "
                               f"mutate --list` lists them")
    if args.timeout < 1:
        args._parser.error(f"--timeout must be at least 1 second, not {args.timeout}")
    try:
        args.workers, args.scheduler = executor_of(args)
    except ValueError as error:
        args._parser.error(str(error))
    if args.json:
        check_writable(args.json)           # before the run, not after it
    if args.list:
        for m in MUTANTS:
            print(f"{m.id}\t{m.path}\t{m.kind}\t{m.fault}")
        if args.json:
            atomic_write(args.json, json.dumps(
                [{"id": m.id, "path": m.path, "kind": m.kind, "fault": m.fault}
                 for m in MUTANTS], indent=2) + "\n")
        return 0
    if args.update:
        return _update(args, known)
    mutants = [known[name] for name in dict.fromkeys(args.only)] if args.only else MUTANTS
    report = _run(args, mutants, selection=tuple(args.tests) or SELECTION, own=not args.tests)
    if args.json:
        atomic_write(args.json, json.dumps(report, indent=2) + "\n")
    print(render_markdown(report), end="")
    return _verdict(report)


def _verdict(report):
    survived = score(report["mutants"])["survived"]
    if survived:
        raise CommandError(f"{len(survived)} mutant{'s' if len(survived) > 1 else ''} "
                           f"survived: {', '.join(survived)}")
    return 0


def _update(args, known):
    if args.json or args.tests:
        args._parser.error("--update writes its own FILE with the table's own tests: it takes "
                           "neither --json nor --tests")
    try:
        with open(args.update, encoding="utf-8") as file:
            old = json.load(file)
        if not isinstance(old, dict) or not isinstance(old.get("mutants"), list):
            raise ValueError("not a report")
    except (OSError, ValueError) as error:
        detail = error.strerror if isinstance(error, OSError) else "not a report of `tangent-" \
            "unit mutate --json`"
        raise CommandError(f"--update {args.update}: {detail}") from None
    check_writable(args.update)
    wanted = {m.id for m in stale_mutants(old)} | set(args.only)
    mutants = [m for m in MUTANTS if m.id in wanted]
    if not mutants:
        print(f"{args.update} holds a run of every mutant of the table: nothing to run",
              file=sys.stderr)
        return _verdict(old)
    report = _run(args, mutants)
    merged = merge_report(old, report)
    atomic_write(args.update, json.dumps(merged, indent=2) + "\n")
    print(render_markdown(merged), end="")
    return _verdict(merged)
