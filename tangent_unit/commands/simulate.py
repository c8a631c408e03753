"""``tangent-unit simulate``: random unit vectors through the RTL, cycle by cycle, checked bit
for bit against the model and within the error budget against the float reference (for the
classic baseline, interpolated frames: :func:`models.families.classic.model.frame_inputs`)."""

import math

import numpy as np

from tangent_unit.models.families import family_of
from tangent_unit.models.families.classic.model import encode_frames, frame_inputs
from tangent_unit.sim.harness import simulate, simulate_classic
from tangent_unit.sim.results import MISMATCH_KINDS
from tangent_unit.sim.vectors import random_vectors
from ..cli import CommandError
from ._common import add_config_argument, config_from_args, print_json, seed
from ._progress import add_quiet_argument, busy

__all__ = ["add_arguments", "run"]

#: Mismatches listed in the JSON report.
SHOWN_MISMATCHES = 5
#: The most vectors one run takes: the harness keeps about 0.75 KB per vector in Python lists
#: (measured: 48 MB at 2000 vectors, 54 MB at 10000) and runs about 2000 vectors a second, so
#: this is under a gigabyte and about ten minutes.
MAX_VECTORS = 1_000_000


def add_arguments(parser):
    add_config_argument(parser, baseline=True)
    parser.add_argument("--vectors", type=int, default=1000, metavar="N",
                        help=f"random unit vectors to run (default: 1000, at most {MAX_VECTORS})")
    parser.add_argument("--seed", type=seed, default=0, help="seeds vectors and stalls")
    parser.add_argument("--stall", type=float, default=0.0, metavar="P",
                        help="chance that input valid and output ready are each withheld in a "
                             "cycle, in [0, 1) (default: 0)")
    parser.add_argument("--vcd", metavar="FILE", help="write the waveforms to FILE (slower)")
    parser.add_argument("--no-budget", action="store_true",
                        help="check bit for bit only, not the float error against the budget "
                             "(also the case, with a note, where the budget refuses the "
                             "configuration)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    add_quiet_argument(parser)


def _finite(value):
    """``value``, or None where it is nan (nothing was checked): JSON has no nan."""
    return None if value != value else value


def run(args):
    if args.vectors < 1:
        args._parser.error(f"--vectors must be at least 1, not {args.vectors}")
    if args.vectors > MAX_VECTORS:
        args._parser.error(f"--vectors must be at most {MAX_VECTORS} (the simulation keeps "
                           f"about 1 KB per vector and runs about 2000 vectors a second), "
                           f"not {args.vectors}")
    if not 0 <= args.stall < 1:
        args._parser.error(f"--stall must be a probability in [0, 1), not {args.stall}")
    config = config_from_args(args)
    with busy(args, f"simulating {args.vectors} vectors"):
        if family_of(config).takes_frames:      # the baseline: interpolated frames
            vectors = frame_inputs(args.vectors, seed=args.seed)
            result = simulate_classic(*encode_frames(*vectors, config), config,
                                      floats=np.concatenate(vectors, axis=1), p_in=args.stall,
                                      p_out=args.stall, seed=args.seed, vcd=args.vcd,
                                      check_budget=not args.no_budget)
        else:
            a, n, floats = random_vectors(args.vectors, config, seed=args.seed)
            result = simulate(a, n, config, floats=floats, p_in=args.stall, p_out=args.stall,
                              seed=args.seed, vcd=args.vcd, check_budget=not args.no_budget)
    budget_note = result.budget_note
    report = {
        "config": config.name, "schedule": config.schedule, "vectors": args.vectors,
        "stall": args.stall, "seed": args.seed, "cycles": result.cycles,
        "elapsed_s": round(result.elapsed_s, 3), "cycles_per_s": round(result.cycles_per_s),
        "cycles_per_vector": round(result.cycles / args.vectors, 3),
        "mismatches": len(result.mismatches),
        "mismatches_by_kind": {kind: result.count(kind) for kind in MISMATCH_KINDS},
        "first_mismatches": [str(m) for m in result.mismatches[:SHOWN_MISMATCHES]],
        "max_error": _finite(result.max_error), "error_bound": _finite(result.error_bound),
        "budget_checked": not args.no_budget, "budget_note": budget_note, "vcd": args.vcd,
    }
    if args.json:
        print_json(report)
    else:
        checked = (f"max error {result.max_error:.3g} (bound {result.error_bound:.3g})"
                   if not math.isnan(result.max_error) else "bit-exact check only")
        print(f"{config.name} ({config.schedule}): {args.vectors} vectors, stall {args.stall}, "
              f"{result.cycles} cycles in {result.elapsed_s:.2f} s "
              f"({result.cycles_per_s:.0f} cycles/s), {len(result.mismatches)} mismatches; "
              f"{checked}")
        if budget_note:
            print(budget_note)
    if result.mismatches:
        counts = ", ".join(f"{k} {v}" for k, v in report["mismatches_by_kind"].items() if v)
        raise CommandError(f"{len(result.mismatches)} mismatches ({counts}); first: "
                           f"{result.mismatches[0]}")
    return 0
