"""Verilog export: ``tangent_unit.v``, the ROM contents file and ``tangent_unit.json``.

The top module ``tangent_unit`` has flat ports for integration in any FPGA design: ``clk``,
``rst`` (synchronous, active high), the input stream ``in_valid``, ``in_ready``,
``in_ax`` .. ``in_nz`` and the output stream ``out_valid``, ``out_ready``, ``out_x``,
``out_y``, ``out_z``, ``out_flags``; data are signed two's complement.
"""

import json
import os

import amaranth
from amaranth.back import rtlil
from amaranth.hdl import Module, Shape, signed, unsigned
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from tangent_unit.models.rom import rom_image
from tangent_unit.models.romfile import rom_contents
from tangent_unit.models.errors import UserError
from tangent_unit.models.files import (WriteError, atomic_write_many, check_output_folder,
                                      output_directory)
from ._dataflow import plan
from ._lint import WAIVERS, clean_verilog
from .tangent_unit import OUTPUTS, TangentUnit, input_layout, input_names, output_layout

__all__ = ["TOP_NAME", "VERILOG_FILE", "ROM_FILE", "JSON_FILE", "WAIVER_FILE", "TangentUnitTop",
           "port_table", "export_files", "clear_export_memo", "write_export", "MEMO_SIZE"]

TOP_NAME = "tangent_unit"
VERILOG_FILE = "tangent_unit.v"
ROM_FILE = "tangent_unit_rom.hex"
WAIVER_FILE = "tangent_unit.vlt"
JSON_FILE = "tangent_unit.json"

def port_table(config):
    """Every port of the top module: name -> {"direction", "width", "signed", "frac_bits"}, in
    port order (``clk`` and ``rst`` first). Widths and signedness are the unit's own payload
    layouts', so the sheet cannot disagree with the Verilog."""
    def port(direction, shape=unsigned(1), frac=0):
        shape = Shape.cast(shape)
        return {"direction": direction, "width": shape.width, "signed": shape.signed,
                "frac_bits": frac}

    table = {"clk": port("in"), "rst": port("in"), "in_valid": port("in"),
             "in_ready": port("out")}
    for name, field in input_layout(config):
        table[f"in_{name}"] = port("in", field.shape, config.in_format.frac_bits)
    table["out_valid"] = port("out")
    table["out_ready"] = port("in")
    for name, field in output_layout(config):
        frac = 0 if name == "flags" else config.out_format.frac_bits
        table[f"out_{name}"] = port("out", field.shape, frac)
    return table


class TangentUnitTop(wiring.Component):
    """A thin top that maps the unit's stream members to flat port names."""

    def __new__(cls, config, *args, **kwargs):
        plan(config)        # refuse before the Elaboratable exists (see TangentUnit.__new__)
        return super().__new__(cls, config, *args, **kwargs)

    def __init__(self, config):
        self.config = config
        self.unit = TangentUnit(config)
        members = {}
        for name, info in port_table(config).items():
            if name in ("clk", "rst"):
                continue
            shape = signed(info["width"]) if info["signed"] else unsigned(info["width"])
            members[name] = (In if info["direction"] == "in" else Out)(shape)
        super().__init__(members)

    def elaborate(self, platform):
        m = Module()
        m.submodules.unit = unit = self.unit
        m.d.comb += [
            unit.i.valid.eq(self.in_valid),
            self.in_ready.eq(unit.i.ready),
            self.out_valid.eq(unit.o.valid),
            unit.o.ready.eq(self.out_ready),
        ]
        m.d.comb += [unit.i.payload[name].eq(getattr(self, f"in_{name}"))
                     for name in input_names(self.config)]
        m.d.comb += [getattr(self, f"out_{name}").eq(unit.o.payload[name]) for name in OUTPUTS]
        return m


#: The exports made in this process, by configuration (a frozen Config: equal ones export
#: the same bytes), oldest first; at most :data:`MEMO_SIZE`.
_memo = {}
MEMO_SIZE = 64


