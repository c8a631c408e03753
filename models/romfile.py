"""The ROM's contents files for FPGA tools, and the numbers that describe the table.

:func:`rom_contents` writes the words of the configuration's table
(:func:`models.rom.rom_image`) as a Verilog ``$readmemh`` file (``"hex"``), an Intel Memory
Initialization File (``"mif"``) or a Xilinx coefficient file (``"coe"``). :func:`rom_metadata` says what the table is and how far its
stored values are from the exact R over the |Ny| codes each entry serves. The words, the
header and the metadata are the configuration's family's (:mod:`models.families`).
"""

from .families import family_of
from .tables import METADATA_BANDS

__all__ = ["ROM_FORMATS", "METADATA_BANDS", "rom_contents", "rom_metadata", "index_scheme"]

#: Contents-file formats: Verilog ``$readmemh``, Intel MIF, Xilinx COE.
ROM_FORMATS = ("hex", "mif", "coe")


def _words(image):
    digits = -(-image.width // 4)
    return [format(int(code), f"0{digits}x") for code in image.words]


def rom_contents(config, fmt="hex"):
    """The ROM of ``config`` as the text of a contents file.

    Parameters
    ----------
    config : Config
    fmt : {"hex", "mif", "coe"}
        ``"hex"``: one word per line (line k is entry k), lowercase hex zero-padded to
        ``ceil(width / 4)`` digits, nothing else, for Verilog ``$readmemh``.
        ``"mif"``: Intel Memory Initialization File. ``"coe"``: Xilinx coefficient file.

    Returns
    -------
    str
        The file's text, ending in a newline.

    >>> from tangent_unit.models.config import preset
    >>> rom_contents(preset("paper")).splitlines()[:2]
    ['0800', '0800']
    """
    if fmt not in ROM_FORMATS:
        raise ValueError(f"`fmt` must be one of {', '.join(map(repr, ROM_FORMATS))}, "
                         f"not {fmt!r}")
    family = family_of(config)
    image = family.rom_image(config)
    words = _words(image)
    if fmt == "hex":
        return "\n".join(words) + "\n"
    header = family.rom_header(config)
    if fmt == "mif":
        lines = [f"-- {header}",
                 f"WIDTH={image.width};",
                 f"DEPTH={config.rom_entries};",
                 "ADDRESS_RADIX=UNS;",
                 "DATA_RADIX=HEX;",
                 "CONTENT BEGIN"]
        lines += [f"    {address} : {word};" for address, word in enumerate(words)]
        lines.append("END;")
        return "\n".join(lines) + "\n"
    lines = [f"; {header}",
             "memory_initialization_radix=16;",
             "memory_initialization_vector="]
    lines += [word + ("," if k + 1 < len(words) else ";") for k, word in enumerate(words)]
    return "\n".join(lines) + "\n"


def index_scheme(config):
    """One line saying how the key picks the ROM address."""
    return family_of(config).index_scheme(config)


def rom_metadata(config):
    """What the ROM of ``config`` is, as a JSON-able dict.

    Returns
    -------
    dict
        ``entries``, ``used_entries``, ``address_bits``, ``index_scheme`` (``rom_index`` and a
        sentence), ``value_format``, ``word_bits``, ``rom_value``; ``worst_relative_error``:
        the largest ``|rom[k] / R(key) - 1|`` over every key the entry serves below the pole
        (|Ny| codes, or h = Nx^2 + Nz^2 for ``r_from="nxz"``), with the entry, the ``key``,
        and the |Ny| (and its code) of a unit normal with that key; ``worst_rounding_error``: the
        quantization-only part, the largest ``|rounded / real - 1|`` of a stored value
        against the value before rounding; ``worst_relative_error_by_band``: the same worst
        over the codes with |Ny| <= ``ny_max`` for each of :data:`METADATA_BANDS`; ``config``.
    """
    return family_of(config).rom_metadata(config)
