"""Formula (9)'s datapath (the ``ny`` and ``nxz`` families), a :class:`~models.graph.Graph`
built from a configuration.

Formula (9) of the paper, with the quantization points named by the configuration's fields::

    S  = ax*nx + ay*ny + az*nz                      exact
    D  = q(S,            dot_format, dot_rounding)  Axyz as an operand
    Xn = q(ax*nz - az*nx, num_format, num_rounding)
    Yn = q(ay - ny*D,     num_format, num_rounding)
    R  = rom[index(key)]                            rom_format, rom_rounding
    x  = q(Xn*R, out_format, out_rounding)
    y  = q(Yn*R, out_format, out_rounding)
    z  = q(S,    out_format, out_rounding)

where the key is |Ny| (``r_from="ny"``, the paper) or h = nx*nx + nz*nz (``"nxz"``: two
more products). The input ports are the world components; with ``config.axis`` other than
``"y"`` the formula's ax..nz read them through the cyclic permutation of :mod:`models.axes`
(wiring: the ports feed other operands). Every ``q`` saturates and raises the SAT flag; the
pole policy ``"axis"`` replaces x, y by (ax, -sign(ny) az) where the key is beyond the last
cell. Run-time skip (``config.skip = "facing"``) adds the one-bit input ``cull`` and::

    skip = cull and S <= 0                          after the first three products
    x, y = 0, 0 where skip                          Xn*R, Yn*R need not run
    SAT, POLE of x and y cleared where skip; SKIP set

The asset's frame (``config.frame = "asset"``) adds the inputs ``fc``, ``fs`` (the cosine and
sine of the asset's tangent about N in the unit's frame, ``config.frame_format``) and the
one-bit ``fw`` (1 where the asset's bitangent is -N x T), and rotates the unit frame's
outputs into the asset's, after the pole policy and before run-time skip's clearing::

    xu, yu = sat(x), sat(y)                         out_format
    x = q(fc*xu + fs*yu,       out_format, out_rounding)
    y = q(+-(fc*yu - fs*xu),   out_format, out_rounding)    - where fw

(:func:`asset_frame`; the normal map is then the asset's own, not converted).
"""

from tangent_unit.models.axes import unit_order
from tangent_unit.models.flags import Flag, in_asset_frame
from tangent_unit.models.graph import GraphBuilder
from tangent_unit.models.ports import (CULL, CULL_FORMAT, INPUTS, OUTPUTS, SKIP_VALUE, asset_frame,
                                       frame_inputs)
from .key import key_of
from .rom import rom_codes

__all__ = ["formula9_datapath", "FORMULA9_PRODUCTS"]

#: The eight products of formula (9): name -> (left, right) operands.
FORMULA9_PRODUCTS = {
    "ax*nx": ("ax", "nx"), "ay*ny": ("ay", "ny"), "az*nz": ("az", "nz"),
    "ax*nz": ("ax", "nz"), "az*nx": ("az", "nx"),
    "ny*D": ("ny", "D"), "Xn*R": ("Xn", "R"), "Yn*R": ("Yn", "R"),
}


