"""The exported Verilog is lint-clean: ``verilator --lint-only`` exits 0 with no waiver, and
``verilator --lint-only -Wall`` exits 0 with the waiver file the export writes."""

import shutil
import subprocess

import pytest
from amaranth.back import verilog

from tangent_unit.models.families.classic.config import CLASSIC_PRESETS
from tangent_unit.models.config import PRESETS, preset
from tests.sim._tools import require
from tangent_unit.rtl.export import (TOP_NAME, TangentUnitTop, VERILOG_FILE, WAIVER_FILE,
                                     write_export)

VERILATOR = shutil.which("verilator")
CONFIGS = [preset(name) for name in PRESETS] + [
    preset(name).replace(name=f"{name}-closed", timing="closed")
    for name in ("paper", "paper-pipelined", "accurate")] + list(CLASSIC_PRESETS.values()) + [
    preset("paper").replace(name="paper-skip", skip="facing")]


def _lint(directory, *extra):
    require(VERILATOR, "Verilator")         # skips, or fails under CI
    return subprocess.run([VERILATOR, "--lint-only", *extra, VERILOG_FILE], cwd=directory,
                          capture_output=True, text=True, timeout=300)


@pytest.mark.slow
@pytest.mark.parametrize("config", CONFIGS, ids=lambda c: c.name)
def test_verilator_lint_is_clean(config, tmp_path):
    write_export(config, tmp_path)
    plain = _lint(tmp_path)
    assert plain.returncode == 0 and "%Warning" not in plain.stderr, plain.stderr
    wall = _lint(tmp_path, "-Wall", WAIVER_FILE)
    assert wall.returncode == 0 and "%Warning" not in wall.stderr, wall.stderr


@pytest.mark.slow
def test_lint_fails_without_the_rewrite_and_without_the_waivers(tmp_path):
    # Amaranth's own Verilog (operands of different widths) fails the plain lint ...
    raw = tmp_path / "raw"
    raw.mkdir()
    (raw / VERILOG_FILE).write_text(verilog.convert(TangentUnitTop(preset("paper")),
                                                    name=TOP_NAME, emit_src=False))
    result = _lint(raw)
    assert result.returncode != 0 and "%Warning-WIDTH" in result.stderr
    # ... and -Wall needs the waivers.
    write_export(preset("paper"), tmp_path / "out")
    result = _lint(tmp_path / "out", "-Wall")
    assert result.returncode != 0 and "%Warning-UNUSEDSIGNAL" in result.stderr
