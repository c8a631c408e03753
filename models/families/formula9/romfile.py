"""Formula (9)'s ROM metadata (:func:`models.romfile.rom_metadata` of the ``ny`` and ``nxz``
families): what the table is and how far its stored values are from the exact R over the
|Ny| codes each entry serves."""

import numpy as np

from tangent_unit.models.tables import METADATA_BANDS
from .key import key_of
from .rom import cell_key_range, r_of_key, rom_cells, rom_codes, rom_ny_cells, rom_real_values

__all__ = ["rom_metadata", "rom_header"]


def rom_header(config):
    """The header line of a MIF or COE file of the table."""
    return (f"R = 1/sqrt(1 - Ny^2) for configuration {config.name!r}: "
            f"{config.rom_entries} entries, {key_of(config).index_scheme(config)}, "
            f"values {config.rom_format}")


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


def rom_metadata(config):
    """:func:`models.romfile.rom_metadata` of a formula (9) table."""
    key_kind = key_of(config)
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
        if key_kind.is_ny:
            # A cell that reaches past ny_max still serves the codes below it: bound it there.
            inside = used & (lo <= limit)
            top = np.minimum(hi, limit)
            stored_in = stored[inside]
            band = np.maximum(np.abs(stored_in / r_of_key(lo[inside] * scale, config) - 1.0),
                              np.abs(stored_in / r_of_key(top[inside] * scale, config) - 1.0))
        else:
            band = worst[ny_used & (lo <= limit)]
        bands.append({"ny_max": ny_max, "value": float(band.max()) if band.size else 0.0})
    ny = key_kind.ny_of_key(key)
    return {
        "entries": config.rom_entries,
        "used_entries": int(np.count_nonzero(used)),
        "address_bits": config.rom_index_bits,
        "index_scheme": {"rom_index": config.rom_index, "description": key_kind.index_scheme(config)},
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
