"""``TangentUnit``: the datapath graph in Amaranth, built from a schedule by one generic builder.

The builder walks the graph of :func:`models.datapaths.datapath` once, in the cycles the
timing plan (:mod:`rtl._dataflow`) gives each node, and makes each operation as Amaranth
logic (one method per operation, the twin of :mod:`models.evaluate`'s), so any datapath the
graph can describe becomes hardware with no code of its own.

The pipeline moves in lockstep: every register (the stage valid bits, the data registers,
the multipliers' output registers, the ROM read port) advances when the output stage is empty
or the consumer is ready, and holds otherwise, so back-pressure stalls the whole unit and
nothing is lost, duplicated or reordered. A new vector is accepted when no vector in flight
sits at a forbidden distance of the schedule (see :mod:`rtl.schedule`), which gives one vector
every ``ii`` cycles. The shared multipliers' operand multiplexers select the product of the
cycle that holds a valid vector.
"""

from typing import NamedTuple

from amaranth.hdl import (Cat, Const, Fragment, Module, Mux, ResetSignal, Shape, Signal, signed,
                          unsigned)
from amaranth.lib import data, memory, stream, wiring
from amaranth.lib.wiring import In, Out

from tangent_unit.models.datapaths import INPUTS, datapath
from tangent_unit.models.flags import rtl_flag_bits
from ._buffer import OutputBuffer
from ._arith import barrel_shift, rom_address, saturate, window_address
from tangent_unit.models.graph import COMBINATIONAL
from tangent_unit.models.ops import OPERATIONS
from tangent_unit.models.schedules import operand_shape
from ._dataflow import operand_split, plan

__all__ = ["TangentUnit", "Carrier", "carriers", "input_names", "input_layout", "output_layout",
           "output_buffer_depth", "INPUTS", "OUTPUTS"]

#: Fields of the output payload, in order (the input's are :data:`INPUTS`).
OUTPUTS = ("x", "y", "z", "flags")


def input_names(config):
    """The input ports of ``config``'s unit, in order: its datapath graph's input nodes
    (:data:`INPUTS` for formula (9); A, T, B, N for the classic baseline)."""
    return tuple(node.params.get("port", node.name) for node in datapath(config).inputs)


def input_layout(config):
    """Payload of the input stream: the graph's inputs (ax, ay, az, nx, ny, nz for formula
    (9)), each in its format."""
    graph = datapath(config)
    return data.StructLayout({node.params.get("port", node.name):
                              value_shape(graph.values[node.name]) for node in graph.inputs})


def output_layout(config):
    """Payload of the output stream: x, y, z in ``config.out_format`` and the flags."""
    width = config.out_format.width
    return data.StructLayout({name: unsigned(rtl_flag_bits(config)) if name == "flags"
                              else signed(width) for name in OUTPUTS})


def _unify(shapes):
    """The smallest shape that holds every shape of ``shapes``."""
    is_signed, width = operand_shape((sh.signed, sh.width) for sh in shapes)
    return signed(width) if is_signed else unsigned(width)


def value_shape(value):
    """The Amaranth shape of a graph value (:class:`models.graph.Value`)."""
    return signed(value.width) if value.signed else unsigned(value.width)


