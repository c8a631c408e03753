"""``tangent-unit model-bench``: vectors per second of the bit-exact model, variants side by side.

Every variant runs on the same vectors in the same process; the best of ``--repeat`` runs is
reported, with ratios to the first row and the machine and library versions that made them.
"""

import time

import numpy as np

from tangent_unit.bench.run import machine
from tangent_unit.models.fixed_model import CHUNK, transform_codes, transform_columns
from tangent_unit.models.reference import closed_form, random_unit_pairs
from ._common import print_json, resolve_config
from ._progress import add_quiet_argument, progress

__all__ = ["add_arguments", "run"]

#: The most vectors per run: the benchmark keeps about 230 bytes per vector (float and code
#: copies, outputs; measured: 327 MB at 1,000,000, 1.25 GB at 5,000,000), so this is about
#: 2.5 GB.
MAX_VECTORS = 10_000_000


def add_arguments(parser):
    parser.add_argument("--vectors", type=int, default=4_000_000, metavar="N",
                        help=f"vectors per run (default 4,000,000, at most {MAX_VECTORS:,})")
    parser.add_argument("--repeat", type=int, default=3, metavar="K",
                        help="runs per variant; the best is reported (default 3)")
    parser.add_argument("--configs", default="paper,accurate", metavar="A,B",
                        help="presets or configuration JSON files to measure, comma-separated "
                             "(default paper,accurate)")
    parser.add_argument("--json", action="store_true",
                        help="print the results as JSON instead of the table")
    add_quiet_argument(parser)


def _machine():
    return {**machine(), "note": "one process; NumPy's element-wise ufuncs run on one thread"}


def _best(function, repeat, bar):
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
        bar.update(1)
    return best


def run(args):
    if args.vectors < 1000:
        args._parser.error(f"--vectors must be at least 1000, not {args.vectors}")
    if args.vectors > MAX_VECTORS:
        args._parser.error(f"--vectors must be at most {MAX_VECTORS} (the benchmark keeps "
                           f"about 250 bytes per vector), not {args.vectors}")
    if args.repeat < 1:
        args._parser.error(f"--repeat must be at least 1, not {args.repeat}")
    configs = [resolve_config(name, args._parser) for name in args.configs.split(",") if name]
    if not configs:
        args._parser.error(f"--configs must name at least one configuration, not {args.configs!r}")
    a_f, n_f = random_unit_pairs(args.vectors, seed=0)
    rows = []
    with progress(args, total=(4 * len(configs) + 1) * args.repeat, desc="model-bench") as bar:
        for config in configs:
            name = config.name
            a, _ = config.in_format.encode(a_f)
            n, _ = config.in_format.encode(n_f)
            columns = np.ascontiguousarray(np.concatenate([a, n], axis=1).T)
            # Warm: the graph compiled and its buffers made before any timing, so that a
            # configuration timed first (the ratios' base) is not the only cold one.
            transform_columns(np.ascontiguousarray(columns[:, :CHUNK]), config)
            variants = [
                (f"columns, chunk {CHUNK}", lambda: transform_columns(columns, config)),
                ("(n, 3) arrays, chunk %d" % CHUNK, lambda: transform_codes(a, n, config)),
                ("columns, chunk 1024", lambda: transform_columns(columns, config, chunk=1024)),
                ("columns, one chunk (no blocking)",
                 lambda: transform_columns(columns, config, chunk=args.vectors)),
            ]
            for label, function in variants:
                bar.set_postfix_str(f"{name}: {label}")
                seconds = _best(function, args.repeat, bar)
                rows.append({"config": name, "variant": label, "seconds": seconds,
                             "vectors_per_s": args.vectors / seconds})
        bar.set_postfix_str("float64 reference")
        seconds = _best(lambda: closed_form(a_f, n_f), args.repeat, bar)
    rows.append({"config": "float64", "variant": "reference closed_form (9)", "seconds": seconds,
                 "vectors_per_s": args.vectors / seconds})
    base = rows[0]["vectors_per_s"]
    for row in rows:
        row["ratio"] = row["vectors_per_s"] / base
    if args.json:
        print_json({"machine": _machine(), "vectors": args.vectors, "repeat": args.repeat,
                    "rows": rows})
        return 0
    print(f"{args.vectors:,} unit vectors, best of {args.repeat}, one core "
          f"({_machine()['cpu']}, numpy {np.__version__})")
    print(f"{'config':16} {'variant':36} {'Mvec/s':>8} {'ratio':>6}")
    for row in rows:
        print(f"{row['config']:16} {row['variant']:36} {row['vectors_per_s'] / 1e6:8.1f} "
              f"{row['ratio']:6.2f}")
    return 0
