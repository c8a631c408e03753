"""The exported Verilog under an external simulator, checked against the bit-exact model.

One stream format for every simulator: the bench (a C++ one for Verilator,
:mod:`sim.verilator`; a Verilog one for Icarus, :mod:`sim.icarus`) reads

- ``stim.hex``: the input codes of each vector in port order (ax ay az nx ny nz, then
  ``cull`` for a unit with run-time skip and ``fc fs fw`` for one in the asset's frame), one
  hex word each;
- ``pattern.hex``: one hex digit per cycle, cycled through: bit 0 lets the bench offer the
  next vector (once offered it stays valid until taken), bit 1 is ``out_ready``;

drives random bits on the input payload in every cycle where ``in_valid`` is low, and writes

- ``out.hex``: each output transfer, ``x y z flags`` in fixed-width hex, one line each;
- ``record.hex``: one hex digit per cycle after the reset, the bits of :mod:`sim.timing`.

Both benches make the same decisions from the same files, cycle by cycle. Python then
compares every bit of every output with :func:`models.fixed_model.transform_codes` and every
cycle's ``in_ready`` and ``out_valid`` with the lockstep timing (:mod:`sim.timing`).
"""

from dataclasses import dataclass
import json
from typing import NamedTuple
import os
import re
import time

import numpy as np

from tangent_unit.models.fixed_model import extra_columns, transform_codes
from tangent_unit.models.flags import Flag, rtl_flag_bits, rtl_flags
from tangent_unit.rtl.export import JSON_FILE, VERILOG_FILE, write_export
from .checks import compare_outputs, stream_timing_mismatches
from .harness import _check_codes
from .results import SimResult
from .stalls import stall_pattern
from .timing import IN_READY, IN_VALID, OUT_READY, OUT_VALID

__all__ = ["Bench", "Build", "ExternalRun", "run_external", "STIM_FILE", "PATTERN_FILE", "OUT_FILE",
           "RECORD_FILE", "RESET_CYCLES"]

STIM_FILE, PATTERN_FILE, OUT_FILE, RECORD_FILE = ("stim.hex", "pattern.hex", "out.hex",
                                                  "record.hex")
#: Cycles of reset before the first recorded cycle.
RESET_CYCLES = 4
#: The stall pattern repeats after this many cycles.
PATTERN_CYCLES = 1 << 16
_HEX = np.full(256, 255, dtype=np.uint8)
_HEX[np.frombuffer(b"0123456789abcdef", dtype=np.uint8)] = np.arange(16)
_HEX[np.frombuffer(b"ABCDEF", dtype=np.uint8)] = np.arange(10, 16)


