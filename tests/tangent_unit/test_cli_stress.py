import json
from pathlib import Path
import re

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.stress import CASE_NAMES, format_report, run_stress, stress_cases
from tangent_unit.cli import main
from tests.tangent_unit._cli import usage_error


def test_stress_json_is_the_report(capsys):
    assert main(["stress", "--config", "accurate", "--count", "128", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == json.loads(json.dumps(run_stress(preset("accurate"), count=128)))
    assert [case["name"] for case in data["cases"]] == list(CASE_NAMES)


def test_stress_table(capsys):
    assert main(["stress", "--count", "128"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("stress: paper, errors against polar_rotation(a_float, "
                               "normalize(n_float)), unit length within 0.00195, error bound")
    assert lines[1].split()[:4] == ["case", "vectors", "unit", "in"]
    rows = {line.split()[0]: line.split() for line in lines[3:3 + len(CASE_NAMES)]}
    assert list(rows) == list(CASE_NAMES)
    report = run_stress(preset("paper"), count=128)
    for case in report["cases"]:
        row = rows[case["name"]]
        assert int(row[1]) == case["vectors"]
        assert row[-3:] == [str(case["flags"][k]) for k in ("POLE", "SAT", "CLIP")]
    assert lines[3 + len(CASE_NAMES)] == "pole policy 'clamp':"
    assert lines[-2].startswith("  A = (0.48, 0.6, 0.64), N = (0.0, -1.0, 0.0) -> "
                                "(+0.00000, +0.00000, -0.59998) flags POLE")
    assert lines[-1] == ("verdict: PASS: every unit-input case within the error bound 0.00499 "
                         "off the pole (|Ny| <= 0.9); output length off by more than 0.00195 "
                         "off the pole in a-perp-n (within what the bound allows)")


def test_stress_fail_is_exit_1(capsys, monkeypatch):
    import tangent_unit.commands.stress as command

    real = command.run_stress

    def failing(config, count):
        report = real(config, count=count)
        report["verdict"] = {"pass": False, "failures": ["a-perp-n: off-pole error 1 above "
                                                         "the bound 0.005"],
                             "not_unit_length": []}
        return report
    monkeypatch.setattr(command, "run_stress", failing)
    assert main(["stress", "--count", "128"]) == 1
    captured = capsys.readouterr()
    assert captured.out.splitlines()[-1].startswith("verdict: FAIL: a-perp-n: off-pole error")
    assert captured.err == ("tangent-unit stress: error: stress verdict FAIL: a-perp-n: "
                            "off-pole error 1 above the bound 0.005\n")


def test_stress_bad_count_is_a_usage_error(capsys):
    assert usage_error(["stress", "--count", "3"], capsys) == (
        "tangent-unit stress: error: --count must be between 64 and 1048576, not 3")


@pytest.mark.parametrize("bad, text", [(np.nan, "nan"), (-np.inf, "-inf")])
def test_non_finite_input_fails_in_one_line(bad, text, tmp_path, capsys):
    vectors = np.zeros((2, 6))
    vectors[1, 3] = bad
    np.save(tmp_path / "in.npy", vectors)
    assert main(["model", str(tmp_path / "in.npy"), str(tmp_path / "out.npz")]) == 1
    assert capsys.readouterr().err == (f"tangent-unit model: error: input values must be "
                                       f"finite, not {text} (at index (1, 3))\n")
    assert not (tmp_path / "out.npz").exists()


DOC = Path(__file__).resolve().parents[2] / "docs" / "stress.md"


def test_doc_results_match_the_code():
    text = DOC.read_text(encoding="utf-8")
    blocks = re.findall(r"```\n(.*?)\n```", text, re.S)
    assert blocks == [format_report(run_stress(preset(name))) for name in ("paper", "accurate")], \
        "docs/stress.md is stale: paste `tangent-unit stress --config paper` (and accurate)"
    for case in stress_cases(preset("paper")):
        assert f"| `{case.name}` | {len(case)} | {case.description} |" in text, case.name
