"""The shared check of a command-line usage error."""

import pytest

from tangent_unit.cli import main


def usage_error(argv, capsys):
    """Run ``tangent-unit ARGV``, check it exits 2 through the parser, and return the last
    line it wrote on stderr (the parser's one-line error)."""
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code == 2
    return capsys.readouterr().err.strip().splitlines()[-1]
