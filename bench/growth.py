"""Growth with the work: error, cost and run time as the input width and the ROM grow.

Three families of configurations, each the arithmetic of a preset scaled to a width W of the
inputs and outputs (sI.F with F = W - 2) and a ROM of ``words`` entries whose values are W bits
wide (the integer bits the largest R needs, the rest fraction):

- ``paper``: formula (9) as the paper has it, uniform grid ROM, every dropped bit truncated;
- ``cheap``: the same with a segmented minimax ROM and the axis pole policy (the ``cheap``
  preset's choices);
- ``accurate``: intermediates 2 bits wider, rounding to nearest (the ``accurate`` preset's).

The error side covers every (family, W, words) of :data:`WIDTHS` x :data:`WORDS`; the hardware
side, timing-closed on :data:`GROWTH_TARGET`, every W at 1024 words for ``paper`` and
``cheap``, and every ROM size at W = 16 for ``cheap`` (:func:`hardware_configs`).
"""

from tangent_unit.models.config import PRESETS

__all__ = ["WIDTHS", "WORDS", "FAMILIES", "GROWTH_TARGET", "growth_config", "error_configs",
           "hardware_points", "hardware_configs", "right_choice"]

#: Input (and output) widths in bits, and ROM sizes in words.
WIDTHS = (10, 12, 14, 16, 18, 20, 22, 24)
WORDS = (256, 1024, 4096)
FAMILIES = ("paper", "cheap", "accurate")
#: The target the hardware side is placed and routed on.
GROWTH_TARGET = "ecp5-25k"


def _family_fields(family, width):
    frac = width - 2
    inner = f"s1.{frac + 2}" if family == "accurate" else f"s1.{frac}"
    fields = dict(in_format=f"s1.{frac}", out_format=f"s1.{frac}", dot_format=inner,
                  num_format=inner)
    if family == "paper":
        return PRESETS["paper"], fields
    if family == "cheap":
        return PRESETS["cheap"], fields
    if family == "accurate":
        # The family keeps the five multipliers of schedule ii2 it was measured with (the
        # preset moved to ii2-4: the same bits on four).
        return PRESETS["accurate"].replace(schedule="ii2", multipliers=5), fields
    raise ValueError(f"`family` must be one of {', '.join(FAMILIES)}, not {family!r}")


def growth_config(family, width, words, *, timing="drawn"):
    """The configuration of ``family`` at ``width`` bits and ``words`` ROM entries.

    Raises
    ------
    ValueError
        An unknown family, or no ROM value format of ``width`` bits holds the largest R.
    """
    base, fields = _family_fields(family, width)
    name = f"{family}-w{width}-r{words}" + ("-closed" if timing == "closed" else "")
    last = None
    for int_bits in range(2, width):
        try:
            return base.replace(name=name, rom_entries=words,
                                rom_format=f"u{int_bits}.{width - int_bits}", timing=timing,
                                **fields)
        except ValueError as error:
            if "cannot hold the largest ROM value" not in str(error):
                raise
            last = error
    raise ValueError(f"no {width}-bit ROM format holds R of {name}: {last}")


def error_configs():
    """Every (family, width, words) configuration of the error side that can exist, and
    ``(name, reason)`` of those that cannot (a uniform index of more entries than the input
    has |Ny| codes)."""
    configs, impossible = [], []
    for f in FAMILIES:
        for w in WIDTHS:
            for r in WORDS:
                try:
                    configs.append(growth_config(f, w, r))
                except ValueError as error:
                    if "must be at most" not in str(error):
                        raise
                    impossible.append((f"{f}-w{w}-r{r}", str(error)))
    return configs, impossible


def hardware_points():
    """``(family, width, words)`` of the configurations the hardware side places and routes:
    every width at 1024 words for ``paper`` and ``cheap``, every ROM size at 16 bits for
    ``cheap``."""
    # The paper's uniform index needs at least as many |Ny| codes as entries.
    out = [(f, w, 1024) for f in ("paper", "cheap") for w in WIDTHS
           if f != "paper" or 1024 <= 2 ** (w - 2)]
    return out + [("cheap", 16, r) for r in WORDS if r != 1024]


def hardware_configs():
    """The timing-closed configurations of :func:`hardware_points`."""
    return [growth_config(*point, timing="closed") for point in hardware_points()]


def right_choice(rows, band, targets):
    """For each error target, the cheapest row (fewest DSPs, then LUTs) whose worst error in
    ``band`` is at most the target: ``[(target, row or None)]``. ``rows`` are dicts with
    ``"error"`` (per band) and ``"dsp"``, ``"lut"`` (numbers, None where it does not fit)."""
    out = []
    for goal in targets:
        fits = [r for r in rows if r.get("dsp") is not None
                and r["error"][band]["worst"] is not None
                and r["error"][band]["worst"] <= goal]
        out.append((goal, min(fits, key=lambda r: (r["dsp"], r["lut"]), default=None)))
    return out
