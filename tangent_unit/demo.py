"""The main job, ``tangent-unit demo``: everything the project does, on a built-in default, in
one output folder with a one-page HTML report.

1. the ROM contents file and the Verilog export of ``paper`` (``verilog/``);
2. the error budget and the stress suite's verdict of ``paper`` (``budget.txt``,
   ``stress.txt``);
3. the barrel through ``paper`` and through the best preset, each beside the classic path,
   with the whole frame through the RTL cycle by cycle under Verilator (a tile under
   Amaranth's simulator where Verilator is not installed), bit-exact with the model
   (``scene-*/``);
4. a short benchmark of ``paper`` and the presets that beat it (``bench.*``, the Pareto
   picture);
5. a waveform of Figure 2's schedule from a VCD of the RTL (``waveform.png``);
6. ``report.html``, linking all of it.

The folder is made under a temporary name beside the target and renamed into place at the
end (an existing target is replaced only then), so a failed or interrupted run leaves the old
folder as it was, no half-made one and none of the parents it made. The target must be new,
an empty folder or an earlier output of the demo (a folder that holds nothing but the
demo's own files): a folder with anything else, or a file, is refused before any work.
"""

import contextlib
import html
import io
import json
import os
import re
import shutil
import tempfile
import time

__all__ = ["DEMO_PRESETS", "BEST_PRESET", "DEMO_SCENE", "OUTPUT_NAMES", "check_target",
           "run_demo", "render_html"]

#: The presets of the demo's benchmark, and the one shown on the scene beside ``paper``.
DEMO_PRESETS = ("paper", "cheap", "accurate", "nxz", "floor")
BEST_PRESET = "accurate"
DEMO_SCENE = "barrel"
#: The picture size of the demo's scenes, in pixels (the RTL runs the whole frame under
#: Verilator, a tile under Amaranth's simulator: scenes.rtl_tile.rtl_defaults).
SCENE_SIZE = 512
#: What a demo folder holds: an existing folder with nothing else is an earlier output, which
#: a new run may replace.
OUTPUT_NAMES = frozenset({"verilog", "budget.txt", "stress.txt", "bench.txt", "bench.json",
                          "pareto.png", "waveform.png", "paper.vcd", "summary.json",
                          "report.html",
                          *(f"scene-{name}" for name in ("paper", BEST_PRESET))})


def check_target(output):
    """The absolute folder the demo will write, refused (UserError, one line) where that
    would replace what the demo did not make: a file, or a folder holding anything but an
    earlier demo's output."""
    from tangent_unit.models.errors import UserError
    target = os.path.abspath(output)
    if os.path.lexists(target) and not os.path.isdir(target):
        raise UserError(f"output {output!r} is a file; expected a folder (a new one, or an "
                        f"earlier demo output, which is replaced)")
    if os.path.isdir(target):
        foreign = sorted(set(os.listdir(target)) - OUTPUT_NAMES)
        if foreign:
            raise UserError(f"output folder {output!r} holds {foreign[0]!r}, which the demo "
                            f"did not make; expected a new folder, an empty one or an earlier "
                            f"demo output (it is replaced)")
    return target


def _command_output(argv):
    """The stdout of ``tangent-unit ARGV`` (run in this process) and its exit status."""
    from .cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = main(argv)
    return out.getvalue(), status


def _waveform(folder):
    """Simulate a few ``paper`` vectors under stalls with a VCD and draw its waveform."""
    from tangent_unit.models.config import preset
    from tangent_unit.models.reference import random_unit_pairs
    from tangent_unit.sim.harness import simulate
    from .waveform import plot_waveform

    config = preset("paper")
    a, n = random_unit_pairs(6, seed=1)
    fmt = config.in_format
    vcd = os.path.join(folder, "paper.vcd")
    result = simulate(fmt.encode(a)[0], fmt.encode(n)[0], config, p_out=0.3, seed=2, vcd=vcd)
    plot_waveform(vcd, os.path.join(folder, "waveform.png"), cycles=36,
                  title="paper (Figure 2 on 5 multipliers): handshake, pipeline valid bits, "
                        "multiplier operands")
    return {"cycles": result.cycles, "vectors": len(a), "mismatches": len(result.mismatches)}


