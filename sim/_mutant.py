"""One planted bug (:class:`SourceMutant`) and how it is applied (:func:`mutated_text`):
shared by every table of :mod:`sim.source_mutants` and :mod:`sim.mutants`."""

from dataclasses import dataclass
from pathlib import Path

__all__ = ["SourceMutant", "NotApplicable", "mutated_text", "planted"]


class NotApplicable(ValueError):
    """The mutant's text is not exactly once in its file."""


@dataclass(frozen=True)
class SourceMutant:
    """One planted bug.

    Attributes
    ----------
    id : str, its name on the command line
    path : str, the file, relative to the repository root
    old, new : str, the text replaced (exactly once in the file) and its replacement
    kind : str, one of :data:`sim.source_mutants.KINDS`
    fault : str, what the bug does, in a few words
    equivalent : str, where the mutant cannot change any result, why (empty: it must be killed)
    tests : tuple of str, the tests that exist for this bug (test files or node ids); empty:
        the run's default selection (:data:`sim.mutation_runner.SELECTION`)
    """

    id: str
    path: str
    old: str
    new: str
    kind: str
    fault: str
    equivalent: str = ""
    tests: tuple = ()


def planted(id, path, old, new, kind, fault, *, tests=(), equivalent=""):
    """A :class:`SourceMutant` (the tables' shorthand)."""
    return SourceMutant(id, path, old, new, kind, fault, equivalent, tuple(tests))


def mutated_text(m, root):
    """The text of ``m.path`` under ``root`` with the mutant applied.

    Raises
    ------
    NotApplicable
        The old text is not exactly once in the file.
    """
    text = (Path(root) / m.path).read_text(encoding="utf-8")
    found = text.count(m.old)
    if found != 1:
        raise NotApplicable(f"mutant {m.id!r}: its old text is {found} times in {m.path}, "
                            f"expected once: {m.old!r}")
    return text.replace(m.old, m.new)
