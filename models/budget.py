"""The error budget: an analytic bound of the bit-exact model's error, term by term.

The error is the largest absolute error of any output component of
:func:`models.fixed_model.transform_codes`, run on float64 unit vectors A, N rounded to
``config.in_format`` (to nearest), against :func:`models.reference.closed_form` of the
unrounded A, N, over all inputs with true |Ny| <= ``ny_max`` whose quantized |Ny| is not in
the pole (those are flagged :data:`~models.flags.Flag.POLE` and are outside every band).
Everything is in the unit's frame: "Ny" is N's component along the configuration's reference
axis (``Config.axis``, :mod:`models.axes`), a permutation of the inputs that changes no bit.

With h = half an input ulp, A-hat = A + alpha, N-hat = N + nu (|alpha_i|, |nu_i| <= h),
S-hat = A-hat . N-hat, X = Ax Nz - Az Nx, Y = Ay - Ny (A . N) and R_c the ROM value the
quantized |Ny| reads, the model's outputs are, exactly::

    x - x_ref = R_c (X-hat - X) + X (R_c - R(Ny)) - R_c e_Xn - e_out
    y - y_ref = R_c (Y-hat - Y) + Y (R_c - R(Ny)) + R_c (ny-hat e_D - e_Yn) - e_out
    z - z_ref = (S-hat - S) - e_outz

    X-hat - X = alpha . (nz-hat, 0, -nx-hat) + nu . (-Az, 0, Ax)
    Y-hat - Y = alpha . (e_y - Ny N-hat) - A . (Ny nu + nu_y N-hat)

where each ``e`` is one rounding of the datapath (truncate: [0, 1 ulp - 1 source ulp];
nearest: half an ulp). Since |X|, |Y| <= 1 / R(Ny), the ROM factor is the relative error
|R_c / R(Ny) - 1|: the ROM index (R at the cell's stored point against R at the cell's
codes), the input rounding of Ny (the cell's true |Ny| reaches half a code beyond its
codes: the term that grows like R^2) and the ROM value rounding. Every term is bounded per
ROM cell from that cell's codes and stored value; the band's bound is the largest over its
cells and the three components, and its terms are those of that cell and component, so
they add up to the bound. Nothing here is typed in: all of it follows from the
configuration's formats and roundings.
"""

from dataclasses import dataclass
import math

import numpy as np

from .datapaths import datapath
from .flags import Flag, in_asset_frame
from .graph import rounding_error
from .reference import random_unit_pairs
from .rom import cell_key_range, r_exact, r_of_key, rom_cells, rom_codes, rom_real_values

__all__ = ["TERMS", "TERM_HELP", "BANDS", "Bound", "NoBound", "bound_terms", "error_bound",
           "rounding_error", "budget_table", "band_row", "TIGHTNESS", "FRAME_TERM"]

#: The budget's promise besides holding: in every band the measured worst case is at least
#: this fraction of the bound (issue 2: "tight: at least half the bound").
TIGHTNESS = 0.5

#: The |Ny| bands of the table (each band is |Ny| <= ny_max).
BANDS = (0.5, 0.9, 0.99, 0.999)

#: The terms of the bound, in the order tables print them.
TERMS = ("input_a", "input_n", "input_ny", "rom_index", "rom_value", "round_d", "round_xn",
         "round_yn", "round_out")

#: What each term is, for tables and docs.
TERM_HELP = {
    "input_a": "rounding of A to the input format, through the frame (times R_c)",
    "input_n": "rounding of N to the input format, turning the frame (grows like R)",
    "input_ny": "rounding of Ny moves R(Ny) by half a code beyond the cell (grows like R^2)",
    "rom_index": "R at the cell's stored point against R at each |Ny| code of the cell",
    "rom_value": "rounding of the stored R to rom_format",
    "round_d": "rounding of D = Axyz to dot_format, times |Ny| R_c",
    "round_xn": "rounding of Xn to num_format, times R_c",
    "round_yn": "rounding of Yn to num_format, times R_c",
    "round_out": "rounding of the output to out_format",
}

