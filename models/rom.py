"""The R = 1 / sqrt(1 - Ny^2) table: how |Ny| picks an entry, and what each entry holds.

Everything here is a function of a :class:`~models.config.Config`, so the model, the RTL's
``Memory(init=...)``, the contents files and the error budget read the same table.
"""

import numpy as np

__all__ = ["r_exact", "rom_address", "rom_cells", "rom_real_values", "rom_codes", "pole_address"]


def r_exact(ny):
    """R = 1 / sqrt(1 - ny**2) in float64 (infinite at |ny| = 1)."""
    ny = np.asarray(ny, dtype=np.float64)
    with np.errstate(divide="ignore"):
        return 1.0 / np.sqrt(1.0 - ny * ny)


def rom_address(mag, config, *, out=None):
    """ROM address of each |Ny| code.

    Parameters
    ----------
    mag : int64 array, |Ny| as a code of ``config.in_format`` (non-negative)
    out : int64 array for the addresses (may be ``mag`` itself)

    Returns
    -------
    address : int64 array, in ``[0, rom_entries)``; :func:`pole_address` where ``pole``
    pole : bool array, True where |Ny| is beyond the last cell; None where no element is
    """
    frac = config.in_format.frac_bits
    entries = config.rom_entries
    if config.rom_index == "uniform":
        shift = frac - config.rom_index_bits
        if config.index_rounding == "nearest" and shift > 0:
            address = np.add(mag, 1 << (shift - 1), out=out)
            np.right_shift(address, shift, out=address)
        else:
            address = np.right_shift(mag, shift, out=out)
        if address.size == 0 or address.max() < entries:
            return address, None
        pole = address >= entries
    else:
        # u = the ones' complement of the F-bit |Ny| code, 1 - ulp - |Ny|: 0 next to the pole.
        u = ((1 << frac) - 1) - mag
        pole = u < 0
        u[pole] = 0
        mbits = config.rom_mantissa_bits
        exponent = np.frexp(u.astype(np.float64))[1].astype(np.int64) - 1
        mantissa = np.right_shift(u, np.maximum(exponent - mbits, 0)) & ((1 << mbits) - 1)
        segment = np.maximum(exponent - mbits + 1, 0)
        # u below 2**mbits is its own address (segment 0); above, segment e - mbits + 1.
        address = np.bitwise_or(segment << mbits, mantissa, out=out)
        if not pole.any():
            return address, None
    address[pole] = pole_address(config)
    return address, pole


def rom_cells(config):
    """The |Ny| codes each ROM entry serves.

    Returns
    -------
    lo, hi : (rom_entries,) int64, the smallest and largest |Ny| code of each cell
    used : (rom_entries,) bool, False for entries that no code below the pole reaches
    """
    frac = config.in_format.frac_bits
    mags = np.arange(0, 1 << frac, dtype=np.int64)   # every |Ny| code below 1.0
    address, pole = rom_address(mags, config)
    if pole is not None:
        mags, address = mags[~pole], address[~pole]
    entries = config.rom_entries
    lo = np.full(entries, -1, dtype=np.int64)
    hi = np.full(entries, -1, dtype=np.int64)
    # mags is increasing; the address is monotonic in |Ny| for both index schemes.
    first = np.r_[True, address[1:] != address[:-1]]
    last = np.r_[address[1:] != address[:-1], True]
    lo[address[first]] = mags[first]
    hi[address[last]] = mags[last]
    used = lo >= 0
    return lo, hi, used


def rom_real_values(config):
    """What each entry should hold before rounding to ``rom_format`` (0 where unused)."""
    lo, hi, used = rom_cells(config)
    scale = 2.0 ** -config.in_format.frac_bits
    if config.rom_value == "grid":
        if config.rom_index == "uniform":
            grid = np.arange(config.rom_entries) / config.rom_entries
        else:
            grid = lo * scale
        values = r_exact(grid)
    else:
        # The value v with the least worst relative error |v/R - 1| over R in
        # [R(lo), R(hi)] (R grows with |Ny|): the harmonic mean of the two ends.
        r_lo, r_hi = r_exact(lo * scale), r_exact(hi * scale)
        values = 2.0 / (1.0 / r_lo + 1.0 / r_hi)
    return np.where(used, values, 0.0)


def rom_codes(config):
    """The ROM contents: (rom_entries,) int64 codes of ``config.rom_format``, rounded as
    ``config.rom_rounding`` says (not saturated: the configuration checks that they fit)."""
    values = rom_real_values(config) * (1 << config.rom_format.frac_bits)
    if config.rom_rounding == "nearest":
        values += 0.5
    return np.floor(values).astype(np.int64)


def pole_address(config):
    """The entry the ``clamp`` pole policy reads: the cell nearest |Ny| = 1 (the last entry of
    a uniform index; address 0, u = 0, of a segmented one)."""
    return config.rom_entries - 1 if config.rom_index == "uniform" else 0
