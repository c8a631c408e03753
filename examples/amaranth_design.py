"""The unit inside your own Amaranth design: a component of yours that puts a FIFO in front of
the unit (say, where vectors arrive in bursts from a rasterizer), connected by
``amaranth.lib.stream`` through ``wiring.connect``, simulated, and checked against the
bit-exact model.

Run it: ``python examples/amaranth_design.py [PRESET]`` (default ``paper-closed``); it prints
one line and exits 0 when every output matches the model, bit for bit.
"""

import sys

import numpy as np
from amaranth import Elaboratable, Module
from amaranth.lib import fifo, stream, wiring
from amaranth.lib.wiring import In, Out
from amaranth.sim import Simulator

from tangent_unit.models import preset
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.reference import random_unit_pairs
from tangent_unit.rtl import TangentUnit
from tangent_unit.rtl.tangent_unit import input_layout, output_layout

__all__ = ["BufferedUnit", "run"]


class BufferedUnit(wiring.Component):
    """A user's design: a 16-vector FIFO, then the unit. Its ports are streams of the unit's
    own payloads, so anything that speaks ``amaranth.lib.stream`` connects to it."""

    def __init__(self, config, depth=16):
        self.config, self.depth = config, depth
        super().__init__({"i": In(stream.Signature(input_layout(config))),
                          "o": Out(stream.Signature(output_layout(config)))})

    def elaborate(self, platform):
        m = Module()
        m.submodules.unit = unit = TangentUnit(self.config)
        layout = input_layout(self.config)
        m.submodules.buffer = buffer = fifo.SyncFIFOBuffered(width=layout.size,
                                                             depth=self.depth)
        # The FIFO's ports are plain signals; the unit's are a stream: wire them by hand on
        # this side, and connect the unit's output stream to ours.
        m.d.comb += [
            buffer.w_data.eq(self.i.payload), buffer.w_en.eq(self.i.valid),
            self.i.ready.eq(buffer.w_rdy),
            unit.i.payload.eq(buffer.r_data), unit.i.valid.eq(buffer.r_rdy),
            buffer.r_en.eq(unit.i.ready),
        ]
        wiring.connect(m, wiring.flipped(self.o), unit.o)
        return m


def run(name="paper-closed", count=64, seed=1):
    """Simulate ``count`` random vectors through :class:`BufferedUnit` of preset ``name``
    with a stalling consumer; returns the number of outputs that differ from the model."""
    config = preset(name)
    a, n = random_unit_pairs(count, seed=seed)
    (a, _), (n, _) = config.in_format.encode(a), config.in_format.encode(n)
    expected = transform_codes(a, n, config)
    dut = BufferedUnit(config)
    got = []

    async def producer(ctx):
        for k in range(count):
            ctx.set(dut.i.payload, {"ax": a[k, 0], "ay": a[k, 1], "az": a[k, 2],
                                    "nx": n[k, 0], "ny": n[k, 1], "nz": n[k, 2]})
            ctx.set(dut.i.valid, 1)
            await ctx.tick().until(dut.i.ready)
        ctx.set(dut.i.valid, 0)

    async def consumer(ctx):
        rng = np.random.default_rng(seed)
        while len(got) < count:
            ready = bool(rng.random() < 0.6)        # the consumer stalls 40% of cycles
            ctx.set(dut.o.ready, ready)
            _, _, valid, payload = await ctx.tick().sample(dut.o.valid, dut.o.payload)
            if ready and valid:
                got.append((payload.x, payload.y, payload.z, payload.flags))

    sim = Simulator(dut)
    sim.add_clock(1e-6)
    sim.add_testbench(producer)
    sim.add_testbench(consumer)
    sim.run()
    want = [(*map(int, expected.codes[k]), int(expected.flags[k])) for k in range(count)]
    return sum(g != w for g, w in zip(got, want)) + abs(len(got) - count)


if __name__ == "__main__":
    name = sys.argv[1] if len(sys.argv) > 1 else "paper-closed"
    wrong = run(name)
    print(f"{name} behind a 16-vector FIFO: 64 vectors, {wrong} differ from the bit-exact model")
    sys.exit(1 if wrong else 0)
