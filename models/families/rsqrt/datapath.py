"""The renormalizing datapath (``Config.r_from = "rsqrt"``): R computed from h = Nx^2 + Nz^2
of the rounded normal through a leading-zero normalization and an interpolated table, and
the rounded N renormalized to first order. Its graph and its table.

For the rounded inputs (codes with F fraction bits, every product exact with 2F)::

    h  = nx^2 + nz^2,  n2 = h + ny^2,  P = ax nx + az nz,  S = P + ay ny,  Xn = ax nz - az nx
    m, k = normalize(h)               m = h 4^k in [1, 4) (k <= limit; k = limit, m = 0 at h = 0)
    c  = C0[m] + round(D[m] f / 2^W)  c ~ 1 - 1/sqrt(m), rom_format (u-1.17, clipped): one
                                      interpolation
    Xk = Xn 2^k,  Hk = h 2^k,  Pk = P 2^k          exact (barrel shifters)
    x  = Xk - q(Xk) c                 = Xn / sqrt(h)
    Yk = ay q(Hk) - ny q(Pk)          = 2^k (ay |N|^2 - ny S)
    Y  = Yk - q(Yk) c                 = (ay |N|^2 - ny S) / sqrt(h)
    d  = q((1 - n2) / 2)              g = 1 + d ~ 1/|N| (3e-9 off where |N|^2 - 1 < 2e-4)
    z  = S + q(q(S) d),   y = Y + q(q(Y) d)

x is homogeneous of degree 0 in N (no renormalization needed); the frame is exact for the
rounded N's own azimuth, so no error grows like R^2 near the pole. Every q to 16 bits
rounds to nearest and saturates (SAT); the outputs are rounded once. Products: 15, all
16 x 16 bits or less (one iCE40 SB_MAC16 each).

The table: m in [1, 4) in cells of 2^-a (a = log2(rom_entries) - 2; cells below m = 1 are
never read), each with C0 and the rise D of c over the cell; W fraction bits of m below the
address interpolate. The address is clipped to the table where m is outside [1, 4), which
raises the POLE flag and applies the pole policy: at the pole (h = 0) and where h >= 4 (N
at least 2 long, no unit vector rounded).
"""

from functools import lru_cache

import numpy as np

from tangent_unit.models.axes import unit_order
from tangent_unit.models.fixed import FixedFormat
from tangent_unit.models.flags import Flag, in_asset_frame
from tangent_unit.models.graph import GraphBuilder
from tangent_unit.models.ports import asset_frame, frame_inputs
from tangent_unit.models.tables import pack_words

__all__ = ["rsqrt_datapath", "rsqrt_tables", "rsqrt_words", "rsqrt_layout", "c_of_cells",
           "rsqrt_address"]

#: Inputs and outputs, as formula (9)'s (:mod:`models.datapaths`).
_INPUTS = ("ax", "ay", "az", "nx", "ny", "nz")


def rsqrt_layout(config):
    """The table's geometry: ``(address_bits_per_unit a, fraction_bits W, low address)``:
    cells of ``2**-a`` over m in [1, 4), addresses ``2**a .. rom_entries - 1``."""
    a = config.rom_index_bits - 2
    fin = config.in_format.frac_bits
    w = min(config.rom_format.frac_bits - a + 4, 2 * fin - a)
    return a, w, 1 << a


def _cell_edges(config):
    a, _, low = rsqrt_layout(config)
    k = np.arange(config.rom_entries, dtype=np.float64)
    k = np.maximum(k, low)
    return k * 2.0 ** -a, (k + 1) * 2.0 ** -a


def _corrections(d, w):
    f = np.arange(1 << w, dtype=np.int64)
    return (d[:, None] * f[None, :] + (1 << (w - 1))) >> w


def rsqrt_address(n, config):
    """The table address each normal reads and the normalization count: (m, 3) int64 codes
    -> address, k (int64 arrays) and pole (bool: m outside the table, h = 0 or h >= 4)."""
    n = np.asarray(n, dtype=np.int64)
    fin = config.in_format.frac_bits
    a, _, low = rsqrt_layout(config)
    h = n[:, 0] * n[:, 0] + n[:, 2] * n[:, 2]
    k = np.zeros_like(h)
    for j in range(1, fin + 1):
        k += h < 1 << max(2 * fin + 2 - 2 * j, 0)
    address = (h << (2 * k)) >> (2 * fin - a)
    pole = (address < low) | (address >= config.rom_entries)
    return np.clip(address, low, config.rom_entries - 1), k, pole


