"""Configuration files on the command line: complete ones load, partial ones are refused."""

import json

from tangent_unit.models.config import preset
from tangent_unit.cli import main


def test_a_saved_preset_loads_back(tmp_path, capsys):
    assert main(["config", "--config", "accurate"]) == 0
    (tmp_path / "mine.json").write_text(capsys.readouterr().out)
    assert main(["config", "--config", str(tmp_path / "mine.json")]) == 0
    assert json.loads(capsys.readouterr().out) == preset("accurate").to_dict()


def test_a_file_with_missing_fields_is_refused(tmp_path, capsys):
    data = preset("paper").to_dict()
    del data["schedule"], data["rom_format"]
    path = tmp_path / "partial.json"
    path.write_text(json.dumps(data))
    assert main(["rom", "--config", str(path)]) == 1
    captured = capsys.readouterr()
    assert captured.err == (f"tangent-unit rom: error: {path}: configuration lacks fields "
                            f"'rom_format', 'schedule'\n")
    assert captured.out == ""


def test_config_lists_every_name_config_takes(capsys):
    """``config --list``: each preset as drawn, then its timing-closed form, a line each."""
    from tangent_unit.models.config import PRESETS
    assert main(["config", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == [n for p in PRESETS for n in (p, f"{p}-closed")]
    assert lines[1].split(None, 1)[1] == "timing-closed  figure2 on 5 multipliers"
    assert lines[4].split(None, 1)[1] == "as drawn       pipelined on 8 multipliers"


def test_a_closed_name_is_the_form_the_measurements_use():
    """``NAME-closed`` is the configuration docs/fpga.md and the benchmark measure under that
    name (fpga.measured.doc_configs), field for field."""
    from tangent_unit.fpga.measured import doc_configs
    for config in doc_configs():
        assert preset(config.name) == config


def _commands_with_config():
    """Each command whose --config takes the unit's presets, with the arguments it needs."""
    return {"config": [], "budget": ["--random", "10"], "rom": [], "stress": [],
            "simulate": ["--vectors", "1"], "verilog": ["-o", "out"],
            "synth": ["--target", "ecp5-25k"],
            "model": ["in.npy", "out.npz"], "board": ["--board", "icebreaker", "-o", "out"],
            "scene": ["--scene", "sphere", "-o", "out"]}


def test_every_command_takes_a_closed_name(monkeypatch, tmp_path):
    """``synth --config paper-closed`` answered "unknown configuration 'paper-closed' ... did
    you mean 'paper-pipelined'?" (issue 21): every command that reads --config takes it."""
    import tangent_unit.commands._common as common
    from tangent_unit.cli import COMMANDS
    seen = []

    class Reached(Exception):
        pass

    real = common.resolve_config

    def resolve(name, parser, **kwargs):
        seen.append(real(name, parser, **kwargs).name)
        raise Reached
    monkeypatch.setattr(common, "resolve_config", resolve)
    # model-bench holds its own name for it (imported before this test or not).
    import tangent_unit.commands.model_bench as model_bench
    monkeypatch.setattr(model_bench, "resolve_config", resolve)
    monkeypatch.chdir(tmp_path)
    commands = _commands_with_config()
    for name in commands:
        assert name in COMMANDS
        with __import__("pytest").raises(Reached):
            main([name, "--config", "floor-closed", *commands[name]])
    # model-bench's --configs takes a list of the same names.
    with __import__("pytest").raises(Reached):
        main(["model-bench", "--configs", "floor-closed", "--vectors", "1000"])
    assert seen == ["floor-closed"] * (len(commands) + 1)
