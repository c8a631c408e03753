"""The command line starts light: ``--version`` and ``--help`` import neither NumPy nor
Amaranth, and a package imports a module of its own only when one of its names is used (the
modules each process imported, read from ``python -X importtime``: the same on any machine,
where a time limit would not be)."""

import importlib
import subprocess
import sys

import pytest

from tangent_unit._layout import SUBPACKAGES

HEAVY = ("numpy", "amaranth", "tqdm", "matplotlib", "PIL", "pygltflib")


def _imported(*args):
    """The modules that ``python -X importtime ARGS`` imports (import statements; a module
    imported by ``importlib.import_module`` shows through the imports it makes)."""
    done = subprocess.run([sys.executable, "-X", "importtime", *args], capture_output=True,
                          text=True, timeout=120)
    return {line.split("|")[-1].strip() for line in done.stderr.splitlines()
            if line.startswith("import time:")}, done


@pytest.mark.parametrize("argv", [["--version"], ["--help"], []])
def test_version_and_help_import_neither_numpy_nor_amaranth(argv):
    modules, done = _imported("-m", "tangent_unit", *argv)
    assert done.returncode == (2 if not argv else 0)
    assert "tangent_unit.cli" in modules
    heavy = sorted(m for m in modules if m.split(".")[0] in HEAVY)
    assert heavy == []
    # No command's module either (each imports its work).
    assert sorted(m for m in modules if m.startswith("tangent_unit.commands.")) == []


def test_a_module_of_a_package_imports_no_other_module_of_it():
    modules, done = _imported("-c", "from tangent_unit.models.config import preset")
    assert done.returncode == 0, done.stderr
    assert {"tangent_unit.models.budget", "tangent_unit.models.stress",
            "tangent_unit.models.fixed_model"}.isdisjoint(modules)
    assert sorted(m for m in modules if m.split(".")[0] == "amaranth") == []


@pytest.mark.parametrize("name", SUBPACKAGES)
def test_each_package_exports_its_names_lazily(name):
    package = importlib.import_module(f"tangent_unit.{name}")
    assert sorted(package.__all__) == sorted(package._lazy_exports)
    assert len(set(package.__all__)) == len(package.__all__)
    assert set(package.__all__) <= set(dir(package))
    for export in package.__all__:
        value = getattr(package, export)
        source = importlib.import_module(package._lazy_exports[export], package.__name__)
        assert value is getattr(source, export)
    with pytest.raises(AttributeError, match=rf"^module 'tangent_unit\.{name}' has no attribute "
                                             r"'no_such_name'$"):
        package.no_such_name


def test_an_export_named_like_its_module_stays_the_export():
    # scenes/render.py's render(): the import system binds the submodule to the package's
    # attribute when it first imports it, but the package's name stays the function.
    done = subprocess.run([sys.executable, "-c",
                           "import sys, tangent_unit.scenes.render; "
                           "m = sys.modules['tangent_unit.scenes.render']; "
                           "print(sys.modules['tangent_unit.scenes'].render is m.render)"],
                          capture_output=True, text=True, timeout=120)
    assert done.stdout == "True\n", done.stderr
