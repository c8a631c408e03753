"""The timing-closed unit's output buffer: a FIFO whose writer guarantees it room.

The unit lets a vector in only while fewer than the buffer's depth are inside it (a credit
count), so a result always finds a free word. The buffer therefore writes whenever its
writer says so, with no room check: Amaranth's ``SyncFIFO`` gates its write with
``level != depth``, and on the iCE40 that comparison and the word decode behind it, fanned
out to every bit of the written word, were the slowest path of the pipelined preset. Its
state has ``SyncFIFO``'s names (``level``, ``produce``, ``consume``, ``storage``), which the
formal proof's probes read.
"""

from amaranth.hdl import Elaboratable, Module, Mux, Signal
from amaranth.lib.memory import Memory

__all__ = ["OutputBuffer"]


class OutputBuffer(Elaboratable):
    """A first-in first-out buffer of ``depth`` words of ``width`` bits.

    Attributes
    ----------
    w_data, w_en : the word written, and its strobe (the writer keeps ``level < depth``)
    r_data, r_rdy, r_en : the oldest word, whether there is one, and its read strobe
    level : the words held (a register)
    """

    def __init__(self, *, width, depth):
        self.width, self.depth = width, depth
        self.w_data = Signal(width)
        self.w_en = Signal()
        self.r_data = Signal(width)
        self.r_rdy = Signal()
        self.r_en = Signal()
        self.level = Signal(range(depth + 1))

    def elaborate(self, platform):
        m = Module()
        depth = self.depth
        storage = m.submodules.storage = Memory(shape=self.width, depth=depth, init=[])
        w_port = storage.write_port()
        r_port = storage.read_port(domain="comb")
        produce = Signal(range(depth))
        consume = Signal(range(depth))
        read = self.r_rdy & self.r_en
        m.d.comb += [
            self.r_rdy.eq(self.level != 0),
            w_port.addr.eq(produce),
            w_port.data.eq(self.w_data),
            w_port.en.eq(self.w_en),
            r_port.addr.eq(consume),
            self.r_data.eq(r_port.data),
        ]
        with m.If(self.w_en):
            m.d.sync += produce.eq(Mux(produce == depth - 1, 0, produce + 1))
        with m.If(read):
            m.d.sync += consume.eq(Mux(consume == depth - 1, 0, consume + 1))
        with m.If(self.w_en & ~read):
            m.d.sync += self.level.eq(self.level + 1)
        with m.If(read & ~self.w_en):
            m.d.sync += self.level.eq(self.level - 1)
        return m
