"""Progress bars on stderr (tqdm) for the steps that take more than a few seconds.

A bar is shown only where stderr is a terminal and ``--quiet`` is not given, so pipes, files
and logs get the output alone. It is cleared when the step ends (``leave=False``).
"""

import contextlib
import sys
import threading

from tqdm import tqdm

__all__ = ["add_quiet_argument", "progress", "busy"]

#: How often a bar for one long call (one that reports no steps) redraws its clock, seconds.
TICK_S = 0.5

# No monitor thread: the bars here are redrawn by their own updates or by busy()'s ticker.
tqdm.monitor_interval = 0


class _Bar(tqdm):
    """A tqdm bar that Ctrl-C may interrupt while it is being made: tqdm's ``__del__`` reads
    attributes its ``__init__`` sets only part way through, so a bar interrupted before them
    printed "Exception ignored in: tqdm.__del__" and a traceback after the command's one
    "interrupted" line. Such a half-made bar has nothing to close."""

    def __del__(self):
        if "disable" in vars(self):
            super().__del__()


def add_quiet_argument(parser):
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress bar on stderr (one is shown only where stderr is a "
                             "terminal)")


def _hidden(args):
    return args.quiet or not sys.stderr.isatty()


def progress(args, *, total, desc, unit="run"):
    """A bar of ``total`` steps; call ``update(1)`` after each and close it (or use it in a
    ``with`` block)."""
    return _Bar(total=total, desc=desc, unit=unit, disable=_hidden(args), leave=False,
                file=sys.stderr, dynamic_ncols=True)


@contextlib.contextmanager
def busy(args, desc):
    """A line for one long call that reports no steps of its own (the simulation, the
    budget's measurement): ``desc`` and the time elapsed, redrawn every :data:`TICK_S`."""
    bar = _Bar(total=None, desc=desc, bar_format="{desc}: {elapsed} elapsed",
               disable=_hidden(args), leave=False, file=sys.stderr)
    stop = threading.Event()
    ticker = None
    if not bar.disable:
        def tick():
            while not stop.wait(TICK_S):
                bar.refresh()

        ticker = threading.Thread(target=tick, name="progress", daemon=True)
        ticker.start()
    try:
        yield bar
    finally:
        stop.set()
        if ticker is not None:
            ticker.join()
        bar.close()
