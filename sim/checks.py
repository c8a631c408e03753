"""The float check: every output against the float64 reference, within the error budget."""

from typing import NamedTuple

import numpy as np

from tangent_unit.models.axes import axis_index
from tangent_unit.models.families import family_of
from tangent_unit.models.families.classic.bound import Contract, classic_bound
from tangent_unit.models.families.classic.model import classic_reference
from tangent_unit.models.budget import NoBound, error_bound
from tangent_unit.models.fixed_model import decode_frame
from tangent_unit.models.flags import Flag, in_asset_frame
from tangent_unit.models.reference import asset_rotation, closed_form, normalize
from tangent_unit.rtl._dataflow import plan
from tangent_unit.rtl.tangent_unit import output_buffer_depth
from .results import Mismatch
from .timing import closed_timing_errors, timing_errors

__all__ = ["float_errors", "budget_violations", "classic_budget_violations", "compare_outputs",
           "timing_mismatches", "stream_timing_mismatches", "stream_reference", "StreamReference",
           "BOUND_BINS"]

#: |Ny| is split into this many bins; a vector is held to the bound of the largest |Ny| in its
#: bin (the bound grows with |Ny|), so the bound is computed at most this many times.
BOUND_BINS = 256


def float_errors(a, n, codes, config, *, floats=None, frame=None):
    """Largest absolute error of any component of each output against formula (9) in float64.

    Parameters
    ----------
    a, n : (m, 3) int64, ``config.in_format``, the inputs of each output
    codes : (m, 3) int64, ``config.out_format``
    floats : (m, 6) float64, the inputs before quantization (default: the decoded codes)
    frame : (m, 3) int64, the fc, fs codes and fw bits of a unit in the asset's frame (the
        reference is rotated by the decoded fc, fs; None: the identity)

    Returns
    -------
    error : (m,) float64
    ny : (m,) float64, |Ny| of the input the reference used (N's component along the
        configuration's reference axis)
    """
    if floats is None:
        af, nf = config.in_format.decode(a), config.in_format.decode(n)
    else:
        af, nf = floats[:, :3], floats[:, 3:]
    if family_of(config).renormalizes:
        # The renormalizing datapath treats N as a unit vector whatever its rounding (its
        # bound is against the frame of N / |N|); formula (9) in float64 would turn that
        # frame by (|N| - 1) R^2 where the decoded codes are not unit.
        nf = normalize(nf)
    ref = closed_form(af, nf, axis=config.axis)
    if in_asset_frame(config) and frame is not None:
        ref = asset_rotation(ref, decode_frame(frame, config))
    got = config.out_format.decode(codes)
    return np.abs(got - ref).max(axis=1), np.abs(nf[:, axis_index(config.axis)])


def _bounds(config, ny):
    """The error bound for each |Ny| (that of the largest |Ny| in its bin); infinite, with the
    budget's reason, where it has none."""
    bins, inverse = np.unique(np.ceil(ny * BOUND_BINS), return_inverse=True)
    top = np.zeros(len(bins))
    np.maximum.at(top, inverse, ny)
    bounds, reason = np.empty(len(bins)), ""
    for k, t in enumerate(top):
        try:
            bounds[k] = error_bound(config, float(t))
        except NoBound as error:        # bins ascend: keep the reason at the lowest |Ny|
            bounds[k], reason = np.inf, reason or str(error)
    return bounds[inverse], reason


def budget_violations(a, n, config, codes, flags, indices, exp_flags, floats=None, frame=None):
    """Mismatches of kind ``"budget"``: outputs whose float error is above the bound.

    Outputs that belong to no vector (``indices`` -1), pole-flagged vectors (by the model
    or the unit) and those on the short path of run-time skip (flag SKIP: x and y are 0 by
    design, checked bit for bit against the model) are not checked.

    Returns
    -------
    mismatches : list of Mismatch
    max_error : float, the largest error checked (nan if none)
    bound : float, the largest bound used (nan if none)
    note : str, which outputs went unchecked because the budget has no bound there, or ""
    """
    positions, idx = _unflagged(indices, exp_flags, flags, Flag.POLE | Flag.SKIP)
    if positions.size == 0:
        return [], float("nan"), float("nan"), ""
    error, ny = float_errors(a[idx], n[idx], codes[positions], config,
                             floats=None if floats is None else floats[idx],
                             frame=None if frame is None else np.asarray(frame)[idx])
    bound, reason = _bounds(config, ny)
    bounded = np.isfinite(bound)
    note = ""
    if not bounded.all():
        note = (f"float check skipped: no error budget ({reason})" if not bounded.any() else
                f"float check skipped for {np.count_nonzero(~bounded)} outputs: no error "
                f"budget there ({reason})")
    if not bounded.any():
        return [], float("nan"), float("nan"), note
    mismatches = _over_bound(a, n, codes, flags, positions, idx, error, bound,
                             lambda j: f" at |Ny| = {ny[j]:.6f}")
    return mismatches, float(error[bounded].max()), float(bound[bounded].max()), note


