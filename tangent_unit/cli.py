"""The ``tangent-unit`` command line: one module per subcommand in :mod:`tangent_unit.commands`.

Each command module has ``add_arguments(parser)`` and ``run(args)``; ``run`` returns the exit
status. Its one line of help is in :data:`tangent_unit.commands.HELP`, so that the list of
commands, ``--help`` and ``--version`` import no command's module: a command's module, and the
work it imports (NumPy, Amaranth, the models), is imported only when that command is parsed.
This module is imported before ``main`` runs, and imports nothing heavy either.

Exit status, the same rule in every command:

- 0: done.
- 1: bad input or a failed run. The command line is well formed, but a file it names cannot
  be read or does not hold what it must (an input array, a configuration file), an output
  cannot be written, a step refuses the configuration (the RTL's schedule, the error
  budget), or the run's own check fails (``simulate``'s mismatches). One line on stderr,
  ``tangent-unit COMMAND: error: ...``.
- 2: a usage error: the command line itself is wrong (an unknown option, a value out of its
  range, options that exclude each other, a name that no registry holds: a preset, a scene, a
  target, a board, :class:`models.errors.UnknownName`, a file name with the wrong
  extension). argparse's ``error()``: the usage, then one line.
- 130: interrupted by Ctrl-C (SIGINT); 143: terminated by SIGTERM, which is turned into the
  :class:`Terminated` exception so that cleanups run. One line, ``tangent-unit COMMAND:
  interrupted`` (or ``terminated``), and no temporary file left.

Ctrl-C at any moment of the program (``tangent-unit`` or ``python -m tangent_unit``), from
this module's first line to the process's exit, ends with 130 and that one line, never a
traceback: while a command is parsed and run, the first Ctrl-C raises KeyboardInterrupt, so
that every ``finally`` runs; one while the command line loads, while it reports the
interruption (a second Ctrl-C) or after ``main`` has returned, exits at once
(:func:`_on_interrupt`).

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

# First of all, Ctrl-C: the handler is set before any other import (see _on_interrupt).
import os
import signal
import sys


class _Interrupts:
    """Where the program stands for Ctrl-C: ``armed`` while ``main`` parses and runs a command
    (the first Ctrl-C then raises KeyboardInterrupt), ``in_main`` while ``main`` runs at all;
    ``prog`` names the command in the one line, written once (``told``)."""
    armed = False
    in_main = False
    prog = "tangent-unit"
    told = False
    #: A KeyboardInterrupt raised and not yet taken by ``main`` (one raised inside a weakref
    #: callback or a ``__del__`` is swallowed by the interpreter: see :func:`_unraisable`).
    pending = False


def _on_interrupt(signum, frame):
    """SIGINT. While a command is parsed and run: KeyboardInterrupt, once, which ``main`` turns
    into its one line and 130 after every ``finally`` has run. Any other time (the command line
    loading, ``main`` reporting, a second Ctrl-C during the cleanups, the process exiting after
    ``main``): the one line, unless written, and exit 130 at once (SystemExit within ``main``,
    so that the cleanups still running go on; outside it, after flushing standard output,
    ``os._exit``, as nothing is left to clean up and the interpreter's own exit may run Python
    code where an exception would print a traceback)."""
    if _Interrupts.armed:
        _Interrupts.armed = False
        _Interrupts.pending = True
        raise KeyboardInterrupt
    if not _Interrupts.told:
        _Interrupts.told = True
        try:
            # Not print(): this may interrupt a write to sys.stderr.
            os.write(2, f"{_Interrupts.prog}: interrupted\n".encode())
        except OSError:
            pass
    if _Interrupts.in_main:
        raise SystemExit(EXIT_INTERRUPTED)
    try:
        sys.stdout.flush()
    except (OSError, ValueError):        # a closed or broken standard output
        pass
    os._exit(EXIT_INTERRUPTED)


def _unraisable(hook):
    """``sys.unraisablehook`` while a command runs: Ctrl-C's KeyboardInterrupt, raised where
    the interpreter cannot pass it on (a weakref callback, such as an import lock's, or a
    ``__del__``), printed "Exception ignored in ..." and a traceback, and the command ran to
    its end with exit status 0. Such an interrupt is sent again, at once, to be raised where
    the command's code runs; anything else goes to ``hook``."""
    def unraisable(info):
        if issubclass(info.exc_type, KeyboardInterrupt) and _Interrupts.pending:
            _Interrupts.armed = True
            # From another thread, a moment later: sent from here, it would be raised in
            # this hook, where it is swallowed again.
            timer = threading.Timer(RESEND_S, os.kill, (os.getpid(), signal.SIGINT))
            timer.daemon = True
            timer.start()
            return
        hook(info)
    return unraisable


def _is_the_program():
    """Whether this process is the command line itself (the ``tangent-unit`` script or
    ``python -m tangent_unit``), not a program or a test that imports this module."""
    spec = getattr(sys.modules.get("__main__"), "__spec__", None)
    if spec is not None:
        return spec.name == "tangent_unit.__main__"
    return os.path.basename(sys.argv[0]).removesuffix(".exe") == "tangent-unit"


#: Seconds after which a swallowed Ctrl-C is sent again (:func:`_unraisable`).
RESEND_S = 0.01

#: Exit status after Ctrl-C (SIGINT) and SIGTERM: 128 + the signal number, as shells report.
EXIT_INTERRUPTED = 128 + signal.SIGINT
EXIT_TERMINATED = 128 + signal.SIGTERM

