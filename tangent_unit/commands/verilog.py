"""``tangent-unit verilog``: export the unit as Verilog with its ROM file and a JSON sheet."""

from tangent_unit.rtl.export import write_export
from ._common import add_config_argument, config_from_args

__all__ = ["HELP", "add_arguments", "run"]

HELP = ("export the unit as DIR/tangent_unit.v (lint-clean), DIR/tangent_unit_rom.hex, "
        "DIR/tangent_unit.json (ports, formats, latency, initiation interval) and "
        "DIR/tangent_unit.vlt (Verilator -Wall waivers, each with its reason)")


def add_arguments(parser):
    add_config_argument(parser, baseline=True)
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="output directory (created if missing)")


def run(args):
    config = config_from_args(args)
    paths = write_export(config, args.output)
    print(f"{config.name} ({config.schedule}) -> {', '.join(paths)}")
    return 0
