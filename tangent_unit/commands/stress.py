"""``tangent-unit stress``: the stress suite for numerical stability, through the model."""

from tangent_unit.models.stress import DEFAULT_COUNT, format_report, run_stress
from ..cli import CommandError
from ._common import add_config_argument, config_from_args, print_json

__all__ = ["add_arguments", "run"]


def add_arguments(parser):
    add_config_argument(parser)
    parser.add_argument("--count", type=int, default=DEFAULT_COUNT, metavar="K",
                        help=f"random vectors per randomly drawn case (default: "
                             f"{DEFAULT_COUNT})")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def run(args):
    config = config_from_args(args)
    if not 64 <= args.count <= 1 << 20:
        args._parser.error(f"--count must be between 64 and 1048576, not {args.count}")
    report = run_stress(config, count=args.count)
    if args.json:
        print_json(report)
    else:
        print(format_report(report))
    if not report["verdict"]["pass"]:
        raise CommandError("stress verdict FAIL: " + "; ".join(report["verdict"]["failures"]))
    return 0
