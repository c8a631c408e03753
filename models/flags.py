"""The per-vector flags the unit reports beside each output."""

import enum

__all__ = ["Flag", "RTL_FLAG_BITS", "rtl_flag_bits", "rtl_flags", "has_skip",
           "in_asset_frame"]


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
    #: The vector took the short path of a unit with run-time skip (``Config.skip``): its
    #: ``cull`` bit was set and A . N <= 0, so x and y are 0 (not computed) and z is A . N;
    #: the vector's other flags are cleared (they would speak of x and y).
    SKIP = 8


#: The flags the RTL of a unit without run-time skip computes itself (``out_flags`` is this
#: many bits wide): SAT and POLE.
RTL_FLAG_BITS = 2


def has_skip(config):
    """``config``'s unit skips at run time (``Config.skip``; a configuration without the
    field, the classic baseline's, does not)."""
    return getattr(config, "skip", "none") != "none"


def in_asset_frame(config):
    """``config``'s unit outputs in the asset's frame (``Config.frame = "asset"``: the ports
    fc, fs, fw); a configuration without the field, the classic baseline's, does not."""
    return getattr(config, "frame", "unit") == "asset"


def rtl_flag_bits(config):
    """Bits of ``out_flags`` of ``config``'s unit: :data:`RTL_FLAG_BITS`, or four where the
    unit skips at run time (bit 3 is SKIP; bit 2, CLIP, is never set by the RTL)."""
    return 4 if has_skip(config) else RTL_FLAG_BITS


def rtl_flags(flags, config):
    """The bits of the model's ``flags`` that ``config``'s RTL outputs too."""
    return flags & ((1 << rtl_flag_bits(config)) - 1)
