"""The error bound of the renormalizing datapath (``r_from = "rsqrt"``, :mod:`models.families.rsqrt.datapath`).

Against float64 on the unrounded unit A, N, for true |Ny| <= ny_max, the error of each output
component splits into the floor (exact arithmetic on the rounded inputs, N renormalized:
what the input format alone costs) and the datapath's own roundings::

    out - ref = (r-hat . A-hat - r . A) + (out - r-hat . A-hat)

with r the component's frame row (T, B or N) of the true N and r-hat the row of the rounded,
renormalized N-hat. The first part, with h_q half an input ulp and rho = sqrt(1 - ny_max^2)
the smallest horizontal length of a band normal::

    |r-hat . (A-hat - A)| <= |r-hat|_1 h_q           (sqrt(2) for T, sqrt(3) for B and N)
    |(r-hat - r) . A|     <= |r-hat - r|             angle of N: asin(sqrt(3) h_q);
                                                     azimuth: asin(sqrt(2) h_q / rho);
                                                     B turns with both

The second part, term by term from the graph's roundings (each ``e`` the largest error of
its rounding node, :meth:`~models.graph.Graph.rounding_terms`), with A_max, N_max the
largest lengths of rounded unit vectors, m in [1, 4) the normalized h and c the table's
1 - 1/sqrt(m):

- ``table``: |c - (1 - 1/sqrt(m))| over every cell and fraction code, computed from the
  words, times |X'|, |Y'| <= sqrt(m) A_max N_max (the cell's largest m);
- ``round_xq``: the rounding of X' (and of Y') to 16 bits, times the largest c;
- ``round_yk``: the roundings of H' and P' in Y' = ay H'q - ny P'q, A_max e_H + N_max e_P;
- ``renorm``: |(3 - n2)/2 - 1/sqrt(n2)| over the n2 = |N-hat|^2 of rounded unit normals,
  times |S|, |Y| <= A_max N_max; ``round_g``: the roundings of S and Y before they are
  multiplied by d, times the largest |d|, and of the products q(S) d, q(Y) d;
- ``round_out``: the output rounding.

Every number follows from the configuration's formats, roundings and table; none is typed
in. The bound is not tight in the sense of :data:`models.budget.TIGHTNESS`: the floor part
adds worst cases of A's and N's rounding that no single vector reaches together (the
measured floor is about 0.55 of it), so the measured error is 0.4 to 0.7 of the bound.
"""

from dataclasses import dataclass
from functools import lru_cache
import math

import numpy as np

from tangent_unit.models._stress_cases import UNIT_INPUT_TOLERANCE, stress_cases
from tangent_unit.models.bounds import band_row
from tangent_unit.models.reference import normalize
from .datapath import c_of_cells, rsqrt_datapath, rsqrt_layout

__all__ = ["RSQRT_TERMS", "RSQRT_TERM_HELP", "rsqrt_bound", "table_error", "band_vectors",
           "rsqrt_budget_table"]

#: The terms of the bound, in the order tables print them.
RSQRT_TERMS = ("input_a", "input_n", "table", "round_xq", "round_yk", "renorm", "round_g",
               "round_out")
RSQRT_TERM_HELP = {
    "input_a": "rounding of A to the input format, through the renormalized frame",
    "input_n": "rounding of N to the input format, turning the frame (grows like 1/rho)",
    "table": "the interpolated 1 - 1/sqrt(m) against the exact one, times sqrt(m)",
    "round_xq": "rounding of X' and Y' to 16 bits, times the largest c",
    "round_yk": "roundings of H' and P' in Y' = ay H'q - ny P'q",
    "renorm": "the first-order 1/|N| = (3 - |N|^2)/2 against the exact one",
    "round_g": "roundings of S and Y before the renormalizing products, times |d|, and of "
               "the products",
    "round_out": "rounding of the output to out_format",
}


@dataclass(frozen=True)
class RsqrtBound:
    """The bound of one band (as :class:`models.budget.Bound`; ``cell``: the table cell
    whose error binds the ``table`` term)."""

    bound: float
    terms: dict
    component: str
    cell: int


@lru_cache(maxsize=16)
def table_error(config):
    """Per table cell: the largest |c - (1 - 1/sqrt(m))| over its fraction codes and the
    m each one serves, and the cell's largest m. Returns (error, m_hi) float64 arrays over
    the served cells, and their addresses."""
    a_bits, w, low = rsqrt_layout(config)
    cells = c_of_cells(config)[low:] * config.rom_format.ulp
    k = np.arange(low, config.rom_entries, dtype=np.float64)
    step = 2.0 ** -(a_bits + w)
    m0 = k[:, None] * 2.0 ** -a_bits + np.arange(1 << w)[None, :] * step
    exact_lo = 1 - 1 / np.sqrt(m0)
    exact_hi = 1 - 1 / np.sqrt(m0 + step)
    error = np.maximum(abs(cells - exact_lo), abs(cells - exact_hi)).max(axis=1)
    return error, (k + 1) * 2.0 ** -a_bits, np.arange(low, config.rom_entries)


@lru_cache(maxsize=16)
def _c_max(config):
    return float(c_of_cells(config).max() * config.rom_format.ulp)


def _renorm_error(h_q):
    """Largest |(3 - n2)/2 - 1/sqrt(n2)| for |N-hat| within sqrt(3) h_q of 1."""
    lo, hi = (1 - math.sqrt(3) * h_q) ** 2, (1 + math.sqrt(3) * h_q) ** 2
    n2 = np.linspace(lo, hi, 1001)
    return float(np.max(abs((3 - n2) / 2 - 1 / np.sqrt(n2))))


