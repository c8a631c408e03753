"""Cycle-by-cycle simulation of the unit, checked against the bit-exact model and the float
reference.

:func:`simulate` feeds a stream of (a, n) code vectors to a unit's input stream under seeded
random valid/ready stalls, collects every output in order, and compares each one bit for bit
(x, y, z and the RTL's flag bits) with :func:`models.fixed_model.transform_codes` and within
:func:`models.budget.error_bound` with :func:`models.reference.closed_form`.

One testbench drives and collects on every cycle: it sets one wide signal (input payload and
valid, output ready, reset) where it changed, then awaits the clock edge sampling one wide
signal (output payload and valid, input ready) at that edge: at most one set and one await per
cycle, so the design's own evaluation is most of the time. Payloads travel as packed integers,
unpacked with NumPy at the end.
"""

import operator
import time

import numpy as np
from amaranth.sim import Simulator

from tangent_unit.models.files import atomic_output
from tangent_unit.models.fixed_model import as_codes, extra_columns, transform_codes
from tangent_unit.models.flags import Flag, rtl_flags
from tangent_unit.models.families.classic.model import classic_codes
from tangent_unit.rtl.tangent_unit import OUTPUTS, TangentUnit, input_names
from ._bench import Bench, pack_fields, unpack_fields
from .checks import (budget_violations, classic_budget_violations, compare_outputs,
                     stream_timing_mismatches)
from .results import Mismatch, SimResult
from .stalls import stall_pattern
from .timing import IN_READY, IN_VALID, OUT_READY, OUT_VALID, RESET

__all__ = ["simulate", "simulate_classic", "CLOCK_PERIOD"]

#: Simulated clock period in seconds (only the VCD's time axis depends on it).
CLOCK_PERIOD = 1e-8
#: Random stall decisions are drawn this many cycles at a time.
_DRAW_BLOCK = 4096
#: Random payloads offered while the input's valid is low (cycled through).
_JUNK = 4099
#: What the input payload carries while valid is low.
IDLE_PAYLOADS = ("random", "hold")


def _check_codes(array, name, fmt):
    """As the model's :func:`~models.fixed_model.as_codes`, and in the range of ``fmt`` (the
    unit's ports cannot carry other codes)."""
    array = as_codes(array, name)
    bad = (array < fmt.min_code) | (array > fmt.max_code)
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(f"`{name}` must hold codes of {fmt} ({fmt.min_code}..{fmt.max_code}), "
                         f"not {int(array[row, col])} (at row {row})")
    return array


def _check_probability(value, name):
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not 0 <= value < 1:
        raise ValueError(f"`{name}` must be a probability in [0, 1), not {value!r}")
    return float(value)


def _check_args(a, n, config, floats, p_in, p_out, reset_at, reset_cycles, mean_stall, idle,
                *, frame=False):
    if mean_stall is not None and (not isinstance(mean_stall, (int, float))
                                   or isinstance(mean_stall, bool) or not mean_stall >= 1):
        raise ValueError(f"`mean_stall` must be a number of cycles >= 1 or None, "
                         f"not {mean_stall!r}")
    if idle not in IDLE_PAYLOADS:
        raise ValueError(f"`idle` must be one of {', '.join(map(repr, IDLE_PAYLOADS))}, "
                         f"not {idle!r}")
    a = _check_codes(a, "a", config.in_format)
    if frame:       # the classic baseline's t, b, n side by side, each checked by name
        n = np.concatenate([_check_codes(n[:, 3 * k:3 * k + 3], name, config.in_format)
                            for k, name in enumerate("tbn")], axis=1)
    else:
        n = _check_codes(n, "n", config.in_format)
        if a.shape != n.shape:
            raise ValueError(f"`a` and `n` must have the same shape, not {a.shape} and "
                             f"{n.shape}")
    width = 12 if frame else 6
    if floats is not None:
        floats = np.asarray(floats)
        if floats.shape != (len(a), width) or not np.issubdtype(floats.dtype, np.floating):
            raise ValueError(f"`floats` must be a float array of shape ({len(a)}, {width}), "
                             f"not {floats.dtype} {floats.shape}")
    p_in = _check_probability(p_in, "p_in")
    p_out = _check_probability(p_out, "p_out")
    if reset_at is not None:
        if not isinstance(reset_at, int) or isinstance(reset_at, bool) or reset_at < 0:
            raise ValueError(f"`reset_at` must be a cycle number (an int >= 0) or None, "
                             f"not {reset_at!r}")
    if not isinstance(reset_cycles, int) or isinstance(reset_cycles, bool) or reset_cycles < 1:
        raise ValueError(f"`reset_cycles` must be an int >= 1, not {reset_cycles!r}")
    return a, n, floats, p_in, p_out


