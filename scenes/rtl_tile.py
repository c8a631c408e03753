"""(iv): a tile of a scene's pixels (or the whole frame) through the RTL itself, cycle by
cycle (the exported Verilog under Verilator, or the Amaranth design under Amaranth's
simulator: :func:`sim.rtl_run.run_rtl`), checked bit for bit against the bit-exact model, and
shaded from the RTL's own outputs."""

from dataclasses import dataclass

import numpy as np

from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.flags import in_asset_frame
from tangent_unit.sim.rtl_run import rtl_simulator, run_rtl
from .render import shade
from .shading import asset_codes, cull_bits, to_levels, unit_codes
from .skip import SKIP_PIXELS, stream_rate

__all__ = ["TileResult", "tile_region", "rtl_tile", "rtl_defaults", "AMARANTH_TILE"]

#: The tile's side under Amaranth's simulator (about 7 s on the barrel).
AMARANTH_TILE = 64


def rtl_defaults(simulator, size):
    """The RTL tile and the skip figures' pixels a scene of ``size`` x ``size`` runs by
    default under ``simulator``: under Verilator the whole frame and every pixel, under
    Amaranth's simulator (a thousand times slower a cycle) :data:`AMARANTH_TILE` and
    :data:`~scenes.skip.SKIP_PIXELS`, each at most the picture. Returns ``(tile, pixels)``."""
    if rtl_simulator(simulator).whole_frame:
        return size, size * size
    return min(AMARANTH_TILE, size), min(SKIP_PIXELS, size * size)


@dataclass(frozen=True)
class TileResult:
    """Attributes
    ----------
    region : (column, row, size) of the square tile in the picture
    keep : (k,) bool, the frame's covered pixels that lie in the tile
    values : (j,) float64, the tile's covered pixels shaded from the RTL's outputs
    vectors : int, vectors the RTL transformed (each light's and the view's, per pixel)
    cycles : int, clock cycles the simulation ran (no stalls)
    cycles_per_vector : float, the mean distance of two input transfers (the steady rate)
    simulator : str, ``"verilator"`` or ``"amaranth"``
    builds : list of bool, for each Verilator run, whether its build came from the cache
    skipped : int, vectors that took the short path of run-time skip (flag SKIP)
    mismatches : int, outputs that differ from the bit-exact model (or are missing)
    worst_levels : int, the largest difference of the tile's picture from the model's
    """

    region: tuple
    keep: np.ndarray
    values: np.ndarray
    vectors: int
    cycles: int
    cycles_per_vector: float
    skipped: int
    mismatches: int
    worst_levels: int
    simulator: str = "amaranth"
    builds: tuple = ()


def tile_region(streams, size):
    """The ``size`` x ``size`` square centred on the covered pixels' centroid, inside the
    picture: (column, row, size)."""
    size = min(size, streams.width, streams.height)
    rows, cols = np.divmod(streams.pixels, streams.width)
    c = int(np.clip(round(cols.mean()) - size // 2, 0, streams.width - size))
    r = int(np.clip(round(rows.mean()) - size // 2, 0, streams.height - size))
    return c, r, size


def rtl_tile(scene, frame, config, *, size=64, cull=True, simulator="amaranth", cache_dir=None):
    """Run the tile's (A, N) stream through the RTL of ``config`` under ``simulator``
    (:data:`sim.rtl_run.RTL_SIMULATORS`; a ``size`` of the picture's side: the whole frame)
    and shade it (with run-time skip, the lights culled where ``cull``:
    :func:`~scenes.shading.cull_bits`; else nothing culled). ``cache_dir``: Verilator's
    build cache (default :func:`sim.verilator.default_cache_dir`).

    Returns
    -------
    TileResult
    """
    streams = frame.streams
    c, r, size = tile_region(streams, size)
    rows, cols = np.divmod(streams.pixels, streams.width)
    keep = (rows >= r) & (rows < r + size) & (cols >= c) & (cols < c + size)
    tile = streams.select(keep)
    m = len(tile.lights)
    bits = None
    if config.skip != "none":
        bits = cull_bits(tile) if cull else np.zeros((m + 1) * len(tile.pixels), np.int64)
    if in_asset_frame(config):
        # One run per reference axis the tile's triangles use (the driver permutes A, N).
        runs = asset_codes(tile, config, frame.frames)
    else:
        runs = [(config, np.arange((m + 1) * len(tile.pixels)), *unit_codes(tile, config),
                 None)]
    codes = np.zeros(((m + 1) * len(tile.pixels), 3), dtype=np.int64)
    mismatches = cycles = skipped = 0
    rates, builds = [], []
    for run_config, rows, a_codes, n_codes, frame_codes in runs:
        run_bits = None if bits is None else bits[rows]
        result, run = run_rtl(a_codes, n_codes, run_config, simulator=simulator,
                              cull=run_bits, frame=frame_codes, cache_dir=cache_dir)
        if run is not None:
            builds.append(run.build_cached)
        expected = transform_codes(a_codes, n_codes, run_config, cull=run_bits,
                                   frame=frame_codes).codes
        got = np.zeros_like(expected)
        arrived = result.indices >= 0
        got[result.indices[arrived]] = result.codes[arrived]
        mismatches += len(result.mismatches) + int(
            (got != expected).any(axis=1).sum() if not result.mismatches else 0)
        codes[rows] = got
        cycles += result.cycles
        rate, run_skipped = stream_rate(result)
        rates.append((rate, len(rows)))
        skipped += run_skipped
    rate = (sum(r * k for r, k in rates) / sum(k for _, k in rates)) if rates else float("nan")
    out = config.out_format.decode(codes)
    k = len(tile.pixels)
    texels, scale = ((scene.mesh.normal_map, scene.mesh.normal_scale)
                     if in_asset_frame(config) else (frame.converted.texels, 1.0))
    values = shade(scene, tile, (out[:m * k].reshape(m, k, 3), out[m * k:]), texels,
                   scale=scale)
    model = frame.values[config.name][keep]
    worst = int(np.abs(to_levels(values).astype(np.int64) - to_levels(model)).max()) if k else 0
    return TileResult(region=(c, r, size), keep=keep, values=values, vectors=len(codes),
                      cycles=cycles, cycles_per_vector=rate, skipped=skipped,
                      mismatches=mismatches, worst_levels=worst, simulator=simulator,
                      builds=tuple(builds))
