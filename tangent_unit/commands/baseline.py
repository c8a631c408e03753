"""``tangent-unit baseline``: the classic baseline's error per |Ny| band against float64,
beside its error bound, term by term, and its stress cases."""

from tangent_unit.models.families.classic.config import CLASSIC_PRESETS
from tangent_unit.models.families.classic.budget import BENCH_BANDS, classic_budget_table
from tangent_unit.models.families.classic.bound import CLASSIC_TERMS, CONTRACT
from tangent_unit.models.families.classic.stress import format_classic_stress, run_classic_stress
from tangent_unit.models.datapaths import datapath
from ._common import add_config_argument, config_from_args, print_json, seed
from ._progress import add_quiet_argument, busy

__all__ = ["add_arguments", "run", "describe"]

#: The most random vectors one run measures (the frames take about 400 bytes a vector).
MAX_RANDOM = 5_000_000


def add_arguments(parser):
    add_config_argument(parser, default="classic", baseline_only=True)
    parser.add_argument("--random", type=int, default=1_000_000, metavar="N",
                        help=f"random interpolated frames to measure (default: 1000000, at "
                             f"most {MAX_RANDOM})")
    parser.add_argument("--seed", type=seed, default=0, metavar="S",
                        help="seed of the random vectors and stress cases (default: 0)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of tables")
    add_quiet_argument(parser)


def describe(config):
    """One line on what the configuration computes."""
    rsqrt = {"linear": f"{config.rsqrt_entries} cells of (R0, D), linear interpolation on "
                       f"{config.rsqrt_fraction_bits} bits",
             "table": f"{config.rsqrt_entries} cells of R0, no interpolation"}
    ops = datapath(config).op_count()
    return (f"{config.name}: A, T, B, N {config.in_format}; x, y, z {config.dot_format} "
            f"({config.dot_rounding}); rsqrt: {rsqrt[config.rsqrt_method]}, R "
            f"{config.rsqrt_format}, L2 from {config.rsqrt_min:g} to 2; out "
            f"{config.out_format} ({config.out_rounding}); {ops['multiplications']} "
            f"multiplications, {ops['additions']} additions "
            f"({ops['rounding_additions']} rounding), {ops['rom_reads']} table reads")


def run(args):
    if not 0 <= args.random <= MAX_RANDOM:
        args._parser.error(f"--random must be an integer from 0 to {MAX_RANDOM}, not "
                           f"{args.random}")
    if args.seed < 0:
        args._parser.error(f"--seed must be a non-negative integer, not {args.seed}")
    config = config_from_args(args)
    if config.name not in CLASSIC_PRESETS:
        args._parser.error(f"--config must name a baseline configuration "
                           f"({', '.join(CLASSIC_PRESETS)}), not {config.name!r}")
    with busy(args, "measuring the baseline"):
        rows = classic_budget_table(config, BENCH_BANDS, random=args.random, seed=args.seed)
        stress = run_classic_stress(config, seed=args.seed)
    if args.json:
        print_json({"config": config.to_dict(), "bands": rows, "stress": stress,
                    "random": args.random, "seed": args.seed,
                    "out_ulp": config.out_format.ulp})
        return 0
    ulp = config.out_format.ulp
    c = CONTRACT
    print(describe(config))
    print(f"error against float64 normalize(M a), largest absolute error of an output "
          f"component; ulp = {ulp:.3g} ({config.out_format}); bound over unit A, rows <= "
          f"{c.row_max:g}, {c.length_min:.4f} <= |M a| <= {c.length_max:g}")
    print(f"{'|Ny| <=':>8} {'bound':>10} {'random':>10} {'cases':>10} {'ratio':>6} "
          f"{'bound ulp':>10} {'meas. ulp':>10} {'vectors':>8}")
    for r in rows:
        print(f"{r['ny_max']:>8} {r['bound']:>10.4g} {r['measured_random']:>10.4g} "
              f"{r['measured_cells']:>10.4g} {r['ratio']:>6.3f} {r['bound_ulps']:>10.2f} "
              f"{r['measured_ulps']:>10.2f} {r['vectors_random']:>8}")
    print()
    print("terms of the bound:")
    print("  " + " ".join(f"{t:>12}" for t in CLASSIC_TERMS))
    print("  " + " ".join(f"{rows[0]['terms'][t]:>12.3g}" for t in CLASSIC_TERMS))
    print()
    print(f"random = {args.random} random unit pairs A, N (seed {args.seed}, the presets' "
          f"vectors), the frame interpolated about N, banded by N's |Ny|; cases = the stress "
          f"cases that keep the contract, banded by the normal row's direction")
    print()
    print(format_classic_stress(config, stress))
    return 0
