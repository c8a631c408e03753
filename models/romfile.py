"""The ROM's contents files for FPGA tools, and the numbers that describe the table.

:func:`rom_contents` writes the codes of :func:`models.rom.rom_codes` as a Verilog
``$readmemh`` file (``"hex"``), an Intel Memory Initialization File (``"mif"``) or a Xilinx
coefficient file (``"coe"``). :func:`rom_metadata` says what the table is and how far its
stored values are from the exact R over the |Ny| codes each entry serves.
"""

import numpy as np

from .rom import cell_key_range, r_of_key, rom_cells, rom_codes, rom_ny_cells, rom_real_values

__all__ = ["ROM_FORMATS", "METADATA_BANDS", "rom_contents", "rom_metadata", "index_scheme"]

#: Contents-file formats: Verilog ``$readmemh``, Intel MIF, Xilinx COE.
ROM_FORMATS = ("hex", "mif", "coe")
#: The |Ny| bands over which :func:`rom_metadata` also gives the worst relative error.
METADATA_BANDS = (0.5, 0.9, 0.99, 0.999)


def _width(config):
    """Bits of a word: ``rom_format``'s, or the rsqrt table's packed C0 and D."""
    if config.r_from == "rsqrt":
        from .rsqrt import rsqrt_words
        return rsqrt_words(config)[1]
    return config.rom_format.width


