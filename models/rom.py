"""The R table: which key picks an entry, how, and what each entry holds.

R = 1 / sqrt(1 - Ny^2) = 1 / sqrt(Nx^2 + Nz^2) for a unit normal. The ROM is indexed by a
*key* computed from N (``Config.r_from``):

- ``"ny"`` (the paper): the key is |Ny|, a code of ``in_format`` (F fraction bits), and
  R(k) = 1 / sqrt(1 - k^2);
- ``"nxz"``: the key is h = Nx^2 + Nz^2 of the rounded normal, exact with 2F fraction bits;
  the index keeps F of them (hk = h >> F), and R(k) = 1 / sqrt(k). For the rounded N this is
  the length of its own horizontal part, so R * (Ax Nz - Az Nx) stays a rotation however N
  was rounded.

Everything here is a function of a :class:`~models.config.Config`, so the model, the RTL's
``Memory(init=...)``, the contents files and the error budget read the same table.
"""

import numpy as np

__all__ = ["ROM_SCHEMES", "rom_scheme", "r_exact", "r_of_key", "rom_key", "rom_key_bits", "rom_address", "rom_cells",
           "cell_key_range", "rom_ny_cells", "rom_real_values", "rom_codes", "pole_address",
           "pack_words"]


#: Every (``r_from``, ``rom_index``) pair a ROM can be built with; each function here handles
#: each of them by name, and :func:`rom_scheme` refuses any other (a new name must be
#: implemented, not fall through to another scheme's code).
ROM_SCHEMES = (("ny", "uniform"), ("ny", "segmented"), ("nxz", "segmented"))


def rom_scheme(config):
    """``(config.r_from, config.rom_index)``, checked to be one of :data:`ROM_SCHEMES`."""
    scheme = (config.r_from, config.rom_index)
    if scheme not in ROM_SCHEMES:
        raise ValueError(f"no ROM index for `r_from` {config.r_from!r} with `rom_index` "
                         f"{config.rom_index!r}; expected one of "
                         + ", ".join(f"{k}/{i}" for k, i in ROM_SCHEMES))
    return scheme


def r_exact(ny):
    """R = 1 / sqrt(1 - ny**2) in float64 (infinite at |ny| = 1)."""
    ny = np.asarray(ny, dtype=np.float64)
    with np.errstate(divide="ignore"):
        return 1.0 / np.sqrt(1.0 - ny * ny)


def r_of_key(key, config):
    """R as a function of the real value of the ROM key of ``config``."""
    key = np.asarray(key, dtype=np.float64)
    if config.r_from == "ny":
        return r_exact(key)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 1.0 / np.sqrt(key)


def _largest_hk(config):
    """The largest hk = (Nx^2 + Nz^2) >> F that two input codes make."""
    return (2 * config.in_format.min_code ** 2) >> config.in_format.frac_bits


def rom_key_bits(config):
    """Bits of the key the index sees: |Ny| below 1.0 (F), or hk = (Nx^2 + Nz^2) >> F
    for any pair of input codes."""
    if config.r_from == "ny":
        return config.in_format.frac_bits
    return _largest_hk(config).bit_length()


def rom_key(n, config):
    """The key of each normal: (m, 3) int64 codes -> (m,) int64 (|Ny|, or Nx^2 + Nz^2 with
    2F fraction bits)."""
    n = np.asarray(n, dtype=np.int64)
    if config.r_from == "ny":
        return np.abs(n[:, 1])
    return n[:, 0] * n[:, 0] + n[:, 2] * n[:, 2]


def _segmented(u, mbits, out=None):
    """Float-style address of the unsigned codes ``u``: u below 2**mbits is its own address
    (like a float's subnormals); above, the leading-one position e gives the segment
    e - mbits + 1 and the mbits bits below the leading one the cell."""
    exponent = np.frexp(u.astype(np.float64))[1].astype(np.int64) - 1
    mantissa = np.right_shift(u, np.maximum(exponent - mbits, 0)) & ((1 << mbits) - 1)
    segment = np.maximum(exponent - mbits + 1, 0)
    return np.bitwise_or(segment << mbits, mantissa, out=out)


