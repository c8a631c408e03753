"""The configurations and targets the FPGA measurements cover (``docs/fpga.md``'s table and
the benchmark's hardware side): each preset as its schedule is drawn, and its timing-closed
form, on :data:`MEASURED_TARGETS`.
"""

from tangent_unit.models.config import PRESETS, closed_form

__all__ = ["doc_configs", "MEASURED_TARGETS"]

#: The targets docs/fpga.md, docs/baseline.md and the benchmark measure every configuration
#: on (seeds 1-5). ``gowin-gw1nr9`` is a target of ``tangent-unit synth`` and ``board`` but
#: not of these tables yet: nextpnr-himbaechel 0.11.1 does not time its MULT18X18 blocks, so
#: its Fmax and its multiplier ceiling measure the fabric alone, and its 100 runs (20
#: configurations, 5 seeds) are still to be made.
MEASURED_TARGETS = ("ice40-up5k", "ecp5-25k")


def doc_configs(presets=tuple(PRESETS)):
    """The configurations the doc measures: each preset as its schedule is drawn, and its
    timing-closed form (``timing="closed"``, named ``NAME-closed``)."""
    out = []
    for name in presets:
        config = PRESETS[name]
        out.append(config)
        if config.timing != "closed":
            out.append(closed_form(config))
    return out
