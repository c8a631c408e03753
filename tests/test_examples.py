"""The examples beside the README run, and their checks can fail."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _example(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.sim
def test_the_amaranth_example_runs_as_the_readme_says():
    done = subprocess.run([sys.executable, str(EXAMPLES / "amaranth_design.py")],
                          capture_output=True, text=True, check=False, timeout=300)
    assert (done.returncode, done.stdout, done.stderr) == (
        0, "paper-closed behind a 16-vector FIFO: 64 vectors, 0 differ from the bit-exact "
           "model\n", "")


@pytest.mark.sim
def test_the_amaranth_examples_check_sees_a_wrong_output(monkeypatch):
    """Its check is every output against the model: a model one code off in one vector is
    one difference."""
    example = _example("amaranth_design")
    real = example.transform_codes

    def off_by_one(a, n, config):
        result = real(a, n, config)
        result.codes[5, 1] += 1
        return result
    monkeypatch.setattr(example, "transform_codes", off_by_one)
    assert example.run("paper", count=16) == 1
