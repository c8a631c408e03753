import json

import pytest

from tangent_unit.models.budget import BANDS
from tangent_unit.models.families.formula9.budget import TERMS
from tangent_unit.cli import main
from tests.tangent_unit._cli import usage_error


def test_budget_json(capsys):
    assert main(["budget", "--config", "paper", "--random", "20000", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["config"]["name"] == "paper"
    assert [row["ny_max"] for row in data["bands"]] == list(BANDS)
    for row in data["bands"]:
        assert {"ny_max", "bound", "measured", "terms"} <= set(row)
        assert set(row["terms"]) == set(TERMS)
        assert 0 < row["measured"] <= row["bound"]
    model = data["ops"]["model"]
    assert (model["multiplications"], model["additions"], model["rom_reads"]) == (8, 4, 1)
    assert data["ops"]["classic"]["transform"] == {"multiplications": 9, "additions": 6}


def test_budget_table(capsys):
    assert main(["budget", "--config", "accurate", "--random", "1000", "--bands", "0.5,0.9"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("error budget of accurate")
    assert "8 multiplications, 10 additions (6 of them rounding adders), 1 ROM read" in out
    assert "classic TBN: 9 multiplications + 6 additions, then normalization 6 " \
           "multiplications, 2 additions, 1 square root, 1 division" in out


@pytest.mark.parametrize("argv, message", [
    (["budget", "--random", "-5"],
     "tangent-unit budget: error: --random must be a non-negative integer, not -5"),
    (["budget", "--bands", "0.5,1.0"],
     "tangent-unit budget: error: --bands must each be in [0, 1), not 1.0"),
    (["budget", "--bands", "half"],
     "tangent-unit budget: error: --bands must be numbers separated by commas, not 'half'"),
    (["budget", "--config", "nope"],
     "tangent-unit budget: error: unknown configuration 'nope'; expected one of paper, "
     "paper-ii2, paper-pipelined, accurate, nxz, cheap, wide, floor, paper-asset, floor-asset, "
     "each also as NAME-closed (its timing-closed form)"),
])
def test_budget_usage_errors(argv, message, capsys):
    assert usage_error(argv, capsys).endswith(message)


def test_budget_saturating_config_fails_in_one_line(tmp_path, capsys):
    from tangent_unit.models.config import preset
    path = tmp_path / "narrow.json"
    path.write_text(preset("paper").replace(name="narrow", num_format="s0.14").to_json())
    assert main(["budget", "--config", str(path), "--random", "10"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("tangent-unit budget: error: `num_format` s0.14 of configuration "
                          "'narrow' cannot hold") and err.count("\n") == 1


@pytest.mark.parametrize("name", ["paper", "accurate"])
def test_docs_tables_are_current(name, capsys):
    from pathlib import Path
    doc = (Path(__file__).resolve().parents[2] / "docs" / "budget.md").read_text(
        encoding="utf-8")
    marker = f"<!-- tangent-unit budget --config {name} -->\n```\n"
    assert marker in doc
    block = doc.split(marker, 1)[1].split("```", 1)[0]
    assert main(["budget", "--config", name]) == 0
    assert capsys.readouterr().out == block, \
        f"docs/budget.md is stale: paste `tangent-unit budget --config {name}` into its block"
