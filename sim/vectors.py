"""Input streams for the simulation: random unit vectors, every ROM cell at both ends, every
Ny code."""

import numpy as np

from tangent_unit.models.reference import normalize, random_unit_pairs, unit_normal
from tangent_unit.models.rom import cell_key_range, rom_ny_cells

__all__ = ["random_vectors", "rom_cell_vectors", "ny_sweep_vectors"]


def _check_count(count):
    if not isinstance(count, int) or isinstance(count, bool) or count < 0:
        raise ValueError(f"`count` must be an int >= 0, not {count!r}")


def random_vectors(count, config, *, seed=0):
    """Random unit A and N, uniform on the sphere, encoded to ``config.in_format``.

    Returns
    -------
    a, n : (count, 3) int64 codes
    floats : (count, 6) float64, the unit vectors before encoding
    """
    _check_count(count)
    floats = np.concatenate(random_unit_pairs(count, seed=seed), axis=1)
    codes, _ = config.in_format.encode(floats)
    return codes[:, :3], codes[:, 3:], floats


def rom_cell_vectors(config, *, seed=0):
    """Two vectors per ROM cell that unit normals reach: one with the key at the cell's
    smallest code, one at its largest; the sign of Ny, the azimuth and a unit A random.

    For a |Ny| key, Nx, Nz are the unit normal's rounded to codes and Ny its exact code.
    For the key h = Nx^2 + Nz^2, Nx is truncated from the azimuth, Nz is the code that puts h
    nearest the cell's end inside the cell, and Ny the code that makes N nearest unit length.

    Returns
    -------
    a, n : (2 * cells, 3) int64 codes
    address : (2 * cells,) int64, the ROM entry each vector reads
    """
    if config.r_from == "rsqrt":
        return _rsqrt_cell_vectors(config, seed=seed)
    lo, hi, used = rom_ny_cells(config)
    rng = np.random.default_rng(seed)
    fmt = config.in_format
    if config.r_from == "ny":
        mag = np.stack([lo[used], hi[used]], axis=1).reshape(-1)
        count = len(mag)
        ny_code = mag * rng.choice(np.array([-1, 1]), count)
        n, _ = fmt.encode(unit_normal(fmt.decode(ny_code), rng.uniform(-np.pi, np.pi, count)))
        n[:, 1] = ny_code
    else:
        one = 1 << fmt.frac_bits
        k_lo, k_hi = cell_key_range(config)
        # The cell's h-hat codes (2F fraction bits) run from k_lo to just below k_hi.
        ends = np.stack([k_lo[used] * one * one, k_hi[used] * one * one - 1], axis=1)
        n = _normals_at_h(ends.reshape(-1), one, rng)
        count = len(n)
    a, _ = fmt.encode(normalize(rng.normal(size=(count, 3))))
    # The entry each vector is built to read (the tests check the ROM index agrees).
    return a, n, np.repeat(np.flatnonzero(used), 2)


def _rsqrt_cell_vectors(config, *, seed=0):
    """:func:`rom_cell_vectors` for ``r_from = "rsqrt"``: the table is on m = h 4^k, so each
    cell is reached at its smallest and largest m through a normalization count k drawn
    from 1 .. 3 (h = m 4^-k down to 1/64, where the squares of Nz are still closer together
    than a cell is wide); Nx, Nz as for the h
    key, Ny the code that makes N nearest unit length."""
    from tangent_unit.models.rsqrt import rsqrt_layout
    rng = np.random.default_rng(seed)
    fmt = config.in_format
    one = 1 << fmt.frac_bits
    a_bits, _, low = rsqrt_layout(config)
    cells = np.arange(low, config.rom_entries)
    shift = 2 * fmt.frac_bits - a_bits
    k = np.repeat(rng.integers(1, 4, len(cells)), 2)
    ends = np.stack([cells << shift, ((cells + 1) << shift) - 1], axis=1).reshape(-1)
    n = _normals_at_h((ends >> (2 * k)).astype(np.float64), one, rng)
    a, _ = fmt.encode(normalize(rng.normal(size=(len(n), 3))))
    return a, n, np.repeat(cells, 2)


def _normals_at_h(target, one, rng):
    """Normal codes whose h = Nx^2 + Nz^2 (``one`` the code of 1.0, so h has twice its
    fraction bits) sits at each ``target``, taken in pairs (a cell's low end, then its high
    end): a random azimuth, Nx truncated, then for a low end the smallest Nz with h at or
    above the target and for a high end the largest with h at or below it (squares of Nz
    are closer together than a cell is wide); Ny the code that makes N nearest unit length,
    with a random sign."""
    count = len(target)
    beta = rng.uniform(-np.pi, np.pi, count)
    nx = np.trunc(np.sqrt(target) * np.sin(beta))
    rest = target - nx * nx
    low_end = np.arange(count) % 2 == 0
    nz = np.where(low_end, np.ceil(np.sqrt(rest)), np.floor(np.sqrt(rest)))
    nz *= np.where(np.cos(beta) < 0, -1, 1)
    ny = np.round(np.sqrt(np.maximum(one * one - target, 0.0)))
    ny *= rng.choice(np.array([-1, 1]), count)
    return np.stack([nx, ny, nz], axis=1).astype(np.int64)


def ny_sweep_vectors(config, *, seed=0):
    """One vector for every code of Ny in ``config.in_format`` (both signs, the pole and the
    codes beyond 1.0 included), with a random unit A and a random azimuth.

    Nx, Nz are ``cos(a) (sin b, cos b)`` rounded to codes, with ``cos(a) = sqrt(1 - Ny^2)``
    (0 at and beyond the pole).

    Returns
    -------
    a, n : (2**width, 3) int64 codes, Ny ascending from the format's smallest code
    """
    fmt = config.in_format
    rng = np.random.default_rng(seed)
    ny_code = np.arange(fmt.min_code, fmt.max_code + 1, dtype=np.int64)
    count = len(ny_code)
    ny = np.clip(fmt.decode(ny_code), -1.0, 1.0)
    n, _ = fmt.encode(unit_normal(ny, rng.uniform(-np.pi, np.pi, count)))
    n[:, 1] = ny_code
    a, _ = fmt.encode(normalize(rng.normal(size=(count, 3))))
    return a, n
