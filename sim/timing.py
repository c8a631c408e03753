"""The timing a lockstep pipeline owes its streams, checked from a record of every cycle.

The unit (:mod:`rtl.tangent_unit`) moves in lockstep: every register advances in a cycle where
the output stage is empty or the consumer is ready (``advance = ~out_valid | out_ready``) and
holds otherwise. A vector accepted in cycle ``a`` sits in stage ``k`` in every cycle ``t``
where ``k`` advances happened in ``[a, t)``; it is at the output (``out_valid``) in stage
``latency``. A new vector may enter exactly when the pipeline advances and no vector sits at a
forbidden distance of the schedule (:attr:`rtl.schedule.Schedule.forbidden`); ``in_ready`` is
low while reset is held. So from the record of ``in_valid`` and ``out_ready`` (what the bench
drove) and the transfers the unit made, ``in_ready`` and ``out_valid`` are known in every
cycle: the unit must neither take a vector it has no room for nor hold one off when it has
room (a throughput loss), and must deliver each vector exactly when it reaches the output.

The check is by induction on the cycles: where the record agreed with the lockstep pipeline up
to cycle ``t - 1``, the advances before ``t``, and so the stage of every vector in cycle
``t``, are the pipeline's own. Vectorized: a vector's stage is a difference of the cumulative
advance count.
"""

import numpy as np

__all__ = ["IN_VALID", "OUT_READY", "IN_READY", "OUT_VALID", "RESET", "timing_errors",
           "closed_timing_errors"]

#: Bits of a cycle record (one small int per cycle).
IN_VALID, OUT_READY, IN_READY, OUT_VALID, RESET = 1, 2, 4, 8, 16


def _segment(record, latency, forbidden, start, soft=(), skips=None):
    """Errors in one stretch of cycles that starts with an empty pipeline (``skips``: one
    bool per input transfer of the stretch)."""
    in_valid = (record & IN_VALID) != 0
    out_ready = (record & OUT_READY) != 0
    in_ready = (record & IN_READY) != 0
    out_valid = (record & OUT_VALID) != 0
    advance = ~out_valid | out_ready
    before = np.concatenate([[0], np.cumsum(advance)])          # advances before each cycle
    position = before[:-1]
    occupied = np.zeros(int(before[-1]) + latency + 2, dtype=bool)
    occupied[position[in_valid & in_ready]] = True              # the advance count at entry
    # Vectors in flight that are not on the short path of run-time skip.
    whole = occupied.copy()
    if len(soft):
        whole[position[in_valid & in_ready][np.asarray(skips, dtype=bool)]] = False

    def at(distance, where=occupied):
        """A vector (of ``where``) sits ``distance`` stages in, in each cycle."""
        index = position - distance
        return np.where(index >= 0, where[np.maximum(index, 0)], False)

    want_valid = at(latency)
    blocked = np.zeros(len(record), dtype=bool)
    for distance in forbidden:
        blocked |= at(distance)
    for distance in soft:
        blocked |= at(distance, whole)
    want_ready = advance & ~blocked
    errors = []
    for t in np.flatnonzero(out_valid != want_valid)[:1].tolist():
        errors.append((start + t, f"out_valid {int(out_valid[t])}, the lockstep pipeline has "
                                  f"{'a' if want_valid[t] else 'no'} vector at its output"))
    for t in np.flatnonzero(in_ready != want_ready)[:1].tolist():
        why = ("it advances and no vector is at a forbidden distance" if want_ready[t] else
               "the output is stalled" if not advance[t] else
               "a vector in flight is at a forbidden distance")
        errors.append((start + t, f"in_ready {int(in_ready[t])}, but {why}"
                                  + (" (a throughput loss)" if want_ready[t] else "")))
    return errors


