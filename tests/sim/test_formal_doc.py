"""The table of formal proofs in docs/verification.md is the one `python -m docs.generators.formal`
writes for the code as it is: every preset in both forms, every task, the code's k."""

from pathlib import Path

import pytest

from tangent_unit.sim import formal
from docs.generators.formal import END, expected_keys, main, render, table_keys

DOC = Path(__file__).resolve().parents[2] / "docs" / "verification.md"
STALE = ("docs/verification.md's formal table is stale: run `python -m docs.generators.formal "
         "--write`")


def test_the_doc_table_covers_every_proof_of_the_code():
    assert table_keys(DOC.read_text(encoding="utf-8")) == expected_keys(), STALE


def _result(props, passed=True):
    return formal.FormalResult(mode="prove", properties=tuple(props),
                               depth=formal.INDUCTION_DEPTH, passed=passed,
                               status="PASS" if passed else "UNKNOWN", seconds=1.25, log="",
                               induction_steps=2 if passed else None)


def test_the_table_says_what_passed():
    rows = [("paper", "drawn", _result(p)) for p in formal.TASKS]
    rows.append(("nxz", "closed", _result(formal.TASKS[0], passed=False)))
    text = render(rows, "a machine")
    assert "| paper | drawn | PASS, 1.2 s (2-inductive) |" in text
    assert "| nxz | closed | UNKNOWN, 1.2 s | not run | not run |" in text
    assert text.endswith(END + "\n")
    assert table_keys(text) == {("paper", "drawn", ", ".join(p), formal.INDUCTION_DEPTH)
                                for p in formal.TASKS}


def test_write_needs_every_preset(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--write", "--config", "paper"])
    assert stop.value.code == 2
    assert capsys.readouterr().err.splitlines()[-1] == \
        "python -m docs.generators.formal: error: --write needs every preset: leave out --config"
