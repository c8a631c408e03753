"""The classic baseline's own stress cases: extreme lengths, near-zero results, every cell of
the rsqrt table, the worst alignment of the input roundings, and inputs outside the table.

Each case says the contract its inputs keep (:class:`~models.families.classic.bound.Contract`), so
the report holds every output to the bound of its case; the cases outside the table must be
flagged :data:`~models.flags.Flag.SAT` instead.
"""

from dataclasses import dataclass
import math

import numpy as np

from tangent_unit.models.bounds import NoBound
from tangent_unit.models.flags import Flag
from tangent_unit.models.reference import normalize
from .bound import CONTRACT, Contract, classic_bound
from .config import L2_TOP
from .datapath import cell_edges
from .model import classic_errors_of, frame_inputs

__all__ = ["ClassicCase", "classic_cases", "contract_cases", "run_classic_stress",
           "format_classic_stress", "CASE_COUNT"]

#: Vectors per random case.
CASE_COUNT = 4096


@dataclass(frozen=True)
class ClassicCase:
    """One stress case.

    Attributes
    ----------
    name, what : str
    floats : tuple of four (m, 3) float64, a, t, b, n
    contract : Contract, the inputs' contract, or None: outside the table, must be flagged
    """

    name: str
    what: str
    floats: tuple
    contract: Contract = None


def _orthonormal(count, rng):
    """Random proper orthonormal frames: (count, 3, 3), rows T, B, N."""
    q, r = np.linalg.qr(rng.normal(size=(count, 3, 3)))
    q *= np.sign(np.diagonal(r, axis1=1, axis2=2))[:, None, :]
    q[np.linalg.det(q) < 0, :, 0] *= -1
    return q.transpose(0, 2, 1)


def _scaled(count, rng, lengths):
    """Unit A and orthonormal rows scaled to ``lengths`` (so |v| is that length)."""
    a = normalize(rng.normal(size=(count, 3)))
    frame = _orthonormal(count, rng) * np.asarray(lengths, dtype=np.float64)[:, None, None]
    return a, frame[:, 0], frame[:, 1], frame[:, 2]


def _cells(config, rng, contract):
    """|v|^2 at both ends of every cell of the rsqrt table that the contract reaches."""
    lo, hi = cell_edges(config)
    v2_lo, v2_hi = contract.length_min ** 2, contract.length_max ** 2
    ends = np.concatenate([lo, hi * (1 - 2.0 ** -40)])
    ends = ends[(ends >= v2_lo) & (ends <= v2_hi)]
    ends = np.repeat(ends, 4)
    return _scaled(len(ends), rng, np.sqrt(ends))


def _axes(count, rng):
    """A along a row (one output +-1, the others near 0: near-zero results), turned by a few
    input ulps."""
    a, t, b, n = _scaled(count, rng, np.ones(count))
    rows = np.stack([t, b, n], axis=1)
    pick = rows[np.arange(count), rng.integers(0, 3, count)]
    a = normalize(pick * rng.choice([-1.0, 1.0], count)[:, None]
                  + rng.normal(size=(count, 3)) * 2.0 ** -14)
    return a, t, b, n


def _diagonal(count, rng):
    """A near a diagonal (|a|_1 = sqrt(3), where the roundings of the rows add up most) and
    a random orthonormal frame of unit rows."""
    signs = rng.choice([-1.0, 1.0], size=(count, 3))
    a = normalize(signs + rng.normal(size=(count, 3)) * 1e-3)
    frame = _orthonormal(count, rng)
    return a, frame[:, 0], frame[:, 1], frame[:, 2]


def contract_cases(config, *, seed=0, count=CASE_COUNT):
    """The stress cases that keep the default contract (:data:`CONTRACT`)."""
    rng = np.random.default_rng(seed)
    unit = Contract(1.0, 1.0, 1.0)
    return [
        ClassicCase("orthonormal", "unit orthonormal frames: |v| = 1, L2 at the cell edge 1.0",
                    _scaled(count, rng, np.ones(count)), unit),
        ClassicCase("shortest", f"orthonormal rows of the contract's shortest length "
                    f"{CONTRACT.length_min:.4f}", _scaled(count, rng, np.full(
                        count, CONTRACT.length_min)), CONTRACT),
        ClassicCase("cells", "|v|^2 at both ends of every rsqrt cell the contract reaches",
                    _cells(config, rng, CONTRACT), CONTRACT),
        ClassicCase("axes", "A along a row: one output +-|v|, two near 0",
                    _axes(count, rng), unit),
        ClassicCase("diagonal", "A near a diagonal (|a|_1 = sqrt 3): the input roundings "
                    "add up", _diagonal(count, rng), unit),
    ]


