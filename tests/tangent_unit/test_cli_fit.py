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
    (["--jobs", "0"], "--jobs must be at least 1, not 0"),
    (["--scheduler", "localhost:1"], "the scheduler address must be tcp://HOST:PORT, not "
                                     "'localhost:1'"),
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


class _Reached(Exception):
    """The arguments passed every check: the fit itself would start now."""


def _stop_at_the_fit(monkeypatch):
    """``fit_scene`` replaced by one that records what it was asked and stops."""
    import tangent_unit.commands.fit as command
    seen = {}

    def fit_scene(scene, *, budget, size, workers, scheduler):
        seen.update(budget=budget, size=size, workers=workers, scheduler=scheduler)
        raise _Reached
    monkeypatch.setattr(command, "fit_scene", fit_scene)
    return seen


def test_the_fit_runs_in_this_process_unless_told(tmp_path, monkeypatch):
    """A candidate takes about 0.1 s at the default size, less than a worker's start: one
    job at a time by default; --jobs and --scheduler reach the search."""
    seen = _stop_at_the_fit(monkeypatch)
    monkeypatch.delenv("TANGENT_UNIT_SCHEDULER", raising=False)
    out = str(tmp_path / "f.json")
    with pytest.raises(_Reached):
        main(["fit", "--scene", "floor", "--no-synth", "-o", out])
    assert (seen["workers"], seen["scheduler"]) == (1, None)
    with pytest.raises(_Reached):
        main(["fit", "--scene", "floor", "--no-synth", "-o", out, "--jobs", "3",
              "--scheduler", "tcp://127.0.0.1:8786"])
    assert (seen["workers"], seen["scheduler"]) == (3, "tcp://127.0.0.1:8786")


@pytest.mark.parametrize("size", [16, 2048])
def test_the_size_bounds_are_taken(size, tmp_path, monkeypatch):
    """The bug it exists for: a bound of --size off by one (16 or 2048 refused)."""
    seen = _stop_at_the_fit(monkeypatch)
    with pytest.raises(_Reached):
        main(["fit", "--scene", "floor", "--no-synth", "--size", str(size), "-o",
              str(tmp_path / "f.json")])
    assert seen["size"] == size


@pytest.mark.parametrize("size", [15, 2049])
def test_one_past_a_size_bound_is_refused(size, tmp_path, monkeypatch, capsys):
    """The smallest refused on either side, with the one-line message."""
    _stop_at_the_fit(monkeypatch)
    err = usage_error(["fit", "--scene", "floor", "--no-synth", "--size", str(size), "-o",
                       str(tmp_path / "f.json")], capsys)
    assert err == f"tangent-unit fit: error: --size must be between 16 and 2048, not {size}"


@pytest.mark.parametrize("text, value", [("5e-324", 5e-324), ("1e308", 1e308),
                                         ("paper", "paper"), ("0.5", 0.5)])
def test_the_smallest_and_largest_budgets_are_taken(text, value, tmp_path, monkeypatch):
    """The bug it exists for: the budget's bound taken as >= 0 (zero levels accepted) or the
    largest finite budget refused."""
    seen = _stop_at_the_fit(monkeypatch)
    with pytest.raises(_Reached):
        main(["fit", "--scene", "floor", "--no-synth", "--budget", text, "-o",
              str(tmp_path / "f.json")])
    assert seen["budget"] == value


@pytest.mark.parametrize("text", ["0", "-0", "0.0", "-5e-324", "inf", "nan", "1e309"])
def test_a_budget_of_zero_or_infinite_is_refused(text, tmp_path, monkeypatch, capsys):
    """Zero levels and the values on either side of the finite ones are refused (one taken
    stops at the fit, failing this test at once)."""
    _stop_at_the_fit(monkeypatch)
    # --budget=TEXT: argparse would take a lone "-5e-324" for an option.
    err = usage_error(["fit", "--scene", "floor", "--no-synth", f"--budget={text}", "-o",
                       str(tmp_path / "f.json")], capsys)
    assert err == f"tangent-unit fit: error: argument --budget: invalid budget value: '{text}'"


def _fitted(monkeypatch, rom_bits):
    """``fit_scene`` replaced by one that returns a made-up fit of ``rom_bits`` ROM bits (a
    segmented 1024 x u7.7 ROM: 14336 bits)."""
    import tangent_unit.commands.fit as command
    from tangent_unit.models.config import preset
    from tangent_unit.scenes.fit import FitResult
    config = preset("paper").replace(name="fit-floor", rom_index="segmented", rom_entries=1024,
                                     rom_value="minimax", rom_format="u7.7", pole_policy="axis")
    summary = {"scene": "floor", "config": config.name, "rom_bits": rom_bits,
               "paper_rom_bits": 16384, "dsp": None, "lut": None, "psnr_db": 60.0,
               "worst_levels": 1, "cure": "converted map",
               "uvs": {"shared": 0.0, "disagree": 0.0, "mirrored": 0.0,
                       "verdict": "converted map serves"},
               "axis": "y", "axis_quantiles": {"x": 0.5, "y": 0.25, "z": 0.75},
               "limits": {"worst_levels": 0.5, "rms_levels": None}, "unit_levels": 0.4,
               "paper_unit_levels": 4.0, "paper": {"psnr_db": 50.0, "worst_levels": 9}}
    monkeypatch.setattr(command, "fit_scene", lambda scene, **kw: FitResult(config, summary))


@pytest.mark.parametrize("rom_bits, words", [
    (14336, "12% smaller than"), (20480, "25% larger than"), (16384, "the same size as")],
    ids=["smaller", "larger", "same"])
def test_the_printed_saving_has_its_sign(rom_bits, words, tmp_path, capsys, monkeypatch):
    """The bug it exists for: the saving against paper's ROM computed the wrong way round, so
    a smaller ROM printed as larger. 14336 bits against 16384 is 1 - 14336/16384 = 12.5%
    smaller, printed as 12% (round half to even); 20480 bits is 25% larger."""
    _fitted(monkeypatch, rom_bits)
    assert main(["fit", "--scene", "floor", "--no-synth", "-q", "-o",
                 str(tmp_path / "f.json")]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[2] == (f"  chose segmented ROM of 1024 x u7.7 = {rom_bits} bits ({words} "
                        f"paper's 16384), Axyz s1.14, numerators s1.14")