def run_demo(output, *, progress=None):
    """Make the demo folder ``output``; returns the summary (also in ``summary.json``).

    Raises
    ------
    models.files.WriteError, OSError
        The folder cannot be made.
    fpga.ToolError
        A synthesis result had to be made and a tool failed.
    """
    # The output first, before anything is imported or computed.
    target = check_target(output)
    from tangent_unit.bench.plots import plot_pareto
    from tangent_unit.bench.report import format_report
    from tangent_unit.bench.run import run_bench
    from tangent_unit.models.config import preset
    from tangent_unit.rtl.export import write_export
    from tangent_unit.scenes import load_scene, write_scene
    from tangent_unit.scenes.rtl_tile import rtl_defaults
    from tangent_unit.sim.rtl_run import default_simulator

    say = progress or (lambda step: None)
    made = _make_parents(os.path.dirname(target))
    work = tempfile.mkdtemp(prefix=f".{os.path.basename(target)}.tmp-",
                            dir=os.path.dirname(target))
    # mkdtemp's folder is private (0700): the output gets the mode any folder gets here.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(work, 0o777 & ~umask)
    started = time.perf_counter()
    try:
        summary = {"seconds": {}}

        def step(name, function):
            say(name)
            t = time.perf_counter()
            value = function()
            summary["seconds"][name] = round(time.perf_counter() - t, 2)
            return value

        step("verilog", lambda: write_export(preset("paper"), os.path.join(work, "verilog")))
        budget, _ = step("budget", lambda: _command_output(
            ["budget", "--config", "paper", "--random", "200000"]))
        stress, stress_status = step("stress", lambda: _command_output(
            ["stress", "--config", "paper"]))
        with open(os.path.join(work, "budget.txt"), "w", encoding="utf-8") as file:
            file.write(budget)
        with open(os.path.join(work, "stress.txt"), "w", encoding="utf-8") as file:
            file.write(stress)
        scene = load_scene(DEMO_SCENE)
        scenes = {}
        simulator = default_simulator()
        tile, skip_pixels = rtl_defaults(simulator, SCENE_SIZE)
        for name in ("paper", BEST_PRESET):
            scenes[name] = step(f"scene {name}", lambda name=name: write_scene(
                scene, preset(name), os.path.join(work, f"scene-{name}"), size=SCENE_SIZE,
                tile=tile, skip_pixels=skip_pixels, simulator=simulator))
        bench = step("bench", lambda: run_bench(presets=DEMO_PRESETS, quick=True,
                                                progress=lambda s: say(f"bench: {s}")))
        with open(os.path.join(work, "bench.txt"), "w", encoding="utf-8") as file:
            file.write(format_report(bench))
        with open(os.path.join(work, "bench.json"), "w", encoding="utf-8") as file:
            json.dump(bench, file, indent=1)
        step("pareto", lambda: plot_pareto(bench, os.path.join(work, "pareto.png")))
        wave = step("waveform", lambda: _waveform(work))
        summary.update({
            "scene": DEMO_SCENE,
            "scenes": {name: {k: s[k] for k in ("psnr_db", "worst_levels")}
                       | {"rtl_mismatches": (s.get("rtl") or {}).get("mismatches")}
                       | {"skip": {k: v for k, v in (s.get("skip") or {}).items()
                                   if k in ("available", "fraction", "cycles_per_vector",
                                            "cycles_per_vector_without_skip",
                                            "image_unchanged")}}
                       for name, s in scenes.items()},
            "stress_status": stress_status, "waveform": wave,
        })
        summary["seconds"]["total"] = round(time.perf_counter() - started, 2)
        with open(os.path.join(work, "summary.json"), "w", encoding="utf-8") as file:
            json.dump(summary, file, indent=1)
        with open(os.path.join(work, "report.html"), "w", encoding="utf-8") as file:
            file.write(render_html(summary, budget=budget, stress=stress, bench=bench,
                                   scenes=scenes))
        _replace(work, target)
    except BaseException as error:
        shutil.rmtree(work, ignore_errors=True)
        for folder in made:             # deepest first; only those still empty
            with contextlib.suppress(OSError):
                os.rmdir(folder)
        if isinstance(error, OSError) and error.errno is not None:
            # A full disk, say, while the folder was being made: the message names the
            # output the user asked for, not the temporary folder beside it.
            from tangent_unit.models.files import WriteError
            raise WriteError(error.errno, error.strerror, output) from None
        raise
    return summary


