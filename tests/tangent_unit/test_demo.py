"""``tangent-unit demo``, the README's main job: one real run end to end, and a failed run
that leaves the old folder as it was."""

import json
import re

import pytest

import tangent_unit.demo as demo
from tangent_unit.cli import main


@pytest.mark.slow
def test_demo_makes_the_whole_folder(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "-o", str(out)]) == 0
    line = capsys.readouterr().out.strip()
    assert re.fullmatch(r"demo: barrel through paper [\d.]+ dB / worst \d+ levels, accurate "
                        r"[\d.]+ dB / worst \d+ levels; report in .*/report\.html \(\d+ s\)",
                        line), line
    summary = json.loads((out / "summary.json").read_text())
    for name in ("paper", demo.BEST_PRESET):
        assert summary["scenes"][name]["rtl_mismatches"] == 0
    assert summary["waveform"]["mismatches"] == 0
    skip = summary["scenes"]["paper"]["skip"]
    assert skip["available"] and skip["image_unchanged"]
    assert skip["cycles_per_vector"] < skip["cycles_per_vector_without_skip"] == 4.0
    report = (out / "report.html").read_text()
    links = re.findall(r"(?:src|href)=['\"]([^'\"]+)['\"]", report)
    assert len(links) >= 14
    for link in links:
        assert (out / link).is_file(), link
    for name in ("verilog/tangent_unit.v", "verilog/tangent_unit_rom.hex", "pareto.png",
                 "waveform.png", "budget.txt", "stress.txt", "bench.json"):
        assert (out / name).stat().st_size > 0, name
    # Nothing but the folder itself beside it.
    assert [p.name for p in tmp_path.iterdir()] == ["demo"]


def test_failed_run_leaves_the_old_folder(tmp_path, monkeypatch):
    out = tmp_path / "demo"
    out.mkdir()
    (out / "old.txt").write_text("old")

    def fail(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(demo, "_command_output", fail)
    with pytest.raises(KeyboardInterrupt):
        demo.run_demo(str(out))
    assert [p.name for p in tmp_path.iterdir()] == ["demo"]
    assert [p.name for p in out.iterdir()] == ["old.txt"]


def test_html_table_from_markdown():
    html = demo._table(["| a | b \\| c |", "|---|---|", "| `x` | <y> |"])
    assert html == ("<table><tr><th>a</th><th>b | c</th></tr>\n"
                    "<tr><td>x</td><td>&lt;y&gt;</td></tr></table>")
