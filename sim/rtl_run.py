"""A stream of vectors through the RTL, with no stalls, under the simulator asked for: the
exported Verilog under Verilator (its build cached by the Verilog's digest,
:func:`sim.verilator.build`; about a thousand times Amaranth's cycles a second) or the
Amaranth design under Amaranth's own simulator (:func:`sim.simulate`, what the cycle-level
tests use). Both are checked bit for bit against the bit-exact model and cycle by cycle
against the lockstep timing; the scenes (:mod:`scenes.rtl_tile`, :mod:`scenes.skip`) run
their pixels through here."""

import tempfile

from . import verilator
from .external import run_external
from .harness import simulate

__all__ = ["RTL_SIMULATORS", "default_simulator", "simulator_label", "run_rtl"]

#: The simulators a scene's RTL runs under.
RTL_SIMULATORS = ("verilator", "amaranth")


def default_simulator():
    """``"verilator"`` where the program is found, else ``"amaranth"``."""
    return "verilator" if verilator.available() else "amaranth"


def _check(simulator):
    if simulator not in RTL_SIMULATORS:
        raise ValueError(f"unknown RTL simulator {simulator!r}; expected one of "
                         f"{', '.join(RTL_SIMULATORS)}")
    if simulator == "verilator" and not verilator.available():
        raise ValueError("the RTL simulator 'verilator' is not installed (no `verilator` "
                         "program on the PATH); install it or take 'amaranth'")


def simulator_label(simulator):
    """The simulator's name and version, as the scene's summary gives it."""
    _check(simulator)
    if simulator == "verilator":
        return verilator.version()
    import amaranth
    return f"Amaranth {amaranth.__version__} simulator"


def run_rtl(a, n, config, *, simulator, cull=None, frame=None, cache_dir=None):
    """Run the vectors ``a``, ``n`` (codes of ``config.in_format``, (k, 3) int64) through
    ``config``'s RTL under ``simulator`` (one of :data:`RTL_SIMULATORS`), input always
    valid and output always ready, and check every output and every cycle's handshake
    (``cull``, ``frame``: as :func:`sim.simulate` takes them; ``cache_dir``: Verilator's
    build cache, default :func:`sim.verilator.default_cache_dir`).

    Returns
    -------
    (SimResult, build) : the run (``mismatches`` empty where it matched), and for Verilator
        the :class:`~sim.external.ExternalRun` without its result (None under Amaranth)

    Raises
    ------
    ValueError
        An unknown simulator, or Verilator asked for and not installed.
    """
    _check(simulator)
    if simulator == "amaranth":
        return simulate(a, n, config, check_budget=False, cull=cull, frame=frame), None
    with tempfile.TemporaryDirectory(prefix="tangent-unit-rtl-") as directory:
        run = run_external(verilator, a, n, config, directory, p_in=0.0, p_out=0.0,
                           cull=cull, frame=frame, cache_dir=cache_dir)
    return run.result, run
