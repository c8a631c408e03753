"""Drives the RTL cycle by cycle and compares it with the models: bit for bit with the
fixed-point model, within the error budget with the float reference; runs the exported
Verilog under Verilator (:mod:`sim.verilator`) and Icarus (:mod:`sim.icarus`) and proves its
stream interface with SymbiYosys (:mod:`sim.formal`); plants bugs in the exported Verilog
(:mod:`sim.mutations`) and in the Python that generates the model and the RTL
(:mod:`sim.source_mutants`, run against the tests by :mod:`sim.mutation_runner`)."""

from tangent_unit._lazy import lazy_exports

__all__ = ["simulate", "simulate_classic", "CLOCK_PERIOD", "SimResult", "Mismatch",
           "MISMATCH_KINDS",
           "random_vectors", "rom_cell_vectors", "ny_sweep_vectors", "run_external",
           "ExternalRun"]

# Each name from its module, imported on first use (importing one module imports no other).
lazy_exports(__name__, {
    ".harness": ("CLOCK_PERIOD", "simulate", "simulate_classic"),
    ".results": ("MISMATCH_KINDS", "Mismatch", "SimResult"),
    ".vectors": ("ny_sweep_vectors", "random_vectors", "rom_cell_vectors"),
    ".external": ("ExternalRun", "run_external"),
})
