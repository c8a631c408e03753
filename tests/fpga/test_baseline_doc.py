"""docs/baseline.md's FPGA rows against the code: every baseline configuration on every
target, and the seed-1 ``classic`` row on the ECP5 against a fresh run (a change to the
baseline's datapath changes it)."""

from pathlib import Path

import pytest

from tangent_unit.fpga import synthesize
from tangent_unit.fpga.measured import MEASURED_TARGETS
from tangent_unit.models.families.classic.config import classic_preset
from docs.generators.baseline import BASELINE_DOC_CONFIGS, render_baseline_synth
from docs.generators.fpga import HEADER, RANGE_COLUMN, row_cells
from tests.fpga.runs import requires_tools

DOC = Path(__file__).resolve().parents[2] / "docs" / "baseline.md"
STALE = "docs/baseline.md is stale: run `python docs/regenerate.py`"


def _rows():
    text = DOC.read_text(encoding="utf-8")
    block = text.split("<!-- baseline synth -->\n", 1)[1].split("<!-- end baseline synth -->")[0]
    lines = [line for line in block.splitlines() if line.startswith("| ")][1:]
    return {tuple(cells[:2]): cells for cells in
            ([c.strip() for c in line.strip("|").split("|")] for line in lines)}


def test_every_baseline_configuration_on_every_target():
    rows = _rows()
    assert set(rows) == {(c, t) for c in BASELINE_DOC_CONFIGS for t in MEASURED_TARGETS}, STALE
    assert all(len(cells) == len(HEADER) - 1 for cells in rows.values())


@pytest.mark.slow
@requires_tools
def test_classic_row_matches_a_fresh_run(synth_cache):
    result = synthesize(classic_preset("classic"), "ecp5-25k", seed=1, cache_dir=synth_cache)
    fresh = row_cells([result])
    del fresh[RANGE_COLUMN]
    assert _rows()[("classic", "ecp5-25k")] == fresh, STALE
    # The renderer writes the same cells.
    assert "| " + " | ".join(fresh) + " |" in render_baseline_synth(
        {("classic", "ecp5-25k"): result})
