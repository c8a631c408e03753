"""One benchmark run: both sides of the trade for every configuration, in one process.

:func:`run_bench` returns the JSON-able result that :mod:`bench.report` prints and
:mod:`bench.plots` draws. Its top-level ``"configs"`` list has one entry per configuration
measured (each preset as drawn and timing-closed), each with at least ``"name"``,
``"error"`` keyed by band (``"0.5"`` ... ``"1"``), ``"ns_per_vector"`` and ``"dsp"`` keyed by
target.
"""

import os
import platform

import numpy as np

from tangent_unit.fpga import TARGETS, tool_versions
from tangent_unit.fpga.measured import MEASURED_TARGETS, doc_configs
from tangent_unit.models.families.classic.config import CLASSIC_PRESETS
from tangent_unit.models.families.classic.model import (classic_codes, classic_model_errors,
                                                        frames_about)
from tangent_unit.models.config import PRESETS
from tangent_unit.models.fixed import FixedFormat
from . import accuracy, growth, speed
from .hardware import HARDWARE_KEYS, hardware, place_all, rom_bits

__all__ = ["SIZES", "BASELINES", "BASELINE_CONFIGS", "run_bench", "machine", "error_side",
           "baseline_error_side", "accuracy_side", "growth_errors"]

#: Vectors and simulation lengths of a full and a quick run.
SIZES = {
    "full": dict(vectors=1_000_000, speed_vectors=1_000_000, repeat=3, amaranth=2000,
                 verilator=1_000_000, simulate_all=True),
    "quick": dict(vectors=100_000, speed_vectors=200_000, repeat=2, amaranth=500,
                  verilator=100_000, simulate_all=False),
}


#: The baselines whose error the benchmark measures, and the configurations (timing forms)
#: it places and routes.
BASELINES = ("classic", "classic-table")
BASELINE_CONFIGS = ("classic", "classic-closed", "classic-table")


def machine():
    """The CPU, core count and library versions of this run."""
    model = platform.processor()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as file:
            for line in file:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": model, "cores": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__}


def error_side(config, a, n):
    """The error per band of ``config``'s model on the common vectors and its stress cases."""
    err = accuracy.model_errors(config, a, n)
    sa, sn = accuracy.unit_stress_vectors(config)
    stress = accuracy.model_errors(config, sa, sn)
    bands = accuracy.errors_by_band(err, n[:, 1])
    for key, row in accuracy.errors_by_band(stress, sn[:, 1]).items():
        bands[key]["worst_random"] = bands[key]["worst"]
        bands[key]["worst_stress"] = row["worst"]
        bands[key]["vectors_stress"] = row["vectors"]
        if row["worst"] is not None:
            bands[key]["worst"] = max(bands[key]["worst"], row["worst"])
    return bands


def accuracy_side(*, presets=tuple(PRESETS), quick=False, seed=0, with_growth=False,
                  progress=None):
    """The error side alone (deterministic for a seed): ``{"vectors": (a, n), "floor":
    {format: {"floor", "formula9"}}, "float32_error", "errors": {preset: per band}}``, and
    with ``with_growth`` the error side of :mod:`bench.growth` under ``"growth"``."""
    say = progress or (lambda step: None)
    size = SIZES["quick" if quick else "full"]
    a, n = accuracy.bench_vectors(size["vectors"], seed=seed)
    formats = sorted({str(PRESETS[p].in_format): PRESETS[p].in_format for p in presets}.items())
    floor = {}
    for name, fmt in formats:
        say(f"floor of {name}")
        floor[name] = {kind: accuracy.errors_by_band(err, n[:, 1])
                       for kind, err in accuracy.floor_errors(fmt, a, n).items()}
    with np.errstate(invalid="ignore"):
        f32 = np.abs(accuracy.float32_formula9(a, n) - accuracy.reference(a, n)).max(axis=1)
    errors = {}
    for name in presets:
        say(f"error of {name}")
        errors[name] = error_side(PRESETS[name], a, n)
    for name in BASELINES:
        say(f"error of {name}")
        errors[name] = baseline_error_side(CLASSIC_PRESETS[name], a, n)
    side = {"vectors": (a, n), "floor": floor, "errors": errors,
            "float32_error": accuracy.errors_by_band(f32, n[:, 1])}
    if with_growth:
        side["growth"] = growth_errors(a, n, progress=say)
    return side


def baseline_error_side(config, a, n):
    """The baseline's error per band on the common vectors: each (A, N) pair given the
    interpolated pixel frame :func:`models.families.classic.model.frames_about` builds around N (its
    own stress cases are in ``tangent-unit baseline``)."""
    return accuracy.errors_by_band(classic_model_errors(config, a, n), n[:, 1])


def growth_errors(a, n, *, progress=None):
    """The error side of :mod:`bench.growth`: each configuration's error per band, and the
    floor of each width."""
    say = progress or (lambda step: None)
    say("growth: building the configurations")
    configs, impossible = growth.error_configs()
    rows = []
    for config in configs:
        say(f"growth: error of {config.name}")
        family, width, words = config.name.split("-")
        rows.append({"name": config.name, "family": family, "width": int(width[1:]),
                     "words": int(words[1:]), "rom_bits": rom_bits(config),
                     "error": accuracy.errors_by_band(accuracy.model_errors(config, a, n),
                                                      n[:, 1])})
    floors = {}
    for width in growth.WIDTHS:
        fmt = FixedFormat.parse(f"s1.{width - 2}")
        floors[str(width)] = accuracy.errors_by_band(
            accuracy.floor_errors(fmt, a, n)["floor"], n[:, 1])
    return {"rows": rows, "impossible": [{"name": k, "reason": r} for k, r in impossible],
            "floor": floors}


