"""docs/board.md against the code: its rows, its tool versions, and its ``paper-closed``
iCEBreaker row against the session's fresh build (see docs/generators/board.py)."""

from pathlib import Path
import re

import pytest

from tangent_unit.fpga.bitstream import board_tool_versions
from tangent_unit.fpga.boards import BOARDS
from tangent_unit.models.config import preset
from tangent_unit.fpga import board_config
from docs.generators.board import BOARD_HEADER, BOARD_ROWS, row_cells
from tests.fpga.runs import requires_tools

DOC = Path(__file__).resolve().parents[2] / "docs" / "board.md"
STALE = "docs/board.md is stale: run `python docs/regenerate.py`"


def _rows():
    text = DOC.read_text(encoding="utf-8")
    header = "| " + " | ".join(BOARD_HEADER) + " |"
    assert header in text, STALE
    table = text.split(header, 1)[1].split("\n\n", 1)[0].strip().splitlines()[1:]
    return [[c.strip() for c in line.strip("|").split("|")] for line in table]


def test_every_row():
    rows = _rows()
    want = [(board_config(preset(name), timing=timing).name, board) for name, timing, board, _
            in BOARD_ROWS]
    assert [tuple(cells[:2]) for cells in rows] == want, STALE
    for cells, (_, _, _, dsp) in zip(rows, BOARD_ROWS):
        assert len(cells) == len(BOARD_HEADER)
        fmax = cells[BOARD_HEADER.index("Fmax MHz")]
        if not fmax.startswith("does not fit: "):
            assert float(fmax) >= float(cells[BOARD_HEADER.index("clock MHz")])
        assert ("-dsp" in cells[2] or "synth_ecp5" == cells[2]) == dsp, STALE


def test_tool_versions_are_the_installed_ones():
    text = DOC.read_text(encoding="utf-8")
    # The boards the doc has rows of (tangnano9k's build is tested, not yet in the doc).
    for spec in (BOARDS[board] for board in dict.fromkeys(r[2] for r in BOARD_ROWS)):
        for name, version in board_tool_versions(spec).items():
            assert re.search(rf"[;:] {re.escape(name)} {re.escape(version)}[;.]", text), \
                (name, version, STALE)


def test_the_dsp_sentence_is_there():
    text = DOC.read_text(encoding="utf-8")
    assert re.search(r"by default takes \d+ SB_MAC16 and \d+ of 5280 logic cells", text), STALE


@pytest.mark.slow
@requires_tools
def test_paper_closed_icebreaker_row_matches_a_fresh_build(board_run):
    fresh = row_cells(board_run[0])
    doc = next(cells for cells in _rows() if cells[:3] == fresh[:3])
    assert doc == fresh, STALE
