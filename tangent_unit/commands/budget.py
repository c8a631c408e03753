"""``tangent-unit budget``: the analytic error bound per |Ny| band beside the measured error,
and the operation count per vector."""

import time

from tangent_unit.models.budget import BANDS, NoBound, budget_table
from tangent_unit.models.families import family_of
from tangent_unit.models.errors import UserError
from tangent_unit.models.opcount import count_classic_ops, count_model_ops
from ..cli import CommandError
from ._common import add_config_argument, config_from_args, print_json, seed
from ._progress import add_quiet_argument, busy

__all__ = ["add_arguments", "run"]

#: The most random vectors one run measures: the measurement keeps about 150 bytes per vector
#: (measured: 233 MB at 1,000,000, 840 MB at 5,000,000), so this is about 3 GB.
MAX_RANDOM = 20_000_000


def add_arguments(parser):
    add_config_argument(parser)
    parser.add_argument("--random", type=int, default=1_000_000, metavar="N",
                        help=f"random unit vector pairs to measure (default: 1000000, at most "
                             f"{MAX_RANDOM})")
    parser.add_argument("--seed", type=seed, default=0, metavar="S",
                        help="seed of the random and adversarial vectors (default: 0)")
    parser.add_argument("--bands", default=",".join(map(str, BANDS)), metavar="B,B,...",
                        help="the bands |Ny| <= B, each in [0, 1) (default: "
                             f"{','.join(map(str, BANDS))})")
    parser.add_argument("--json", action="store_true", help="print JSON instead of tables")
    add_quiet_argument(parser)


def _bands(args):
    try:
        bands = tuple(float(b) for b in args.bands.split(","))
    except ValueError:
        args._parser.error(f"--bands must be numbers separated by commas, not {args.bands!r}")
    for b in bands:
        if not 0.0 <= b < 1.0:
            args._parser.error(f"--bands must each be in [0, 1), not {b!r}")
    return bands


def run(args):
    if args.random < 0:
        args._parser.error(f"--random must be a non-negative integer, not {args.random}")
    if args.random > MAX_RANDOM:
        args._parser.error(f"--random must be at most {MAX_RANDOM} (the measurement keeps "
                           f"about 150 bytes per vector), not {args.random}")
    config = config_from_args(args)
    bands = _bands(args)
    start = time.perf_counter()
    try:
        with busy(args, "measuring the error budget"):
            rows, pole = budget_table(config, bands, random=args.random, seed=args.seed)
    except NoBound as error:        # the budget's one refusal of a configuration
        raise UserError(str(error)) from None
    seconds = time.perf_counter() - start
    ops = {"model": count_model_ops(config), "classic": count_classic_ops()}
    if args.json:
        print_json({"config": config.to_dict(), "bands": rows, "pole": pole,
                    "random": args.random, "seed": args.seed,
                    "out_ulp": config.out_format.ulp, "ops": ops, "seconds": seconds})
    else:
        _print_tables(config, rows, pole, ops, args)
    _check_held(config, rows)
    return 0


def _check_held(config, rows):
    """A bound that the measurement exceeds is a failed run, not a table to read past."""
    broken = [r for r in rows if r["measured"] > r["bound"]]
    if broken:
        r = broken[0]
        raise CommandError(f"the error bound of {config.name} does not hold in {len(broken)} of "
                           f"{len(rows)} bands: |Ny| <= {r['ny_max']} measured "
                           f"{r['measured']:.4g} > bound {r['bound']:.4g} (ratio "
                           f"{r['ratio']:.3f})")


def _print_tables(config, rows, pole, ops, args):
    ulp = config.out_format.ulp
    print(f"error budget of {config.name}: largest absolute error of an output component; "
          f"ulp = {ulp:.3g} ({config.out_format})")
    print(f"{'|Ny| <=':>8} {'bound':>10} {'cells':>10} {'random':>10} {'ratio':>6} "
          f"{'bound ulp':>10} {'meas. ulp':>10}  on")
    for r in rows:
        print(f"{r['ny_max']:>8} {r['bound']:>10.4g} {r['measured_cells']:>10.4g} "
              f"{r['measured_random']:>10.4g} {r['ratio']:>6.3f} {r['bound_ulps']:>10.1f} "
              f"{r['measured_ulps']:>10.1f}  {r['component']} (cell {r['cell']})")
    print()
    print("terms of the bound (at the cell and component that reach it):")
    family = family_of(config)
    terms = list(rows[0]["terms"]) if rows else list(family.terms)
    print(f"{'|Ny| <=':>8} " + " ".join(f"{t:>10}" for t in terms))
    for r in rows:
        print(f"{r['ny_max']:>8} " + " ".join(f"{r['terms'][t]:>10.3g}" for t in terms))
    print()
    print(f"measured: ratio = measured / bound, measured = the larger of 'cells' "
          f"({family.budget_cells}) "
          f"and 'random' "
          f"({args.random} random unit pairs, seed {args.seed}); {pole['random']} random and "
          f"{pole['cells']} adversarial vectors fell in the pole (POLE, outside every band)")
    m, c = ops["model"], ops["classic"]
    print()
    print(f"operations per vector, counted from an instrumented run of the model "
          f"({'matches the model' if m['matches_model'] else 'DIFFERS FROM THE MODEL'}):")
    print(f"  {config.name}: {m['multiplications']:g} multiplications, {m['additions']:g} "
          f"additions ({m['rounding_additions']:g} of them rounding adders), "
          f"{m['rom_reads']:g} ROM read; shifts by constants are free wiring; the ROM index "
          f"(|Ny| and the address: {m['index']:g} NumPy ops in the model) is not counted")
    t, n = c["transform"], c["normalization"]
    print(f"  classic TBN: {t['multiplications']:g} multiplications + {t['additions']:g} "
          f"additions, then normalization {n['multiplications']:g} multiplications, "
          f"{n['additions']:g} additions, {n['square_roots']:g} square root, "
          f"{n['divisions']:g} division")
