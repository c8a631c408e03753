"""``tangent-unit model-bench``: vectors per second of the bit-exact model against its bounds.

For every configuration, in one process and on the same vectors: the fused loop compiled
from the graph (:mod:`models.compiled`) on one core and on every core, on int16 columns
(:func:`~models.fixed_model.transform_narrow`); the NumPy evaluator, the reference, on its
int64 columns (:func:`~models.fixed_model.transform_columns`); and, shared by the
configurations, formula (9) in float32 NumPy and the memory bound, one pass over the unit's
own I/O (each input column read once, the outputs and flags written once: 12 bytes in and
7 out a vector for a unit of six int16 ports). The best of ``--repeat`` runs is reported,
with the ratios (compiled loop to the NumPy evaluator and to the memory bound on as many
cores) and the machine and library versions that made them.
"""

import os
import time

import numpy as np

from tangent_unit.bench.run import machine
from tangent_unit.models import compiled
from tangent_unit.models.config import PRESETS
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.fixed_model import (CHUNK, code_dtype, extra_columns,
                                             transform_columns, transform_narrow)
from tangent_unit.models.reference import random_unit_pairs
from ._common import print_json, resolve_config
from ._progress import add_quiet_argument, progress

__all__ = ["add_arguments", "run"]

#: The most vectors per run: the benchmark keeps about 250 bytes per vector (float, int64
#: and int16 copies, outputs), so this is about 2.5 GB.
MAX_VECTORS = 10_000_000


def add_arguments(parser):
    parser.add_argument("--vectors", type=int, default=4_000_000, metavar="N",
                        help=f"vectors per run (default 4,000,000, at most {MAX_VECTORS:,})")
    parser.add_argument("--repeat", type=int, default=3, metavar="K",
                        help="runs per variant; the best is reported (default 3)")
    parser.add_argument("--configs", default="all", metavar="A,B",
                        help="presets or configuration JSON files to measure, comma-separated, "
                             "or all (the default: every preset, about a minute)")
    parser.add_argument("--json", action="store_true",
                        help="print the results as JSON instead of the table")
    add_quiet_argument(parser)


def _cores():
    return os.cpu_count() or 1


def _machine():
    return {**machine(), "numba": compiled.numba_version(),
            "note": "one process; NumPy's element-wise ufuncs run on one thread, the "
                    "compiled loop on the threads named"}


def _best(function, repeat, bar):
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
        bar.update(1)
    return best


def _float32_formula9(columns, out):
    """Formula (9) as float32 NumPy would be written: A . N, R = 1 / sqrt(1 - Ny^2),
    x = (Ax Nz - Az Nx) R, y = (Ay - Ny A . N) R, z = A . N."""
    ax, ay, az, nx, ny, nz = columns
    with np.errstate(divide="ignore", invalid="ignore"):
        d = ax * nx + ay * ny + az * nz
        r = np.float32(1) / np.sqrt(np.float32(1) - ny * ny)
        np.multiply(ax * nz - az * nx, r, out=out[0])
        np.multiply(ay - ny * d, r, out=out[1])
        np.copyto(out[2], d)


def _io_shape(config):
    """(ports, dtype) of ``config``'s unit: what its memory bound reads and writes."""
    return len(datapath(config).inputs), code_dtype(config)


def _shared(configs, cores):
    """The shared measurements: float32 formula (9), the memory bound of each I/O shape on
    one core and (where there are several) on every core."""
    jobs = [("float32", None, 1)]
    for shape in dict.fromkeys(_io_shape(c) for c in configs):
        jobs += [("bound", shape, threads) for threads in dict.fromkeys((1, cores))]
    return jobs


