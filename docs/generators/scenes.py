"""docs/scenes.md, measured: ``python -m docs.generators.scenes > docs/scenes.md`` (also run by
``python docs/regenerate.py``).

Every number in it comes from rendering the built-in scenes here; the seconds are this
machine's (the staleness test compares everything before :data:`TIME_HEADING`).
"""

import platform
import sys
import tempfile
import time

import numpy as np

from tangent_unit.models.axes import AXES
from tangent_unit.models.config import preset
from tangent_unit.scenes.fit import DEFAULT_BUDGET, POLE_QUANTILE, fit_scene
from tangent_unit.scenes.formats import path_metavar
from tangent_unit.scenes.images import HEAT_LIMIT
from tangent_unit.scenes.mapcache import cached_normal_map
from tangent_unit.scenes.render import image_error, render
from tangent_unit.scenes.report import FILES
from tangent_unit.scenes.rtl_tile import rtl_tile
from tangent_unit.scenes.scene import SCENES, load_scene
from tangent_unit.scenes.skip import SKIP_PIXELS, skip_figures, skip_partner
from .assets import asset_table, measure_assets

__all__ = ["DOC_PRESETS", "DOC_SIZE", "DOC_SIMULATOR", "DOC_TILE", "FIT_BUDGETS", "SKIP_SCENES", "SKIP_DOC_PIXELS",
           "AXIS_SCENES", "AXIS_PRESETS", "about_axes", "measure", "render_doc", "TIME_HEADING"]

#: The presets measured (paper-ii2 and paper-pipelined compute paper's outputs bit for bit).
DOC_PRESETS = ("paper", "accurate", "nxz")
DOC_SIZE = 512
#: The RTL runs the barrel's whole frame in the doc, under this simulator (the command's
#: default where Verilator is installed); the Time section also times a tile of this side
#: under Amaranth's simulator (the command's default without Verilator is 64).
DOC_SIMULATOR = "verilator"
DOC_TILE = 16
#: The budgets each scene is fitted with in the doc (the barrel also with a looser and with
#: paper's own image error).
FIT_BUDGETS = {"barrel": (DEFAULT_BUDGET, 1.0, "paper")}
#: The scenes whose run-time skip the doc measures, on every covered pixel.
SKIP_SCENES = ("barrel", "sphere", "floor")
SKIP_DOC_PIXELS = DOC_SIZE * DOC_SIZE
#: The scenes measured about every reference axis, and the presets' datapaths measured so
#: (each with its ``axis`` pole policy, about each axis in turn).
AXIS_SCENES = ("barrel",)
AXIS_PRESETS = ("accurate", "floor")
#: The heading of the last section, the only one that holds seconds (the staleness test
#: compares the text before it).
TIME_HEADING = "## Time"


def about_axes(scene, classic, frame_y):
    """``scene``'s pictures about each reference axis against the classic one: per axis,
    way (``formula`` and each of :data:`AXIS_PRESETS`) -> (PSNR, worst levels). About y the
    map converted for ``frame_y`` is reused."""
    out = {}
    for axis in AXES:
        configs = [preset(name).replace(name=name, axis=axis) for name in AXIS_PRESETS]
        frame = render(scene, configs, size=DOC_SIZE,
                       converted=frame_y.converted if axis == "y" else None)
        out[axis] = {way: image_error(frame.values[way], classic)
                     for way in ("formula", *AXIS_PRESETS)}
    return out


def _timed(function):
    started = time.perf_counter()
    value = function()
    return value, time.perf_counter() - started


def _rtl_runs(scene, frame, config):
    """The whole frame through the RTL under :data:`DOC_SIMULATOR`, its build cold (a fresh
    cache) and then cached, and a :data:`DOC_TILE` tile under Amaranth's simulator: the
    whole-frame result, with the seconds of the three in ``seconds``."""
    whole = DOC_SIZE
    with tempfile.TemporaryDirectory() as cache:
        _, cold = _timed(lambda: rtl_tile(scene, frame, config, size=whole,
                                          simulator=DOC_SIMULATOR, cache_dir=cache))
        result, cached = _timed(lambda: rtl_tile(scene, frame, config, size=whole,
                                                 simulator=DOC_SIMULATOR, cache_dir=cache))
    tile, amaranth = _timed(lambda: rtl_tile(scene, frame, config, size=DOC_TILE,
                                             simulator="amaranth"))
    return {"result": result, "tile": tile,
            "seconds": {"cold": cold, "cached": cached, "amaranth": amaranth}}


