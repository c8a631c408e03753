import json
import math
from pathlib import Path

import pytest

from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.romfile import rom_contents, rom_metadata
from tangent_unit.cli import main
from tests.tangent_unit._cli import usage_error
from tangent_unit.commands.rom import render_table


@pytest.mark.parametrize("fmt", ["hex", "mif", "coe"])
def test_rom_writes_each_format(fmt, tmp_path, capsys):
    path = tmp_path / f"rom.{fmt}"
    assert main(["rom", "--config", "paper", "--format", fmt, "-o", str(path)]) == 0
    assert path.read_text(encoding="utf-8") == rom_contents(preset("paper"), fmt)
    out = capsys.readouterr().out
    assert out == (f"1024 entries of u5.11 ({fmt}) -> {path}; worst relative error 7.499e-01 "
                   f"at |Ny| = 0.999939\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"rom.{fmt}"]   # no temp file left


def test_rom_default_is_hex_of_paper(tmp_path):
    path = tmp_path / "rom.hex"
    assert main(["rom", "-o", str(path)]) == 0
    lines = path.read_text(encoding="utf-8").splitlines()
    assert len(lines) == 1024
    assert [int(line, 16) for line in lines] == [
        math.floor(2048 / math.sqrt(1 - (k / 1024) ** 2) + 0.5) for k in range(1024)]


def test_rom_to_stdout(capsys):
    assert main(["rom", "--config", "accurate", "--format", "coe"]) == 0
    assert capsys.readouterr().out == rom_contents(preset("accurate"), "coe")


@pytest.mark.parametrize("with_output", [False, True])
def test_rom_json_metadata(with_output, tmp_path, capsys):
    argv = ["rom", "--config", "accurate", "--json"]
    if with_output:
        argv += ["--format", "mif", "-o", str(tmp_path / "r.mif")]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    expected = rom_metadata(preset("accurate"))
    assert data == dict(expected, format="mif" if with_output else "hex",
                        output=str(tmp_path / "r.mif") if with_output else None)
    assert (tmp_path / "r.mif").exists() == with_output


def test_rom_unknown_format_is_a_usage_error(capsys):
    assert usage_error(["rom", "--format", "bin"], capsys) == (
        "tangent-unit rom: error: argument --format: invalid choice: 'bin' "
        "(choose from 'hex', 'mif', 'coe')")


def test_rom_unwritable_output_fails_in_one_line(tmp_path, capsys):
    target = tmp_path / "missing" / "rom.hex"
    assert main(["rom", "-o", str(target)]) == 1
    assert capsys.readouterr().err == (f"tangent-unit rom: error: cannot write {str(target)!r}: "
                                       f"No such file or directory\n")
    assert main(["rom", "-o", str(tmp_path)]) == 1     # a directory
    assert capsys.readouterr().err == (f"tangent-unit rom: error: cannot write "
                                       f"{str(tmp_path)!r}: Is a directory\n")
    assert list(tmp_path.iterdir()) == []


def test_rom_unknown_config_is_a_usage_error(capsys):
    assert usage_error(["rom", "--config", "papr"], capsys) == (
        f"tangent-unit rom: error: unknown configuration 'papr'; expected one of "
        f"{', '.join(PRESETS)}, each also as NAME-closed (its timing-closed form); did you "
        f"mean 'paper'?")


def test_doc_table_matches_the_code(capsys):
    doc = Path(__file__).resolve().parents[2] / "docs" / "rom.md"
    assert render_table() in doc.read_text(encoding="utf-8"), \
        "docs/rom.md is stale: paste `tangent-unit rom --markdown` into it"
    assert main(["rom", "--markdown"]) == 0
    assert capsys.readouterr().out == render_table()


def test_rom_onto_a_symlink_writes_its_target(tmp_path, capsys):
    (tmp_path / "real.hex").write_text("old")
    (tmp_path / "link.hex").symlink_to("real.hex")
    assert main(["rom", "-o", str(tmp_path / "link.hex")]) == 0
    assert (tmp_path / "link.hex").is_symlink()
    assert (tmp_path / "real.hex").read_text() == rom_contents(preset("paper"), "hex")


@pytest.mark.parametrize("argv, message", [
    (["--markdown", "-o", "r.hex"], "argument --markdown: not allowed with argument -o/--output"),
    (["--json", "--markdown"], "argument --markdown: not allowed with argument --json"),
    (["--markdown", "--config", "paper"],
     "argument --markdown: not allowed with argument --config"),
    (["--markdown", "--format", "hex"], "argument --markdown: not allowed with argument --format"),
    (["--format", "mif", "-o", "r.hex"],
     "--format mif does not match -o 'r.hex' (a .hex file holds the hex format); leave "
     "--format out to take the format from the extension"),
])
def test_rom_conflicting_flags_are_usage_errors(argv, message, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert usage_error(["rom", *argv], capsys) == f"tangent-unit rom: error: {message}"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name, fmt", [("r.mif", "mif"), ("r.COE", "coe"), ("r.hex", "hex"),
                                       ("r.mem", "hex")])
def test_rom_format_follows_the_extension(name, fmt, tmp_path, capsys):
    assert main(["rom", "-o", str(tmp_path / name)]) == 0
    assert (tmp_path / name).read_text() == rom_contents(preset("paper"), fmt)
    assert f"({fmt}) -> " in capsys.readouterr().out


def test_rom_format_given_for_another_extension(tmp_path, capsys):
    assert main(["rom", "--format", "coe", "-o", str(tmp_path / "r.txt")]) == 0
    assert (tmp_path / "r.txt").read_text() == rom_contents(preset("paper"), "coe")
