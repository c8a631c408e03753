"""The exported Verilog of every preset under Verilator (over a million vectors each) and
Icarus (over ten thousand), every bit of every output against the bit-exact model and every
cycle's handshake against the lockstep timing, under bursty random stalls with random bits on
the idle input; every Ny code and both ends of every ROM cell among them."""

import json

import numpy as np
import pytest

from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.families.formula9.rom import rom_address, rom_cells, rom_key, rom_ny_cells
from tangent_unit.sim import icarus, random_vectors, rom_cell_vectors, verilator
from tangent_unit.sim.external import run_external
from tangent_unit.sim.mutations import NotApplicable, mutate
from tangent_unit.sim.vectors import ny_sweep_vectors
from tangent_unit.rtl.export import export_files, VERILOG_FILE
from tangent_unit.rtl.schedule import schedule_for
from docs.generators.external import doc_row, run_stream
from tests.rtl.inputs import mixed_inputs
from ._tools import require

pytestmark = [pytest.mark.slow, pytest.mark.sim]

#: Vectors per preset under each simulator (the issue asks at least these).
VERILATOR_VECTORS = 1_000_000
ICARUS_VECTORS = 10_000
#: Stalls: the long-run fraction of cycles with the input withheld and the output not ready,
#: in bursts of this mean length (cycles).
P_IN, P_OUT, MEAN_STALL = 0.2, 0.3, 20
#: Pole, near-pole and arbitrary (non-unit) codes in every stream.
MIXED = 4_000


def _stream(config, total, *, sweep):
    """Mixed codes, then (with ``sweep``) every Ny code and both ends of every ROM cell, then
    random unit vectors up to ``total``."""
    parts = [mixed_inputs(config, MIXED, np.random.default_rng(21))]
    if sweep:
        parts.append(ny_sweep_vectors(config, seed=22))
        parts.append(rom_cell_vectors(config, seed=23)[:2])
    have = sum(len(p[0]) for p in parts)
    parts.append(random_vectors(max(0, total - have), config, seed=24)[:2])
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def _report(run, name, record_property):
    r = run.result
    line = (f"{run.simulator} {name}: {len(r.codes)} vectors, {r.cycles} cycles in "
            f"{r.elapsed_s:.2f} s = {r.cycles_per_s:,.0f} cycles/s, build {run.build_s:.1f} s, "
            f"warnings {json.dumps(run.warnings)}")
    print(line)
    record_property("speed", line)


def _assert_all_out(run, count):
    result = run.result
    assert result.ok, result.summary()
    assert len(result.codes) == count and len(result.accepted) == count


@pytest.mark.parametrize("name", list(PRESETS))
def test_verilator_bit_exact_under_stalls(name, tmp_path, record_property):
    require(verilator.available(), "Verilator")
    config = preset(name)
    a, n = _stream(config, VERILATOR_VECTORS, sweep=True)
    assert len(a) >= VERILATOR_VECTORS
    # Every Ny code of the format is in the stream, and both ends of every used ROM cell.
    fmt = config.in_format
    assert np.array_equal(np.unique(n[:, 1]), np.arange(fmt.min_code, fmt.max_code + 1))
    if config.r_from == "ny":
        lo, hi, used = rom_cells(config)
        assert np.isin(np.concatenate([lo[used], hi[used]]), np.abs(n[:, 1])).all()
    elif config.r_from == "rsqrt":
        # The table on the normalized m: every cell from m = 1 up is read.
        from tangent_unit.models.families.rsqrt.datapath import rsqrt_address, rsqrt_layout
        address, _, _ = rsqrt_address(n, config)
        low = rsqrt_layout(config)[2]
        assert set(range(low, config.rom_entries)) <= set(np.unique(address).tolist())
    else:
        # The h key: every cell unit normals reach is read (rom_cell_vectors puts h at both
        # ends of each).
        _, _, used = rom_ny_cells(config)
        address, _ = rom_address(rom_key(n, config), config)
        assert set(np.flatnonzero(used)) <= set(np.unique(address).tolist())
    run = run_stream(verilator, name, tmp_path)
    _report(run, name, record_property)
    _assert_all_out(run, len(a))
    # The stalls were real: the run took more cycles than a vector every II cycles.
    assert run.result.cycles > len(a) * schedule_for(config).ii
    _check_doc(name, 0, run)


@pytest.mark.parametrize("name", ["paper", "paper-pipelined"])
def test_verilator_timing_closed_forms(name, tmp_path):
    # The timing-closed form's Verilog, every bit and every cycle (its own timing reference).
    require(verilator.available(), "Verilator")
    config = preset(name).replace(name=f"{name}-closed", timing="closed")
    a, n, _ = random_vectors(20_000, config, seed=26)
    run = run_external(verilator, a, n, config, tmp_path, p_in=P_IN, p_out=P_OUT,
                       mean_stall=MEAN_STALL, seed=27)
    _assert_all_out(run, len(a))


@pytest.mark.parametrize("name", list(PRESETS))
def test_icarus_bit_exact_under_stalls(name, tmp_path, record_property):
    require(icarus.available(), "Icarus Verilog (iverilog)")
    config = preset(name)
    a, n = _stream(config, ICARUS_VECTORS, sweep=False)
    run = run_stream(icarus, name, tmp_path)
    _report(run, name, record_property)
    _assert_all_out(run, len(a))
    _check_doc(name, 2, run)


def _check_doc(name, column, run):
    """docs/verification.md's table gives this run's vectors and cycles (they follow from the
    stream's seeds; the speeds are the machine's)."""
    row = doc_row(name)
    assert row is not None and row[column:column + 2] == (len(run.result.codes),
                                                          run.result.cycles), (
        f"docs/verification.md's simulator table is stale for {name}: run python -m "
        f"docs.generators.external --write")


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
    a, n = _stream(config, 3_000, sweep=False)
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
    a, n = _stream(SKIP, 20_000 if sim == "verilator" else 5_000, sweep=False)
    cull = np.random.default_rng(28).integers(0, 2, len(a))
    run = run_external(simulator, a, n, SKIP, tmp_path / "skip", p_in=P_IN, p_out=P_OUT,
                       mean_stall=MEAN_STALL, seed=29, cull=cull)
    _assert_all_out(run, len(a))
    assert np.count_nonzero(run.result.flags & 8) > len(a) // 8        # SKIP taken
    # The bench must really drive in_cull: checked against cull bits it did not drive, the
    # same run fails (a seen-to-fail check of the port's wiring).
    from tangent_unit.sim.external import check_run, read_outputs, write_stream
    bench = write_stream(tmp_path / "skip", a, n, SKIP, p_in=P_IN, p_out=P_OUT,
                         mean_stall=MEAN_STALL, seed=29, cull=cull)
    codes, flags, record = read_outputs(tmp_path / "skip", bench)
    wrong = check_run(a, n, SKIP, codes, flags, record, bench, 0.0, cull=1 - cull)
    assert {m.kind for m in wrong.mismatches} >= {"bits", "timing"}
