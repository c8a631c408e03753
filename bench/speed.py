"""The software side of the benchmark: how fast each way of computing the transform runs on
this machine, measured in the same run as everything else.

- the float64 reference (:func:`models.reference.closed_form`) and formula (9) in float32
  NumPy, vectors per second;
- the bit-exact model of each configuration (:func:`models.fixed_model.transform_codes` on
  pre-encoded codes), vectors per second;
- the Amaranth simulation of the RTL (:func:`sim.harness.simulate`) and Verilator on the
  exported Verilog (:func:`sim.external.run_external`), cycles per second, each run checked
  bit for bit against the model (a run with mismatches is reported as failed, not timed).

Each figure is the best of ``repeat`` runs.
"""

import tempfile
import time

import numpy as np

from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.reference import closed_form
from .accuracy import float32_formula9

__all__ = ["best_time", "reference_speeds", "model_speed", "amaranth_speed", "verilator_speed"]


def best_time(function, repeat):
    """The shortest wall time of ``repeat`` calls of ``function()``, in seconds."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def reference_speeds(a, n, *, repeat=3):
    """``{"float64_reference": v/s, "float32_numpy": v/s}`` on the vectors ``a``, ``n``."""
    a32, n32 = a.astype(np.float32), n.astype(np.float32)
    return {
        "float64_reference": len(a) / best_time(lambda: closed_form(a, n), repeat),
        "float32_numpy": len(a) / best_time(lambda: float32_formula9(a32, n32), repeat),
    }


def model_speed(config, a, n, *, repeat=3):
    """Vectors per second of the bit-exact model of ``config`` on float unit vectors."""
    fmt = config.in_format
    ca, cn = fmt.encode(a)[0], fmt.encode(n)[0]
    return len(a) / best_time(lambda: transform_codes(ca, cn, config), repeat)


def _codes(config, a, n):
    fmt = config.in_format
    return fmt.encode(a)[0], fmt.encode(n)[0]


def amaranth_speed(config, a, n):
    """``{"cycles_per_s", "cycles", "vectors", "ok"}`` of the Amaranth simulation of the RTL
    on these vectors (random stalls on both sides, every output checked)."""
    from tangent_unit.sim.harness import simulate

    ca, cn = _codes(config, a, n)
    result = simulate(ca, cn, config, p_in=0.2, p_out=0.2, seed=1, check_budget=False)
    return {"cycles_per_s": result.cycles_per_s, "cycles": result.cycles,
            "vectors": len(a), "ok": not result.mismatches}


def verilator_speed(config, a, n):
    """The same for Verilator on the exported Verilog, with its build time (``build_s``: a
    build made now, not taken from the build cache, so that the figure is a build's);
    None where Verilator is not installed."""
    from tangent_unit.sim import external, verilator

    if not verilator.available():
        return None
    ca, cn = _codes(config, a, n)
    with tempfile.TemporaryDirectory(prefix="tangent-unit-bench-") as directory:
        run = external.run_external(verilator, ca, cn, config, directory, seed=1,
                                    use_cache=False)
    return {"cycles_per_s": run.result.cycles_per_s, "cycles": run.result.cycles,
            "vectors": len(a), "ok": not run.result.mismatches, "build_s": run.build_s,
            "simulator": run.simulator}
