"""An independent oracle for every ROM scheme: the index, the cells and the contents computed
a second way, from the definitions in the docstrings of models/config.py and models/rom.py,
with Python integers (bit_length for the leading one) and 50-digit decimals for R, cell by
cell, and compared with models.families.formula9.rom (which uses NumPy, frexp and float64)."""

from decimal import Decimal, getcontext, ROUND_FLOOR
import itertools

import numpy as np
import pytest

from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.families.formula9.rom import rom_address, rom_cells
from tangent_unit.models.rom import rom_codes

getcontext().prec = 50


def _mantissa_bits(frac, entries):
    """The largest M >= 1 with (F - M + 1) * 2**M entries fitting the table (0 if none)."""
    best = 0
    for m in range(1, frac + 1):
        if (frac - m + 1) * 2 ** m <= entries:
            best = m
    return best


def _address(mag, config):
    """The ROM address of one |Ny| code, or None beyond the last cell (the pole)."""
    frac = config.in_format.frac_bits
    entries = config.rom_entries
    if config.rom_index == "uniform":
        shift = frac - (entries.bit_length() - 1)
        if config.index_rounding == "nearest" and shift > 0:
            address = (mag + 2 ** (shift - 1)) // 2 ** shift
        else:
            address = mag // 2 ** shift
        return address if address < entries else None
    u = 2 ** frac - 1 - mag            # the ones' complement of |Ny|: 0 next to the pole
    if u < 0:
        return None
    m = _mantissa_bits(frac, entries)
    if u < 2 ** m:
        return u                       # segment 0: u is its own address
    lead = u.bit_length() - 1          # the position of the leading one
    segment = lead - m + 1
    mantissa = (u >> (lead - m)) % 2 ** m
    return segment * 2 ** m + mantissa


def _r(code, frac):
    y = Decimal(code) / Decimal(2 ** frac)
    return 1 / (1 - y * y).sqrt()


def _oracle(config):
    """(address of every |Ny| code below 1.0, lo, hi, codes) by the definitions."""
    frac = config.in_format.frac_bits
    cells = {}
    addresses = []
    for mag in range(2 ** frac):
        address = _address(mag, config)
        addresses.append(-1 if address is None else address)
        if address is not None:
            lo, hi = cells.get(address, (mag, mag))
            cells[address] = (min(lo, mag), max(hi, mag))
    scale = Decimal(2 ** config.rom_format.frac_bits)
    codes = [0] * config.rom_entries
    lo_hi = {}
    for address, (lo, hi) in cells.items():
        lo_hi[address] = (lo, hi)
        if config.rom_value == "grid" and config.rom_index == "uniform":
            # R at Ny = k / entries, the paper's grid.
            y = Decimal(address) / Decimal(config.rom_entries)
            value = 1 / (1 - y * y).sqrt()
        elif config.rom_value == "grid":
            value = _r(lo, frac)       # R at the cell's smallest |Ny|
        else:
            # The least worst relative error over [R(lo), R(hi)]: v / R(lo) - 1 = 1 - v / R(hi).
            value = 2 / (1 / _r(lo, frac) + 1 / _r(hi, frac))
        scaled = value * scale
        if config.rom_rounding == "nearest":
            scaled += Decimal("0.5")
        codes[address] = int(scaled.to_integral_value(rounding=ROUND_FLOOR))
    return addresses, lo_hi, codes


def _variants():
    """Every preset, and every index scheme with every cell value and rounding."""
    out = [(name, PRESETS[name]) for name in PRESETS if PRESETS[name].r_from == "ny"]
    base = preset("paper").replace(rom_format="u7.10")
    for index, value, rounding in itertools.product(("uniform", "segmented"),
                                                    ("grid", "minimax"),
                                                    ("truncate", "nearest")):
        entries = 4096 if index == "segmented" else 1024
        config = base.replace(name=f"{index}-{value}-{rounding}", rom_index=index,
                              rom_value=value, rom_entries=entries, rom_rounding=rounding,
                              index_rounding=rounding)
        out.append((config.name, config))
    out.append(("segmented-1024", base.replace(name="s1024", rom_index="segmented",
                                               rom_entries=1024, rom_value="minimax")))
    return out


