"""The classic baseline's error bound (its measured error per band: :mod:`.budget`).

The error is the largest absolute error of any output component of
:func:`models.families.classic.model.classic_codes`, run on float64 inputs rounded to
``config.in_format`` (to nearest), against the float64 truth normalize(v), v = M a (M the
rows T, B, N), over every input with a unit A, rows at most ``row_max`` long and
``length_min <= |v| <= length_max`` (the *contract*; :func:`models.families.classic.model.frame_inputs`
keeps it with length_min = cos(spread), length_max = row_max = 1).

With h half an input ulp, the model's v-hat = M-hat a-hat differs from v by w_j <= E in each
component, E = h |t_j|_1 + h |a-hat|_1 + e_dot <= h sqrt(3) row_max + h (sqrt(3) + 3h) +
e_dot; u = v + w is what the rsqrt unit normalizes, and its R = (1 + delta) / |u|. Exactly::

    out_i - ref_i = (u_i/|u| - v_i/|v|) + delta u_i/|u| + e_out
    u_i/|u| - v_i/|v| = [w_i - k v^_i (v^ . w) - v^_i |w|^2 / (|u| + |v|)] / |u|,
                        k = 2 |v| / (|u| + |v|)

and sum_j |d_ij - k v^_i v^_j| <= 1 + k (sqrt(3) - 1) / 2 over unit v^ (the largest of
1 - k s^2 + k s sqrt(2 (1 - s^2))), |w| <= sqrt(3) E. ``delta`` is taken over every cell and
fraction code of the rsqrt table that an |u|^2 of the contract reaches, at both ends of the
L2 each code serves (:func:`rsqrt_error`): exact for the table the datapath reads. Nothing is
typed in: the rounding errors are the graph's own (:meth:`models.graph.Graph.rounding_error`).
The bound does not depend on N's direction, so it is the same in every |Ny| band.
"""

from dataclasses import dataclass
import math

import numpy as np

from tangent_unit.models.bounds import NoBound
from .config import L2_TOP
from .datapath import classic_datapath, rsqrt_of_cells

__all__ = ["CLASSIC_TERMS", "CLASSIC_TERM_HELP", "BENCH_BANDS", "SPREAD", "Contract",
           "ClassicBound", "classic_bound", "rsqrt_error", "CONTRACT"]

#: The |Ny| bands of the benchmark (each is |Ny| <= ny_max; 1.0 is every vector).
BENCH_BANDS = (0.5, 0.9, 0.99, 0.999, 1.0)

CLASSIC_TERMS = ("input_a", "input_frame", "round_dot", "second_order", "rsqrt", "round_out")
CLASSIC_TERM_HELP = {
    "input_a": "rounding of A to the input format, through a row (h |t|_1), normalized",
    "input_frame": "rounding of the rows T, B, N to the input format (h |a|_1), normalized",
    "round_dot": "rounding of x, y, z to dot_format, normalized",
    "second_order": "the |w|^2 term of the normalization of v + w",
    "rsqrt": "relative error of R against 1 / |u| (table, interpolation, roundings)",
    "round_out": "rounding of the output to out_format",
}


@dataclass(frozen=True)
class Contract:
    """The inputs a bound holds for: A a unit vector, every row of M at most ``row_max``
    long, ``length_min <= |M a| <= length_max``."""

    length_min: float
    length_max: float
    row_max: float


#: How far the interpolated frames turn from N0 (:func:`models.families.classic.model.frames_about`).
SPREAD = np.radians(25.0)
#: The contract of :func:`models.families.classic.model.frame_inputs` with its default spread.
CONTRACT = Contract(length_min=math.cos(SPREAD), length_max=1.0, row_max=1.0)


@dataclass(frozen=True)
class ClassicBound:
    """The bound and its terms (:data:`CLASSIC_TERMS`, summing to ``bound``)."""

    bound: float
    terms: dict
    contract: Contract


def rsqrt_error(config, l2_lo, l2_hi):
    """The largest |R sqrt(L2) - 1| of the datapath's R over L2 in [l2_lo, l2_hi], walking
    every cell and fraction code that range reaches, at both ends of the L2 each serves.

    Raises
    ------
    NoBound
        The range leaves the table (below ``rsqrt_min`` or from 2 up).
    """
    if l2_lo < config.rsqrt_min or l2_hi >= L2_TOP:
        raise NoBound(f"|u|^2 from {l2_lo:.6g} to {l2_hi:.6g} leaves the rsqrt table of "
                      f"configuration {config.name!r} ({config.rsqrt_min:g} to {L2_TOP:g})")
    r = rsqrt_of_cells(config) * config.rsqrt_format.ulp
    codes = r.shape[1]
    width = 2.0 ** -config.cell_bits / codes        # the L2 one (cell, fraction) serves
    start = np.arange(r.size, dtype=np.float64) * width
    r = r.reshape(-1)
    keep = (start + width > l2_lo) & (start <= l2_hi)
    lo = np.maximum(start[keep], l2_lo)
    hi = np.minimum(start[keep] + width, l2_hi)
    r = r[keep]
    return float(max(np.abs(r * np.sqrt(lo) - 1).max(), np.abs(r * np.sqrt(hi) - 1).max()))


def classic_bound(config, contract=CONTRACT):
    """The bound of the baseline's error over ``contract`` (see the module docstring).

    Raises
    ------
    NoBound
        The contract's |u| leaves the rsqrt table, or a format could saturate.
    """
    g = classic_datapath(config)
    h = config.in_format.ulp / 2
    e_dot = g.rounding_error("x.q")
    e_out = g.rounding_error("out_x.q")
    sqrt3 = math.sqrt(3.0)
    e_a = h * sqrt3 * contract.row_max
    e_frame = h * (sqrt3 + 3 * h)
    e = e_a + e_frame + e_dot
    w2 = sqrt3 * e
    v_min, v_max = contract.length_min, contract.length_max
    u_min, u_max = v_min - w2, v_max + w2
    if u_min <= 0:
        raise NoBound(f"|v| >= {v_min:g} is not far enough from 0 for configuration "
                      f"{config.name!r}")
    kappa = 2 * v_min / (2 * v_min - w2)
    gain = (1 + kappa * (sqrt3 - 1) / 2) / u_min
    delta = rsqrt_error(config, u_min * u_min, u_max * u_max)
    terms = {"input_a": e_a * gain, "input_frame": e_frame * gain, "round_dot": e_dot * gain,
             "second_order": w2 * w2 / ((u_min + v_min) * u_min), "rsqrt": delta,
             "round_out": e_out}
    bound = sum(terms.values())
    # The bound holds where nothing saturates.
    dot = config.dot_format
    if dot.max_code * dot.ulp < v_max + e or config.out_format.max_code * config.out_format.ulp \
            < 1 + bound:
        raise NoBound(f"the formats of configuration {config.name!r} could saturate on the "
                      f"contract's inputs; the error bound assumes nothing saturates")
    return ClassicBound(bound=bound, terms=terms, contract=contract)
