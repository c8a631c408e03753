"""The FPGA families the flow knows, each a module of this package behind one interface
(:class:`Family`): its synthesis scripts, cell names, report readers, board build options
and devices (:class:`~fpga.targets.Target`).

A family is its module (``FAMILY``, a :class:`Family`) and its name in the one line below;
nothing else in the flow names it. The modules are imported on first use.

>>> family("ecp5").dsp_width
18
>>> family("ice50")
Traceback (most recent call last):
...
tangent_unit.models.errors.UnknownName: unknown FPGA family 'ice50'; expected one of ice40, ecp5, gowin; did you mean 'ice40'?
"""

import importlib

from tangent_unit.registry import Registry
from ._family import Family

__all__ = ["Family", "FPGA_FAMILIES", "family"]


def _load(*names):
    return {name: importlib.import_module(f"{__name__}.{name}").FAMILY for name in names}


#: Every family, in the order ``--target`` lists their devices.
FPGA_FAMILIES = Registry("FPGA family", loader=lambda: _load("ice40", "ecp5", "gowin"))


def family(name):
    """The :class:`Family` called ``name``."""
    return FPGA_FAMILIES.lookup(name)
