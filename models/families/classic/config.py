"""The classic baseline's configuration: the unit the paper claims to beat, built to be good.

The classic path brings a vector A (L or V) into tangent space with the interpolated frame
T, B, N of the pixel, then normalizes the result (the frame is not orthonormal after
interpolation, so its rows are not unit length)::

    X  = tx*ax + ty*ay + tz*az,  Y = b . a,  Z = n . a       nine products, exact
    x  = q(X, dot_format, dot_rounding)                      (y, z alike)
    L2 = x*x + y*y + z*z                                     three products, exact
    R  ~ 1 / sqrt(L2)                                        the rsqrt unit (below)
    out = q(x*R, out_format, out_rounding)                   three products

The rsqrt unit is a table on L2 in cells of width 2 / ``rsqrt_entries`` over [0, 2), the
address being L2's top bits (no leading-zero count, no shifter): ``"table"`` reads the
minimax value of the cell; ``"linear"`` reads a line per cell, R0 and its drop D across the
cell, and interpolates with the ``rsqrt_fraction_bits`` bits of L2 below the address (one
more, small product); ``"newton"`` refines the table's value y0 with one Newton step
y1 = (3 y0 - y0 (y0^2 L2)) / 2 (three more products). L2 below ``rsqrt_min`` or from 2 up
is outside the table: the address is clipped and :data:`~models.flags.Flag.SAT` is set.

:data:`CLASSIC_PRESETS` holds the configurations; ``classic`` is the one the benchmark
compares with. A :class:`ClassicConfig` is duck-typed where a :class:`~models.config.Config`
goes in the RTL, the export, the simulation and the FPGA flow: ``name``, ``in_format``,
``out_format``, ``schedule``, ``timing``, ``multipliers``, ``to_dict`` and the datapath graph
(:func:`models.datapaths.datapath`).
"""

from dataclasses import dataclass, field, fields, replace
import json
import math

from tangent_unit.registry import Registry
from tangent_unit.models._fields import check_choices, check_name, coerce_formats, did_you_mean
from tangent_unit.models.fixed import FixedFormat, ROUNDINGS
from .datapath import CLASSIC_INPUTS, classic_datapath

__all__ = ["ClassicConfig", "CLASSIC_PRESETS", "classic_preset", "RSQRT_METHODS",
           "CLASSIC_INPUTS", "CLASSIC_VERSION", "is_classic", "CLASSIC_KIND", "names_the_baseline"]

#: How the rsqrt unit computes R from L2 (see the module docstring).
RSQRT_METHODS = ("table", "linear")
#: Bumped whenever a field changes meaning or is added.
CLASSIC_VERSION = 1
#: The table covers L2 in [0, 2): with a power-of-two entry count its address is L2's top
#: bits.
L2_TOP = 2.0

_FORMAT_FIELDS = ("in_format", "dot_format", "rsqrt_format", "out_format")
_CHOICES = {"dot_rounding": ROUNDINGS, "out_rounding": ROUNDINGS, "rsqrt_rounding": ROUNDINGS,
            "rsqrt_method": RSQRT_METHODS, "timing": ("drawn", "closed")}


def _fmt(text):
    return field(default_factory=lambda: FixedFormat.parse(text))


