"""The simulated top level around a unit, and payload packing between NumPy codes and ints."""

import numpy as np
from amaranth.hdl import Cat, ClockDomain, Elaboratable, Module, Shape, Signal, Value

__all__ = ["Bench", "pack_fields", "unpack_fields"]


class Bench(Elaboratable):
    """The unit with its own ``sync`` domain, and two wide signals for the testbench.

    The testbench drives ``drive`` = Cat(i.payload, i.valid, o.ready, rst) and samples
    ``sense`` = Cat(o.payload, o.valid, i.ready): one plain signal each way, so a cycle costs
    one set and one sample (the design splits and joins them in compiled logic).

    Attributes
    ----------
    domain : ClockDomain, synchronous reset
    unit : the unit under test
    drive, sense : Signal
    valid_bit, ready_bit, rst_bit : int, the control bits of ``drive``
    out_valid_bit, in_ready_bit : int, the control bits of ``sense``
    """

    def __init__(self, unit):
        self.unit = unit
        self.domain = ClockDomain("sync")
        w_in, w_out = len(Value.cast(unit.i.payload)), len(Value.cast(unit.o.payload))
        self.drive = Signal(w_in + 3)
        self.sense = Signal(w_out + 2)
        self.valid_bit, self.ready_bit, self.rst_bit = (1 << w_in, 1 << (w_in + 1),
                                                        1 << (w_in + 2))
        self.out_valid_bit, self.in_ready_bit = 1 << w_out, 1 << (w_out + 1)
        self.out_mask = (1 << w_out) - 1

    def elaborate(self, platform):
        m = Module()
        m.domains.sync = self.domain
        unit = self.unit
        m.submodules.unit = unit
        m.d.comb += [Cat(unit.i.payload, unit.i.valid, unit.o.ready, self.domain.rst)
                     .eq(self.drive),
                     self.sense.eq(Cat(unit.o.payload, unit.o.valid, unit.i.ready))]
        return m


def _field_slices(layout, names):
    """(offset, width, signed) of each named field of a struct layout."""
    return [(layout[name].offset, layout[name].width, Shape.cast(layout[name].shape).signed)
            for name in names]


def pack_fields(columns, layout, names):
    """Integer columns to one packed payload int per row.

    Parameters
    ----------
    columns : sequence of (n,) int64 arrays, one per name
    layout : amaranth.lib.data.StructLayout
    names : the fields, in the order of ``columns``

    Returns
    -------
    list of int, the raw bits of each payload
    """
    packed = [0] * len(columns[0])
    for column, (offset, width, _signed) in zip(columns, _field_slices(layout, names)):
        mask = (1 << width) - 1
        bits = (np.asarray(column, dtype=np.int64) & mask).tolist()
        packed = [p | (b << offset) for p, b in zip(packed, bits)]
    return packed


def unpack_fields(packed, layout, names):
    """Packed payload ints to a (len(names), n) int64 array of field values (sign-extended
    where the field is signed)."""
    out = np.zeros((len(names), len(packed)), dtype=np.int64)
    if not packed:
        return out
    fields = _field_slices(layout, names)
    if max(offset + width for offset, width, _ in fields) <= 64:
        raw = np.array(packed, dtype=np.uint64)
        for row, (offset, width, signed) in enumerate(fields):
            value = ((raw >> np.uint64(offset)) & np.uint64((1 << width) - 1)).astype(np.int64)
            if signed:
                value -= (value >> (width - 1)) << width
            out[row] = value
        return out
    for row, (offset, width, signed) in enumerate(fields):
        mask, half = (1 << width) - 1, 1 << (width - 1)
        values = [(p >> offset) & mask for p in packed]
        if signed:
            values = [v - (v & half) * 2 for v in values]
        out[row] = values
    return out