def simulate(a, n, config, *, unit=None, floats=None, p_in=0.0, p_out=0.0, mean_stall=None,
             idle="random", seed=0, vcd=None, reset_at=None, reset_cycles=1,
             model=transform_codes, check_budget=True, check_timing=True, cull=None,
             frame=None):
    """Run a stream of vectors through the unit, cycle by cycle, and check every output.

    Parameters
    ----------
    a, n : (k, 3) int64, codes of ``config.in_format``
    config : Config
    unit : a component with the ports of :class:`rtl.tangent_unit.TangentUnit` and its
        ``latency`` and ``ii``; ``TangentUnit(config)`` by default
    floats : (k, 6) float64, the vectors ``a``, ``n`` were encoded from, for the float check
        (default: the decoded codes)
    p_in, p_out : float in [0, 1), the chance that the input's valid is withheld before a
        vector is offered (once offered it stays valid until accepted) and that the output's
        ready is withheld, each cycle (the long-run fraction of such cycles)
    mean_stall : float >= 1, the mean length of a run of withheld cycles: valid and ready
        each follow a two-state Markov chain (long bursts of back-pressure); None: each cycle
        is drawn on its own
    idle : ``"random"``: the input payload carries random bits in every cycle where valid is
        low (a unit that samples its input without valid fails); ``"hold"``: it keeps the
        last payload offered
    seed : int, seeds the stalls and the idle payloads
    vcd : str, a VCD file to write (through a temporary file and a rename), or None
    reset_at : int, a cycle at which the sync reset is asserted, or None. The reset holds for
        ``reset_cycles`` cycles, with no transfer on either side; every vector accepted before
        it and not yet out must never come out, and those fed after it must come out right.
    model : the function ``(a, n, config) -> FixedResult`` the outputs must match
    check_budget : bool, check the float error of every non-pole output against the budget,
        where the budget has a bound (``SimResult.budget_note`` says what went unchecked)
    check_timing : bool, check every cycle's ``in_ready`` and ``out_valid`` against the
        lockstep pipeline of ``unit.latency`` stages and the schedule's forbidden distances
        (:mod:`sim.timing`; with run-time skip, which vectors take the short path is the
        model's SKIP flag): mismatches of kind ``"timing"``
    cull : (k,) of 0 and 1, the ``cull`` input of a unit with run-time skip
        (``config.skip``), passed to ``model`` too; None: 0 for every vector. Outputs on
        the short path are checked bit for bit, not against the budget.
    frame : (k, 3) int64, the fc, fs codes and fw bits of a unit in the asset's frame
        (``config.frame``), passed to ``model`` too; None: the identity rotation.

    Returns
    -------
    SimResult
    """
    a, n, floats, p_in, p_out = _check_args(a, n, config, floats, p_in, p_out, reset_at,
                                            reset_cycles, mean_stall, idle)
    unit = TangentUnit(config) if unit is None else unit
    extra = extra_columns(len(a), config, cull=cull, frame=frame)
    given = {k: v for k, v in (("cull", cull), ("frame", frame)) if v is not None}
    expected = model(a, n, config, **given)
    out = _stream(unit, config, [*a.T, *n.T, *extra], a, n, expected, p_in=p_in, p_out=p_out,
                  mean_stall=mean_stall, idle=idle, seed=seed, vcd=vcd, reset_at=reset_at,
                  reset_cycles=reset_cycles, check_timing=check_timing)
    max_error = bound = float("nan")
    note = ""
    if check_budget:
        budget, max_error, bound, note = budget_violations(
            a, n, config, out["codes"], out["flags"], out["indices"], out["exp_flags"], floats,
            frame=frame)
        out["mismatches"] += budget
    return _result(out, max_error, bound, note)


