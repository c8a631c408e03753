"""``tangent-unit scene``'s work: render a scene every way, measure each against the classic
picture, run a tile through the RTL, and write the pictures and ``scene.json``."""

import contextlib
import json
import os
import time

import numpy as np

from tangent_unit.models.axes import AXES, axis_index
from tangent_unit.models.fixed_model import encode_inputs, transform_codes
from tangent_unit.models.flags import Flag, in_asset_frame
from tangent_unit.models.files import atomic_write_many, output_directory
from tangent_unit.sim.rtl_run import simulator_label
from .images import HEAT_LIMIT, heat_map, png_bytes
from .mapcache import cached_normal_map
from .render import image_error, render
from .rtl_tile import rtl_tile
from .shading import asset_codes, to_levels
from .skip import SKIP_PIXELS, skip_figures, skip_partner
from .uvs import uv_report

__all__ = ["scene_summary", "write_scene", "level_difference", "percentile_levels", "FILES"]

#: What ``write_scene`` writes into its folder, and what each file is.
FILES = {
    "classic.png": "(i) the classic TBN path, float64, with the asset's own normal map",
    "formula.png": "(ii) float64 formula (9) with the map converted to the unit's frame",
    "model.png": "(iii) the bit-exact model of the configuration: the converted map, or in the "
                 "asset's frame the asset's own map",
    "heat.png": f"|model - classic| per pixel on a black-red-yellow-white ramp, white at "
                f"{HEAT_LIMIT} levels or more; dark blue: no surface",
    "rtl-tile.png": "(iv) the tile (or the whole frame) run through the RTL, shaded from its "
                    "own outputs",
    "normal-map-unit.png": "the normal map converted to the unit's frame",
    "scene.json": "the measurements",
}


def level_difference(values, reference):
    """|values - reference| per pixel in 8-bit levels, both rounded to levels first."""
    return np.abs(to_levels(values).astype(np.int64) - to_levels(reference).astype(np.int64))


def percentile_levels(values, reference, q):
    """The ``q``-th percentile of the pixels' differences in 8-bit levels."""
    diff = level_difference(values, reference)
    return float(np.percentile(diff, q)) if len(diff) else 0.0


def _error(values, reference):
    psnr, worst = image_error(values, reference)
    return {"psnr_db": None if psnr is None else round(psnr, 3), "worst_levels": worst}


def scene_summary(scene, config, *, size=512, tile=64, cache_dir=None, use_cache=True,
                  skip_pixels=SKIP_PIXELS, simulator="amaranth"):
    """Render and measure; returns ``(summary dict, frame, tile result or None)``. The map
    converted for the configuration's axis is read from the map cache where it is there
    (:mod:`scenes.mapcache`). The RTL runs a ``tile`` x ``tile`` square (the whole frame
    where ``tile`` is ``size``; none where 0) under ``simulator`` (``"verilator"`` or
    ``"amaranth"``: :func:`sim.rtl_run.run_rtl`). The run-time skip figures
    (:func:`scenes.skip.skip_figures`) are measured on ``skip_pixels`` of the frame's pixels
    (none where 0), under the same simulator."""
    asset = in_asset_frame(config)
    # The converted map is for the unit frame's pictures (formula.png); a configuration in
    # the asset's frame lights the asset's own map.
    cached = cached_normal_map(scene.mesh, axis="y" if asset else config.axis,
                               cache_dir=cache_dir, use_cache=use_cache)
    partner = [c for c in skip_partner(config)
               if not isinstance(c, ValueError) and c.name != config.name]
    frame = render(scene, [config, *partner], size=size, converted=cached.converted)
    classic = frame.values["classic"]
    streams = frame.streams
    ny = np.abs(streams.normal[:, axis_index(config.axis)])
    summary = {
        "scene": scene.name,
        "config": config.name,
        "configuration": config.to_dict(),
        "size": size,
        "pixels": int(len(streams.pixels)),
        **_error(frame.values[config.name], classic),
        "p99_9_levels": percentile_levels(frame.values[config.name], classic, 99.9),
        "formula": _error(frame.values["formula"], classic),
        "ny_range": [round(float(ny.min()), 4), round(float(ny.max()), 4)] if len(ny) else None,
        "axis": config.axis,
        "uvs": uv_report(scene.mesh),
        "seconds": {"convert": round(cached.seconds, 3), "convert_cached": cached.hit,
                    "frame": round(frame.seconds[config.name], 3)},
    }
    if asset:
        frames = frame.frames
        axes = frames.axes[streams.triangle]
        summary["axis"] = "per triangle"
        summary["ny_range"] = None
        summary["formula_asset"] = _error(frame.values["formula-asset"], classic)
        summary["asset_frame"] = {
            "triangles": {a: int(np.count_nonzero(frames.axes == k)) for k, a in enumerate(AXES)},
            "pixels": {a: int(np.count_nonzero(axes == k)) for k, a in enumerate(AXES)},
            "vertices": int(len(scene.mesh.positions)),
            "vertices_split_by_axis": frames.vertices,
            "worst_interpolation_degrees": round(float(np.degrees(frames.error.max())), 3)
            if len(frames.error) else 0.0,
        }
        summary["seconds"]["frames"] = round(frame.seconds["frames"], 3)
    result = None
    if tile:
        started = time.perf_counter()
        result = rtl_tile(scene, frame, config, size=tile, simulator=simulator)
        c, r, s = result.region
        summary["seconds"]["rtl"] = round(time.perf_counter() - started, 3)
        summary["rtl"] = {"simulator": simulator_label(simulator),
                          "whole_frame": s == size,
                          "builds_cached": list(result.builds),
                          "tile": {"column": c, "row": r, "size": s},
                          "pixels": int(result.keep.sum()), "vectors": result.vectors,
                          "cycles": result.cycles, "mismatches": result.mismatches,
                          "bit_exact": result.mismatches == 0,
                          "worst_levels_vs_model": result.worst_levels}
    if skip_pixels:
        started = time.perf_counter()
        summary["skip"] = skip_figures(frame, config, pixels=skip_pixels, simulator=simulator)
        summary["seconds"]["skip"] = round(time.perf_counter() - started, 3)
    summary["pole_pixels"], summary["warnings"] = _pole(streams, config, frame.frames)
    return summary, frame, result


