"""The registration table of ``docs/core.md``: every preset's timing-closed form, its exported
Verilog synthesized alone for the iCE40 UP5K by a stock ``synth_ice40 -dsp`` (what an Edalize
icestorm flow runs) and by the script the exported core's ``synth-ice40`` target carries
(:mod:`fpga.core`), and how many SB_MAC16 blocks each leaves with their own input and output
registers. ``python -m docs.generators.core --write [--jobs N]`` rewrites it (20 Yosys
runs, 10 to 12 s each here); the tests check that it names every preset and that the core's column
is whole."""

import argparse
import sys
from pathlib import Path

from tangent_unit.fpga.core import registration
from tangent_unit.jobs import Job, add_jobs_arguments, executor_of, run_jobs
from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.files import atomic_write
from . import replace_table

__all__ = ["DOC", "HEADER", "TARGET", "table", "doc_rows", "main"]

DOC = Path(__file__).resolve().parents[1] / "core.md"
TARGET = "ice40-up5k"
HEADER = ("| timing-closed form | stock `synth_ice40 -dsp`: registered / SB_MAC16 | "
          "the core's `synth-ice40`: registered / SB_MAC16 |")


def table(rows):
    """The table's lines from ``{name: ((registered, total) stock, (registered, total) core)}``."""
    lines = [HEADER, "| --- | --- | --- |"]
    for name, (stock, core) in rows.items():
        lines.append(f"| {name} | {stock[0]} / {stock[1]} | {core[0]} / {core[1]} |")
    return lines


def doc_rows(text=None):
    """``{name: ((registered, total) stock, (registered, total) core)}`` as the doc has them."""
    text = DOC.read_text(encoding="utf-8") if text is None else text
    start = text.index(HEADER)
    rows = {}
    for line in text[start:].split("\n\n", 1)[0].splitlines()[2:]:
        name, *cells = [c.strip() for c in line.strip("|").split("|")]
        rows[name] = tuple(tuple(int(v) for v in cell.split(" / ")) for cell in cells)
    return rows


def _measure(name):
    config = preset(f"{name}-closed")
    return (registration(config, TARGET, stock=True), registration(config, TARGET))


def main(argv):
    parser = argparse.ArgumentParser(prog="python -m docs.generators.core")
    parser.add_argument("--write", action="store_true", help=f"rewrite the table in {DOC}")
    add_jobs_arguments(parser)
    args = parser.parse_args(argv)
    jobs = [Job(f"{name}-closed", _measure, (name,)) for name in PRESETS]
    workers, scheduler = executor_of(args)
    results = run_jobs(jobs, workers=workers, scheduler=scheduler)
    body = "\n".join(table({f"{n}-closed": r for n, r in zip(PRESETS, results)}))
    if args.write:
        atomic_write(str(DOC), replace_table(DOC.read_text(encoding="utf-8"), HEADER, body))
    else:
        print(body)


if __name__ == "__main__":
    main(sys.argv[1:])
