"""Planted bugs: wrappers with a unit's ports around a working unit, each wrong in one way the
harness must notice (a value, a lost, duplicated or reordered output, input no longer taken,
a reset that does not flush, a stalled output that does not hold, an input sampled without
valid, a pipeline that advances only when the consumer is ready, outputs that keep coming
with no vector in flight)."""

from amaranth.hdl import (ClockDomain, ClockSignal, DomainRenamer, EnableInserter, Module, Mux,
                          Signal)
from amaranth.lib import wiring

__all__ = ["FAULTS", "make_fault"]


class _Wrap(wiring.Component):
    """Same ports, latency and ii as ``inner``; the input goes straight through, and
    :meth:`_output` drives the output from the inner unit's (straight through by default)."""

    def __init__(self, inner):
        self.inner = inner
        self.latency, self.ii = inner.latency, inner.ii
        super().__init__(inner.signature)

    def _through(self, m, *, output=True):
        m.submodules.inner = self.inner
        wiring.connect(m, wiring.flipped(self.i), self.inner.i)
        if output:
            wiring.connect(m, self.inner.o, wiring.flipped(self.o))

    def elaborate(self, platform):
        m = Module()
        self._through(m, output=False)
        self._output(m, self.inner.o)
        return m

    def _output(self, m, inner):
        wiring.connect(m, inner, wiring.flipped(self.o))

    def _copy(self, m, inner, *, ready):
        """The inner output as it is, the inner unit seeing ``ready``."""
        m.d.comb += [self.o.valid.eq(inner.valid), inner.ready.eq(ready),
                     self.o.payload.eq(inner.payload)]


class FlipBit(_Wrap):
    """The LSB of z is wrong whenever x is odd."""

    def _output(self, m, inner):
        self._copy(m, inner, ready=self.o.ready)
        m.d.comb += self.o.payload.z.eq(inner.payload.z ^ inner.payload.x[0])


class DropUnderStall(_Wrap):
    """Ignores the output's ready: what comes out while it is low is lost."""

    def _output(self, m, inner):
        self._copy(m, inner, ready=1)


class Duplicate(_Wrap):
    """Sends every output whose x is odd twice."""

    def _output(self, m, inner):
        held = Signal.like(inner.payload)
        again = Signal()
        with m.If(again):
            m.d.comb += [self.o.valid.eq(1), self.o.payload.eq(held), inner.ready.eq(0)]
            with m.If(self.o.ready):
                m.d.sync += again.eq(0)
        with m.Else():
            self._copy(m, inner, ready=self.o.ready)
            with m.If(inner.valid & self.o.ready & inner.payload.x[0]):
                m.d.sync += [again.eq(1), held.eq(inner.payload)]


class SwapPairs(_Wrap):
    """Swaps each pair of outputs (the first waits in a register for the second)."""

    def _output(self, m, inner):
        held = Signal.like(inner.payload)
        have = Signal()
        send_held = Signal()
        with m.If(send_held):
            m.d.comb += [self.o.valid.eq(1), self.o.payload.eq(held), inner.ready.eq(0)]
            with m.If(self.o.ready):
                m.d.sync += [send_held.eq(0), have.eq(0)]
        with m.Elif(~have):
            m.d.comb += inner.ready.eq(1)
            with m.If(inner.valid):
                m.d.sync += [held.eq(inner.payload), have.eq(1)]
        with m.Else():
            self._copy(m, inner, ready=self.o.ready)
            with m.If(inner.valid & self.o.ready):
                m.d.sync += send_held.eq(1)


class ChangeUnderStall(_Wrap):
    """While the output is stalled its x flickers; what is finally taken is right."""

    def _output(self, m, inner):
        toggle = Signal()
        m.d.sync += toggle.eq(~toggle)
        self._copy(m, inner, ready=self.o.ready)
        m.d.comb += self.o.payload.x.eq(inner.payload.x ^ (toggle & ~self.o.ready))