def classic_cases(config, *, seed=0, count=CASE_COUNT):
    """Every stress case: :func:`contract_cases`, the interpolated frames, the table's two
    extreme lengths, and lengths outside it."""
    rng = np.random.default_rng(seed + 1)
    low = math.sqrt(config.rsqrt_min)
    high = math.sqrt(L2_TOP)
    # The extremes, kept clear of the table's ends by the input rounding.
    short = low * (1 + 2.0 ** -10)
    long = high * (1 - 2.0 ** -10)
    return [
        ClassicCase("interpolated", "frame_inputs: interpolated frames, the benchmark's",
                    frame_inputs(count, seed=seed), CONTRACT),
        *contract_cases(config, seed=seed, count=count),
        ClassicCase("short", f"|v| = {short:.4f}, just above the table's lowest sqrt("
                    f"rsqrt_min)", _scaled(count, rng, np.full(count, short)),
                    Contract(short, short, short)),
        ClassicCase("long", f"|v| = {long:.4f}, just below the table's top sqrt(2) (rows "
                    f"that long)", _scaled(count, rng, np.full(count, long)),
                    Contract(long, long, long)),
        ClassicCase("too-short", f"|v| from 0.05 to {low * 0.99:.3f}: below the table, "
                    f"flagged SAT", _scaled(count, rng, rng.uniform(0.05, low * 0.99, count))),
        ClassicCase("too-long", f"|v| from {high * 1.01:.3f} to 1.9: beyond the table, "
                    f"flagged SAT", _scaled(count, rng, rng.uniform(high * 1.01, 1.9, count))),
    ]


def run_classic_stress(config, *, seed=0, count=CASE_COUNT):
    """Run every case through the model.

    Returns
    -------
    list of dict: ``name``, ``what``, ``count``, ``worst`` (largest error), ``bound`` (of
    the case's contract; None outside the table), ``ratio``, ``flagged`` (vectors with SAT),
    ``ok`` (within the bound and unflagged, or, outside the table, every vector flagged)
    """
    rows = []
    for case in classic_cases(config, seed=seed, count=count):
        error, flags = classic_errors_of(*case.floats, config)
        flagged = int(np.count_nonzero(flags & int(Flag.SAT)))
        worst = float(error.max()) if len(error) else 0.0
        if case.contract is None:
            bound, ok = None, flagged == len(error)
        else:
            try:
                bound = classic_bound(config, case.contract).bound
            except NoBound:
                bound = None
            ok = bound is not None and flagged == 0 and worst <= bound
        rows.append({"name": case.name, "what": case.what, "count": len(error),
                     "worst": worst, "bound": bound,
                     "ratio": None if bound is None else worst / bound,
                     "flagged": flagged, "ok": ok})
    return rows


def format_classic_stress(config, rows):
    """The stress report as text (a table)."""
    ulp = config.out_format.ulp
    lines = [f"stress cases of {config.name}: largest absolute error of an output component "
             f"against float64 normalize(M a); ulp = {ulp:.3g} ({config.out_format})",
             f"{'case':<13} {'vectors':>7} {'worst':>10} {'bound':>10} {'ratio':>6} "
             f"{'SAT':>6}  ok  what"]
    for r in rows:
        bound = "-" if r["bound"] is None else f"{r['bound']:.4g}"
        ratio = "-" if r["ratio"] is None else f"{r['ratio']:.3f}"
        lines.append(f"{r['name']:<13} {r['count']:>7} {r['worst']:>10.4g} {bound:>10} "
                     f"{ratio:>6} {r['flagged']:>6}  {'yes' if r['ok'] else 'NO ':<3} "
                     f"{r['what']}")
    return "\n".join(lines)