def rom_address(key, config, *, out=None):
    """ROM address of each key code.

    Parameters
    ----------
    key : int64 array, the key (:func:`rom_key`), non-negative
    out : int64 array for the addresses (may be ``key`` itself)

    Returns
    -------
    address : int64 array, in ``[0, rom_entries)``; :func:`pole_address` where ``pole``
    pole : bool array, True where the key is beyond the last cell; None where no element is
    """
    frac = config.in_format.frac_bits
    entries = config.rom_entries
    scheme = rom_scheme(config)
    if scheme == ("nxz", "segmented"):
        u = np.right_shift(key, frac)
        pole = u == 0
        address = _segmented(u, config.rom_mantissa_bits, out=out)
        if not pole.any():
            return address, None
    elif scheme == ("ny", "uniform"):
        shift = frac - config.rom_index_bits
        if config.index_rounding == "nearest" and shift > 0:
            address = np.add(key, 1 << (shift - 1), out=out)
            np.right_shift(address, shift, out=address)
        else:
            address = np.right_shift(key, shift, out=out)
        if address.size == 0 or address.max() < entries:
            return address, None
        pole = address >= entries
    elif scheme == ("ny", "segmented"):
        # u = the ones' complement of the F-bit |Ny| code, 1 - ulp - |Ny|: 0 next to the pole.
        u = ((1 << frac) - 1) - key
        pole = u < 0
        u[pole] = 0
        address = _segmented(u, config.rom_mantissa_bits, out=out)
        if not pole.any():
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
    if config.r_from == "ny":
        keys = np.arange(0, 1 << config.in_format.frac_bits, dtype=np.int64)
        address, pole = rom_address(keys, config)
    else:
        keys = np.arange(1, _largest_hk(config) + 1, dtype=np.int64)    # every hk but 0
        address, pole = rom_address(keys << config.in_format.frac_bits, config)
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
    q = config.in_format.ulp
    if config.r_from == "ny":
        return lo * q, hi * q
    return lo * q, (hi + 1) * q


def rom_ny_cells(config):
    """The |Ny| codes of the unit normals each ROM entry serves.

    Returns
    -------
    lo, hi : (rom_entries,) int64 |Ny| codes
    used : (rom_entries,) bool, False for entries no unit normal outside the pole reaches
    """
    lo, hi, used = rom_cells(config)
    if config.r_from == "ny":
        return lo, hi, used
    k_lo, k_hi = cell_key_range(config)
    scale = 1 << config.in_format.frac_bits
    # |Ny| = sqrt(1 - h) for a unit N: the cell's largest h gives its smallest |Ny| (a narrow
    # cell can lie within one |Ny| code: the range is widened to whole codes).
    ny_lo = np.floor(np.sqrt(np.clip(1.0 - k_hi, 0.0, 1.0)) * scale).astype(np.int64)
    ny_hi = np.ceil(np.sqrt(np.clip(1.0 - k_lo, 0.0, 1.0)) * scale).astype(np.int64)
    used = used & (k_lo < 1.0)
    return np.where(used, ny_lo, -1), np.where(used, np.minimum(ny_hi, scale - 1), -1), used


def rom_real_values(config):
    """What each entry should hold before rounding to ``rom_format`` (0 where unused)."""
    lo, hi, used = rom_cells(config)
    k_lo, k_hi = cell_key_range(config)
    if config.rom_value == "grid":
        if rom_scheme(config) == ("ny", "uniform"):
            grid = np.arange(config.rom_entries) / config.rom_entries
        else:
            grid = k_lo
        values = r_of_key(np.where(used, grid, 0.5), config)
    else:
        # The value v with the least worst relative error |v/R - 1| over R between the
        # cell's two ends (R is monotonic in the key): the harmonic mean of the two ends.
        k_lo, k_hi = np.where(used, k_lo, 0.5), np.where(used, k_hi, 0.5)
        values = 2.0 / (1.0 / r_of_key(k_lo, config) + 1.0 / r_of_key(k_hi, config))
    return np.where(used, values, 0.0)


def rom_codes(config):
    """The ROM contents: (rom_entries,) int64 codes of ``config.rom_format``, rounded as
    ``config.rom_rounding`` says (not saturated: the configuration checks that they fit); for
    ``r_from = "rsqrt"`` the table's words, C0 and D packed (:func:`models.rsqrt.rsqrt_words`)."""
    if config.r_from == "rsqrt":
        from .rsqrt import rsqrt_words
        return rsqrt_words(config)[0]
    values = rom_real_values(config) * (1 << config.rom_format.frac_bits)
    if config.rom_rounding == "nearest":
        values += 0.5
    return np.floor(values).astype(np.int64)


def pole_address(config):
    """The entry the ``clamp`` pole policy reads: the cell nearest the pole (the last entry of
    a uniform |Ny| index; address 0, u = 0, of a segmented one; hk = 1 for the h key)."""
    return {("ny", "uniform"): config.rom_entries - 1, ("ny", "segmented"): 0,
            ("nxz", "segmented"): 1}[rom_scheme(config)]


def pack_words(low, high, low_format, low_name, high_name):
    """Two tables as one word per cell: ``low`` (codes of ``low_format``) in the low bits,
    the non-negative ``high`` above them, as wide as its largest value needs.

    Returns
    -------
    words : (entries,) int64
    width : int, bits of a word
    layout : str, what the bits hold
    """
    width = low_format.width
    high_width = max(int(high.max()).bit_length(), 1)
    return (low | (high << width), width + high_width,
            f"{low_name} ({low_format}) in bits 0-{width - 1}, {high_name} in bits "
            f"{width}-{width + high_width - 1}")
