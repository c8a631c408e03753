"""The project's own errors: a mistake the user can fix, and an external tool that failed."""

__all__ = ["UserError", "UnknownName", "ToolError"]


class UserError(ValueError):
    """A value the user gave is not what it must be: a configuration, an input file, an
    output folder. The message names the value and what was expected, in one line.

    A :class:`ValueError`, so that callers (and tests) that catch ValueError still do; the
    command line catches this class, not every ValueError, so a ValueError raised by a bug
    is not reported as the user's mistake.
    """


class UnknownName(UserError):
    """A name that no registry holds (a preset, a scene, a target, a board): the command line
    reports it as a usage error (exit 2), as argparse does an invalid choice."""


class ToolError(RuntimeError):
    """An external tool (Yosys, nextpnr) is missing or failed; the message is one line, with
    its log where it wrote one."""
