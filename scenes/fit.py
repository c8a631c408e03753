"""Fit the unit to a scene: the cure its UVs need, the reference axis its pixels keep far from
the pole, and the cheapest ROM and widths whose picture stays within a budget of the exact
one, judged against the classic picture the user sees.

What a scene needs is measured on its own pixels:

- **The cure** (:func:`scenes.uvs.uv_report`): where texels are claimed by surfaces whose
  rotations into the unit's frame disagree (shared or mirrored UVs), no converted map serves
  them, and the fit carries the asset's frame instead (``Config.frame = "asset"``,
  :mod:`scenes.frames`: the asset's own map, each triangle about its own axis); elsewhere
  it keeps the converted map, which costs the unit nothing.
- **The axis** (``Config.axis``): the one whose normals stay farthest from its pole, judged
  on the covered pixels (not the vertices: interpolation carries normals where no vertex
  is): the least |N_axis| at the :data:`POLE_QUANTILE` of the pixels, the paper's y where
  two tie.
- **The accuracy the image needs**, against the classic picture: every covered pixel's
  shaded value through the bit-exact model no more than ``budget`` 8-bit levels (before
  rounding to levels) farther from the classic picture than the same pixel through float64
  formula (9) of the same cure (the converted map, or the asset's frame), so the unit adds at
  most that to what the user sees (by default :data:`DEFAULT_BUDGET`, half a level).
- **The cost**: ROM bits (entries times word width) first, then the intermediates' widths.
  The candidates are the paper's datapath, multipliers and schedule with the ROM changed:
  uniform or segmented index, 16 to 4096 entries, minimax values, the fewest integer bits
  that hold them and 4 to 12 fraction bits, the ``axis`` pole policy (exact on the pole,
  where the map was converted in the frame with azimuth 0); on the paper's s1.14 widths
  first, and where none meets the budget (the input rounding's floor near the pole), on
  wider inputs, outputs and intermediates, a bit at a time up to s1.16; then narrower Axyz
  and numerators where the budget still holds. Each candidate is run on every pixel (the
  fraction bits by bisection), and the first that meets the budget in cost order wins.
"""

from dataclasses import dataclass
import math
import time

import numpy as np

from tangent_unit.jobs import Job, Sweep
from tangent_unit.models.axes import AXES, axis_index
from tangent_unit.models.config import preset
from tangent_unit.models.fixed import FixedFormat
from tangent_unit.models.families.formula9.rom import rom_address
from .frames import asset_frames, pixel_frames
from .mapcache import cached_normal_map
from .mesh import decode_normal_map
from .render import image_error
from .shading import (asset_formula_vectors, asset_model_vectors, blinn_phong,
                      classic_vectors, formula_vectors, model_vectors)
from .streams import pixel_streams
from .texture import sample_bilinear
from .uvs import uv_report

__all__ = ["POLE_QUANTILE", "DEFAULT_BUDGET", "FitResult", "choose_axis", "fit_scene",
           "rom_bits", "ROM_ENTRIES", "ROM_FRACTION_BITS"]

#: The axis is judged by |N_axis| at this quantile of the covered pixels.
POLE_QUANTILE = 0.999
#: Levels (of 255) a pixel may move from float64 formula (9) by default.
DEFAULT_BUDGET = 0.5
#: The ROM depths and the stored values' fraction bits the fit tries.
ROM_ENTRIES = tuple(1 << k for k in range(4, 13))
ROM_FRACTION_BITS = (4, 12)
#: Where no ROM meets the budget on the base's widths (the input rounding's floor near the
#: pole), the inputs, outputs, Axyz and numerators are widened together, up to this many
#: fraction bits.
MAX_INPUT_FRAC = 16
_WIDTH_FIELDS = ("in_format", "out_format", "dot_format", "num_format")
#: The narrowest Axyz and numerator formats tried (fraction bits), below the paper's s1.14.
MIN_INTERMEDIATE_FRAC = 10


def rom_bits(config):
    """Bits the ROM stores: entries times the word width."""
    return config.rom_entries * config.rom_format.width


def choose_axis(normals):
    """The reference axis for pixel normals ``normals`` (k, 3): the least |N_axis| at
    :data:`POLE_QUANTILE`, the paper's y where two tie.

    Returns
    -------
    axis : str
    quantiles : dict, axis -> |N_axis| at the quantile
    """
    quantiles = {axis: float(np.quantile(np.abs(normals[:, axis_index(axis)]), POLE_QUANTILE))
                 for axis in AXES}
    order = sorted(AXES, key=lambda a: (quantiles[a], a != "y", a))
    return order[0], quantiles


