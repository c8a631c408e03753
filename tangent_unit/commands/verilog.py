"""``tangent-unit verilog``: export the unit as Verilog with its ROM file and a JSON sheet,
and the package around it: a FuseSoC core, a self-checking Icarus bench with its vectors and
a cocotb bench (:mod:`rtl.package`), and the core's synthesis targets with the project's
Yosys scripts (:mod:`fpga.core`)."""

from tangent_unit.fpga.core import core_package
from tangent_unit.rtl.export import write_export
from ._common import add_config_argument, config_from_args

__all__ = ["add_arguments", "run"]


def add_arguments(parser):
    add_config_argument(parser, baseline=True)
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="output directory (created if missing)")


def run(args):
    config = config_from_args(args)
    paths = write_export(config, args.output, more=core_package)
    print(f"{config.name} ({config.schedule}) -> {', '.join(paths)}")
    return 0