def classic_budget_violations(a, frame, config, codes, flags, indices, exp_flags, floats=None):
    """:func:`budget_violations` of the classic baseline: every output not flagged SAT
    (by the model or the unit) against normalize(M a) in float64, within the baseline's
    bound over the contract its checked vectors keep (their shortest and longest M a,
    their longest row; A is taken as it is, a unit vector where ``floats`` are).

    Parameters
    ----------
    a : (k, 3) int64, frame : (k, 9) int64, t, b, n side by side
    floats : (k, 12) float64, the unrounded a, t, b, n (default: the decoded codes)
    """
    positions, idx = _unflagged(indices, exp_flags, flags, Flag.SAT)
    if positions.size == 0:
        return [], float("nan"), float("nan"), ""
    if floats is None:
        x = config.in_format.decode(np.concatenate([a, frame], axis=1)[idx])
    else:
        x = np.asarray(floats, dtype=np.float64)[idx]
    fa, ft, fb, fn = x[:, :3], x[:, 3:6], x[:, 6:9], x[:, 9:]
    length = np.linalg.norm(np.stack([np.sum(r * fa, axis=1) for r in (ft, fb, fn)], axis=1),
                            axis=1)
    rows = max(float(np.linalg.norm(r, axis=1).max()) for r in (ft, fb, fn))
    try:
        bound = classic_bound(config, Contract(float(length.min()), float(length.max()),
                                               rows)).bound
    except NoBound as error:
        return [], float("nan"), float("nan"), f"float check skipped: no error budget ({error})"
    got = config.out_format.decode(codes[positions])
    error = np.abs(got - classic_reference(fa, ft, fb, fn)).max(axis=1)
    mismatches = _over_bound(a, frame, codes, flags, positions, idx, error,
                             np.full(len(error), bound), lambda j: "")
    return mismatches, float(error.max()), bound, ""


def _unflagged(indices, exp_flags, flags, flag):
    """Output positions that belong to a vector and carry ``flag`` neither in the model's
    flags nor in the unit's, and the vector of each."""
    flag = int(flag)
    valid = indices >= 0
    check = valid.copy()
    check[valid] = (exp_flags[indices[valid]] & flag) == 0
    check &= (flags & flag) == 0
    positions = np.flatnonzero(check)
    return positions, indices[positions]


def _over_bound(a, other, codes, flags, positions, idx, error, bound, where):
    """A ``"budget"`` mismatch for each checked output whose error is not within its bound
    (NaN included); ``other`` is the rest of the vector's inputs, ``where(j)`` a note's tail."""
    return [Mismatch("budget", int(idx[j]), int(positions[j]), tuple(a[idx[j]].tolist()),
                     tuple(other[idx[j]].tolist()), None, _row(codes, flags, int(positions[j])),
                     f"error {error[j]:.3g} > bound {bound[j]:.3g}{where(j)}")
            for j in np.flatnonzero(~(error <= bound)).tolist()]


def _row(codes, flags, i):
    return (*(int(v) for v in codes[i]), int(flags[i]))