@dataclass(frozen=True)
class FitResult:
    """Attributes
    ----------
    config : Config, the one chosen (named ``fit-<scene>``)
    summary : dict, JSON-able: what was measured and chosen (see :func:`fit_scene`)
    """

    config: object
    summary: dict


class _Judge:
    """Shades a configuration's picture and measures how much farther from the classic
    picture it is than the reference (float64 formula (9) of the same cure): the largest and
    the root-mean-square excess, in levels before rounding."""

    def __init__(self, scene, streams, classic, texels, scale=1.0, frames=None):
        self.scene, self.streams, self.classic = scene, streams, classic
        self.normals = decode_normal_map(sample_bilinear(texels, streams.uv), scale)
        self.frames = frames
        self.tried = 0
        self.reference = None
        self.limits = (math.inf, math.inf)

    def values(self, config):
        vectors = (asset_model_vectors(self.streams, config, self.frames)
                   if self.frames is not None else model_vectors(self.streams, config))
        return blinn_phong(self.normals, *vectors, self.scene.intensities)

    def set_reference(self, axis):
        vectors = (asset_formula_vectors(self.streams, self.frames) if self.frames is not None
                   else formula_vectors(self.streams, axis))
        self.reference = blinn_phong(self.normals, *vectors, self.scene.intensities)

    def moves(self, config):
        """(worst, rms) levels by which ``config``'s picture is farther from the classic one
        than the reference's."""
        self.tried += 1
        if not len(self.reference):
            return 0.0, 0.0
        got = (self.values(config) - self.classic) * 255.0
        ref = (self.reference - self.classic) * 255.0
        worst = float((np.abs(got) - np.abs(ref)).max())
        rms = float(np.sqrt(np.mean(got * got)) - np.sqrt(np.mean(ref * ref)))
        return worst, rms

    def meets(self, config):
        worst, rms = self.moves(config)
        return worst <= self.limits[0] and rms <= self.limits[1]


def _rom_config(base, index, entries, frac):
    """The base with this ROM, its words given the fewest integer bits that hold them; None
    where no such ROM exists (a segmented index needs more entries, or R does not fit)."""
    for integer in range(1, 9):
        try:
            return base.replace(rom_index=index, rom_entries=entries, rom_value="minimax",
                                rom_format=FixedFormat(False, integer, frac))
        except ValueError as error:
            if "cannot hold the largest ROM value" not in str(error):
                return None
    return None


def _pair_search(judge, base, index, entries):
    """The ROM of this index and depth with the fewest fraction bits that ``judge`` passes
    (by bisection), or None where even :data:`ROM_FRACTION_BITS`' most does not; and how
    many candidates it ran. A job of :func:`_cheapest_rom`'s sweep (``judge`` is the
    sweep's shared object: a worker's copy, sent once)."""
    low, high = ROM_FRACTION_BITS
    tried = [0]

    def meets(config):
        # Counted here: on a Dask worker of several threads the judge is one object.
        tried[0] += 1
        return judge.meets(config)
    top = _rom_config(base, index, entries, high)
    if not meets(top):
        return None, tried[0]
    lo, hi, passing = low, high, top
    while lo < hi:
        mid = (lo + hi) // 2
        candidate = _rom_config(base, index, entries, mid)
        if candidate is not None and meets(candidate):
            hi, passing = mid, candidate
        else:
            lo = mid + 1
    return passing, tried[0]


def _cheapest_rom(judge, base, sweep=None):
    """The candidate ROM of least bits that the judge passes, or None (``sweep``: a
    :class:`tangent_unit.jobs.Sweep` whose shared object is ``judge``; None: one pair at a
    time in this process).

    The (depth, index) pairs are searched in cost order, ``sweep.width`` at once (a
    :class:`tangent_unit.jobs.Sweep`'s batch; one at a time in this process where it has
    one worker); a pair whose least possible bits cannot beat the best found before its
    batch is not searched. The choice is the one-at-a-time search's: a pair searched in a
    batch that the one-at-a-time search would have skipped costs at least the best's bits,
    so it never replaces it (only ``judge.tried``, the candidates run, can differ)."""
    if sweep is None:
        with Sweep(shared=judge) as sweep:
            return _cheapest_rom(judge, base, sweep)
    low, high = ROM_FRACTION_BITS
    pairs = [(entries, index) for entries in ROM_ENTRIES for index in ("uniform", "segmented")]
    best = None
    while pairs:
        batch = []
        while pairs and len(batch) < sweep.width:
            entries, index = pairs.pop(0)
            top = _rom_config(base, index, entries, high)
            if top is None:
                continue
            # A lower bound on the pair's bits: its words never need more integer bits
            # with fewer fraction bits (checked on paper's base, every pair and width).
            floor_bits = entries * (top.rom_format.int_bits + low)
            if best is not None and floor_bits >= rom_bits(best):
                continue
            batch.append(Job(f"{index} ROM of {entries}", _pair_search, (base, index, entries)))
        tried = judge.tried
        found = sweep.run(batch)
        judge.tried = tried + sum(count for _, count in found)
        for passing, _ in found:
            if passing is not None and (best is None or rom_bits(passing) < rom_bits(best)):
                best = passing
    return best


