"""``SelfTest``: the unit on a board with nothing but a clock and LEDs, checking itself.

A source draws the input stream of :mod:`fpga.stimulus` (an LFSR leaping 32 steps a vector,
picking A and N from two block-RAM tables and complementing their components), the unit
transforms it, and a sink folds every output word into a CRC-32 (one word a cycle,
:class:`amaranth.lib.crc.Processor`). After the run's last output the CRC is compared with
the one the bit-exact model predicts for the same stream (:func:`fpga.stimulus.expected_crc`,
a constant of the design), and the run starts again from the LFSR's first state: the test
runs for as long as the board is powered, and one failing run is remembered.

The source is a two-stage pipeline that moves when its output register is empty or the unit
takes the vector (the tables' read ports hold their words otherwise), so it follows the
unit's ``i.ready`` whatever the schedule; the sink always takes the unit's output and
registers it before the CRC.
"""

from amaranth.hdl import Cat, Const, Module, Mux, Signal, unsigned
from amaranth.lib import crc, memory, wiring
from amaranth.lib.crc.catalog import CRC32_ISO_HDLC
from amaranth.lib.wiring import Out

from tangent_unit.models.flags import in_asset_frame
from tangent_unit.rtl.tangent_unit import INPUTS, TangentUnit
from . import lfsr
from .stimulus import (A_FLIP_BIT, DEFAULT_SEED, N_FLIP_BIT, TABLE_BITS, expected_crc,
                       vector_tables, word_width)

__all__ = ["SelfTest", "MAX_VECTORS"]

#: The most vectors one run may have (the counters are 32 bits).
MAX_VECTORS = 2**32 - 1


def _pack(table, width):
    """Table rows of three codes as words: x in the low ``width`` bits, two's complement."""
    mask = (1 << width) - 1
    return [sum((int(code) & mask) << (k * width) for k, code in enumerate(row))
            for row in table]


