import json

import pytest

from tangent_unit.models.config import Config
from tangent_unit.scenes.scene import BARREL
from tangent_unit.scenes.scene import KHRONOS
from tangent_unit.cli import main
from tangent_unit.commands.fit import JSON_KEYS
from tests.fpga.runs import TOOLS_INSTALLED
from tests.tangent_unit._cli import usage_error


def _fit(argv, capsys):
    assert main(["fit", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.sim        # the saved configuration's RTL tile
def test_fit_saves_a_configuration_that_scene_renders(tmp_path, capsys):
    saved = tmp_path / "floor.json"
    data = _fit(["--scene", "floor", "--size", "64", "--no-synth", "-o", str(saved)], capsys)
    assert list(data)[:len(JSON_KEYS)] == list(JSON_KEYS)
    assert data["dsp"] is None and data["lut"] is None and data["saved"] == str(saved)
    config = Config.from_json(saved.read_text())
    assert config.name == "fit-floor" and config.axis == data["axis"] != "y"
    assert data["rom_bits"] == config.rom_entries * config.rom_format.width
    out = tmp_path / "scene"
    assert main(["scene", "--scene", "floor", "--config", str(saved), "-o", str(out),
                 "--size", "64", "--rtl-tile", "4"]) == 0
    scene = json.loads((out / "scene.json").read_text())
    assert scene["axis"] == config.axis and scene["rtl"]["bit_exact"] is True
    assert scene["worst_levels"] == data["worst_levels"]


def test_fit_takes_a_glb_file_and_says_what_it_chose(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["fit", "--scene", str(BARREL), "--size", "64", "--no-synth", "-q"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == ("barrel: UVs 0.0% of the map's texels shared, 0.0% claimed by frames "
                        "that disagree, 0.0% of the triangles mirrored: converted map serves; "
                        "cure: converted map")
    assert lines[1].startswith("  axis y (|N| along it at the 99.9th percentile")
    assert lines[-1] == "  saved -> fit-barrel.json"
    assert Config.from_json((tmp_path / "fit-barrel.json").read_text()).axis == "y"


@pytest.mark.slow       # real synthesis and place and route (Yosys, nextpnr)
@pytest.mark.skipif(not TOOLS_INSTALLED, reason="the YoWASP tools are not installed")
def test_fit_reports_the_synthesized_resources(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("TANGENT_UNIT_CACHE", str(tmp_path / "synth"))
    data = _fit(["--scene", "floor", "--size", "32", "-o", str(tmp_path / "f.json"),
                 "--target", "ecp5-25k"], capsys)
    assert data["target"] == "ecp5-25k"
    assert isinstance(data["dsp"], int) and data["dsp"] >= 1 and data["lut"] > 0


@pytest.mark.parametrize("argv, message", [
    (["--budget", "zero"], "argument --budget: invalid budget value: 'zero'"),
    (["--budget", "-1"], "argument --budget: invalid budget value: '-1'"),
    (["--size", "8"], "--size must be between 16 and 2048, not 8"),
    (["--target", "ice41"], "unknown target 'ice41'"),
    (["-o", "x.txt"], "--output must end in .json, not 'x.txt'"),
])
def test_bad_arguments_are_usage_errors(argv, message, capsys):
    err = usage_error(["fit", "--scene", "floor", "--no-synth", *argv], capsys)
    assert err.startswith(f"tangent-unit fit: error: {message}")


def test_unknown_scene_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as done:
        main(["fit", "--scene", "bareel", "--no-synth"])
    assert done.value.code == 2
    assert capsys.readouterr().err.splitlines()[-1].startswith(
        "tangent-unit fit: error: unknown scene 'bareel'")


def test_fit_carries_the_assets_frame_where_uvs_are_shared(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scene = str(KHRONOS["NormalTangentMirrorTest"])
    assert main(["fit", "--scene", scene, "--size", "64", "--no-synth", "-q"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].endswith("claimed by frames that disagree, 0.8% of the triangles "
                             "mirrored: shared or mirrored UVs: carry the asset's frame; cure: "
                             "asset frame")
    assert lines[1].startswith("  axis per triangle")
    config = Config.from_json((tmp_path / "fit-NormalTangentMirrorTest.json").read_text())
    assert config.frame == "asset"
