"""The export's package around the Verilog: a FuseSoC core, a self-checking Icarus bench with
its vectors from the bit-exact model, and a cocotb bench.

:func:`package_files` gives, beside :func:`rtl.export.export_files`' four files:

- ``tangent_unit.core``: a CAPI2 core (FuseSoC 2.4) named
  ``tangent-unit:unit:CONFIG:VERSION``, with filesets for the Verilog and the ROM file, the
  Verilator waivers and the bench, and the targets ``lint`` (Verilator ``--lint-only -Wall``
  with the waivers), ``sim`` (Icarus, the bench), and the synthesis targets the FPGA flow
  gives (:func:`fpga.core.core_synthesis`: ``synth-ice40`` on the icestorm flow and
  ``synth-ecp5`` on the trellis flow, each running the project's own Yosys script for the
  unit, with its files); the
  synthesis targets stop after Yosys (``pnr: none``): the bare unit has more ports than a
  small FPGA package has pins, so place and route needs a wrapper of the user's. Edalize
  runs them as a Tcl script: they need a Yosys with Tcl on PATH (the YoWASP wheel's has
  none);
- ``tb_tangent_unit.v`` (:mod:`rtl._testbench`) and ``tangent_unit_vectors.hex``
  (:func:`rtl.bench_vectors.vectors_text`);
- ``test_tangent_unit_cocotb.py``: :mod:`rtl.cocotb_bench`, word for word.
"""

import importlib.metadata
import re
from pathlib import Path

from .bench_vectors import SEED, VECTORS, VECTORS_FILE, vectors_text
from .export import ROM_FILE, TOP_NAME, VERILOG_FILE, WAIVER_FILE
from ._testbench import BENCH_TOP, testbench_verilog
from ._dataflow import plan

__all__ = ["CORE_FILE", "BENCH_FILE", "COCOTB_FILE", "VECTORS_FILE", "PACKAGE_FILES",
           "core_name", "core_text", "package_files"]

CORE_FILE = "tangent_unit.core"
BENCH_FILE = f"{BENCH_TOP}.v"
COCOTB_FILE = "test_tangent_unit_cocotb.py"
#: The names :func:`package_files` returns, in its order.
PACKAGE_FILES = (CORE_FILE, BENCH_FILE, VECTORS_FILE, COCOTB_FILE)

_CORE = """\
CAPI=2:
# {core}: the tangent-space unit's Verilog for the configuration {config!r}, written by
# `tangent-unit verilog`. fusesoc --cores-root DIR run --target lint|sim {name}
name: {name}
description: "tangent_unit ({config}): latency {latency} cycles, II {ii}"

filesets:
  rtl:
    files:
      - {verilog}
      - {rom}: {{file_type: user, copyto: {rom}}}
    file_type: verilogSource
  waivers:
    files:
      - {waivers}
    file_type: vlt
  tb:
    files:
      - {bench}
      - {vectors}: {{file_type: user, copyto: {vectors}}}
    file_type: verilogSource
{synthesis_filesets}
targets:
  default:
    filesets: [rtl]
    toplevel: {top}
  lint:
    description: "Verilator --lint-only -Wall, with the waivers"
    filesets: [rtl, waivers]
    toplevel: {top}
    flow: lint
    flow_options:
      tool: verilator
      verilator_options: [-Wall]
  sim:
    description: "Icarus: the self-checking bench on {count} vectors of the bit-exact model"
    filesets: [rtl, tb]
    toplevel: {bench_top}
    flow: sim
    flow_options:
      tool: icarus
      iverilog_options: [-g2012]
{synthesis}"""


def _part(text):
    """``text`` as one part of a VLNV name (FuseSoC takes letters, digits, ``_ . -``)."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", text) or "_"


def _version():
    try:
        return importlib.metadata.version("tangent-unit")
    except importlib.metadata.PackageNotFoundError:
        return "0"


def core_name(config):
    """The core's VLNV name: ``tangent-unit:unit:CONFIG:VERSION``, the configuration's name
    made a valid part (``paper-closed`` stays as it is)."""
    return f"tangent-unit:unit:{_part(config.name)}:{_part(_version())}"


def _option(value):
    return f"[{', '.join(value)}]" if isinstance(value, (list, tuple)) else str(value)


def _synthesis_text(synthesis):
    """The filesets and targets of the synthesis targets (``fpga.core.CoreSynthesis``)."""
    filesets, targets = [], []
    for s in synthesis:
        fileset = s.target.replace("-", "_")
        filesets.append(f"  {fileset}:\n    files:\n" + "".join(
            f"      - {name}: {{file_type: user, copyto: {name}}}\n" for name in s.files))
        targets.append(f"  {s.target}:\n    description: \"{s.description}\"\n"
                       f"    filesets: [rtl, {fileset}]\n    toplevel: {TOP_NAME}\n"
                       f"    flow: {s.flow}\n    flow_options:\n" + "".join(
                           f"      {key}: {_option(value)}\n"
                           for key, value in s.options.items()))
    return "".join(filesets), "".join(targets)


def core_text(config, *, count=VECTORS, latency, ii, synthesis=()):
    """The text of ``tangent_unit.core`` for ``config``'s unit, with the synthesis targets
    ``synthesis`` (``fpga.core.CoreSynthesis``)."""
    filesets, targets = _synthesis_text(synthesis)
    return _CORE.format(core=CORE_FILE, config=config.name, name=core_name(config),
                        latency=latency, ii=ii, verilog=VERILOG_FILE, rom=ROM_FILE,
                        waivers=WAIVER_FILE, bench=BENCH_FILE, vectors=VECTORS_FILE,
                        top=TOP_NAME, bench_top=BENCH_TOP, count=count,
                        synthesis_filesets=filesets, synthesis=targets)


def package_files(config, *, vectors=VECTORS, seed=SEED, synthesis=()):
    """The package files of ``config`` as ``{file name: text}`` (:data:`PACKAGE_FILES`, then
    the files of the synthesis targets ``synthesis``, ``fpga.core.CoreSynthesis``: the
    FPGA flow makes them, :func:`fpga.core.core_synthesis`), nothing written; ``vectors``
    test vectors drawn with ``seed``."""
    schedule = plan(config)
    # A timing-closed unit's output buffer adds its cycle (as rtl.tangent_unit.TangentUnit).
    latency, ii = schedule.latency + schedule.closed, schedule.ii
    cocotb = (Path(__file__).parent / "cocotb_bench.py").read_text(encoding="utf-8")
    files = {CORE_FILE: core_text(config, count=vectors, latency=latency, ii=ii,
                                  synthesis=synthesis),
             BENCH_FILE: testbench_verilog(config, count=vectors, latency=latency, ii=ii),
             VECTORS_FILE: vectors_text(config, vectors, seed=seed),
             COCOTB_FILE: cocotb}
    for s in synthesis:
        clash = sorted(set(s.files) & set(files))
        if clash:
            raise ValueError(f"synthesis target {s.target!r} must not replace the "
                             f"package's files: {', '.join(clash)}")
        files.update(s.files)
    return files
