"""The one configuration object of a unit, shared by the model, ROM generator, RTL and reports.

A :class:`Config` names every choice: formats and rounding of each quantization point, the
ROM (entries, index scheme, value format, which value a cell stores), the pole policy and the
schedule. The arithmetic is fixed by these fields alone; the schedule only says how the RTL
spreads the same eight products over its multipliers and cycles.

The datapath (formula (9) of the paper), with the quantization points named by their fields::

    S  = ax*nx + ay*ny + az*nz                      exact
    D  = q(S,            dot_format, dot_rounding)  Axyz as an operand
    Xn = q(ax*nz - az*nx, num_format, num_rounding)
    Yn = q(ay - ny*D,     num_format, num_rounding)
    R  = rom[index(|ny|)]                           rom_format, rom_rounding
    x  = q(Xn*R, out_format, out_rounding)
    y  = q(Yn*R, out_format, out_rounding)
    z  = q(S,    out_format, out_rounding)

Every ``q`` saturates and sets :data:`~models.flags.Flag.SAT`.
"""

from dataclasses import dataclass, field, fields, replace
from functools import partial
import json
import math

from tangent_unit.registry import Registry
from ._fields import check_choices, check_name, coerce_formats, did_you_mean
from .axes import AXES
from .families import family_of, r_sources
from .fixed import FixedFormat, ROUNDINGS

__all__ = ["Config", "PRESETS", "preset", "preset_names", "closed_form", "CLOSED_SUFFIX", "ROM_INDEXES", "ROM_VALUES",
           "POLE_POLICIES", "AXES", "SCHEDULES", "TIMINGS", "SKIPS", "FRAMES", "DELAYS",
           "CONFIG_VERSION"]

#: ``"uniform"``: index = |Ny| with its low bits dropped (``index_rounding``), entries at
#: Ny = k / rom_entries. ``"segmented"``: index on u = 1 - |Ny| in floating-point style,
#: the position of its leading one (the segment) and the bits below it (the mantissa), small
#: u directly (like subnormals), so the cells shrink towards the pole where R grows.
ROM_INDEXES = ("uniform", "segmented")
#: ``"grid"``: a cell stores R at its grid point (uniform: Ny = k / rom_entries, the paper;
#: segmented: the smallest |Ny| of the cell). ``"minimax"``:
#: the value with the least worst relative error over the cell's input codes.
ROM_VALUES = ("grid", "minimax")
#: What happens when |Ny| is beyond the last ROM cell (always so at |Ny| = 1):
#: ``"clamp"`` reads the entry of the cell nearest the pole and computes as usual; ``"axis"``
#: outputs the limit of the frame with azimuth 0, (ax, -sign(ny) az, Axyz). Both set
#: :data:`~models.flags.Flag.POLE`.
POLE_POLICIES = ("clamp", "axis")
#: The reference axis (:mod:`models.axes`): the world axis that plays the paper's y, so that
#: the frame is T = normalize(E x N) and "Ny" everywhere (the ROM key, the pole, the budget's
#: bands) is N's component along it. The inputs are permuted cyclically: wiring only.
#: How the RTL schedules the eight products: ``"figure2"`` (the paper's 5 multipliers, MUL5
#: shared through two multiplexers), ``"ii2"`` (5 multipliers, a new vector every 2 cycles),
#: ``"ii2-4"`` (4 multipliers, a new vector every 2 cycles), ``"pipelined"`` (8 multipliers, a
#: new vector every cycle).
SCHEDULES = ("figure2", "ii2", "ii2-4", "pipelined")
#: How the RTL times the schedule: ``"drawn"``, as the schedule is drawn (a sum, its rounding
#: and saturation and the next multiplier's operand in one cycle, the whole pipeline stalling
#: under back-pressure); ``"closed"``, timing-closed: a register after every combinational
#: step, each multiplier with input and output registers (how DSP blocks run fastest), and a
#: credit-counted output buffer, so that ``out_ready`` reaches no logic but the buffer's.
#: Outputs are the same bit for bit; the latency grows, the initiation interval stays.
TIMINGS = ("drawn", "closed")
#: Run-time skip: ``"none"``, every vector takes the whole datapath; ``"facing"``, the unit
#: has a one-bit input ``cull`` beside A and N, and a vector with ``cull`` set whose
#: A . N <= 0 (a light behind the surface, known after the first three products) takes a
#: short path: x = y = 0, z = A . N, flag SKIP, and the shared multiplier's later slots go
#: to the next vector (a new vector sooner than the initiation interval). The RTL refuses
#: it on a schedule where the short path frees nothing (:func:`rtl._dataflow.plan`).
SKIPS = ("none", "facing")
#: The tangent frame of the outputs: ``"unit"``, the unit's own implicit frame T =
#: normalize(E x N) (the paper; a normal map must be converted into it); ``"asset"``, the
#: frame the asset's own normal map was baked in: three more inputs per vector, the cosine
#: ``fc`` and sine ``fs`` (in ``frame_format``) of the angle of the asset's tangent about N
#: in the unit's frame, and the handedness bit ``fw`` (1: the bitangent is -N x T), with
#: which the unit rotates its x, y: x' = fc x + fs y, y' = +-(fc y - fs x) (four more
#: products; :mod:`models.ports`).
FRAMES = ("unit", "asset")
#: How the timing-closed form carries a value over the cycles between its uses:
#: ``"registers"``, a chain of pipeline registers, one a cycle; ``"memory"``, the long
#: delays in memories that a counter addresses, one write and one read a cycle (block RAM
#: on the FPGAs), each read into a register, where that costs less than the chain
#: (:mod:`rtl._delays`): how the deepest pipelines fit the UP5K's 5280 logic cells. The
#: drawn form (the paper's figure, stalling) always uses registers; the outputs are the
#: same bit for bit, and so is the timing at the ports.
DELAYS = ("registers", "memory")
#: Bumped whenever a field changes meaning or is added; JSON of another version is refused,
#: except the older versions, each of which meant the defaults of the fields added since:
#: version 1 (before ``r_from``, ``timing``, ``axis``, ``skip`` and ``frame``) ``r_from =
#: "ny"``, ``timing = "drawn"``, ``axis = "y"``, ``skip = "none"``, ``frame = "unit"``;
#: version 2 (before ``axis``) ``axis = "y"`` and the later ones; version 3 (before
#: ``skip``) ``skip = "none"``, ``frame = "unit"``; version 4 (before ``frame`` and
#: ``frame_format``) ``frame = "unit"``, ``frame_format = "s1.9"``; version 5 (before
#: ``delays``) ``delays = "registers"``.
CONFIG_VERSION = 6
#: The fields each version added, with what a file of an older version meant by them.
_ADDED = {2: {"r_from": "ny", "timing": "drawn"}, 3: {"axis": "y"}, 4: {"skip": "none"},
          5: {"frame": "unit", "frame_format": "s1.9"}, 6: {"delays": "registers"}}