def measure():
    """Render every built-in scene through :data:`DOC_PRESETS`; one dict per scene."""
    rows = []
    configs = [preset(name) for name in DOC_PRESETS]
    short = skip_partner(configs[0])[1]
    for name in SCENES:
        scene = load_scene(name)
        with tempfile.TemporaryDirectory() as folder:
            # The map converted once: the frame, the read back and the fits share it.
            made = cached_normal_map(scene.mesh, cache_dir=folder)
            frame = render(scene, [*configs, short], size=DOC_SIZE, converted=made.converted)
            frame.seconds["convert"] = made.seconds
            frame.seconds["cached"] = cached_normal_map(scene.mesh, cache_dir=folder).seconds
            fits = [fit_scene(scene, budget=b, size=DOC_SIZE, cache_dir=folder)
                    for b in FIT_BUDGETS.get(name, (DEFAULT_BUDGET,))]
        classic = frame.values["classic"]
        ny = np.abs(frame.streams.normal[:, 1])
        vertex_ny = np.abs(scene.mesh.normals[:, 1])
        tile = _rtl_runs(scene, frame, configs[0]) if name == "barrel" else None
        rows.append({
            "scene": name, "what": SCENES[name][0],
            "triangles": len(scene.mesh.triangles), "pixels": len(frame.streams.pixels),
            "map": scene.mesh.normal_map.shape[:2],
            "vertex_ny": (float(vertex_ny.min()), float(vertex_ny.max())),
            "pixel_ny": (float(ny.min()), float(ny.max())),
            "errors": {way: image_error(frame.values[way], classic)
                       for way in ("formula", *DOC_PRESETS)},
            "seconds": frame.seconds, "tile": tile, "fits": fits,
            "skip": (skip_figures(frame, configs[0], pixels=SKIP_DOC_PIXELS,
                                  simulator=DOC_SIMULATOR)
                     if name in SKIP_SCENES else None),
            "axes": about_axes(scene, classic, frame) if name in AXIS_SCENES else None,
        })
    return rows


def _fit_rows(rows):
    out = []
    for r in rows:
        for fit in r["fits"]:
            s, c = fit.summary, fit.config
            q = s["axis_quantiles"]
            budget = s["budget"] if s["budget"] == "paper" else f"{s['budget']:g}"
            psnr, ppsnr = s["psnr_db"], s["paper"]["psnr_db"]
            out.append(
                f"| `{r['scene']}` | {budget} | {s['axis']} ({q['x']:.4f} / {q['y']:.4f} / "
                f"{q['z']:.4f}) | {c.rom_index} {c.rom_entries} x {c.rom_format} | "
                f"{s['rom_bits']} ({s['rom_bits'] / s['paper_rom_bits'] - 1:+.0%}) | "
                f"{c.dot_format}, {c.num_format} | {s['unit_levels']:.2f} / "
                f"{s['unit_rms_levels']:.3f} ({s['paper_unit_levels']:.2f} / "
                f"{s['paper_unit_rms_levels']:.3f}) | {_db(psnr)} / {s['worst_levels']} "
                f"({_db(ppsnr)} / {s['paper']['worst_levels']}) |")
    return out


def _fit_note(barrel):
    """The paragraph on the barrel's fit, its numbers from the measurements."""
    vn, pn = barrel["vertex_ny"], barrel["pixel_ny"]
    saving = {f.summary["budget"]: 1 - f.summary["rom_bits"] / f.summary["paper_rom_bits"]
              for f in barrel["fits"]}
    loose = max(b for b in saving if b != "paper")
    return [
        f"The barrel's pixels use \\|Ny\\| from {pn[0]:.4f} to {pn[1]:.4f}, not the "
        f"vertices' {vn[0]:.2f}..{vn[1]:.2f}: the rim tops carry the interpolated normal "
        "through the pole, so no ROM range can be cut from the table there, and y keeps its "
        "pixels farthest from a pole (the barrel's sides face the camera along x and z). The "
        "saving comes from the index and the words instead: the segmented index spends its "
        "cells where R grows; paper's uniform cells are fine at small \\|Ny\\|, where most "
        "pixels are, and poor near the pole, so its picture's worst pixel moves far and its "
        f"root-mean-square little. The issue asked for 30% fewer ROM bits at equal image "
        f"error: with no pixel more than {loose:g} level farther from the classic picture "
        f"than formula (9)'s (paper's worst is farther) the fit saves {saving[loose]:.0%}; held "
        f"to paper's root-mean-square as well (`paper`) it saves {saving['paper']:.0%}."]


