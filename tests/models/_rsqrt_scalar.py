"""A second, independent implementation of the renormalizing datapath (``r_from = "rsqrt"``)
in plain Python integers, written from :mod:`models.families.rsqrt.datapath`'s docstring, one vector at a time.
It shares only the table's words with the model."""

from tangent_unit.models.families.rsqrt.datapath import rsqrt_layout, rsqrt_tables


def _q(value, shift, rounding="nearest"):
    if shift <= 0:
        return value << -shift
    if rounding == "nearest":
        value += 1 << (shift - 1)
    return value >> shift


def _sat(value, bits, signed=True):
    lo, hi = (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)
    return min(max(value, lo), hi), not lo <= value <= hi


def rsqrt_scalar(a, n, c):
    """(x, y, z), flags for one vector of in-range integer codes (16-bit intermediates, as
    the preset ``floor`` has them: s1.14 inputs, outputs and operands)."""
    ax, ay, az = (int(v) for v in a)
    nx, ny, nz = (int(v) for v in n)
    fi = c.in_format.frac_bits
    f2 = 2 * fi
    fo = c.out_format.frac_bits
    fc = c.rom_format.frac_bits
    wn = c.num_format.width
    fn = c.num_format.frac_bits
    abits, w, low = rsqrt_layout(c)
    c0, d = rsqrt_tables(c)
    sat = False
    h = nx * nx + nz * nz
    n2 = h + ny * ny
    p = ax * nx + az * nz
    s = p + ay * ny
    xn = ax * nz - az * nx
    k = 0
    while k < fi and (h << (2 * (k + 1))) < 1 << (f2 + 2):
        k += 1
    m = h << (2 * k)
    address = m >> (f2 - abits)
    pole = not low <= address < c.rom_entries     # h = 0, or h >= 4 (|N| >= 2)
    address = min(max(address, low), c.rom_entries - 1)
    frac = (m >> (f2 - abits - w)) & ((1 << w) - 1)
    cc = int(c0[address]) + _q(int(d[address]) * frac, w)
    cc = min(cc, c.rom_format.max_code)
    # x = X' - q(X') c
    xk, f = _sat(xn << k, f2 + 2)                          # s1.2F
    sat |= f
    xq, f = _sat(_q(xk, f2 - fn), wn)
    sat |= f
    x = _q((xk << (fn + fc - f2)) - xq * cc, fn + fc - fo, c.out_rounding)
    # Y' = ay q(H') - ny q(P'), H' unsigned one bit finer
    hk, f = _sat(h << k, f2 + 1, signed=False)             # u1.2F
    sat |= f
    pk, f = _sat(p << k, f2 + 2)
    sat |= f
    hq, f = _sat(_q(hk, f2 - fn - 1), wn, signed=False)
    sat |= f
    pq, f = _sat(_q(pk, f2 - fn), wn)
    sat |= f
    yk = ay * hq - ((ny * pq) << 1)                          # fi + fn + 1 fraction bits
    yq, f = _sat(_q(yk, fi + 1), wn)
    sat |= f
    big = (yk << (fc - fi - 1)) - yq * cc                   # fn + fc fraction bits
    fd = c.dot_format.frac_bits
    ybq, f = _sat(_q(big, fn + fc - fd), c.dot_format.width)
    sat |= f
    # d = (1 - n2) / 2 with 2F + 1 fraction bits, in in_format's width
    dd, f = _sat((1 << f2) - n2, c.in_format.width)
    sat |= f
    sq, f = _sat(_q(s, f2 - fd), c.dot_format.width)
    sat |= f
    fg = fd + f2 + 1                                        # the products q(S) d, q(Y) d
    z = _q((s << 2) + _q(sq * dd, fg - f2 - 2), f2 + 2 - fo, c.out_rounding)
    y = _q(big + _q(ybq * dd, fg - fn - fc), fn + fc - fo, c.out_rounding)
    if pole and c.pole_policy == "axis":
        x = _q(ax, fi - fo, c.out_rounding)
        y = _q((1 if ny < 0 else -1) * az, fi - fo, c.out_rounding)
    out = []
    for v in (x, y, z):
        v, f = _sat(v, c.out_format.width)
        sat |= f
        out.append(v)
    return tuple(out), int(sat) | (2 if pole else 0)