def simulate_classic(a, t, b, n, config, *, unit=None, floats=None, p_in=0.0, p_out=0.0,
                     mean_stall=None, idle="random", seed=0, vcd=None, reset_at=None,
                     reset_cycles=1, model=classic_codes, check_budget=True,
                     check_timing=True):
    """:func:`simulate` for the classic baseline (:class:`models.families.classic.config.ClassicConfig`):
    the vector ``a`` and the frame's rows ``t``, ``b``, ``n``, each (k, 3) codes of
    ``config.in_format``; ``floats`` (k, 12) the unrounded a, t, b, n for the float check
    against normalize(M a) within the baseline's error bound (over the contract that the
    checked vectors keep: their shortest and longest M a, their longest row); ``model``
    ``(a, t, b, n, config) -> FixedResult``. Mismatches name ``a`` and the frame (t, b, n:
    nine codes) as their ``a`` and ``n``.

    Returns
    -------
    SimResult
    """
    rows = [as_codes(v, name) for v, name in ((a, "a"), (t, "t"), (b, "b"), (n, "n"))]
    if len({len(v) for v in rows}) != 1:
        raise ValueError(f"`a`, `t`, `b` and `n` must have the same length, not "
                         f"{', '.join(str(len(v)) for v in rows)}")
    a, frame, floats, p_in, p_out = _check_args(
        rows[0], np.concatenate(rows[1:], axis=1), config, floats, p_in, p_out, reset_at,
        reset_cycles, mean_stall, idle, frame=True)
    unit = TangentUnit(config) if unit is None else unit
    expected = model(a, frame[:, :3], frame[:, 3:6], frame[:, 6:], config)
    out = _stream(unit, config, [*a.T, *frame.T], a, frame, expected, p_in=p_in, p_out=p_out,
                  mean_stall=mean_stall, idle=idle, seed=seed, vcd=vcd, reset_at=reset_at,
                  reset_cycles=reset_cycles, check_timing=check_timing)
    max_error = bound = float("nan")
    note = ""
    if check_budget:
        budget, max_error, bound, note = classic_budget_violations(
            a, frame, config, out["codes"], out["flags"], out["indices"], out["exp_flags"],
            floats)
        out["mismatches"] += budget
    return _result(out, max_error, bound, note)


