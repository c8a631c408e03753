"""Planted bugs in the exported Verilog: single-point text mutations of ``tangent_unit.v``.

They let the external simulators and the formal proof be seen to fail on the very text they
check (the flat, lint-clean Verilog of :mod:`rtl._lint`: the unit's names are ``\\unit.NAME``,
Yosys's temporaries ``\\$flatten\\unit.$N``). Each mutation finds its target by a pattern of the exported text and raises
:class:`NotApplicable` where the pattern is absent (a schedule without forbidden distances has
no blocking term; only a held ROM read has a transfer-gated enable), or where the export has
changed shape: then the pattern here must follow it.
"""

import re

__all__ = ["MUTATIONS", "NotApplicable", "mutate"]


class NotApplicable(ValueError):
    """The mutation's target is not in this Verilog."""


def _sub(pattern, replacement, text, name, *, count=None):
    new, found = re.subn(pattern, replacement, text)
    if found == 0 or (count is not None and found != count):
        raise NotApplicable(f"mutation {name!r}: {found} matches of {pattern!r}, expected "
                            f"{count or 'some'}")
    return new


_TEMP = r"\\\$flatten\\unit\.\$\d+"      # a Yosys temporary of the flattened unit


def _hold_broken(text):
    """The output z register loads in every cycle, also while the output is stalled."""
    return _sub(r"= \\unit\.advance  \? (\\unit\.z ) : out_z;", r"= \1;", text,
                "hold-broken", count=1)


MUTATIONS = {
    # The pipeline advances only when the consumer is ready (a throughput loss).
    "advance-on-ready": lambda t: _sub(r"assign \\unit\.advance  = " + _TEMP + r"  \| out_ready;",
                                       r"assign \\unit.advance  = out_ready;", t,
                                       "advance-on-ready", count=1),
    # The pipeline advances even while the output is stalled (outputs lost).
    "advance-ignores-ready": lambda t: _sub(r"assign \\unit\.advance  = " + _TEMP
                                            + r"  \| out_ready;",
                                            r"assign \\unit.advance  = 1'h1;", t,
                                            "advance-ignores-ready", count=1),
    # A new vector is taken at a forbidden distance (multipliers collide: the II is broken).
    "ignore-schedule": lambda t: _sub(r"assign (" + _TEMP + r")  = \| \{ \\unit\.valid_[^;]*\};",
                                      r"assign \1  = 1'h0;", t, "ignore-schedule", count=1),
    # The held ROM read is enabled by the advance alone, not by the transfer: a vector
    # waiting on the input (or random bits while valid is low) overwrites R in flight.
    "rom-enable-without-valid": lambda t: _sub(
        r"assign \\unit\.port__en  = \\unit\.advance  & \\unit\.transfer ;",
        r"assign \\unit.port__en  = \\unit.advance ;", t, "rom-enable-without-valid",
        count=1),
    # in_ready is not held low during reset.
    "ready-during-reset": lambda t: _sub(r"assign in_ready = (" + _TEMP + r"  |\\unit\.advance  )& "
                                         + _TEMP + r" ;", r"assign in_ready = \1;", t,
                                         "ready-during-reset", count=1),
    # Reset clears no valid bit: vectors in flight survive it.
    "no-reset": lambda t: _sub(r"= rst \? 1'h0 : ", "= 1'h0 ? 1'h0 : ", t, "no-reset"),
    # The stalled output's z changes.
    "hold-broken": _hold_broken,
}


def mutate(text, name):
    """``text`` with the mutation ``name`` applied."""
    try:
        return MUTATIONS[name](text)
    except KeyError:
        raise ValueError(f"unknown mutation {name!r}; expected one of "
                         f"{', '.join(MUTATIONS)}") from None
