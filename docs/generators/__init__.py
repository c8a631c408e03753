"""The generators of the committed docs, one module a page or table, each run from the
checkout's root as ``python -m docs.generators.NAME`` (``docs/regenerate.py`` runs them all):

- :mod:`.fpga`: ``docs/fpga.md`` (place and route of every preset on every target);
- :mod:`.board`: ``docs/board.md`` (the boards' self-test bitstreams);
- :mod:`.baseline`: the synthesis rows of ``docs/baseline.md``;
- :mod:`.schedule`: ``docs/schedule.md``;
- :mod:`.formal`: the table of formal proofs in ``docs/verification.md`` (``--write``);
- :mod:`.external`: the Verilator and Icarus table of ``docs/verification.md`` (``--write``);
- :mod:`.scenes`: ``docs/scenes.md``;
- :mod:`.assets`: ``docs/assets.md``;
- :mod:`.core`: the registration table of ``docs/core.md`` (``--write``).

They are developer tools: no runtime module imports them, and the tests that check each doc
is not stale do.
"""

__all__ = ["replace_table"]


def replace_table(text, header, body):
    r"""``text`` with the table that starts at the line ``header`` (and runs to the next blank
    line) replaced by ``body``, the new table's lines joined.

    >>> replace_table("intro\n\n| a |\n| - |\n| 1 |\n\nafter\n", "| a |", "| a |\n| - |\n| 2 |")
    'intro\n\n| a |\n| - |\n| 2 |\n\nafter\n'
    """
    start = text.index(header)
    end = text.index("\n\n", start)
    return text[:start] + body + text[end:]
