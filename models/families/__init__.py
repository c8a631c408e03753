"""The datapath families, one folder each, behind one interface
(:class:`~._interface.DatapathFamily`) and one registry (:data:`FAMILIES`):

- ``ny`` (:mod:`.ny`): formula (9), R from a ROM on |Ny|, the paper's;
- ``nxz`` (:mod:`.nxz`): formula (9), R from a ROM on Nx^2 + Nz^2;
- ``rsqrt`` (:mod:`.rsqrt`): the renormalizing datapath;
- ``classic`` (:mod:`.classic`): the classic TBN baseline.

A new family is a folder here that defines ``FAMILY`` and its name in :data:`NAMES`. The
core finds a configuration's family with :func:`family_of` and never names one. The
registry loads each family's folder by its name (``importlib``) when it is first asked:
importing this package loads none, and no module imports a family's folder but the
registry, so the families' own code may ask the registry (a formula (9) table its
configuration's key) without an import circle.
"""

import importlib

from tangent_unit.registry import Registry
from ._interface import MEMBERS, DatapathFamily, RomImage

__all__ = ["FAMILIES", "NAMES", "family_of", "r_sources", "DatapathFamily", "RomImage", "MEMBERS"]


#: The families, in the order help texts and messages list them: one folder each.
NAMES = ("ny", "nxz", "rsqrt", "classic")


def _families():
    families = {}
    for name in NAMES:
        family = importlib.import_module(f"{__name__}.{name}").FAMILY
        families[family.name] = family
    return families


#: Every datapath family, by name (loaded on first use).
FAMILIES = Registry("datapath family", loader=_families)


def family_of(config):
    """The :class:`DatapathFamily` of ``config`` (its ``family`` name: a
    :class:`~models.config.Config`'s ``r_from``, ``"classic"`` for the baseline)."""
    return FAMILIES.lookup(config.family)


def r_sources():
    """The names a :class:`~models.config.Config`'s ``r_from`` may take: every family but
    those with a configuration class of their own (the classic baseline)."""
    return tuple(name for name, family in FAMILIES.items() if family.r_from)
