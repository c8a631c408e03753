"""A second, independent implementation of the datapath in plain Python integers, written from
the Config docstring, one vector at a time. Slow; it exists to check the fast model."""

from tangent_unit.models.rom import rom_codes


def _q(value, shift, rounding):
    if shift <= 0:
        return value << -shift
    if rounding == "nearest":
        value += 1 << (shift - 1)
    return value >> shift


def _sat(value, fmt):
    lo, hi = fmt.min_code, fmt.max_code
    return min(max(value, lo), hi), not lo <= value <= hi


def _float_style(u, m):
    if u < 1 << m:
        return u
    e = u.bit_length() - 1
    return ((e - m + 1) << m) | ((u >> (e - m)) & ((1 << m) - 1))


def _address_nxz(h, c):
    # R from a ROM on h = nx^2 + nz^2 (2F fraction bits): the index sees hk = h >> F,
    # float-style, hk = 0 is the pole (its nearest cell is hk = 1).
    hk = h >> c.in_format.frac_bits
    if hk == 0:
        return 1, True
    return _float_style(hk, c.rom_mantissa_bits), False


def _address(mag, c):
    frac = c.in_format.frac_bits
    if c.rom_index == "uniform":
        shift = frac - c.rom_index_bits
        k = (mag + (1 << (shift - 1))) >> shift if c.index_rounding == "nearest" and shift else \
            mag >> shift
        return (k, False) if k < c.rom_entries else (c.rom_entries - 1, True)
    if mag >= 1 << frac:
        return 0, True          # the cell of u = 0, nearest the pole
    return _float_style((1 << frac) - 1 - mag, c.rom_mantissa_bits), False


def scalar_transform(a, n, c, rom=None):
    """(x, y, z), flags for one vector of in-range integer codes."""
    if c.r_from == "rsqrt":
        from ._rsqrt_scalar import rsqrt_scalar
        return rsqrt_scalar(a, n, c)
    rom = rom_codes(c) if rom is None else rom
    ax, ay, az = (int(v) for v in a)
    nx, ny, nz = (int(v) for v in n)
    fi, fd, fn, fr, fo = (c.in_format.frac_bits, c.dot_format.frac_bits,
                          c.num_format.frac_bits, c.rom_format.frac_bits,
                          c.out_format.frac_bits)
    sat = False
    s = ax * nx + ay * ny + az * nz
    xn, f = _sat(_q(ax * nz - az * nx, 2 * fi - fn, c.num_rounding), c.num_format)
    sat |= f
    d, f = _sat(_q(s, 2 * fi - fd, c.dot_rounding), c.dot_format)
    sat |= f
    yn, f = _sat(_q((ay << fd) - ny * d, fi + fd - fn, c.num_rounding), c.num_format)
    sat |= f
    if c.r_from == "nxz":
        address, pole = _address_nxz(nx * nx + nz * nz, c)
    else:
        address, pole = _address(abs(ny), c)
    r = int(rom[address])
    x = _q(xn * r, fn + fr - fo, c.out_rounding)
    y = _q(yn * r, fn + fr - fo, c.out_rounding)
    z = _q(s, 2 * fi - fo, c.out_rounding)
    if pole and c.pole_policy == "axis":
        x = _q(ax, fi - fo, c.out_rounding)
        y = _q((1 if ny < 0 else -1) * az, fi - fo, c.out_rounding)
    out = []
    for v in (x, y, z):
        v, f = _sat(v, c.out_format)
        sat |= f
        out.append(v)
    return tuple(out), int(sat) | (2 if pole else 0)

