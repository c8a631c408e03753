"""``tangent-unit synth``: place and route the unit on an FPGA target (YoWASP Yosys and
nextpnr) in an out-of-context harness, beside its multiplier and ROM ceilings."""

import statistics

from tangent_unit.fpga import TARGETS, ToolError, check_seed, synthesize, target
from tangent_unit.fpga.flow import RESULT_KEYS
from tangent_unit.jobs import (Job, SweepError, add_jobs_arguments, executor_of, run_jobs,
                               sweep_failed)
from tangent_unit.rtl.export import export_files
from ..cli import CommandError
from ._common import add_config_argument, config_from_args, print_json
from ._progress import add_quiet_argument, progress

__all__ = ["add_arguments", "run", "format_result", "format_sweep", "parse_seeds", "MAX_SEEDS"]

#: The most seeds one sweep takes.
MAX_SEEDS = 1000


def add_arguments(parser):
    add_config_argument(parser, baseline=True)
    parser.add_argument("--target", required=True, metavar="|".join(TARGETS),
                        help="the FPGA: " + ", ".join(f"{n} ({t.device})"
                                                     for n, t in TARGETS.items()))
    parser.add_argument("--seed", type=int, default=None,
                        help="nextpnr's placement seed (default: 1)")
    parser.add_argument("--seeds", default=None, metavar="A-B|A,B,..",
                        help="a seed sweep: place and route once per seed (a range or a "
                             "list), each an independent job (--jobs, --scheduler); prints "
                             "each seed's Fmax and resources and the spread")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--no-cache", action="store_true",
                        help="run the tools even where a result is cached (the fresh result "
                             "replaces it); the cache is $TANGENT_UNIT_CACHE or "
                             "~/.cache/tangent-unit/synth")
    add_jobs_arguments(parser)
    add_quiet_argument(parser)


def parse_seeds(text):
    """The seeds of ``--seeds``: ``A-B`` (A to B) or ``A,B,...``, each a valid seed, at most
    :data:`MAX_SEEDS`, none twice.

    Raises
    ------
    ValueError
        With the one-line message.
    """
    try:
        if "-" in text.strip("-") and "," not in text:
            low, high = (int(part) for part in text.split("-"))
            if high < low:
                raise ValueError(f"--seeds {text}: the range's end is below its start")
            if high - low + 1 > MAX_SEEDS:
                raise ValueError(f"--seeds {text}: {high - low + 1} seeds; at most "
                                 f"{MAX_SEEDS}")
            seeds = list(range(low, high + 1))
        else:
            seeds = [int(part) for part in text.split(",")]
    except ValueError as error:
        if str(error).startswith("--seeds"):
            raise
        raise ValueError(f"--seeds must be a range A-B or a list A,B,... of seeds, not "
                         f"{text!r}") from None
    if len(seeds) > MAX_SEEDS:
        raise ValueError(f"--seeds {text}: {len(seeds)} seeds; at most {MAX_SEEDS}")
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"--seeds {text}: a seed given twice")
    for seed in seeds:
        try:
            check_seed(seed)
        except ValueError as error:
            raise ValueError(f"--seeds {text}: {error}") from None
    return seeds

def _mhz(value):
    return "-" if value is None else f"{value:.2f} MHz"


def format_result(result):
    """The short human table of a :func:`fpga.synthesize` result."""
    spec = target(result["target"])
    names = {r: spec.cell_name(r) for r in ("dsp", "lut", "carry", "ff", "bram")}
    resources = ", ".join(f"{result[r]} {names[r]}" for r in names)
    harness = ", ".join(f"{n} {cell}" for cell, n in sorted(result["harness_cells"].items()))
    lines = [f"{result['config']} on {result['target']} ({result['device']}), seed "
             f"{result['seed']}",
             f"  resources      {resources} (the unit alone; the harness adds {harness})"]
    if result["fits"]:
        bound = min(result["units_bound"], key=result["units_bound"].get)
        lines += [
            f"  fmax           {_mhz(result['fmax_mhz'])}, {result['ratio']:.2f} of the "
            f"multiplier ceiling",
            f"  throughput     II {result['ii']}, latency {result['latency']}, "
            f"{result['ns_per_vector']:.1f} ns per vector",
            f"  per chip       {result['units_per_chip']} "
            f"unit{'' if result['units_per_chip'] == 1 else 's'} (bound by {bound}), "
            f"{result['mvec_per_s_chip']:.1f} Mvectors/s",
            f"  critical path  {result['critical_path']['summary']}"]
    else:
        lines.append(f"  fits           no: {result['overflow']}")
    registered, total = result["dsp_registered_count"]
    lines += [
        f"  ceiling        multiplier {result['ceiling_shape']}: "
        f"{_mhz(result['ceiling_mhz'])}; ROM {result['rom_shape']}: "
        f"{_mhz(result['rom_ceiling_mhz'])}",
        f"  DSP registers  {registered} of {total} DSP blocks use their input and output "
        f"registers",
        "  tools          " + ", ".join(f"{k} {v}" for k, v in result["tools"].items())]
    return "\n".join(lines) + "\n"


