"""The waveform picture's VCD reading: the values it takes are the simulation's own."""

import numpy as np

from tangent_unit.models.config import preset
from tangent_unit.models.reference import random_unit_pairs
from tangent_unit.sim.harness import simulate
from tangent_unit.sim.timing import IN_VALID, OUT_READY
from tangent_unit.waveform import plot_waveform, read_vcd, unit_signals


def test_vcd_values_are_the_recorded_handshake(tmp_path):
    config = preset("paper")
    a, n = random_unit_pairs(5, seed=3)
    fmt = config.in_format
    vcd = tmp_path / "w.vcd"
    result = simulate(fmt.encode(a)[0], fmt.encode(n)[0], config, p_in=0.3, p_out=0.3, seed=4,
                      vcd=str(vcd))
    changes, widths, period = read_vcd(str(vcd))
    assert widths["i__valid"] == 1 and widths["mul5_b"] > 1
    names = unit_signals(widths)
    assert names[:4] == ["i__valid", "i__ready", "o__valid", "o__ready"]
    assert "valid_1" in names and "mul1_a" in names and not any("[" in n for n in names)
    rises = [t for t, v in changes["clk"] if v == 1]

    def at(name, time):
        value = 0
        for t, v in changes[name]:
            if t > time:
                break
            value = v
        return value
    # The harness records each cycle's in_valid and out_ready; the picture samples them just
    # before each rising edge, as the registers do.
    record = result.record
    assert len(rises) >= len(record)
    got_valid = np.array([at("i__valid", t - 1) for t in rises[:len(record)]])
    got_ready = np.array([at("o__ready", t - 1) for t in rises[:len(record)]])
    assert ((record & IN_VALID) != 0).astype(int).tolist() == got_valid.tolist()
    assert ((record & OUT_READY) != 0).astype(int).tolist() == got_ready.tolist()
    png = tmp_path / "w.png"
    assert plot_waveform(str(vcd), str(png), cycles=20) == names
    assert png.read_bytes()[:4] == b"\x89PNG"
