"""The export's package (rtl/package.py): the FuseSoC core runs for real (FuseSoC and Edalize
from PyPI; Verilator's lint and the Icarus bench), and fails on a broken core, a Verilog
syntax error and a planted wrong output bit; the vectors are the bit-exact model's."""

import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.families.classic.config import CLASSIC_PRESETS
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.rtl.bench_vectors import (VECTORS, VECTORS_FILE, expected, sheet_config,
                                            stimulus, vectors_text)
from tangent_unit.rtl.export import VERILOG_FILE, export_files, write_export
from tangent_unit.rtl.package import (BENCH_FILE, COCOTB_FILE, CORE_FILE, PACKAGE_FILES,
                                      core_name, package_files)
from tangent_unit.fpga.core import core_package
from tests.sim._tools import require
from .planted import plant

FUSESOC = shutil.which("fusesoc", path=os.path.dirname(sys.executable)) or shutil.which("fusesoc")
#: The exported configurations run through FuseSoC: the paper's unit and one with the asset
#: frame's extra inputs.
CONFIGS = ["paper", "paper-asset"]


def _fusesoc(root, target, config, *args):
    require(FUSESOC, "FuseSoC")
    return subprocess.run([FUSESOC, "--cores-root", str(root / "core"), "run", *args,
                           "--target", target, core_name(config)], cwd=root,
                          capture_output=True, text=True, timeout=300)


def _export(root, config):
    write_export(config, root / "core", more=core_package)
    return root


@pytest.fixture(scope="module", params=CONFIGS)
def exported(request, tmp_path_factory):
    config = preset(request.param)
    return _export(tmp_path_factory.mktemp(request.param), config), config


def test_the_package_files_and_the_core():
    config = preset("paper-closed")
    files = package_files(config)
    assert list(files) == list(PACKAGE_FILES)
    core = files[CORE_FILE]
    assert core.startswith("CAPI=2:\n")
    assert "name: tangent-unit:unit:paper-closed:" in core
    for target in ("lint", "sim"):
        assert f"\n  {target}:\n" in core
    # The synthesis targets come from the FPGA flow (tests/fpga/test_core.py).
    assert "synth-" not in core
    # The export's own four files are untouched by the package (the golden check hashes them).
    assert not set(files) & set(export_files(config))
    # The cocotb bench is the package's module, word for word.
    from tangent_unit.rtl import cocotb_bench
    with open(cocotb_bench.__file__, encoding="utf-8") as source:
        assert files[COCOTB_FILE] == source.read()


def test_a_core_name_is_a_valid_vlnv():
    assert core_name(preset("paper").replace(name="my unit/2")).split(":")[2] == "my_unit_2"


@pytest.mark.parametrize("name", ["paper", "paper-asset", "accurate-closed", "floor"])
def test_the_vectors_are_the_models(name):
    config = preset(name)
    text = vectors_text(config)
    assert text == vectors_text(config)                     # seeded
    lines = text.splitlines()
    assert lines[0].startswith("//") and len(lines) == VECTORS + 1
    words = np.array([[int(w, 16) for w in line.split()] for line in lines[1:]])
    columns = stimulus(config)
    inputs = len(columns)
    assert words.shape[1] == inputs + 4
    width = config.in_format.width
    a = words[:, :3] - ((words[:, :3] >> (width - 1)) << width)
    n = words[:, 3:6] - ((words[:, 3:6] >> (width - 1)) << width)
    frame = None
    if "in_fc" in columns:
        frame = np.stack([columns[k] for k in ("in_fc", "in_fs", "in_fw")], axis=1)
    model = transform_codes(a, n, config, frame=frame)
    out = config.out_format.width
    codes = words[:, inputs:inputs + 3]
    assert np.array_equal(codes - ((codes >> (out - 1)) << out), model.codes)
    assert np.array_equal(words[:, -1], expected(config, columns)[1])
    # The stress cases are there: the pole and |Ny| one code below 1.0.
    one = 1 << config.in_format.frac_bits
    assert {one, -one, one - 1}.issubset(set(n[:, 1].tolist()))


def test_vectors_for_run_time_skip_and_the_baseline():
    skip = preset("paper").replace(name="paper-skip", skip="facing")
    assert set(stimulus(skip, 64)["in_cull"].tolist()) == {0, 1}
    assert "in_cull" in vectors_text(skip, 64).splitlines()[0]
    classic = CLASSIC_PRESETS["classic"]
    assert list(stimulus(classic, 16))[3:9] == ["in_tx", "in_ty", "in_tz", "in_bx", "in_by",
                                                  "in_bz"]
    assert sheet_config(classic.to_dict()) is classic
    custom = preset("paper").replace(name="custom", skip="facing")
    assert sheet_config(custom.to_dict()) == custom


