"""Planted bugs in the Python that generates the model and the RTL: a table of single-point
source mutations of the datapath's code, for ``tangent-unit mutate`` (:mod:`sim.mutation_runner`).

Each :class:`SourceMutant` replaces one exact piece of text of one file (found exactly once:
a table that no longer matches its file fails its test instead of planting nothing) by
another, which still parses: every mutant is a fault in what the code computes, not a syntax
error. They cover the RTL arithmetic (:mod:`rtl._arith`) and builder
(:mod:`rtl.tangent_unit`, :mod:`rtl._dataflow`), the ROM generator
(:mod:`models.families.formula9.rom`, the keys of :mod:`models.families.ny` and ``nxz``), the
model's shared pieces (the graph, the formats, the evaluator) and the flags.

The graph (:mod:`models.datapaths`), the formats, the ROM contents and the flags feed the
bit-exact model and the RTL alike, so a mutant there changes both the same way: the
model-against-RTL comparisons cannot see it, and it must be killed by the tests that check the
model against something else (the float64 reference within the error budget, the second
scalar model, the ROM's independent oracle). That is what the mutants of those files show.

The rooms beyond the datapath (the renderer, the benchmark, the command line, the FPGA reports
and the timing-closed plan) have tables of their own in :mod:`sim.mutants`, joined here into
:data:`MUTANTS`; each of their mutants names the tests that exist for its bug.

The mutants of the Verilog text the RTL exports are :mod:`sim.mutations`.
"""

import importlib

from ._mutant import NotApplicable, SourceMutant, mutated_text
from .mutants import TABLES

__all__ = ["SourceMutant", "MUTANTS", "KINDS", "NotApplicable", "mutant", "mutated_text",
           "DATAPATH_KINDS"]

#: What a mutant of the datapath's code plants, one word for the table.
DATAPATH_KINDS = ("saturation bound", "shift amount", "rounding", "ROM value", "ROM index",
                  "flags", "multiplexer select", "valid timing", "ready gating", "sign",
                  "value range")


def _m(id, path, old, new, kind, fault, equivalent=""):
    return SourceMutant(id, path, old, new, kind, fault, equivalent)


_FIXED, _GRAPH = "models/fixed.py", "models/graph.py"
_PATHS = "models/families/formula9/datapath.py"
_ROM, _OPS, _FLAGS = "models/families/formula9/rom.py", "models/ops.py", "models/flags.py"
_TABLES, _NY, _NXZ = "models/tables.py", "models/families/ny/key.py", "models/families/nxz/key.py"
_NY_RTL, _NXZ_RTL = "models/families/ny/rtl.py", "models/families/nxz/rtl.py"
_ARITH, _UNIT, _PLAN = "rtl/_arith.py", "rtl/tangent_unit.py", "rtl/_dataflow.py"
#: The comment between SAT and POLE in models/flags.py (the swap spans it).
_POLE_DOC = ("    #: |Ny| fell beyond the last ROM cell (the pole, |Ny| = 1, or a non-unit N "
             "past it);\n    #: the configuration's ``pole_policy`` decided the output.\n    ")

