"""docs/assets.md: every asset's picture through the unit against the classic one, with the
map converted to the unit's frame (before) and with the asset's own map in the asset's frame
(after, :mod:`scenes.frames`), beside the cotangent frame of renderers without stored
tangents (:mod:`scenes.cotangent`). ``python -m docs.generators.assets > docs/assets.md``."""

from dataclasses import replace
import platform
import sys
import time
import warnings

import numpy as np

from tangent_unit.models.config import preset
from tangent_unit.scenes.cotangent import cotangent_vectors
from tangent_unit.scenes.cost import cost_table
from tangent_unit.scenes.frames import asset_frames, pixel_angle_error
from tangent_unit.scenes.gltf import SceneWarning
from tangent_unit.scenes.refine import DEFAULT_ROUNDS, DEFAULT_SPREAD, DEFAULT_TWIST, refine_mesh
from tangent_unit.scenes.recommend import ASSET_CONFIGS, BEST, RECOMMENDED
from tangent_unit.scenes.mipmap import trilinear_normals
from tangent_unit.scenes.render import image_error, render, shade
from tangent_unit.scenes.report import level_difference, percentile_levels
from tangent_unit.scenes.scene import KHRONOS, SCENES, load_scene
from tangent_unit.scenes.shading import (asset_model_vectors, blinn_phong, classic_vectors,
                                         model_vectors)
from tangent_unit.scenes.streams import pixel_streams

__all__ = ["ASSETS", "measure_assets", "asset_table", "render_assets_doc",
           "ASSET_TIME_HEADING"]

#: Every asset measured: the Khronos tests, then the built-in scenes.
ASSETS = (*KHRONOS, *SCENES)
SIZE = 512
ASSET_TIME_HEADING = "## Time"


def _scene(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SceneWarning)     # NormalTangentTest: MikkTSpace
        return load_scene(str(KHRONOS[name]) if name in KHRONOS else name)


def _figures(values, classic):
    psnr, worst = image_error(values, classic)
    return {"psnr": psnr, "worst": worst, "p999": percentile_levels(values, classic, 99.9)}


def measure_assets():
    """One dict per asset of :data:`ASSETS` (and the barrel with its bevels split)."""
    configs = [preset("paper"), *(preset(n) for n in ASSET_CONFIGS)]
    rows = []
    for name in ASSETS:
        scene = _scene(name)
        frame = render(scene, configs, size=SIZE)
        classic = frame.values["classic"]
        start = time.perf_counter()
        cot = shade(scene, frame.streams, cotangent_vectors(scene, frame.streams),
                    scene.mesh.normal_map, scale=scene.mesh.normal_scale)
        seconds = dict(frame.seconds, cotangent=time.perf_counter() - start)
        mips = _mipmapped(scene, frame, configs)
        rows.append({
            "asset": name, "triangles": len(scene.mesh.triangles),
            "worst_angle": float(frame.frames.error.max()),
            "median_angle": float(np.median(pixel_angle_error(frame.frames, frame.streams))),
            "one_level": _share(frame.values[RECOMMENDED], classic),
            "vertices": len(scene.mesh.positions), "split_vertices": frame.frames.vertices,
            "pixels": len(frame.streams.pixels),
            "ways": {way: _figures(frame.values[way], classic)
                     for way in ("paper", "formula-asset", *ASSET_CONFIGS)},
            "cotangent": _figures(cot, classic), "seconds": seconds, "mips": mips,
        })
        if name == "barrel":
            rows.append(_refined(scene, classic, configs[1:]))
    return rows


def _mipmapped(scene, frame, configs):
    """With trilinear lookups of each map's mip chain: ``paper`` with the converted map and
    each asset-frame configuration with the asset's map, against the classic picture with
    the asset's map mipmapped the same way."""
    streams, mesh = frame.streams, scene.mesh
    own = trilinear_normals(scene, streams, mesh.normal_map, scale=mesh.normal_scale)
    converted = trilinear_normals(scene, streams, frame.converted.texels)

    def lit(normals, vectors):
        return blinn_phong(normals, *vectors, scene.intensities)

    classic = lit(own, classic_vectors(streams))
    out = {"paper": _figures(lit(converted, model_vectors(streams, configs[0])), classic)}
    for config in configs[1:]:
        out[config.name] = _figures(
            lit(own, asset_model_vectors(streams, config, frame.frames)), classic)
    return out


