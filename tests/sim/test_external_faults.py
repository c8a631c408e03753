"""The exported Verilog under Icarus (over ten thousand vectors each), and planted bugs in the
Verilog and run-time skip under both simulators (the Verilator runs of every preset are in
test_external.py)."""

import numpy as np
import pytest

from tangent_unit.models.config import PRESETS, preset
from tangent_unit.sim import icarus, verilator
from tangent_unit.sim.external import run_external
from tangent_unit.sim.mutations import NotApplicable, mutate
from tangent_unit.rtl.export import export_files, VERILOG_FILE
from docs.generators.external import run_stream
from ._external import (ICARUS_VECTORS, MEAN_STALL, P_IN, P_OUT, assert_all_out, check_doc,
                        report, stream)
from ._tools import require

pytestmark = [pytest.mark.slow, pytest.mark.sim]


@pytest.mark.parametrize("name", list(PRESETS))
def test_icarus_bit_exact_under_stalls(name, tmp_path, record_property):
    require(icarus.available(), "Icarus Verilog (iverilog)")
    config = preset(name)
    a, n = stream(config, ICARUS_VECTORS, sweep=False)
    run = run_stream(icarus, name, tmp_path)
    report(run, name, record_property)
    assert_all_out(run, len(a))
    check_doc(name, 2, run)


#: Planted bugs in the exported text and the kinds of mismatch each must raise.
FAULTS = [
    ("paper", "rom-enable-without-valid", {"bits"}),
    ("paper", "advance-on-ready", {"timing"}),
    ("paper-ii2", "advance-ignores-ready", {"missing", "timing"}),
    ("paper-ii2", "ignore-schedule", {"bits", "timing"}),
    ("paper-pipelined", "hold-broken", {"bits"}),
]


@pytest.mark.parametrize("name, mutation, kinds", FAULTS)
@pytest.mark.parametrize("sim", ["verilator", "icarus"])
def test_planted_bugs_in_the_verilog_are_caught(sim, name, mutation, kinds, tmp_path):
    simulator = {"verilator": verilator, "icarus": icarus}[sim]
    require(simulator.available(), sim)
    config = preset(name)
    text = mutate(export_files(config)[VERILOG_FILE], mutation)
    a, n = stream(config, 3_000, sweep=False)
    try:
        run = run_external(simulator, a, n, config, tmp_path, p_in=P_IN, p_out=P_OUT,
                           mean_stall=MEAN_STALL, seed=27, verilog=text)
    except RuntimeError as error:       # a bench that hangs has caught it too
        assert "HANG" in str(error)
        return
    found = {m.kind for m in run.result.mismatches}
    assert kinds <= found, run.result.summary()


def test_a_mutation_that_does_not_apply_says_so():
    text = export_files(preset("paper-pipelined"))[VERILOG_FILE]
    with pytest.raises(NotApplicable, match=r"^mutation 'ignore-schedule': 0 matches of "):
        mutate(text, "ignore-schedule")
    with pytest.raises(ValueError, match=r"^unknown mutation 'x'; expected one of "):
        mutate(text, "x")


#: The paper's unit with run-time skip: its extra input ``in_cull`` and its variable spacing.
SKIP = preset("paper").replace(name="paper-skip", skip="facing")


@pytest.mark.parametrize("sim", ["verilator", "icarus"])
def test_run_time_skip_under_both_simulators(sim, tmp_path):
    simulator = {"verilator": verilator, "icarus": icarus}[sim]
    require(simulator.available(), sim)
    a, n = stream(SKIP, 20_000 if sim == "verilator" else 5_000, sweep=False)
    cull = np.random.default_rng(28).integers(0, 2, len(a))
    run = run_external(simulator, a, n, SKIP, tmp_path / "skip", p_in=P_IN, p_out=P_OUT,
                       mean_stall=MEAN_STALL, seed=29, cull=cull)
    assert_all_out(run, len(a))
    assert np.count_nonzero(run.result.flags & 8) > len(a) // 8        # SKIP taken
    # The bench must really drive in_cull: checked against cull bits it did not drive, the
    # same run fails (a seen-to-fail check of the port's wiring).
    from tangent_unit.sim.external import check_run, read_outputs, write_stream
    bench = write_stream(tmp_path / "skip", a, n, SKIP, p_in=P_IN, p_out=P_OUT,
                         mean_stall=MEAN_STALL, seed=29, cull=cull)
    codes, flags, record = read_outputs(tmp_path / "skip", bench)
    wrong = check_run(a, n, SKIP, codes, flags, record, bench, 0.0, cull=1 - cull)
    assert {m.kind for m in wrong.mismatches} >= {"bits", "timing"}