#: The ROM generator and the error budget visit every |Ny| code below 1.0.
MAX_IN_FRAC_BITS = 22

_FORMAT_FIELDS = ("in_format", "out_format", "dot_format", "num_format", "rom_format",
                  "frame_format")
_CHOICE_FIELDS = {
    "dot_rounding": ROUNDINGS, "num_rounding": ROUNDINGS, "out_rounding": ROUNDINGS,
    "index_rounding": ROUNDINGS, "rom_rounding": ROUNDINGS, "r_from": None,
    "rom_index": ROM_INDEXES,
    "rom_value": ROM_VALUES,
    "pole_policy": POLE_POLICIES, "axis": AXES, "schedule": SCHEDULES, "timing": TIMINGS,
    "skip": SKIPS, "frame": FRAMES, "delays": DELAYS,
}


def _fmt(text):
    return field(default_factory=lambda: FixedFormat.parse(text))


@dataclass(frozen=True)
class Config:
    """A configuration of the unit. Invalid values raise :class:`ValueError` at construction.

    >>> Config().rom_entries
    1024
    >>> str(preset("paper").rom_format)
    'u5.11'
    """

    name: str = "custom"
    in_format: FixedFormat = _fmt("s1.14")
    out_format: FixedFormat = _fmt("s1.14")
    dot_format: FixedFormat = _fmt("s1.14")
    num_format: FixedFormat = _fmt("s1.14")
    dot_rounding: str = "truncate"
    num_rounding: str = "truncate"
    out_rounding: str = "truncate"
    r_from: str = "ny"
    rom_index: str = "uniform"
    rom_entries: int = 1024
    index_rounding: str = "truncate"
    rom_format: FixedFormat = _fmt("u5.11")
    rom_value: str = "grid"
    rom_rounding: str = "nearest"
    pole_policy: str = "clamp"
    axis: str = "y"
    schedule: str = "figure2"
    timing: str = "drawn"
    multipliers: int = 5
    skip: str = "none"
    frame: str = "unit"
    frame_format: FixedFormat = _fmt("s1.9")
    delays: str = "registers"

    def __post_init__(self):
        check_name(self)
        coerce_formats(self, _FORMAT_FIELDS)
        for name in ("in_format", "out_format", "dot_format", "num_format", "frame_format"):
            if not getattr(self, name).signed:
                raise ValueError(f"`{name}` must be signed (sI.F), not {getattr(self, name)}")
        if self.rom_format.signed:
            raise ValueError(f"`rom_format` must be unsigned (uI.F), not {self.rom_format}")
        if not 4 <= self.in_format.frac_bits <= MAX_IN_FRAC_BITS:
            raise ValueError(f"`in_format` must have between 4 and {MAX_IN_FRAC_BITS} fraction "
                             f"bits, not {self.in_format}")
        # ``r_from`` names the datapath family (models.families: a family that a Config
        # builds, each in its own folder).
        check_choices(self, {**_CHOICE_FIELDS, "r_from": r_sources()})
        # A unit vector's component reaches 1 (an output may saturate there: the flags say
        # so, and the tests exercise it).
        for name, what in (("in_format", "a unit vector's component"),
                           ("frame_format", "a cosine of 1")):
            fmt = getattr(self, name)
            if fmt.max_code < 1 << fmt.frac_bits:
                raise ValueError(f"`{name}` must hold +1.0 ({what}: at least one integer "
                                 f"bit), not {fmt}")
        entries = self.rom_entries
        if (not isinstance(entries, int) or isinstance(entries, bool) or entries < 16
                or entries > 65536 or entries & (entries - 1)):
            raise ValueError(f"`rom_entries` must be a power of two between 16 and 65536, "
                             f"not {entries!r}")
        family = family_of(self)
        family.check(self)
        if self.rom_index == "segmented" and self.rom_mantissa_bits < 1:
            raise ValueError(f"`rom_entries` must be at least {_segmented_minimum(self)} for a "
                             f"segmented index on {self.in_format} inputs, not {entries}")
        mults = self.multipliers
        if not isinstance(mults, int) or isinstance(mults, bool) or not 1 <= mults <= 16:
            raise ValueError(f"`multipliers` must be an integer between 1 and 16, not {mults!r}")
        family.check_rom(self)
        # Imported here: the schedules build on this module. Building the graph checks every
        # intermediate's width (GraphError names the node); it is cached for every later use.
        from .datapaths import datapath
        from .schedules import schedule_for
        # The schedule must run the graph on the multipliers given (the RTL builds what
        # validates).
        schedule_for(self, datapath(self))

    # -- derived quantities ------------------------------------------------------------

    @property
    def family(self):
        """The datapath family's name (:data:`models.families.FAMILIES`): ``r_from``."""
        return self.r_from

    @property
    def rom_index_bits(self):
        """Address bits of the ROM."""
        return self.rom_entries.bit_length() - 1

    @property
    def rom_mantissa_bits(self):
        """Segmented index: the bits of u below its leading one that pick a cell.

        The index runs on a K-bit code u: for ``r_from="ny"``, u = 1 - ulp - |Ny|, the ones'
        complement of the F-bit |Ny| code (free in hardware, K = F); for ``"nxz"``,
        u = (Nx^2 + Nz^2) >> F. u codes below ``2**M`` address the ROM directly (like a
        float's subnormals), and above them each leading-one position ``e >= M`` is a segment
        of ``2**M`` cells. The table needs ``(K - M + 1) * 2**M`` entries; M is the largest
        that fits (0 if none does).
        """
        frac = family_of(self).rom_key_bits(self)
        fits = [mb for mb in range(1, frac + 1) if (frac - mb + 1) << mb <= self.rom_entries]
        return max(fits, default=0)

    # -- serialization -----------------------------------------------------------------

    def to_dict(self):
        """Plain JSON-able dict, formats as strings, with the config version."""
        out = {"version": CONFIG_VERSION}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = str(value) if isinstance(value, FixedFormat) else value
        return out

    @classmethod
    def from_dict(cls, data):
        """The Config a dict such as :meth:`to_dict`'s describes: every field and the
        ``version``, nothing else (a missing field is refused, not taken from a default, so
        a file means what it says).

        Raises
        ------
        models.errors.UserError
            Not a dict, another version, an unknown or missing field, or a value the
            constructor refuses (its message).
        """
        from .errors import UserError

        if not isinstance(data, dict):
            raise UserError(f"a configuration must be a JSON object, not {type(data).__name__}")
        data = dict(data)
        version = data.pop("version", None)
        if type(version) is not int or not 1 <= version <= CONFIG_VERSION:   # not True
            raise UserError(f"configuration `version` must be an integer from 1 to "
                            f"{CONFIG_VERSION}, not {version!r}")
        if version != CONFIG_VERSION:
            # An older file meant the defaults of the fields added since (and names none).
            for added_in, added in _ADDED.items():
                if added_in > version:
                    given = sorted(added.keys() & data.keys())
                    if given:
                        raise UserError(f"a configuration of `version` {version} cannot give "
                                        f"{given[0]!r}, added in version {added_in}; a file "
                                        f"with it says `version` {CONFIG_VERSION}")
                    data.update(added)
        names = [f.name for f in fields(cls)]
        for key in data:
            if key not in names:
                raise UserError(f"unknown configuration field {key!r}"
                                + did_you_mean(key, sorted(names)))
        missing = [name for name in names if name not in data]
        if missing:
            raise UserError(f"configuration lacks field{'s' if len(missing) > 1 else ''} "
                            + ", ".join(map(repr, missing)))
        try:
            return cls(**data)
        except ValueError as error:     # the constructor's checks of the values
            raise UserError(str(error)) from None

    def to_json(self):
        return json.dumps(self.to_dict(), indent=2)

    @classmethod
    def from_json(cls, text):
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise ValueError(f"a configuration must be valid JSON: {error}") from None
        except RecursionError:
            raise ValueError("a configuration must be one JSON object of fields, not values "
                             "nested deeper than the JSON reader goes") from None
        return cls.from_dict(data)

    def replace(self, **changes):
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)


