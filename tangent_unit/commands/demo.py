"""``tangent-unit demo``: the main job on a built-in default (see :mod:`tangent_unit.demo`)."""

from ..demo import run_demo
from ._progress import add_quiet_argument, busy

__all__ = ["add_arguments", "run"]


def add_arguments(parser):
    parser.add_argument("-o", "--output", default="out/demo", metavar="DIR",
                        help="output folder (default: out/demo; replaced at the end of a "
                             "successful run)")
    add_quiet_argument(parser)


def run(args):
    with busy(args, "demo") as bar:
        def step(text):
            bar.set_description_str(f"demo: {text}")
            bar.refresh()
        summary = run_demo(args.output, progress=step)
    scenes = ", ".join(f"{name} {s['psnr_db']:.1f} dB / worst {s['worst_levels']} levels"
                       for name, s in summary["scenes"].items())
    print(f"demo: {summary['scene']} through {scenes}; report in "
          f"{args.output.rstrip('/')}/report.html ({summary['seconds']['total']:.0f} s)")
    return 0
