"""Normal codes at a given h = Nx^2 + Nz^2: the cell ends of the tables on h (the ``nxz``
family's ROM, the ``rsqrt`` family's table on m = h 4^k)."""

import numpy as np

__all__ = ["normals_at_h"]


def normals_at_h(target, one, rng):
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
