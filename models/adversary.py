"""Measured errors of the bit-exact model: an adversarial set built per ROM cell, a local
search around its worst vectors, and random unit vectors.

The adversarial set puts the true |Ny| at both ends of every ROM cell (half an input code
beyond the cell's first and last code, where R(Ny) is farthest from the stored value), with
both signs of Ny, azimuths near the diagonals (|Nx| = |Nz|, where the frame's L1 norms
peak) and A along +-T or +-B of the implicit frame (the direction whose output the ROM
error multiplies, |x| or |y| = 1), each slightly turned so that the input rounding falls in
many directions. The local search then turns the worst vectors of each band further and
keeps what grows the error.
"""

from dataclasses import dataclass

import numpy as np

from .fixed_model import transform_codes
from .flags import Flag
from .reference import closed_form, implicit_frame, normalize, unit_normal
from .families.formula9.rom import rom_ny_cells

__all__ = ["Measured", "errors_of", "adversarial_inputs", "measure_bands", "local_search"]


@dataclass(frozen=True)
class Measured:
    """Worst errors of a vector set per band.

    Attributes
    ----------
    worst : (bands,) float64, largest absolute error of an output component in each band
    where : (bands,) int64, index of the vector that reaches it (-1 for an empty band)
    count : (bands,) int64, vectors in each band
    pole : int, vectors whose quantized |Ny| is in the pole (outside every band)
    """

    worst: np.ndarray
    where: np.ndarray
    count: np.ndarray
    pole: int


def errors_of(a, n, config):
    """Per vector: the largest absolute output error against the float reference, and the
    model's flags.

    Parameters
    ----------
    a, n : (m, 3) float64 unit vectors (rounded to ``config.in_format`` here)

    Returns
    -------
    error : (m,) float64
    flags : (m,) int64
    """
    fmt = config.in_format
    result = transform_codes(fmt.encode(a)[0], fmt.encode(n)[0], config)
    out = config.out_format.decode(result.codes)
    error = np.abs(out - closed_form(a, n, axis=config.axis)).max(axis=1)
    return error, result.flags


def _candidates(ny, per_point, rng):
    """``per_point`` adversarial (a, n) pairs at each true Ny of ``ny`` (both signs)."""
    q = len(ny)
    ny = np.repeat(ny, per_point) * rng.choice([-1.0, 1.0], size=q * per_point)
    count = len(ny)
    beta = (np.pi / 4 + np.pi / 2 * rng.integers(0, 4, size=count)
            + rng.uniform(-0.05, 0.05, size=count))
    n = unit_normal(ny, beta)
    t, b = implicit_frame(n)
    target = np.where((rng.integers(0, 2, size=count) == 0)[:, None], t, b)
    target *= rng.choice([-1.0, 1.0], size=count)[:, None]
    return target, n


def _turn(a, n, scale, rng):
    """Turn a and n by about ``scale`` (radians), keeping n's Ny (its place in the cell)."""
    count = len(a)
    a = normalize(a + rng.normal(size=(count, 3)) * rng.uniform(0, scale, size=(count, 1)))
    beta = np.arctan2(n[:, 0], n[:, 2]) + rng.normal(size=count) * scale
    return a, unit_normal(n[:, 1], beta)


def adversarial_inputs(config, bands, *, per_point=64, seed=0):
    """The per-cell adversarial set for the bands |Ny| <= each of ``bands``: the ends of
    every cell they reach, and each band's own edge.

    Returns
    -------
    a, n : (m, 3) float64 unit vectors
    """
    q = config.in_format.ulp
    lo, hi, used = rom_ny_cells(config)
    lo, hi = lo[used] * q, hi[used] * q
    # Half a code beyond each end: the rounding to nearest still lands in the cell (exact
    # halves round up, so the low end is exact and the high end stays a hair below).
    ends = np.concatenate([np.maximum(lo - q / 2, 0.0), hi + q / 2 * (1 - 2.0 ** -20)])
    ends = np.unique(np.concatenate([ends[ends <= max(bands)], np.asarray(bands, float)]))
    rng = np.random.default_rng(seed)
    a, n = _candidates(ends, per_point, rng)
    a, n = _turn(a, n, 3 * q, rng)
    return a, n


def measure_bands(error, flags, ny, bands):
    """Worst error per band of a measured set (vectors in the pole are in no band)."""
    pole = (flags & int(Flag.POLE)) != 0
    worst = np.zeros(len(bands))
    where = np.full(len(bands), -1, dtype=np.int64)
    count = np.zeros(len(bands), dtype=np.int64)
    mag = np.abs(ny)
    for k, ny_max in enumerate(bands):
        inside = np.flatnonzero((mag <= ny_max) & ~pole)
        count[k] = len(inside)
        if len(inside):
            j = inside[np.argmax(error[inside])]
            worst[k], where[k] = error[j], j
    return Measured(worst=worst, where=where, count=count, pole=int(pole.sum()))


def local_search(a, n, config, ny_max, *, rounds=24, tries=64, seed=0):
    """Turn the vectors (a, n) about their place and keep the worst; returns the worst error
    found with |Ny| <= ny_max outside the pole, and its (a, n)."""
    rng = np.random.default_rng(seed)
    q = config.in_format.ulp
    best_a, best_n = a.copy(), n.copy()
    best, _ = errors_of(best_a, best_n, config)
    for step in range(rounds):
        scale = q * (4.0 if step % 2 == 0 else 1.0)
        ta, tn = _turn(np.repeat(best_a, tries, axis=0), np.repeat(best_n, tries, axis=0),
                       scale, rng)
        error, flags = errors_of(ta, tn, config)
        error[((flags & int(Flag.POLE)) != 0) | (np.abs(tn[:, 1]) > ny_max)] = -1.0
        error = error.reshape(len(best_a), tries)
        pick = error.argmax(axis=1)
        gain = error[np.arange(len(best_a)), pick] > best
        rows = np.flatnonzero(gain) * tries + pick[gain]
        best_a[gain], best_n[gain] = ta[rows], tn[rows]
        best[gain] = error[gain, pick[gain]]
    k = int(np.argmax(best))
    return float(best[k]), best_a[k], best_n[k]