def formula9_datapath(config):
    """The graph of formula (9) for ``config`` (its key from the family: :func:`key_of`).

    Raises
    ------
    models.graph.GraphError
        An intermediate would be wider than the model's 64-bit integers allow.
    """
    c = config
    fin = c.in_format.frac_bits
    g = GraphBuilder(f"the datapath of configuration {c.name!r}")
    # Port k of A (and of N) is the world component k; the formula's component j reads the
    # world component unit_order[j].
    order = unit_order(c.axis)
    for port in INPUTS:
        vector, k = port[0], "xyz".index(port[1])
        g.input(vector + "xyz"[order.index(k)], c.in_format, port=port)
    skipping = c.skip != "none"
    if skipping:
        g.input(CULL, CULL_FORMAT)
    frame_inputs(g, c)
    # R: the key, its ROM address and the pole flag, the ROM read.
    key = key_of(c).graph_key(g, c)
    g.step = "addr"
    g.rom_index("addr", key, pole="pole", key=c.r_from, config=c, entries=c.rom_entries)
    g.step = "rom"
    g.rom("R", "addr", rom_codes(c), c.rom_format.frac_bits)
    for name in ("ax*nx", "ay*ny", "az*nz", "ax*nz", "az*nx"):
        g.step = name
        g.mul(name, *FORMULA9_PRODUCTS[name])
    g.step = "S"
    g.add("S", [(1, "ax*nx"), (1, "ay*ny"), (1, "az*nz")])
    if skipping:
        # A . N > 0 is -S < 0; the short path is taken where cull is set and it is not.
        g.step = "skip"
        g.negate("-S", "S")
        g.is_negative("lit", "-S")
        g.clear(SKIP_VALUE, "lit", CULL)
    g.step = "D"
    g.quantize("D", "S", 2 * fin, c.dot_format, c.dot_rounding, term="round_d", flag="sat_d")
    g.step = "Xn"
    g.add("Xn.sum", [(1, "ax*nz"), (-1, "az*nx")])
    g.quantize("Xn", "Xn.sum", 2 * fin, c.num_format, c.num_rounding, term="round_xn",
               flag="sat_xn")
    g.step = "ny*D"
    g.mul("ny*D", "ny", "D")
    g.step = "Yn"
    fyn = fin + c.dot_format.frac_bits
    g.shift("ay.aligned", "ay", -c.dot_format.frac_bits)
    g.add("Yn.sum", [(1, "ay.aligned"), (-1, "ny*D")])
    g.quantize("Yn", "Yn.sum", fyn, c.num_format, c.num_rounding, term="round_yn",
               flag="sat_yn")
    for name in ("Xn*R", "Yn*R"):
        g.step = name
        g.mul(name, *FORMULA9_PRODUCTS[name])
    # The unit frame's x and y: in the output step, or in a step each where the rotation
    # into the asset's frame reads them (x as soon as Xn*R exists).
    asset = in_asset_frame(c)
    g.step = "xu" if asset else "out"
    fprod = c.num_format.frac_bits + c.rom_format.frac_bits
    fout = c.out_format.frac_bits
    x = g.shift("x.q", "Xn*R", fprod - fout, c.out_rounding, term="round_out")
    g.step = "yu" if asset else "out"
    y = g.shift("y.q", "Yn*R", fprod - fout, c.out_rounding, term="round_out")
    g.step = "out"
    z = g.shift("z.q", "S", 2 * fin - fout, c.out_rounding, term="round_out")
    if c.pole_policy == "axis":
        # The limit of the frame with azimuth 0: (ax, -sign(ny) az, Axyz).
        g.step = "xu" if asset else "out"
        g.shift("x.axis", "ax", fin - fout, c.out_rounding)
        g.step = "yu" if asset else "out"
        g.is_negative("ny<0", "ny")
        g.negate("-az", "az")
        g.select("y.axis_src", "ny<0", "az", "-az")
        g.shift("y.axis", "y.axis_src", fin - fout, c.out_rounding)
        g.step = "xu" if asset else "out"
        x = g.select("x.pole", "pole", "x.axis", x)
        g.step = "yu" if asset else "out"
        y = g.select("y.pole", "pole", "y.axis", y)
    pole = "pole"
    sats = ["sat_d", "sat_xn", "sat_yn", "sat_x", "sat_y", "sat_z"]
    inner = 3           # the flags of the values inside the unit that only x and y read
    if in_asset_frame(c):
        x, y, frame_sats = asset_frame(g, c, x, y)
        sats[inner:inner] = frame_sats
        inner += len(frame_sats)
    if skipping:
        # The short path's x and y are 0, whatever its multipliers did; the flags that speak
        # of them are cleared.
        x = g.clear("x.skip", SKIP_VALUE, x)
        y = g.clear("y.skip", SKIP_VALUE, y)
        pole = g.clear("pole.live", SKIP_VALUE, "pole")
        sats[:inner] = [g.clear(f"{s}.live", SKIP_VALUE, s) for s in sats[:inner]]
    outs = []
    g.step = "out"
    for name, value in zip(OUTPUTS, (x, y, z)):
        outs.append(g.saturate(name, value, c.out_format, flag=f"sat_{name}")[0])
    flags = [(Flag.POLE, pole), *((Flag.SAT, s) for s in sats)]
    if skipping:
        flags.append((Flag.SKIP, SKIP_VALUE))
    g.output(outs, g.pack("flags", flags))
    return g.build()
