"""Planted bugs of the project's commands room (see :mod:`sim.mutants`)."""

from .._mutant import planted

__all__ = ["MUTANTS", "KINDS"]

#: What this room's mutants plant, one word each for the table.
KINDS = ()

MUTANTS = ()
