"""Ctrl-C and SIGTERM: one line, exit 130 or 143, no temporary file left; counts too large
for memory are usage errors before any work."""

import re
import signal
import subprocess
import sys
import time

import pytest

from tangent_unit.cli import COMMANDS, main, _module
from tests.tangent_unit._cli import usage_error

# The child restores Python's own SIGINT handler: a shell that starts the tests in the
# background has the child inherit SIGINT ignored, and Ctrl-C would not reach it.
CHILD = ("import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
         "from tangent_unit.cli import main; sys.exit(main(sys.argv[1:]))")


@pytest.mark.parametrize("name", COMMANDS)
def test_ctrl_c_in_any_command_is_one_line_and_130(name, monkeypatch, capsys):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(_module(name), "run", interrupted)
    argv = {"model": ["model", "in.npy", "out.npz"], "verilog": ["verilog", "-o", "d"],
            "synth": ["synth", "--target", "ecp5-25k"],
            "scene": ["scene", "--scene", "sphere", "-o", "d"], "fit": ["fit", "--scene", "floor"],
            "board": ["board", "--board", "icebreaker", "-o", "d"]}
    assert main(argv.get(name, [name])) == 130
    captured = capsys.readouterr()
    assert captured.err == f"tangent-unit {name}: interrupted\n" and captured.out == ""


@pytest.fixture
def amaranth_warns_again():
    """Amaranth's "created but never used" warnings on again after the test (main silences
    them for the rest of an interrupted process)."""
    from amaranth._unused import MustUse
    yield
    MustUse._MustUse__silence = False


def test_an_interrupted_elaboration_leaves_no_unused_design_warning(monkeypatch, capsys,
                                                                   amaranth_warns_again):
    """Ctrl-C in the middle of an elaboration: the module made and never used, collected
    after main's one line, printed Amaranth's "created but never used" warning (seen once
    in the default run, under ``simulate``)."""
    import gc
    import warnings
    from amaranth.hdl import Fragment, Module

    Fragment.get(Module(), None)        # an elaboration has begun: Amaranth's warning is on
    gc.collect()

    def interrupted(args):
        made = Module()                 # noqa: F841 (made, never used)
        raise KeyboardInterrupt

    monkeypatch.setattr(_module("simulate"), "run", interrupted)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert main(["simulate"]) == 130
        gc.collect()
    assert [str(w.message) for w in seen] == []
    assert capsys.readouterr().err == "tangent-unit simulate: interrupted\n"


def _start_and_signal(tmp_path, argv, signum):
    """Start ``tangent-unit ARGV`` in a child, wait until it has made its temporary VCD, send
    ``signum``, and return (exit status, stderr)."""
    child = subprocess.Popen([sys.executable, "-c", CHILD, *argv], cwd=tmp_path,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not list(tmp_path.glob(".tmp-*.vcd")):
            assert child.poll() is None, child.stderr.read()
            assert time.monotonic() < deadline, "the simulation never started its VCD"
            time.sleep(0.05)
        time.sleep(0.3)
        child.send_signal(signum)
        _, err = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    return child.returncode, err


@pytest.mark.sim
@pytest.mark.parametrize("signum, status, word", [(signal.SIGINT, 130, "interrupted"),
                                                  (signal.SIGTERM, 143, "terminated")])
def test_a_signal_during_simulate_vcd_leaves_no_temporary(signum, status, word, tmp_path):
    code, err = _start_and_signal(tmp_path, ["simulate", "--vectors", "100000", "--vcd",
                                             "w.vcd"], signum)
    assert (code, err) == (status, f"tangent-unit simulate: {word}\n")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv, message", [
    (["simulate", "--vectors", "100000000000"],
     "--vectors must be at most 1000000 (the simulation keeps about 1 KB per vector and runs "
     "about 2000 vectors a second), not 100000000000"),
    (["budget", "--random", "10000000000"],
     "--random must be at most 20000000 (the measurement keeps about 150 bytes per vector), "
     "not 10000000000"),
    (["model-bench", "--vectors", "10000000000"],
     "--vectors must be at most 10000000 (the benchmark keeps about 250 bytes per vector), "
     "not 10000000000"),
])
def test_counts_too_large_for_memory_are_usage_errors(argv, message, capsys):
    assert usage_error(argv, capsys) == f"tangent-unit {argv[0]}: error: {message}"


