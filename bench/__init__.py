"""The benchmark: run time against error for every preset, in one run (``tangent-unit
bench``). It sits above :mod:`models`, :mod:`sim` and :mod:`fpga`, and only the command line
imports it."""

from tangent_unit._lazy import lazy_exports

__all__ = ["BANDS", "bench_vectors", "floor_errors", "model_errors", "run_bench"]

# Each name from its module, imported on first use (importing one module imports no other).
lazy_exports(__name__, {
    ".accuracy": ("BANDS", "bench_vectors", "floor_errors", "model_errors"),
    ".run": ("run_bench",),
})