def _make_parents(folder):
    """Make ``folder`` and its missing parents; the ones made, deepest first."""
    made = []
    while not os.path.isdir(folder):
        made.append(folder)
        folder = os.path.dirname(folder)
    for path in reversed(made):
        os.makedirs(path, exist_ok=True)
    return made


def _replace(work, target):
    """Put the folder ``work`` at ``target``, replacing an existing one only now."""
    old = None
    if os.path.lexists(target):
        old = target + f".old-{os.getpid()}"
        os.rename(target, old)
    os.rename(work, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _table(lines):
    """A Markdown pipe table (header, rule, rows) as HTML."""
    # The outer pipes off, then split on every unescaped pipe: an empty cell (the corner
    # of a table whose rows are named) stays a cell.
    rows = [[c.strip() for c in re.split(r"(?<!\\)\|", line.strip()[1:-1])]
            for line in lines if line.startswith("|")]
    if len(rows) < 2:
        return ""
    head, body = rows[0], rows[2:]

    def cell(text):
        # Markdown's inline code as HTML's, and nothing of its backticks left over.
        text = html.escape(text.replace("\\|", "|"))
        return re.sub(r"`([^`]*)`", r"<code>\1</code>", text).replace("`", "")
    out = ["<table><tr>" + "".join(f"<th>{cell(c)}</th>" for c in head) + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{cell(c)}</td>" for c in row) + "</tr>" for row in body]
    return "\n".join(out) + "</table>"


def render_html(summary, *, budget, stress, bench, scenes):
    """The one-page report."""
    from tangent_unit.bench.report import error_table, hardware_table, software_table

    from tangent_unit.scenes.images import HEAT_LIMIT
    from tangent_unit.scenes.report import FILES

    def img(path, alt, width=None):
        style = f' style="width:{width}"' if width else ""
        return f'<img src="{html.escape(path)}" alt="{html.escape(alt)}"{style}>'

    def figure(folder, name, tile=None):
        """A scene's picture with its caption (what it is: scenes.report.FILES); the heat
        map's with its scale, the RTL tile's with where it is in the picture."""
        # The scene folder numbers its pictures (i) to (iv); the report shows four of its
        # five (not formula.png), so a number here would skip one.
        caption = html.escape(re.sub(r"^\([ivx]+\) ", "", FILES[name]))
        if name == "heat.png":
            # The ramp of scenes.images.heat_map: red at a third of HEAT_LIMIT, yellow at two
            # thirds, white at the limit.
            caption += (f"<div class='scale'></div><div class='ticks'><span>0</span>"
                        f"<span>{HEAT_LIMIT / 3:.3g}</span><span>{2 * HEAT_LIMIT / 3:.3g}</span>"
                        f"<span>{HEAT_LIMIT}+ levels</span></div>")
        if name == "rtl-tile.png" and tile and tile["size"] < SCENE_SIZE:
            caption += (f": the {tile['size']} x {tile['size']} pixels from row "
                        f"{tile['row']}, column {tile['column']}")
        elif name == "rtl-tile.png" and tile:
            caption += ": the whole frame"
        return (f"<figure>{img(f'{folder}/{name}', FILES[name])}"
                f"<figcaption>{caption}</figcaption></figure>")

    scene_rows = []
    for name, s in scenes.items():
        rtl = s.get("rtl") or {}
        scene_rows.append(
            f"<h3>{html.escape(DEMO_SCENE)} through <code>{html.escape(name)}</code>: PSNR "
            f"{s['psnr_db']:.1f} dB against the classic path, worst {s['worst_levels']} "
            f"levels; RTL {'whole frame' if rtl.get('whole_frame') else 'tile'} "
            f"{rtl.get('vectors', 0)} vectors, {rtl.get('mismatches', 0)} mismatches "
            f"({html.escape(rtl.get('simulator', ''))})</h3><div class='pictures'>"
            + "".join(figure(f"scene-{name}", f, rtl.get("tile")) for f in
                      ("classic.png", "model.png", "heat.png", "rtl-tile.png")) + "</div>")
        skip = s.get("skip") or {}
        if skip.get("available"):
            scene_rows.append(
                f"<p>Run-time skip (<code>{html.escape(skip['config'])}</code>, a light behind "
                f"the surface takes the short path): {skip['fraction']:.1%} of "
                f"{skip['vectors']} vectors skipped in the RTL, {skip['cycles_per_vector']:.2f} "
                f"cycles a vector against {skip['cycles_per_vector_without_skip']:.2f} "
                f"without, the picture "
                f"{'unchanged' if skip['image_unchanged'] else 'CHANGED'}.</p>")
    stress_verdict = stress.strip().splitlines()[-1] if stress.strip() else ""
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>tangent-unit demo</title>",
        "<style>body{font-family:sans-serif;max-width:1200px;margin:auto}"
        "table{border-collapse:collapse;font-size:12px}td,th{border:1px solid #ccc;"
        "padding:2px 5px}img{max-width:100%}pre{font-size:11px;overflow-x:auto}"
        ".pictures{display:flex;gap:8px}figure{flex:1;margin:0}figcaption{font-size:12px}"
        # Every picture as wide as its column: the RTL tile (a part of the picture, 64
        # pixels) was a thumbnail beside the others; its pixels stay square.
        "figure img{width:100%;image-rendering:pixelated}"
        ".scale{height:10px;background:linear-gradient(to right,#000,#f00 33.3%,#ff0 66.7%,"
        "#fff);"
        "border:1px solid #999}.ticks{display:flex;justify-content:space-between}</style>",
        "</head><body>",
        "<h1>tangent-unit: the demo</h1>",
        "<p>The paper's tangent-space transform (two rotations by the polar angles of N, "
        "8 multiplications and one ROM read of R = 1/sqrt(1 - Ny^2)) as an Amaranth unit, "
        "checked bit for bit against its model, against float64 and on a real asset. "
        f"Made in {summary['seconds']['total']:.0f} s.</p>",
        "<h2>1. The unit: Verilog and ROM</h2><p><a href='verilog/tangent_unit.v'>"
        "tangent_unit.v</a> (lint-clean), <a href='verilog/tangent_unit_rom.hex'>the ROM "
        "contents</a>, <a href='verilog/tangent_unit.json'>ports and latency</a>, "
        "<a href='verilog/tangent_unit.vlt'>Verilator waivers</a>.</p>",
        "<h2>2. Figure 2's schedule, cycle by cycle</h2>", img("waveform.png", "waveform"),
        f"<p>{summary['waveform']['vectors']} vectors under a stalled output, "
        f"{summary['waveform']['cycles']} cycles, {summary['waveform']['mismatches']} "
        "mismatches (VCD: <a href='paper.vcd'>paper.vcd</a>).</p>",
        "<h2>3. Scenes</h2>", *scene_rows,
        "<h2>4. Run time against error</h2>", img("pareto.png", "Pareto"),
        _table(error_table(bench)), "<p></p>", _table(hardware_table(bench)), "<p></p>",
        _table(software_table(bench)),
        "<h2>5. The error budget of <code>paper</code></h2><pre>" + html.escape(budget)
        + "</pre>",
        f"<h2>6. The stress suite</h2><p>{html.escape(stress_verdict)}</p>"
        "<p><a href='stress.txt'>stress.txt</a></p>",
        "<p>Timings (s): " + html.escape(", ".join(f"{k} {v}" for k, v in
                                                   summary["seconds"].items())) + "</p>",
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"