def _stream(unit, config, columns, a, n, expected, *, p_in, p_out, mean_stall, idle, seed,
            vcd, reset_at, reset_cycles, check_timing):
    """Run the ``columns`` (one per input port, in port order) through ``unit`` and compare
    the outputs with ``expected`` bit for bit, the handshakes with the stream's rules and
    the lockstep timing: a dict of what :class:`SimResult` needs."""
    i_layout, o_layout = unit.i.payload.shape(), unit.o.payload.shape()
    payloads = pack_fields(columns, i_layout, input_names(config))
    run = _Run(unit, payloads, p_in=p_in, p_out=p_out, mean_stall=mean_stall, idle=idle,
               seed=seed, reset_at=reset_at, reset_cycles=reset_cycles)
    elapsed = run.simulate(vcd)
    got = unpack_fields(run.outputs, o_layout, OUTPUTS)
    codes, flags = np.ascontiguousarray(got[:3].T), got[3]
    exp_flags = rtl_flags(expected.flags, config)
    seq = np.array(run.expected, dtype=np.int64)
    indices = np.full(len(codes), -1, dtype=np.int64)
    indices[:min(len(seq), len(codes))] = seq[:len(codes)]
    mismatches = compare_outputs(a, n, codes, flags, expected.codes, exp_flags, seq,
                                 np.array(run.flushed, dtype=np.int64), len(run.accepted))
    mismatches += [Mismatch("protocol", -1, position, (), (), None, None,
                            f"cycle {cycle}: a stalled output dropped valid or changed")
                   for cycle, position in run.unheld]
    record = np.frombuffer(bytes(run.record), dtype=np.uint8)
    if check_timing:
        # Which of the vectors accepted took the short path of run-time skip (in order).
        skips = (expected.flags[np.array(run.accepted, dtype=np.int64)] & int(Flag.SKIP)) != 0
        mismatches += stream_timing_mismatches(record, config, operator.index(unit.latency),
                                               skips=skips)
    return {"run": run, "codes": codes, "flags": flags, "indices": indices,
            "exp_flags": exp_flags, "mismatches": mismatches, "record": record,
            "elapsed": elapsed}


def _result(out, max_error, bound, note):
    run = out["run"]
    return SimResult(codes=out["codes"], flags=out["flags"], indices=out["indices"],
                     accepted=np.array(run.accepted, dtype=np.int64),
                     accepted_at=np.array(run.accepted_at, dtype=np.int64),
                     delivered_at=np.array(run.delivered_at, dtype=np.int64),
                     flushed=np.array(run.flushed, dtype=np.int64), cycles=run.cycles,
                     record=out["record"], elapsed_s=out["elapsed"],
                     mismatches=tuple(out["mismatches"]), max_error=max_error,
                     error_bound=bound, budget_note=note)