def _segmented_minimum(config):
    """The fewest entries (a power of two) a segmented index with M = 1 needs."""
    need = family_of(config).rom_key_bits(config) * 2
    return 1 << (need - 1).bit_length()




_PAPER = dict(name="paper")

#: The named configurations. ``paper`` is exactly the paper; the others are measured beside it.
def _presets():
    return {
        # Formula (9), 1024 entries R(k/1024), index = |Ny| truncated to 10 fraction bits,
        # Figure 2's five multipliers. Every dropped bit is truncated (no rounding adders).
        "paper": partial(Config, **_PAPER),
        # The same arithmetic, bit for bit, on the same five multipliers, a vector every 2 cycles.
        "paper-ii2": partial(Config, name="paper-ii2", schedule="ii2"),
        # The same arithmetic on eight multipliers, a vector every cycle.
        "paper-pipelined": partial(Config, name="paper-pipelined", schedule="pipelined",
                                   multipliers=8),
        # The ROM fixed near the pole: a segmented index on 1 - |Ny| (cells shrink as R grows),
        # minimax cell values, wider intermediates, rounding to nearest, the axis frame at the pole;
        # four multipliers at II = 2, the products by R on one of them (four UP5K SB_MAC16).
        "accurate": partial(Config, 
            name="accurate", dot_format="s1.16", num_format="s1.16",
            dot_rounding="nearest", num_rounding="nearest", out_rounding="nearest",
            rom_index="segmented", rom_entries=4096, rom_format="u7.10", rom_value="minimax",
            pole_policy="axis", schedule="ii2-4", multipliers=4),
        # R from a ROM on h = Nx^2 + Nz^2 of the rounded normal (two more products), segmented
        # in floating-point style: the datapath that only the graph describes (no code of its
        # own in the model or the RTL), one multiplier per product; its timing-closed form
        # carries its long delays in block RAM (it fits the UP5K so).
        "nxz": partial(Config, 
            name="nxz", dot_format="s1.16", num_format="s1.16", dot_rounding="nearest",
            num_rounding="nearest", out_rounding="nearest", r_from="nxz", rom_index="segmented",
            rom_entries=1024, rom_format="u7.10", rom_value="minimax", pole_policy="axis",
            schedule="pipelined", multipliers=10, delays="memory"),
        # The paper's datapath, multipliers, schedule, 1024 ROM words and truncations, with only
        # the ROM changed: segmented on 1 - |Ny|, minimax values in u7.9 (16 bits, one iCE40
        # SB_MAC16 per product), and the axis frame at the pole (a unit vector there). Over
        # |Ny| <= 0.999 its worst error is a fourteenth of the paper's.
        "cheap": partial(Config, 
            name="cheap", rom_index="segmented", rom_format="u7.9", rom_value="minimax",
            pole_policy="axis"),
        # Wider inputs and outputs, s1.16 (18 bits, what an ECP5 MULT18X18D takes), every
        # operand at most 18 bits (R in u8.10), rounding to nearest, 4096 segmented minimax
        # words: how the error and its floor move with the format.
        "wide": partial(Config, 
            name="wide", in_format="s1.16", out_format="s1.16", dot_format="s1.16",
            num_format="s1.16", dot_rounding="nearest", num_rounding="nearest",
            out_rounding="nearest", rom_index="segmented", rom_entries=4096, rom_format="u8.10",
            rom_value="minimax", pole_policy="axis", schedule="ii2"),
        # At the floor of its s1.14 inputs: R = 1/sqrt(h) of the rounded normal's own h through
        # an even-shift normalization and a linearly interpolated 1024-word table
        # (models.families.rsqrt.datapath),
        # the numerators scaled by the same shift, N renormalized to first order, every
        # intermediate rounded to nearest in 16 bits, one rounding at the end: 15 products, all
        # 16 x 16, on 8 multipliers at II = 2 (a modulo schedule made from the graph); the
        # timing-closed form's long delays in block RAM, as nxz's.
        "floor": partial(Config, 
            name="floor", dot_rounding="nearest", num_rounding="nearest", out_rounding="nearest",
            r_from="rsqrt", rom_entries=1024, rom_format="u-1.17", rom_value="minimax",
            pole_policy="axis", schedule="ii2", multipliers=8, delays="memory"),
        # paper's arithmetic in the asset's frame: the unit rotates its x, y into the frame the
        # asset's own normal map was baked in (inputs fc, fs, fw: the angle of the asset's tangent
        # per vertex, interpolated), four more products in Figure 2's idle slots, the same five
        # multipliers at II = 4 (docs/assets.md).
        "paper-asset": partial(Config, name="paper-asset", frame="asset"),
        # floor's arithmetic in the asset's frame: 19 products on 10 multipliers at II = 2.
        "floor-asset": partial(Config, 
            name="floor-asset", dot_rounding="nearest", num_rounding="nearest",
            out_rounding="nearest", r_from="rsqrt", rom_entries=1024, rom_format="u-1.17",
            rom_value="minimax", pole_policy="axis", schedule="ii2", multipliers=10,
            frame="asset"),
    }