def run(args):
    if args.vectors < 1000:
        args._parser.error(f"--vectors must be at least 1000, not {args.vectors}")
    if args.vectors > MAX_VECTORS:
        args._parser.error(f"--vectors must be at most {MAX_VECTORS} (the benchmark keeps "
                           f"about 250 bytes per vector), not {args.vectors}")
    if args.repeat < 1:
        args._parser.error(f"--repeat must be at least 1, not {args.repeat}")
    names = list(PRESETS) if args.configs == "all" else \
        [name for name in args.configs.split(",") if name]
    configs = [resolve_config(name, args._parser) for name in names]
    if not configs:
        args._parser.error(f"--configs must name at least one configuration, not {args.configs!r}")
    count, cores = args.vectors, _cores()
    threads = list(dict.fromkeys((1, cores)))
    a_f, n_f = random_unit_pairs(count, seed=0)
    shared = _shared(configs, cores)
    rows = []
    total = ((1 + len(threads)) * len(configs) + len(shared)) * args.repeat
    with progress(args, total=total, desc="model-bench") as bar:
        for config in configs:
            name = config.name
            a, _ = config.in_format.encode(a_f)
            n, _ = config.in_format.encode(n_f)
            columns = np.stack([*a.T, *n.T, *extra_columns(count, config)])
            del a, n
            narrow = columns.astype(code_dtype(config))
            out = np.empty((3, count), dtype=narrow.dtype)
            flags = np.empty(count, dtype=np.uint8)
            # Warm: the graph and the loop compiled and the buffers touched before any
            # timing, so that a configuration timed first is not the only cold one.
            transform_columns(np.ascontiguousarray(columns[:, :CHUNK]), config)
            for k in threads:
                transform_narrow(narrow, config, out=out, flags=flags, threads=k)
            engine = "compiled" if compiled.loop_for(config) is not None else "numpy"
            variants = [(f"compiled loop, {k} core{'s' * (k > 1)}", k,
                         lambda k=k: transform_narrow(narrow, config, out=out, flags=flags,
                                                      threads=k))
                        for k in threads]
            variants.append(("NumPy evaluator", 1,
                             lambda: transform_columns(columns, config)))
            for label, k, function in variants:
                bar.set_postfix_str(f"{name}: {label}")
                seconds = _best(function, args.repeat, bar)
                rows.append({"config": name, "variant": label, "threads": k,
                             "engine": engine if label.startswith("compiled") else "numpy",
                             "seconds": seconds, "vectors_per_s": count / seconds})
            del columns, narrow, out, flags
        bounds = {}
        for kind, shape, k in shared:
            if kind == "float32":
                bar.set_postfix_str("float32 NumPy")
                cols = np.concatenate([a_f, n_f], axis=1).T.astype(np.float32)
                out = np.empty((3, count), dtype=np.float32)
                seconds = _best(lambda: _float32_formula9(cols, out), args.repeat, bar)
                rows.append({"config": "float32", "variant": "float32 NumPy, formula (9)",
                             "threads": 1, "engine": "numpy", "seconds": seconds,
                             "vectors_per_s": count / seconds})
                del cols, out
                continue
            ports, dtype = shape
            bar.set_postfix_str(f"memory bound, {ports} {dtype} ports, {k} cores")
            cols = [np.ones(count, dtype=dtype) for _ in range(ports)]
            outs = [np.empty(count, dtype=dtype) for _ in range(3)]
            flags = np.empty(count, dtype=np.uint8)
            compiled.io_pass(cols, outs, flags, threads=k)
            seconds = _best(lambda: compiled.io_pass(cols, outs, flags, threads=k),
                            args.repeat, bar)
            io = ports * dtype.itemsize + 3 * dtype.itemsize + 1
            bounds[shape, k] = count / seconds
            rows.append({"config": f"bound {ports}x{dtype}", "variant":
                         f"memory bound, {io} B a vector, {k} core{'s' * (k > 1)}",
                         "threads": k, "engine": "compiled" if compiled.numba_version()
                         else "numpy", "bytes_per_vector": io, "seconds": seconds,
                         "vectors_per_s": count / seconds})
            del cols, outs, flags
    summary = _summary(configs, rows, bounds, threads)
    base = rows[0]["vectors_per_s"]
    for row in rows:
        row["ratio"] = row["vectors_per_s"] / base
    if args.json:
        print_json({"machine": _machine(), "vectors": count, "repeat": args.repeat,
                    "cores": cores, "rows": rows, "configs": summary})
        return 0
    _print_table(args, summary, rows, threads)
    return 0


def _summary(configs, rows, bounds, threads):
    """One entry a configuration: its rates (vectors a second) and the ratios."""
    float32 = next(r["vectors_per_s"] for r in rows if r["config"] == "float32")
    summary = []
    for config in configs:
        mine = {r["variant"]: r for r in rows if r["config"] == config.name}
        numpy_rate = mine["NumPy evaluator"]["vectors_per_s"]
        entry = {"config": config.name, "numpy": numpy_rate, "float32": float32}
        for k in threads:
            rate = mine[f"compiled loop, {k} core{'s' * (k > 1)}"]["vectors_per_s"]
            bound = bounds[_io_shape(config), k]
            entry[f"compiled_{k}"] = rate
            entry[f"bound_{k}"] = bound
            entry[f"compiled_{k}_over_numpy"] = rate / numpy_rate
            entry[f"compiled_{k}_over_bound"] = rate / bound
        entry["float32_over_numpy"] = float32 / numpy_rate
        entry["engine"] = mine[f"compiled loop, 1 core"]["engine"]
        summary.append(entry)
    return summary


def _print_table(args, summary, rows, threads):
    cores = threads[-1]
    print(f"{args.vectors:,} unit vectors, best of {args.repeat}, Mvec/s "
          f"({_machine()['cpu']}, {cores} core{'s' * (cores > 1)}, numpy {np.__version__}, "
          f"numba {compiled.numba_version() or 'missing: the NumPy evaluator runs instead'})")
    head = f"{'config':16} {'loop 1':>7} " + (f"{'loop ' + str(cores):>7} " if cores > 1
                                                else "") + \
        f"{'numpy':>6} {'f32':>6} {'bound 1':>7} " + \
        (f"{'bound ' + str(cores):>7} " if cores > 1 else "") + \
        f"{'x numpy':>7} {'/bound':>6}" + (f" {'/bound ' + str(cores):>8}" if cores > 1 else "")
    print(head)
    for e in summary:
        line = f"{e['config']:16} {e['compiled_1'] / 1e6:7.1f} "
        if cores > 1:
            line += f"{e[f'compiled_{cores}'] / 1e6:7.1f} "
        line += f"{e['numpy'] / 1e6:6.1f} {e['float32'] / 1e6:6.1f} {e['bound_1'] / 1e6:7.1f} "
        if cores > 1:
            line += f"{e[f'bound_{cores}'] / 1e6:7.1f} "
        line += f"{e['compiled_1_over_numpy']:7.1f} {e['compiled_1_over_bound']:6.2f}"
        if cores > 1:
            line += f" {e[f'compiled_{cores}_over_bound']:8.2f}"
        print(line)
    print("loop: the fused loop compiled from the graph (int16 columns); numpy: the NumPy "
          "evaluator (int64 columns); f32: formula (9) in float32 NumPy; bound: one pass "
          "over the unit's own I/O; x numpy and /bound: the loop on one core (and on every "
          "core) over those")
