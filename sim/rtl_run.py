"""A stream of vectors through the RTL, with no stalls, under the simulator asked for: the
exported Verilog under Verilator (its build cached by the Verilog's digest,
:func:`sim.verilator.build`; about a thousand times Amaranth's cycles a second) or the
Amaranth design under Amaranth's own simulator (:func:`sim.simulate`, what the cycle-level
tests use). Both are checked bit for bit against the bit-exact model and cycle by cycle
against the lockstep timing; the scenes (:mod:`scenes.rtl_tile`, :mod:`scenes.skip`) run
their pixels through here."""

import tempfile
from dataclasses import dataclass
from typing import Callable

from . import verilator
from .external import run_external
from .harness import simulate

__all__ = ["RtlSimulator", "RTL_SIMULATORS", "rtl_simulator", "default_simulator",
           "simulator_label", "run_rtl"]


def _amaranth_label():
    import amaranth
    return f"Amaranth {amaranth.__version__} simulator"


def _on_amaranth(a, n, config, *, cull, frame, cache_dir):
    return simulate(a, n, config, check_budget=False, cull=cull, frame=frame), None


def _on_verilator(a, n, config, *, cull, frame, cache_dir):
    with tempfile.TemporaryDirectory(prefix="tangent-unit-rtl-") as directory:
        run = run_external(verilator, a, n, config, directory, p_in=0.0, p_out=0.0,
                           cull=cull, frame=frame, cache_dir=cache_dir)
    return run.result, run


@dataclass(frozen=True)
class RtlSimulator:
    """A simulator a scene's RTL runs under.

    Attributes
    ----------
    name : str
    whole_frame : bool, fast enough that a scene runs every pixel through it by default
        (else a tile and a sample: :func:`scenes.rtl_tile.rtl_defaults`)
    available : function, whether it can run here
    label : function, its name and version, as the scene's summary gives it
    run : function, :func:`run_rtl` on it
    """

    name: str
    whole_frame: bool
    available: Callable[[], bool]
    label: Callable[[], str]
    run: Callable


#: The simulators a scene's RTL runs under, by name, the preferred first.
RTL_SIMULATORS = {
    # Looked up when asked (``verilator.available`` may be replaced: a test, a user's stub).
    "verilator": RtlSimulator("verilator", True,
                              lambda: verilator.available(), lambda: verilator.version(),
                              _on_verilator),
    "amaranth": RtlSimulator("amaranth", False, lambda: True,
                             _amaranth_label, _on_amaranth),
}


def rtl_simulator(name):
    """The :class:`RtlSimulator` called ``name``.

    Raises
    ------
    ValueError
        No simulator of that name.
    """
    if name not in RTL_SIMULATORS:
        raise ValueError(f"unknown RTL simulator {name!r}; expected one of "
                         f"{', '.join(RTL_SIMULATORS)}")
    return RTL_SIMULATORS[name]


def default_simulator():
    """The first of :data:`RTL_SIMULATORS` that can run here (Verilator where the program
    is found, else Amaranth's)."""
    return next(s.name for s in RTL_SIMULATORS.values() if s.available())


def _check(simulator):
    found = rtl_simulator(simulator)
    if not found.available():
        raise ValueError(f"the RTL simulator {simulator!r} is not installed (no `{simulator}` "
                         f"program on the PATH); install it or take '{default_simulator()}'")
    return found


def simulator_label(simulator):
    """The simulator's name and version, as the scene's summary gives it."""
    return _check(simulator).label()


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
    return _check(simulator).run(a, n, config, cull=cull, frame=frame, cache_dir=cache_dir)
