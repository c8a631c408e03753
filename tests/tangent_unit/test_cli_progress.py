"""Progress bars on stderr where it is a terminal (never with --quiet), and --version."""

import importlib.metadata
import io
import json
import os
from pathlib import Path
import sys
import tomllib

import pytest

from tangent_unit.cli import main


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_version_is_the_package_version(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    pyproject = tomllib.loads((Path(__file__).resolve().parents[2] / "pyproject.toml")
                              .read_text(encoding="utf-8"))
    version = pyproject["project"]["version"]
    assert importlib.metadata.version("tangent-unit") == version
    assert capsys.readouterr().out == f"tangent-unit {version}\n"


BENCH = ["model-bench", "--vectors", "2000", "--repeat", "1", "--configs", "paper", "--json"]
RUNS = [
    # paper: the compiled loop on 1 core and on every core, the NumPy evaluator; float32;
    # the memory bound on 1 core and on every core (one each on a machine of one core).
    (BENCH, f"| 0/{6 if (os.cpu_count() or 1) > 1 else 4} ["),
    (["simulate", "--vectors", "5", "--json"], "simulating 5 vectors"),
    (["budget", "--random", "1000", "--json"], "measuring the error budget"),
]


@pytest.mark.parametrize("argv, shown", RUNS)
def test_a_bar_on_a_terminal(argv, shown, monkeypatch, capsys):
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main(argv) == 0
    assert shown in terminal.getvalue()
    json.loads(capsys.readouterr().out)     # stdout holds the JSON alone


@pytest.mark.parametrize("argv, shown", RUNS)
def test_no_bar_with_quiet(argv, shown, monkeypatch, capsys):
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main([*argv, "--quiet"]) == 0
    assert terminal.getvalue() == ""


def test_no_bar_where_stderr_is_not_a_terminal(capsys):
    assert main(BENCH) == 0
    assert capsys.readouterr().err == ""
