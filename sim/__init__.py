"""Drives the RTL cycle by cycle and compares it with the models: bit for bit with the
fixed-point model, within the error budget with the float reference; runs the exported
Verilog under Verilator (:mod:`sim.verilator`) and Icarus (:mod:`sim.icarus`) and proves its
stream interface with SymbiYosys (:mod:`sim.formal`); plants bugs in the exported Verilog
(:mod:`sim.mutations`) and in the Python that generates the model and the RTL
(:mod:`sim.source_mutants`, run against the tests by :mod:`sim.mutation_runner`)."""

from .harness import CLOCK_PERIOD, simulate, simulate_classic
from .results import MISMATCH_KINDS, Mismatch, SimResult
from .vectors import ny_sweep_vectors, random_vectors, rom_cell_vectors
from .external import ExternalRun, run_external

__all__ = ["simulate", "simulate_classic", "CLOCK_PERIOD", "SimResult", "Mismatch",
           "MISMATCH_KINDS",
           "random_vectors", "rom_cell_vectors", "ny_sweep_vectors", "run_external",
           "ExternalRun"]
