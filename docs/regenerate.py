"""Rewrite the generated parts of docs/ from the code: ``python docs/regenerate.py``.

The tests fail when any of these parts is stale; this puts them back in step. Each part is
the output of a command, so a reader can run the same command and see the same text. The
generators live beside this file, in :mod:`docs.generators` (``python -m docs.generators.NAME``
runs one); the formal table (``python -m docs.generators.formal --write``) and the external
simulators' table (``python -m docs.generators.external --write``) of ``docs/verification.md``
are rewritten only by their own commands.

``docs/baseline.md`` holds the classic baseline's measured choices, its ``tangent-unit
baseline`` report and its ``tangent-unit synth`` rows (from the cache; ``--skip-fpga``
leaves those rows alone).

``docs/verification.md``'s table of source mutants is rendered from ``docs/mutants.json``, the
report of ``tangent-unit mutate --json docs/mutants.json`` (run it after changing the mutants or
the code they mutate: the better part of an hour on two cores).

``docs/fpga.md`` is made of place-and-route results (``tangent-unit synth``, every preset on
every target, seeds 1-5): they come from the result cache, and only the missing ones are
placed and routed (after a change to the datapath, all of them: about 15 minutes on two
cores). The same runs, each with its cache key, and the benchmark's growth configurations go
to ``fpga/results.json``, which ``tangent-unit synth`` and ``bench`` reuse on a fresh checkout
where a run's key matches.
``docs/board.md`` likewise, from ``tangent-unit board`` builds (about a minute
each). ``--skip-fpga`` leaves these files alone.
"""

import argparse
import contextlib
import io
import json
from pathlib import Path
import re
import sys
import tempfile

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS.parent))

from tangent_unit.bench.growth import GROWTH_TARGET                                  # noqa: E402
from tangent_unit.bench.growth import hardware_configs as growth_hardware_configs   # noqa: E402
from tangent_unit.fpga import synthesize                                           # noqa: E402
from tangent_unit.jobs import Job, add_jobs_arguments, counted, executor_of, run_jobs  # noqa: E402
from tangent_unit.fpga.measured import MEASURED_TARGETS                             # noqa: E402
from tangent_unit.models.families.classic.config import CLASSIC_PRESETS                             # noqa: E402
from tangent_unit.fpga.cache import SHIPPED_FILE, shipped_text                      # noqa: E402
from tangent_unit.fpga.flow import result_key                                       # noqa: E402
from tangent_unit.models.families.classic.choices import choice_table                      # noqa: E402
from tangent_unit.models.config import preset                                        # noqa: E402
from tangent_unit.models.files import atomic_write                                  # noqa: E402
from tangent_unit.models.stress import format_report, run_stress                    # noqa: E402
from tangent_unit.sim.mutation_runner import with_report                             # noqa: E402
from tangent_unit.cli import main                                      # noqa: E402
from tangent_unit.commands.config import render_markdown               # noqa: E402
from tangent_unit.commands.rom import render_table                     # noqa: E402
from tangent_unit.commands._progress import add_quiet_argument, busy   # noqa: E402
from docs.generators.assets import measure_assets, render_assets_doc               # noqa: E402
from docs.generators.baseline import collect_baseline, render_baseline_synth        # noqa: E402
from docs.generators.board import collect as collect_boards, render_board_doc       # noqa: E402
from docs.generators.fpga import collect, render_fpga_doc, shipped_entries          # noqa: E402
from docs.generators.scenes import measure as measure_scenes                        # noqa: E402
from docs.generators.scenes import render_doc as render_scenes_doc                  # noqa: E402
from docs.generators.schedule import render_schedule_doc                            # noqa: E402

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


def _between(text, start, end, body):
    """``text`` with what lies between the lines ``start`` and ``end`` replaced by ``body``."""
    head, rest = text.split(start + "\n", 1)
    return head + start + "\n" + body + end + rest.split(end, 1)[1]


def _line(step):
    print(step, file=sys.stderr, flush=True)