VARIANTS = _variants()


@pytest.mark.parametrize("name, config", VARIANTS, ids=[v[0] for v in VARIANTS])
def test_rom_matches_an_independent_oracle(name, config):
    addresses, lo_hi, codes = _oracle(config)
    frac = config.in_format.frac_bits
    got, pole = rom_address(np.arange(2 ** frac, dtype=np.int64), config)
    want = np.array(addresses)
    beyond = want < 0
    assert np.array_equal(pole if pole is not None else np.zeros_like(beyond), beyond)
    assert np.array_equal(got[~beyond], want[~beyond])
    lo, hi, used = rom_cells(config)
    assert sorted(np.flatnonzero(used).tolist()) == sorted(lo_hi)
    for address, (l, h) in lo_hi.items():
        assert (lo[address], hi[address]) == (l, h), address
    np.testing.assert_array_equal(rom_codes(config), np.array(codes))


def _h_oracle(config):
    """The h = Nx^2 + Nz^2 key (``r_from="nxz"``) by its definition: the index sees
    hk = h >> F, float-style over the bits of the largest hk two input codes make, hk = 0
    is the pole; a cell serves h from its first hk up to the next cell's; R = 1 / sqrt(h)."""
    frac = config.in_format.frac_bits
    top = 2 * (2 ** (config.in_format.width - 1)) ** 2 // 2 ** frac
    m = _mantissa_bits(top.bit_length(), config.rom_entries)
    cells = {}
    for hk in range(1, top + 1):
        if hk < 2 ** m:
            address = hk
        else:
            lead = hk.bit_length() - 1
            address = (lead - m + 1) * 2 ** m + (hk >> (lead - m)) % 2 ** m
        lo, hi = cells.get(address, (hk, hk))
        cells[address] = (min(lo, hk), max(hi, hk))
    scale = Decimal(2 ** config.rom_format.frac_bits)
    codes = [0] * config.rom_entries
    for address, (lo, hi) in cells.items():
        r_lo = 1 / (Decimal(lo) / Decimal(2 ** frac)).sqrt()
        r_hi = 1 / (Decimal(hi + 1) / Decimal(2 ** frac)).sqrt()
        value = r_lo if config.rom_value == "grid" else 2 / (1 / r_lo + 1 / r_hi)
        scaled = value * scale
        if config.rom_rounding == "nearest":
            scaled += Decimal("0.5")
        codes[address] = int(scaled.to_integral_value(rounding=ROUND_FLOOR))
    return top, cells, codes


H_KEYED = [(name, c) for name, c in PRESETS.items() if c.r_from == "nxz"] + [
    ("nxz-grid-4096", preset("nxz").replace(name="nxz-grid", rom_value="grid", rom_entries=4096,
                                            rom_format="u8.9"))]


@pytest.mark.parametrize("name, config", H_KEYED, ids=[v[0] for v in H_KEYED])
def test_h_keyed_rom_matches_an_independent_oracle(name, config):
    top, cells, codes = _h_oracle(config)
    frac = config.in_format.frac_bits
    hk = np.arange(0, top + 1, dtype=np.int64)
    got, pole = rom_address(hk << frac, config)
    assert pole is not None and pole.tolist() == [True] + [False] * top
    want = {k: a for a, (lo, hi) in cells.items() for k in range(lo, hi + 1)}
    assert got[1:].tolist() == [want[k] for k in range(1, top + 1)]
    lo, hi, used = rom_cells(config)
    assert sorted(np.flatnonzero(used).tolist()) == sorted(cells)
    for address, (l, h) in cells.items():
        assert (lo[address], hi[address]) == (l, h), address
    np.testing.assert_array_equal(rom_codes(config), np.array(codes))