# A shell that starts a program in the background has it ignore SIGINT: that stays so.
if _is_the_program() and signal.getsignal(signal.SIGINT) is signal.default_int_handler:
    signal.signal(signal.SIGINT, _on_interrupt)

import argparse                         # noqa: E402 (after the handler)
import importlib                        # noqa: E402
import threading                        # noqa: E402

from tangent_unit.commands import HELP  # noqa: E402

__all__ = ["main", "COMMANDS", "CommandError", "Terminated", "command_table", "version"]

#: Subcommands in the order ``--help`` lists them; each is ``tangent_unit.commands.<name>``.
COMMANDS = tuple(HELP)


class CommandError(Exception):
    """A failure the user can fix; printed as one line on stderr, exit status 1."""


class Terminated(BaseException):
    """SIGTERM arrived. Raised by the command line's handler so that the run unwinds as it does
    on Ctrl-C: every ``finally`` runs and no temporary file is left."""


def _terminate(signum, frame):
    raise Terminated


def _module(name):
    return importlib.import_module(f"tangent_unit.commands.{name.replace('-', '_')}")


def command_table():
    """The README's table of subcommands, from COMMANDS and each module's HELP."""
    rows = ["| command | what it does |", "|---|---|"]
    rows += [f"| `{name}` | {HELP[name].replace('|', chr(92) + '|')} |" for name in COMMANDS]
    return "\n".join(rows) + "\n"


def version():
    """The installed package's version (pyproject.toml's)."""
    import importlib.metadata
    try:
        return importlib.metadata.version("tangent-unit")
    except importlib.metadata.PackageNotFoundError:
        return "unknown (not installed: pip install -e .)"


class _VersionAction(argparse.Action):
    """``--version``, as argparse's own, with the version looked up only when asked for."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help="show program's version number and exit"):
        super().__init__(option_strings, dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        parser._print_message(f"{parser.prog} {version()}\n", sys.stdout)
        parser.exit()


class _CommandParser(argparse.ArgumentParser):
    """A command's parser, given the command's arguments when it is first used (to parse, or
    for its help), so that only the command that runs imports its module."""

    command = None      # the command's name, while its arguments are not declared yet

    def _declare(self):
        if self.command is not None:
            module, self.command = _module(self.command), None
            module.add_arguments(self)
            self.set_defaults(_run=module.run)

    def parse_known_args(self, args=None, namespace=None):
        self._declare()
        return super().parse_known_args(args, namespace)

    def format_usage(self):
        self._declare()
        return super().format_usage()

    def format_help(self):
        self._declare()
        return super().format_help()


def build_parser():
    parser = argparse.ArgumentParser(
        prog="tangent-unit",
        description="Tangent-space transform unit: models, ROM, error budget, RTL.")
    parser.add_argument("--version", action=_VersionAction)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True,
                                parser_class=_CommandParser)
    for name in COMMANDS:
        command = sub.add_parser(name, help=HELP[name], description=HELP[name])
        command.command = name
        command.set_defaults(_parser=command)
    return parser


def main(argv=None):
    """Run ``tangent-unit ARGV``; return the exit status (argparse exits 2 itself)."""
    # Ctrl-C and SIGTERM unwind while a command runs (only the main thread may set them). A
    # SIGINT that is ignored (a background job) or handled by the caller is left so.
    in_main_thread = threading.current_thread() is threading.main_thread()
    if in_main_thread:
        previous_term = signal.signal(signal.SIGTERM, _terminate)
        previous_int = signal.getsignal(signal.SIGINT)
        if previous_int is signal.default_int_handler:
            signal.signal(signal.SIGINT, _on_interrupt)
    prog = _Interrupts.prog = "tangent-unit"
    _Interrupts.told = _Interrupts.pending = False
    _Interrupts.in_main = True
    previous_hook = sys.unraisablehook
    sys.unraisablehook = _unraisable(previous_hook)
    try:
        _Interrupts.armed = True
        parser = build_parser()
        args = parser.parse_args(argv)
        prog = _Interrupts.prog = f"tangent-unit {args.command}"
        status = _run(args, prog)
        if _Interrupts.pending:         # swallowed, and not raised again before the end
            raise KeyboardInterrupt
        return status
    except KeyboardInterrupt:
        _Interrupts.armed = _Interrupts.pending = False
        _silence_unused_designs()
        if not _Interrupts.told:
            _Interrupts.told = True
            print(f"{prog}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Terminated:
        _Interrupts.armed = False
        _silence_unused_designs()
        print(f"{prog}: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    finally:
        _Interrupts.armed = False
        sys.unraisablehook = previous_hook
        if in_main_thread:
            signal.signal(signal.SIGTERM,
                          previous_term if previous_term is not None else signal.SIG_DFL)
            if previous_int is signal.default_int_handler:
                signal.signal(signal.SIGINT, previous_int)
        _Interrupts.in_main = False


def _silence_unused_designs():
    """An interrupted elaboration leaves Amaranth modules made and never used; collected
    later, each would warn "created but never used" after the one line. Amaranth's own
    excepthook silences them for a crash; an interrupted command silences them the same way
    (where Amaranth is loaded at all)."""
    unused = sys.modules.get("amaranth._unused")
    if unused is not None:
        unused.MustUse._MustUse__silence = True


def _run(args, prog):
    from tangent_unit.models.errors import ToolError, UnknownName, UserError
    try:
        return args._run(args)
    except UnknownName as error:        # a name no registry holds: the usage is wrong
        args._parser.error(str(error))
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
