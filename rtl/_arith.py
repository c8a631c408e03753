"""Amaranth versions of the model's integer steps: shift_round, saturate, the ROM address.

Each mirrors its NumPy twin in :mod:`models.fixed` or :mod:`models.rom` bit for bit; Amaranth
arithmetic widens exactly, so only the explicit saturations lose information.
"""

from amaranth.hdl import Cat, Const, Mux, Signal, signed, unsigned

from models.rom import pole_address

__all__ = ["shift_round", "saturate", "rom_address"]


def shift_round(x, shift, rounding):
    """Drop ``shift`` fraction bits of ``x`` (floor, or round half up for ``"nearest"``);
    a negative ``shift`` appends zero bits. Mirrors :func:`models.fixed.shift_round`."""
    if shift <= 0:
        return x << -shift
    if rounding == "nearest":
        x = x + (1 << (shift - 1))
    return x >> shift


def saturate(m, x, fmt, *, name):
    """Clip ``x`` to ``fmt``. Returns the clipped value (``fmt.width`` bits) and a 1-bit flag
    that is set where it clipped. Mirrors :func:`models.fixed.saturate`."""
    lo, hi = fmt.min_code, fmt.max_code
    shape = signed(fmt.width) if fmt.signed else unsigned(fmt.width)
    out = Signal(shape, name=name)
    low = Signal(name=f"{name}_low")
    high = Signal(name=f"{name}_high")
    m.d.comb += [
        low.eq(x < lo),
        high.eq(x > hi),
        out.eq(Mux(low, Const(lo, shape), Mux(high, Const(hi, shape), x))),
    ]
    return out, low | high


def _leading_one(m, u, width, *, name):
    """Position of the highest set bit of ``u`` (0 where ``u`` is 0 or 1)."""
    position = Signal(range(max(width, 2)), name=name)
    for k in range(width):
        with m.If(u[k]):
            m.d.comb += position.eq(k)
    return position


def rom_address(m, ny, config):
    """ROM address and pole flag of the signed input ``ny``. Mirrors
    :func:`models.rom.rom_address` for both index schemes."""
    fmt = config.in_format
    frac = fmt.frac_bits
    entries = config.rom_entries
    bits = config.rom_index_bits
    mag = Signal(unsigned(fmt.width), name="ny_mag")
    m.d.comb += mag.eq(Mux(ny < 0, -ny, ny))
    address = Signal(unsigned(bits), name="rom_addr")
    pole = Signal(name="pole")
    if config.rom_index == "uniform":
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
    mbits = config.rom_mantissa_bits
    u = Signal(unsigned(frac), name="rom_u")
    m.d.comb += [
        pole.eq(mag >= (1 << frac)),
        u.eq(Mux(pole, 0, ~mag[:frac])),
    ]
    exponent = _leading_one(m, u, frac, name="rom_exponent")
    normal = Signal(name="rom_normal")
    shift = Signal(range(max(frac, 2)), name="rom_shift")
    segment = Signal(unsigned(max(bits - mbits, 1)), name="rom_segment")
    mantissa = Signal(unsigned(mbits), name="rom_mantissa")
    m.d.comb += [
        normal.eq(exponent >= mbits),
        shift.eq(Mux(normal, exponent - mbits, 0)),
        segment.eq(Mux(normal, exponent - (mbits - 1), 0)),
        mantissa.eq(u >> shift),
        address.eq(Mux(pole, pole_address(config), Cat(mantissa, segment))),
    ]
    return address, pole
