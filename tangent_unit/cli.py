"""The ``tangent-unit`` command line: one module per subcommand in :mod:`tangent_unit.commands`.

Each command module has ``HELP`` (one line), ``add_arguments(parser)`` and ``run(args)``;
``run`` returns the exit status. A run that fails for a reason the user can fix raises
:class:`CommandError` (or :class:`ValueError` from the models) and is reported in one line.
"""

import argparse
import importlib
import os
import sys

__all__ = ["main", "COMMANDS", "CommandError", "command_table"]

#: Subcommands in the order ``--help`` lists them; each is ``tangent_unit.commands.<name>``.
COMMANDS = ("config", "model", "model-bench", "rom", "budget", "stress", "verilog", "simulate",
            "synth")


class CommandError(Exception):
    """A failure the user can fix; printed as one line on stderr, exit status 1."""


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
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args._run(args)
    except BrokenPipeError:
        # The reader went away (``| head``): stop quietly, as other command-line tools do.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except (CommandError, ValueError, OSError) as error:
        print(f"tangent-unit {args.command}: error: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