def _default_sigint():
    # A shell that starts the tests in the background has them ignore SIGINT: the child must
    # take Ctrl-C as a terminal's program does.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize("marker, delay", [
    ("tangent_unit.cli", 0.0),                  # the command line loaded, main() starting
    ("numpy", 0.0),                             # the command's module still importing
    ("tangent_unit.commands._progress", 0.0),   # the command's module's last import: parsing
    ("tangent_unit.commands._progress", 0.5),   # the simulation running
])
def test_ctrl_c_at_any_moment_is_one_line_and_130(marker, delay):
    """``python -m tangent_unit`` gets SIGINT when it has imported ``marker`` (its ``-X
    importtime`` line on stderr: the same moment on a quiet and a loaded machine), then
    ``delay`` seconds later: exit 130, one line, no traceback."""
    child = subprocess.Popen(
        [sys.executable, "-X", "importtime", "-m", "tangent_unit", "simulate", "--vectors",
         "100000", "--quiet"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
        preexec_fn=_default_sigint)
    lines = []
    try:
        for line in child.stderr:
            lines.append(line)
            if line.startswith("import time:") and line.split("|")[-1].strip() == marker:
                break
        else:
            pytest.fail(f"the child never imported {marker}:\n{''.join(lines)}")
        time.sleep(delay)
        child.send_signal(signal.SIGINT)
        _, rest = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    said = [line for line in "".join(lines).splitlines() + rest.splitlines()
            if not line.startswith("import time:")]
    assert child.returncode == 130, said
    assert len(said) == 1 and re.fullmatch(r"tangent-unit( simulate)?: interrupted", said[0]), said


def test_ctrl_c_while_a_bar_is_made_leaves_no_traceback(monkeypatch):
    """Ctrl-C that lands inside tqdm's ``__init__``, before it sets ``disable``, made the
    half-made bar's ``__del__`` print "Exception ignored in: tqdm.__del__" and a traceback
    after the one "interrupted" line (seen once in 60 SIGINTs at random moments of
    ``simulate`` on a loaded machine). Planted here: the interrupt at tqdm's first call."""
    import argparse
    import gc
    import tqdm.std
    from tangent_unit.commands._progress import busy, progress

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(tqdm.std, "DisableOnWriteError", interrupt)
    unraisable = []
    monkeypatch.setattr(sys, "unraisablehook", unraisable.append)
    args = argparse.Namespace(quiet=True)
    with pytest.raises(KeyboardInterrupt):
        progress(args, total=3, desc="x")
    with pytest.raises(KeyboardInterrupt):
        with busy(args, "y"):
            pass
    gc.collect()
    assert unraisable == []


def test_ctrl_c_that_the_interpreter_swallowed_is_still_130_and_one_line(monkeypatch, capsys):
    """Ctrl-C landing in a weakref callback (an import lock's: seen once in the default run,
    "Exception ignored in: <function _get_module_lock.<locals>.cb>", exit 0) is sent again
    and taken where the command runs: exit 130, one line, no traceback."""
    import gc
    import weakref
    from tangent_unit import cli

    class Thing:
        pass

    def run(args):
        # The callback raises as the handler would there; the interpreter swallows it.
        thing = Thing()
        ref = weakref.ref(thing, lambda ref: cli._on_interrupt(signal.SIGINT, None))
        del thing
        gc.collect()
        time.sleep(0.5)                 # the interrupt sent again lands here
        return 0 if ref() is None else 2
    sent = []
    monkeypatch.setattr(cli.os, "kill", lambda pid, sig: sent.append(sig))
    monkeypatch.setattr(cli, "_run", lambda args, prog: run(args))
    assert cli.main(["config", "--list"]) == 130
    assert sent == [signal.SIGINT]
    err = capsys.readouterr().err
    assert err == "tangent-unit config: interrupted\n"
