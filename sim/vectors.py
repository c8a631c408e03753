"""Input streams for the simulation: random unit vectors, every ROM cell at both ends, every
Ny code."""

import numpy as np

from tangent_unit.models.families import family_of
from tangent_unit.models.reference import normalize, random_unit_pairs, unit_normal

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
    return family_of(config).cell_vectors(config, seed=seed)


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