@lru_cache(maxsize=16)
def rsqrt_tables(config):
    """C0 and D of every cell, int64 codes of ``rom_format`` (cells below the low address
    hold the first served cell's words).

    D is the rise of c = 1 - 1/sqrt(m) across the cell, rounded to codes; C0 is the offset
    that centres the error of C0 + round(D f / 2^W) over every fraction code f and both ends
    of the range of m it serves (the minimax offset for that D).
    """
    fmt = config.rom_format
    scale = float(1 << fmt.frac_bits)
    _, w, _ = rsqrt_layout(config)
    lo, hi = _cell_edges(config)
    d = np.floor(((1 - 1 / np.sqrt(hi)) - (1 - 1 / np.sqrt(lo))) * scale + 0.5).astype(np.int64)
    corr = _corrections(d, w)
    step = (hi - lo)[:, None] * 2.0 ** -w
    m = lo[:, None] + np.arange(1 << w)[None, :] * step
    ideal = np.concatenate([scale * (1 - 1 / np.sqrt(m)) - corr,
                            scale * (1 - 1 / np.sqrt(m + step)) - corr], axis=1)
    c0 = np.floor((ideal.max(axis=1) + ideal.min(axis=1)) / 2 + 0.5).astype(np.int64)
    return np.clip(c0, fmt.min_code, fmt.max_code), d


def c_of_cells(config):
    """c as the datapath computes it for every cell and fraction code: (entries, 2**W)
    int64 codes of ``rom_format``."""
    c0, d = rsqrt_tables(config)
    _, w, _ = rsqrt_layout(config)
    fmt = config.rom_format
    return np.clip(c0[:, None] + _corrections(d, w), fmt.min_code, fmt.max_code)


def rsqrt_words(config):
    """The table as one word per cell: C0 in the low ``rom_format.width`` bits, D above.

    Returns
    -------
    words : (entries,) int64
    width : int, bits of a word
    layout : str, what the bits hold
    """
    c0, d = rsqrt_tables(config)
    return pack_words(c0, d, config.rom_format, "C0", "D (C0 codes)")


def _small(fmt):
    """The unsigned format of the same width and binary point one bit finer (Hk in [0, 2))."""
    return FixedFormat(False, fmt.int_bits, fmt.frac_bits + 1)


