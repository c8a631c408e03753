"""What every family's error budget shares: a band's bound with its terms, the error for a
band that cannot be bounded, the band check, the saturation check and one table row."""

from dataclasses import dataclass

import numpy as np

__all__ = ["Bound", "NoBound", "check_ny_max", "check_no_saturation", "band_row"]


class NoBound(ValueError):
    """The budget cannot bound this configuration in this band: a format could saturate.

    Callers that check against the budget where one exists (the stress report, the
    simulation's float check) catch this and say so; other ValueErrors are real mistakes.
    """


@dataclass(frozen=True)
class Bound:
    """The bound of one band.

    Attributes
    ----------
    bound : float, largest absolute error of an output component
    terms : dict of the family's terms (``DatapathFamily.terms``) to float, non-negative,
        summing to ``bound``
    component : ``"x"``, ``"y"`` or ``"z"``, the output the bound is reached on
    cell : int, the ROM address of the cell that reaches it
    """

    bound: float
    terms: dict
    component: str
    cell: int


def check_ny_max(ny_max):
    if (isinstance(ny_max, bool) or not isinstance(ny_max, (int, float, np.floating))
            or not 0.0 <= float(ny_max) < 1.0):
        raise ValueError(f"`ny_max` must be a number in [0, 1), not {ny_max!r}")
    return float(ny_max)


def check_no_saturation(config, bound, formats=("dot_format", "num_format", "out_format")):
    """Refuse (NoBound) a bound where one of ``formats`` (names of the configuration's) cannot
    hold 1 + ``bound``: the bound holds where nothing saturates, and every intermediate and
    output of a band vector is at most that in magnitude."""
    need = 1.0 + bound
    for name in formats:
        fmt = getattr(config, name)
        if fmt.max_code * fmt.ulp < need:
            raise NoBound(f"`{name}` {fmt} of configuration {config.name!r} cannot hold "
                          f"{need:.6g}; the error bound assumes nothing saturates")


def band_row(ny_max, bound, worst_cells, worst_random, ulp, count_cells, count_random, wa, wn):
    """One band's row of a budget table: the :class:`Bound` ``bound`` beside the worst error
    measured at the cells (and the stress vectors) and on random vectors, with the inputs
    ``wa``, ``wn`` that reached it (or None)."""
    measured = max(worst_cells, worst_random)
    return {
        "ny_max": ny_max, "bound": bound.bound, "measured": measured,
        "ratio": measured / bound.bound, "measured_cells": worst_cells,
        "measured_random": worst_random, "bound_ulps": bound.bound / ulp,
        "measured_ulps": measured / ulp, "component": bound.component, "cell": bound.cell,
        "terms": bound.terms, "vectors_cells": count_cells, "vectors_random": count_random,
        "worst_a": None if wa is None else [float(v) for v in wa],
        "worst_n": None if wn is None else [float(v) for v in wn],
    }
