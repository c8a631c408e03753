"""The ``nxz`` key's ROM address in Amaranth (:meth:`NxzKey.rtl_address`): h = nx*nx + nz*nz
segmented on hk = h >> F, bit for bit as :meth:`~.key.NxzKey.address`."""

from amaranth.hdl import Mux, Signal, unsigned

from tangent_unit.models.families.formula9.key import rom_scheme
from tangent_unit.models.families.formula9.rom import pole_address, rom_key_bits
from tangent_unit.rtl._arith import address_signals, segmented_address

__all__ = ["rtl_address"]


def rtl_address(m, key, config, *, stage=None):
    """ROM address and pole flag of the key h (see
    :func:`tangent_unit.rtl._arith.rom_address`)."""
    fmt = config.in_format
    frac = fmt.frac_bits
    bits = config.rom_index_bits
    address, pole = address_signals(config)
    rom_scheme(config)
    ubits = rom_key_bits(config)
    u = Signal(unsigned(ubits), name="rom_u")
    cell, held = segmented_address(m, u, pole, ubits, config.rom_mantissa_bits, bits,
                                   name="rom", stage=stage)
    m.d.comb += [
        u.eq(key >> frac),
        pole.eq(~u.any()),
        address.eq(Mux(held, pole_address(config), cell)),
    ]
    return address, held
