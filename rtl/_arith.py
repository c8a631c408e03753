"""Amaranth versions of the model's integer steps that take more than an operator: the
saturation and the ROM address.

Each mirrors its NumPy twin in :mod:`models.evaluate` or :mod:`models.families.formula9.rom` bit for bit
(a formula (9) key's own address: its family's ``rtl.py``, on :func:`segmented_address`)
(the window index: :mod:`models.evaluate`'s ``rom_index`` with key ``"window"``);
Amaranth arithmetic widens exactly, so only the explicit saturations lose information.
"""

from amaranth.hdl import Cat, Const, Mux, Signal, signed, unsigned

from tangent_unit.models.families.formula9.key import key_of

__all__ = ["saturate", "rom_address", "address_signals", "segmented_address", "window_address",
           "barrel_shift"]


def saturate(m, x, fmt, source=None, *, name):
    """Clip ``x`` to ``fmt``. Returns the clipped value (``fmt.width`` bits) and a 1-bit flag
    that is set where it clipped. A side that the range of ``source`` (the graph's
    :class:`~models.graph.Value` of ``x``) never reaches gets no comparator."""
    lo, hi = fmt.min_code, fmt.max_code
    shape = signed(fmt.width) if fmt.signed else unsigned(fmt.width)
    out = Signal(shape, name=name)
    low = Signal(name=f"{name}_low")
    high = Signal(name=f"{name}_high")
    can_low = source is None or source.lo < lo
    can_high = source is None or source.hi > hi
    m.d.comb += [
        low.eq(x < lo if can_low else 0),
        high.eq(x > hi if can_high else 0),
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


def segmented_address(m, u, pole, ubits, mbits, bits, *, name, stage):
    """Float-style address of the unsigned ``ubits``-bit ``u`` (see
    :func:`models.tables.segmented_address`): u below 2**mbits is its own address, above it the
    segment is the leading-one position e (minus mbits - 1) and the cell the mbits below the
    leading one. Returns the cell and the pole flag; with ``stage`` (see
    :func:`rom_address`), both a cycle after ``u`` and ``pole``."""
    exponent = _leading_one(m, u, ubits, name=f"{name}_exponent")
    if stage is not None:
        u, exponent, pole = stage(u), stage(exponent), stage(pole)
    normal = Signal(name=f"{name}_normal")
    shift = Signal(range(max(ubits, 2)), name=f"{name}_shift")
    segment = Signal(unsigned(max(bits - mbits, 1)), name=f"{name}_segment")
    mantissa = Signal(unsigned(mbits), name=f"{name}_mantissa")
    m.d.comb += [
        normal.eq(exponent >= mbits),
        shift.eq(Mux(normal, exponent - mbits, 0)),
        segment.eq(Mux(normal, exponent - (mbits - 1), 0)),
        mantissa.eq(u >> shift),
    ]
    return Cat(mantissa, segment), pole


def address_signals(config):
    """The ROM address (``rom_index_bits`` wide) and the pole flag a key's index drives."""
    return Signal(unsigned(config.rom_index_bits), name="rom_addr"), Signal(name="pole")


def rom_address(m, key, config, *, stage=None):
    """ROM address and pole flag of a ``rom_index`` node's key, as the configuration's key
    builds it (:meth:`models.families.formula9.key.RomKey.rtl_address`: the ``ny`` and
    ``nxz`` families' ``rtl.py``). Mirrors :func:`models.families.formula9.rom.rom_address`.

    ``stage``: for a segmented index in two cycles (a timing-closed unit), a function that
    returns a register holding its argument a cycle later; u, its leading-one position and
    the pole flag pass through it between the search and the shift."""
    return key_of(config).rtl_address(m, key, config, stage=stage)


def window_address(m, key, params):
    """The window index of the unsigned ``key`` (a ``rom_index`` node with key
    ``"window"``): the address ``key >> shift`` clipped to ``low .. entries - 1``, the flag
    that it clipped, and the ``fraction_bits`` bits of the key below the address."""
    shift, w = params["shift"], params["fraction_bits"]
    low, entries = params["low"], params["entries"]
    bits = (entries - 1).bit_length()
    top = key[shift:]
    address = Signal(unsigned(bits), name="rsqrt_addr")
    below = Signal(name="rsqrt_below")
    above = Signal(name="rsqrt_above")
    fraction = Signal(unsigned(w), name="rsqrt_frac")
    m.d.comb += [
        below.eq(top < low),
        above.eq(top >= entries),
        address.eq(Mux(below, low, Mux(above, entries - 1, top[:bits]))),
        fraction.eq(key[shift - w:shift]),
    ]
    return address, below | above, fraction


def barrel_shift(m, x, count, step, shape, most, *, name):
    """``x << (step * count)`` in ``shape`` (which the graph's range analysis says holds it),
    for counts 0 .. ``most``: a logarithmic shifter, one multiplexer per bit of the count
    between constant shifts (no variable-shift cell, whose operand widths Verilator would
    warn about)."""
    out = Signal(shape, name=name)
    value = x
    for b in range(max(most, 1).bit_length()):
        value = Mux(count[b], value << (step << b), value)
    m.d.comb += out.eq(value)
    return out