@pytest.mark.slow
def test_core_info_parses_every_target(exported):
    root, config = exported
    require(FUSESOC, "FuseSoC")
    info = subprocess.run([FUSESOC, "--cores-root", str(root / "core"), "core-info",
                           core_name(config)], capture_output=True, text=True, timeout=120)
    assert info.returncode == 0, info.stderr
    for target in ("lint", "sim", "synth-ice40", "synth-ecp5"):
        assert f"\n{target} " in info.stdout
    # The synthesis targets set up (Yosys scripts written; no tool run).
    for target in ("synth-ice40", "synth-ecp5"):
        done = _fusesoc(root, target, config, "--setup")
        assert done.returncode == 0, done.stdout + done.stderr


@pytest.mark.slow
@pytest.mark.sim
def test_lint_and_sim_pass(exported):
    root, config = exported
    lint = _fusesoc(root, "lint", config)
    assert lint.returncode == 0, lint.stdout + lint.stderr
    assert "--lint-only" in (next((root / "build").glob("*/lint/*.vc"))).read_text()
    sim = _fusesoc(root, "sim", config)
    assert sim.returncode == 0, sim.stdout + sim.stderr
    assert f"tb_tangent_unit PASS: {VECTORS} vectors, 0 mismatches" in sim.stdout


def _broken(tmp_path, config, name, edit):
    root = _export(tmp_path, config)
    path = root / "core" / name
    path.write_text(edit(path.read_text()))
    return root


@pytest.mark.slow
@pytest.mark.sim
@pytest.mark.parametrize("fault", ["flip-bit", "ignore-out-ready"])
def test_sim_fails_on_a_planted_fault(fault, tmp_path):
    config = preset("paper")
    root = _broken(tmp_path, config, VERILOG_FILE, lambda text: plant(text, config, fault))
    sim = _fusesoc(root, "sim", config)
    assert sim.returncode != 0
    assert "tb_tangent_unit FAIL:" in sim.stdout and "mismatches" in sim.stdout


@pytest.mark.slow
def test_lint_fails_on_a_syntax_error(tmp_path):
    config = preset("paper")
    root = _broken(tmp_path, config, VERILOG_FILE, lambda text: text.replace(";", "", 1))
    lint = _fusesoc(root, "lint", config)
    assert lint.returncode != 0 and "%Error" in lint.stdout + lint.stderr


@pytest.mark.slow
@pytest.mark.parametrize("edit", [
    # A fileset that names a file the export does not have.
    lambda text: text.replace(f"      - {BENCH_FILE}\n", f"      - {BENCH_FILE}\n"
                                                        "      - missing.v\n"),
    # A core that is not CAPI2 (its header gone): FuseSoC finds no such core.
    lambda text: text.replace("CAPI=2:\n", ""),
], ids=["missing-file", "no-header"])
def test_fusesoc_fails_on_a_broken_core(edit, tmp_path):
    config = preset("paper")
    root = _broken(tmp_path, config, CORE_FILE, edit)
    done = _fusesoc(root, "sim", config)
    assert done.returncode != 0, done.stdout


@pytest.mark.slow
@pytest.mark.sim
def test_the_bench_catches_a_dropped_handshake_and_reads_the_vectors(tmp_path):
    """in_ready stuck high loses vectors; a vectors file of wrong expectations fails."""
    config = preset("paper")
    root = _broken(tmp_path / "a", config, VERILOG_FILE,
                   lambda text: plant(text, config, "in-ready-high"))
    sim = _fusesoc(root, "sim", config)
    assert sim.returncode != 0 and "tb_tangent_unit FAIL:" in sim.stdout

    def wrong(text):
        lines = text.splitlines()
        words = lines[5].split()
        words[-2] = f"{int(words[-2], 16) ^ 1:0{len(words[-2])}x}"
        lines[5] = " ".join(words)
        return "\n".join(lines) + "\n"

    root = _broken(tmp_path / "b", config, VECTORS_FILE, wrong)
    sim = _fusesoc(root, "sim", config)
    assert sim.returncode != 0 and "1 mismatches" in sim.stdout


def test_more_files_cannot_replace_the_exports(tmp_path):
    with pytest.raises(ValueError, match=r"^`more` must not replace the export's own files: "
                                         r"tangent_unit.v$"):
        write_export(preset("paper"), tmp_path / "out",
                     more=lambda config: {VERILOG_FILE: "module x; endmodule\n"})
    assert not (tmp_path / "out").exists()
