"""The tangent-space unit: one installed package.

``tangent_unit.models`` (float references, configuration, ROM, bit-exact model, error
budget), ``tangent_unit.rtl`` (the Amaranth unit and its Verilog export), ``tangent_unit.sim``
(simulation and the independent checks), ``tangent_unit.fpga`` (synthesis, place and route,
boards), ``tangent_unit.bench`` (the benchmark) and ``tangent_unit.scenes`` (pictures through
the unit), and the ``tangent-unit`` command line (:mod:`tangent_unit.cli`).

>>> from tangent_unit.rtl import TangentUnit, export_files
>>> from tangent_unit.models import preset
>>> sorted(export_files(preset("paper")))[0]
'tangent_unit.json'
"""

from ._layout import install_source_layout

__all__ = []

# The design card keeps those packages in top-level folders of the checkout (models/, rtl/,
# ...); a wheel installs them inside this package (pyproject.toml's package-dir). In a
# checkout (a clone, an editable install, the mutation runner's copy) they are found beside it.
install_source_layout()
