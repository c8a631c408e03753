import functools
import json
import re

import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.fixed_model import FixedResult, transform_codes
from tangent_unit.sim.results import MISMATCH_KINDS
from tangent_unit.cli import main
from tests.tangent_unit._cli import usage_error
import tangent_unit.commands.simulate as command

pytestmark = pytest.mark.sim


def test_simulate_json(capsys):
    assert main(["simulate", "--config", "paper-pipelined", "--vectors", "60", "--stall", "0.3",
                 "--seed", "4", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["config"] == "paper-pipelined" and data["vectors"] == 60
    assert data["mismatches"] == 0 and data["first_mismatches"] == []
    assert list(data["mismatches_by_kind"]) == list(MISMATCH_KINDS)
    assert data["cycles"] >= 60 and data["cycles_per_s"] > 0
    assert 0 < data["max_error"] <= data["error_bound"]


def test_simulate_line_and_vcd(tmp_path, capsys):
    vcd = tmp_path / "w.vcd"
    assert main(["simulate", "--vectors", "10", "--vcd", str(vcd)]) == 0
    line = capsys.readouterr().out.strip()
    assert line.startswith("paper (figure2): 10 vectors, stall 0.0, ")
    assert " 0 mismatches; max error " in line
    assert "$enddefinitions" in vcd.read_text()


def test_a_failing_run_says_why_in_one_line(monkeypatch, capsys):
    def wrong(a, n, config):
        right = transform_codes(a, n, config)
        return FixedResult(codes=right.codes + 1, flags=right.flags)

    monkeypatch.setattr(command, "simulate", functools.partial(command.simulate, model=wrong))
    assert main(["simulate", "--config", "paper-pipelined", "--vectors", "5"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("tangent-unit simulate: error: 5 mismatches (bits 5); first: bits: "
                          "vector 0 at output 0, a=(")
    assert err.count("\n") == 1


@pytest.mark.parametrize("argv, message", [
    (["--vectors", "0"], "--vectors must be at least 1, not 0"),
    (["--stall", "1"], "--stall must be a probability in [0, 1), not 1.0"),
    (["--config", "papr"], "unknown configuration 'papr'; expected one of paper, paper-ii2, "
                           "paper-pipelined, accurate, nxz, cheap, wide, floor, paper-asset, floor-asset, each also as NAME-closed (its timing-closed form); did you mean 'paper'?"),
])
def test_usage_errors_exit_2(argv, message, capsys):
    assert usage_error(["simulate", *argv], capsys) == (
        f"tangent-unit simulate: error: {message}")


def test_simulate_without_a_budget(tmp_path, capsys):
    path = tmp_path / "narrow.json"
    path.write_text(preset("paper").replace(name="narrow", out_format="s0.8",
                                            rom_index="segmented", rom_entries=512,
                                            rom_format="u8.8").to_json())
    assert main(["simulate", "--config", str(path), "--vectors", "40"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].endswith(" 0 mismatches; bit-exact check only")
    assert re.fullmatch(r"float check skipped: no error budget \(`out_format` s0\.8 of "
                        r"configuration 'narrow' cannot hold 1\.0\d+; the error bound "
                        r"assumes nothing saturates\)", lines[1]), lines[1]
    assert main(["simulate", "--vectors", "20", "--no-budget", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["budget_checked"] is False and data["max_error"] is None
