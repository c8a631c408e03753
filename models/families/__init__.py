"""The datapath families, one folder each, behind one interface
(:class:`~._interface.DatapathFamily`) and one registry (:data:`FAMILIES`):

- ``ny`` (:mod:`.ny`): formula (9), R from a ROM on |Ny|, the paper's;
- ``nxz`` (:mod:`.nxz`): formula (9), R from a ROM on Nx^2 + Nz^2;
- ``rsqrt`` (:mod:`.rsqrt`): the renormalizing datapath;
- ``classic`` (:mod:`.classic`): the classic TBN baseline.

A new family is a folder here that defines ``FAMILY`` and one line of :func:`_families`.
The core finds a configuration's family with :func:`family_of` and never names one.
"""

from tangent_unit.registry import Registry
from ._interface import MEMBERS, DatapathFamily, RomImage

__all__ = ["FAMILIES", "family_of", "r_sources", "DatapathFamily", "RomImage", "MEMBERS"]


def _families():
    # In the order help texts and messages list them (the formula (9) keys register as their
    # families load).
    from . import ny
    from . import nxz
    from . import rsqrt
    from . import classic
    return {module.FAMILY.name: module.FAMILY for module in (ny, nxz, rsqrt, classic)}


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
