"""``TangentUnit``: formula (9) in Amaranth, built from a schedule by one generic builder.

The pipeline moves in lockstep: every register (the stage valid bits, the data registers,
the multipliers' output registers, the ROM read port) advances when the output stage is empty
or the consumer is ready, and holds otherwise, so back-pressure stalls the whole unit and
nothing is lost, duplicated or reordered. A new vector is accepted when no vector in flight
sits at a forbidden distance of the schedule (see :mod:`rtl.schedule`), which gives one vector
every ``ii`` cycles. The shared multipliers' operand multiplexers select the product of the
cycle that holds a valid vector.
"""

from amaranth.hdl import Cat, Module, Mux, ResetSignal, Signal, signed, unsigned
from amaranth.lib import data, memory, stream, wiring
from amaranth.lib.wiring import In, Out

from models.flags import RTL_FLAG_BITS
from models.rom import rom_codes
from models.datapath import datapath_shifts
from ._arith import rom_address, saturate, shift_round
from ._dataflow import INPUTS, plan
from .schedule import PRODUCTS

__all__ = ["TangentUnit", "input_layout", "output_layout", "INPUTS", "OUTPUTS"]

#: Fields of the output payload, in order (the input's are :data:`INPUTS`).
OUTPUTS = ("x", "y", "z", "flags")


def input_layout(config):
    """Payload of the input stream: ax, ay, az, nx, ny, nz in ``config.in_format``."""
    return data.StructLayout({name: signed(config.in_format.width) for name in INPUTS})


def output_layout(config):
    """Payload of the output stream: x, y, z in ``config.out_format`` and the flags."""
    width = config.out_format.width
    return data.StructLayout({name: unsigned(RTL_FLAG_BITS) if name == "flags" else signed(width)
                              for name in OUTPUTS})


def _unify(shapes):
    """The smallest shape that holds every shape of ``shapes``."""
    if any(s.signed for s in shapes):
        return signed(max(s.width + (not s.signed) for s in shapes))
    return unsigned(max(s.width for s in shapes))


class TangentUnit(wiring.Component):
    """The tangent-space transform unit.

    Parameters
    ----------
    config : Config

    Attributes
    ----------
    latency : int, cycles from an input transfer to its output being valid (no stalls)
    ii : int, initiation interval in cycles

    Raises
    ------
    ValueError
        The schedule needs more multipliers than ``config.multipliers``.
    """

    def __new__(cls, config, *args, **kwargs):
        # Refuse a configuration before the Elaboratable exists: Amaranth warns about one that
        # was created and never used.
        plan(config)
        return super().__new__(cls, config, *args, **kwargs)

    def __init__(self, config):
        self.config = config
        self.plan = plan(config)
        self.latency = self.plan.latency
        self.ii = self.plan.ii
        super().__init__({"i": In(stream.Signature(input_layout(config))),
                          "o": Out(stream.Signature(output_layout(config)))})

    def elaborate(self, platform):
        return _Builder(self).m


