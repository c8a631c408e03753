"""Tables of planted bugs beyond the datapath's code (:mod:`sim.source_mutants` holds that one
and joins these to it): each module is one room of the project, its mutants (:data:`MUTANTS`)
and the bug kinds they plant (:data:`KINDS`). A mutant here names the tests that exist for it
(``tests``): the run gives it those, not the datapath's selection.

Modules: :mod:`.scenes` (the renderer and its numbers), :mod:`.bench` (the benchmark's claims
and choices, ``fit``), :mod:`.commands` (the command line's argument checks and reports),
:mod:`.hardware` (the timing-closed plan, the export's sheet, the FPGA reports, the
renormalizing datapath).
"""

#: The table modules, in the order their mutants follow the datapath's.
TABLES = ("hardware", "commands", "scenes", "bench")

__all__ = ["TABLES"]
