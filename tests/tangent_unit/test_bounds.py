"""Every numeric argument check at its exact edges: the last value a command takes and the
first it refuses, with the refusal's one line (issue 20: a bound off by one got through the
tests, which tried only values far from it). A value taken must reach the work: the row names
the first function a command calls once its arguments are checked, patched to stop there."""

import pytest

from tangent_unit.cli import main


class _Reached(Exception):
    """The command's arguments were taken: it went on to its work."""


def _stop(*args, **kwargs):
    raise _Reached


#: (command and arguments, the function reached once they are taken, or None where they are
#: refused, the refusal's line).
SIM_MAX, BUDGET_MAX = 1_000_000, 20_000_000
ROWS = [
    (["simulate", "--vectors", "1"], "simulate.config_from_args", None),
    (["simulate", "--vectors", "0"], None, "--vectors must be at least 1, not 0"),
    (["simulate", "--vectors", str(SIM_MAX)], "simulate.config_from_args", None),
    (["simulate", "--vectors", str(SIM_MAX + 1)], None,
     f"--vectors must be at most {SIM_MAX} (the simulation keeps about 1 KB per vector and "
     f"runs about 2000 vectors a second), not {SIM_MAX + 1}"),
    (["simulate", "--stall", "0"], "simulate.config_from_args", None),
    (["simulate", "--stall", "0.999"], "simulate.config_from_args", None),
    (["simulate", "--stall", "1"], None, "--stall must be a probability in [0, 1), not 1.0"),
    (["simulate", "--stall", "-0.001"], None,
     "--stall must be a probability in [0, 1), not -0.001"),
    (["simulate", "--seed", "0"], "simulate.config_from_args", None),
    (["simulate", "--seed", "-1"], None,
     "argument --seed: must be a non-negative integer, not '-1'"),
    (["budget", "--random", "0"], "budget.config_from_args", None),
    (["budget", "--random", "-1"], None, "--random must be a non-negative integer, not -1"),
    (["budget", "--random", str(BUDGET_MAX)], "budget.config_from_args", None),
    (["budget", "--random", str(BUDGET_MAX + 1)], None,
     f"--random must be at most {BUDGET_MAX} (the measurement keeps about 150 bytes per "
     f"vector), not {BUDGET_MAX + 1}"),
    (["budget", "--bands", "0,0.999"], "budget.budget_table", None),
    (["budget", "--bands", "0.5,1"], None, "--bands must each be in [0, 1), not 1.0"),
    (["budget", "--bands", "-0.001"], None, "--bands must each be in [0, 1), not -0.001"),
    (["mutate", "--timeout", "1", "--only", "fixed-max-code"], "mutate.run_mutants", None),
    (["mutate", "--timeout", "0"], None, "--timeout must be at least 1 second, not 0"),
]


@pytest.mark.parametrize("argv, reached, line", ROWS, ids=[" ".join(r[0]) for r in ROWS])
def test_an_argument_at_its_edge(argv, reached, line, monkeypatch, capsys):
    if reached is None:
        with pytest.raises(SystemExit) as stop:
            main(argv)
        assert stop.value.code == 2
        assert capsys.readouterr().err.strip().splitlines()[-1] == \
            f"tangent-unit {argv[0]}: error: {line}"
    else:
        module, name = reached.split(".")
        monkeypatch.setattr(f"tangent_unit.commands.{module}.{name}", _stop)
        with pytest.raises(_Reached):
            main(argv)
