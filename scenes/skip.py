"""Run-time skip on a scene: which vectors take the short path (a light behind the surface),
what that does to the picture (nothing), and the cycles per vector it saves, measured by
running a sample of the frame's pixels (evenly spread over the covered ones, so that it
skips as the whole frame does) through the RTL cycle by cycle, with and without culling."""

import numpy as np

from tangent_unit.models.flags import Flag
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.rtl._dataflow import plan
from tangent_unit.sim.rtl_run import run_rtl
from .shading import cull_bits, to_levels, unit_codes

__all__ = ["skip_partner", "skip_figures", "stream_rate", "SKIP_PIXELS"]

#: Pixels of the frame the skip figures are measured on (the RTL runs them twice, each
#: with every light's vector and the view's).
SKIP_PIXELS = 1024


def skip_partner(config):
    """The configuration the picture with run-time skip is compared with: ``config``'s
    arithmetic with skip (``"facing"``) where ``config`` has none, and without it where it
    has. Returns ``(without, with)``; ``with`` is the configuration's refusal (a ValueError)
    where its datapath has no short path."""
    if config.skip != "none":
        return config.replace(name=f"{config.name}-without-skip", skip="none"), config
    try:
        return config, config.replace(name=f"{config.name}-skip", skip="facing")
    except ValueError as error:
        return config, error


def _frame_fraction(frame, short):
    """Fractions of the frame's vectors on the short path (the model) and of its covered
    pixels that no light reaches."""
    streams = frame.streams
    m, k = streams.lights.shape[:2]
    flags = transform_codes(*unit_codes(streams, short), short, cull=cull_bits(streams)).flags
    skipped = (flags & int(Flag.SKIP)) != 0
    unlit = skipped[:m * k].reshape(m, k).all(axis=0) if k else skipped[:0]
    return (float(skipped.mean()) if len(skipped) else 0.0,
            float(unlit.mean()) if len(unlit) else 0.0)


def _run(streams, short, cull, simulator):
    """Cycles per vector (the mean distance of two input transfers), vectors skipped and
    whether every output matched the model."""
    a, n = unit_codes(streams, short)
    result, _ = run_rtl(a, n, short, simulator=simulator, cull=cull)
    return (*stream_rate(result), result.ok and len(result.codes) == len(a))


def stream_rate(result):
    """Of a simulation (:func:`sim.simulate`'s result): the cycles per vector (the mean
    distance of two input transfers) and the vectors that took the short path (flag SKIP)."""
    gaps = np.diff(result.accepted_at)
    return (float(gaps.mean()) if len(gaps) else float("nan"),
            int(np.count_nonzero(result.flags & int(Flag.SKIP))))


def skip_figures(frame, config, *, pixels=SKIP_PIXELS, simulator="amaranth"):
    """The ``"skip"`` entry of ``scene.json``: ``frame`` must hold the pictures of both
    configurations of :func:`skip_partner` (``frame.values`` by their names).

    Returns
    -------
    dict: ``config`` (the one with skip), ``fraction`` (of the sample's vectors that took the
    short path in the RTL), ``cycles_per_vector`` and ``cycles_per_vector_without_skip``
    (the mean distance of two input transfers, no stalls, with the lights culled and with
    nothing culled), ``speedup``, ``bit_exact`` (both runs against the model),
    ``frame_fraction`` (of the whole frame's vectors, the model), ``unlit_pixels`` (covered
    pixels that no light reaches: their view vector need not be sent at all),
    ``background`` (the picture's pixels no triangle covers: nothing is sent),
    ``image_unchanged`` and ``worst_levels_vs_without`` (the picture with skip against the
    one without), ``simulator`` (the RTL's, :data:`sim.rtl_run.RTL_SIMULATORS`). Where the
    schedule gains nothing from skip, ``available`` is false and
    ``why`` says so.
    """
    without, short = skip_partner(config)
    streams = frame.streams
    if isinstance(short, ValueError):
        return {"config": None, "available": False, "why": str(short),
                "background": round(1.0 - len(streams.pixels)
                                    / (streams.width * streams.height), 4),
                "image_unchanged": True, "worst_levels_vs_without": 0}
    diff = np.abs(to_levels(frame.values[short.name]).astype(np.int64)
                  - to_levels(frame.values[without.name]).astype(np.int64))
    worst = int(diff.max()) if len(diff) else 0
    fraction, unlit = _frame_fraction(frame, short)
    out = {"config": short.name, "frame_fraction": round(fraction, 4),
           "unlit_pixels": round(unlit, 4),
           "background": round(1.0 - len(streams.pixels) / (streams.width * streams.height), 4),
           "image_unchanged": worst == 0, "worst_levels_vs_without": worst}
    try:
        plan(short)
    except ValueError as error:
        return {**out, "available": False, "why": str(error)}
    k = len(streams.pixels)
    keep = np.zeros(k, dtype=bool)
    keep[np.unique(np.linspace(0, k - 1, min(pixels, k)).astype(np.int64))] = True
    sample = streams.select(keep)
    culled, skipped, exact = _run(sample, short, cull_bits(sample), simulator)
    plain, _, exact_plain = _run(sample, short, np.zeros(len(cull_bits(sample)), np.int64),
                                 simulator)
    vectors = len(cull_bits(sample))
    return {**out, "available": True, "simulator": simulator, "pixels": int(keep.sum()),
            "vectors": vectors,
            "fraction": round(skipped / vectors, 4) if vectors else 0.0,
            "cycles_per_vector": round(culled, 4),
            "cycles_per_vector_without_skip": round(plain, 4),
            "speedup": round(plain / culled, 4), "bit_exact": exact and exact_plain}
