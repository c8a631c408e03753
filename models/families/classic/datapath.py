"""The classic baseline's datapath graph and its rsqrt tables (:mod:`models.families.classic.config`).

The tables are a function of the :class:`~models.families.classic.config.ClassicConfig` alone, so the
model, the RTL's memories, the exported contents file and the error budget read the same
words. Cell k serves L2 in [k, k + 1) * 2**-cell_bits; cells below ``low_address`` are never
read (the address is clipped to it) and hold the first served cell's words.
"""

from functools import lru_cache

import numpy as np

from tangent_unit.models.flags import Flag
from tangent_unit.models.graph import GraphBuilder
from tangent_unit.models.tables import pack_words

__all__ = ["CLASSIC_INPUTS", "classic_datapath", "rsqrt_tables", "rsqrt_of_cells", "rsqrt_words",
           "rsqrt_contents", "cell_edges", "ROWS"]

#: Output component -> the frame row that makes it.
#: The input values, in port order: A, then the frame's rows T, B, N.
CLASSIC_INPUTS = ("ax", "ay", "az", "tx", "ty", "tz", "bx", "by", "bz", "nx", "ny", "nz")
ROWS = {"x": "t", "y": "b", "z": "n"}


def cell_edges(config):
    """The L2 range of every cell: (lo, hi) float64 arrays of ``rsqrt_entries``."""
    width = 2.0 ** -config.cell_bits
    k = np.arange(config.rsqrt_entries, dtype=np.float64)
    return k * width, (k + 1) * width


def _served(values, config):
    """``values`` with the cells below ``low_address`` set to the first served cell's."""
    values = np.array(values)
    values[:config.low_address] = values[config.low_address]
    return values


def _corrections(d, config):
    """The interpolation's correction of each cell and fraction code, in R codes:
    (entries, 2**W) int64, as the datapath rounds D * f >> W."""
    w = config.rsqrt_fraction_bits
    f = np.arange(1 << w, dtype=np.int64)
    product = d[:, None] * f[None, :]
    if config.rsqrt_rounding == "nearest":
        product = product + (1 << (w - 1))
    return product >> w


@lru_cache(maxsize=16)
def rsqrt_tables(config):
    """The rsqrt unit's words.

    ``"table"``: R0 of each cell is the minimax value 2 / (sqrt(lo) + sqrt(hi)) (the least
    worst relative error over the cell). ``"linear"``: D is the chord's drop across the cell,
    rounded to R codes, and R0 the offset that centres the relative error of
    R0 - round(D f / 2**W) over every fraction code f and both ends of its range of L2.
    Codes are rounded to nearest and clipped to ``rsqrt_format``.

    Returns
    -------
    r0 : (entries,) int64, ``rsqrt_format`` codes
    d : (entries,) int64 (zeros for ``"table"``), R codes
    """
    fmt = config.rsqrt_format
    scale = float(1 << fmt.frac_bits)
    lo, hi = cell_edges(config)
    served = np.arange(config.rsqrt_entries) >= config.low_address
    lo, hi = np.where(served, lo, 1.0), np.where(served, hi, 1.0)
    if config.rsqrt_method == "table":
        r0 = np.floor(2.0 / (np.sqrt(lo) + np.sqrt(hi)) * scale + 0.5).astype(np.int64)
        d = np.zeros_like(r0)
    else:
        d = np.floor((1.0 / np.sqrt(lo) - 1.0 / np.sqrt(hi)) * scale + 0.5).astype(np.int64)
        corr = _corrections(d, config)
        w = config.rsqrt_fraction_bits
        step = (hi - lo)[:, None] * 2.0 ** -w
        a = lo[:, None] + np.arange(1 << w)[None, :] * step
        # The R0 (real, in codes) that would be exact at each end of each fraction's range.
        ideal = np.concatenate([corr + scale / np.sqrt(a), corr + scale / np.sqrt(a + step)],
                               axis=1)
        r0 = np.floor((ideal.max(axis=1) + ideal.min(axis=1)) / 2 + 0.5).astype(np.int64)
    r0 = np.clip(r0, fmt.min_code, fmt.max_code)
    return _served(r0, config), _served(d, config)


