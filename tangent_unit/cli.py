"""The ``tangent-unit`` command line: one module per subcommand in :mod:`tangent_unit.commands`.

Each command module has ``HELP`` (one line), ``add_arguments(parser)`` and ``run(args)``;
``run`` returns the exit status. A run that fails for a reason the user can fix raises
:class:`CommandError` (or :class:`ValueError` from the models) and is reported in one line.
"""

import argparse
import importlib
import os
import signal
import sys
import threading

__all__ = ["main", "COMMANDS", "CommandError", "command_table"]

#: Subcommands in the order ``--help`` lists them; each is ``tangent_unit.commands.<name>``.
COMMANDS = ("config", "model", "model-bench", "rom", "budget", "stress", "verilog", "simulate")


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


def build_parser():
    parser = argparse.ArgumentParser(
        prog="tangent-unit",
        description="Tangent-space transform unit: models, ROM, error budget, RTL.")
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
    previous = None
    if threading.current_thread() is threading.main_thread():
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
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _run(args, prog):
    try:
        return args._run(args)
    except BrokenPipeError:
        # The reader went away (``| head``): stop quietly, as other command-line tools do.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except (CommandError, ValueError, OSError) as error:
        print(f"{prog}: error: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
