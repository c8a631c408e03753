"""Fixed-point formats (sI.F, uI.F); the arithmetic on their codes is the datapath graph's
(:mod:`models.graph`, run by :mod:`models.evaluate`).

A format ``sI.F`` is a two's complement number with a sign bit, ``I`` integer bits and
``F`` fraction bits (``1 + I + F`` bits in all); ``uI.F`` has no sign bit. A *code* is the
integer that the bits hold; its value is ``code * 2**-F``.
"""

from dataclasses import dataclass
import re

import numpy as np

__all__ = ["FixedFormat", "ROUNDINGS"]

#: How a value loses fraction bits: ``"truncate"`` drops them (floor, towards minus infinity),
#: ``"nearest"`` adds half an output ulp first (round half up).
ROUNDINGS = ("truncate", "nearest")

_FORMAT_RE = re.compile(r"^([su])(-?\d+)\.(\d+)$")


@dataclass(frozen=True)
class FixedFormat:
    """A fixed-point format.

    Parameters
    ----------
    signed : bool
        Two's complement with a sign bit (``s``) or unsigned (``u``).
    int_bits, frac_bits : int
        Integer and fraction bits, not counting the sign bit. ``int_bits`` may be negative
        (``s-14.29``: 16 bits whose largest value is below ``2**-14``), for intermediates
        known to be small.
    """

    signed: bool
    int_bits: int
    frac_bits: int

    def __post_init__(self):
        for field, low in (("int_bits", -40), ("frac_bits", 0)):
            value = getattr(self, field)
            if not isinstance(value, int) or isinstance(value, bool) or not low <= value <= 40:
                raise ValueError(f"`{field}` must be an integer between {low} and 40, "
                                 f"not {value!r}")
        if not isinstance(self.signed, bool):
            raise ValueError(f"`signed` must be a bool, not {self.signed!r}")
        if self.width < 2 or self.width > 48:
            raise ValueError(f"format {self} must be between 2 and 48 bits wide, not {self.width}")

    @classmethod
    def parse(cls, text):
        """Read ``"s1.14"`` or ``"u5.11"``.

        >>> FixedFormat.parse("s1.14").width
        16
        """
        if isinstance(text, FixedFormat):
            return text
        match = _FORMAT_RE.match(text) if isinstance(text, str) else None
        if match is None:
            raise ValueError(f"a fixed-point format must look like 's1.14' or 'u5.11', not {text!r}")
        return cls(match.group(1) == "s", int(match.group(2)), int(match.group(3)))

    def __str__(self):
        return f"{'s' if self.signed else 'u'}{self.int_bits}.{self.frac_bits}"

    @property
    def width(self):
        """Bits in all."""
        return int(self.signed) + self.int_bits + self.frac_bits

    @property
    def min_code(self):
        return -(1 << (self.int_bits + self.frac_bits)) if self.signed else 0

    @property
    def max_code(self):
        return (1 << (self.int_bits + self.frac_bits)) - 1

    @property
    def ulp(self):
        """The value of one code step, ``2**-frac_bits``."""
        return 2.0 ** -self.frac_bits

    def encode(self, values):
        """Round float values to the nearest code, saturating at the format's range.

        Returns
        -------
        codes : int64 array, same shape as ``values``
        clipped : bool array, True where a value was outside the range and saturated
        """
        values = np.asarray(values, dtype=np.float64)
        bad = ~np.isfinite(values)
        if bad.any():
            first = float(values[bad].flat[0])
            raise ValueError(f"input values must be finite, not {first!r} "
                             f"(at index {tuple(int(i) for i in np.argwhere(bad)[0])})")
        scaled = np.floor(values * (1 << self.frac_bits) + 0.5)
        clipped = (scaled < self.min_code) | (scaled > self.max_code)
        codes = np.clip(scaled, self.min_code, self.max_code).astype(np.int64)
        return codes, clipped

    def decode(self, codes):
        """Codes to float64 values."""
        return np.asarray(codes, dtype=np.float64) * self.ulp
