"""Helpers of the formal tests (``test_formal.py``: the drawn forms and the checks of the
wrapper; ``test_formal_closed.py``: the timing-closed forms; two files, so that
pytest-xdist's workers share the proofs)."""

import dataclasses
import functools

from tangent_unit.models.config import preset
from tangent_unit.rtl.export import VERILOG_FILE, export_files
from tangent_unit.sim import formal
from tangent_unit.sim.mutations import mutate
from ._tools import require

__all__ = ["PRESETS", "BMC_DEPTH", "PLANTED", "config_of", "verilog_of", "prove",
           "proven_by_induction", "fails_on_a_planted_bug"]

#: Every preset (each runs one of the schedules: accurate the ii2 one with wider formats, nxz
#: the pipelined one with ten multipliers), in both forms. ``floor`` (its six proofs take
#: about 40 s on two cores) is proved by ``python -m docs.generators.formal`` only, for the table in
#: docs/verification.md; its tag walk is checked below.
PRESETS = ["paper", "paper-ii2", "paper-pipelined", "accurate", "nxz"]
#: Depth of the bounded runs that must find a planted bug from reset: the stalls, the
#: vectors and (timing-closed) the pipeline and a filled output buffer fit in it.
BMC_DEPTH = {"drawn": 12, "closed": 24}


def config_of(name, form):
    return dataclasses.replace(preset(name), timing=form)


@functools.cache
def verilog_of(name, form):
    """The exported Verilog, once a session for each configuration."""
    return export_files(config_of(name, form))[VERILOG_FILE]


def prove(name, form, tmp_path, mode, depth, props, verilog=None):
    require(formal.available(), "yowasp-sby with z3")
    result = formal.prove(config_of(name, form), tmp_path, mode=mode, depth=depth, props=props,
                          verilog=verilog or verilog_of(name, form))
    steps = f", {result.induction_steps}-inductive" if result.induction_steps else ""
    print(f"{name} {form} {mode} depth {depth} {','.join(props)}: {result.status} in "
          f"{result.seconds:.1f} s{steps}")
    return result


#: (preset, form, mutation, properties): each must FAIL with a counterexample from reset
#: (BMC: an induction that fails without one would only say UNKNOWN).
PLANTED = [
    ("paper", "drawn", "advance-on-ready", ["timing"]),
    ("paper", "drawn", "ignore-schedule", ["ii"]),
    ("paper-ii2", "drawn", "ignore-schedule", ["ii"]),
    ("paper-pipelined", "drawn", "ready-during-reset", ["reset"]),
    ("paper", "drawn", "no-reset", ["reset"]),
    ("paper-ii2", "drawn", "hold-broken", ["hold"]),
    ("paper", "drawn", "hold-broken-x", ["hold"]),
    ("accurate", "drawn", "hold-broken-flags", ["hold"]),
    ("paper", "drawn", "advance-ignores-ready", ["scoreboard"]),
    ("paper-pipelined", "drawn", "advance-ignores-ready", ["scoreboard"]),
    ("nxz", "drawn", "stage-loads-while-stalled", ["scoreboard"]),
    ("paper", "closed", "ignore-credit", ["timing"]),
    ("paper-ii2", "closed", "ignore-schedule", ["ii"]),
    ("paper", "closed", "ready-during-reset", ["reset"]),
    ("paper-pipelined", "closed", "no-reset", ["reset"]),
    ("paper", "closed", "fifo-read-while-stalled", ["hold"]),
    ("paper", "closed", "fifo-overwrite", ["scoreboard"]),
    ("paper-pipelined", "closed", "fifo-reread", ["scoreboard"]),
    # nxz's timing-closed form carries its long delays in memory (Config.delays).
    ("nxz", "closed", "delay-read-late", ["scoreboard"]),
]


def proven_by_induction(name, form, props, tmp_path):
    result = prove(name, form, tmp_path, "prove", formal.INDUCTION_DEPTH, props)
    assert result.passed, result.log


def fails_on_a_planted_bug(name, form, mutation, props, tmp_path):
    text = mutate(verilog_of(name, form), mutation)
    result = prove(name, form, tmp_path, "bmc", BMC_DEPTH[form], props, verilog=text)
    assert not result.passed and result.status == "FAIL", result.log
