"""The rsqrt table's contents-file header, its index scheme and its metadata
(:func:`models.romfile.rom_metadata` for ``r_from = "rsqrt"``)."""

import numpy as np

from tangent_unit.models.tables import METADATA_BANDS
from .datapath import c_of_cells, rsqrt_layout, rsqrt_tables, rsqrt_words

__all__ = ["index_scheme", "rom_header", "rsqrt_metadata"]


def index_scheme(config):
    """One line saying how h picks the table's address."""
    a, w, low = rsqrt_layout(config)
    return (f"uniform on m = h 4^k in [1, 4) (h = Nx^2 + Nz^2 normalized by an even "
            f"shift): address = m to {a} fraction bits (from {low}), the next {w} bits "
            f"interpolate; h = 0 is the pole")


def rom_header(config):
    """The header line of a MIF or COE file of the table."""
    return (f"c = 1 - 1/sqrt(m) for configuration {config.name!r}: "
            f"{config.rom_entries} entries, {index_scheme(config)}, "
            f"{rsqrt_words(config)[2]}")


def rsqrt_metadata(config):
    """:func:`rom_metadata` of the rsqrt table (``r_from = "rsqrt"``): R = 1 - c against
    1/sqrt(m) over every cell and fraction code (the index does not depend on |Ny|: every
    band reads every cell); ``ny`` is that of a unit normal whose h is the worst m."""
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
