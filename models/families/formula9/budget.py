"""Formula (9)'s error budget (the ``ny`` and ``nxz`` families): an analytic bound of the
bit-exact model's error, term by term.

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

import math

import numpy as np

from tangent_unit.models.bounds import Bound, band_row
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.flags import Flag
from tangent_unit.models.reference import random_unit_pairs
from .key import key_of
from .rom import cell_key_range, r_exact, r_of_key, rom_cells, rom_codes, rom_real_values

__all__ = ["TERMS", "TERM_HELP", "formula9_bound", "formula9_budget_table"]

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


def _cells(config, ny_max):
    """Per ROM cell reached by a band vector: its key range as the band sees it, the true
    |Ny| range of its vectors (``a``..``b``), the largest |Ny| code (``by``), R values."""
    h = config.in_format.ulp / 2
    lo, hi, used = rom_cells(config)
    k_lo, k_hi = cell_key_range(config)
    keep, k_lo, k_hi, a, b, by = key_of(config).band_cells(config, ny_max, lo, used, k_lo,
                                                           k_hi)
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


def formula9_bound(config, ny_max):
    """The bound of the band |Ny| <= ``ny_max`` (checked) in the unit's frame, with its terms:
    the largest over the band's cells and the three components."""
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
    return Bound(bound=total, terms=terms, component=comp, cell=int(cells["address"][k]))


def formula9_budget_table(config, bands, *, random, seed, per_point, search, adversary, bound):
    """:func:`models.budget.budget_table` of formula (9): every ROM cell aimed at, both ends,
    with adversarial A and N (``adversary``, :mod:`models.adversary`), then a local search,
    beside random unit vectors; ``bound`` the driver's (:func:`models.budget.bound_terms`)."""
    ulp = config.out_format.ulp
    a, n = adversary.adversarial_inputs(config, bands, per_point=max(per_point, 1), seed=seed)
    error, flags = adversary.errors_of(a, n, config)
    cells = adversary.measure_bands(error, flags, n[:, 1], bands)
    ra, rn = random_unit_pairs(random, seed=seed)
    r_error, r_flags = adversary.errors_of(ra, rn, config)
    rand = adversary.measure_bands(r_error, r_flags, rn[:, 1], bands)
    rows = []
    for k, ny_max in enumerate(bands):
        b = bound(config, ny_max)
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
