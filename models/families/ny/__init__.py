"""The ``ny`` family, the paper's: formula (9) with R = 1 / sqrt(1 - Ny^2) read from a ROM
indexed by |Ny| (:class:`~.key.NyKey`)."""

from tangent_unit.models.families.formula9.family import FORMULA9_STEPS, Formula9Family
from .key import NyKey

__all__ = ["FAMILY"]

FAMILY = Formula9Family(NyKey(), "formula (9), R from a ROM on |Ny| (the paper)",
                        FORMULA9_STEPS)