def compare_outputs(a, n, codes, flags, exp_codes, exp_flags, seq, flushed, accepted):
    """Bit-exact comparison of the outputs with the model, in order: mismatches of kinds
    ``"bits"``, ``"extra"`` and ``"missing"``.

    Parameters
    ----------
    a, n : (k, 3) int64, the input vectors
    codes, flags : (m, 3), (m,) int64, the outputs in order of arrival
    exp_codes, exp_flags : (k, 3), (k,) int64, the model's outputs of every input vector
    seq : (j,) int64, the vectors whose outputs are due, in order
    flushed : int64 array, vectors a reset discarded
    accepted : int, vectors from this one on were never taken by the unit
    """
    mismatches = []
    m = min(len(codes), len(seq))
    ok = np.ones(len(codes), dtype=bool)
    if m:
        idx = seq[:m]
        ok[:m] = (codes[:m] == exp_codes[idx]).all(axis=1) & (flags[:m] == exp_flags[idx])
    ok[m:] = False
    bad = np.flatnonzero(~ok)
    owner = {}
    if bad.size:
        # Tag every output by the vector whose expected output it is, to tell a lost,
        # duplicated or reordered vector from a wrong value.
        for i in range(len(exp_codes)):
            owner.setdefault(_row(exp_codes, exp_flags, i), []).append(i)
    flushed_set = set(flushed.tolist())
    for pos in bad.tolist():
        got = _row(codes, flags, pos)
        owners = owner.get(got, [])
        if owners:
            late = [o for o in owners if o in flushed_set]
            note = (f"the output of vector {late[0]}, flushed by the reset" if late else
                    f"the output of vector {owners[0]}"
                    + (f" (and {len(owners) - 1} others)" if len(owners) > 1 else ""))
        else:
            note = "matches no vector's output"
        if pos < len(seq):
            i = int(seq[pos])
            mismatches.append(Mismatch("bits", i, pos, tuple(a[i].tolist()), tuple(n[i].tolist()),
                                       _row(exp_codes, exp_flags, i), got, note))
        else:
            mismatches.append(Mismatch("extra", -1, pos, (), (), None, got, note))
    missing = [(int(i), "never came out") for i in seq[len(codes):]]
    missing += [(i, "never accepted: the unit stopped taking input")
                for i in range(accepted, len(a))]
    for i, note in missing:
        mismatches.append(Mismatch("missing", i, -1, tuple(a[i].tolist()), tuple(n[i].tolist()),
                                   _row(exp_codes, exp_flags, i), None, note))
    return mismatches


class StreamReference(NamedTuple):
    """The timing reference a unit's streams are held to (:mod:`sim.timing`).

    Attributes
    ----------
    closed : bool, the timing-closed form (a never-stalling pipeline and an output FIFO)
    stages : int, the reference pipeline's stages (the unit's latency, without a
        timing-closed unit's output buffer cycle)
    forbidden : frozenset of int, the forbidden distances of the schedule the RTL runs (a
        timing-closed one is re-timed)
    depth : int or None, the output buffer's depth (the credit), timing-closed only
    soft : frozenset of int, run-time skip's soft distances (forbidden unless the vector in
        flight there takes the short path; not in ``forbidden``), empty without skip
    """

    closed: bool
    stages: int
    forbidden: frozenset
    depth: object
    soft: frozenset = frozenset()


def stream_reference(config):
    """The :class:`StreamReference` of ``config``'s unit: the one source of the reference's
    parameters for the simulations (:func:`stream_timing_mismatches`) and the formal proof's
    shadow (:mod:`sim.formal`)."""
    timing = plan(config)
    soft = timing.skip.soft if timing.skip else frozenset()
    return StreamReference(timing.closed, timing.latency,
                           frozenset(timing.schedule.forbidden) - soft,
                           output_buffer_depth(timing) if timing.closed else None, soft)


def stream_timing_mismatches(record, config, latency, *, skips=None):
    """:func:`timing_mismatches` of a run of ``config``'s unit, against the reference its
    form needs: the lockstep pipeline of ``latency`` stages (the unit's) for the drawn form,
    the never-stalling pipeline and output FIFO for the timing-closed one; the forbidden
    distances are those of the schedule the RTL runs (a timing-closed one is re-timed).
    ``skips``: for a unit with run-time skip, one bool per input transfer of the record, in
    order: that vector took the short path (its soft distances then do not hold the next
    one off)."""
    reference = stream_reference(config)
    if reference.closed:
        return timing_mismatches(record, reference.stages, reference.forbidden,
                                 closed_depth=reference.depth, soft=reference.soft,
                                 skips=skips)
    return timing_mismatches(record, latency, reference.forbidden, soft=reference.soft,
                             skips=skips)


def timing_mismatches(record, latency, forbidden, *, closed_depth=None, soft=(), skips=None):
    """Mismatches of kind ``"timing"``: cycles where ``in_ready`` or ``out_valid`` leave the
    lockstep pipeline's timing (:func:`sim.timing.timing_errors`), or, given the output
    buffer's ``closed_depth``, a timing-closed unit's (:func:`sim.timing.closed_timing_errors`,
    ``latency`` then the pipeline's own, without the buffer's cycle); ``soft`` and
    ``skips`` as :func:`sim.timing.timing_errors` takes them."""
    if closed_depth is None:
        errors = timing_errors(record, latency, forbidden, soft=soft, skips=skips)
    else:
        errors = closed_timing_errors(record, latency, forbidden, closed_depth, soft=soft,
                                      skips=skips)
    return [Mismatch("timing", -1, -1, (), (), None, None, f"cycle {cycle}: {message}")
            for cycle, message in errors]
