"""The ``ny`` key's ROM address in Amaranth (:meth:`NyKey.rtl_address`): |Ny| indexed
uniformly or segmented on 1 - |Ny|, bit for bit as :meth:`~.key.NyKey.address`."""

from amaranth.hdl import Mux, Signal, unsigned

from tangent_unit.models.families.formula9.key import rom_scheme
from tangent_unit.models.families.formula9.rom import pole_address
from tangent_unit.rtl._arith import address_signals, segmented_address

__all__ = ["rtl_address"]


def rtl_address(m, key, config, *, stage=None):
    """ROM address and pole flag of the signed input ``ny`` (see
    :func:`tangent_unit.rtl._arith.rom_address`)."""
    fmt = config.in_format
    frac = fmt.frac_bits
    entries = config.rom_entries
    bits = config.rom_index_bits
    address, pole = address_signals(config)
    scheme = rom_scheme(config)
    ny = key
    mag = Signal(unsigned(fmt.width), name="ny_mag")
    m.d.comb += mag.eq(Mux(ny < 0, -ny, ny))
    if scheme[1] == "uniform":
        shift = frac - bits
        if config.index_rounding == "nearest" and shift > 0:
            index = (mag + (1 << (shift - 1))) >> shift
        else:
            index = mag >> shift
        m.d.comb += [
            pole.eq(index >= entries),
            address.eq(Mux(pole, pole_address(config), index)),
        ]
        return address, pole
    # Segmented: u = the ones' complement of the F-bit |ny| (1 - ulp - |Ny|, 0 next to the
    # pole); u below 2**mbits is its own address, above it the segment is the leading-one
    # position e (minus mbits - 1) and the cell the mbits below the leading one.
    u = Signal(unsigned(frac), name="rom_u")
    cell, held = segmented_address(m, u, pole, frac, config.rom_mantissa_bits, bits,
                                   name="rom", stage=stage)
    m.d.comb += [
        pole.eq(mag >= (1 << frac)),
        u.eq(Mux(pole, 0, ~mag[:frac])),
        address.eq(Mux(held, pole_address(config), cell)),
    ]
    return address, held