def format_sweep(sweep):
    """The table of a seed sweep: each seed's Fmax, its ratio to the ceiling and its
    resources, then the spread."""
    results = sweep["results"]
    first = results[0]
    spec = target(first["target"])
    names = [spec.cell_name(r) for r in ("dsp", "lut", "ff")]
    lines = [f"{first['config']} on {first['target']} ({first['device']}), "
             f"{len(results)} seeds",
             f"{'seed':>10}  {'fmax MHz':>9}  {'ceiling':>9}  {'ratio':>6}  "
             + "  ".join(f"{n:>8}" for n in names)]
    for r in results:
        fmax = "-" if r["fmax_mhz"] is None else f"{r['fmax_mhz']:.2f}"
        ratio = "-" if r["ratio"] is None else f"{r['ratio']:.3f}"
        ceiling = "-" if r["ceiling_mhz"] is None else f"{r['ceiling_mhz']:.2f}"
        lines.append(f"{r['seed']:>10}  {fmax:>9}  {ceiling:>9}  {ratio:>6}  "
                     + "  ".join(f"{r[k]:>8}" for k in ("dsp", "lut", "ff")))
    spread = sweep["fmax_mhz"]
    if spread is not None:
        lines.append(f"fmax: min {spread['min']:.2f}, median {spread['median']:.2f}, max "
                     f"{spread['max']:.2f} MHz (best seed {spread['best_seed']}); ratio to "
                     f"each seed's multiplier ceiling, placed in the same run")
    return "\n".join(lines) + "\n"


def sweep_summary(results):
    """The JSON of a seed sweep: every seed's result in order, and the Fmax spread."""
    placed = [r for r in results if r["fmax_mhz"] is not None]
    spread = None
    if placed:
        best = max(placed, key=lambda r: r["fmax_mhz"])
        values = [r["fmax_mhz"] for r in placed]
        spread = {"min": min(values), "median": statistics.median(values),
                  "max": max(values), "best_seed": best["seed"]}
    return {"config": results[0]["config"], "target": results[0]["target"],
            "seeds": [r["seed"] for r in results], "fmax_mhz": spread, "results": results}


def run(args):
    config = config_from_args(args)
    try:
        target(args.target)
        if args.seeds is not None and args.seed is not None:
            raise ValueError("--seed and --seeds: give one")
        seeds = parse_seeds(args.seeds) if args.seeds is not None else None
        args.seed = 1 if args.seed is None else args.seed
        check_seed(args.seed)
        workers, scheduler = executor_of(args)
    except ValueError as error:
        args._parser.error(str(error))
    if seeds is not None:
        return _sweep(args, config, seeds, workers, scheduler)
    try:
        result = synthesize(config, args.target, seed=args.seed, cache=not args.no_cache)
    except ToolError as error:
        raise CommandError(str(error)) from None
    if args.json:
        print_json({**{k: result[k] for k in RESULT_KEYS}, **result})
    else:
        print(format_result(result), end="")
    return 0


def _sweep(args, config, seeds, workers, scheduler):
    files = export_files(config)
    jobs = [Job(f"{config.name} {args.target} seed {seed}", synthesize, (config, args.target),
                {"seed": seed, "cache": not args.no_cache, "files": files}) for seed in seeds]
    with progress(args, total=len(jobs), desc=f"place and route, {len(jobs)} seeds",
                  unit="seed") as bar:
        try:
            results = run_jobs(jobs, workers=workers, scheduler=scheduler,
                               progress=lambda done, total, job, result: bar.update(1))
        except SweepError as error:
            raise CommandError(sweep_failed(error)) from None
    sweep = sweep_summary(results)
    if args.json:
        print_json(sweep)
    else:
        print(format_sweep(sweep), end="")
    return 0
