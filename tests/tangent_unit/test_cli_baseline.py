"""``tangent-unit baseline``, the commands that take the baseline, those that refuse it, and
docs/baseline.md's generated parts."""

import json
from pathlib import Path

import pytest

from tangent_unit.models.families.classic.bound import BENCH_BANDS
from tangent_unit.models.families.classic.choices import choice_table
from tangent_unit.cli import main
from ._cli import usage_error

DOC = Path(__file__).resolve().parents[2] / "docs" / "baseline.md"


def test_json_report(capsys):
    assert main(["baseline", "--random", "20000", "--seed", "3", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["config"]["name"] == "classic" and report["random"] == 20000
    assert [row["ny_max"] for row in report["bands"]] == list(BENCH_BANDS)
    assert all(row["measured"] <= row["bound"] for row in report["bands"])
    assert all(case["ok"] for case in report["stress"])


@pytest.mark.parametrize("argv, message", [
    (["budget", "--config", "classic"], "tangent-unit budget: error: 'classic' is the classic "
     "baseline, which this command does not run (only the unit's own datapaths); "
     "`tangent-unit baseline`, "
     "`verilog`, `simulate` and `synth` take it"),
    (["baseline", "--config", "paper"], "tangent-unit baseline: error: --config must name a "
     "baseline configuration (classic, classic-closed, classic-table), not 'paper'"),
    (["baseline", "--random", "-1"], "tangent-unit baseline: error: --random must be an "
     "integer from 0 to 5000000, not -1"),
])
def test_usage_errors(argv, message, capsys):
    assert usage_error(argv, capsys) == message


def test_simulate_takes_the_baseline(capsys):
    assert main(["simulate", "--config", "classic-closed", "--vectors", "60", "--stall", "0.3",
                 "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["mismatches"] == 0 and report["error_bound"] > report["max_error"] > 0


def _block(text, start, end):
    return text.split(start + "\n", 1)[1].split(end, 1)[0]


def test_doc_report_is_current(capsys):
    assert main(["baseline", "--quiet"]) == 0
    fresh = capsys.readouterr().out
    doc = _block(DOC.read_text(encoding="utf-8"), "<!-- tangent-unit baseline -->\n```", "```")
    assert doc == fresh, "docs/baseline.md is stale: run python docs/regenerate.py"


def test_doc_choices_are_current():
    doc = _block(DOC.read_text(encoding="utf-8"), "<!-- baseline choices -->",
                 "<!-- end baseline choices -->")
    assert doc == choice_table(), "docs/baseline.md is stale: run python docs/regenerate.py"