def _narrowest_intermediates(judge, config):
    """``config`` with Axyz and the numerators as narrow as the judge passes (to
    :data:`MIN_INTERMEDIATE_FRAC` fraction bits)."""
    frac = config.num_format.frac_bits
    while frac > MIN_INTERMEDIATE_FRAC:
        fmt = FixedFormat(True, 1, frac - 1)
        try:
            narrower = config.replace(dot_format=fmt, num_format=fmt)
        except ValueError:
            break
        if not judge.meets(narrower):
            break
        config, frac = narrower, frac - 1
    return config


def _ny_of(streams, config, frames):
    """|N| along the reference axis each pixel is sent about."""
    if frames is None:
        return np.abs(streams.normal[:, axis_index(config.axis)])
    axes, _ = pixel_frames(frames, streams)
    return np.abs(streams.normal[np.arange(len(axes)), axes])


def _cells_used(streams, config, frames):
    """ROM addresses the scene's pixels read, and how many pixels fall in the pole."""
    codes = np.abs(config.in_format.encode(_ny_of(streams, config, frames))[0])
    address, pole = rom_address(codes.astype(np.int64), config)
    inside = address if pole is None else address[~pole]
    return len(np.unique(inside)), 0 if pole is None else int(pole.sum())


def _paper_moves(scene, streams, classic, cache_dir, use_cache):
    """(worst, rms) excess of ``paper``'s picture (the converted map about y) over formula
    (9)'s, and its judge."""
    paper_map = cached_normal_map(scene.mesh, axis="y", cache_dir=cache_dir,
                                  use_cache=use_cache)
    judge = _Judge(scene, streams, classic, paper_map.converted.texels)
    judge.set_reference("y")
    return judge, judge.moves(preset("paper"))


def _check_budget(budget):
    if budget == "paper":
        return budget
    if isinstance(budget, bool) or not isinstance(budget, (int, float)) or not budget > 0:
        raise ValueError(f"`budget` must be a positive number of levels or 'paper', not "
                         f"{budget!r}")
    return float(budget)