@lru_cache(maxsize=16)
def rsqrt_datapath(config):
    """The graph of ``config`` (``r_from = "rsqrt"``), see the module docstring."""
    c = config
    fin = c.in_format.frac_bits
    f2 = 2 * fin
    num = c.num_format
    fc = c.rom_format.frac_bits
    a_bits, w, low = rsqrt_layout(c)
    limit = fin         # every h >= 2^-2F reaches m >= 1
    g = GraphBuilder(f"the datapath of configuration {c.name!r}")
    order = unit_order(c.axis)
    for port in _INPUTS:
        vector, k = port[0], "xyz".index(port[1])
        g.input(vector + "xyz"[order.index(k)], c.in_format, port=port)
    frame_inputs(g, c)
    if c.pole_policy == "axis":
        # The limit of the frame with azimuth 0, (ax, -sign(ny) az), made at once so that
        # only these two are carried to the output (not ax, az and ny).
        g.step = "axis"
        g.shift("x.axis", "ax", fin - c.out_format.frac_bits, c.out_rounding)
        g.is_negative("ny<0", "ny")
        g.negate("-az", "az")
        g.select("y.axis_src", "ny<0", "az", "-az")
        g.shift("y.axis", "y.axis_src", fin - c.out_format.frac_bits, c.out_rounding)
    g.step = "h"
    g.square("nx*nx", "nx")
    g.square("nz*nz", "nz")
    g.add("h", [(1, "nx*nx"), (1, "nz*nz")])
    g.step = "norm"
    g.normalize("m", "h", count="k", step=2, limit=limit, bits=f2 + 2)
    g.window_index("addr", "m", flag="pole", fraction="frac", shift=f2 - a_bits, low=low,
                   entries=c.rom_entries, fraction_bits=w)
    c0, d = rsqrt_tables(c)
    g.step = "rom"
    g.rom("C0", "addr", c0, fc)
    g.rom("D", "addr", d, fc)
    g.step = "D*frac"
    g.mul("D*frac", "D", "frac")
    g.step = "c"
    g.shift("corr", "D*frac", w, "nearest", term="rsqrt_round")
    g.add("c.sum", [(1, "C0"), (1, "corr")])
    # c reaches 0.5 only as m reaches 4: the clip there is part of the table's error (the
    # budget's table term counts it), not an overflow, so it raises no flag.
    g.saturate("c", "c.sum", c.rom_format, flag="c.clip")
    for name, left, right in (("ax*nx", "ax", "nx"), ("ay*ny", "ay", "ny"),
                              ("az*nz", "az", "nz"), ("ax*nz", "ax", "nz"),
                              ("az*nx", "az", "nx")):
        g.step = name
        g.mul(name, left, right)
    g.step = "S"
    g.add("P", [(1, "ax*nx"), (1, "az*nz")])
    g.add("S", [(1, "P"), (1, "ay*ny")])
    g.step = "Xn"
    g.add("Xn", [(1, "ax*nz"), (-1, "az*nx")])
    g.step = "Xk"
    wide = FixedFormat(True, 1, f2)          # X', P' below 2 (H' unsigned): saturated so
    g.scale("Xk.wide", "Xn", "k")            # that the interval of a shifted value stays narrow
    g.saturate("Xk", "Xk.wide", wide, flag="sat_xk")
    g.quantize("Xkq", "Xk", f2, num, c.num_rounding, term="round_xq", flag="sat_xq")
    g.step = "Xkq*c"
    g.mul("Xkq*c", "Xkq", "c")
    g.step = "x"
    fx = num.frac_bits + fc
    fout = c.out_format.frac_bits
    g.shift("Xk.aligned", "Xk", f2 - fx)
    g.add("x.sum", [(1, "Xk.aligned"), (-1, "Xkq*c")])
    # Each output is rounded and saturated as soon as its sum exists (16 bits are carried
    # to the output, not the sum).
    x = g.shift("x.q", "x.sum", fx - fout, c.out_rounding, term="round_out")
    if c.pole_policy == "axis":
        x = g.select("x.pole", "pole", "x.axis", x)
    if in_asset_frame(c):
        x_unit = x          # rotated into the asset's frame once y exists
    else:
        g.saturate("x", x, c.out_format, flag="sat_x")
    g.step = "Hk"
    hfmt = _small(num)
    g.scale("Hk.wide", "h", "k")
    g.saturate("Hk", "Hk.wide", FixedFormat(False, 1, f2), flag="sat_hk")
    g.quantize("Hkq", "Hk", f2, hfmt, c.num_rounding, term="round_hq", flag="sat_hq")
    g.step = "Pk"
    g.scale("Pk.wide", "P", "k")
    g.saturate("Pk", "Pk.wide", wide, flag="sat_pk")
    g.quantize("Pkq", "Pk", f2, num, c.num_rounding, term="round_pq", flag="sat_pq")
    g.step = "ay*Hkq"
    g.mul("ay*Hkq", "ay", "Hkq")
    g.step = "ny*Pkq"
    g.mul("ny*Pkq", "ny", "Pkq")
    g.step = "Yk"
    fy = fin + hfmt.frac_bits
    g.shift("ny*Pkq.aligned", "ny*Pkq", num.frac_bits - hfmt.frac_bits)
    g.add("Yk", [(1, "ay*Hkq"), (-1, "ny*Pkq.aligned")])
    g.quantize("Ykq", "Yk", fy, num, c.num_rounding, term="round_yq", flag="sat_yq")
    g.step = "Ykq*c"
    g.mul("Ykq*c", "Ykq", "c")
    g.step = "Y"
    g.shift("Yk.aligned", "Yk", fy - fx)
    g.add("Y", [(1, "Yk.aligned"), (-1, "Ykq*c")])
    g.quantize("Yq", "Y", fx, c.dot_format, c.dot_rounding, term="round_y", flag="sat_y1")
    # d = (1 - n2) / 2: the code of 1 - n2 with 2F fraction bits is d's with 2F + 1.
    g.step = "n2"
    g.square("ny*ny", "ny")
    dfmt = FixedFormat(True, -fin, f2 + 1)
    fd = c.dot_format.frac_bits + dfmt.frac_bits     # the g products' binary point
    g.add("d.sum", [(-1, "h"), (-1, "ny*ny")], offset=1 << f2, frac=f2 + 1)
    g.saturate("d", "d.sum", dfmt, flag="sat_g")
    g.step = "D"
    g.quantize("Sq", "S", f2, c.dot_format, c.dot_rounding, term="round_d", flag="sat_d")
    g.step = "Sq*d"
    g.mul("Sq*d", "Sq", "d")
    g.step = "Yq*d"
    g.mul("Yq*d", "Yq", "d")
    # The renormalizing products are small (|d| < 2^-F): rounded to guard bits below the
    # binary point of the value they correct (Y: three, S: two) before they are added.
    g.step = "y"
    g.shift("Yq*d.q", "Yq*d", fd - fx, "nearest", term="round_gy")
    g.add("y.sum", [(1, "Y"), (1, "Yq*d.q")])
    y = g.shift("y.q", "y.sum", fx - fout, c.out_rounding, term="round_out")
    if c.pole_policy == "axis":
        y = g.select("y.pole", "pole", "y.axis", y)
    frame_sats = []
    if in_asset_frame(c):
        x, y, frame_sats = asset_frame(g, c, x_unit, y)
        g.step = "out"
        g.saturate("x", x, c.out_format, flag="sat_x")
    g.saturate("y", y, c.out_format, flag="sat_y")
    g.step = "z"
    fz = f2 + 2
    g.shift("Sq*d.q", "Sq*d", fd - fz, "nearest", term="round_gz")
    g.shift("S.aligned", "S", f2 - fz)
    g.add("z.sum", [(1, "S.aligned"), (1, "Sq*d.q")])
    z = g.shift("z.q", "z.sum", fz - fout, c.out_rounding, term="round_out")
    g.saturate("z", z, c.out_format, flag="sat_z")
    g.step = "out"
    sats = ["sat_xk", "sat_hk", "sat_pk", "sat_xq", "sat_hq", "sat_pq", "sat_yq", "sat_y1",
            "sat_g", "sat_d", *frame_sats,
            "sat_x", "sat_y", "sat_z"]
    g.output(["x", "y", "z"],
             g.pack("flags", [(Flag.POLE, "pole"), *((Flag.SAT, s) for s in sats)]))
    return g.build()
