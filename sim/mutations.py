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


def _sub(pattern, replacement, text, name, *, count=None, first=False):
    new, found = re.subn(pattern, replacement, text, count=1 if first else 0)
    if found == 0 or (count is not None and found != count):
        raise NotApplicable(f"mutation {name!r}: {found} matches of {pattern!r}, expected "
                            f"{count or 'some'}")
    return new


_TEMP = r"\\\$flatten\\unit\.\$\d+"      # a Yosys temporary of the flattened unit


def _hold_broken(field, name):
    """The output register of ``field`` loads in every cycle, also while the output is
    stalled."""
    return lambda text: _sub(r"= \\unit\.advance  \? ([^;?]*) : out_" + field + ";", r"= \1;",
                             text, name, count=1)


_BUFFER = r"\\\$flatten\\unit\.\\output_buffer\.\$\d+ "      # a temporary of the output FIFO


def _frozen(pointer, name):
    """The output FIFO's ``pointer`` register never moves (nor resets)."""
    return lambda text: _sub(r"(\\unit\.output_buffer\." + pointer + r"  <= )[^;]*;",
                             r"\1\\unit.output_buffer." + pointer + " ;", text, name, count=1)


def _read_late(text):
    """Every delay memory (``Config.delays = "memory"``) reads one word further back: its
    words come out a cycle late."""
    def older(match):
        return f"{match.group(1)}{match.group(2)}'h{int(match.group(3), 16) + 1:x};"
    new, found = re.subn(r"(= \{ 1'h0, \\unit\.delay_count  \} - (?:\(\* [^*]*\*\) )?)(\d+)"
                         r"'h([0-9a-f]+);", older, text)
    if not found:
        raise NotApplicable("mutation 'delay-read-late': no delay memory's read address")
    return new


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
    "hold-broken": _hold_broken("z", "hold-broken"),
    # The stalled output's x, or its flags, change.
    "hold-broken-x": _hold_broken("x", "hold-broken-x"),
    "hold-broken-flags": _hold_broken("flags", "hold-broken-flags"),
    # A stage register of the sum S (z's path) loads while the pipeline stalls: the vector
    # behind overwrites the one in it.
    "stage-loads-while-stalled": lambda t: _sub(
        r"= \\unit\.advance  \? (\\unit\.S_\d+ ) : \\unit\.S_\d+ ;", r"= \1;", t,
        "stage-loads-while-stalled", count=None, first=True),
    # Timing-closed: in_ready ignores the credit count (the output FIFO can overflow).
    "ignore-credit": lambda t: _sub(r"= \\unit\.in_flight  < \d+'h\w+;", "= 1'h1;", t,
                                    "ignore-credit", count=1),
    # Timing-closed: the FIFO's write pointer is stuck (a write overwrites an unread entry).
    "delay-read-late": _read_late,
    "fifo-overwrite": _frozen("produce", "fifo-overwrite"),
    # Timing-closed: the FIFO's read pointer is stuck (an entry is read again).
    "fifo-reread": _frozen("consume", "fifo-reread"),
    # Timing-closed: the FIFO's read pointer moves while the output is stalled.
    "fifo-read-while-stalled": lambda t: _sub(
        r"= " + _BUFFER + r"( \? [^;]*: \\unit\.output_buffer\.consume ;)", r"= out_valid \1", t,
        "fifo-read-while-stalled", count=1),
}


def mutate(text, name):
    """``text`` with the mutation ``name`` applied."""
    try:
        return MUTATIONS[name](text)
    except KeyError:
        raise ValueError(f"unknown mutation {name!r}; expected one of "
                         f"{', '.join(MUTATIONS)}") from None