_COMPONENTS = ("x", "y", "z")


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
    terms : dict of :data:`TERMS` to float, non-negative, summing to ``bound``
    component : ``"x"``, ``"y"`` or ``"z"``, the output the bound is reached on
    cell : int, the ROM address of the cell that reaches it
    """

    bound: float
    terms: dict
    component: str
    cell: int


def _check_ny_max(ny_max):
    if (isinstance(ny_max, bool) or not isinstance(ny_max, (int, float, np.floating))
            or not 0.0 <= float(ny_max) < 1.0):
        raise ValueError(f"`ny_max` must be a number in [0, 1), not {ny_max!r}")
    return float(ny_max)


def _cells(config, ny_max):
    """Per ROM cell reached by a band vector: its key range as the band sees it, the true
    |Ny| range of its vectors (``a``..``b``), the largest |Ny| code (``by``), R values."""
    q = config.in_format.ulp
    h = q / 2
    lo, hi, used = rom_cells(config)
    k_lo, k_hi = cell_key_range(config)
    if config.r_from == "ny":
        top = math.floor(ny_max / q + 0.5)          # largest |Ny| code of a band vector
        keep = used & (lo <= top)
        k_hi = np.minimum(k_hi, top * q)
        a = np.maximum(k_lo - h, 0.0)               # true |Ny| of the cell's vectors
        b = np.minimum(k_hi + h, ny_max)
        by = k_hi
    else:
        # The key is h-hat = nx-hat^2 + nz-hat^2 of the rounded normal; a unit normal's
        # own h = 1 - Ny^2 differs from it by at most 2 h_q |(nx, nz)|_1 + 2 h_q^2.
        with np.errstate(invalid="ignore"):
            delta = 2 * h * np.sqrt(2 * np.clip(k_hi + 4 * h, 0.0, 1.0)) + 2 * h * h
            a = np.sqrt(1.0 - np.clip(k_hi + delta, 0.0, 1.0))
            b = np.sqrt(1.0 - np.clip(k_lo - delta, 0.0, 1.0))
        keep = used & (a <= ny_max) & (k_lo < 1.0 + delta)
        b = np.minimum(b, ny_max)
        k_lo = np.maximum(k_lo, 1.0 - ny_max * ny_max - delta)
        by = np.minimum(b + h, 1.0)
    address = np.flatnonzero(keep)
    r_g = rom_real_values(config)[keep]
    r_c = rom_codes(config)[keep] * config.rom_format.ulp
    return dict(address=address, k_lo=k_lo[keep], k_hi=k_hi[keep], a=a[keep], b=b[keep],
                by=by[keep], r_g=r_g, r_c=r_c, h=h)


def _rom_terms(config, cells):
    """|R_c / R(Ny) - 1| over the cell, split into index, input rounding and value rounding."""
    r_g, r_c = cells["r_g"], cells["r_c"]
    at_codes = np.maximum(abs(r_g / r_of_key(cells["k_lo"], config) - 1),
                          abs(r_g / r_of_key(cells["k_hi"], config) - 1))
    at_true = np.maximum(abs(r_g / r_exact(cells["a"]) - 1), abs(r_g / r_exact(cells["b"]) - 1))
    # R is monotonic in the key and in |Ny|, so |R_g / R - 1| over an interval is largest at
    # one of its ends. The true range [a, b] reaches beyond the key's range (half a code of
    # |Ny|, or the rounding of N in h), except at a band's edge, where the top code can lie
    # above ny_max: there the index term is what the true range allows.
    index = np.minimum(at_codes, at_true)
    value = abs(r_c - r_g) / r_exact(cells["a"])
    return index, at_true - index, value


def _component_terms(config, cells):
    """Per cell, per component: the term arrays."""
    # Each rounding of the datapath, from the graph's rounding nodes (each names its term).
    graph = datapath(config)
    x_terms, y_terms, z_terms = (graph.rounding_terms(v) for v in graph.output.params["values"])
    e_xn, e_out = x_terms.get("round_xn", 0.0), x_terms.get("round_out", 0.0)
    e_d, e_yn = y_terms.get("round_d", 0.0), y_terms.get("round_yn", 0.0)
    e_outz = z_terms.get("round_out", 0.0)
    h, a, b, by, r_c = cells["h"], cells["a"], cells["b"], cells["by"], cells["r_c"]
    sqrt2 = math.sqrt(2.0)
    horiz = np.sqrt(1.0 - a * a)                    # |(Nx, Nz)| <= horiz
    l1 = sqrt2 * horiz + 2 * h                      # |nx-hat| + |nz-hat|
    norm = horiz + sqrt2 * h                        # |(nx-hat, nz-hat)|
    index, input_ny, value = _rom_terms(config, cells)
    zero = np.zeros_like(a)
    rom = dict(input_ny=input_ny, rom_index=index, rom_value=value)
    x = dict(rom, input_a=r_c * h * l1, input_n=r_c * h * sqrt2, round_xn=r_c * e_xn,
             round_out=zero + e_out)
    # alpha . (e_y - Ny N-hat): |1 - Ny ny-hat| <= 1 - a (a - h) (same signs), |Ny| <= b.
    y_a = 1.0 - np.maximum(a * (a - h), 0.0) + b * l1
    # |Ny nu + nu_y N-hat| over the box of nu, A a unit vector.
    y_n = np.sqrt((b + by) ** 2 + 2 * b * b + 2 * b * l1 + norm * norm)
    y = dict(rom, input_a=r_c * h * y_a, input_n=r_c * h * y_n, round_d=r_c * by * e_d,
             round_yn=r_c * e_yn, round_out=zero + e_out)
    # S-hat - S = alpha . N-hat + A . nu.
    z = dict(input_a=h * (by + l1), input_n=zero + h * math.sqrt(3.0), round_out=zero + e_outz)
    return {"x": x, "y": y, "z": z}


def bound_terms(config, ny_max):
    """The bound of the band |Ny| <= ``ny_max`` with its terms.

    Parameters
    ----------
    config : Config
    ny_max : float in [0, 1)

    Returns
    -------
    Bound

    Raises
    ------
    NoBound
        A format of ``config`` could saturate for a band vector.
    """
    ny_max = _check_ny_max(ny_max)
    if in_asset_frame(config):
        return _asset_frame_bound(config, ny_max)
    if config.r_from == "rsqrt":
        # The renormalizing datapath has a bound of its own (other terms).
        from .rsqrt_budget import rsqrt_bound
        bound = rsqrt_bound(config, ny_max)
        _check_no_saturation(config, bound.bound)
        return bound
    cells = _cells(config, ny_max)
    per = _component_terms(config, cells)
    best = None
    for comp in _COMPONENTS:
        total = sum(per[comp].values())
        k = int(np.argmax(total))
        if best is None or total[k] > best[0]:
            best = (float(total[k]), comp, k)
    total, comp, k = best
    terms = {name: float(per[comp][name][k]) if name in per[comp] else 0.0 for name in TERMS}
    total = sum(terms.values())
    _check_no_saturation(config, total)
    return Bound(bound=total, terms=terms, component=comp, cell=int(cells["address"][k]))


#: The term of the asset frame's rotation: its rounding to out_format.
FRAME_TERM = "round_frame"


def _asset_frame_bound(config, ny_max):
    """The bound of a unit in the asset's frame against float64 formula (9) rotated by the
    decoded fc, fs (and mirrored by fw): the unit frame's bound, each term times the
    rotation's gain, plus the rotation's rounding. x' = fc x + fs y errs by at most
    |(fc, fs)| |(ex, ey)| <= |(fc, fs)| sqrt(2) b, and |(fc, fs)| of a unit angle rounded to
    nearest in frame_format is at most 1 + 2^-(F+1) sqrt(2)."""
    unit = bound_terms(config.replace(frame="unit"), ny_max)
    f = config.frame_format.frac_bits
    gain = math.sqrt(2.0) * (1.0 + math.sqrt(2.0) * 2.0 ** -(f + 1))
    terms = {name: value * gain for name, value in unit.terms.items()}
    terms[FRAME_TERM] = datapath(config).rounding_error("xf.q")
    total = sum(terms.values())
    _check_no_saturation(config, total)
    return Bound(bound=total, terms=terms, component=unit.component, cell=unit.cell)


def error_bound(config, ny_max):
    """Largest absolute error of any output component for unit inputs with |Ny| <= ny_max.

    >>> from models.config import preset
    >>> 0.004 < error_bound(preset("paper"), 0.9) < 0.006
    True
    """
    return bound_terms(config, ny_max).bound


def _check_no_saturation(config, bound):
    # The bound holds where nothing saturates: every intermediate and output of a band vector
    # is at most 1 + bound in magnitude.
    need = 1.0 + bound
    for name in ("dot_format", "num_format", "out_format"):
        fmt = getattr(config, name)
        if fmt.max_code * fmt.ulp < need:
            raise NoBound(f"`{name}` {fmt} of configuration {config.name!r} cannot hold "
                             f"{need:.6g}; the error bound assumes nothing saturates")


def budget_table(config, bands=BANDS, *, random=1_000_000, seed=0, per_point=64, search=16):
    """The bound of each band beside the model's measured worst error.

    Parameters
    ----------
    config : Config
    bands : sequence of float in [0, 1), the bands |Ny| <= ny_max
    random : int, random unit vector pairs to measure (seeded by ``seed``)
    per_point : int, adversarial vectors at each cell end (see
        :func:`models.adversary.adversarial_inputs`)
    search : int, worst adversarial vectors of each band that the local search turns further
        (0: none)

    Returns
    -------
    rows : list of dict, one per band: ``ny_max``, ``bound``, ``terms``, ``component``,
        ``cell``, ``measured`` (the larger of ``measured_cells`` and ``measured_random``),
        ``ratio`` (measured / bound), the same in output ulps (``*_ulps``), the vectors
        measured (``vectors_cells``, ``vectors_random``) and the worst vector (``worst_a``,
        ``worst_n``)
    pole : dict, ``cells`` and ``random``: vectors whose quantized |Ny| is in the pole
    """
    from . import adversary

    # The bands are on N's component along the reference axis: the adversarial vectors are
    # built in the unit's frame, and the axis is wiring (models.axes), so the y-axis twin of
    # the configuration gives the same outputs on them.
    config = config.replace(axis="y")
    bands = tuple(_check_ny_max(b) for b in bands)
    if not bands:
        raise ValueError("`bands` must name at least one band, not ()")
    for name, value in (("random", random), ("per_point", per_point), ("search", search)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ValueError(f"`{name}` must be a non-negative integer, not {value!r}")
    if config.r_from == "rsqrt":
        # No ROM cell per |Ny| to aim at: random vectors of every band and the stress cases.
        from .rsqrt_budget import rsqrt_budget_table
        return rsqrt_budget_table(config, bands, random=random, seed=seed)
    ulp = config.out_format.ulp
    a, n = adversary.adversarial_inputs(config, bands, per_point=max(per_point, 1), seed=seed)
    error, flags = adversary.errors_of(a, n, config)
    cells = adversary.measure_bands(error, flags, n[:, 1], bands)
    ra, rn = random_unit_pairs(random, seed=seed)
    r_error, r_flags = adversary.errors_of(ra, rn, config)
    rand = adversary.measure_bands(r_error, r_flags, rn[:, 1], bands)
    rows = []
    for k, ny_max in enumerate(bands):
        b = bound_terms(config, ny_max)
        worst = float(cells.worst[k])
        wa, wn = (a[cells.where[k]], n[cells.where[k]]) if cells.where[k] >= 0 else (None, None)
        if search and cells.where[k] >= 0:
            inside = (np.abs(n[:, 1]) <= ny_max) & ((flags & Flag.POLE) == 0)
            top = np.argsort(np.where(inside, error, -1.0))[-search:]
            top = top[inside[top]]
            found, sa, sn = adversary.local_search(a[top], n[top], config, ny_max,
                                                   rounds=8, tries=32, seed=seed + k)
            if found > worst:
                worst, wa, wn = found, sa, sn
        measured_random = float(rand.worst[k])
        if measured_random > worst and rand.where[k] >= 0:
            wa, wn = ra[rand.where[k]], rn[rand.where[k]]
        rows.append(band_row(ny_max, b, worst, measured_random, ulp, int(cells.count[k]),
                             int(rand.count[k]), wa, wn))
    return rows, {"cells": cells.pole, "random": rand.pole}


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