def _digits(config):
    return -(-_width(config) // 4)


def _words(config):
    digits = _digits(config)
    return [format(int(code), f"0{digits}x") for code in rom_codes(config)]


def rom_contents(config, fmt="hex"):
    """The ROM of ``config`` as the text of a contents file.

    Parameters
    ----------
    config : Config
    fmt : {"hex", "mif", "coe"}
        ``"hex"``: one word per line (line k is entry k), lowercase hex zero-padded to
        ``ceil(width / 4)`` digits, nothing else, for Verilog ``$readmemh``.
        ``"mif"``: Intel Memory Initialization File. ``"coe"``: Xilinx coefficient file.

    Returns
    -------
    str
        The file's text, ending in a newline.

    >>> from models.config import preset
    >>> rom_contents(preset("paper")).splitlines()[:2]
    ['0800', '0800']
    """
    if fmt not in ROM_FORMATS:
        raise ValueError(f"`fmt` must be one of {', '.join(map(repr, ROM_FORMATS))}, "
                         f"not {fmt!r}")
    words = _words(config)
    if fmt == "hex":
        return "\n".join(words) + "\n"
    header = (f"R = 1/sqrt(1 - Ny^2) for configuration {config.name!r}: "
              f"{config.rom_entries} entries, {index_scheme(config)}, values {config.rom_format}")
    if config.r_from == "rsqrt":
        from .rsqrt import rsqrt_words
        header = (f"c = 1 - 1/sqrt(m) for configuration {config.name!r}: "
                  f"{config.rom_entries} entries, {index_scheme(config)}, "
                  f"{rsqrt_words(config)[2]}")
    if fmt == "mif":
        lines = [f"-- {header}",
                 f"WIDTH={_width(config)};",
                 f"DEPTH={config.rom_entries};",
                 "ADDRESS_RADIX=UNS;",
                 "DATA_RADIX=HEX;",
                 "CONTENT BEGIN"]
        lines += [f"    {address} : {word};" for address, word in enumerate(words)]
        lines.append("END;")
        return "\n".join(lines) + "\n"
    lines = [f"; {header}",
             "memory_initialization_radix=16;",
             "memory_initialization_vector="]
    lines += [word + ("," if k + 1 < len(words) else ";") for k, word in enumerate(words)]
    return "\n".join(lines) + "\n"


def index_scheme(config):
    """One line saying how |Ny| picks the ROM address."""
    frac = config.in_format.frac_bits
    if config.r_from == "rsqrt":
        from .rsqrt import rsqrt_layout
        a, w, low = rsqrt_layout(config)
        return (f"uniform on m = h 4^k in [1, 4) (h = Nx^2 + Nz^2 normalized by an even "
                f"shift): address = m to {a} fraction bits (from {low}), the next {w} bits "
                f"interpolate; h = 0 is the pole")
    if config.r_from == "nxz":
        mbits = config.rom_mantissa_bits
        return (f"segmented on h = Nx^2 + Nz^2: on hk = h >> {frac} (h to {frac} fraction "
                f"bits), address = hk below 2^{mbits}, else (leading-one position of hk - "
                f"{mbits - 1}) then the {mbits} bits below the leading one; hk = 0 is the pole")
    if config.rom_index == "uniform":
        shift = frac - config.rom_index_bits
        how = "rounded to nearest" if config.index_rounding == "nearest" else "truncated"
        return (f"uniform: address = |Ny| {how} to {config.rom_index_bits} fraction bits "
                f"(the {config.in_format} code >> {shift})")
    mbits = config.rom_mantissa_bits
    return (f"segmented: on u = 1 - 2^-{frac} - |Ny| (the ones' complement of the code), "
            f"address = u below 2^{mbits}, else (leading-one position of u - {mbits - 1}) "
            f"then the {mbits} bits below the leading one")


def _cell_errors(config):
    """Per entry: worst |rom/R - 1| over the key values the entry serves, and the key."""
    lo, hi, used = rom_cells(config)
    k_lo, k_hi = cell_key_range(config)
    k_lo, k_hi = np.where(used, k_lo, 0.5), np.where(used, k_hi, 0.5)
    stored = rom_codes(config) * config.rom_format.ulp
    # R is monotonic in the key, so stored/R is monotonic over a cell: its worst is at an end.
    err_lo = np.abs(stored / r_of_key(k_lo, config) - 1.0)
    err_hi = np.abs(stored / r_of_key(k_hi, config) - 1.0)
    worst = np.where(used, np.maximum(err_lo, err_hi), 0.0)
    where = np.where(err_hi >= err_lo, k_hi, k_lo)
    return worst, where, used


def _ny_of_key(key, config):
    """|Ny| of a unit normal whose ROM key is ``key``."""
    return key if config.r_from == "ny" else float(np.sqrt(max(0.0, 1.0 - key)))


def rom_metadata(config):
    """What the ROM of ``config`` is, as a JSON-able dict.

    Returns
    -------
    dict
        ``entries``, ``used_entries``, ``address_bits``, ``index_scheme`` (``rom_index`` and a
        sentence), ``value_format``, ``word_bits``, ``rom_value``; ``worst_relative_error``:
        the largest ``|rom[k] / R(key) - 1|`` over every key the entry serves below the pole
        (|Ny| codes, or h = Nx^2 + Nz^2 for ``r_from="nxz"``), with the entry, the ``key``,
        and the |Ny| (and its code) of a unit normal with that key; ``worst_rounding_error``: the
        quantization-only part, the largest ``|rounded / real - 1|`` of a stored value
        against the value before rounding; ``worst_relative_error_by_band``: the same worst
        over the codes with |Ny| <= ``ny_max`` for each of :data:`METADATA_BANDS`; ``config``.
    """
    if config.r_from == "rsqrt":
        return _rsqrt_metadata(config)
    worst, where, used = _cell_errors(config)
    k = int(np.argmax(worst))
    key = float(where[k])
    scale = 2.0 ** -config.in_format.frac_bits
    stored = rom_codes(config) * config.rom_format.ulp
    real = rom_real_values(config)
    with np.errstate(divide="ignore", invalid="ignore"):
        rounding = np.where(used, np.abs(stored / real - 1.0), 0.0)
    j = int(np.argmax(rounding))
    lo, hi, ny_used = rom_ny_cells(config)
    bands = []
    for ny_max in METADATA_BANDS:
        limit = int(np.floor(ny_max / scale))
        if config.r_from == "ny":
            # A cell that reaches past ny_max still serves the codes below it: bound it there.
            inside = used & (lo <= limit)
            top = np.minimum(hi, limit)
            stored_in = stored[inside]
            band = np.maximum(np.abs(stored_in / r_of_key(lo[inside] * scale, config) - 1.0),
                              np.abs(stored_in / r_of_key(top[inside] * scale, config) - 1.0))
        else:
            band = worst[ny_used & (lo <= limit)]
        bands.append({"ny_max": ny_max, "value": float(band.max()) if band.size else 0.0})
    ny = _ny_of_key(key, config)
    return {
        "entries": config.rom_entries,
        "used_entries": int(np.count_nonzero(used)),
        "address_bits": config.rom_index_bits,
        "index_scheme": {"rom_index": config.rom_index, "description": index_scheme(config)},
        "value_format": str(config.rom_format),
        "word_bits": config.rom_format.width,
        "rom_value": config.rom_value,
        "worst_relative_error": {
            "value": float(worst[k]),
            "entry": k,
            "key": key,
            "ny_code": int(round(ny / scale)),
            "ny": ny,
            "stored": float(stored[k]),
            "exact": float(r_of_key(key, config)),
            "cell_ny_codes": [int(lo[k]), int(hi[k])],
        },
        "worst_rounding_error": {
            "value": float(rounding[j]),
            "entry": j,
            "stored": float(stored[j]),
            "real": float(real[j]),
        },
        "worst_relative_error_by_band": bands,
        "config": config.to_dict(),
    }


def _rsqrt_metadata(config):
    """:func:`rom_metadata` of the rsqrt table (``r_from = "rsqrt"``): R = 1 - c against
    1/sqrt(m) over every cell and fraction code (the index does not depend on |Ny|: every
    band reads every cell); ``ny`` is that of a unit normal whose h is the worst m."""
    from .rsqrt import c_of_cells, rsqrt_layout, rsqrt_tables, rsqrt_words
    a, w, low = rsqrt_layout(config)
    ulp = config.rom_format.ulp
    c = c_of_cells(config)[low:] * ulp
    step = 2.0 ** -(a + w)
    k = np.arange(low, config.rom_entries, dtype=np.float64)
    m0 = k[:, None] * 2.0 ** -a + np.arange(1 << w)[None, :] * step
    relative = np.maximum(abs((1 - c) * np.sqrt(m0) - 1), abs((1 - c) * np.sqrt(m0 + step) - 1))
    cell, frac = np.unravel_index(int(np.argmax(relative)), relative.shape)
    worst = float(relative[cell, frac])
    key = float(m0[cell, frac])
    # A unit normal with h = m / 4 (k = 1) in the worst cell: |Ny| = sqrt(1 - m / 4).
    ny = float(np.sqrt(max(0.0, 1.0 - key / 4)))
    c0, _ = rsqrt_tables(config)
    real = 1 - 1 / np.sqrt(k * 2.0 ** -a)
    rounding = abs(c0[low:] * ulp - (real - 0.0))
    j = int(np.argmax(rounding))
    return {
        "entries": config.rom_entries,
        "used_entries": config.rom_entries - low,
        "address_bits": config.rom_index_bits,
        "index_scheme": {"rom_index": config.rom_index, "description": index_scheme(config)},
        "value_format": str(config.rom_format),
        "word_bits": rsqrt_words(config)[1],
        "rom_value": config.rom_value,
        "worst_relative_error": {
            "value": worst, "entry": int(low + cell), "key": key,
            "ny_code": int(round(ny * (1 << config.in_format.frac_bits))), "ny": ny,
            "stored": float(1 - c[cell, frac]), "exact": float(1 / np.sqrt(key)),
            "cell_ny_codes": None,
        },
        # C0 at the cell's first m against 1 - 1/sqrt of it (C0 is centred, not rounded).
        "worst_rounding_error": {
            "value": float(rounding[j]), "entry": int(low + j),
            "stored": float(c0[low + j] * ulp), "real": float(real[j]),
        },
        "worst_relative_error_by_band": [{"ny_max": b, "value": worst} for b in METADATA_BANDS],
        "config": config.to_dict(),
    }
