"""Jobs for the engine's tests: module-level, so that a worker process or a Dask worker can
import them."""

import os
import signal
import time

__all__ = ["square", "fails_on", "dies_once", "always_dies", "slow_pid", "environment",
           "slow_synth", "Counted", "scaled_pid"]


def square(x, *, delay=0.0):
    time.sleep(delay)
    return x * x


def fails_on(x, bad):
    if x == bad:
        raise ValueError(f"job {x} is the bad one")
    return x * x


def dies_once(x, marker):
    """Kills its own worker the first time it runs (``marker`` does not exist yet)."""
    if x == 3 and not os.path.exists(marker):
        open(marker, "w").close()
        os.kill(os.getpid(), signal.SIGKILL)
    return x * x


def always_dies(x):
    if x == 1:
        os.kill(os.getpid(), signal.SIGKILL)
    return x


def slow_pid(x, delay):
    """Its square and the worker's process id, after ``delay`` seconds."""
    time.sleep(delay)
    return x * x, os.getpid()


def environment(name):
    return os.environ.get(name)


def slow_synth(config, target, seed, delay):
    """:func:`fpga.synthesize` of a shipped run, after ``delay`` seconds (so that a worker
    can be killed while it holds one)."""
    from tangent_unit.fpga import synthesize
    time.sleep(delay)
    return synthesize(config, target, seed=seed)


class Counted:
    """A sweep's shared object that writes a line to ``path`` each time a copy of it is made
    (unpickled in a worker)."""

    def __init__(self, path, value):
        self.path, self.value = path, value

    def __reduce__(self):
        return _copied, (self.path, self.value)


def _copied(path, value):
    with open(path, "a", encoding="utf-8") as file:
        file.write(f"{os.getpid()}\n")
    return Counted(path, value)


def scaled_pid(shared, x):
    """``x`` times the shared object's value, and the worker's process id."""
    return shared.value * x, os.getpid()
