"""Lazy exports for the packages' ``__init__``: each public name is imported from its module on
first use, so that importing one module (``from tangent_unit.models.config import preset``)
does not import the rest of its package, and the command line starts without NumPy or
Amaranth.

This is PEP 562's module ``__getattr__`` and ``__dir__``, written once as the methods of a
module class (Python's documented way to customize a module's attributes): a package calls
:func:`lazy_exports` with its names, module by module, as its ``__init__`` used to import
them.
"""

import importlib
import importlib.util
import sys
import types

__all__ = ["lazy_exports"]


def lazy_exports(package, exports):
    """Make the package called ``package`` (its ``__name__``) export ``exports``, ``{module:
    names}`` with each module relative to the package (``".config"``), on first use.

    Its ``__all__`` must name exactly those names (a test checks it). A submodule not yet
    imported is imported on first access too (``tangent_unit.models.axes``), as it was where
    the package imported its modules eagerly.
    """
    module = sys.modules[package]
    module.__dict__["_lazy_exports"] = {name: source for source, names in exports.items()
                                        for name in names}
    module.__class__ = _LazyPackage


class _LazyPackage(types.ModuleType):
    """A package whose public names are imported from their modules on first use."""

    def __getattr__(self, name):
        # Called only where the attribute is not there yet.
        exports = self.__dict__.get("_lazy_exports", {})
        if name in exports:
            value = getattr(importlib.import_module(exports[name], self.__name__), name)
            types.ModuleType.__setattr__(self, name, value)
            return value
        if not name.startswith("__") and importlib.util.find_spec(f"{self.__name__}.{name}"):
            return importlib.import_module(f"{self.__name__}.{name}")
        raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")

    def __setattr__(self, name, value):
        # The import system binds a submodule to its package's attribute of the same name when
        # it first imports it. Where an export has that name (``scenes.render``, the function of
        # scenes/render.py), the export keeps it, as when the package bound it last.
        if (isinstance(value, types.ModuleType) and name in self.__dict__.get("_lazy_exports", {})
                and value.__name__ == f"{self.__name__}.{name}"):
            return
        types.ModuleType.__setattr__(self, name, value)

    def __dir__(self):
        return sorted({*types.ModuleType.__dir__(self), *self.__dict__.get("_lazy_exports", {})})
