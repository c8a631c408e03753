"""A second, independent implementation of the classic baseline in plain Python integers,
written from the models.families.classic.config docstring, one vector at a time. Slow; it exists to check
the fast model (it shares only the table's words, which tests/models/test_baseline.py checks
on their own)."""

from tangent_unit.models.families.classic.datapath import rsqrt_tables


def _q(value, shift, rounding):
    if shift <= 0:
        return value << -shift
    if rounding == "nearest":
        value += 1 << (shift - 1)
    return value >> shift


def _sat(value, fmt):
    lo, hi = fmt.min_code, fmt.max_code
    return min(max(value, lo), hi), not lo <= value <= hi


def classic_scalar(a, t, b, n, c):
    """Codes (x, y, z) and the SAT flag (0 or 1) of one vector: a, t, b, n tuples of codes."""
    fin, fd = c.in_format.frac_bits, c.dot_format.frac_bits
    fr, fout = c.rsqrt_format.frac_bits, c.out_format.frac_bits
    sat = False
    dots = []
    for row in (t, b, n):
        total = sum(int(r) * int(x) for r, x in zip(row, a))
        value, clipped = _sat(_q(total, 2 * fin - fd, c.dot_rounding), c.dot_format)
        dots.append(value)
        sat |= clipped
    r, clipped = rsqrt_scalar(sum(v * v for v in dots), c)
    sat |= clipped
    out = []
    for v in dots:
        value, clipped = _sat(_q(v * r, fd + fr - fout, c.out_rounding), c.out_format)
        out.append(value)
        sat |= clipped
    return tuple(out), int(sat)


def rsqrt_scalar(l2, c):
    """R (a code of ``rsqrt_format``) of the L2 code ``l2`` (2 * dot fraction bits), and
    whether L2 was outside the table."""
    fd = c.dot_format.frac_bits
    # The table's cells are 2 / entries wide on [0, 2): the address is L2's top bits.
    cell_bits = c.rsqrt_entries.bit_length() - 2
    shift = 2 * fd - cell_bits
    k = l2 >> shift
    low = round(c.rsqrt_min * c.rsqrt_entries / 2)
    clipped = not low <= k < c.rsqrt_entries
    k = min(max(k, low), c.rsqrt_entries - 1)
    w = c.rsqrt_fraction_bits
    fraction = (l2 >> (shift - w)) % (1 << w)
    r0, d = rsqrt_tables(c)
    r = int(r0[k])
    if c.rsqrt_method == "linear":
        r -= _q(int(d[k]) * fraction, w, c.rsqrt_rounding)
    return r, clipped
