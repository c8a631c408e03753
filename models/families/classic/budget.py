"""The classic baseline's measured error per |Ny| band, beside its bound (:mod:`.bound`)."""

import numpy as np

from tangent_unit.models.adversary import measure_bands
from tangent_unit.models.reference import normalize, random_unit_pairs
from .bound import BENCH_BANDS, classic_bound
from .model import classic_errors_of, frames_about
from .stress import contract_cases

__all__ = ["classic_band_errors", "classic_budget_table"]


def _frame_ny(n):
    """|Ny| of the direction of the normal row (the band of a stress case's vector)."""
    return np.abs(normalize(n)[:, 1])


def classic_band_errors(config, count, bands=BENCH_BANDS, *, seed=0):
    """The model's worst error per |Ny| band on ``count`` seeded vectors: the presets' random
    unit pairs A, N0 (:func:`models.reference.random_unit_pairs`, ``seed``) with the frame
    interpolated about N0 (:func:`~models.families.classic.model.frames_about`); the band is N0's
    |Ny|, the presets' band.

    Returns
    -------
    models.adversary.Measured (its ``pole`` counts nothing: the baseline has no pole)
    """
    a, n0 = random_unit_pairs(count, seed=seed)
    error, flags = classic_errors_of(*frames_about(a, n0, seed=seed), config)
    return measure_bands(error, flags, n0[:, 1], bands)


def classic_budget_table(config, bands=BENCH_BANDS, *, random=1_000_000, seed=0):
    """The bound beside the measured worst error per band, in the shape of
    :func:`models.budget.budget_table`'s rows where they mean the same.

    Returns
    -------
    rows : list of dict: ``ny_max``, ``bound``, ``terms``, ``measured`` (the larger of
        ``measured_random`` and ``measured_cells``, the stress cases that keep the
        contract), ``ratio``, ``bound_ulps``, ``measured_ulps``, ``vectors_random``,
        ``vectors_cells``
    """
    b = classic_bound(config)
    rand = classic_band_errors(config, random, bands, seed=seed)
    cases = contract_cases(config, seed=seed)
    a, t, bb, n = (np.concatenate([c.floats[k] for c in cases]) for k in range(4))
    error, flags = classic_errors_of(a, t, bb, n, config)
    cells = measure_bands(error, flags, _frame_ny(n), bands)
    ulp = config.out_format.ulp
    rows = []
    for k, ny_max in enumerate(bands):
        measured = float(max(rand.worst[k], cells.worst[k]))
        rows.append({"ny_max": float(ny_max), "bound": b.bound, "terms": dict(b.terms),
                     "measured": measured, "measured_random": float(rand.worst[k]),
                     "measured_cells": float(cells.worst[k]), "ratio": measured / b.bound,
                     "bound_ulps": b.bound / ulp, "measured_ulps": measured / ulp,
                     "vectors_random": int(rand.count[k]), "vectors_cells": int(cells.count[k])})
    return rows
