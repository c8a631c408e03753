"""The ``tangent-unit`` command line: one module per subcommand in :mod:`tangent_unit.commands`.

Each command module has ``HELP`` (one line), ``add_arguments(parser)`` and ``run(args)``;
``run`` returns the exit status.

Exit status, the same rule in every command:

- 0: done.
- 1: bad input or a failed run. The command line is well formed, but a file it names cannot
  be read or does not hold what it must (an input array, a configuration file), an output
  cannot be written, a step refuses the configuration (the RTL's schedule, the error
  budget), or the run's own check fails (``simulate``'s mismatches). One line on stderr,
  ``tangent-unit COMMAND: error: ...``.
- 2: a usage error: the command line itself is wrong (an unknown option, a value out of its
  range, options that exclude each other, an unknown preset name, a file name with the wrong
  extension). argparse's ``error()``: the usage, then one line.
- 130: interrupted by Ctrl-C (SIGINT); 143: terminated by SIGTERM, which is turned into the
  :class:`Terminated` exception so that cleanups run. One line, ``tangent-unit COMMAND:
  interrupted`` (or ``terminated``), and no temporary file left.

What is caught and reported as the user's mistake (exit 1), exactly:

- :class:`CommandError`, raised by a command;
- :class:`models.errors.UserError` (a ValueError), raised by the project's own checks of what
  the user gave: a configuration file (``Config.from_dict``), an output folder. Where a model
  raises a plain ValueError for the user's input, the command converts it at the call site,
  around that one call: ``resolve_config`` (a configuration), ``model`` (``encode_inputs``),
  ``budget`` (``NoBound``);
- :class:`models.errors.ToolError`, an external tool (Yosys, nextpnr) missing or failed;
- :class:`OSError`, from reading and writing the files a command names
  (:class:`models.files.WriteError` among them); a BrokenPipeError on stdout ends quietly.

Anything else, a plain ValueError from the models included, raises through with its
traceback: it is a bug, not the user's mistake.
"""

import argparse
import importlib
import importlib.metadata
import os
import signal
import sys
import threading

from tangent_unit.models.errors import ToolError, UserError

__all__ = ["main", "COMMANDS", "CommandError", "Terminated", "command_table", "version"]

#: Subcommands in the order ``--help`` lists them; each is ``tangent_unit.commands.<name>``.
COMMANDS = ("config", "model", "model-bench", "rom", "budget", "stress", "verilog", "simulate",
            "synth", "board", "bench", "scene", "fit", "baseline", "mutate", "demo")


class CommandError(Exception):
    """A failure the user can fix; printed as one line on stderr, exit status 1."""


class Terminated(BaseException):
    """SIGTERM arrived. Raised by the command line's handler so that the run unwinds as it does
    on Ctrl-C: every ``finally`` runs and no temporary file is left."""


#: Exit status after Ctrl-C (SIGINT) and SIGTERM: 128 + the signal number, as shells report.
EXIT_INTERRUPTED = 128 + signal.SIGINT
EXIT_TERMINATED = 128 + signal.SIGTERM


def _terminate(signum, frame):
    raise Terminated


def _module(name):
    return importlib.import_module(f"tangent_unit.commands.{name.replace('-', '_')}")


def command_table():
    """The README's table of subcommands, from COMMANDS and each module's HELP."""
    rows = ["| command | what it does |", "|---|---|"]
    rows += [f"| `{name}` | {_module(name).HELP.replace('|', chr(92) + '|')} |"
             for name in COMMANDS]
    return "\n".join(rows) + "\n"


def version():
    """The installed package's version (pyproject.toml's)."""
    try:
        return importlib.metadata.version("tangent-unit")
    except importlib.metadata.PackageNotFoundError:
        return "unknown (not installed: pip install -e .)"


def build_parser():
    parser = argparse.ArgumentParser(
        prog="tangent-unit",
        description="Tangent-space transform unit: models, ROM, error budget, RTL.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        module = _module(name)
        command = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(command)
        command.set_defaults(_run=module.run, _parser=command)
    return parser


def main(argv=None):
    """Run ``tangent-unit ARGV``; return the exit status (argparse exits 2 itself)."""
    # SIGTERM unwinds like Ctrl-C while a command runs (only the main thread may set it).
    in_main_thread = threading.current_thread() is threading.main_thread()
    if in_main_thread:
        previous = signal.signal(signal.SIGTERM, _terminate)
    prog = "tangent-unit"
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        prog = f"tangent-unit {args.command}"
        return _run(args, prog)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Terminated:
        print(f"{prog}: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    finally:
        if in_main_thread:
            signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)


def _run(args, prog):
    try:
        return args._run(args)
    except BrokenPipeError:
        # The reader went away (``| head``): stop quietly, as other command-line tools do.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except (CommandError, UserError, ToolError, OSError) as error:
        print(f"{prog}: error: {_message(error)}", file=sys.stderr)
        return 1


def _message(error):
    """One line for ``error``: an OSError without a message of its own names its file."""
    if (isinstance(error, OSError) and type(error).__str__ is OSError.__str__
            and error.strerror):
        return (f"cannot access {error.filename!r}: {error.strerror}" if error.filename
                else error.strerror)
    return str(error)


if __name__ == "__main__":
    sys.exit(main())
