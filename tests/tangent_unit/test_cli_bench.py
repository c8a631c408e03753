"""``tangent-unit bench``: its usage errors, and one quick run of ``paper`` end to end (the
synthesis results from the session's real runs)."""

import json

import pytest

from tangent_unit.fpga import CACHE_ENV
from tangent_unit.cli import main
from tests.fpga.runs import requires_tools
from tests.tangent_unit._cli import usage_error


@pytest.mark.parametrize("argv, message", [
    (["--presets", ""], "--presets must name at least one preset, not ''"),
    (["--presets", "paper,papr"], "--presets: unknown preset 'papr'; expected some of paper, "
     "paper-ii2, paper-pipelined, accurate, nxz, cheap, wide, floor, paper-asset, floor-asset"),
    (["--presets", "cheap"], "--presets must include paper (the benchmark measures against it)"),
    (["--json", "out.txt"], "--json must name a .json file, not 'out.txt'"),
    (["--plot", "out.jpg"], "--plot must name a .png file, not 'out.jpg'"),
    (["--markdown", "out.txt"], "--markdown must name a .md file, not 'out.txt'"),
])
def test_usage_errors(argv, message, capsys):
    assert usage_error(["bench", *argv], capsys) == f"tangent-unit bench: error: {message}"


@pytest.mark.slow
@requires_tools
def test_quick_run_writes_table_json_plot_and_doc(paper_runs, synth_cache, capsys, monkeypatch,
                                                 tmp_path):
    monkeypatch.setenv(CACHE_ENV, str(synth_cache))
    out = tmp_path / "b"
    out.mkdir()
    assert main(["bench", "--quick", "--presets", "paper", "--json", str(out / "b.json"),
                 "--plot", str(out / "b.png"), "--markdown", str(out / "b.md")]) == 0
    text = capsys.readouterr().out
    data = json.loads((out / "b.json").read_text())
    names = [c["name"] for c in data["configs"]]
    assert names == ["paper", "paper-closed", "classic", "classic-closed", "classic-table"]
    paper = data["configs"][0]
    assert set(paper["error"]) == {"0.5", "0.9", "0.99", "0.999", "1"}
    for target in ("ecp5-25k", "ice40-up5k"):
        assert paper["dsp"][target] == paper_runs[target][0]["dsp"] == 5
        assert paper["ns_per_vector"][target] == paper_runs[target][0]["ns_per_vector"]
    # The simulators ran on paper, bit-exact.
    assert paper["amaranth"]["ok"] and paper["amaranth"]["vectors"] == 500
    if paper["verilator"] is not None:
        assert paper["verilator"]["ok"]
    assert f"| `paper` | ecp5-25k | 16384 | 5 | {paper['lut']['ecp5-25k']} |" in text
    assert (out / "b.png").read_bytes()[:4] == b"\x89PNG"
    assert (out / "b.md").read_text().endswith(text)
    assert "![error against cost](b.png)" in (out / "b.md").read_text()
    assert sorted(p.name for p in out.iterdir()) == ["b.json", "b.md", "b.png"]