@dataclass(frozen=True)
class Bench:
    """What a bench generator needs to know of the unit and the run.

    Attributes
    ----------
    count : int, vectors
    in_width, out_width, flag_bits : int, port widths
    inputs : tuple of (name, width), the input payload's ports in order (``in_NAME``)
    latency, ii : int
    pattern_cycles : int, length of the stall pattern
    patience : int, cycles with something that could move and nothing moving: a hang
    tail : int, ready cycles after the last expected output (to catch extra ones)
    """

    count: int
    in_width: int
    out_width: int
    flag_bits: int
    latency: int
    ii: int
    pattern_cycles: int
    inputs: tuple

    @property
    def patience(self):
        return 4 * (self.latency + self.ii) + 32

    @property
    def tail(self):
        return self.latency + 2 * self.ii + 8

    @property
    def out_digits(self):
        return -(-self.out_width // 4), -(-self.flag_bits // 4)


class Build(NamedTuple):
    """A simulator's built bench: ``warnings`` (code -> count, of its compile step) and
    ``cached`` (taken from a build cache, not compiled now)."""

    warnings: dict
    cached: bool


@dataclass(frozen=True)
class ExternalRun:
    """One run of an external simulator.

    Attributes
    ----------
    simulator : str, its name and version
    result : SimResult (no float check: ``max_error`` is nan); ``elapsed_s`` is the bench's
        own time of its cycle loop where it tells it, else the run's wall time
    build_s : float, seconds to compile the bench and the Verilog (or to take them from the
        build cache)
    warnings : dict, warning code -> count, from the simulator's compile step
    build_cached : bool, the build came from the cache
    """

    simulator: str
    result: SimResult
    build_s: float
    warnings: dict
    build_cached: bool = False


_DIGITS = np.frombuffer(b"0123456789abcdef", dtype=np.uint8)


def _write_hex(path, words, digits):
    """One word a line, in ``digits`` lower-case hex digits (the words are >= 0 and fit)."""
    words = np.asarray(words, dtype=np.int64).reshape(-1)
    if len(words) and (words.min() < 0 or words.max() >> (4 * digits)):
        raise ValueError(f"a word of {path} does not fit {digits} hex digits")
    lines = np.empty((len(words), digits + 1), dtype=np.uint8)
    lines[:, :digits] = _DIGITS[(words[:, None] >> (4 * np.arange(digits - 1, -1, -1))) & 15]
    lines[:, digits] = ord("\n")
    with open(path, "wb") as file:
        file.write(lines.tobytes() if len(words) else b"\n")


def write_stream(directory, a, n, config, *, p_in, p_out, mean_stall, seed,
                 pattern_cycles=PATTERN_CYCLES, cull=None, frame=None):
    """Write ``stim.hex`` and ``pattern.hex`` beside an export of ``config``; returns the
    :class:`Bench`."""
    width = config.in_format.width
    mask = (1 << width) - 1
    extra = [column[:, None] for column in extra_columns(len(a), config, cull=cull,
                                                         frame=frame)]
    codes = np.concatenate([a, n, *extra], axis=1) & mask
    _write_hex(os.path.join(directory, STIM_FILE), codes, -(-width // 4))
    rng = np.random.default_rng(seed)
    offer = ~stall_pattern(pattern_cycles, p_in, rng, mean_stall=mean_stall)
    ready = ~stall_pattern(pattern_cycles, p_out, rng, mean_stall=mean_stall)
    _write_hex(os.path.join(directory, PATTERN_FILE), offer.astype(int) | (ready << 1), 1)
    # The latency and II of the exported unit, from its sheet.
    with open(os.path.join(directory, JSON_FILE)) as file:
        sheet = json.load(file)
    inputs = tuple((name[3:], info["width"]) for name, info in sheet["ports"].items()
                   if info["direction"] == "in" and name.startswith("in_")
                   and name != "in_valid")
    return Bench(count=len(a), in_width=width, out_width=config.out_format.width,
                 flag_bits=rtl_flag_bits(config), latency=sheet["latency"], ii=sheet["ii"],
                 pattern_cycles=pattern_cycles, inputs=inputs)


def _hex_columns(raw, widths):
    """Fixed-width hex fields separated by one space, one line each: (fields, lines) int64."""
    line = sum(widths) + len(widths)
    if len(raw) % line:
        raise ValueError(f"output file of {len(raw)} bytes is not whole lines of {line}")
    chars = np.frombuffer(raw, dtype=np.uint8).reshape(-1, line)
    out, col = [], 0
    for digits in widths:
        nibbles = _HEX[chars[:, col:col + digits]]
        if (nibbles == 255).any():
            bad = int(np.flatnonzero((nibbles == 255).any(axis=1))[0])
            text = bytes(chars[bad]).decode("ascii", "replace").strip()
            raise ValueError(f"output {bad} is not a hex word ({text!r}: an X or Z on a port?)")
        value = np.zeros(len(chars), dtype=np.int64)
        for k in range(digits):
            value = (value << 4) | nibbles[:, k]
        out.append(value)
        col += digits + 1
    return np.array(out).reshape(len(widths), -1)


def read_outputs(directory, bench):
    """``out.hex`` and ``record.hex``: codes (m, 3), flags (m,), record (cycles,) uint8."""
    with open(os.path.join(directory, OUT_FILE), "rb") as file:
        raw = file.read()
    dx, df = bench.out_digits
    fields = _hex_columns(raw, [dx, dx, dx, df])
    w = bench.out_width
    codes = fields[:3].T.copy()
    codes -= (codes >> (w - 1)) << w
    with open(os.path.join(directory, RECORD_FILE), "rb") as file:
        record = _HEX[np.frombuffer(file.read().strip(), dtype=np.uint8)]
    if (record == 255).any():
        raise ValueError("the cycle record holds a character that is not a hex digit")
    return codes, fields[3].copy(), record


def check_run(a, n, config, codes, flags, record, bench, elapsed, cull=None, frame=None):
    """Compare a run's outputs with the model and its record with the lockstep timing."""
    expected = transform_codes(a, n, config, cull=cull, frame=frame)
    exp_flags = rtl_flags(expected.flags, config)
    taken = ((record & IN_VALID) != 0) & ((record & IN_READY) != 0)
    delivered = ((record & OUT_VALID) != 0) & ((record & OUT_READY) != 0)
    accepted = int(taken.sum())
    seq = np.arange(accepted, dtype=np.int64)
    mismatches = compare_outputs(a, n, codes, flags, expected.codes, exp_flags, seq,
                                 np.zeros(0, dtype=np.int64), accepted)
    skips = (expected.flags[seq] & int(Flag.SKIP)) != 0
    mismatches += stream_timing_mismatches(record, config, bench.latency, skips=skips)
    indices = np.full(len(codes), -1, dtype=np.int64)
    indices[:min(len(codes), accepted)] = seq[:len(codes)]
    return SimResult(codes=codes, flags=flags, indices=indices, accepted=seq,
                     accepted_at=np.flatnonzero(taken), delivered_at=np.flatnonzero(delivered),
                     flushed=np.zeros(0, dtype=np.int64), cycles=len(record),
                     elapsed_s=elapsed, mismatches=tuple(mismatches), max_error=float("nan"),
                     error_bound=float("nan"), record=record.astype(np.uint8))


def run_external(simulator, a, n, config, directory, *, p_in=0.2, p_out=0.3, mean_stall=20,
                 seed=0, verilog=None, cull=None, frame=None, cache_dir=None, use_cache=True):
    """Export ``config`` (or take ``verilog``, the text of a ``tangent_unit.v``), simulate the
    stream under ``simulator`` (:mod:`sim.verilator` or :mod:`sim.icarus`) in ``directory``
    and check it (``cull``: the ``cull`` bits of a unit with run-time skip; ``frame``: the
    fc, fs codes and fw bits of a unit in the asset's frame, the identity where None). A
    simulator whose builds are cached (``simulator.CACHED``) takes ``cache_dir`` and
    ``use_cache`` (:func:`sim.verilator.build`).

    Returns
    -------
    ExternalRun
    """
    a = _check_codes(a, "a", config.in_format)
    n = _check_codes(n, "n", config.in_format)
    os.makedirs(directory, exist_ok=True)
    write_export(config, directory)
    if verilog is not None:
        with open(os.path.join(directory, VERILOG_FILE), "w") as file:
            file.write(verilog)
    bench = write_stream(directory, a, n, config, p_in=p_in, p_out=p_out,
                         mean_stall=mean_stall, seed=seed, cull=cull, frame=frame)
    start = time.perf_counter()
    built = (simulator.build(directory, bench, cache_dir=cache_dir, use_cache=use_cache)
             if simulator.CACHED else simulator.build(directory, bench))
    build_s = time.perf_counter() - start
    start = time.perf_counter()
    said = simulator.run(directory, bench)
    elapsed = time.perf_counter() - start
    # The bench's own clock of its cycle loop, where it tells one (file reading and process
    # start left out).
    loop = re.search(r"seconds ([0-9.e+-]+)", said)
    if loop:
        elapsed = float(loop.group(1))
    codes, flags, record = read_outputs(directory, bench)
    result = check_run(a, n, config, codes, flags, record, bench, elapsed, cull=cull,
                       frame=frame)
    return ExternalRun(simulator=simulator.version(), result=result, build_s=build_s,
                       warnings=built.warnings, build_cached=built.cached)