class _Builder:
    """Turns a :class:`~rtl._dataflow.Plan` into a module (one pass over the graph)."""

    def __init__(self, unit):
        self.unit = unit
        self.config = c = unit.config
        self.plan = unit.plan
        self.steps = datapath_shifts(c)
        self.m = m = Module()
        latency = self.plan.latency
        self.advance = Signal()
        self.transfer = Signal()
        self.valid = [self.transfer] + [Signal(name=f"valid_{k}") for k in range(1, latency + 1)]
        blocked = Cat(self.valid[d] for d in sorted(self.plan.schedule.forbidden)).any()
        m.d.comb += [
            self.advance.eq(~self.valid[latency] | unit.o.ready),
            # Nothing is accepted while reset is held (it would be dropped).
            unit.i.ready.eq(self.advance & ~blocked & ~ResetSignal("sync", allow_reset_less=True)),
            self.transfer.eq(unit.i.valid & unit.i.ready),
            unit.o.valid.eq(self.valid[latency]),
        ]
        with m.If(self.advance):
            m.d.sync += [self.valid[k + 1].eq(self.valid[k]) for k in range(latency)]
        self.values = {}
        self.registers = {r.value: r for r in self.plan.registers}
        self._make_multipliers()
        for name in INPUTS:
            self._define(name, unit.i.payload[name])
        for node in self.plan.nodes:
            getattr(self, "_node_" + node.kind)(node)
        self._drive_multipliers()
        for name in ("x", "y", "z", "flags"):
            m.d.comb += unit.o.payload[name].eq(self.values[name, latency])

    # -- values and their registers ------------------------------------------------------

    def _get(self, name, cycle):
        return self.values[name, cycle]

    def _define(self, name, value):
        """``value`` is ``name`` in its first cycle; add the registers that carry it on."""
        start = self.plan.ready[name]
        self.values[name, start] = value
        reg = self.registers.get(name)
        if reg is None:
            return
        label = name.replace("*", "_")
        shape = value.shape()
        if reg.shared:
            held = Signal(shape, name=f"{label}_held", reset_less=True)
            with self.m.If(self.advance & self.valid[reg.first - 1]):
                self.m.d.sync += held.eq(value)
            for k in range(reg.first, reg.last + 1):
                self.values[name, k] = held
            return
        previous = value
        for k in range(reg.first, reg.last + 1):
            stage = Signal(shape, name=f"{label}_{k}", reset_less=True)
            with self.m.If(self.advance):
                self.m.d.sync += stage.eq(previous)
            self.values[name, k] = previous = stage

    # -- multipliers -----------------------------------------------------------------------

    def _operand_shapes(self):
        c = self.config
        shapes = {name: signed(c.in_format.width) for name in INPUTS}
        shapes["D"] = signed(c.dot_format.width)
        shapes["Xn"] = shapes["Yn"] = signed(c.num_format.width)
        shapes["R"] = unsigned(c.rom_format.width)
        return shapes

    def _make_multipliers(self):
        shapes = self._operand_shapes()
        schedule = self.plan.schedule
        self.mults = {}
        for k in range(1, schedule.multipliers + 1):
            slots = schedule.on(k)
            left = _unify([shapes[PRODUCTS[s.product][0]] for s in slots])
            right = _unify([shapes[PRODUCTS[s.product][1]] for s in slots])
            a = Signal(left, name=f"mul{k}_a")
            b = Signal(right, name=f"mul{k}_b")
            product = a * b
            out = Signal(product.shape(), name=f"mul{k}_out", reset_less=True)
            with self.m.If(self.advance):
                self.m.d.sync += out.eq(product)
            self.mults[k] = (a, b, out, [])

    def _node_mul(self, node):
        slot = self.plan.schedule.slot(node.name)
        a, b, out, uses = self.mults[slot.multiplier]
        left, right = node.inputs
        uses.append((slot.cycle, self._get(left, slot.cycle), self._get(right, slot.cycle)))
        self._define(node.name, out)

    def _drive_multipliers(self):
        m = self.m
        for a, b, out, uses in self.mults.values():
            uses.sort(key=lambda use: use[0])
            if len(uses) == 1:
                m.d.comb += [a.eq(uses[0][1]), b.eq(uses[0][2])]
                continue
            # The latest cycle first; at most one of them holds a valid vector. The earliest
            # is the default, so a vector entering in cycle 0 needs no valid bit.
            first = True
            for cycle, left, right in reversed(uses[1:]):
                with (m.If if first else m.Elif)(self.valid[cycle]):
                    m.d.comb += [a.eq(left), b.eq(right)]
                first = False
            with m.Else():
                m.d.comb += [a.eq(uses[0][1]), b.eq(uses[0][2])]

    # -- the ROM ---------------------------------------------------------------------------

    def _node_rom(self, node):
        c = self.config
        cycle = self.plan.cycle[node.name]
        rom = memory.Memory(shape=unsigned(c.rom_format.width), depth=c.rom_entries,
                            init=[int(v) for v in rom_codes(c)])
        self.m.submodules.rom = rom
        port = rom.read_port(domain="sync")
        enable = self.advance
        if self.plan.rom_hold:
            enable = self.advance & self.valid[cycle]
        self.m.d.comb += [port.addr.eq(self._get("addr", cycle)), port.en.eq(enable)]
        self._define("R", port.data)
        if self.plan.rom_hold:
            for k in range(self.plan.ready["R"] + 1, self.plan.last_use["R"] + 1):
                self.values["R", k] = port.data

    # -- combinational steps ---------------------------------------------------------------

    def _node_comb(self, node):
        cycle = self.plan.cycle[node.name]
        args = [self._get(name, cycle) for name in node.inputs]
        results = getattr(self, "_step_" + node.name)(*args)
        for name, value in zip(node.outputs, results):
            self._define(name, value)

    def _named(self, value, name):
        signal = Signal(value.shape(), name=name)
        self.m.d.comb += signal.eq(value)
        return signal

    def _step_addr(self, ny):
        return rom_address(self.m, ny, self.config)

    def _step_S(self, p1, p2, p3):
        return (self._named(p1 + p2 + p3, "S"),)

    def _step_D(self, s):
        c = self.config
        return saturate(self.m, shift_round(s, self.steps.dot, c.dot_rounding),
                        c.dot_format, name="D")

    def _step_Xn(self, p4, p5):
        c = self.config
        return saturate(self.m, shift_round(p4 - p5, self.steps.xnum, c.num_rounding),
                        c.num_format, name="Xn")

    def _step_Yn(self, ay, p6):
        c = self.config
        numerator = (ay << self.steps.ay) - p6
        return saturate(self.m, shift_round(numerator, self.steps.ynum, c.num_rounding),
                        c.num_format, name="Yn")

    def _step_out(self, xr, yr, s, pole, sat_d, sat_xn, sat_yn, *axis):
        c, steps = self.config, self.steps
        x = shift_round(xr, steps.out, c.out_rounding)
        y = shift_round(yr, steps.out, c.out_rounding)
        z = shift_round(s, steps.z, c.out_rounding)
        if axis:
            ax, az, ny = axis
            x = Mux(pole, shift_round(ax, steps.axis, c.out_rounding), x)
            y = Mux(pole, shift_round(Mux(ny < 0, az, -az), steps.axis, c.out_rounding), y)
        x, sat_x = saturate(self.m, x, c.out_format, name="out_x")
        y, sat_y = saturate(self.m, y, c.out_format, name="out_y")
        z, sat_z = saturate(self.m, z, c.out_format, name="out_z")
        sat = sat_d | sat_xn | sat_yn | sat_x | sat_y | sat_z
        flags = self._named(Cat(sat, pole), "out_flags")
        return x, y, z, flags
