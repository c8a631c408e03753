from dataclasses import fields
from pathlib import Path

from tangent_unit.models.config import Config
from tangent_unit.commands.config import FIELD_HELP, render_markdown

DOC = Path(__file__).resolve().parents[2] / "docs" / "config.md"


def test_every_field_is_described():
    assert set(FIELD_HELP) == {f.name for f in fields(Config)}


def test_doc_matches_code():
    assert DOC.read_text(encoding="utf-8") == render_markdown(), \
        "docs/config.md is stale: run `tangent-unit config --markdown > docs/config.md`"


def test_markdown_with_a_config_is_a_usage_error(capsys):
    from tests.tangent_unit._cli import usage_error
    assert usage_error(["config", "--markdown", "--config", "accurate"], capsys) == (
        "tangent-unit config: error: argument --markdown: not allowed with argument --config")
