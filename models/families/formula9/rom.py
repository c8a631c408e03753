"""Formula (9)'s R table: which key picks an entry, how, and what each entry holds.

R = 1 / sqrt(1 - Ny^2) = 1 / sqrt(Nx^2 + Nz^2) for a unit normal. The ROM is indexed by a
*key* computed from N (``Config.r_from``):

- ``"ny"`` (the paper): the key is |Ny|, a code of ``in_format`` (F fraction bits), and
  R(k) = 1 / sqrt(1 - k^2);
- ``"nxz"``: the key is h = Nx^2 + Nz^2 of the rounded normal, exact with 2F fraction bits;
  the index keeps F of them (hk = h >> F), and R(k) = 1 / sqrt(k). For the rounded N this is
  the length of its own horizontal part, so R * (Ax Nz - Az Nx) stays a rotation however N
  was rounded.

Everything here is a function of a :class:`~models.config.Config`, so the model, the RTL's
``Memory(init=...)``, the contents files and the error budget read the same table. What
depends on the key is the key's own (:class:`models.families.formula9.key.RomKey`: the
``ny`` and ``nxz`` families); this module is shared by both and names neither.
"""

import numpy as np

from tangent_unit.models.tables import pack_words, segmented_address
from .key import key_of

__all__ = ["r_exact", "r_of_key", "rom_key", "rom_key_bits", "rom_address", "rom_cells",
           "cell_key_range", "rom_ny_cells", "rom_real_values", "rom_codes", "pole_address",
           "pack_words", "segmented_address"]


def r_exact(ny):
    """R = 1 / sqrt(1 - ny**2) in float64 (infinite at |ny| = 1)."""
    ny = np.asarray(ny, dtype=np.float64)
    with np.errstate(divide="ignore"):
        return 1.0 / np.sqrt(1.0 - ny * ny)


def r_of_key(key, config):
    """R as a function of the real value of the ROM key of ``config``."""
    return key_of(config).r_of_key(np.asarray(key, dtype=np.float64))


def rom_key_bits(config):
    """Bits of the key the index sees: |Ny| below 1.0 (F), or hk = (Nx^2 + Nz^2) >> F
    for any pair of input codes."""
    return key_of(config).key_bits(config)


def rom_key(n, config):
    """The key of each normal: (m, 3) int64 codes -> (m,) int64 (|Ny|, or Nx^2 + Nz^2 with
    2F fraction bits)."""
    return key_of(config).key(np.asarray(n, dtype=np.int64))


def rom_address(key, config, *, out=None):
    """ROM address of each key code.

    Parameters
    ----------
    key : int64 array, the key (:func:`rom_key`; for |Ny|, the signed Ny code also serves)
    out : int64 array for the addresses (may be ``key`` itself)

    Returns
    -------
    address : int64 array, in ``[0, rom_entries)``; :func:`pole_address` where ``pole``
    pole : bool array, True where the key is beyond the last cell; None where no element is
    """
    address, pole = key_of(config).address(key, config, out=out)
    if pole is None:
        return address, None
    address[pole] = pole_address(config)
    return address, pole


def rom_cells(config):
    """The index-key codes each ROM entry serves (|Ny| codes, or hk = h >> F codes).

    Returns
    -------
    lo, hi : (rom_entries,) int64, the smallest and largest key code of each cell
    used : (rom_entries,) bool, False for entries that no key outside the pole reaches
    """
    keys, codes = key_of(config).cell_keys(config)
    address, pole = rom_address(codes, config)
    if pole is not None:
        keys, address = keys[~pole], address[~pole]
    entries = config.rom_entries
    lo = np.full(entries, -1, dtype=np.int64)
    hi = np.full(entries, -1, dtype=np.int64)
    # keys increase; the address is monotonic in the key for every index scheme.
    first = np.r_[True, address[1:] != address[:-1]]
    last = np.r_[address[1:] != address[:-1], True]
    lo[address[first]] = keys[first]
    hi[address[last]] = keys[last]
    used = lo >= 0
    return lo, hi, used


def cell_key_range(config):
    """The real key values each cell serves: (lo, hi) float64 arrays (|Ny| from its first
    to its last code; h from its first hk code up to, not including, the next cell's)."""
    lo, hi, used = rom_cells(config)
    return key_of(config).cell_key_range(lo, hi, config.in_format.ulp)


def rom_ny_cells(config):
    """The |Ny| codes of the unit normals each ROM entry serves.

    Returns
    -------
    lo, hi : (rom_entries,) int64 |Ny| codes
    used : (rom_entries,) bool, False for entries no unit normal outside the pole reaches
    """
    lo, hi, used = rom_cells(config)
    return key_of(config).ny_cells(config, lo, hi, used, *cell_key_range(config))


def rom_real_values(config):
    """What each entry should hold before rounding to ``rom_format`` (0 where unused)."""
    lo, hi, used = rom_cells(config)
    k_lo, k_hi = cell_key_range(config)
    if config.rom_value == "grid":
        grid = key_of(config).grid(config, k_lo)
        values = r_of_key(np.where(used, grid, 0.5), config)
    else:
        # The value v with the least worst relative error |v/R - 1| over R between the
        # cell's two ends (R is monotonic in the key): the harmonic mean of the two ends.
        k_lo, k_hi = np.where(used, k_lo, 0.5), np.where(used, k_hi, 0.5)
        values = 2.0 / (1.0 / r_of_key(k_lo, config) + 1.0 / r_of_key(k_hi, config))
    return np.where(used, values, 0.0)


def rom_codes(config):
    """The ROM contents: (rom_entries,) int64 codes of ``config.rom_format``, rounded as
    ``config.rom_rounding`` says (not saturated: the configuration checks that they fit)."""
    values = rom_real_values(config) * (1 << config.rom_format.frac_bits)
    if config.rom_rounding == "nearest":
        values += 0.5
    return np.floor(values).astype(np.int64)


def pole_address(config):
    """The entry the ``clamp`` pole policy reads: the cell nearest the pole."""
    return key_of(config).pole_address(config)
