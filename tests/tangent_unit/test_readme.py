from pathlib import Path
import re
import shlex

from tangent_unit.cli import build_parser, command_table

README = Path(__file__).resolve().parents[2] / "README.md"


def test_command_table_is_current():
    text = README.read_text(encoding="utf-8")
    assert command_table() in text, "README's command table is stale: paste command_table()"


def test_setup_commands_parse():
    """The main job of the README's set-up line is a valid command of this version."""
    text = README.read_text(encoding="utf-8")
    line = next(l for l in text.splitlines() if "pip install -e" in l)
    job = shlex.split(line.split("&&")[-1])
    assert job[0] == "tangent-unit"
    build_parser().parse_args(job[1:])
    assert re.search(r"^    python3 -m pytest$", text, re.M)