def _baseline(text, *, fpga=True, say=_line):
    text = _between(text, "<!-- baseline choices -->", "<!-- end baseline choices -->",
                    choice_table())
    text = _between(text, "<!-- tangent-unit baseline -->\n```", "```",
                    _command(["baseline", "--quiet"]))
    if fpga:
        text = _between(text, "<!-- baseline synth -->", "<!-- end baseline synth -->",
                        render_baseline_synth(collect_baseline(
                            progress=lambda step: say(f"baseline.md: {step}"))))
    return text


def _mutants(text):
    # The run itself takes the better part of an hour: `tangent-unit mutate --json
    # docs/mutants.json` makes the report, this only renders it.
    report = json.loads((DOCS / "mutants.json").read_text(encoding="utf-8"))
    return with_report(text, report)


def _arguments(argv):
    parser = argparse.ArgumentParser(prog="python docs/regenerate.py",
                                     description="regenerate the measured docs")
    parser.add_argument("--skip-fpga", action="store_true",
                        help="leave docs/fpga.md, board.md and the shipped results as they are")
    add_jobs_arguments(parser)
    add_quiet_argument(parser)
    args = parser.parse_args(argv)
    try:
        args.workers, args.scheduler = executor_of(args)
    except ValueError as error:
        parser.error(str(error))
    return args


def main_(argv=None):
    """Each step on stderr: one bar's text, with the time elapsed, where stderr is a terminal
    (not with ``--quiet``), else a line each."""
    args = _arguments(sys.argv[1:] if argv is None else argv)
    with busy(args, "regenerate") as bar:
        def step(text):
            bar.set_description_str(f"regenerate: {text}")
            bar.refresh()
        _regenerate(args, _line if bar.disable else step)


def _regenerate(args, say):
    skip_fpga = args.skip_fpga
    parts = {"budget.md": _budget, "rom.md": _rom, "stress.md": _stress,
             "baseline.md": lambda text: _baseline(text, fpga=not skip_fpga, say=say),
             "verification.md": _mutants}
    for name, rewrite in parts.items():
        path = DOCS / name
        atomic_write(path, rewrite(path.read_text(encoding="utf-8")))
    atomic_write(DOCS / "config.md", render_markdown())
    atomic_write(DOCS / "schedule.md", render_schedule_doc())
    assets = measure_assets()
    atomic_write(DOCS / "scenes.md", render_scenes_doc(measure_scenes(), assets))
    atomic_write(DOCS / "assets.md", render_assets_doc(assets))
    if not skip_fpga:
        results = collect(progress=lambda step: say(f"fpga.md: {step}"),
                          workers=args.workers, scheduler=args.scheduler)
        atomic_write(DOCS / "fpga.md", render_fpga_doc(results))
        entries = shipped_entries(results)
        # The benchmark's growth configurations (seed 1, one target), so that a full
        # `tangent-unit bench` on a fresh checkout reuses them too, and the baseline's runs
        # (docs/baseline.md), which the benchmark reads too: one more sweep.
        extra = [(config, GROWTH_TARGET) for config in growth_hardware_configs()]
        extra += [(config, target) for config in CLASSIC_PRESETS.values()
                  for target in MEASURED_TARGETS]
        made = run_jobs([Job(f"{config.name} on {target}", synthesize, (config, target),
                             {"seed": 1}) for config, target in extra],
                        workers=args.workers, scheduler=args.scheduler,
                        progress=counted(lambda step: say(f"fpga/results.json: {step}")))
        entries += [(result_key(config, target, 1), result)
                    for (config, target), result in zip(extra, made)]
        # The shipped runs on targets these docs do not measure yet (MEASURED_TARGETS: the
        # Gowin family's `synth` runs), kept as they are.
        with open(SHIPPED_FILE, encoding="utf-8") as file:
            entries += [(e["key"], e["result"]) for e in json.load(file)
                        if e["key"]["target"] not in MEASURED_TARGETS]
        atomic_write(SHIPPED_FILE, shipped_text(entries))
        with tempfile.TemporaryDirectory() as folder:
            boards = collect_boards(out_dir=folder,
                                    progress=lambda step: say(f"board.md: {step}"),
                                    workers=args.workers, scheduler=args.scheduler)
        atomic_write(DOCS / "board.md", render_board_doc(boards))


if __name__ == "__main__":
    main_()
