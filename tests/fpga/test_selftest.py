"""The self-test design simulated cycle by cycle: the stream that enters the unit is the one
:mod:`fpga.stimulus` predicts, every output is the model's, the CRC is the expected one and
the design says PASS; and it says FAIL on a planted fault (a wrong expected CRC, one output
bit of one vector flipped, a source that draws another stream)."""

import numpy as np
import pytest
from amaranth.hdl import Module, Signal
from amaranth.lib import wiring
from amaranth.sim import Simulator

from tangent_unit.fpga import SelfTest, board_config, stimulus
from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.flags import RTL_FLAG_BITS
from tangent_unit.rtl.tangent_unit import INPUTS, TangentUnit

pytestmark = pytest.mark.sim

#: Vectors of one simulated run (two runs are simulated: the restart is checked too).
VECTORS = 40
#: Enough cycles for two runs of the slowest schedule (II 4) with its latency.
CYCLE_LIMIT = 2 * (VECTORS * 4 + 60)


class FlippedOutput(wiring.Component):
    """The unit with bit ``bit`` of output ``field`` flipped in its ``index``-th output."""

    def __init__(self, config, *, field, bit, index):
        self.inner = TangentUnit(config)
        self.field, self.bit, self.index = field, bit, index
        super().__init__(self.inner.signature)

    def elaborate(self, platform):
        m = Module()
        m.submodules.inner = inner = self.inner
        wiring.connect(m, wiring.flipped(self.i), inner.i)
        count = Signal(16)
        m.d.comb += [self.o.valid.eq(inner.o.valid), inner.o.ready.eq(self.o.ready),
                     self.o.payload.eq(inner.o.payload)]
        with m.If(count == self.index):
            m.d.comb += self.o.payload[self.field].eq(
                inner.o.payload[self.field] ^ (1 << self.bit))
        with m.If(self.o.valid & self.o.ready):
            m.d.sync += count.eq(count + 1)
        return m


def _fields(value, widths):
    out, low = [], 0
    for width, signed in widths:
        field = (value >> low) & ((1 << width) - 1)
        out.append(field - (1 << width) if signed and field >> (width - 1) else field)
        low += width
    return out


def run(dut, cycles=CYCLE_LIMIT):
    """Simulate ``dut`` until its second run ends; every input and output transfer of the
    unit, in order, and the final outputs of the design."""
    config = dut.config
    w_in, w_out = config.in_format.width, config.out_format.width
    unit = dut.unit
    seen = {"in": [], "out": [], "cycles": 0}

    async def bench(ctx):
        async for _, _, iv, ir, ip, ov, orr, op, runs in ctx.tick().sample(
                unit.i.valid, unit.i.ready, unit.i.payload.as_value(),
                unit.o.valid, unit.o.ready, unit.o.payload.as_value(), dut.runs):
            seen["cycles"] += 1
            if iv and ir:
                seen["in"].append(_fields(ip, [(w_in, True)] * len(INPUTS)))
            if ov and orr:
                seen["out"].append(_fields(op, [(w_out, True)] * 3 + [(RTL_FLAG_BITS, False)]))
            if runs >= 2 or seen["cycles"] >= cycles:
                break
        for name in ("done", "passed", "failed", "runs", "crc"):
            seen[name] = ctx.get(getattr(dut, name))

    sim = Simulator(dut)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    return seen


def _model_outputs(config, count):
    a, n = stimulus.stream(config, count)
    result = transform_codes(a, n, config)
    flags = result.flags & ((1 << RTL_FLAG_BITS) - 1)
    return np.concatenate([a, n], axis=1), np.concatenate([result.codes, flags[:, None]],
                                                          axis=1)


CONFIGS = [board_config(c) for c in PRESETS.values()] + [preset("paper")]


@pytest.mark.parametrize("config", CONFIGS, ids=[c.name for c in CONFIGS])
def test_passes_on_the_model_stream(config):
    dut = SelfTest(config, vectors=VECTORS)
    seen = run(dut)
    inputs, outputs = _model_outputs(config, VECTORS)
    # Two runs, each the predicted stream in and the model's outputs out.
    assert seen["runs"] == 2
    assert np.array_equal(np.array(seen["in"]), np.concatenate([inputs, inputs]))
    assert np.array_equal(np.array(seen["out"]), np.concatenate([outputs, outputs]))
    assert dut.expected == stimulus.expected_crc(config, VECTORS)
    assert seen["crc"] == dut.expected
    assert (seen["done"], seen["passed"], seen["failed"]) == (1, 1, 0)


PIPELINED = board_config(preset("paper-pipelined"))
PAPER = board_config(preset("paper"))


@pytest.mark.parametrize("config", [PAPER, PIPELINED], ids=lambda c: c.name)
def test_a_wrong_expected_crc_fails(config):
    good = stimulus.expected_crc(config, VECTORS)
    seen = run(SelfTest(config, vectors=VECTORS, expected=good ^ 1))
    assert seen["crc"] == good
    assert (seen["done"], seen["passed"], seen["failed"]) == (1, 0, 1)


@pytest.mark.parametrize("field, bit, index", [("x", 0, 0), ("y", 15, 17), ("z", 7, 39),
                                               ("flags", 1, 5)])
def test_one_flipped_output_bit_fails(field, bit, index):
    config = PIPELINED
    unit = FlippedOutput(config, field=field, bit=bit, index=index)
    seen = run(SelfTest(config, vectors=VECTORS, unit=unit))
    # The first run saw the flipped bit; the second did not, and the failure stays.
    outputs = _model_outputs(config, VECTORS)[1]
    column = ("x", "y", "z", "flags").index(field)
    assert np.array(seen["out"])[index, column] != outputs[index, column]
    assert seen["runs"] == 2 and seen["crc"] == stimulus.expected_crc(config, VECTORS)
    assert (seen["done"], seen["passed"], seen["failed"]) == (1, 0, 1)


def test_another_stream_fails():
    """A source started from another LFSR state than the expected CRC was computed for."""
    config = PAPER
    seen = run(SelfTest(config, vectors=VECTORS, seed=12345,
                        expected=stimulus.expected_crc(config, VECTORS)))
    assert (seen["done"], seen["passed"], seen["failed"]) == (1, 0, 1)


def test_before_the_first_run_ends_nothing_is_lit():
    seen = run(SelfTest(PAPER, vectors=VECTORS), cycles=VECTORS)
    assert (seen["done"], seen["passed"], seen["failed"]) == (0, 0, 0)


@pytest.mark.parametrize("vectors", [0, 2**32, 1.0, True])
def test_bad_vectors(vectors):
    with pytest.raises(ValueError, match=rf"^`vectors` must be an integer between 1 and "
                                         rf"4294967295, not {vectors!r}$"):
        SelfTest(PAPER, vectors=vectors)


def test_bad_seed():
    with pytest.raises(ValueError, match=r"^`seed` must be an integer between 1 and "
                                         r"0xffffffff, not 0$"):
        SelfTest(PAPER, vectors=4, seed=0)
