"""The stream interface of the exported Verilog of every schedule, proven with SymbiYosys and
z3 (sim/formal.py): by k-induction (unbounded) for the lockstep timing, the II, the hold of a
stalled output and the reset flush, by BMC for the scoreboard of one symbolic vector; and each
property seen to fail on a planted bug in the Verilog text."""

import pytest

from models.config import preset
from rtl.export import VERILOG_FILE, export_files
from sim import formal
from sim.mutations import mutate
from ._tools import require

pytestmark = pytest.mark.slow

#: One preset per schedule (accurate runs the ii2 schedule with another datapath).
SCHEDULES = ["paper", "paper-ii2", "paper-pipelined", "accurate"]
#: k of the induction, and the depth of the bounded scoreboard (cycles from reset: several
#: vectors through the unit under any stall pattern). The II = 2 schedule shares MUL1 between
#: Axyz and ny*D, so its z path keeps a multiplier after the constants fold: z3 takes 9 s at
#: depth 12 there and minutes at 20; the pipelined one took 240 s at 20 (12 carries 8 vectors
#: through); accurate (the same schedule, wider formats) over 4 minutes
#: at depth 12.
INDUCTION_DEPTH = 4
BMC_DEPTH = {"paper": 20, "paper-pipelined": 12, "paper-ii2": 12, "accurate": 8}
INDUCTIVE = ["timing", "ii", "reset"]


@pytest.fixture(autouse=True)
def _tools():
    require(formal.available(), "yowasp-sby with z3")


def _prove(name, tmp_path, mode, depth, props, verilog=None):
    result = formal.prove(preset(name), tmp_path, mode=mode, depth=depth, props=props,
                          verilog=verilog)
    print(f"{name} {mode} depth {depth} {','.join(props)}: {result.status} in "
          f"{result.seconds:.1f} s")
    return result


@pytest.mark.parametrize("name", SCHEDULES)
def test_handshake_proven_by_induction(name, tmp_path):
    result = _prove(name, tmp_path, "prove", INDUCTION_DEPTH, INDUCTIVE)
    assert result.passed, result.log


@pytest.mark.parametrize("name", SCHEDULES)
def test_stalled_output_holds_proven_by_induction(name, tmp_path):
    result = _prove(name, tmp_path, "prove", INDUCTION_DEPTH, ["hold"])
    assert result.passed, result.log


@pytest.mark.parametrize("name", SCHEDULES)
def test_scoreboard_bounded(name, tmp_path):
    result = _prove(name, tmp_path, "bmc", BMC_DEPTH[name], ["scoreboard"])
    assert result.passed, result.log


#: (preset, mutation, properties): each must FAIL with a counterexample from reset (BMC: an
#: induction that fails without one would only say UNKNOWN).
PLANTED = [
    ("paper", "advance-on-ready", ["timing"]),
    ("paper", "ignore-schedule", ["ii"]),
    ("paper-ii2", "ignore-schedule", ["ii"]),
    ("paper-pipelined", "ready-during-reset", ["reset"]),
    ("paper", "no-reset", ["reset"]),
    ("paper-ii2", "hold-broken", ["hold"]),
    ("paper", "advance-ignores-ready", ["scoreboard"]),
    ("paper-pipelined", "advance-ignores-ready", ["scoreboard"]),
]


@pytest.mark.parametrize("name, mutation, props", PLANTED)
def test_each_property_fails_on_a_planted_bug(name, mutation, props, tmp_path):
    text = mutate(export_files(preset(name))[VERILOG_FILE], mutation)
    result = _prove(name, tmp_path, "bmc", BMC_DEPTH[name], props, verilog=text)
    assert not result.passed and result.status == "FAIL", result.log
