"""``tangent-unit bench``: run time against error, every preset in one run.

Both sides of the trade: the error against float64 per |Ny| band beside the floor; the
hardware from place and route (cached, or the shipped results where a run's key matches);
the speeds of the float references, the bit-exact models and the simulators. Prints the
tables, writes the JSON and draws the Pareto pictures.
"""

import json
import os

from tangent_unit.bench.plots import plot_growth, plot_pareto
from tangent_unit.bench.report import format_report, render_doc
from tangent_unit.bench.run import run_bench
from tangent_unit.models.config import PRESETS
from tangent_unit.models.files import check_writable
from tangent_unit.jobs import SweepError, add_jobs_arguments, executor_of, sweep_failed
from ..cli import CommandError
from ._common import atomic_write, refuse_together
from ._progress import add_quiet_argument, busy

__all__ = ["add_arguments", "run"]


def add_arguments(parser):
    parser.add_argument("--quick", action="store_true",
                        help="100,000 vectors of each kind instead of 1,000,000, the "
                             "simulators on paper only (under two minutes where the "
                             "synthesis results are cached or shipped)")
    parser.add_argument("--presets", default=",".join(PRESETS), metavar="A,B",
                        help="presets to measure, comma-separated (default: all)")
    parser.add_argument("--json", metavar="FILE.json", help="write the results as JSON")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the Pareto pictures")
    parser.add_argument("--growth-plot", metavar="FILE.png",
                        help="draw the growth pictures (error, cost and run time against the "
                             "input width; not with --quick, which leaves growth out)")
    parser.add_argument("--markdown", metavar="FILE.md",
                        help="write the report as a Markdown document (docs/bench.md), linking "
                             "the --plot picture")
    add_jobs_arguments(parser)
    add_quiet_argument(parser)


def run(args):
    names = [name for name in args.presets.split(",") if name]
    if not names:
        args._parser.error(f"--presets must name at least one preset, not {args.presets!r}")
    for name in names:
        if name not in PRESETS:
            args._parser.error(f"--presets: unknown preset {name!r}; expected some of "
                               f"{', '.join(PRESETS)}")
    if "paper" not in names:
        args._parser.error("--presets must include paper (the benchmark measures against it)")
    try:
        workers, scheduler = executor_of(args)
    except ValueError as error:
        args._parser.error(str(error))
    for option, path, ext in (("--json", args.json, ".json"), ("--plot", args.plot, ".png"),
                              ("--markdown", args.markdown, ".md"),
                              ("--growth-plot", args.growth_plot, ".png")):
        if path is not None and not path.endswith(ext):
            args._parser.error(f"{option} must name a {ext} file, not {path!r}")
        if path is not None:
            check_writable(path)            # before the work, not after it
    refuse_together(args, "--growth-plot", args.growth_plot is not None,
                    [("--quick", args.quick)])
    with busy(args, "bench") as bar:
        def step(text):
            bar.set_description_str(f"bench: {text}")
            bar.refresh()
        try:
            result = run_bench(presets=tuple(names), quick=args.quick, progress=step,
                               workers=workers, scheduler=scheduler)
        except SweepError as error:
            raise CommandError(sweep_failed(error)) from None
    failed = [f"{sim} of {e['name']}" for e in result["configs"]
              for sim in ("amaranth", "verilator") if e.get(sim) and not e[sim]["ok"]]
    print(format_report(result), end="")
    if args.json:
        atomic_write(args.json, json.dumps(result, indent=1) + "\n")
    if args.plot:
        plot_pareto(result, args.plot)
    if args.growth_plot:
        plot_growth(result, args.growth_plot)
    if args.markdown:
        def relative(path):
            if path is None:
                return None
            return os.path.relpath(os.path.abspath(path),
                                   os.path.dirname(os.path.abspath(args.markdown)))
        atomic_write(args.markdown, render_doc(result, plot=relative(args.plot),
                                               growth_plot=relative(args.growth_plot)))
    if failed:
        raise CommandError("simulation mismatches in " + ", ".join(failed))
    return 0
