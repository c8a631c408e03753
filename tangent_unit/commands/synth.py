"""``tangent-unit synth``: place and route the unit on an FPGA target (YoWASP Yosys and
nextpnr) in an out-of-context harness, beside its multiplier and ROM ceilings."""

from tangent_unit.fpga import TARGETS, ToolError, check_seed, synthesize, target
from tangent_unit.fpga.flow import RESULT_KEYS
from ..cli import CommandError
from ._common import add_config_argument, config_from_args, print_json

__all__ = ["add_arguments", "run", "format_result"]


def add_arguments(parser):
    add_config_argument(parser, baseline=True)
    parser.add_argument("--target", required=True, metavar="|".join(TARGETS),
                        help="the FPGA: " + ", ".join(f"{n} ({t.device})"
                                                     for n, t in TARGETS.items()))
    parser.add_argument("--seed", type=int, default=1,
                        help="nextpnr's placement seed (default: 1)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--no-cache", action="store_true",
                        help="run the tools even where a result is cached (the fresh result "
                             "replaces it); the cache is $TANGENT_UNIT_CACHE or "
                             "~/.cache/tangent-unit/synth")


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


def run(args):
    config = config_from_args(args)
    try:
        target(args.target)
        check_seed(args.seed)
    except ValueError as error:
        args._parser.error(str(error))
    try:
        result = synthesize(config, args.target, seed=args.seed, cache=not args.no_cache)
    except ToolError as error:
        raise CommandError(str(error)) from None
    if args.json:
        print_json({**{k: result[k] for k in RESULT_KEYS}, **result})
    else:
        print(format_result(result), end="")
    return 0