_DATAPATH = (
    # -- the formats and the graph (shared by the model and the RTL) --------------------------
    _m("fixed-max-code", _FIXED,
       "return (1 << (self.int_bits + self.frac_bits)) - 1",
       "return (1 << (self.int_bits + self.frac_bits))",
       "saturation bound", "every format's largest code one too large"),
    _m("fixed-encode-truncates", _FIXED,
       "np.floor(values * (1 << self.frac_bits) + 0.5)",
       "np.floor(values * (1 << self.frac_bits))",
       "rounding", "float inputs truncated to codes instead of rounded"),
    _m("graph-subtrahend-range", _OPS,
       "lo = sum(x.lo if s > 0 else -x.hi for s, x in zip(signs, v))",
       "lo = sum(x.lo if s > 0 else -x.lo for s, x in zip(signs, v))",
       "value range", "a difference's lowest value taken from the wrong end of the subtrahend"),
    _m("graph-nearest-error", _GRAPH,
       "return 2.0 ** (shift - 1 - src_frac)",
       "return 2.0 ** (shift - 2 - src_frac)",
       "rounding", "the error budget's term for round-to-nearest halved"),
    _m("xn-sign", _PATHS,
       'g.add("Xn.sum", [(1, "ax*nz"), (-1, "az*nx")])',
       'g.add("Xn.sum", [(1, "ax*nz"), (1, "az*nx")])',
       "sign", "Xn = ax*nz + az*nx"),
    _m("yn-sign", _PATHS,
       'g.add("Yn.sum", [(1, "ay.aligned"), (-1, "ny*D")])',
       'g.add("Yn.sum", [(1, "ay.aligned"), (1, "ny*D")])',
       "sign", "Yn = ay + ny*D"),
    _m("d-rounding", _PATHS,
       'g.quantize("D", "S", 2 * fin, c.dot_format, c.dot_rounding,',
       'g.quantize("D", "S", 2 * fin, c.dot_format, "truncate",',
       "rounding", "D always truncated (dot_rounding ignored)"),
    _m("h-sign", _NXZ,
       'return g.add("h", [(1, "nx*nx"), (1, "nz*nz")])',
       'return g.add("h", [(1, "nx*nx"), (-1, "nz*nz")])',
       "sign", "the ROM key h = nx^2 - nz^2"),
    _m("pole-select-swapped", _PATHS,
       'x = g.select("x.pole", "pole", "x.axis", x)',
       'x = g.select("x.pole", "pole", x, "x.axis")',
       "multiplexer select", "x is the axis frame off the pole and the formula at it"),
    _m("axis-sign-swapped", _PATHS,
       'g.select("y.axis_src", "ny<0", "az", "-az")',
       'g.select("y.axis_src", "ny<0", "-az", "az")',
       "multiplexer select", "the axis frame's y = +sign(ny) az"),
    _m("flag-bits-swapped", _PATHS,
       "[(Flag.POLE, pole), *((Flag.SAT, s) for s in sats)]",
       "[(Flag.SAT, pole), *((Flag.POLE, s) for s in sats)]",
       "flags", "the pole raises SAT and a saturation raises POLE"),
    _m("sat-d-unflagged", _PATHS,
       'sats = ["sat_d", "sat_xn",',
       'sats = ["sat_xn",',
       "flags", "a saturated D raises no flag"),
    # -- the ROM: its index and its contents ------------------------------------------------
    _m("uniform-index-shift", _NY,
       "shift = frac - config.rom_index_bits",
       "shift = frac - config.rom_index_bits + 1",
       "shift amount", "the uniform index drops one bit too many"),
    _m("index-round-half-down", _NY,
       "address = np.add(key, 1 << (shift - 1), out=out)",
       "address = np.add(key, (1 << (shift - 1)) - 1, out=out)",
       "rounding", "the nearest index rounds ties down"),
    _m("segmented-pole-bound", _NY,
       "pole = u < 0",
       "pole = u <= 0",
       "saturation bound", "|Ny| = 1 - ulp counted as the pole"),
    _m("segment-offset", _TABLES,
       "segment = np.maximum(exponent - mbits + 1, 0)",
       "segment = np.maximum(exponent - mbits, 0)",
       "ROM index", "the segment number one too small"),
    _m("mantissa-shift", _TABLES,
       "np.right_shift(u, np.maximum(exponent - mbits, 0))",
       "np.right_shift(u, np.maximum(exponent - mbits + 1, 0))",
       "shift amount", "the cell bits taken one place too low"),
    _m("rom-rounding-swapped", _ROM,
       'if config.rom_rounding == "nearest":',
       'if config.rom_rounding != "nearest":',
       "rounding", "ROM values truncated where they should round and the other way"),
    _m("grid-half-cell-low", _NY,
       "return np.arange(config.rom_entries) / config.rom_entries",
       "return (np.arange(config.rom_entries) - 0.5) / config.rom_entries",
       "ROM value", "a uniform grid cell holds R half a cell below k / entries"),
    _m("minimax-arithmetic-mean", _ROM,
       "values = 2.0 / (1.0 / r_of_key(k_lo, config) + 1.0 / r_of_key(k_hi, config))",
       "values = (r_of_key(k_lo, config) + r_of_key(k_hi, config)) / 2.0",
       "ROM value", "a minimax cell holds the arithmetic mean of its ends"),
    _m("h-cell-upper-end", _NXZ,
       "return lo * ulp, (hi + 1) * ulp",
       "return lo * ulp, (hi + 2) * ulp",
       "ROM value", "an h cell's upper end one code past the next cell's first"),
    _m("pole-address", _NY,
       'return config.rom_entries - 1 if rom_scheme(config)[1] == "uniform" else 0',
       'return config.rom_entries - 2 if rom_scheme(config)[1] == "uniform" else 0',
       "ROM index", "the clamp policy reads the second last entry at the pole"),
    # -- the bit-exact model's evaluator ----------------------------------------------------
    _m("model-shift-amount", _OPS,
       'return [f"{r} = np.right_shift({args[0]}, {k}, out={o})"]',
       'return [f"{r} = np.right_shift({args[0]}, {k + 1}, out={o})"]',
       "shift amount", "a truncating shift drops one bit more"),
    _m("model-round-half-down", _OPS,
       'return [f"np.add({args[0]}, {1 << (k - 1)}, out={o})",',
       'return [f"np.add({args[0]}, {(1 << (k - 1)) - 1}, out={o})",',
       "rounding", "round to nearest rounds ties down"),
    _m("model-sat-flag-at-max", _OPS,
       'f"    {out[1]} = ({o} < {lo}) | ({o} > {hi})"',
       'f"    {out[1]} = ({o} < {lo}) | ({o} >= {hi})"',
       "saturation bound", "the largest code raises SAT"),
    _m("model-clip-skipped", _OPS,
       "if lo <= src.lo and src.hi <= hi:",
       "if lo <= src.lo or src.hi <= hi:",
       "saturation bound", "no clip where one side of the range fits"),
    _m("model-select-inverted", _OPS,
       'f"    np.copyto({o}, {args[1]}, where={args[0]})",',
       'f"    np.copyto({o}, {args[1]}, where=~{args[0]})",',
       "multiplexer select", "a select takes its then-side where the condition is 0"),
    _m("model-flags-overwrite", _OPS,
       'f"    flags[{arg}] |= {int(bit)}"',
       'f"    flags[{arg}] = {int(bit)}"',
       "flags", "each flag overwrites the word instead of OR-ing its bit in"),
    _m("model-key-abs-dropped", _NY,
       "key = np.abs(key, out=out)",
       "key = key",
       "ROM index", "the ROM indexed by Ny, not |Ny|"),
    _m("model-negative-at-zero", _OPS,
       'return [f"{r} = np.less({args[0]}, 0)"]',
       'return [f"{r} = np.less_equal({args[0]}, 0)"]',
       "sign", "zero counts as negative"),
    # -- the flags --------------------------------------------------------------------------
    _m("flag-values-swapped", _FLAGS,
       "SAT = 1\n" + _POLE_DOC + "POLE = 2\n",
       "SAT = 2\n" + _POLE_DOC + "POLE = 1\n",
       "flags", "SAT is bit 1 and POLE bit 0, in the model and the RTL alike"),
    _m("rtl-flag-bits", _FLAGS,
       "RTL_FLAG_BITS = 2",
       "RTL_FLAG_BITS = 1",
       "flags", "the RTL's flags port drops POLE"),
    # -- the RTL arithmetic ---------------------------------------------------------------
    _m("rtl-sat-low-bound", _ARITH,
       "low.eq(x < lo if can_low else 0)",
       "low.eq(x <= lo if can_low else 0)",
       "saturation bound", "the smallest code raises SAT"),
    _m("rtl-sat-high-bound", _ARITH,
       "high.eq(x > hi if can_high else 0)",
       "high.eq(x >= hi if can_high else 0)",
       "saturation bound", "the largest code raises SAT"),
    _m("rtl-sat-ends-swapped", _ARITH,
       "out.eq(Mux(low, Const(lo, shape), Mux(high, Const(hi, shape), x)))",
       "out.eq(Mux(low, Const(hi, shape), Mux(high, Const(lo, shape), x)))",
       "multiplexer select", "saturation clips to the opposite end"),
    _m("rtl-index-round-half-down", _NY_RTL,
       "index = (mag + (1 << (shift - 1))) >> shift",
       "index = (mag + (1 << (shift - 1)) - 1) >> shift",
       "rounding", "the nearest index rounds ties down"),
    _m("rtl-segmented-pole-bound", _NY_RTL,
       "pole.eq(mag >= (1 << frac))",
       "pole.eq(mag > (1 << frac))",
       "saturation bound", "|Ny| = 1 exactly is not the pole"),
    _m("rtl-ones-complement", _NY_RTL,
       "u.eq(Mux(pole, 0, ~mag[:frac]))",
       "u.eq(Mux(pole, 0, -mag[:frac]))",
       "ROM index", "u = 1 - |Ny| (two's complement), one code off"),
    _m("rtl-normal-bound", _ARITH,
       "normal.eq(exponent >= mbits)",
       "normal.eq(exponent > mbits)",
       "ROM index", "the first normal segment taken for the subnormal one"),
    _m("rtl-segment-offset", _ARITH,
       "segment.eq(Mux(normal, exponent - (mbits - 1), 0))",
       "segment.eq(Mux(normal, exponent - mbits, 0))",
       "ROM index", "the segment number one too small"),
    _m("rtl-h-key-shift", _NXZ_RTL,
       "u.eq(key >> frac)",
       "u.eq(key >> (frac - 1))",
       "shift amount", "the h key keeps one fraction bit too many"),
    _m("rtl-leading-one", _ARITH,
       "    for k in range(width):\n",
       "    for k in range(width - 1):\n",
       "ROM index", "the leading-one search skips the top bit"),
    # -- the RTL builder --------------------------------------------------------------------
    _m("rtl-shift-amount", _UNIT,
       "self._result(node, x >> k)",
       "self._result(node, x >> (k - 1))",
       "shift amount", "a shift drops one bit too few"),
    _m("rtl-round-half-down", _UNIT,
       "x = x + (1 << (k - 1))",
       "x = x + (1 << (k - 1)) - 1",
       "rounding", "round to nearest rounds ties down"),
    _m("rtl-select-swapped", _UNIT,
       "self._result(node, Mux(*self._args(node)))",
       "self._result(node, Mux(self._args(node)[0], *self._args(node)[:0:-1]))",
       "multiplexer select", "a select takes its else-side where the condition is 1"),
    _m("rtl-negative-at-zero", _UNIT,
       "self._result(node, self._args(node)[0] < 0)",
       "self._result(node, self._args(node)[0] <= 0)",
       "sign", "zero counts as negative"),
    _m("rtl-subtraction-lost", _UNIT,
       "total = total + term if sign > 0 else total - term",
       "total = total + term",
       "sign", "a sum adds the terms it should subtract"),
    _m("rtl-flags-any-all", _UNIT,
       "Cat(*bits[1 << k]).any()",
       "Cat(*bits[1 << k]).all()",
       "flags", "SAT only where every saturation clipped"),
    _m("rtl-flag-order", _UNIT,
       "for k in range(rtl_flag_bits(self.config))))",
       "for k in reversed(range(rtl_flag_bits(self.config)))))",
       "flags", "the flags word's bits in reverse order"),
    _m("rtl-mux-default", _UNIT,
       "uses.sort(key=lambda use: use[0])",
       "uses.sort(key=lambda use: -use[0])",
       "multiplexer select", "a shared multiplier's default is its latest product"),
    _m("rtl-mux-select-stage", _UNIT,
       "holds = self.valid[slot.cycle]",
       "holds = self.valid[slot.cycle - 1]",
       "multiplexer select", "a shared multiplier selects on the previous stage's valid"),
    _m("rtl-out-valid-early", _UNIT,
       "unit.o.valid.eq(self.valid[latency]),",
       "unit.o.valid.eq(self.valid[latency - 1]),",
       "valid timing", "out_valid a cycle before the data"),
    _m("rtl-valid-ignores-stall", _UNIT,
       "        with m.If(self.advance):\n"
       "            m.d.sync += [self.valid[k + 1].eq(self.valid[k]) for k in range(latency)]",
       "        if True:\n"
       "            m.d.sync += [self.valid[k + 1].eq(self.valid[k]) for k in range(latency)]",
       "valid timing", "the valid bits move on while the pipeline is stalled"),
    _m("rtl-rom-enable", _UNIT,
       "enable = self.advance & self.valid[cycle]",
       "enable = self.advance",
       "valid timing", "the held ROM read reloads without a vector"),
    _m("rtl-held-register-load", _UNIT,
       "with self.m.If(self.advance & self.valid[reg.first - 1]):",
       "with self.m.If(self.advance):",
       "valid timing", "a shared register reloads without a vector"),
    _m("rtl-ready-ignores-advance", _UNIT,
       "unit.i.ready.eq(self.advance & ~blocked & ~in_reset),",
       "unit.i.ready.eq(~blocked & ~in_reset),",
       "ready gating", "in_ready high while the pipeline is stalled"),
    _m("rtl-transfer-without-ready", _UNIT,
       "self.transfer.eq(unit.i.valid & unit.i.ready)",
       "self.transfer.eq(unit.i.valid)",
       "ready gating", "a vector enters whenever valid is high"),
    _m("rtl-credit-bound", _UNIT,
       "unit.i.ready.eq((inside < depth) & ~blocked & ~in_reset),",
       "unit.i.ready.eq((inside <= depth) & ~blocked & ~in_reset),",
       "ready gating", "the timing-closed unit takes one vector more than its buffer holds"),
    _m("rtl-buffer-depth", _UNIT,
       "return -(-(plan.latency + 1) // plan.min_distance) + 1",
       "return -(-(plan.latency + 1) // plan.min_distance)",
       "ready gating", "the timing-closed output buffer one vector short"),
    _m("rtl-delay-read-late", _UNIT,
       "read.addr.eq((counter - (d.delay - 1))[:bits]),",
       "read.addr.eq((counter - d.delay)[:bits]),",
       "valid timing", "a delay memory reads the word written a cycle before its own"),
    _m("rtl-delay-pad-skipped", _UNIT,
       "self.segments = {(s.value, s.start + s.pad + 1): s",
       "self.segments = {(s.value, s.start + 1): s",
       "valid timing", "a segment goes into its delay memory without its pad registers"),
    _m("plan-shared-register", _PLAN,
       "return all(d in always for d in range(1, last - first + 1))",
       "return all(d in always for d in range(1, last - first))",
       "valid timing", "a register shared across cycles two vectors can be in at once"),
    _m("plan-closed-product-delay", _PLAN,
       "step_delay, mul_delay = (1, 2) if closed else (0, 1)",
       "step_delay, mul_delay = (1, 1) if closed else (0, 1)",
       "valid timing", "a timing-closed product read a cycle before its register holds it"),
    # -- run-time skip (Config.skip) --------------------------------------------------------
    _m("skip-sign", _PATHS,
       'g.is_negative("lit", "-S")',
       'g.is_negative("lit", "S")',
       "sign", "the short path taken where A . N > 0 instead of <= 0"),
    _m("skip-cull-ignored", _PATHS,
       "g.clear(SKIP_VALUE, \"lit\", CULL)",
       "g.clear(SKIP_VALUE, \"lit\", \"lit\")",
       "flags", "the cull bit is ignored: the short path is never taken"),
    _m("skip-pole-kept", _PATHS,
       'pole = g.clear("pole.live", SKIP_VALUE, "pole")',
       'pole = "pole"',
       "flags", "a vector on the short path still reports POLE"),
    _m("rtl-skip-mux", _UNIT,
       "holds = holds & ~self._get(self.plan.skip.value, slot.cycle)",
       "holds = holds",
       "multiplexer select", "a skipped vector's cancelled slots keep the shared multiplier"),
    _m("rtl-skip-soft", _UNIT,
       "terms += [self.valid[d] & ~self.values[skip.value, d] for d in sorted(skip.soft)]",
       "terms += [self.valid[d] & self.values[skip.value, d] for d in sorted(skip.soft)]",
       "ready gating", "a soft distance holds the next vector off only after a skipped one"),
    _m("plan-skip-hard", _PLAN,
       "if any(b.cycle - a.cycle == d and b.product not in cancelled",
       "if any(b.cycle - a.cycle == d and b.product in cancelled",
       "valid timing", "a distance that collides on a slot never cancelled counts as soft"),
)


_ROOMS = [importlib.import_module(f"{__package__}.mutants.{name}") for name in TABLES]

#: Every planted bug: the datapath's, then each room's (:data:`sim.mutants.TABLES`).
MUTANTS = _DATAPATH + tuple(m for room in _ROOMS for m in room.MUTANTS)

#: Every kind a mutant plants, the datapath's and then each room's own.
KINDS = tuple(dict.fromkeys((*DATAPATH_KINDS, *(k for room in _ROOMS for k in room.KINDS))))


def mutant(id):
    """The mutant called ``id``."""
    for m in MUTANTS:
        if m.id == id:
            return m
    raise ValueError(f"unknown mutant {id!r}; expected one of {', '.join(m.id for m in MUTANTS)}")
