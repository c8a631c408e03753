"""The rsqrt table's cell vectors: the table is on m = h 4^k, so each cell is reached at its
smallest and largest m through a normalization count k drawn from 1 .. 3 (h = m 4^-k down
to 1/64, where the squares of Nz are still closer together than a cell is wide); Nx, Nz as
for the h key, Ny the code that makes N nearest unit length."""

import numpy as np

from tangent_unit.models.reference import normalize
from tangent_unit.models.families._normals import normals_at_h
from .datapath import rsqrt_layout

__all__ = ["cell_vectors"]


def cell_vectors(config, *, seed=0):
    """``(a, n, address)``: (2 cells, 3) int64 codes and the table entry each vector reads."""
    rng = np.random.default_rng(seed)
    fmt = config.in_format
    one = 1 << fmt.frac_bits
    a_bits, _, low = rsqrt_layout(config)
    cells = np.arange(low, config.rom_entries)
    shift = 2 * fmt.frac_bits - a_bits
    k = np.repeat(rng.integers(1, 4, len(cells)), 2)
    ends = np.stack([cells << shift, ((cells + 1) << shift) - 1], axis=1).reshape(-1)
    n = normals_at_h((ends >> (2 * k)).astype(np.float64), one, rng)
    a, _ = fmt.encode(normalize(rng.normal(size=(len(n), 3))))
    return a, n, np.repeat(cells, 2)
