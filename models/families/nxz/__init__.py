"""The ``nxz`` family: formula (9) with R = 1 / sqrt(h) read from a ROM indexed by
h = Nx^2 + Nz^2 of the rounded normal, two more products (:class:`~.key.NxzKey`)."""

from tangent_unit.models.families.formula9.family import FORMULA9_STEPS, Formula9Family
from .key import NxzKey

__all__ = ["FAMILY"]

#: Formula (9)'s steps, with the key h and its index.
NXZ_STEPS = {**FORMULA9_STEPS, "h": "h = nx\\*nx + nz\\*nz", "addr": "addr, pole = index(h)"}

FAMILY = Formula9Family(NxzKey(), "formula (9), R from a ROM on Nx^2 + Nz^2 (two more "
                        "products)", NXZ_STEPS)