def rsqrt_of_cells(config):
    """R as the datapath computes it, for every cell and fraction code.

    Returns
    -------
    r : (entries, 2**W) int64 codes of ``rsqrt_format`` for ``"linear"``, (entries, 1) for
        ``"table"``
    """
    r0, d = rsqrt_tables(config)
    if config.rsqrt_method == "table":
        return r0[:, None]
    return r0[:, None] - _corrections(d, config)


@lru_cache(maxsize=16)
def classic_datapath(config):
    """The graph of the classic baseline (see :mod:`models.families.classic.config`)."""
    c = config
    fin, fd = c.in_format.frac_bits, c.dot_format.frac_bits
    fr = c.rsqrt_format.frac_bits
    g = GraphBuilder(f"the classic datapath of configuration {c.name!r}")
    for name in CLASSIC_INPUTS:
        g.input(name, c.in_format)
    sats = []
    for out, row in ROWS.items():
        for k in "xyz":
            g.step = f"{row}{k}*a{k}"
            g.mul(g.step, f"{row}{k}", f"a{k}")
        g.step = out
        g.add(f"{out}.sum", [(1, f"{row}{k}*a{k}") for k in "xyz"])
        g.quantize(out, f"{out}.sum", 2 * fin, c.dot_format, c.dot_rounding, term="round_dot",
                   flag=f"sat_{out}")
        sats.append(f"sat_{out}")
    for out in ROWS:
        g.step = f"{out}*{out}"
        g.square(g.step, out)
    g.step = "L2"
    g.add("L2", [(1, f"{out}*{out}") for out in ROWS])
    g.step = "addr"
    g.window_index("addr", "L2", flag="l2_range", fraction="frac", shift=2 * fd - c.cell_bits,
                   low=c.low_address, entries=c.rsqrt_entries,
                   fraction_bits=c.rsqrt_fraction_bits)
    sats.append("l2_range")
    r0, d = rsqrt_tables(c)
    g.step = "rom"
    g.rom("R0", "addr", r0, fr)
    r = "R0"
    if c.rsqrt_method == "linear":
        g.rom("D", "addr", d, fr)
        g.step = "D*frac"
        g.mul("D*frac", "D", "frac")
        g.step = "R"
        g.shift("corr", "D*frac", c.rsqrt_fraction_bits, c.rsqrt_rounding, term="rsqrt_round")
        r = g.add("R", [(1, "R0"), (-1, "corr")])
    for out in ROWS:
        g.step = f"{out}*R"
        g.mul(g.step, out, r)
    g.step = "out"
    outs = []
    for out in ROWS:
        v, flag = g.quantize(f"out_{out}", f"{out}*R", fd + fr, c.out_format, c.out_rounding,
                             term="round_out", flag=f"sat_out_{out}")
        outs.append(v)
        sats.append(flag)
    g.output(outs, g.pack("flags", [(Flag.SAT, s) for s in sats]))
    return g.build()


def rsqrt_words(config):
    """The rsqrt table as one word per cell, for a contents file and the FPGA flow's ROM
    ceiling: R0 in the low ``rsqrt_format.width`` bits, D (``"linear"``) above it.

    Returns
    -------
    words : (entries,) int64
    width : int, bits of a word
    layout : str, what the bits hold
    """
    r0, d = rsqrt_tables(config)
    low = config.rsqrt_format.width
    if config.rsqrt_method == "table":
        return r0, low, f"R0 ({config.rsqrt_format}) in bits 0-{low - 1}"
    return pack_words(r0, d, config.rsqrt_format, "R0", "D (R codes)")


def rsqrt_contents(config):
    """The rsqrt table as a Verilog ``$readmemh`` file: one word a line (:func:`rsqrt_words`),
    lowercase hex zero-padded, line k for cell k."""
    words, width, _ = rsqrt_words(config)
    digits = -(-width // 4)
    return "\n".join(format(int(w), f"0{digits}x") for w in words) + "\n"
