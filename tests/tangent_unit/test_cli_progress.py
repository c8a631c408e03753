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


MUTATE = ["mutate", "--only", "fixed-max-code", "--only", "yn-sign", "--jobs", "1"]


@pytest.fixture
def fake_mutants(monkeypatch):
    """``run_mutants`` that tells of the unmutated tree and two mutants, as the real one does
    after each run, and gives back the table's report of those two."""
    from tangent_unit.commands import mutate
    from tangent_unit.sim.mutation_runner import Outcome

    report = json.loads((Path(__file__).resolve().parents[2] / "docs" / "mutants.json")
                        .read_text(encoding="utf-8"))

    def run_mutants(mutants, *, progress, **options):
        progress(None, Outcome("passed", "", 3.0))
        for m in mutants:
            progress(m, Outcome("killed", f"tests/x.py::test_{m.id}", 2.0))
        ids = {m.id for m in mutants}
        return {**report, "mutants": [r for r in report["mutants"] if r["id"] in ids]}

    monkeypatch.setattr(mutate, "run_mutants", run_mutants)


LINES = ["(unmutated tree): passed (3 s)",
         "fixed-max-code: killed by tests/x.py::test_fixed-max-code (2 s)",
         "yn-sign: killed by tests/x.py::test_yn-sign (2 s)"]


def test_mutate_shows_one_bar_of_its_runs_and_keeps_each_line(fake_mutants, monkeypatch,
                                                              capsys):
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main(MUTATE) == 0
    shown = terminal.getvalue()
    assert "mutate, 2 mutants:   0%|" in shown and "| 0/3 [" in shown
    assert "| 2/3 [" in shown
    for line in LINES:
        assert line + "\n" in shown
    assert "| mutant |" in capsys.readouterr().out


def test_mutate_with_quiet_gives_the_lines_alone(fake_mutants, monkeypatch):
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main([*MUTATE, "--quiet"]) == 0
    assert terminal.getvalue() == "".join(line + "\n" for line in LINES)


def test_mutate_into_a_log_gives_the_lines_alone(fake_mutants, capsys):
    assert main(MUTATE) == 0
    assert capsys.readouterr().err == "".join(line + "\n" for line in LINES)
