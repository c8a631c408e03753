"""The exported Verilog of every preset under Verilator (over a million vectors each) and
Icarus (over ten thousand), every bit of every output against the bit-exact model and every
cycle's handshake against the lockstep timing, under bursty random stalls with random bits on
the idle input; every Ny code and both ends of every ROM cell among them."""

import numpy as np
import pytest

from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.families.formula9.rom import rom_address, rom_cells, rom_key, rom_ny_cells
from tangent_unit.sim import random_vectors, verilator
from tangent_unit.sim.external import run_external
from tangent_unit.rtl.schedule import schedule_for
from docs.generators.external import run_stream
from ._external import (MEAN_STALL, P_IN, P_OUT, VERILATOR_VECTORS, assert_all_out, check_doc,
                        report, stream)
from ._tools import require

pytestmark = [pytest.mark.slow, pytest.mark.sim]


@pytest.mark.parametrize("name", list(PRESETS))
def test_verilator_bit_exact_under_stalls(name, tmp_path, record_property):
    require(verilator.available(), "Verilator")
    config = preset(name)
    a, n = stream(config, VERILATOR_VECTORS, sweep=True)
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
    report(run, name, record_property)
    assert_all_out(run, len(a))
    # The stalls were real: the run took more cycles than a vector every II cycles.
    assert run.result.cycles > len(a) * schedule_for(config).ii
    check_doc(name, 0, run)


@pytest.mark.parametrize("name", ["paper", "paper-pipelined", "floor"])
def test_verilator_timing_closed_forms(name, tmp_path):
    # The timing-closed form's Verilog, every bit and every cycle (its own timing reference);
    # floor's carries its long delays in memories (Config.delays).
    require(verilator.available(), "Verilator")
    config = preset(name).replace(name=f"{name}-closed", timing="closed")
    a, n, _ = random_vectors(20_000, config, seed=26)
    run = run_external(verilator, a, n, config, tmp_path, p_in=P_IN, p_out=P_OUT,
                       mean_stall=MEAN_STALL, seed=27)
    assert_all_out(run, len(a))
