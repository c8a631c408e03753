from pathlib import Path

import pytest

from docs.generators.scenes import TIME_HEADING, render_doc

DOC = Path(__file__).resolve().parents[2] / "docs" / "scenes.md"
STALE = "docs/scenes.md is stale: run `python -m docs.generators.scenes > docs/scenes.md`"

# Every test reads docs/scenes.md's measurements (doc_rows: about 50 s on 2 cores).
pytestmark = pytest.mark.slow


def test_doc_is_current(doc_rows, asset_rows):
    made = render_doc(doc_rows, asset_rows)
    text = DOC.read_text(encoding="utf-8")
    assert text.split(TIME_HEADING)[0] == made.split(TIME_HEADING)[0], STALE
    # The seconds vary from run to run; the table's rows and columns do not.
    shape = [line.count("|") for line in made.split(TIME_HEADING)[1].splitlines()]
    assert [line.count("|") for line in text.split(TIME_HEADING)[1].splitlines()] == shape, \
        STALE


def test_every_frame_is_measured(doc_rows):
    for row in doc_rows:
        assert set(row["seconds"]) >= {"convert", "streams", "paper", "accurate", "nxz"}
        assert all(s > 0 for s in row["seconds"].values())
