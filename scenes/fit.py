"""Fit the unit to a scene: the reference axis its pixels keep far from the pole, and the
cheapest ROM and widths whose picture stays within a budget of the exact one.

What a scene needs is measured on its own pixels:

- **The axis** (``Config.axis``): the one whose normals stay farthest from its pole, judged
  on the covered pixels (not the vertices: interpolation carries normals where no vertex
  is): the least |N_axis| at the :data:`POLE_QUANTILE` of the pixels, the paper's y where
  two tie.
- **The accuracy the image needs**: every covered pixel's shaded value through the bit-exact
  model within ``budget`` 8-bit levels (before rounding to levels) of the same pixel through
  float64 formula (9) with the same converted map, so the unit adds at most that to the
  picture (by default :data:`DEFAULT_BUDGET`, half a level: the rounded picture is then
  at most one level from the exact one).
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

from models.axes import AXES, axis_index
from models.config import preset
from models.fixed import FixedFormat
from models.rom import rom_address
from .mapcache import cached_normal_map
from .mesh import decode_normal_map
from .render import image_error
from .shading import blinn_phong, classic_vectors, formula_vectors, model_vectors
from .streams import pixel_streams
from .texture import sample_bilinear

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
    """Shades a configuration's picture and measures it against formula (9)'s: the largest
    and the root-mean-square move of a pixel, in levels before rounding."""

    def __init__(self, scene, streams, texels):
        self.scene, self.streams = scene, streams
        self.normals = decode_normal_map(sample_bilinear(texels, streams.uv))
        self.tried = 0
        self.formula = None
        self.limits = (math.inf, math.inf)

    def values(self, config):
        return blinn_phong(self.normals, *model_vectors(self.streams, config),
                           self.scene.intensities)

    def set_formula(self, axis):
        self.formula = blinn_phong(self.normals, *formula_vectors(self.streams, axis),
                                   self.scene.intensities)

    def moves(self, config):
        """(worst, rms) levels of ``config``'s picture from formula (9)'s."""
        self.tried += 1
        if not len(self.formula):
            return 0.0, 0.0
        diff = (self.values(config) - self.formula) * 255.0
        return float(np.abs(diff).max()), float(np.sqrt(np.mean(diff * diff)))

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


def _cheapest_rom(judge, base):
    """The candidate ROM of least bits that the judge passes, or None."""
    best = None
    low, high = ROM_FRACTION_BITS
    for entries in ROM_ENTRIES:
        for index in ("uniform", "segmented"):
            top = _rom_config(base, index, entries, high)
            if top is None:
                continue
            floor_bits = entries * (top.rom_format.int_bits + low)
            if best is not None and floor_bits >= rom_bits(best):
                continue
            if not judge.meets(top):
                continue
            # The fewest fraction bits that still meet the budget, by bisection.
            lo, hi, passing = low, high, top
            while lo < hi:
                mid = (lo + hi) // 2
                candidate = _rom_config(base, index, entries, mid)
                if candidate is not None and judge.meets(candidate):
                    hi, passing = mid, candidate
                else:
                    lo = mid + 1
            if best is None or rom_bits(passing) < rom_bits(best):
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


def _cells_used(streams, config):
    """ROM addresses the scene's pixels read, and how many pixels fall in the pole."""
    ny = streams.normal[:, axis_index(config.axis)]
    codes = np.abs(config.in_format.encode(ny)[0])
    address, pole = rom_address(codes.astype(np.int64), config)
    inside = address if pole is None else address[~pole]
    return len(np.unique(inside)), 0 if pole is None else int(pole.sum())


def _paper_moves(scene, streams, axis, judge, cache_dir, use_cache):
    """(worst, rms) of ``paper``'s picture from formula (9)'s, about the paper's y axis."""
    if axis != "y":
        paper_map = cached_normal_map(scene.mesh, axis="y", cache_dir=cache_dir,
                                      use_cache=use_cache)
        judge = _Judge(scene, streams, paper_map.converted.texels)
        judge.set_formula("y")
    return judge, judge.moves(preset("paper"))


def _check_budget(budget):
    if budget == "paper":
        return budget
    if isinstance(budget, bool) or not isinstance(budget, (int, float)) or not budget > 0:
        raise ValueError(f"`budget` must be a positive number of levels or 'paper', not "
                         f"{budget!r}")
    return float(budget)