def output_buffer_depth(plan):
    """Vectors the timing-closed output buffer holds: every vector that can be in the unit at
    full throughput (one every ``plan.min_distance`` cycles through the pipeline and the
    buffer's own cycle), and one more."""
    return -(-(plan.latency + 1) // plan.min_distance) + 1


class Carrier(NamedTuple):
    """A named signal of the unit that holds graph value ``value`` of the vector in stage
    ``cycle`` (``signal``: its name under ``unit.`` in the export; ``width``, ``signed``: its
    shape, which may be wider than the value's, as a shared multiplier's operand)."""

    value: str
    cycle: int
    signal: str
    width: int
    signed: bool


def carriers(config):
    """Every :class:`Carrier` of the unit of ``config``: the signals the builder made for
    each value in each cycle it exists (registers and named wires), and a timing-closed
    unit's multiplier operand registers (the operands of the vector one stage after its
    product's slot).

    Returns
    -------
    tuple of Carrier
    """
    unit = TangentUnit(config)
    Fragment.get(unit, None)
    return unit.carriers


def _label(name):
    """A Verilog-friendly signal name for a graph value."""
    for old, new in (("*", "_"), (".", "_"), ("<0", "_neg"), ("-", "minus_")):
        name = name.replace(old, new)
    return name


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
        # A timing-closed unit's output buffer adds its one cycle.
        self.latency = self.plan.latency + self.plan.closed
        self.ii = self.plan.ii
        super().__init__({"i": In(stream.Signature(input_layout(config))),
                          "o": Out(stream.Signature(output_layout(config)))})

    def elaborate(self, platform):
        builder = _Builder(self)
        #: Where each value lives (:func:`carriers`), known once the unit is elaborated.
        self.carriers = builder.carriers()
        return builder.m


class _Builder:
    """Turns a :class:`~rtl._dataflow.Plan` into a module (one pass over the graph)."""

    def __init__(self, unit):
        self.unit = unit
        self.config = unit.config
        self.plan = unit.plan
        self.graph = graph = self.plan.graph
        self.m = m = Module()
        latency = self.plan.latency
        self.advance = Signal()
        self.transfer = Signal()
        self.valid = [self.transfer] + [Signal(name=f"valid_{k}") for k in range(1, latency + 1)]
        # A vector in flight at a forbidden distance holds the next one off. Run-time skip
        # reads each vector's skip register: a signal driven once the values exist.
        if self.plan.skip is None:
            blocked = self._blocked()
        else:
            blocked = Signal(name="blocked")
        # Nothing is accepted while reset is held (it would be dropped).
        in_reset = ResetSignal("sync", allow_reset_less=True)
        if self.plan.closed:
            self._output_buffer(blocked, in_reset)
        else:
            m.d.comb += [
                self.advance.eq(~self.valid[latency] | unit.o.ready),
                unit.i.ready.eq(self.advance & ~blocked & ~in_reset),
                unit.o.valid.eq(self.valid[latency]),
            ]
            self.out_payload = unit.o.payload
        m.d.comb += self.transfer.eq(unit.i.valid & unit.i.ready)
        with m.If(self.advance):
            m.d.sync += [self.valid[k + 1].eq(self.valid[k]) for k in range(latency)]
        self.values = {}
        self.registers = {r.value: r for r in self.plan.registers}
        # Each delay-memory segment by its value and the first cycle the memory carries it
        # (after its pad registers).
        self.segments = {(s.value, s.start + s.pad + 1): s
                         for d in self.plan.memories for s in d.segments}
        self.delay_writes = []
        self._make_multipliers()
        for node in graph.inputs:
            self._define(node.name, unit.i.payload[node.params.get("port", node.name)])
        for node in self.plan.nodes:
            getattr(self, OPERATIONS[node.op].rtl)(node)
        self._drive_multipliers()
        self._delay_memories()
        if self.plan.skip is not None:
            m.d.comb += blocked.eq(self._blocked())
        out = graph.output
        for name, value in zip(("x", "y", "z"), out.params["values"]):
            m.d.comb += self.out_payload[name].eq(self.values[value, latency])
        m.d.comb += self.out_payload.flags.eq(self.values[out.params["flags"], latency])

    def _blocked(self):
        """A vector in flight is at a forbidden distance: any at a hard one, or one not on
        its short path at a soft one (run-time skip)."""
        skip = self.plan.skip
        if skip is None:
            return Cat(self.valid[d] for d in sorted(self.plan.schedule.forbidden)).any()
        terms = [self.valid[d] for d in sorted(skip.hard)]
        terms += [self.valid[d] & ~self.values[skip.value, d] for d in sorted(skip.soft)]
        return Cat(*terms).any()

    def carriers(self):
        """The named signals that hold each value in each cycle (see :func:`carriers`)."""
        found = [(value, cycle, signal) for (value, cycle), signal in self.values.items()
                 if isinstance(signal, Signal)]
        found += self.operand_carriers
        return tuple(Carrier(value, cycle, signal.name, signal.shape().width,
                             signal.shape().signed) for value, cycle, signal in found)

    def _output_buffer(self, blocked, in_reset):
        """Timing-closed control: the pipeline never stalls; its results go into a FIFO that
        always has room, because a vector is accepted only while fewer than the FIFO's depth
        are in the unit (a credit count in a register). ``out_ready`` reaches only the FIFO's
        read side, and ``in_ready`` comes from registers."""
        m, unit, latency = self.m, self.unit, self.plan.latency
        depth = output_buffer_depth(self.plan)
        layout = unit.o.payload.shape()
        buffer = OutputBuffer(width=Shape.cast(layout).width, depth=depth)
        m.submodules.output_buffer = buffer
        inside = Signal(range(depth + 1), name="in_flight")
        delivered = Signal()
        self.out_payload = Signal(layout, name="result")
        m.d.comb += [
            self.advance.eq(1),
            unit.i.ready.eq((inside < depth) & ~blocked & ~in_reset),
            buffer.w_data.eq(self.out_payload),
            buffer.w_en.eq(self.valid[latency]),
            unit.o.valid.eq(buffer.r_rdy),
            unit.o.payload.eq(buffer.r_data),
            buffer.r_en.eq(unit.o.ready),
            delivered.eq(buffer.r_rdy & unit.o.ready),
        ]
        m.d.sync += inside.eq(inside + self.transfer - delivered)

    # -- values and their registers ------------------------------------------------------

    def _get(self, name, cycle):
        return self.values[name, cycle]

    def _define(self, name, value):
        """``value`` is ``name`` in its first cycle; add the registers that carry it on (in
        a timing-closed unit, first the register of the step that makes it)."""
        start = self.plan.ready[name]
        maker = self.graph.maker(name)
        if self.plan.closed and maker.op in COMBINATIONAL:
            # Made in the cycle before its register holds it (the second of a node that
            # takes two).
            self.values[name, start - 1] = value
            value = self._stage(value, name=f"{_label(name)}_r")
        self.values[name, start] = value
        reg = self.registers.get(name)
        if reg is None:
            return
        label = _label(name)
        shape = value.shape()
        if reg.shared:
            held = Signal(shape, name=f"{label}_held", reset_less=True)
            with self.m.If(self.advance & self.valid[reg.first - 1]):
                self.m.d.sync += held.eq(value)
            for k in range(reg.first, reg.last + 1):
                self.values[name, k] = held
            return
        previous = value
        k = reg.first
        while k <= reg.last:
            segment = self.segments.get((name, k))
            if segment is not None:
                # A delay line in memory (rtl._delays): written now, its read register
                # loaded into the end's own register.
                # (In the value's own shape: a product register may be wider.)
                end = Signal(value_shape(self.graph.values[name]),
                             name=f"{label}_{segment.end}", reset_less=True)
                self.delay_writes.append((segment, previous, end))
                self.values[name, segment.end] = previous = end
                k = segment.end + 1
                continue
            stage = Signal(shape, name=f"{label}_{k}", reset_less=True)
            with self.m.If(self.advance):
                self.m.d.sync += stage.eq(previous)
            self.values[name, k] = previous = stage
            k += 1

    def _delay_memories(self):
        """The memories of :attr:`~rtl._dataflow.Plan.memories`, addressed by one counter:
        each written at the count and read at the count less its delay less one (into its
        read register), so a word written in one cycle is in the read register ``delay``
        cycles later."""
        if not self.plan.memories:
            return
        m = self.m
        counter = Signal(range(max(d.depth for d in self.plan.memories)), name="delay_count")
        with m.If(self.advance):
            m.d.sync += counter.eq(counter + 1)
        for d in self.plan.memories:
            writes = [(s, source, end) for s, source, end in self.delay_writes
                      if (s.value, s.start) in {(t.value, t.start) for t in d.segments}]
            writes.sort(key=lambda w: w[0].offset)
            # Every segment of the plan's memory met its chain (else its bits would be 0).
            assert [w[0] for w in writes] == list(d.segments), d
            bits = (d.depth - 1).bit_length()
            # Block RAM even where Yosys would take a shallow memory for flip-flops (the
            # registers it replaces, and a multiplexer more).
            store = memory.Memory(shape=unsigned(d.width), depth=d.depth, init=[],
                                  attrs={"ram_style": "block"})
            m.submodules[f"delay{d.delay}"] = store
            write = store.write_port()
            read = store.read_port(domain="sync")
            m.d.comb += [
                write.addr.eq(counter[:bits]),
                write.data.eq(Cat(source[:s.width] for s, source, _ in writes)),
                write.en.eq(self.advance),
                read.addr.eq((counter - (d.delay - 1))[:bits]),
                read.en.eq(self.advance),
            ]
            for s, _, end in writes:
                bits_of = read.data[s.offset:s.offset + s.width]
                with m.If(self.advance):
                    m.d.sync += end.eq(bits_of.as_signed() if end.shape().signed else bits_of)

    def _stage(self, value, *, name):
        """A register that holds ``value`` one cycle later, loaded as every step register."""
        stage = Signal(value.shape(), name=name, reset_less=True)
        with self.m.If(self.advance):
            self.m.d.sync += stage.eq(value)
        return stage

    def _args(self, node):
        cycle = self.plan.cycle[node.name]
        return [self._get(name, cycle) for name in node.inputs]

    def _result(self, node, expression, index=0):
        """Name ``expression`` as the node's output ``index``, in the exact width of its
        graph value (the range analysis guarantees that it fits), and define it."""
        name = node.outputs[index]
        # A timing-closed sum is kept as a wire of its own: Yosys's iCE40 DSP packing would
        # otherwise fold it and its register into an SB_MAC16's 32-bit adder, which cannot
        # hold a wider sum (it resolves the top bit to a constant).
        keep = self.plan.closed and node.op == "add"
        signal = Signal(value_shape(self.graph.values[name]), name=_label(name),
                        attrs={"keep": 1} if keep else {})
        self.m.d.comb += signal.eq(expression)
        self._define(name, signal)

    # -- multipliers -----------------------------------------------------------------------

    def _make_multipliers(self):
        graph = self.graph
        shapes = {name: value_shape(v) for name, v in graph.values.items()}
        products = graph.products
        schedule = self.plan.schedule
        self.mults = {}
        self.operand_registers = {}
        self.operand_carriers = []
        for k in range(1, schedule.multipliers + 1):
            slots = schedule.on(k)
            left = _unify([shapes[products[s.product][0]] for s in slots])
            right = _unify([shapes[products[s.product][1]] for s in slots])
            a = Signal(left, name=f"mul{k}_a")
            b = Signal(right, name=f"mul{k}_b")
            product = a * b
            shape = product.shape()
            if self.plan.closed:
                # The operands' own registers (a DSP block's input registers).
                a_reg = Signal(left, name=f"mul{k}_a_r", reset_less=True)
                b_reg = Signal(right, name=f"mul{k}_b_r", reset_less=True)
                with self.m.If(self.advance):
                    self.m.d.sync += [a_reg.eq(a), b_reg.eq(b)]
                product = a_reg * b_reg
                if k in self.plan.wide:
                    product = self._split_product(k, a, b, a_reg, b_reg)
                self.operand_registers[k] = (a_reg, b_reg)
            # A timing-closed product register is kept whole (as the DSP block's output
            # register): Yosys's iCE40 DSP packing would otherwise fold the following sum
            # into the block's adder. It is as wide as the widest product it holds (the
            # range analysis bounds each): a bit beyond, a copy of the sign, would keep Yosys
            # from packing the register into the block.
            if self.plan.closed:
                shape = _unify([shapes[s.product] for s in slots])
            out = Signal(shape, name=f"mul{k}_out", reset_less=True,
                         attrs={"keep": 1} if self.plan.closed else {})
            with self.m.If(self.advance):
                self.m.d.sync += out.eq(product)
            self.mults[k] = (a, b, out, [])

    def _split_product(self, k, a_in, b_in, a, b):
        """``a * b`` for operands wider than a DSP block takes (:attr:`~rtl._dataflow.Plan.wide`),
        a cycle later than a product of the block's own. Each operand x is x = h 2^l + r
        (:func:`~rtl._dataflow.operand_split`): h its top bits, r its low l bits plus, where
        h is read as signed for an unsigned x, 2^w x[w-1]. The block multiplies the h's,
        register bits only (so that the block's input registers can take them); the fabric
        the rest, sums of multiplexers (Yosys would give a ``*`` a block of its own):
        a b = h_a h_b 2^(la+lb) + h_a r_b 2^la + r_a b. The fabric reads the operands before
        their registers (``a_in``, ``b_in``, the multiplexers' outputs: a register that logic
        beside the block reads too would stay out of the block): the multiplexers summed in
        pairs into registers beside the operands' own, their sum into a register beside the
        block's product, and in the next cycle the sum of the two halves is the product."""
        product_signed = a.shape().signed or b.shape().signed

        def split(x):
            """l, and the (bit, weight exponent) terms of r."""
            width, is_signed = x.shape().width, x.shape().signed
            low, fix = operand_split(is_signed, width, product_signed)
            return low, fix, [(r, r) for r in range(low)] + ([(width - 1, width)] if fix else [])

        def high(x, low, fix):                                  # x >> low, as the block reads it
            return x[low:].as_signed() if x.shape().signed or fix else x[low:]

        (la, fa, ra), (lb, fb, rb) = split(a), split(b)
        product = high(a, la, fa) * high(b, lb, fb)
        top = Signal(product.shape(), name=f"mul{k}_top", reset_less=True, attrs={"keep": 1})
        terms = [Mux(a_in[i], b_in << p, 0) for i, p in ra]
        terms += [Mux(b_in[i], high(a_in, la, fa) << (q + la), 0) for i, q in rb]
        held = []
        for n in range(0, len(terms), 2):
            pair = sum(terms[n + 1:n + 2], terms[n])
            held.append(Signal(pair.shape(), name=f"mul{k}_term{n // 2}", reset_less=True))
            with self.m.If(self.advance):
                self.m.d.sync += held[-1].eq(pair)
        partial = sum(held[1:], held[0])
        low = Signal(partial.shape(), name=f"mul{k}_low", reset_less=True)
        with self.m.If(self.advance):
            self.m.d.sync += [top.eq(product), low.eq(partial)]
        return (top << (la + lb)) + low

    def _op_mul(self, node):
        slot = self.plan.schedule.slot(node.name)
        a, b, out, uses = self.mults[slot.multiplier]
        left, right = node.inputs
        # The slot holds its vector where that is valid and, for a product the short path
        # of run-time skip cancels, not on the short path.
        holds = self.valid[slot.cycle]
        if self.plan.skip and node.name in self.plan.skip.cancelled:
            holds = holds & ~self._get(self.plan.skip.value, slot.cycle)
        uses.append((slot.cycle, self._get(left, slot.cycle), self._get(right, slot.cycle),
                     holds))
        if slot.multiplier in self.operand_registers:
            # The operand registers hold this product's operands one stage after its slot.
            a_reg, b_reg = self.operand_registers[slot.multiplier]
            self.operand_carriers += [(left, slot.cycle + 1, a_reg), (right, slot.cycle + 1, b_reg)]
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
            for cycle, left, right, holds in reversed(uses[1:]):
                with (m.If if first else m.Elif)(holds):
                    m.d.comb += [a.eq(left), b.eq(right)]
                first = False
            with m.Else():
                m.d.comb += [a.eq(uses[0][1]), b.eq(uses[0][2])]

    # -- the ROM ---------------------------------------------------------------------------

    def _op_rom(self, node):
        cycle = self.plan.cycle[node.name]
        table = node.params["table"]
        width = self.graph.values[node.outputs[0]].width
        rom = memory.Memory(shape=unsigned(width), depth=len(table), init=list(table))
        self.m.submodules[_label(node.name).lower() if node.name != "R" else "rom"] = rom
        port = rom.read_port(domain="sync")
        enable = self.advance
        if self.plan.rom_hold:
            enable = self.advance & self.valid[cycle]
        self.m.d.comb += [port.addr.eq(self._get(node.inputs[0], cycle)), port.en.eq(enable)]
        name = node.outputs[0]
        self._define(name, port.data)
        if self.plan.rom_hold:
            for k in range(self.plan.ready[name] + 1, self.plan.last_use[name] + 1):
                self.values[name, k] = port.data

    def _op_rom_index(self, node):
        if node.params["key"] == "window":
            for name, value in zip(node.outputs, window_address(self.m, *self._args(node),
                                                                node.params)):
                self._define(name, value)
            return
        # A node that takes two cycles registers its halfway values (see _arith.rom_address).
        halfway = None
        if node.name in self.plan.split:
            def halfway(value):
                return self._stage(value, name=f"{value.name}_s1")
        address, pole = rom_address(self.m, *self._args(node), self.config, stage=halfway)
        self._define(node.outputs[0], address)
        self._define(node.outputs[1], pole)

    # -- combinational steps ---------------------------------------------------------------

    def _op_add(self, node):
        args = self._args(node)
        total = None
        for k, (sign, term) in enumerate(zip(node.params["signs"], args)):
            if total is None:
                total = term if sign > 0 else -term
                continue
            if k >= 2 and node.name in self.plan.split:
                # Two cycles: the sum of the first two terms registered halfway, and the
                # rest, read in the step's cycle, registered beside it.
                if k == 2:
                    total = self._stage(total, name=f"{_label(node.name)}_s1")
                term = self._stage(term, name=f"{_label(node.name)}_t{k}_s1")
            total = total + term if sign > 0 else total - term
        offset = node.params.get("offset", 0)
        if offset:
            total = total + Const(offset)
        self._result(node, total)

    def _op_normalize(self, node):
        (x,), p = self._args(node), node.params
        # The count: one comparator per step, x below the threshold of that many steps
        # (x == 0 where the threshold is 1); the conditions are nested, so their sum is the
        # number of steps that keep x << (step * k) below 2**bits.
        below = [x < (1 << max(p["bits"] - p["step"] * j, 0)) for j in range(1, p["limit"] + 1)]
        count = Signal(value_shape(self.graph.values[node.outputs[1]]),
                       name=f"{_label(node.outputs[1])}")
        self.m.d.comb += count.eq(sum(below[1:], below[0]))
        if node.name in self.plan.split:
            # Two cycles: the count, and x beside it, registered halfway; the shift after.
            x = self._stage(x, name=f"{_label(node.name)}_x_s1")
            count = self._stage(count, name=f"{count.name}_s1")
        self._shifted(node, x, count, p["step"])
        self._define(node.outputs[1], count)

    def _op_scale(self, node):
        x, count = self._args(node)
        self._shifted(node, x, count, node.params["step"])

    def _shifted(self, node, x, count, step):
        shape = value_shape(self.graph.values[node.outputs[0]])
        most = self.graph.values[node.inputs[-1] if node.op == "scale"
                                 else node.outputs[1]].hi
        self._result(node, barrel_shift(self.m, x, count, step, shape, most,
                                        name=f"{_label(node.outputs[0])}_shifted"))

    def _op_shift(self, node):
        (x,), k, rounding = self._args(node), node.params["shift"], node.params["rounding"]
        if k <= 0:
            self._result(node, x << -k)
            return
        if rounding == "nearest":
            x = x + (1 << (k - 1))
        self._result(node, x >> k)

    def _op_saturate(self, node):
        (x,) = self._args(node)
        value, flag = saturate(self.m, x, node.params["format"],
                               self.graph.values[node.inputs[0]], name=_label(node.name))
        self._define(node.outputs[0], value)
        self._define(node.outputs[1], flag)

    def _op_negate(self, node):
        self._result(node, -self._args(node)[0])

    def _op_is_negative(self, node):
        self._result(node, self._args(node)[0] < 0)

    def _op_select(self, node):
        self._result(node, Mux(*self._args(node)))

    def _op_clear(self, node):
        cond, x = self._args(node)
        self._result(node, Mux(cond, 0, x))

    def _op_pack(self, node):
        bits = {}
        for bit, value in zip(node.params["bits"], self._args(node)):
            bits.setdefault(int(bit), []).append(value)
        word = Cat(*(Cat(*bits[1 << k]).any() if 1 << k in bits else Const(0, 1)
                     for k in range(rtl_flag_bits(self.config))))
        self._result(node, word)