def timing_errors(record, latency, forbidden, *, soft=(), skips=None):
    """Cycles where the record leaves the lockstep pipeline's timing.

    Parameters
    ----------
    record : (cycles,) int array, bits :data:`IN_VALID` .. :data:`RESET` of each cycle
        (valid and ready as driven and as the unit answered, before the clock edge); the
        pipeline is empty in cycle 0
    latency : int, the stage of the output
    forbidden : iterable of int, the schedule's forbidden distances
    soft : iterable of int, distances forbidden unless the vector in flight there takes the
        short path of run-time skip (:class:`rtl._dataflow.SkipPlan`)
    skips : (transfers,) bool, for ``soft``: each input transfer of the record, in order,
        took the short path

    Returns
    -------
    list of (cycle, message): the first disagreement of ``out_valid`` and of ``in_ready``
    in each stretch between resets, in cycle order
    """
    record = np.asarray(record, dtype=np.int64)
    forbidden, soft = sorted(forbidden), sorted(soft)
    taken = ((record & IN_VALID) != 0) & ((record & IN_READY) != 0)
    if soft and (skips is None or len(skips) != np.count_nonzero(taken)):
        raise ValueError(f"`skips` must give each of the record's "
                         f"{np.count_nonzero(taken)} input transfers")
    before = np.concatenate([[0], np.cumsum(taken)])          # transfers before each cycle
    in_reset = (record & RESET) != 0
    errors = [(int(t), "in_ready 1 while reset is held")
              for t in np.flatnonzero(in_reset & ((record & IN_READY) != 0))[:1]]
    # Stretches between resets; the pipeline is empty after a reset cycle.
    edges = np.flatnonzero(np.diff(np.concatenate([[1], in_reset.astype(np.int8), [1]])))
    for start, stop in zip(edges[::2], edges[1::2]):
        part = None if not soft else np.asarray(skips)[before[start]:before[stop]]
        errors += _segment(record[start:stop], latency, forbidden, int(start), soft, part)
    return sorted(errors)


def closed_timing_errors(record, latency, forbidden, depth, *, soft=(), skips=None):
    """As :func:`timing_errors`, for a timing-closed unit (``Config.timing = "closed"``): its
    pipeline of ``latency`` stages never stalls and writes each result into an output FIFO;
    ``out_valid`` is the FIFO's "not empty" (a result is readable the cycle after it is
    written), and ``in_ready`` holds exactly where fewer than ``depth`` vectors are in the
    unit (accepted and not yet delivered), no vector sits at a forbidden distance, and reset
    is not held (``soft``, ``skips``: as :func:`timing_errors` takes them).

    Returns
    -------
    list of (cycle, message): the first disagreement of ``out_valid`` and of ``in_ready``
    """
    record = np.asarray(record, dtype=np.int64)
    forbidden, soft = set(forbidden), set(soft)
    skips = iter(() if skips is None else np.asarray(skips, dtype=bool).tolist())
    entered = []                    # (cycle, short path) of the vectors still in the pipeline
    stored = inside = 0
    errors, seen = [], set()
    for t, bits in enumerate(record.tolist()):
        if bits & RESET:
            if bits & IN_READY and "reset" not in seen:
                errors.append((t, "in_ready 1 while reset is held"))
                seen.add("reset")
            entered, stored, inside = [], 0, 0
            continue
        out_valid = stored > 0
        blocked = any(t - a in forbidden or (t - a in soft and not short)
                      for a, short in entered)
        in_ready = inside < depth and not blocked
        if bool(bits & OUT_VALID) != out_valid and "valid" not in seen:
            errors.append((t, f"out_valid {int(bool(bits & OUT_VALID))}, the output buffer "
                              f"holds {stored} result(s)"))
            seen.add("valid")
        if bool(bits & IN_READY) != in_ready and "ready" not in seen:
            why = ("fewer than the buffer's depth are in the unit and no vector is at a "
                   "forbidden distance" if in_ready else
                   f"{inside} vectors are in the unit (the buffer holds {depth})"
                   if inside >= depth else "a vector in flight is at a forbidden distance")
            errors.append((t, f"in_ready {int(bool(bits & IN_READY))}, but {why}"
                              + (" (a throughput loss)" if in_ready else "")))
            seen.add("ready")
        taken = bits & IN_VALID and bits & IN_READY
        delivered = bits & OUT_VALID and bits & OUT_READY
        written = sum(1 for a, _ in entered if t - a == latency)
        entered = [(a, short) for a, short in entered if t - a < latency]
        if taken:
            entered.append((t, next(skips, False)))
        stored += written - bool(delivered)
        inside += bool(taken) - bool(delivered)
    return sorted(errors)
