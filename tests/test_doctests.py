"""The docstrings' examples run: every module of the installed package whose source holds
``>>>``, imported under its own name (``tangent_unit.models.config``, not ``models.config``
as pytest's ``--doctest-modules`` would import a checkout's folder), one test per module."""

import doctest
import gc
import importlib
import warnings
from pathlib import Path

import pytest

import tangent_unit
from tangent_unit._layout import SUBPACKAGES


def _modules():
    """``(module name, path)`` of each module with an example, found without importing it."""
    folders = {"tangent_unit": Path(tangent_unit.__file__).parent}
    folders |= {f"tangent_unit.{name}": Path(importlib.import_module(f"tangent_unit.{name}")
                                             .__file__).parent for name in SUBPACKAGES}
    found = []
    for package, folder in folders.items():
        for path in sorted(folder.rglob("*.py")):
            parts = path.relative_to(folder).with_suffix("").parts
            if any(part.startswith(".") or part in ("assets", "__pycache__") for part in parts):
                continue
            # A subpackage of tangent_unit that is a folder of its own is walked as such.
            if package == "tangent_unit" and parts[0] in SUBPACKAGES:
                continue
            if ">>>" not in path.read_text(encoding="utf-8"):
                continue
            name = ".".join((package, *parts)).removesuffix(".__init__")
            found.append(name)
    return found


@pytest.mark.parametrize("name", _modules())
def test_doctests(name):
    module = importlib.import_module(name)
    tests = [t for t in doctest.DocTestFinder().find(module, name) if t.examples]
    assert tests, f"{name} holds '>>>' but no example doctest can find"
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    report = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for test in tests:
            runner.run(test, out=report.append)
        for test in tests:
            test.globs.clear()          # what the examples made, collected now, not later
        gc.collect()
    assert runner.failures == 0, "".join(report)
    # An example that leaves an Amaranth component unused would warn when it is collected,
    # inside whatever test runs then (a demo's, say): it is this module's fault, said here.
    assert [str(w.message) for w in caught] == []
