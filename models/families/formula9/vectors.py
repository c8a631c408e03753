"""Formula (9)'s cell vectors: two input vectors per ROM cell that unit normals reach, one
with the key at the cell's smallest code, one at its largest; the sign of Ny, the azimuth
and a unit A random (the key places N: :meth:`RomKey.cell_normals`)."""

import numpy as np

from tangent_unit.models.reference import normalize
from .key import key_of
from .rom import cell_key_range, rom_ny_cells

__all__ = ["cell_vectors"]


def cell_vectors(config, *, seed=0):
    """``(a, n, address)``: (2 cells, 3) int64 codes and the ROM entry each vector reads."""
    lo, hi, used = rom_ny_cells(config)
    rng = np.random.default_rng(seed)
    fmt = config.in_format
    n = key_of(config).cell_normals(config, lo, hi, used, *cell_key_range(config), rng)
    a, _ = fmt.encode(normalize(rng.normal(size=(len(n), 3))))
    # The entry each vector is built to read (the tests check the ROM index agrees).
    return a, n, np.repeat(np.flatnonzero(used), 2)
