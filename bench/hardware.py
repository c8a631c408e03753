"""The hardware side of the benchmark: every configuration placed and routed on every target
by :func:`fpga.synthesize` (seed 1), from the result cache or the shipped results where the
run's key matches, else with the tools.

Each preset is measured in both timing forms (:func:`fpga.measured.doc_configs`: as drawn,
``NAME-closed``): they compute the same bits, so they share the error side and differ only
here.
"""

from tangent_unit.fpga import TARGETS, synthesize
from tangent_unit.rtl.export import export_files
from tangent_unit.fpga.measured import MEASURED_TARGETS
from tangent_unit.jobs import Job, counted, run_jobs
from tangent_unit.models.rom import rom_image

__all__ = ["HARDWARE_KEYS", "hardware", "place_all", "rom_bits"]

#: What the benchmark keeps of a synthesis result, per target.
HARDWARE_KEYS = ("fits", "overflow", "dsp", "lut", "carry", "ff", "bram", "fmax_mhz",
                 "ceiling_mhz", "ratio", "ii", "latency", "ns_per_vector", "units_per_chip",
                 "mvec_per_s_chip", "dsp_registered")


def rom_bits(config):
    """Bits of the unit's ROM: entries x word width (the baseline's rsqrt table: R0 and D
    side by side in a word; the renormalizing datapath's: C0 and D)."""
    image = rom_image(config)
    return len(image.words) * image.width


def hardware(config, *, targets=MEASURED_TARGETS, seed=1, progress=None, placed=None):
    """``{target: {key: value for HARDWARE_KEYS}}`` of ``config`` (from ``placed``, a
    :func:`place_all` result, where it holds the run).

    Raises
    ------
    fpga.ToolError
        A tool is missing or failed where a result had to be made.
    """
    out = {}
    files = None
    for name in targets:
        result = (placed or {}).get((config.name, name, seed))
        if result is None:
            if progress:
                progress(f"synth {config.name} on {name}")
            # Once for every target: the key is the Verilog's.
            files = export_files(config) if files is None else files
            result = synthesize(config, name, seed=seed, files=files)
        out[name] = {key: result.get(key) for key in HARDWARE_KEYS}
    return out


def place_all(runs, *, seed=1, workers=1, scheduler=None, progress=None):
    """Every ``(config, targets)`` of ``runs`` placed and routed (or read from the caches)
    as independent jobs (:func:`tangent_unit.jobs.run_jobs`): ``{(name, target, seed):
    result}``, the serial run's results. The benchmark makes them before it times anything,
    so that no timing runs beside a place and route.

    Raises
    ------
    tangent_unit.jobs.SweepError
        Some runs failed (named with their configuration and target); the others finished.
    """
    jobs, places = [], []
    for config, targets in runs:
        files = export_files(config)
        for name in targets:
            jobs.append(Job(f"synth {config.name} on {name}", synthesize, (config, name),
                            {"seed": seed, "files": files}))
            places.append((config.name, name, seed))
    told = counted(progress)
    return dict(zip(places, run_jobs(jobs, workers=workers, scheduler=scheduler,
                                     progress=told)))