def _refined(scene, classic, configs):
    """The barrel with its fast-turning edges split (:func:`scenes.refine.refine_mesh`)."""
    mesh = refine_mesh(scene.mesh)
    split = replace(scene, mesh=mesh)
    streams = pixel_streams(split, SIZE, SIZE)
    frames = asset_frames(mesh)
    ways, shares = {}, {}
    for config in configs:
        values = shade(split, streams, asset_model_vectors(streams, config, frames),
                       mesh.normal_map, scale=mesh.normal_scale)
        ways[config.name] = _figures(values, classic)
        shares[config.name] = _share(values, classic)
    return {"asset": f"barrel, edges split ({DEFAULT_ROUNDS} rounds)",
            "worst_angle": float(frames.error.max()),
            "median_angle": float(np.median(pixel_angle_error(frames, streams))),
            "one_level": shares[RECOMMENDED],
            "triangles": len(mesh.triangles), "vertices": len(mesh.positions),
            "split_vertices": frames.vertices, "pixels": len(streams.pixels), "ways": ways,
            "cotangent": None, "seconds": None, "mips": None}


def _share(values, classic):
    """The fraction of the pixels 1 level or more from the classic picture."""
    return float(np.mean(level_difference(values, classic) >= 1)) if len(values) else 0.0


def _cell(f):
    if f is None:
        return "-"
    db = "equal" if f["psnr"] is None else f"{f['psnr']:.1f}"
    return f"{db} / {f['worst']} / {f['p999']:g}"


def asset_table(rows):
    """The before-and-after table of every asset (Markdown lines): PSNR / worst / 99.9th
    percentile against the classic picture, each way."""
    out = ["| asset | triangles | vertices (split by axis) | pixels | before: `paper` | "
           "`formula-asset` | " + " | ".join(f"`{n}`" for n in ASSET_CONFIGS) + " | cotangent |",
           "|---|---|---|---|---|---|" + "---|" * len(ASSET_CONFIGS) + "---|"]
    for r in rows:
        w = r["ways"]
        out.append(f"| {r['asset']} | {r['triangles']} | {r['vertices']} "
                   f"({r['split_vertices']}) | {r['pixels']} | {_cell(w.get('paper'))} | "
                   f"{_cell(w.get('formula-asset'))} | "
                   + " | ".join(_cell(w.get(n)) for n in ASSET_CONFIGS)
                   + f" | {_cell(r['cotangent'])} |")
    return out


