"""The per-vector flags the unit reports beside each output."""

import enum

__all__ = ["Flag", "RTL_FLAG_BITS"]


class Flag(enum.IntFlag):
    """Bits of ``flags``. Zero means nothing was saturated or special-cased."""

    #: A value inside the unit or at its output was outside its format and saturated.
    SAT = 1
    #: |Ny| fell beyond the last ROM cell (the pole, |Ny| = 1, or a non-unit N past it);
    #: the configuration's ``pole_policy`` decided the output.
    POLE = 2
    #: An input was outside the input format and was clipped before it reached the unit.
    #: Only the model's input conversion sets it: the RTL's ports cannot carry such a value.
    CLIP = 4


#: The flags the RTL computes itself (``out_flags`` is this many bits wide).
RTL_FLAG_BITS = 2
