"""docs/fpga.md against the code: its shape, its tool versions, and its seed-1 ``paper`` rows
against the session's fresh runs (see docs/generators/fpga.py for why not the whole table)."""

from pathlib import Path
import re

import pytest

from tangent_unit.fpga import tool_versions
from tangent_unit.fpga.measured import MEASURED_TARGETS
from tangent_unit.fpga.targets import TARGETS
from tangent_unit.models.config import CLOSED_SUFFIX, preset, preset_names
from docs.generators.fpga import HEADER, RANGE_COLUMN, doc_configs, row_cells
from tests.fpga.runs import requires_tools

DOC = Path(__file__).resolve().parents[2] / "docs" / "fpga.md"
STALE = "docs/fpga.md is stale: run `python docs/regenerate.py`"


def _rows():
    text = DOC.read_text(encoding="utf-8")
    header = "| " + " | ".join(HEADER) + " |"
    assert header in text, STALE
    table = text.split(header, 1)[1].split("\n\n", 1)[0].strip().splitlines()[1:]
    return {tuple(cells[:2]): cells for cells in
            ([c.strip() for c in line.strip("|").split("|")] for line in table)}


def test_every_preset_and_its_timing_closed_form_on_every_target():
    rows = _rows()
    assert set(rows) == {(c.name, t) for c in doc_configs() for t in MEASURED_TARGETS}, STALE
    for cells in rows.values():
        assert len(cells) == len(HEADER)
        fmax = cells[HEADER.index("Fmax MHz")]
        if not fmax.startswith("does not fit: "):
            low, high = map(float, cells[RANGE_COLUMN].split("-"))
            assert low <= float(fmax) <= high


def test_tool_versions_are_the_installed_ones():
    text = DOC.read_text(encoding="utf-8")
    for spec in (TARGETS[t] for t in MEASURED_TARGETS):
        for name, version in tool_versions(spec).items():
            assert re.search(rf"[;:] {re.escape(name)} {re.escape(version)}[;.]", text), \
                (name, version, STALE)


@pytest.mark.slow
@requires_tools
@pytest.mark.parametrize("target", MEASURED_TARGETS)
def test_paper_rows_match_a_fresh_run(paper_runs, target):
    fresh = row_cells([paper_runs[target][0]])
    doc = _rows()[("paper", target)]
    for column, (want, got) in enumerate(zip(fresh, doc)):
        if column != RANGE_COLUMN:
            assert got == want, (HEADER[column], STALE)


#: The timing-closed forms that do not fit the UP5K, and why (README, docs/design.md).
UP5K_MISFITS = {"floor-asset-closed": "6650 flip-flops of 5280 in register chains; with its "
                                      "delays in memory 7127 logic cells of 5280"}


@pytest.mark.parametrize("name", [n for n in preset_names() if n.endswith(CLOSED_SUFFIX)])
def test_every_timing_closed_form_fits_the_up5k_with_its_dsp_blocks_registered(name):
    """Issue 21's bar, read from the shipped place-and-route result of this very Verilog
    (the key holds its digest: a change to the RTL that the results do not follow fails here
    as stale): every preset's timing-closed form fits the UP5K but those UP5K_MISFITS names,
    and every SB_MAC16 of it uses its own input and output registers."""
    from tangent_unit.fpga.cache import load_shipped
    from tangent_unit.fpga.flow import result_key
    config = preset(name)
    result = load_shipped(result_key(config, "ice40-up5k", 1))
    assert result is not None, STALE
    assert result["fits"] == (name not in UP5K_MISFITS), result["overflow"]
    if result["fits"]:
        registered, total = result["dsp_registered_count"]
        assert registered == total == result["dsp"]