def _by_target(hw):
    """``{key: {target: value}}`` of :func:`bench.hardware.hardware`'s ``{target: {key:
    value}}``, the shape of a benchmark entry."""
    return {key: {t: row[key] for t, row in hw.items()} for key in HARDWARE_KEYS}


def run_bench(*, presets=tuple(PRESETS), targets=MEASURED_TARGETS, quick=False, seed=0,
              progress=None, workers=1, scheduler=None):
    """Measure every preset (both timing forms) on ``targets``.

    Parameters
    ----------
    presets : names in :data:`models.config.PRESETS`
    targets : names in :data:`fpga.TARGETS` (default :data:`fpga.measured.MEASURED_TARGETS`)
    quick : fewer vectors, the simulators on ``paper`` only (:data:`SIZES`)
    progress : callable(str) told each step, or None
    workers, scheduler : the place-and-route runs (or cache reads) as independent jobs,
        first, on local worker processes or a Dask cluster (:func:`bench.hardware.place_all`);
        the timings after them, in this process alone

    Returns
    -------
    dict (JSON-able)

    Raises
    ------
    fpga.ToolError
        A synthesis result had to be made and a tool is missing or failed.
    """
    say = progress or (lambda step: None)
    size = SIZES["quick" if quick else "full"]
    runs = [(config, targets) for config in doc_configs(presets)]
    runs += [(CLASSIC_PRESETS[name], targets) for name in BASELINE_CONFIGS]
    if not quick:
        runs += [(config, (growth.GROWTH_TARGET,)) for config in growth.hardware_configs()]
    placed = place_all(runs, workers=workers, scheduler=scheduler, progress=say)
    side = accuracy_side(presets=presets, quick=quick, seed=seed, with_growth=not quick,
                         progress=say)
    errors = side["errors"]
    say("float64 and float32")
    sa, sn = accuracy.bench_vectors(size["speed_vectors"] // 3, seed=seed + 1)
    software = speed.reference_speeds(sa, sn, repeat=size["repeat"])
    software["float32_error"] = side["float32_error"]
    a, n = side["vectors"]
    configs = []
    model_speeds = {}
    for config in doc_configs(presets):
        base = config.name.removesuffix("-closed")
        if base not in model_speeds:
            say(f"model speed of {base}")
            model_speeds[base] = speed.model_speed(config, sa, sn, repeat=size["repeat"])
        entry = {
            "name": config.name, "kind": "preset", "preset": base, "timing": config.timing,
            "schedule": config.schedule, "multipliers": config.multipliers,
            "in_format": str(config.in_format), "rom_words": config.rom_entries,
            "rom_bits": rom_bits(config), "error": errors[base],
        }
        entry.update(_by_target(hardware(config, targets=targets, progress=say,
                                         placed=placed)))
        entry["model_vectors_per_s"] = model_speeds[base]
        if size["simulate_all"] or config.name == "paper":
            k = size["amaranth"]
            say(f"Amaranth simulation of {config.name}")
            entry["amaranth"] = speed.amaranth_speed(config, a[:k], n[:k])
            k = size["verilator"]
            say(f"Verilator simulation of {config.name}")
            entry["verilator"] = speed.verilator_speed(config, a[:k], n[:k])
        configs.append(entry)
    for config in (CLASSIC_PRESETS[name] for name in BASELINE_CONFIGS):
        base = config.name.removesuffix("-closed")
        entry = {
            "name": config.name, "kind": "baseline", "preset": base,
            "timing": config.timing, "schedule": "pipelined",
            "multipliers": config.multipliers, "in_format": str(config.in_format),
            "rom_words": config.rsqrt_entries, "rom_bits": rom_bits(config),
            "error": errors[base],
        }
        entry.update(_by_target(hardware(config, targets=targets, progress=say,
                                         placed=placed)))
        if base not in model_speeds:
            say(f"model speed of {base}")
            frames = frames_about(sa, sn)
            codes = [config.in_format.encode(v)[0] for v in frames]
            model_speeds[base] = len(sa) / speed.best_time(
                lambda: classic_codes(*codes, config), size["repeat"])
        entry["model_vectors_per_s"] = model_speeds[base]
        configs.append(entry)
    grown = None
    if not quick:
        grown = side["growth"]
        measured = {}
        for config in growth.hardware_configs():
            hw = hardware(config, targets=(growth.GROWTH_TARGET,), progress=say,
                          placed=placed)
            measured[config.name.removesuffix("-closed")] = hw[growth.GROWTH_TARGET]
        for row in grown["rows"]:
            row["hardware"] = measured.get(row["name"])
        grown["target"] = growth.GROWTH_TARGET
    tools = {}
    for t in targets:
        tools.update(tool_versions(TARGETS[t]))
    return {
        "quick": quick, "seed": seed, "machine": machine(), "tools": tools,
        "bands": [accuracy.band_key(b) for b in accuracy.BANDS],
        "vectors": {"random": int(len(a)), "per_kind": size["vectors"]},
        "reference": "polar_rotation(A, normalize(N)), the frame of azimuth 0 at |Ny| = 1",
        "floor": side["floor"], "software": software, "targets": list(targets),
        "configs": configs, "growth": grown,
    }