def rsqrt_bound(config, ny_max):
    """The bound of the band |Ny| <= ``ny_max`` (in [0, 1)) with its terms."""
    graph = rsqrt_datapath(config)
    x_terms, y_terms, z_terms = (graph.rounding_terms(v) for v in graph.output.params["values"])
    q = config.in_format.ulp
    h_q = q / 2
    a_max = n_max = 1 + math.sqrt(3) * h_q
    rho = math.sqrt(1.0 - ny_max * ny_max)
    turn_n = math.asin(min(1.0, math.sqrt(3) * h_q))
    turn_t = math.asin(min(1.0, math.sqrt(2) * h_q / rho))
    error, m_hi, address = table_error(config)
    scaled = error * np.sqrt(m_hi) * a_max * n_max
    cell = int(np.argmax(scaled))
    table = float(scaled[cell])
    c_max = _c_max(config)
    d_max = 2.0 ** -config.in_format.frac_bits     # the d format's largest magnitude
    renorm = _renorm_error(h_q) * a_max * n_max
    e_out = x_terms["round_out"]
    x = dict(input_a=math.sqrt(2) * h_q, input_n=turn_t, table=table,
             round_xq=x_terms["round_xq"] * c_max, round_out=e_out)
    # Y' and Y carry y |N-hat| (before the division by |N-hat|, which (1 + d) makes).
    y = dict(input_a=math.sqrt(3) * h_q, input_n=turn_n + turn_t, table=table * (1 + d_max),
             round_xq=y_terms["round_yq"] * c_max * (1 + d_max),
             round_yk=(a_max * y_terms["round_hq"] + n_max * y_terms["round_pq"]) * (1 + d_max),
             renorm=renorm,
             round_g=y_terms["round_y"] * d_max + y_terms["round_gy"],
             round_out=y_terms["round_out"])
    z = dict(input_a=math.sqrt(3) * h_q, input_n=turn_n, renorm=renorm,
             round_g=z_terms["round_d"] * d_max + z_terms["round_gz"],
             round_out=z_terms["round_out"])
    best = None
    for comp, terms in (("x", x), ("y", y), ("z", z)):
        total = sum(terms.values())
        if best is None or total > best[0]:
            best = (total, comp, terms)
    _, comp, terms = best
    terms = {name: float(terms.get(name, 0.0)) for name in RSQRT_TERMS}
    return RsqrtBound(bound=sum(terms.values()), terms=terms, component=comp,
                      cell=int(address[cell]))


def band_vectors(count, *, seed=0):
    """Unit A, N (float64, (3 count, 3)): N uniform on the sphere, with |Ny| uniform, and
    with 1 - |Ny| log-uniform down to 2^-20 (so that every band near the pole is full)."""
    rng = np.random.default_rng(seed)
    sign = lambda k: rng.choice([-1.0, 1.0], size=k)    # noqa: E731

    def around(ny):
        beta = rng.uniform(-np.pi, np.pi, size=len(ny))
        horiz = np.sqrt(np.maximum(1.0 - ny * ny, 0.0))
        return np.stack([horiz * np.sin(beta), ny, horiz * np.cos(beta)], axis=1)
    n = np.concatenate([normalize(rng.normal(size=(count, 3))),
                        around(rng.uniform(0.0, 1.0, size=count) * sign(count)),
                        around((1.0 - np.exp(rng.uniform(np.log(2.0 ** -20), 0.0, size=count)))
                               * sign(count))])
    a = normalize(rng.normal(size=(len(n), 3)))
    return a, n


def rsqrt_budget_table(config, bands, *, random=1_000_000, seed=0, adversary):
    """:func:`models.budget.budget_table`'s rows for the renormalizing datapath: the bound
    beside the worst error of ``random`` vectors of each of :func:`band_vectors`'s three
    kinds and of the stress cases whose inputs are unit vectors (outputs flagged POLE or SAT
    left out, as there)."""
    config = config.replace(axis="y")
    a, n = band_vectors(max(random // 3, 1), seed=seed)
    sa, sn = [a], [n]
    for case in stress_cases(config):
        keep = ((abs(np.linalg.norm(case.a_float, axis=1) - 1) <= UNIT_INPUT_TOLERANCE)
                & (abs(np.linalg.norm(case.n_float, axis=1) - 1) <= UNIT_INPUT_TOLERANCE))
        sa.append(case.a_float[keep])
        sn.append(case.n_float[keep])
    stress_a, stress_n = np.concatenate(sa[1:]), np.concatenate(sn[1:])
    ulp = config.out_format.ulp
    r_error, r_flags = adversary.errors_of(a, n, config)
    rand = adversary.measure_bands(r_error, r_flags, n[:, 1], bands)
    s_error, s_flags = adversary.errors_of(stress_a, stress_n, config)
    cells = adversary.measure_bands(s_error, s_flags, stress_n[:, 1], bands)
    rows = []
    for k, ny_max in enumerate(bands):
        b = rsqrt_bound(config, ny_max)
        worst, measured_random = float(cells.worst[k]), float(rand.worst[k])
        if measured_random >= worst:
            wa, wn = (a[rand.where[k]], n[rand.where[k]]) if rand.where[k] >= 0 else (None, None)
        else:
            wa, wn = stress_a[cells.where[k]], stress_n[cells.where[k]]
        rows.append(band_row(ny_max, b, worst, measured_random, ulp, int(cells.count[k]),
                             int(rand.count[k]), wa, wn))
    return rows, {"cells": cells.pole, "random": rand.pole}