#: Each preset is made (and checked) when it is first looked up.
PRESETS = Registry("configuration", loader=_presets, each=True)


#: A preset's name with this after it is its timing-closed form (:func:`closed_form`).
CLOSED_SUFFIX = "-closed"


def closed_form(config):
    """``config`` timing-closed (``timing = "closed"``: a register after every step, the DSP
    blocks' own registers, an output buffer; the same bits), named ``NAME-closed``.

    >>> closed_form(preset("paper")).name
    'paper-closed'
    """
    return config.replace(name=f"{config.name}{CLOSED_SUFFIX}", timing="closed")


def preset_names():
    """Every name :func:`preset` takes: each preset as drawn, then its timing-closed form.

    >>> preset_names()[:4]
    ['paper', 'paper-closed', 'paper-ii2', 'paper-ii2-closed']
    """
    return [n for name in PRESETS for n in (name, name + CLOSED_SUFFIX)]


def preset(name):
    """The preset called ``name``, or the timing-closed form of one (``NAME-closed``).

    >>> preset("paper").schedule
    'figure2'
    >>> preset("paper-closed").timing
    'closed'
    """
    if isinstance(name, str) and name.endswith(CLOSED_SUFFIX):
        base = name[:-len(CLOSED_SUFFIX)]
        if base in PRESETS:
            return closed_form(PRESETS[base])
    if isinstance(name, str) and name in PRESETS:
        return PRESETS[name]
    from .errors import UnknownName
    raise UnknownName(f"unknown configuration {name!r}; expected one of {', '.join(PRESETS)}, "
                      f"each also as NAME{CLOSED_SUFFIX} (its timing-closed form)"
                      + did_you_mean(name, preset_names()))
