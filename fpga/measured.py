"""The configurations the FPGA measurements cover (``docs/fpga.md``'s table and the
benchmark's hardware side): each preset as its schedule is drawn, and its timing-closed form.
"""

from tangent_unit.models.config import PRESETS, closed_form

__all__ = ["doc_configs"]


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