class Stuck(_Wrap):
    """Stops taking input after its first vector."""

    def elaborate(self, platform):
        m = Module()
        self._through(m)
        taken = Signal()
        with m.If(self.i.valid & self.i.ready):
            m.d.sync += taken.eq(1)
        with m.If(taken):
            m.d.comb += [self.i.ready.eq(0), self.inner.i.valid.eq(0)]
        return m


class Flood(_Wrap):
    """Stops taking input after its first vector, then sends its last output again whenever
    the consumer is ready: outputs keep coming with no vector in flight (as from a unit that
    takes its input whether or not in_ready is high: the copies keep its in_ready low)."""

    def elaborate(self, platform):
        m = Module()
        self._through(m, output=False)
        taken, sent = Signal(), Signal()
        held = Signal.like(self.inner.o.payload)
        with m.If(self.i.valid & self.i.ready):
            m.d.sync += taken.eq(1)
        with m.If(taken):
            m.d.comb += [self.i.ready.eq(0), self.inner.i.valid.eq(0)]
        m.d.comb += [self.inner.o.ready.eq(1), self.o.valid.eq(sent | self.inner.o.valid),
                     self.o.payload.eq(Mux(self.inner.o.valid, self.inner.o.payload, held))]
        with m.If(self.inner.o.valid):
            m.d.sync += [held.eq(self.inner.o.payload), sent.eq(1)]
        return m


class NoReset(_Wrap):
    """The unit runs in a domain on the same clock without a reset: a reset flushes nothing."""

    def elaborate(self, platform):
        m = Module()
        m.domains.noreset = ClockDomain("noreset", reset_less=True, local=True)
        m.d.comb += ClockSignal("noreset").eq(ClockSignal("sync"))
        m.submodules.inner = DomainRenamer("noreset")(self.inner)
        wiring.connect(m, wiring.flipped(self.i), self.inner.i)
        wiring.connect(m, self.inner.o, wiring.flipped(self.o))
        return m


class SampleWithoutValid(_Wrap):
    """An input register in front of the unit that also loads in every cycle where the input's
    valid is low: a vector waiting in it is overwritten by whatever the bus carries then. The
    register adds a cycle of latency (so the lockstep timing is not this unit's)."""

    def __init__(self, inner):
        super().__init__(inner)
        self.latency = inner.latency + 1

    def elaborate(self, platform):
        m = Module()
        m.submodules.inner = inner = self.inner
        wiring.connect(m, inner.o, wiring.flipped(self.o))
        held = Signal.like(self.i.payload)
        full = Signal()
        m.d.comb += [self.i.ready.eq(~full | inner.i.ready), inner.i.valid.eq(full),
                     inner.i.payload.eq(held)]
        with m.If(self.i.valid & self.i.ready):
            m.d.sync += full.eq(1)
        with m.Elif(inner.i.valid & inner.i.ready):
            m.d.sync += full.eq(0)
        # The bug: the enable should be the transfer, self.i.valid & self.i.ready.
        with m.If(~self.i.valid | self.i.ready):
            m.d.sync += held.eq(self.i.payload)
        return m


class AdvanceOnReady(_Wrap):
    """Every register of the unit advances only when the consumer is ready, even with the
    output stage empty (and input is taken only then): nothing is wrong but the throughput."""

    def elaborate(self, platform):
        m = Module()
        m.submodules.inner = inner = EnableInserter(self.o.ready)(self.inner)
        unit = self.inner
        wiring.connect(m, unit.o, wiring.flipped(self.o))
        m.d.comb += [unit.i.payload.eq(self.i.payload),
                     unit.i.valid.eq(self.i.valid & self.o.ready),
                     self.i.ready.eq(unit.i.ready & self.o.ready)]
        return m


#: name -> wrapper class
FAULTS = {"flip-bit": FlipBit, "drop-under-stall": DropUnderStall, "duplicate": Duplicate,
          "swap-pairs": SwapPairs, "stuck": Stuck, "no-reset": NoReset,
          "change-under-stall": ChangeUnderStall, "sample-without-valid": SampleWithoutValid,
          "advance-on-ready": AdvanceOnReady, "flood": Flood}


def make_fault(name, inner):
    """``inner`` wrapped in the planted bug ``name``."""
    return FAULTS[name](inner)
