"""The exported FuseSoC core's synthesis targets: one per FPGA family with an Edalize flow
(its ``core_flow``), for the family's first device, each carrying the synthesis script
``tangent-unit synth`` itself runs for this unit, so that a FuseSoC user gets the same
hardware as the project's figures.

That matters on iCE40: a stock ``synth_ice40 -dsp`` of the timing-closed Verilog leaves
SB_MAC16 blocks without their own input or output registers (it folds a sum into a block's
adder, and an inferred synchronous reset splits an operand register), and nextpnr times a
block only at its ports, so the Fmax such a flow reports leaves the multiply untimed. The
project's script (``ICE40_CLOSED_SYNTH``) packs every block registered at both ends.

Each target gets two files: ``tangent_unit_FAMILY.ys``, the script (Yosys commands after the
files are read), and ``tangent_unit_FAMILY.tcl``, the Edalize ``yosys_template`` that reads
the core's files as Edalize's own template does and then runs the script.

>>> from tangent_unit.models.config import preset
>>> [s.target for s in core_synthesis(preset("paper-closed"))]
['synth-ice40', 'synth-ecp5']
>>> core_synthesis(preset("paper-closed"))[0].files["tangent_unit_ice40.ys"].splitlines()[1]
'synth_ice40 -dsp -top tangent_unit -run begin:coarse'
"""

import os
import tempfile
from collections import namedtuple

from tangent_unit.rtl.export import TOP_NAME, VERILOG_FILE, export_files
from tangent_unit.rtl.package import package_files
from .families import FPGA_FAMILIES
from .flow import _shapes, _yosys, soft_multipliers, unit_script
from .reports import dsp_registration
from .targets import target as find_target
from ._tools import TOOL_TIMEOUT_S, read_json

__all__ = ["CoreSynthesis", "core_synthesis", "core_package", "synthesis_file_names",
           "script_name", "template_name", "script_text", "stock_script", "registration"]

#: One synthesis target of the core: its name (``synth-FAMILY``), description, Edalize flow,
#: flow options (a dict, in the core's order) and files (``{name: text}``).
CoreSynthesis = namedtuple("CoreSynthesis", "target description flow options files")

_TEMPLATE = """\
# {tcl}: the Edalize Yosys template of the core's {target} target.
# It reads the core's files as Edalize's own template does, then runs {ys},
# the synthesis `tangent-unit synth` runs for this unit on {device}.
# Edalize runs it as `yosys -p 'tcl {tcl}'`: a Yosys with Tcl.
yosys -import
source edalize_yosys_procs.tcl
load_plugins
yosys -import

verilog_defaults -push
verilog_defaults -add -defer

set_defines
set_incdirs
read_files
set_params

verilog_defaults -pop

yosys script {ys}

yosys write_json $name.json
"""


def script_name(family):
    """The script file of ``family``'s target."""
    return f"tangent_unit_{family}.ys"


def template_name(family):
    """The Edalize template file of ``family``'s target."""
    return f"tangent_unit_{family}.tcl"


def synthesis_file_names():
    """The names of the files the core's synthesis targets add, in :func:`core_synthesis`'s
    order (template, then script, for each family with a ``core_flow``)."""
    return tuple(name for family, spec in FPGA_FAMILIES.items() if spec.core_flow
                 for name in (template_name(family), script_name(family)))


def _soft_cells(config, target, verilog):
    """The unit's multipliers, where ``target`` builds some in logic (Yosys finds their
    source locations); else none, and no Yosys run."""
    if not soft_multipliers(config, target):
        return ()
    with tempfile.TemporaryDirectory(prefix="tangent-unit-core-") as directory:
        return _shapes(directory, verilog, timeout=TOOL_TIMEOUT_S)


def script_text(config, target):
    """The Yosys commands of ``config``'s unit on ``target`` (a :class:`~fpga.targets.Target`),
    one a line, after the unit's Verilog is read: :func:`fpga.flow.unit_script`'s, the top
    named."""
    verilog = export_files(config)[VERILOG_FILE]
    lines = unit_script(config, target, _soft_cells(config, target, verilog))
    header = (f"# The synthesis of `tangent-unit synth` for {config.name!r} on "
              f"{target.device}, after the unit's Verilog is read.")
    return "\n".join([header, *(line.format(top=TOP_NAME) for line in lines)]) + "\n"


def core_synthesis(config):
    """The core's synthesis targets for ``config``: a tuple of :class:`CoreSynthesis`, one
    per family with a ``core_flow``, in the families' order."""
    found = []
    for name, family in FPGA_FAMILIES.items():
        if family.core_flow is None:
            continue
        target = family.targets[0]
        ys, tcl = script_name(name), template_name(name)
        description = (f"Yosys as tangent-unit synth runs it ({target.device}); synthesis "
                       f"only")
        found.append(CoreSynthesis(
            target=f"synth-{name}", description=description, flow=family.core_flow,
            options={"pnr": "none", "yosys_template": tcl},
            files={tcl: _TEMPLATE.format(tcl=tcl, ys=ys, target=f"synth-{name}",
                                         device=target.device),
                   ys: script_text(config, target)}))
    return tuple(found)


def core_package(config):
    """The export's package files of ``config`` (:func:`rtl.package.package_files`) with
    the core's synthesis targets and their files: what ``tangent-unit verilog`` writes
    beside the export."""
    return package_files(config, synthesis=core_synthesis(config))


def stock_script(target):
    """The one Yosys command a stock flow runs for ``target``'s family (``Family.stock_synth``:
    Edalize's icestorm flow with ``yosys_synth_options: [-dsp]``, its trellis flow as it is).

    Raises
    ------
    ValueError
        The family has no Edalize flow of its own (``Family.core_flow`` is None).
    """
    family = target.fpga_family
    if family.stock_synth is None:
        raise ValueError(f"FPGA family {family.name!r} has no stock synthesis flow of Edalize's "
                         f"to measure against; expected one of "
                         f"{', '.join(f.name for f in FPGA_FAMILIES.values() if f.stock_synth)}")
    return family.stock_synth.format(top=TOP_NAME) + "\n"


def registration(config, target, *, stock=False, directory=None, timeout=TOOL_TIMEOUT_S):
    """``(registered, total)``: the DSP blocks of ``config``'s exported Verilog synthesized
    alone for ``target`` (a name) that use their own input and output registers, under the
    core's script (:func:`script_text`) or, with ``stock``, under :func:`stock_script`. Runs
    Yosys in ``directory`` (a temporary folder by default).

    Raises
    ------
    fpga.ToolError
        Yosys is missing or failed.
    """
    spec = find_target(target)
    if directory is None:
        with tempfile.TemporaryDirectory(prefix="tangent-unit-registration-") as scratch:
            return registration(config, target, stock=stock, directory=scratch,
                                 timeout=timeout)
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, VERILOG_FILE), "w", encoding="utf-8") as file:
        file.write(export_files(config)[VERILOG_FILE])
    script = stock_script(spec) if stock else script_text(config, spec)
    _yosys(directory, f"read_verilog {VERILOG_FILE}\n{script}write_json netlist.json\n",
           what="unit's netlist", timeout=timeout)
    return dsp_registration(read_json(os.path.join(directory, "netlist.json")), spec)