def _axes_section(rows):
    """The pictures about each reference axis, from the measurements."""
    measured = [r for r in rows if r["axes"] is not None]
    ways = ("formula", *AXIS_PRESETS)
    out = [
        "## The pole moved off the line",
        "",
        "The reference axis is a configuration field (`axis`): the unit's frame is then "
        "T = normalize(E x N) for E = x, y or z, and the map is converted for that frame. "
        "About x or z the barrel's rim tops no longer carry the normal through the pole: "
        "their normals sweep from outside to inside through the vertical, a pole of y "
        "alone. The pole of x or z is met only where the normal points along that axis, "
        "on this barrel in small patches (where a hoop's horizontal normals face the "
        "axis), not along a line. Each datapath below runs about each axis with its own "
        "arithmetic and the `axis` pole policy:",
        "",
        "| scene | axis | " + " | ".join(f"`{w}`" for w in ways) + " |",
        "|---|---|" + "---|" * len(ways),
    ]
    for r in measured:
        for axis, errors in r["axes"].items():
            out.append(f"| `{r['scene']}` | {axis} | "
                       + " | ".join(f"{_db(errors[w][0])} / {errors[w][1]}" for w in ways)
                       + " |")
    for r in measured:
        best = min(AXES, key=lambda a: (r["axes"][a]["formula"][1], a != "y", a))
        e = r["axes"][best]
        out += ["", f"On the {r['scene']} about {best}, the float64 formula's worst pixel is "
                f"{e['formula'][1]} levels ({_db(e['formula'][0])} dB) and `floor`'s "
                f"{e['floor'][1]} ({_db(e['floor'][0])} dB), within the issue's 8; "
                f"`accurate` about {best} reaches {e['accurate'][1]}: its R comes from the "
                "rounded N along the axis alone, which near the pole disagrees with the "
                "rounded azimuth, where `floor`'s R comes from the rounded Nx and Nz "
                "themselves. `paper` is the paper's y frame, and its worst pixel stays on the "
                "rim tops' line."]
    return out + [""]


