"""Facts of the datapath that follow from a configuration's formats: how many fraction bits
each quantization point drops, and how wide each intermediate value grows.

The model, the RTL and the error budget all read :func:`datapath_shifts`, so the three can
never disagree on where a binary point sits.
"""

from dataclasses import dataclass

__all__ = ["Shifts", "datapath_shifts", "datapath_widths", "MAX_INTERMEDIATE_BITS"]

#: The model computes in int64; every intermediate (sign included, and the carry of a
#: rounding adder) must fit with a bit to spare.
MAX_INTERMEDIATE_BITS = 62


@dataclass(frozen=True)
class Shifts:
    """Fraction bits dropped at each quantization point (negative: bits appended)."""

    dot: int    # S  (2 fin)        -> D    (dot_format)
    xnum: int   # ax*nz - az*nx     -> Xn   (num_format)
    ay: int     # ay (fin) aligned with ny*D (fin + fdot)
    ynum: int   # ay - ny*D         -> Yn   (num_format)
    out: int    # Xn*R, Yn*R        -> x, y (out_format)
    z: int      # S                 -> z    (out_format)
    axis: int   # ax, az            -> x, y at the pole, policy "axis"


def datapath_shifts(config):
    """The :class:`Shifts` of ``config``."""
    fin, fdot = config.in_format.frac_bits, config.dot_format.frac_bits
    fnum, from_ = config.num_format.frac_bits, config.rom_format.frac_bits
    fout = config.out_format.frac_bits
    return Shifts(dot=2 * fin - fdot, xnum=2 * fin - fnum, ay=fdot, ynum=fin + fdot - fnum,
                  out=fnum + from_ - fout, z=2 * fin - fout, axis=fin - fout)


def datapath_widths(config):
    """Bits (two's complement, sign included) of each intermediate before it is quantized,
    with one bit more where a rounding adder or a left shift can grow it.

    Returns
    -------
    dict, name -> bits
    """
    s = datapath_shifts(config)
    w_in, w_dot = config.in_format.width, config.dot_format.width
    w_num, w_rom = config.num_format.width, config.rom_format.width + 1   # R is unsigned

    def grown(bits, shift):
        return bits + (-shift if shift < 0 else 1)

    product_in = 2 * w_in
    return {
        "S = A.N": grown(product_in + 2, min(s.dot, s.z)),
        "ax*nz - az*nx": grown(product_in + 1, s.xnum),
        "ay - ny*D": grown(max(w_in + w_dot, w_in + s.ay) + 1, s.ynum),
        "Xn*R, Yn*R": grown(w_num + w_rom, s.out),
        "ax, az at the pole": grown(w_in + 1, s.axis),
    }
