"""Helpers of the tests of the exported Verilog under Verilator and Icarus
(``test_external.py``, ``test_external_faults.py``: two files, so that pytest-xdist's workers
share them)."""

import json

import numpy as np

from tangent_unit.sim.vectors import ny_sweep_vectors
from tangent_unit.sim import random_vectors, rom_cell_vectors
from docs.generators.external import doc_row
from tests.rtl.inputs import mixed_inputs

__all__ = ["VERILATOR_VECTORS", "ICARUS_VECTORS", "P_IN", "P_OUT", "MEAN_STALL", "MIXED",
           "stream", "report", "assert_all_out", "check_doc"]

#: Vectors per preset under each simulator (the issue asks at least these).
VERILATOR_VECTORS = 1_000_000
ICARUS_VECTORS = 10_000
#: Stalls: the long-run fraction of cycles with the input withheld and the output not ready,
#: in bursts of this mean length (cycles).
P_IN, P_OUT, MEAN_STALL = 0.2, 0.3, 20
#: Pole, near-pole and arbitrary (non-unit) codes in every stream.
MIXED = 4_000


def stream(config, total, *, sweep):
    """Mixed codes, then (with ``sweep``) every Ny code and both ends of every ROM cell, then
    random unit vectors up to ``total``."""
    parts = [mixed_inputs(config, MIXED, np.random.default_rng(21))]
    if sweep:
        parts.append(ny_sweep_vectors(config, seed=22))
        parts.append(rom_cell_vectors(config, seed=23)[:2])
    have = sum(len(p[0]) for p in parts)
    parts.append(random_vectors(max(0, total - have), config, seed=24)[:2])
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def report(run, name, record_property):
    r = run.result
    line = (f"{run.simulator} {name}: {len(r.codes)} vectors, {r.cycles} cycles in "
            f"{r.elapsed_s:.2f} s = {r.cycles_per_s:,.0f} cycles/s, build {run.build_s:.1f} s, "
            f"warnings {json.dumps(run.warnings)}")
    print(line)
    record_property("speed", line)


def assert_all_out(run, count):
    result = run.result
    assert result.ok, result.summary()
    assert len(result.codes) == count and len(result.accepted) == count


def check_doc(name, column, run):
    """docs/verification.md's table gives this run's vectors and cycles (they follow from the
    stream's seeds; the speeds are the machine's)."""
    row = doc_row(name)
    assert row is not None and row[column:column + 2] == (len(run.result.codes),
                                                          run.result.cycles), (
        f"docs/verification.md's simulator table is stale for {name}: run python -m "
        f"docs.generators.external --write")