def fit_scene(scene, *, budget=DEFAULT_BUDGET, size=512, base=None, cache_dir=None,
              use_cache=True):
    """Fit a configuration to ``scene`` (see the module docstring).

    Parameters
    ----------
    budget : float, levels a pixel may move from float64 formula (9); or ``"paper"``:
        no pixel more, and no more root-mean-square, than ``paper``'s picture moves on this
        scene (the paper's image error)
    base : Config, the datapath, multipliers and schedule kept (default ``paper``'s)

    Returns
    -------
    FitResult; ``summary`` holds ``scene``, ``config`` (its name), ``axis``,
    ``axis_quantiles``, ``ny_range`` and ``ny_quantiles`` (|N_axis| of the pixels about the
    chosen axis), ``budget`` and ``limits`` (the worst and rms levels allowed), ``rom_bits``,
    ``paper_rom_bits``, ``unit_levels`` and ``unit_rms_levels`` (the chosen picture's moves
    from formula (9)) and ``paper_unit_levels``, ``paper_unit_rms_levels`` (paper's),
    ``psnr_db``, ``worst_levels`` and ``paper`` (``psnr_db``, ``worst_levels``) against the
    classic picture as ``tangent-unit scene`` measures them, ``rom_cells_used`` (ROM words
    the pixels read), ``pole_pixels`` (pixels the pole policy answers), ``candidates``
    (configurations run on the picture) and ``seconds``

    Raises
    ------
    ValueError
        ``budget`` is not a positive number or ``"paper"``, or no candidate meets it.
    """
    budget = _check_budget(budget)
    paper = preset("paper")
    base = base or paper
    start = time.perf_counter()
    streams = pixel_streams(scene, size, size)
    axis, quantiles = choose_axis(streams.normal)
    cached = cached_normal_map(scene.mesh, axis=axis, cache_dir=cache_dir, use_cache=use_cache)
    judge = _Judge(scene, streams, cached.converted.texels)
    judge.set_formula(axis)
    paper_judge, (paper_worst_move, paper_rms_move) = _paper_moves(
        scene, streams, axis, judge, cache_dir, use_cache)
    judge.limits = ((paper_worst_move, paper_rms_move) if budget == "paper"
                    else (budget, math.inf))
    fitted = base.replace(name=f"fit-{scene.name}", axis=axis, pole_policy="axis")
    chosen = None
    for frac in range(fitted.in_format.frac_bits, MAX_INPUT_FRAC + 1):
        fmt = FixedFormat(True, 1, frac)
        wider = fitted.replace(**{name: max(getattr(fitted, name), fmt,
                                            key=lambda f: f.frac_bits)
                                  for name in _WIDTH_FIELDS})
        chosen = _cheapest_rom(judge, wider)
        if chosen is not None:
            break
    if chosen is None:
        best = _rom_config(wider, "segmented", ROM_ENTRIES[-1], ROM_FRACTION_BITS[1])
        raise ValueError(f"no configuration the fit tries keeps {scene.name!r} within "
                         f"{judge.limits[0]:g} levels of formula (9); the most accurate it "
                         f"tries ({wider.in_format} inputs) reaches "
                         f"{judge.moves(best)[0]:.3g}")
    chosen = _narrowest_intermediates(judge, chosen)
    worst_move, rms_move = judge.moves(chosen)
    # The proof on the picture, as `tangent-unit scene` measures it: against the classic
    # path with the asset's own map.
    classic = blinn_phong(decode_normal_map(sample_bilinear(scene.mesh.normal_map, streams.uv),
                                            scene.mesh.normal_scale),
                          *classic_vectors(streams), scene.intensities)
    psnr, worst = image_error(judge.values(chosen), classic)
    paper_psnr, paper_worst = image_error(paper_judge.values(paper), classic)
    ny = np.abs(streams.normal[:, axis_index(axis)])
    cells, pole = _cells_used(streams, chosen)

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
        "axis": axis,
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
        "seconds": {"convert": round(cached.seconds, 3), "convert_cached": cached.hit,
                    "fit": round(time.perf_counter() - start, 3)},
    }
    return FitResult(config=chosen, summary=summary)
