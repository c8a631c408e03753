"""The benchmark: run time against error for every preset, in one run (``tangent-unit
bench``). It sits above :mod:`models`, :mod:`sim` and :mod:`fpga`, and only the command line
imports it."""

from .accuracy import BANDS, bench_vectors, floor_errors, model_errors
from .run import run_bench

__all__ = ["BANDS", "bench_vectors", "floor_errors", "model_errors", "run_bench"]
