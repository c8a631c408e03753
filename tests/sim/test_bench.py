"""Payload packing: NumPy code columns to the raw bits of a stream payload and back."""

import numpy as np
import pytest
from amaranth.hdl import signed, unsigned
from amaranth.lib import data
from hypothesis import given, strategies as st

from tangent_unit.rtl.tangent_unit import INPUTS, OUTPUTS
from tangent_unit.sim._bench import pack_fields, unpack_fields

pytestmark = pytest.mark.sim

NARROW = data.StructLayout({"x": signed(16), "y": signed(16), "z": signed(16),
                            "flags": unsigned(2)})        # 50 bits: the NumPy path
WIDE = data.StructLayout({name: signed(24) for name in INPUTS})   # 144 bits: plain ints


def _columns(draw, layout, names, count):
    cols = []
    for name in names:
        shape = layout[name].shape
        lo = -(1 << (shape.width - 1)) if shape.signed else 0
        hi = (1 << (shape.width - 1)) - 1 if shape.signed else (1 << shape.width) - 1
        cols.append(np.array(draw(st.lists(st.integers(lo, hi), min_size=count,
                                           max_size=count)), dtype=np.int64))
    return cols


@pytest.mark.parametrize("layout, names", [(NARROW, OUTPUTS), (WIDE, INPUTS)])
@given(data_=st.data())
def test_round_trip(layout, names, data_):
    count = data_.draw(st.integers(0, 20))
    cols = _columns(data_.draw, layout, names, count)
    packed = pack_fields(cols, layout, names)
    assert all(0 <= p < 1 << layout.size for p in packed)
    back = unpack_fields(packed, layout, names)
    assert back.shape == (len(names), count)
    for row, col in zip(back, cols):
        np.testing.assert_array_equal(row, col)


def test_packing_matches_the_layout():
    bits = NARROW.const({"x": -1, "y": 2, "z": -32768, "flags": 3}).as_bits()
    packed = pack_fields([np.array([v]) for v in (-1, 2, -32768, 3)], NARROW, OUTPUTS)
    assert packed == [bits]
