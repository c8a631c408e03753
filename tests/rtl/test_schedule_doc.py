from pathlib import Path

from docs.generators.schedule import render_schedule_doc

DOC = Path(__file__).resolve().parents[2] / "docs" / "schedule.md"


def test_doc_matches_code():
    assert DOC.read_text(encoding="utf-8") == render_schedule_doc(), (
        "docs/schedule.md is stale: run `python -m docs.generators.schedule > docs/schedule.md`")


def test_doc_states_ii_and_latency():
    text = render_schedule_doc()
    assert "## `figure2` (preset `paper`)" in text
    assert "- initiation interval: **4 cycles**" in text
    assert "- initiation interval: **2 cycles**" in text
    assert "- initiation interval: **1 cycle**" in text
    # The renormalizing datapath's own graph and table reads, under the modulo scheduler.
    assert "## `ii2` (preset `floor`)" in text and "## `ii2` (preset `floor`, timing-closed)" in text
    assert "| read C0, read D |" in text
