"""Drives the RTL cycle by cycle and compares it with the models: bit for bit with the
fixed-point model, within the error budget with the float reference."""

from .harness import CLOCK_PERIOD, simulate
from .results import MISMATCH_KINDS, Mismatch, SimResult
from .vectors import random_vectors, rom_cell_vectors

__all__ = ["simulate", "CLOCK_PERIOD", "SimResult", "Mismatch", "MISMATCH_KINDS",
           "random_vectors", "rom_cell_vectors"]