@dataclass(frozen=True)
class ClassicConfig:
    """A configuration of the classic baseline. Invalid values raise :class:`ValueError`.

    Attributes
    ----------
    name : str
    in_format : FixedFormat, signed: A, T, B, N
    dot_format : FixedFormat, signed: x, y, z before the normalization
    dot_rounding : str, of x, y, z
    rsqrt_method : ``"table"`` or ``"linear"``
    rsqrt_entries : int, a power of two: cells of width 2 / entries over L2 in [0, 2)
    rsqrt_min : float, the smallest L2 the table serves (|A'| >= sqrt(rsqrt_min))
    rsqrt_format : FixedFormat, unsigned: R0 (and D) and R
    rsqrt_fraction_bits : int, ``"linear"``: bits of L2 below the address that interpolate
    rsqrt_rounding : str, of the interpolation's correction
    out_format : FixedFormat, signed
    out_rounding : str
    timing : ``"drawn"`` or ``"closed"`` (as :attr:`models.config.Config.timing`)

    >>> classic_preset("classic").multipliers
    16
    """

    name: str = "classic"
    in_format: FixedFormat = _fmt("s1.14")
    dot_format: FixedFormat = _fmt("s1.15")
    dot_rounding: str = "nearest"
    rsqrt_method: str = "linear"
    rsqrt_entries: int = 1024
    rsqrt_min: float = 0.25
    rsqrt_format: FixedFormat = _fmt("u1.16")
    rsqrt_fraction_bits: int = 10
    rsqrt_rounding: str = "nearest"
    out_format: FixedFormat = _fmt("s1.14")
    out_rounding: str = "nearest"
    timing: str = "drawn"

    def __post_init__(self):
        check_name(self)
        coerce_formats(self, _FORMAT_FIELDS)
        for name in ("in_format", "dot_format", "out_format"):
            if not getattr(self, name).signed:
                raise ValueError(f"`{name}` must be signed (sI.F), not {getattr(self, name)}")
        if self.rsqrt_format.signed:
            raise ValueError(f"`rsqrt_format` must be unsigned (uI.F), not {self.rsqrt_format}")
        if self.rsqrt_format.int_bits < 1:
            raise ValueError(f"`rsqrt_format` must have an integer bit (R reaches 1 / sqrt("
                             f"rsqrt_min) > 1), not {self.rsqrt_format}")
        check_choices(self, _CHOICES)
        entries = self.rsqrt_entries
        if (not isinstance(entries, int) or isinstance(entries, bool) or entries < 16
                or entries > 65536 or entries & (entries - 1)):
            raise ValueError(f"`rsqrt_entries` must be a power of two between 16 and 65536, "
                             f"not {entries!r}")
        l2_bits = 2 * self.dot_format.frac_bits
        if self.cell_bits >= l2_bits:
            raise ValueError(f"`rsqrt_entries` must be at most 2**{l2_bits} for L2 with "
                             f"{l2_bits} fraction bits (a fraction bit must remain), not "
                             f"{entries}")
        low = self.rsqrt_min
        if (isinstance(low, bool) or not isinstance(low, (int, float))
                or not 0 < low < 1 or low * entries / L2_TOP != int(low * entries / L2_TOP)):
            raise ValueError(f"`rsqrt_min` must be in (0, 1) on a cell boundary (a multiple "
                             f"of {L2_TOP / entries:g}), not {low!r}")
        bits = self.rsqrt_fraction_bits
        most = 2 * self.dot_format.frac_bits - self.cell_bits
        if (isinstance(bits, bool) or not isinstance(bits, int) or not 1 <= bits <= min(most, 24)):
            raise ValueError(f"`rsqrt_fraction_bits` must be an integer between 1 and "
                             f"{min(most, 24)}, not {bits!r}")
        largest = 1.0 / math.sqrt(low)
        if largest > self.rsqrt_format.max_code * self.rsqrt_format.ulp * (1 + 2 ** -10):
            raise ValueError(f"`rsqrt_format` {self.rsqrt_format} cannot hold R = "
                             f"{largest:.4f} at L2 = rsqrt_min = {low:g}")
        # Building the graph checks every intermediate's width.
        classic_datapath(self)

    # -- derived quantities --------------------------------------------------------------

    @property
    def delays(self):
        """As :attr:`models.config.Config.delays`: the baseline's timing-closed form carries
        its values in register chains."""
        return "registers"

    @property
    def cell_bits(self):
        """Fraction bits of L2 that the address keeps (cells 2**-cell_bits wide)."""
        return self.rsqrt_entries.bit_length() - 1 - 1

    @property
    def low_address(self):
        """The first cell the table serves (L2 = rsqrt_min)."""
        return int(self.rsqrt_min * self.rsqrt_entries / L2_TOP)

    @property
    def family(self):
        """The datapath family's name (:data:`models.families.FAMILIES`)."""
        return "classic"

    @property
    def schedule(self):
        """One multiplier per product, a new vector every cycle."""
        return "pipelined"

    @property
    def multipliers(self):
        """Multipliers: one per product of the graph."""
        return len(classic_datapath(self).products)

    @property
    def rom_entries(self):
        """Words of the rsqrt table (for the export and the FPGA flow's ROM ceiling)."""
        return self.rsqrt_entries

    # -- serialization -------------------------------------------------------------------

    def to_dict(self):
        """Plain JSON-able dict, formats as strings, with ``kind`` and the version."""
        out = {"kind": CLASSIC_KIND, "version": CLASSIC_VERSION}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = str(value) if isinstance(value, FixedFormat) else value
        return out

    def to_json(self):
        return json.dumps(self.to_dict(), indent=2)

    def replace(self, **changes):
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)


#: The ``kind`` a baseline configuration's JSON names (:meth:`ClassicConfig.to_dict`).
CLASSIC_KIND = "classic"


def names_the_baseline(data):
    """Whether ``data``, a configuration file's parsed JSON, is a baseline configuration's
    (its ``kind`` is :data:`CLASSIC_KIND`); anything else, a JSON object or not, is not.

    >>> names_the_baseline(ClassicConfig().to_dict()), names_the_baseline({"name": "x"})
    (True, False)
    """
    return isinstance(data, dict) and data.get("kind") == CLASSIC_KIND


def is_classic(config):
    """Whether ``config`` is a :class:`ClassicConfig` (the baseline), not formula (9)."""
    return isinstance(config, ClassicConfig)


#: The baseline's configurations. ``classic`` is the one the benchmark compares with: the
#: linear-interpolated rsqrt was measured the best of the three (docs/baseline.md).
def _classic_presets():
    return {
        "classic": ClassicConfig(),
        "classic-closed": ClassicConfig(name="classic-closed", timing="closed"),
        # The alternatives the choice was measured against.
        "classic-table": ClassicConfig(name="classic-table", rsqrt_method="table"),
    }


CLASSIC_PRESETS = Registry('baseline configuration', loader=_classic_presets)


def classic_preset(name):
    """The baseline configuration called ``name``.

    >>> classic_preset("classic").rsqrt_method
    'linear'
    """
    return CLASSIC_PRESETS.lookup(name)
