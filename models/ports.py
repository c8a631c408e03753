"""The ports every datapath family shares: the input and output names, run-time skip's
one-bit input, the asset frame's inputs and the rotation into the asset's frame
(:func:`asset_frame`, four products after a family's unit-frame x and y)."""

from typing import NamedTuple

from .flags import in_asset_frame

__all__ = ["INPUTS", "OUTPUTS", "CULL", "CULL_FORMAT", "SKIP_VALUE", "FRAME_INPUTS",
           "FRAME_PRODUCTS", "frame_inputs", "asset_frame"]

#: The input values, in port order, and the output values.
INPUTS = ("ax", "ay", "az", "nx", "ny", "nz")
OUTPUTS = ("x", "y", "z")
#: The input port of run-time skip (after the six of :data:`INPUTS`), its format (one bit),
#: and the graph value that decides the short path.
CULL = "cull"


class _Bit(NamedTuple):
    """The format of a one-bit input (a FixedFormat has at least two bits)."""

    frac_bits: int = 0
    min_code: int = 0
    max_code: int = 1

    def __str__(self):
        return "u1.0"


CULL_FORMAT = _Bit()
SKIP_VALUE = "skip"
#: The input ports of the asset's frame (after ``cull``, where it is): the cosine, the sine,
#: the handedness bit.
FRAME_INPUTS = ("fc", "fs", "fw")
#: The four products of the rotation into the asset's frame: name -> (left, right), of the
#: unit frame's saturated outputs ``xu``, ``yu``.
FRAME_PRODUCTS = {"fc*xu": ("fc", "xu"), "fs*yu": ("fs", "yu"), "fc*yu": ("fc", "yu"),
                  "fs*xu": ("fs", "xu")}


def frame_inputs(g, config):
    """The ports of the asset's frame (:data:`FRAME_INPUTS`), where ``config.frame`` is
    ``"asset"``."""
    if in_asset_frame(config):
        g.input("fc", config.frame_format)
        g.input("fs", config.frame_format)
        g.input("fw", CULL_FORMAT)


def asset_frame(g, config, x, y):
    """Rotate the unit frame's ``x``, ``y`` (values with the output's binary point, not yet
    saturated) into the asset's frame (the module docstring); returns the new ``x``, ``y``
    (the output's binary point, not saturated) and the SAT flags of the unit frame's."""
    c = config
    ff = c.frame_format.frac_bits
    g.step = "xu"
    g.saturate("xu", x, c.out_format, flag="sat_xu")
    g.step = "yu"
    g.saturate("yu", y, c.out_format, flag="sat_yu")
    for name, (left, right) in FRAME_PRODUCTS.items():
        g.step = name
        g.mul(name, left, right)
    g.step = "xf"
    g.add("xf.sum", [(1, "fc*xu"), (1, "fs*yu")])
    x = g.shift("xf.q", "xf.sum", ff, c.out_rounding, term="round_frame")
    g.step = "yf"
    g.add("yf.sum", [(1, "fc*yu"), (-1, "fs*xu")])
    g.negate("-yf.sum", "yf.sum")
    g.select("yf.w", "fw", "-yf.sum", "yf.sum")
    y = g.shift("yf.q", "yf.w", ff, c.out_rounding, term="round_frame")
    return x, y, ["sat_xu", "sat_yu"]
