"""``tangent-unit rom``: the ROM contents file for FPGA tools, and its metadata."""

from tangent_unit.models.config import PRESETS
from tangent_unit.models.romfile import METADATA_BANDS, ROM_FORMATS, rom_contents, rom_metadata
import os

from ._common import (add_config_argument, atomic_write, config_from_args, print_json,
                      refuse_together)

__all__ = ["add_arguments", "run", "render_table"]


def add_arguments(parser):
    add_config_argument(parser)
    parser.add_argument("--format", choices=ROM_FORMATS,
                        help="contents-file format (default: the extension of -o where it "
                             "is .hex, .mif or .coe, else hex)")
    parser.add_argument("-o", "--output", metavar="FILE",
                        help="write the contents file here (default: stdout, unless --json)")
    parser.add_argument("--json", action="store_true",
                        help="print the ROM's metadata as JSON on stdout")
    parser.add_argument("--markdown", action="store_true",
                        help="print every preset's ROM metadata as the Markdown table of "
                             "docs/rom.md")


def render_table():
    """The presets' ROM metadata as a Markdown table (docs/rom.md holds it; a test checks)."""
    bands = " | ".join(f"\\|Ny\\| <= {b}" for b in METADATA_BANDS)
    lines = ["| preset | entries | used | address bits | values | worst \\|rom/R - 1\\| | at "
             "\\|Ny\\| | rounding only | " + bands + " |",
             "|---|---|---|---|---|---|---|---|" + "---|" * len(METADATA_BANDS)]
    for name in PRESETS:
        m = rom_metadata(PRESETS[name])
        w = m["worst_relative_error"]
        by_band = " | ".join(f"{b['value']:.3e}" for b in m["worst_relative_error_by_band"])
        lines.append(f"| `{name}` | {m['entries']} | {m['used_entries']} | "
                     f"{m['address_bits']} | {m['value_format']} | {w['value']:.3e} | "
                     f"{w['ny']:.6f} | {m['worst_rounding_error']['value']:.3e} | "
                     f"{by_band} |")
    return "\n".join(lines) + "\n"


def _format(args):
    """--format, or the one -o's extension names; a usage error where they disagree.

    Taken from the extension when --format is left out: the file name already says which
    format the FPGA tool will read it as, and a MIF in a .hex file is always a mistake."""
    extension = (os.path.splitext(args.output)[1][1:].lower() if args.output is not None
                 else "")
    named = extension if extension in ROM_FORMATS else None
    if args.format is not None and named is not None and args.format != named:
        args._parser.error(f"--format {args.format} does not match -o {args.output!r} (a "
                           f".{named} file holds the {named} format); leave --format out to "
                           f"take the format from the extension")
    return args.format or named or "hex"


def run(args):
    refuse_together(args, "--markdown", args.markdown, [
        ("--json", args.json), ("-o/--output", args.output is not None),
        ("--config", args._config_given), ("--format", args.format is not None)])
    if args.markdown:
        print(render_table(), end="")
        return 0
    args.format = _format(args)
    config = config_from_args(args)
    text = rom_contents(config, args.format)
    if args.output is not None:
        atomic_write(args.output, text)
    if args.json:
        metadata = rom_metadata(config)
        metadata["format"] = args.format
        metadata["output"] = args.output
        print_json(metadata)
    elif args.output is None:
        print(text, end="")
    else:
        worst = rom_metadata(config)["worst_relative_error"]
        print(f"{config.rom_entries} entries of {config.rom_format} ({args.format}) -> "
              f"{args.output}; worst relative error {worst['value']:.3e} at |Ny| = "
              f"{worst['ny']:.6f}")
    return 0