def render_assets_doc(rows):
    """The Markdown of docs/assets.md from :func:`measure_assets`' rows."""
    recommended, best = preset(RECOMMENDED), preset(BEST)
    out = [
        "# Real assets",
        "",
        "<!-- generated by `python -m docs.generators.assets > docs/assets.md` (docs/regenerate.py "
        "runs it); tests/scenes/test_asset_doc.py checks it -->",
        "",
        "Each asset at 512x512 against the classic render (float64 T, B, N rows of the "
        "interpolated MikkTSpace frame and a normalization, the asset's own map): PSNR (dB) / "
        "worst pixel / 99.9th percentile of the pixels, in 8-bit levels.",
        "",
        "- **before**: `paper` with the map converted to the unit's frame (what "
        "`tangent-unit scene --config paper` renders). A texel holds one value, but where "
        "UVs are mirrored or shared it serves surfaces whose unit frame differs from their "
        "MikkTSpace frame by different rotations: no converted value serves them all.",
        "- **after**: the asset's own map, the frame difference carried per vertex "
        "(`scenes/frames.py`): each triangle about its own reference axis (the one about "
        "which the interpolated angle follows the true one best), each corner's cosine and "
        "sine of the asset's tangent about N in the unit's frame and the handedness sign, "
        "interpolated perspective-correct, renormalized, rounded to `frame_format` (s1.9) "
        "and rotated by the unit (`frame: \"asset\"`: four products). `formula-asset` is "
        "the same in float64; "
        f"`{recommended.name}` is what `tangent-unit scene` renders without `--config`.",
        "- **cotangent**: Schueler's cotangent frame from screen-space derivatives of "
        "position and UV (renderers that store no tangents; float64, `scenes/cotangent.py`), "
        "with the asset's map.",
        "",
        *asset_table(rows),
    ]
    plain = [r for r in rows if r["seconds"] is not None]
    out += [
        "",
        "## With mipmaps",
        "",
        "A renderer samples a minified map from its mip chain: trilinear filtering at each "
        "pixel's level of detail (from the exact screen-space derivatives of its UV, "
        "`scenes/mipmap.py`), each level the 2 x 2 average of the one below. The mips of a "
        "converted map average texels converted with different frames; the asset's own map "
        "averages one frame's. Against the classic picture with the asset's map mipmapped "
        "the same way:",
        "",
        "| asset | before: `paper`, converted map | "
        + " | ".join(f"`{n}`" for n in ASSET_CONFIGS) + " |",
        "|---|---|" + "---|" * len(ASSET_CONFIGS),
    ]
    for r in plain:
        m = r["mips"]
        out.append(f"| {r['asset']} | {_cell(m['paper'])} | "
                   + " | ".join(_cell(m[n]) for n in ASSET_CONFIGS) + " |")
    barrel = next(r for r in rows if r["asset"] == "barrel")
    split = next(r for r in rows if r["asset"].startswith("barrel,"))
    sphere = next(r for r in rows if r["asset"] == "sphere")
    out += [
        "",
        "## Cost",
        "",
        "Per vertex, per pixel and per vector, beside what every way needs (the position, the "
        "normal and the UV per vertex; N interpolated and normalized per pixel). A pixel "
        "here sends 3 vectors (two lights and the view). Counted from the code: the "
        "classic frame and the asset frame's renormalization in `scenes/frame_cost.py`, the "
        "vectors from the datapath graphs and the classic transform "
        "(`models.opcount.count_classic_ops`), the cotangent frame in `scenes/cotangent.py` "
        "(its 10 screen-space differences of position and UV counted as additions); a "
        "reciprocal square root counts once.",
        "",
        *cost_table(3),
        "",
        f"- `{recommended.name}`: {recommended.multipliers} multipliers, as `paper`, the four "
        "products of the rotation in Figure 2's idle slots (12 of 20 at II = 4, against "
        "paper's 8); inputs: A and N (6) and fc, fs in s1.9 and the bit fw (3 more), and "
        "the triangle's axis (2 bits: the driver permutes A and N, or a 3:1 multiplexer on "
        "each of the six inputs). Per vertex: one angle (cosine and sine) and a sign where "
        "TBN stores three tangent components and a sign; a vertex shared by triangles of "
        "different axes is stored once per axis (the vertices column). Per pixel: the "
        "two interpolated values renormalized (one reciprocal square root, as the figures "
        "above are made) and no T, B or normalization of the output.",
        f"- `{best.name}`: `floor`'s arithmetic with the rotation, {best.multipliers} "
        "multipliers at II = 2.",
        "- The barrel: its rim tops are right-angle bevels whose vertex normals turn by "
        "87-89 degrees across one triangle, and its other triangles are large and smoothly "
        "shaded under a map of sharp grooves. The interpolated angle is a first-order "
        "approximation of the classic path's frame (the interpolated tangent made orthogonal "
        "to the interpolated normal): up to "
        f"{np.degrees(barrel['worst_angle']):.1f} degrees off inside a bevel triangle, "
        f"{np.degrees(barrel['median_angle']):.2f} degrees at the median pixel (the sphere: "
        f"{np.degrees(sphere['median_angle']):.3f}), which the grooves turn into 1-level "
        f"differences on {barrel['one_level']:.1%} of the pixels. Splitting every edge along "
        f"which the normal turns by more than {np.degrees(DEFAULT_SPREAD):.0f} degrees or the "
        f"frame angle by more than {np.degrees(DEFAULT_TWIST):.0f} ({DEFAULT_ROUNDS} rounds, "
        "midpoints carrying the linear attributes, so that the classic picture is unchanged) "
        f"takes the barrel from {barrel['triangles']} to {split['triangles']} triangles and "
        f"its worst pixel from {barrel['ways'][RECOMMENDED]['worst']} to "
        f"{split['ways'][RECOMMENDED]['worst']} levels (the row above: "
        f"{np.degrees(split['median_angle']):.2f} degrees at the median pixel, "
        f"{split['one_level']:.1%} of the pixels 1 level or more off): the one asset left "
        "outside the bar of 60 dB and 4 levels. Without mipmaps the barrel's converted map "
        f"is the closer picture ({_cell(barrel['ways']['paper'])} against "
        f"{_cell(barrel['ways'][RECOMMENDED])}); with them, as a renderer samples, the "
        f"asset's frame is ({_cell(barrel['mips'][RECOMMENDED])} against "
        f"{_cell(barrel['mips']['paper'])}), so `{recommended.name}` stays the recommendation "
        "there too.",
        "",
        ASSET_TIME_HEADING,
        "",
        f"Seconds on this machine ({platform.machine()}, Python {platform.python_version()}, "
        f"NumPy {np.__version__}; shared, so they vary) for a 512x512 frame (rasterization, "
        "the model on every pixel's vectors, lookups and shading), and for the cotangent "
        "frame's vectors and shading.",
        "",
        "| asset | " + " | ".join(f"`{n}`" for n in ("paper", *ASSET_CONFIGS))
        + " | axes and corner angles | cotangent |",
        "|---|" + "---|" * (len(ASSET_CONFIGS) + 3),
    ]
    for r in plain:
        s = r["seconds"]
        out.append(f"| {r['asset']} | " + " | ".join(f"{s[n]:.2f}" for n in
                                                      ("paper", *ASSET_CONFIGS))
                   + f" | {s['frames']:.2f} | {s['cotangent']:.2f} |")
    return "\n".join(out) + "\n"


def main():
    sys.stdout.write(render_assets_doc(measure_assets()))


if __name__ == "__main__":
    main()
