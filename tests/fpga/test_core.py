"""The FuseSoC core's synthesis targets (fpga/core.py): each runs the project's own Yosys
script, and through FuseSoC and Edalize for real (the Edalize template in real Tcl, the
commands in the YoWASP Yosys: tests/rtl/tcl_yosys.py) the iCE40 target packs every SB_MAC16
of the timing-closed unit registered at both ends, where a stock ``synth_ice40 -dsp`` of the
same Verilog leaves one unregistered (the planted fault: the core's script replaced by the
stock one)."""

import json
import os
import shutil
import subprocess
import sys

import pytest

from tangent_unit.fpga import target
from tangent_unit.fpga.core import (core_package, core_synthesis, script_name, script_text,
                                    stock_script, template_name)
from tangent_unit.fpga.flow import unit_script
from tangent_unit.fpga.reports import dsp_registration
from tangent_unit.models.config import preset
from tangent_unit.rtl.export import write_export
from tangent_unit.rtl.package import CORE_FILE, PACKAGE_FILES, core_name, package_files
from tests.fpga.runs import needs_tools
from tests.rtl import tcl_yosys
from tests.sim._tools import require

FUSESOC = shutil.which("fusesoc", path=os.path.dirname(sys.executable)) or shutil.which("fusesoc")


def test_every_family_with_a_flow_has_a_target_with_its_script():
    config = preset("paper-closed")
    found = core_synthesis(config)
    assert [(s.target, s.flow) for s in found] == [("synth-ice40", "icestorm"),
                                                  ("synth-ecp5", "trellis")]
    ice40 = found[0]
    assert ice40.options == {"pnr": "none", "yosys_template": template_name("ice40")}
    # The script is the flow's own, line for line (a timing-closed unit's variant).
    lines = script_text(config, target("ice40-up5k")).splitlines()
    assert lines[0].startswith("# ")
    assert lines[1:] == [line.format(top="tangent_unit")
                         for line in unit_script(config, target("ice40-up5k"), ())]
    assert "ice40_dsp t:$add %n" in lines
    assert f"yosys script {script_name('ice40')}\n" in ice40.files[template_name("ice40")]
    # The drawn form runs the drawn script.
    drawn = script_text(preset("paper"), target("ice40-up5k")).splitlines()
    assert "ice40_dsp" in drawn and "ice40_dsp t:$add %n" not in drawn


def test_the_core_names_the_targets_and_their_files():
    config = preset("paper-closed")
    files = core_package(config)
    names = [n for s in core_synthesis(config) for n in s.files]
    assert list(files) == [*PACKAGE_FILES, *names]
    core = files[CORE_FILE]
    assert ("  synth-ice40:\n    description: \"Yosys as tangent-unit synth runs it (Lattice "
            "iCE40 UP5K (SG48)); synthesis only\"\n    filesets: [rtl, synth_ice40]\n"
            "    toplevel: tangent_unit\n    flow: icestorm\n    flow_options:\n"
            "      pnr: none\n      yosys_template: tangent_unit_ice40.tcl\n") in core
    assert ("  synth_ice40:\n    files:\n      - tangent_unit_ice40.tcl: {file_type: user, "
            "copyto: tangent_unit_ice40.tcl}\n") in core
    # Without synthesis targets the core has none.
    assert "synth-" not in package_files(config)[CORE_FILE]


def test_a_synthesis_file_cannot_replace_a_package_file():
    config = preset("paper")
    clash = core_synthesis(config)[0]._replace(files={CORE_FILE: "x"})
    with pytest.raises(ValueError, match=r"^synthesis target 'synth-ice40' must not replace "
                                         r"the package's files: tangent_unit.core$"):
        package_files(config, synthesis=(clash,))


def test_the_stock_command():
    assert stock_script(target("ice40-up5k")) == "synth_ice40 -dsp -top tangent_unit\n"
    assert stock_script(target("ecp5-25k")) == "synth_ecp5 -top tangent_unit\n"
    with pytest.raises(ValueError, match=r"^FPGA family 'gowin' has no stock synthesis flow of "
                                         r"Edalize's to measure against; expected one of "
                                         r"ice40, ecp5$"):
        stock_script(target("gowin-gw1nr9"))


def _synth_through_fusesoc(root, config, edit=None):
    require(FUSESOC, "FuseSoC")
    require(shutil.which("tclsh"), "Tcl (tclsh)")
    write_export(config, root / "core", more=core_package)
    if edit is not None:
        edit(root / "core")
    shim = tcl_yosys.install(str(root / "bin"))
    env = {**os.environ, "PATH": shim + os.pathsep + os.environ["PATH"]}
    done = subprocess.run([FUSESOC, "--cores-root", str(root / "core"), "run", "--target",
                           "synth-ice40", core_name(config)], cwd=root, env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    work = next((root / "build").glob("*/synth-ice40"))
    assert "yosys -l yosys.log -p 'tcl tangent_unit_ice40.tcl'" in done.stdout
    netlist = json.loads((work / f"{work.parent.name}.json").read_text())
    return dsp_registration(netlist, target("ice40-up5k"))


@pytest.mark.parametrize("stock", [False, True], ids=["core-script", "stock-planted"])
@needs_tools[0]
@needs_tools[1]
def test_the_cores_ice40_target_registers_every_block(stock, tmp_path):
    config = preset("paper-closed")

    def to_stock(folder):
        (folder / script_name("ice40")).write_text(stock_script(target("ice40-up5k")))

    registered, total = _synth_through_fusesoc(tmp_path, config, to_stock if stock else None)
    assert total == 5
    if stock:
        assert registered < total          # the fault the check exists for: caught
    else:
        assert registered == total


def test_the_docs_table_has_every_preset_and_every_block_registered_by_the_core():
    from docs.generators.core import doc_rows
    from tangent_unit.models.config import PRESETS
    rows = doc_rows()
    assert list(rows) == [f"{name}-closed" for name in PRESETS]
    for name, (stock, core) in rows.items():
        assert core[0] == core[1] > 0, name
    # The table is there because a stock flow falls short somewhere.
    assert any(stock[0] < stock[1] for stock, _ in rows.values())