def export_files(config):
    """The exported files of ``config`` as ``{file name: text}``, nothing written.

    Memoized per configuration in the process: the design is elaborated and converted once,
    and a second export of the same configuration (a cache key of ``synth``, the bench's
    hardware rows, the Verilator run of a scene) costs a dictionary copy.
    :func:`clear_export_memo` forgets them (the tests do, between tests, so that a test
    that patches the generators sees its own design).
    """
    try:
        files = _memo.get(config)
    except TypeError:                   # a configuration that cannot be hashed: not kept
        return _export_files(config)
    if files is None:
        files = _export_files(config)
        while len(_memo) >= MEMO_SIZE:
            _memo.pop(next(iter(_memo)))
        _memo[config] = files
    return dict(files)


def clear_export_memo():
    """Forget the exports :func:`export_files` kept."""
    _memo.clear()


def _export_files(config):
    top = TangentUnitTop(config)
    text = clean_verilog(rtlil.convert(top, name=TOP_NAME, emit_src=False))
    rom, contents = _rom_sheet(config)
    meta = {
        "top": TOP_NAME,
        "config": config.to_dict(),
        "ports": port_table(config),
        "latency": top.unit.latency,
        "ii": top.unit.ii,
        "multipliers": top.unit.plan.schedule.multipliers,
        "reset": "rst: synchronous, active high; clears the valid state only; in_ready is low "
                 "while rst is high",
        "rom_file": ROM_FILE,
        "rom": rom,
        "amaranth": amaranth.__version__,
    }
    return {VERILOG_FILE: text, ROM_FILE: contents,
            JSON_FILE: json.dumps(meta, indent=2) + "\n", WAIVER_FILE: WAIVERS}


def _rom_sheet(config):
    """The sheet's ``rom`` entry and the contents file's text: R's table for formula (9),
    the rsqrt table (its words packed) for the classic baseline and for the renormalizing
    datapath (``r_from = "rsqrt"``: C0 and D)."""
    note = ("tangent_unit.v initializes its ROM inline; the file is the same table for "
            "designs that instantiate their own")
    image = rom_image(config)
    if image.tables:
        note = note.replace("its ROM", "its tables") + " (one word a cell)"
    return ({"entries": len(image.words), "width": image.width, "format": image.layout,
             "file_format": "$readmemh, one word a line", "note": note},
            rom_contents(config, "hex"))


def _check_directory(directory):
    """Refuse a ``directory`` that cannot become the export's folder, creating nothing (the
    one check of an output folder, :func:`models.files.check_output_folder`), as the
    UserError (a ValueError) this function has always raised."""
    try:
        check_output_folder(directory)
    except WriteError as error:
        raise UserError(str(error)) from None


def write_export(config, directory, *, more=None):
    """Write the exported files of ``config`` into ``directory`` (created if missing), all or
    nothing as far as a file system allows; ``more``, a function of ``config`` that returns
    further ``{file name: text}`` (:func:`rtl.package.package_files`), adds its files to the
    same set.

    The directory is checked before anything is generated, and created only once the files
    are: a configuration the RTL refuses, or Ctrl-C while the Verilog is generated, leaves
    no new folder. The files are each written to a temporary name in ``directory``
    and only then renamed into place (:func:`models.files.atomic_write_many`): a failure
    before the renames (a full disk, Ctrl-C) leaves the old set of files, or no folder where
    this call made it. The renames are a step a file, not one: a crash between them (power
    loss, SIGKILL) can leave a mixed set; the JSON sheet's ``config`` says which it holds.

    Parameters
    ----------
    config : Config
    directory : str
    more : callable or None
        ``more(config)`` -> ``{file name: text}``, written after the export's own files; a
        name of theirs is refused.

    Returns
    -------
    paths : list of str, the files written

    Raises
    ------
    models.errors.UserError
        ``directory`` is not a directory or cannot be written.
    models.files.WriteError
        A file could not be written.
    """
    _check_directory(directory)
    files = export_files(config)
    if more is not None:
        extra = more(config)
        clash = sorted(set(extra) & set(files))
        if clash:
            raise ValueError(f"`more` must not replace the export's own files: {clash[0]}")
        files.update(extra)
    paths = [os.path.join(directory, name) for name in files]
    with output_directory(directory):
        atomic_write_many(dict(zip(paths, files.values())))
    return paths