class SelfTest(wiring.Component):
    """The unit between an LFSR-driven source and a CRC-checking sink.

    Parameters
    ----------
    config : Config
    vectors : int
        Vectors of one run, 1 to :data:`MAX_VECTORS`.
    seed : int
        The LFSR's first state (nonzero, 32 bits).
    expected : int, optional
        The CRC-32 a run must end with; by default the model's
        (:func:`~fpga.stimulus.expected_crc`).
    unit : wiring.Component, optional
        The unit under test, a component with :class:`~rtl.TangentUnit`'s signature for
        ``config``; by default ``TangentUnit(config)``.

    Members
    -------
    done : Out(1)
        A run has finished (it stays set).
    passed : Out(1)
        ``done``, and every finished run ended with the expected CRC.
    failed : Out(1)
        Some finished run did not (it stays set).
    runs : Out(32)
        Finished runs (wrapping).
    crc : Out(32)
        The CRC of the last finished run.
    """

    def __new__(cls, config, *, vectors, seed=DEFAULT_SEED, **kwargs):
        # Refuse bad arguments before the Elaboratable exists: Amaranth warns about one that
        # was created and never used.
        if (not isinstance(vectors, int) or isinstance(vectors, bool)
                or not 1 <= vectors <= MAX_VECTORS):
            raise ValueError(f"`vectors` must be an integer between 1 and {MAX_VECTORS}, "
                             f"not {vectors!r}")
        lfsr.states(seed, 0)                # refuses a seed the LFSR cannot start from
        return super().__new__(cls, config, vectors=vectors, seed=seed, **kwargs)

    def __init__(self, config, *, vectors, seed=DEFAULT_SEED, expected=None, unit=None):
        self.config = config
        self.vectors = vectors
        self.seed = seed
        self.expected = expected_crc(config, vectors, seed=seed) if expected is None \
            else expected
        self.unit = TangentUnit(config) if unit is None else unit
        super().__init__({"done": Out(1), "passed": Out(1), "failed": Out(1),
                          "runs": Out(32), "crc": Out(32)})

    def elaborate(self, platform):
        m = Module()
        m.submodules.unit = unit = self.unit
        restart = Signal()
        self._source(m, unit, restart)
        self._sink(m, unit, restart)
        return m

    def _source(self, m, unit, restart):
        config, width = self.config, self.config.in_format.width
        a_table, n_table = vector_tables(config)
        ports = []
        for name, table in (("a_table", a_table), ("n_table", n_table)):
            rom = memory.Memory(shape=unsigned(3 * width), depth=len(table),
                                init=_pack(table, width))
            m.submodules[name] = rom
            ports.append(rom.read_port(domain="sync"))
        state = Signal(lfsr.WIDTH, init=self.seed)
        issued = Signal(range(self.vectors + 1))
        fetched = Signal()              # the tables' ports hold a vector's words
        flips = Signal(6, reset_less=True)      # its complement bits, beside them
        ready = Signal()                # the output register holds a vector
        payload = Signal.like(unit.i.payload, reset_less=True)
        advance = Signal()
        leaped = Cat(*((state & Const(row, lfsr.WIDTH)).xor() for row in lfsr.leap_rows()))
        m.d.comb += [
            advance.eq(~ready | unit.i.ready),
            ports[0].addr.eq(state[:TABLE_BITS]),
            ports[1].addr.eq(state[TABLE_BITS:2 * TABLE_BITS]),
            ports[0].en.eq(advance),
            ports[1].en.eq(advance),
            unit.i.valid.eq(ready),
            unit.i.payload.eq(payload),
        ]
        with m.If(restart):
            m.d.sync += [state.eq(self.seed), issued.eq(0), fetched.eq(0), ready.eq(0)]
        with m.Elif(advance):
            m.d.sync += [fetched.eq(issued < self.vectors), ready.eq(fetched)]
            with m.If(issued < self.vectors):
                m.d.sync += [issued.eq(issued + 1), state.eq(leaped),
                             flips.eq(Cat(state[A_FLIP_BIT:A_FLIP_BIT + 3],
                                          state[N_FLIP_BIT:N_FLIP_BIT + 3]))]
            for k, name in enumerate(INPUTS):
                port, bit = ports[k // 3], k % 3
                code = port.data[bit * width:(bit + 1) * width]
                m.d.sync += payload[name].eq(code ^ flips[k].replicate(width))
            if in_asset_frame(config):
                # The identity rotation (the stimulus's model runs with it): the frame's
                # products run, by a cosine of 1 and a sine of 0.
                m.d.sync += [payload["fc"].eq(1 << config.frame_format.frac_bits),
                             payload["fs"].eq(0), payload["fw"].eq(0)]

    def _sink(self, m, unit, restart):
        out = unit.o.payload
        width = word_width(self.config)
        word = Signal(width, reset_less=True)
        taken = Signal()
        received = Signal(range(self.vectors))
        check = crc.Processor(CRC32_ISO_HDLC(data_width=width))
        m.submodules.crc = check
        m.d.comb += [
            unit.o.ready.eq(1),
            check.data.eq(word),
            check.valid.eq(taken),
            check.start.eq(restart),
        ]
        # ``restart`` is a register: set in the cycle after the run's last word went into the
        # CRC (whose register then holds the run's CRC), for one cycle.
        m.d.sync += [taken.eq(unit.o.valid), word.eq(Cat(out.x, out.y, out.z, out.flags)),
                     restart.eq(taken & (received == self.vectors - 1))]
        with m.If(taken):
            m.d.sync += received.eq(Mux(received == self.vectors - 1, 0, received + 1))
        with m.If(restart):
            ok = check.crc == self.expected
            m.d.sync += [self.runs.eq(self.runs + 1), self.done.eq(1), self.crc.eq(check.crc),
                         self.failed.eq(self.failed | ~ok)]
        m.d.comb += self.passed.eq(self.done & ~self.failed)
