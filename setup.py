"""The package list of the one installed name, ``tangent_unit``: its own folder, and the design
card's top-level folders (``models/``, ``rtl/``, ...) installed as ``tangent_unit.<folder>``
with every package below them (a new folder, such as a datapath family's, is found, not
listed). Everything else is in pyproject.toml."""

from setuptools import find_packages, setup

#: The design card's folders: tangent_unit/_layout.py's SUBPACKAGES (setup.py cannot import the
#: package it installs; tests/house holds the two equal).
FOLDERS = ("models", "rtl", "sim", "fpga", "bench", "scenes")

setup(
    packages=find_packages(include=["tangent_unit", "tangent_unit.*"]) + [
        f"tangent_unit.{folder}" + (f".{sub}" if sub else "")
        for folder in FOLDERS for sub in ["", *find_packages(folder)]],
    package_dir={f"tangent_unit.{folder}": folder for folder in FOLDERS},
)
