"""``docs/bench.md`` is the output of ``tangent-unit bench``: its error table must be the one
the code computes now (deterministic: seeded vectors, bit-exact models), so a change to a
preset's arithmetic or to the floors makes it stale."""

from pathlib import Path

import pytest

from tangent_unit.bench.report import error_table
from tangent_unit.bench.run import BASELINES, accuracy_side
from tangent_unit.models.config import PRESETS

DOC = Path(__file__).resolve().parents[2] / "docs" / "bench.md"


@pytest.mark.slow       # over 10 s: the error table measured again
def test_error_table_is_current():
    text = DOC.read_text(encoding="utf-8")
    assert "Benchmark (full)" in text, "docs/bench.md must come from a full run (no --quick)"
    side = accuracy_side(presets=tuple(PRESETS))
    result = {"bands": ["0.5", "0.9", "0.99", "0.999", "1"], "floor": side["floor"],
              "software": {"float32_error": side["float32_error"]},
              "configs": [{"preset": name, "error": side["errors"][name]}
                          for name in (*PRESETS, *BASELINES)]}
    expected = "\n".join(error_table(result))
    assert expected in text, ("docs/bench.md's error table is stale: run tangent-unit bench "
                              "--markdown docs/bench.md --json docs/bench.json --plot "
                              "docs/bench.png")


def test_doc_links_its_picture():
    text = DOC.read_text(encoding="utf-8")
    for name, alt in (("bench.png", "error against cost"), ("growth.png", "growth with the work")):
        assert f"![{alt}]({name})" in text
        assert (DOC.parent / name).read_bytes()[:4] == b"\x89PNG"


def test_readme_headline_is_the_bench_json_s():
    import json

    from tangent_unit.bench.report import claim_summary, headline_table

    result = json.loads((DOC.parent / "bench.json").read_text(encoding="utf-8"))
    readme = (DOC.parents[1] / "README.md").read_text(encoding="utf-8")
    assert "\n".join(headline_table(result)) in readme, (
        "the README's headline table is stale: paste bench.report.headline_table of "
        "docs/bench.json")
    assert claim_summary(result) in readme, "the README's claim paragraph is stale"
    # The JSON and the doc come from one run.
    text = DOC.read_text(encoding="utf-8")
    assert f"{result['vectors']['random']:,} random unit vector pairs" in text


def test_cheap_is_ten_times_under_paper_near_the_pole():
    """The README's words on `cheap` (issue 9's bar: at least 10x under paper's worst error
    over |Ny| <= 0.999 with the same 1024 words and at most one more multiplier)."""
    import json

    from tangent_unit.models.config import preset

    result = json.loads((DOC.parent / "bench.json").read_text(encoding="utf-8"))
    error = {e["preset"]: e["error"] for e in result["configs"]}
    assert error["cheap"]["0.999"]["worst"] * 10 <= error["paper"]["0.999"]["worst"]
    assert error["cheap"]["0.5"]["worst"] > error["paper"]["0.5"]["worst"]
    cheap, paper = preset("cheap"), preset("paper")
    assert cheap.rom_entries == paper.rom_entries and cheap.multipliers <= paper.multipliers + 1


def test_floor_is_within_one_ulp_of_the_floor():
    """Issue 9's bar for `floor`, on the full run of docs/bench.json: its worst error within
    one output ulp of the renormalized floor of its inputs in every band up to 0.999, with at
    most 1024 ROM words and 8 multipliers that fit the UP5K's DSP blocks."""
    import json

    from tangent_unit.models.config import preset

    result = json.loads((DOC.parent / "bench.json").read_text(encoding="utf-8"))
    config = preset("floor")
    floor = result["floor"][str(config.in_format)]["floor"]
    error = {e["preset"]: e["error"] for e in result["configs"] if "preset" in e}["floor"]
    for band in ("0.5", "0.9", "0.99", "0.999"):
        assert error[band]["worst"] <= floor[band]["worst"] + config.out_format.ulp, band
    assert config.rom_entries <= 1024 and config.multipliers <= 8


def test_bench_says_what_the_unit_saves_on_a_real_asset():
    from tangent_unit.bench.report import real_asset_section
    assert "\n".join(real_asset_section()) in DOC.read_text(encoding="utf-8")
