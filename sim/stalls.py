"""Stall patterns for a stream's valid or ready: independent per cycle, or bursty.

A bursty pattern is a two-state Markov chain (go / stall) whose stall runs have a mean length
of ``mean_stall`` cycles and whose long-run stall fraction is ``p``: long back-pressure
episodes, as a consumer that is busy for tens of cycles produces, which independent draws
almost never do.
"""

import numpy as np

__all__ = ["stall_pattern"]


def stall_pattern(count, p, rng, *, mean_stall=None):
    """``count`` cycles of stall decisions.

    Parameters
    ----------
    count : int
    p : float in [0, 1), the long-run fraction of stalled cycles
    rng : numpy.random.Generator
    mean_stall : float >= 1, the mean length of a stall run (a bursty pattern), or None for
        independent draws

    Returns
    -------
    stalled : (count,) bool
    """
    if mean_stall is None or p == 0:
        return rng.random(count) < p
    if not mean_stall >= 1:
        raise ValueError(f"`mean_stall` must be a number of cycles >= 1, not {mean_stall!r}")
    # Geometric run lengths: stall runs of mean mean_stall, go runs of mean
    # mean_stall * (1 - p) / p, alternating, from a random phase.
    mean_go = mean_stall * (1 - p) / p
    pairs = int(count / (mean_stall + mean_go)) + 16
    stall = rng.geometric(1 / mean_stall, pairs)
    go = rng.geometric(min(1.0, 1 / mean_go), pairs)
    while int(stall.sum() + go.sum()) < count:
        stall = np.concatenate([stall, rng.geometric(1 / mean_stall, pairs)])
        go = np.concatenate([go, rng.geometric(min(1.0, 1 / mean_go), pairs)])
    runs = np.stack([go, stall], axis=1).reshape(-1)
    values = np.tile([False, True], len(runs) // 2)
    if rng.random() < p:
        runs, values = runs[1:], values[1:]
    return np.repeat(values, runs)[:count]
