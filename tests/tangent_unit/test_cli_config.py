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