def fit_scene(scene, *, budget=DEFAULT_BUDGET, size=512, base=None, cache_dir=None,
              use_cache=True, workers=1, scheduler=None):
    """Fit a configuration to ``scene`` (see the module docstring).

    Parameters
    ----------
    budget : float, levels by which a pixel may be farther from the classic picture than
        float64 formula (9)'s of the same cure; or ``"paper"``: no pixel more, and no more
        root-mean-square, than ``paper``'s picture (the paper's image error)
    base : Config, the datapath, multipliers and schedule kept (default ``paper``'s; in the
        asset's frame where the UVs need it)
    workers, scheduler : the candidate ROMs' search on local worker processes or a Dask
        cluster (:class:`tangent_unit.jobs.Sweep`; each worker gets the picture's judge once);
        the same choice as one at a time (1, the default: in this process)

    Returns
    -------
    FitResult; ``summary`` holds ``scene``, ``config`` (its name), ``cure`` (``"converted
    map"`` or ``"asset frame"``), ``uvs`` (:func:`scenes.uvs.uv_report`), ``axis`` (``"per
    triangle"`` in the asset's frame),
    ``axis_quantiles``, ``ny_range`` and ``ny_quantiles`` (|N_axis| of the pixels about the
    chosen axis), ``budget`` and ``limits`` (the worst and rms levels allowed), ``rom_bits``,
    ``paper_rom_bits``, ``unit_levels`` and ``unit_rms_levels`` (how much farther from the
    classic picture the chosen picture is than formula (9)'s) and ``paper_unit_levels``,
    ``paper_unit_rms_levels`` (paper's),
    ``psnr_db``, ``worst_levels`` and ``paper`` (``psnr_db``, ``worst_levels``) against the
    classic picture as ``tangent-unit scene`` measures them, ``rom_cells_used`` (ROM words
    the pixels read), ``pole_pixels`` (pixels the pole policy answers), ``candidates``
    (configurations run on the picture) and ``seconds``

    Raises
    ------
    ValueError
        ``budget`` is not a positive number or ``"paper"``, or no candidate meets it.
    tangent_unit.jobs.SweepError
        A candidate's search raised (on a worker or here): its pair and error.
    """
    budget = _check_budget(budget)
    paper = preset("paper")
    start = time.perf_counter()
    streams = pixel_streams(scene, size, size)
    mesh = scene.mesh
    classic = blinn_phong(decode_normal_map(sample_bilinear(mesh.normal_map, streams.uv),
                                            mesh.normal_scale),
                          *classic_vectors(streams), scene.intensities)
    uvs = uv_report(mesh)
    asset = uvs["disagree"] > 0
    axis, quantiles = choose_axis(streams.normal)
    if asset:
        base = (base or paper).replace(frame="asset")
        frames = asset_frames(mesh)
        cached = None
        judge = _Judge(scene, streams, classic, mesh.normal_map, mesh.normal_scale, frames)
    else:
        base = base or paper
        frames = None
        cached = cached_normal_map(mesh, axis=axis, cache_dir=cache_dir, use_cache=use_cache)
        judge = _Judge(scene, streams, classic, cached.converted.texels)
    judge.set_reference(axis)
    paper_judge, (paper_worst_move, paper_rms_move) = _paper_moves(
        scene, streams, classic, cache_dir, use_cache)
    judge.limits = ((paper_worst_move, paper_rms_move) if budget == "paper"
                    else (budget, math.inf))
    fitted = base.replace(name=f"fit-{scene.name}", axis="y" if asset else axis,
                          pole_policy="axis")
    chosen = None
    with Sweep(workers=workers, scheduler=scheduler, shared=judge) as sweep:
        for frac in range(fitted.in_format.frac_bits, MAX_INPUT_FRAC + 1):
            fmt = FixedFormat(True, 1, frac)
            wider = fitted.replace(**{name: max(getattr(fitted, name), fmt,
                                                key=lambda f: f.frac_bits)
                                      for name in _WIDTH_FIELDS})
            chosen = _cheapest_rom(judge, wider, sweep)
            if chosen is not None:
                break
    if chosen is None:
        best = _rom_config(wider, "segmented", ROM_ENTRIES[-1], ROM_FRACTION_BITS[1])
        raise ValueError(f"no configuration the fit tries keeps {scene.name!r} within "
                         f"{judge.limits[0]:g} levels of formula (9)'s distance from the "
                         f"classic picture; the most accurate it tries ({wider.in_format} "
                         f"inputs) reaches {judge.moves(best)[0]:.3g}")
    chosen = _narrowest_intermediates(judge, chosen)
    worst_move, rms_move = judge.moves(chosen)
    psnr, worst = image_error(judge.values(chosen), classic)
    paper_psnr, paper_worst = image_error(paper_judge.values(paper), classic)
    ny = _ny_of(streams, chosen, frames)
    cells, pole = _cells_used(streams, chosen, frames)

    def db(value):
        return None if value is None else round(value, 3)

    summary = {
        "scene": scene.name,
        "config": chosen.name,
        "rom_bits": rom_bits(chosen),
        "paper_rom_bits": rom_bits(paper),
        "dsp": None,
        "lut": None,
        "psnr_db": db(psnr),
        "worst_levels": worst,
        "cure": "asset frame" if asset else "converted map",
        "uvs": uvs,
        "axis": "per triangle" if asset else axis,
        "axis_quantiles": {a: round(q, 5) for a, q in quantiles.items()},
        "ny_range": [round(float(ny.min()), 4), round(float(ny.max()), 4)] if len(ny) else None,
        "ny_quantiles": {str(q): round(float(np.quantile(ny, q)), 4)
                         for q in (0.5, 0.9, 0.99, 0.999)} if len(ny) else None,
        "budget": budget,
        "limits": {"worst_levels": round(judge.limits[0], 4),
                   "rms_levels": None if math.isinf(judge.limits[1])
                   else round(judge.limits[1], 4)},
        "unit_levels": round(worst_move, 4),
        "unit_rms_levels": round(rms_move, 4),
        "paper_unit_levels": round(paper_worst_move, 4),
        "paper_unit_rms_levels": round(paper_rms_move, 4),
        "paper": {"psnr_db": db(paper_psnr), "worst_levels": paper_worst},
        "rom_cells_used": cells,
        "pole_pixels": pole,
        "candidates": judge.tried,
        "seconds": {"convert": round(cached.seconds, 3) if cached else 0.0,
                    "convert_cached": bool(cached and cached.hit),
                    "fit": round(time.perf_counter() - start, 3)},
    }
    return FitResult(config=chosen, summary=summary)
