"""``tangent-unit verilog`` writes its files (the export's four and the package's,
rtl/package.py) all or nothing, and leaves no folder it made when it fails."""

import errno
import json

import pytest

import tangent_unit.models.files

from tangent_unit import models
from tangent_unit.models.config import preset
from tangent_unit.rtl.export import JSON_FILE, ROM_FILE, VERILOG_FILE, WAIVER_FILE
from tangent_unit.fpga.core import synthesis_file_names
from tangent_unit.rtl.package import PACKAGE_FILES
import tangent_unit.rtl.export
from tangent_unit import rtl
from tangent_unit.cli import main

NAMES = sorted([VERILOG_FILE, ROM_FILE, JSON_FILE, WAIVER_FILE, *PACKAGE_FILES,
                *synthesis_file_names()])


def _fail_on_second_write(monkeypatch, error):
    """Make the second file written raise ``error``."""
    write = models.files._write
    calls = []

    def failing(path, data):
        calls.append(path)
        if len(calls) == 2:
            raise error
        write(path, data)

    monkeypatch.setattr(models.files, "_write", failing)


@pytest.fixture(scope="module")
def old_set(tmp_path_factory):
    directory = tmp_path_factory.mktemp("verilog") / "out"
    assert main(["verilog", "--config", "paper", "-o", str(directory)]) == 0
    return {p.name: p.read_bytes() for p in directory.iterdir()}


def _copy(files, directory):
    directory.mkdir()
    for name, data in files.items():
        (directory / name).write_bytes(data)


@pytest.mark.parametrize("error, status, last", [
    (OSError(errno.ENOSPC, "No space left on device"), 1,
     "error: cannot write '{rom}': No space left on device"),
    (KeyboardInterrupt(), 130, "interrupted"),
])
def test_a_failure_on_the_second_file_keeps_the_old_set(error, status, last, old_set, tmp_path,
                                                        monkeypatch, capsys):
    directory = tmp_path / "out"
    _copy(old_set, directory)
    _fail_on_second_write(monkeypatch, error)
    assert main(["verilog", "--config", "paper-pipelined", "-o", str(directory)]) == status
    rom = directory / ROM_FILE
    assert capsys.readouterr().err == f"tangent-unit verilog: {last.format(rom=rom)}\n"
    assert {p.name: p.read_bytes() for p in directory.iterdir()} == old_set
    assert json.loads(old_set[JSON_FILE])["config"]["name"] == "paper"


def test_a_refused_configuration_leaves_no_new_folder(tmp_path, capsys):
    path = tmp_path / "three.json"
    path.write_text(json.dumps({**preset("paper").to_dict(), "name": "three", "multipliers": 3}))
    assert main(["verilog", "--config", str(path), "-o", str(tmp_path / "new" / "out")]) == 1
    # Refused when the file is read (a Config its schedule cannot run does not validate).
    assert capsys.readouterr().err == (f"tangent-unit verilog: error: {path}: schedule "
                                       f"'figure2' needs 5 multipliers, but `multipliers` is 3\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["three.json"]


@pytest.mark.parametrize("where", ["export_files", "_write"])
def test_ctrl_c_leaves_no_new_folder(where, tmp_path, monkeypatch, capsys):
    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(rtl.export if where == "export_files" else models.files, where,
                        interrupted)
    assert main(["verilog", "-o", str(tmp_path / "new" / "out")]) == 130
    assert capsys.readouterr().err == "tangent-unit verilog: interrupted\n"
    assert list(tmp_path.iterdir()) == []


def test_an_existing_folder_is_kept_on_failure(tmp_path, monkeypatch, capsys):
    (tmp_path / "out").mkdir()
    _fail_on_second_write(monkeypatch, KeyboardInterrupt())
    assert main(["verilog", "-o", str(tmp_path / "out")]) == 130
    assert [p.name for p in tmp_path.iterdir()] == ["out"] and not any((tmp_path / "out").iterdir())


def test_a_successful_export_leaves_only_its_files(tmp_path, old_set, capsys):
    directory = tmp_path / "out"
    _copy(old_set, directory)
    assert main(["verilog", "--config", "paper-pipelined", "-o", str(directory)]) == 0
    assert sorted(p.name for p in directory.iterdir()) == NAMES
    assert json.loads((directory / JSON_FILE).read_text())["config"]["name"] == "paper-pipelined"
    # The one-line output names every file written.
    assert capsys.readouterr().out.count(str(directory)) == len(NAMES)