def _pole(streams, config, frames):
    """The fraction of the covered pixels whose N the unit answers by its pole policy (flag
    POLE), and the warnings it calls for: ``clamp`` there outputs x = y = 0 (a flat y-up
    face lit by its N.L alone)."""
    if not len(streams.pixels):
        return 0.0, []
    if frames is None:
        _, n, _ = encode_inputs(np.concatenate([streams.normal, streams.normal], axis=1),
                                config)
        flags = transform_codes(n, n, config).flags
    else:
        # Each triangle about its own axis: the first light's vectors, one a pixel.
        flags = np.zeros(len(streams.pixels), dtype=np.int64)
        for axis_config, rows, a, n, codes in asset_codes(streams, config, frames):
            keep = rows < len(streams.pixels)
            flags[rows[keep]] = transform_codes(a[keep], n[keep], axis_config,
                                                frame=codes[keep]).flags
    share = float(np.mean((flags & int(Flag.POLE)) != 0))
    warnings = []
    if share and config.pole_policy == "clamp":
        warnings.append(f"{share:.1%} of the pixels have N on the pole of the reference axis "
                        f"of {config.name}, where its `clamp` pole policy outputs x = y = 0 "
                        f"(lit by N.L alone); the `axis` pole policy or the asset's frame "
                        f"(`paper-asset`) lights them")
    return round(share, 5), warnings


def write_scene(scene, config, output, *, size=512, tile=64, cache_dir=None, use_cache=True,
                skip_pixels=SKIP_PIXELS, simulator="amaranth"):
    """Write :data:`FILES` into the folder ``output`` (made if missing; every file through a
    temporary name, none written unless all could be made). Returns the summary."""
    summary, frame, result = scene_summary(scene, config, size=size, tile=tile,
                                           cache_dir=cache_dir, use_cache=use_cache,
                                           skip_pixels=skip_pixels, simulator=simulator)
    classic, model = frame.image("classic"), frame.image(config.name)
    covered = np.zeros(size * size, dtype=bool)
    covered[frame.streams.pixels] = True
    files = {
        "classic.png": png_bytes(classic),
        "formula.png": png_bytes(frame.image("formula")),
        "model.png": png_bytes(model),
        "heat.png": png_bytes(heat_map(model, classic, covered.reshape(size, size))),
        "normal-map-unit.png": png_bytes(frame.converted.texels),
    }
    if result is not None:
        c, r, s = result.region
        picture = model.copy().reshape(-1)
        pixels = frame.streams.pixels[result.keep]
        picture[pixels] = to_levels(result.values)
        files["rtl-tile.png"] = png_bytes(picture.reshape(size, size)[r:r + s, c:c + s])
    files["scene.json"] = json.dumps(summary, indent=2) + "\n"
    with output_directory(output) as folder:
        atomic_write_many({os.path.join(folder, name): data for name, data in files.items()})
        # An earlier run's picture that this run does not make (its RTL tile, say) would be
        # read as this run's: it goes. Nothing but the scene's own names is touched.
        for name in set(FILES) - files.keys():
            with contextlib.suppress(FileNotFoundError):
                os.remove(os.path.join(folder, name))
    return summary
