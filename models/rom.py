"""The table of any configuration, as its family makes it (:mod:`models.families`): the
words the RTL's ROM is initialized with and the contents file holds. Formula (9)'s R table
itself (its key, index and values) is :mod:`models.families.formula9.rom`."""

from .families import family_of

__all__ = ["rom_image", "rom_codes"]


def rom_image(config):
    """The table of ``config``: a :class:`~models.families.RomImage` (words, width, layout)."""
    return family_of(config).rom_image(config)


def rom_codes(config):
    """The table's words: (entries,) int64 (formula (9): R's codes in ``rom_format``; the
    rsqrt and classic tables: their two tables packed a word per cell)."""
    return rom_image(config).words
