"""Rewrite the generated parts of docs/ from the code: ``python docs/regenerate.py``.

The tests fail when any of these parts is stale; this puts them back in step. Each part is
the output of a command, so a reader can run the same command and see the same text.

``docs/verification.md``'s table of source mutants is rendered from ``docs/mutants.json``, the
report of ``tangent-unit mutate --json docs/mutants.json`` (run it after changing the mutants or
the code they mutate: the better part of an hour on two cores).

``docs/fpga.md`` is made of place-and-route results (``tangent-unit synth``, every preset on
every target, seeds 1-5): they come from the result cache, and only the missing ones are
placed and routed (after a change to the datapath, all of them: about 15 minutes on two
cores). ``--skip-fpga`` leaves that file alone.
"""

import contextlib
import io
import json
from pathlib import Path
import re
import sys

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS.parent))

from fpga.doc import collect, render_fpga_doc                          # noqa: E402
from models.config import preset                                        # noqa: E402
from models.files import atomic_write                                  # noqa: E402
from models.stress import format_report, run_stress                    # noqa: E402
from rtl.schedule_doc import render_schedule_doc                        # noqa: E402
from sim.mutation_runner import with_report                             # noqa: E402
from tangent_unit.cli import main                                      # noqa: E402
from tangent_unit.commands.config import render_markdown               # noqa: E402
from tangent_unit.commands.rom import render_table                     # noqa: E402

STRESS_PRESETS = ("paper", "accurate")
BUDGET_PRESETS = ("paper", "accurate")


def _command(argv):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        main(argv)
    return out.getvalue()


def _budget(text):
    for name in BUDGET_PRESETS:
        marker = f"<!-- tangent-unit budget --config {name} -->\n```\n"
        head, tail = text.split(marker, 1)
        text = head + marker + _command(["budget", "--config", name]) + "```" + \
            tail.split("```", 1)[1]
    return text


def _rom(text):
    start = text.index("| preset | entries")
    end = text.index("\n\n", start)
    return text[:start] + render_table().rstrip("\n") + text[end:]


def _stress(text):
    blocks = iter(format_report(run_stress(preset(name))) for name in STRESS_PRESETS)
    return re.sub(r"```\n(.*?)\n```", lambda _: f"```\n{next(blocks)}\n```", text,
                  flags=re.S)


def _mutants(text):
    # The run itself takes the better part of an hour: `tangent-unit mutate --json
    # docs/mutants.json` makes the report, this only renders it.
    report = json.loads((DOCS / "mutants.json").read_text(encoding="utf-8"))
    return with_report(text, report)


def main_(argv=None):
    skip_fpga = "--skip-fpga" in (sys.argv[1:] if argv is None else argv)
    parts = {"budget.md": _budget, "rom.md": _rom, "stress.md": _stress,
             "verification.md": _mutants}
    for name, rewrite in parts.items():
        path = DOCS / name
        atomic_write(path, rewrite(path.read_text(encoding="utf-8")))
    atomic_write(DOCS / "config.md", render_markdown())
    atomic_write(DOCS / "schedule.md", render_schedule_doc())
    if not skip_fpga:
        results = collect(progress=lambda step: print(f"fpga.md: {step}", file=sys.stderr))
        atomic_write(DOCS / "fpga.md", render_fpga_doc(results))


if __name__ == "__main__":
    main_()