class _Run:
    """The drive-and-collect testbench and its bookkeeping."""

    def __init__(self, unit, payloads, *, p_in, p_out, mean_stall, idle, seed, reset_at,
                 reset_cycles):
        self.unit, self.payloads = unit, payloads
        self.p_in, self.p_out, self.mean_stall, self.seed = p_in, p_out, mean_stall, seed
        self.idle = idle
        self.reset_at, self.reset_cycles = reset_at, reset_cycles
        self.bench = Bench(unit)
        latency = operator.index(unit.latency)
        ii = operator.index(unit.ii)
        #: Cycles with the output ready and nothing moving before the unit counts as hung.
        self.patience = 4 * (latency + ii) + 32
        #: Cycles with the output ready after the last expected output, to catch extra ones.
        self.tail = latency + 2 * ii + 8
        self.outputs, self.accepted, self.expected, self.flushed = [], [], [], []
        #: Cycles of each input and output transfer, and (cycle, output position) wherever a
        #: stalled output dropped valid or changed its payload.
        self.accepted_at, self.delivered_at, self.unheld = [], [], []
        #: One byte per cycle: the bits of :mod:`sim.timing` (valid, ready, reset).
        self.record = bytearray()
        self.cycles = 0

    def simulate(self, vcd):
        if vcd is None:
            return self._simulate(None)
        # The VCD's temporary file first: the testbench's coroutine is made with the
        # simulator, and a write error after that would leave it never awaited.
        with atomic_output(vcd, suffix=".vcd") as tmp:
            return self._simulate(tmp)

    def _simulate(self, vcd):
        sim = Simulator(self.bench)
        sim.add_clock(CLOCK_PERIOD, domain=self.bench.domain)
        sim.add_testbench(self._testbench)
        start = time.perf_counter()
        if vcd is None:
            sim.run()
        else:
            with sim.write_vcd(vcd):
                sim.run()
        return time.perf_counter() - start

    async def _testbench(self, ctx):
        payloads, bench = self.payloads, self.bench
        drive, sense = bench.drive, bench.sense
        valid_bit, ready_bit, rst_bit = bench.valid_bit, bench.ready_bit, bench.rst_bit
        out_valid_bit, in_ready_bit, out_mask = (bench.out_valid_bit, bench.in_ready_bit,
                                                 bench.out_mask)
        outputs, accepted, expected, flushed = (self.outputs, self.accepted, self.expected,
                                                self.flushed)
        accepted_at, delivered_at, unheld = self.accepted_at, self.delivered_at, self.unheld
        stalled = None          # the output word held back by ready low in the last cycle
        rng = np.random.default_rng(self.seed)
        record = self.record
        width = bench.valid_bit.bit_length() - 1
        junk = [int.from_bytes(rng.bytes((width + 7) // 8), "little") & (bench.valid_bit - 1)
                for _ in range(_JUNK)] if self.idle == "random" else None
        count = len(payloads)
        reset_at = -1 if self.reset_at is None else self.reset_at
        reset_end = reset_at + self.reset_cycles if self.reset_at is not None else -1
        patience, tail = self.patience, self.tail
        trigger = ctx.tick().sample(sense)
        k = 0                   # the next vector to offer
        offering = False        # it is offered (valid stays up until it is accepted)
        payload = 0             # the payload bits last driven (kept while valid is low)
        driven = 0
        idle = waited = 0
        cycle = 0
        offer_draw = ready_draw = ()
        while True:
            block = cycle % _DRAW_BLOCK
            if block == 0:
                offer_draw = (~stall_pattern(_DRAW_BLOCK, self.p_in, rng,
                                             mean_stall=self.mean_stall)).tolist()
                ready_draw = (~stall_pattern(_DRAW_BLOCK, self.p_out, rng,
                                             mean_stall=self.mean_stall)).tolist()
            in_reset = reset_at <= cycle < reset_end
            if in_reset:
                if cycle == reset_at:
                    flushed.extend(expected[len(outputs):])
                    del expected[len(outputs):]
                offering = False
                valid = ready = False
                word = payload | rst_bit
            else:
                if not offering and k < count:
                    offering = offer_draw[block]
                valid = offering
                ready = ready_draw[block]
                if valid:
                    payload = payloads[k]
                elif junk is not None:
                    payload = junk[cycle % _JUNK]
                word = payload | (valid_bit if valid else 0) | (ready_bit if ready else 0)
            if word != driven:
                ctx.set(drive, word)
                driven = word
            _, _, sensed = await trigger
            record.append((valid and IN_VALID) | (ready and OUT_READY)
                          | (IN_READY if sensed & in_ready_bit else 0)
                          | (OUT_VALID if sensed & out_valid_bit else 0)
                          | (RESET if in_reset else 0))
            moved = False
            # A stream output must keep valid and its payload until it is taken.
            if stalled is not None and not in_reset and \
                    (not sensed & out_valid_bit or sensed & out_mask != stalled):
                unheld.append((cycle, len(outputs)))
            stalled = (sensed & out_mask if sensed & out_valid_bit and not ready and not in_reset
                       else None)
            if valid and sensed & in_ready_bit:
                accepted.append(k)
                accepted_at.append(cycle)
                expected.append(k)
                k += 1
                offering = False
                moved = True
            if ready and sensed & out_valid_bit:
                outputs.append(sensed & out_mask)
                delivered_at.append(cycle)
                # Progress only where it answers a vector taken: outputs with none in flight
                # (a unit that takes input without in_ready floods them) end the run after
                # its patience, not never.
                moved = moved or len(outputs) <= len(expected)
            cycle += 1
            done = k == count and len(outputs) >= len(expected)
            if done and cycle >= reset_end:
                waited += ready
                if waited >= tail:
                    break
            elif moved or in_reset or done:
                idle = 0
            else:
                # Only a cycle where something could move counts (input offered, or a
                # vector in flight, and the output ready).
                idle += ready and (valid or len(outputs) < len(expected))
                if idle > patience:
                    break
        self.cycles = cycle
