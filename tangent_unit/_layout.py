"""Where ``tangent_unit.models`` and its siblings live.

A wheel puts them inside this package (``pyproject.toml``'s ``package-dir``). A checkout
keeps them in the design card's top-level folders (``models/``, ``rtl/``, ...), beside this
package's own folder: there a finder maps exactly those names to those folders, so that a
clone, an editable install and a copy of the tree (the mutation runner's) each import their
own files and no other top-level name is made."""

import importlib.abc
import importlib.util
import sys
from pathlib import Path

__all__ = ["SUBPACKAGES", "install_source_layout"]

#: The packages the design card keeps in top-level folders, installed as ``tangent_unit.<name>``.
SUBPACKAGES = ("models", "rtl", "sim", "fpga", "bench", "scenes")

_HERE = Path(__file__).resolve().parent


class _SourceLayout(importlib.abc.MetaPathFinder):
    """``tangent_unit.<name>`` from the checkout's ``<name>/`` folder."""

    def __init__(self, root):
        self.root = root

    def find_spec(self, fullname, path=None, target=None):
        parent, _, name = fullname.rpartition(".")
        if parent != __package__ or name not in SUBPACKAGES:
            return None
        return importlib.util.spec_from_file_location(
            fullname, self.root / name / "__init__.py",
            submodule_search_locations=[str(self.root / name)])


def install_source_layout():
    """In a checkout, put the finder first on ``sys.meta_path`` (once); in a wheel, nothing."""
    if (_HERE / SUBPACKAGES[0]).is_dir():
        return
    root = _HERE.parent
    if not all((root / name / "__init__.py").is_file() for name in SUBPACKAGES):
        return
    if not any(isinstance(finder, _SourceLayout) for finder in sys.meta_path):
        sys.meta_path.insert(0, _SourceLayout(root))