def _skip_section(rows):
    """The run-time skip paragraph and table, from the measurements."""
    measured = [r for r in rows if r["skip"] is not None]
    short = measured[0]["skip"]["config"]
    out = [
        "Three ways, each measured:",
        "",
        "- **Fit the unit to the scene** (the section above): the ROM and widths the picture "
        "needs, and the reference axis.",
        "- **Move the pole away**: the reference axis is a configuration field (`axis`); the "
        "floor, whose every normal is on the paper's pole, is correct with the `axis` pole "
        "policy or another axis (the table above, `accurate` and `nxz` on `floor`).",
        "- **Skip work at run time** (`Config.skip = \"facing\"`, `scenes/skip.py`): the unit "
        "gets a one-bit input `cull` beside A and N. A vector with `cull` set whose A . N <= 0 "
        "takes a short path: the unit knows A . N after its first three products (cycle 1 "
        "of Figure 2), outputs x = y = 0 and z = A . N with flag SKIP, and does not run "
        "Xn\\*R and Yn\\*R, so MUL5's last two slots go to the next vector, which may enter 2 "
        "cycles after a skipped one instead of 4. The scene sets `cull` on each light's "
        "vector: a light behind the surface lights nothing (the self-shadowing factor is 0 "
        "wherever the geometric N.L <= 0), so the picture does not change at all. It leaves "
        "`cull` clear on the view vector, whose x and y the specular half vector needs "
        "wherever some light shines. A pixel that no light reaches needs no view vector at "
        "all (`unlit pixels`: the driver can leave it out), and background pixels send "
        "nothing. A flat map texel (no normal-map detail) saves nothing here: Blinn-Phong's "
        "N.H still needs all of L + V. The schedules with more multipliers (`ii2`, "
        "`pipelined`) and the timing-closed forms gain nothing (their II is already what a "
        "skipped vector would free, or the decision comes after the freed slot), and the RTL "
        "refuses skip there with that reason.",
        "",
        f"Measured on `{short}` (`paper`'s arithmetic and schedule with skip): the frame's "
        "vectors through the bit-exact model, and every covered pixel through the RTL cycle "
        f"by cycle under Verilator (every light's vector and the view's), once with the "
        "lights culled and once with nothing culled; cycles per vector is the mean distance "
        "of two input transfers, no stalls.",
        "",
        "| scene | vectors skipped (frame) | unlit pixels | background | skipped in the RTL run "
        "| cycles / vector with skip | without | throughput gained | picture changed (levels) "
        "| RTL bit-exact |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in measured:
        k = r["skip"]
        out.append(f"| `{r['scene']}` | {k['frame_fraction']:.1%} | {k['unlit_pixels']:.1%} | "
                   f"{k['background']:.1%} | {k['fraction']:.1%} of {k['vectors']} | "
                   f"{k['cycles_per_vector']:.3f} | {k['cycles_per_vector_without_skip']:.3f} | "
                   f"{k['speedup'] - 1:+.1%} | {k['worst_levels_vs_without']} | "
                   f"{'yes' if k['bit_exact'] else 'NO'} |")
    out += ["", "The floor's light is above it everywhere: nothing to skip. The gain is the "
            "fraction of lights behind the surface, at most half the cycles of a skipped "
            "vector; `tangent-unit scene` puts these figures in `scene.json` under `skip` "
            "(`--skip-pixels`)."]
    return out


def _cell(text):
    """Text for a Markdown table cell (its pipes escaped)."""
    return text.replace("|", "\\|")


def _db(psnr):
    return "identical" if psnr is None else f"{psnr:.1f}"


def render_doc(rows, assets=None):
    """The Markdown of docs/scenes.md from :func:`measure`'s rows (and
    :func:`docs.generators.assets.measure_assets`' for the table of every asset)."""
    out = [
        "# Scenes",
        "",
        "<!-- generated by `python -m docs.generators.scenes > docs/scenes.md` (docs/regenerate.py "
        "runs it); tests/scenes/test_doc.py checks it -->",
        "",
        "The unit exists to light pixels, so it is judged on scenes: a mesh with a normal map, "
        "point lights and a camera, whose pixels give the (A, N) stream. `tangent-unit scene "
        f"--scene NAME|{path_metavar()} --config NAME -o DIR` renders one and writes:",
        "",
        "| file | what it is |",
        "|---|---|",
        *(f"| `{name}` | {_cell(what)} |" for name, what in FILES.items()),
        "",
        "This page measures the unit's own frame, with the map converted to it. Without "
        "`--config` the command renders in the asset's frame instead (`paper-asset`: the "
        "asset's own map, the frame difference carried per vertex), which serves mirrored and "
        "shared UVs: [assets.md](assets.md) measures every asset both ways, with mipmaps, "
        "the cost and why the barrel is the one left. Every asset, 512x512, PSNR (dB) / worst "
        "pixel / 99.9th percentile in levels against the classic render, before (`paper`, "
        "the converted map) and after (the asset's frame):",
        "",
        *(asset_table(assets) if assets is not None else []),
        "",
        "## How a picture is made",
        "",
        "- **Scenes** (`scenes/scene.py`, `scenes/gltf.py`): glTF 2.0 files, .glb or .gltf "
        "with its buffers and images beside it or in data: URIs, read with pygltflib "
        "(positions, normals, UVs, tangents with handedness, the normal texture through its "
        "`texCoord` and KHR_texture_transform, quantized and sparse accessors; every index "
        "and length checked, and a file that needs what this reader does not decode, Draco, "
        "meshopt, KTX2 or WebP, refused in one line naming the extension; a mesh without "
        "tangents gets MikkTSpace tangents from the NumPy port in `scenes/mikktspace.py`, "
        "with a warning), and the built-in ones below. A file's scene gets a camera and two "
        "point lights fitted to its bounds.",
        "- **Per-pixel streams** (`scenes/streams.py`, `scenes/raster.py`): a rasterizer in "
        "NumPy, perspective-correct: per covered pixel the interpolated, normalized normal N, "
        "the position, the UV, the tangent frame (T made orthogonal to N, B = w N x T), and "
        "the unit vectors L to each light and V to the camera. NumPy rather than moderngl "
        "on Mesa's software renderer: the unit's inputs are float64 vectors per pixel that "
        "the models take as arrays, a GPU pipeline would hand them back through float32 "
        "render targets, and it would add a native library, an EGL context and Debian "
        "packages to every machine for a frame that NumPy makes in under a second.",
        "- **Shading**: Blinn-Phong in tangent space, N.L and N.H of the map's normal with L "
        "and V brought into tangent space (i) the classic way, float64 T, B, N rows and a "
        "normalization, with the asset's map; (ii) float64 formula (9) and (iii) the "
        "bit-exact model of a configuration, with the map converted to the unit's frame; (iv) "
        "the RTL, cycle by cycle, on the whole frame (or a tile). A self-shadowing factor clip(4 N.L, 0, 1) of the "
        "geometric normal keeps the map from lighting a surface that faces away.",
        "- **The map in the unit's frame** (`scenes/convert.py`): the unit's implicit frame "
        "T = (Nz, 0, -Nx) R is not the MikkTSpace frame the map was baked in, so the map is "
        "re-baked: the mesh is rasterized in UV space and each texel's decoded normal is "
        "rotated from the interpolated MikkTSpace frame into the unit's frame of the same "
        "interpolated N, then re-encoded in 8 bits; texels within 4 rings of a UV island "
        "are converted with the island's frame carried out to them (the asset's own padding, "
        "converted).",
        "",
        "## The scenes",
        "",
        "| scene | what it is | triangles | map | \\|Ny\\| of the vertex normals | \\|Ny\\| of "
        "the pixels |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        vn, pn = r["vertex_ny"], r["pixel_ny"]
        out.append(f"| `{r['scene']}` | {_cell(r['what'])} | {r['triangles']} | "
                   f"{r['map'][1]}x{r['map'][0]} | {vn[0]:.4f}..{vn[1]:.4f} | "
                   f"{pn[0]:.4f}..{pn[1]:.4f} |")
    out += [
        "",
        f"## Each picture against the classic one ({DOC_SIZE}x{DOC_SIZE})",
        "",
        "PSNR over the covered pixels (dB) / the worst pixel's difference in 8-bit levels, "
        "both of the pictures rounded to levels. `formula` measures the conversion of the map "
        "alone (float64 throughout); each preset adds its own arithmetic.",
        "",
        "| scene | pixels | " + " | ".join(f"`{w}`" for w in ("formula", *DOC_PRESETS))
        + " |",
        "|---|---|" + "---|" * (1 + len(DOC_PRESETS)),
    ]
    for r in rows:
        cells = [f"{_db(p)} / {w}" for p, w in r["errors"].values()]
        out.append(f"| `{r['scene']}` | {r['pixels']} | " + " | ".join(cells) + " |")
    barrel = next(r for r in rows if r["scene"] == "barrel")
    runs = barrel["tile"]
    tile = runs["result"]
    out += [
        "",
        "Where the pictures part:",
        "",
        "- A normal that passes through the pole along a line (the barrel's rim tops, the "
        "torus's top and bottom rings, where Nx and Nz change sign) turns the unit's frame "
        "by half a turn across that line. The converted map holds each side in its own "
        "frame, and a bilinear lookup that straddles the line averages texels of opposite "
        "frames: a few pixels along the line are off, even in float64 (`formula`). On the "
        "barrel that is the worst pixel; the issue asked for at most 8 levels (the next "
        "section moves the pole off the line).",
        "- `paper` on the floor: every normal is exactly on the pole, where `paper`'s pole "
        "policy (`clamp`) outputs x = y = 0, so the light keeps only its N.L; `accurate` "
        "and `nxz` output the frame with azimuth 0 there (`axis`), the frame the map was "
        "converted to.",
        "- Near the pole the fixed-point inputs' rounding turns the frame fast (docs/budget.md):"
        " the sphere's and torus's polar pixels.",
        "",
        f"The heat map (`heat.png`) shows |model - classic| from black (0) to white "
        f"({HEAT_LIMIT} levels or more).",
        "",
        *_axes_section(rows),
        "## Fitting the unit to the scene",
        "",
        f"`tangent-unit fit --scene NAME|{path_metavar()} [--budget LEVELS|paper] [-o "
        "FILE.json] [--json]` (`scenes/fit.py`) first chooses the cure the UVs need "
        "(`scenes/uvs.py`: where shared or mirrored UVs give texels to surfaces whose frames "
        "disagree, no converted map serves them and the fit carries the asset's frame, "
        "[assets.md](assets.md); on the scenes below the converted map serves), then the "
        "reference axis from the pixels (the axis "
        f"with the least \\|N\\| along it at the {POLE_QUANTILE:.1%} quantile of the covered "
        "pixels; y on a tie) and then the cheapest ROM, in bits, and the narrowest Axyz and "
        "numerators whose picture, against the classic one, is no farther than float64 "
        "formula (9)'s with the same converted map by more than the budget: every pixel "
        f"within LEVELS before rounding (default {DEFAULT_BUDGET}), or with `paper`, no pixel "
        "and no root-mean-square further than `paper`'s own picture. The candidates keep paper's datapath, five multipliers and "
        "Figure 2's schedule, with a uniform or segmented minimax ROM of 16 to 4096 words, "
        "and the `axis` pole policy. It saves the configuration; `tangent-unit scene "
        "--config FILE.json` renders it, with its RTL tile. `--json` adds `dsp` and `lut` "
        "from `tangent-unit synth`'s flow. `--jobs N` (or `--scheduler tcp://HOST:PORT`) "
        "searches the candidates' (depth, index) pairs N at a time on worker processes (or "
        "a Dask cluster's workers), each with its own copy of the picture's judge; the choice "
        "is the one-at-a-time search's (the README's sweeps section says when that pays).",
        "",
        "| scene | budget | axis (\\|N\\| at the quantile: x / y / z) | ROM | ROM bits (paper "
        "16384) | Axyz, numerators | worst / rms excess over (9)'s, levels (paper's) | "
        "against classic: PSNR / worst (paper's) |",
        "|---|---|---|---|---|---|---|---|",
        *_fit_rows(rows),
        "",
        *_fit_note(barrel),
        "",
        "## Skipping what a scene does not need",
        "",
        *_skip_section(rows),
        "",
        "## The RTL on the whole frame",
        "",
        f"`barrel`, `paper`, the whole {DOC_SIZE}x{DOC_SIZE} frame through the exported "
        f"Verilog under Verilator (`sim/rtl_run.py`): {int(tile.keep.sum())} pixels, "
        f"{tile.vectors} vectors (two lights and the view per pixel) in {tile.cycles} cycles, "
        f"{tile.mismatches} outputs different from the bit-exact model, the RTL's picture "
        f"{tile.worst_levels} levels from the model's. `tangent-unit scene` runs the whole "
        f"frame by default where Verilator is installed, its build cached under the digest of "
        f"the Verilog, the bench and the tools (`$TANGENT_UNIT_VERILATOR_CACHE`, else "
        f"`~/.cache/tangent-unit/verilator`; a second frame of the same hardware builds "
        f"nothing). Without Verilator, or with `--rtl-sim amaranth`, the Amaranth design runs "
        f"under Amaranth's simulator, about a thousand times slower a cycle: a 64x64 tile "
        f"(`--rtl-tile`) and {SKIP_PIXELS} pixels for the skip figures (`--skip-pixels`).",
        "",
        TIME_HEADING,
        "",
        f"Seconds on this machine ({platform.machine()}, Python "
        f"{platform.python_version()}, NumPy {np.__version__}; shared, so they vary). A frame "
        f"is the rasterization, the bit-exact model on every pixel's vectors, the map lookups "
        f"and the shading; the map's conversion is made once per asset and cached on disk "
        f"under the digest of the mesh, its map, the axis and the conversion's code "
        f"(`scenes/mapcache.py`; `$TANGENT_UNIT_MAP_CACHE`, else `~/.cache/tangent-unit/maps`)"
        f", so a frame of an asset seen before adds only the read.",
        "",
        "| scene | convert the map | read it from the cache | "
        + " | ".join(f"frame `{p}`" for p in DOC_PRESETS) + " |",
        "|---|---|---|" + "---|" * len(DOC_PRESETS),
    ]
    for r in rows:
        s = r["seconds"]
        out.append(f"| `{r['scene']}` | {s['convert']:.2f} | {s['cached']:.2f} | "
                   + " | ".join(f"{s[p]:.2f}" for p in DOC_PRESETS) + " |")
    s = barrel["seconds"]
    out += ["", f"The barrel at {DOC_SIZE}x{DOC_SIZE} through `paper`'s bit-exact model, end "
            f"to end (the bar is 5 s): {s['paper'] + s['cached']:.2f} s with the map read from "
            f"the cache, {s['paper'] + s['convert']:.2f} s with a fresh conversion.", "",
            f"Its whole frame through the RTL ({tile.vectors} vectors, {tile.cycles} cycles) "
            f"under Verilator: {runs['seconds']['cold']:.2f} s with the build made (cold), "
            f"{runs['seconds']['cached']:.2f} s with it cached; a {DOC_TILE}x{DOC_TILE} tile "
            f"({runs['tile'].vectors} vectors) under Amaranth's simulator: "
            f"{runs['seconds']['amaranth']:.2f} s."]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    sys.stdout.write(render_doc(measure(), measure_assets()))
