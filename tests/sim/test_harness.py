"""The harness itself: it must report every kind of wrong unit, and refuse bad arguments."""

import os

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.fixed_model import FixedResult, transform_codes
from tangent_unit.rtl._dataflow import plan
from tangent_unit.rtl.tangent_unit import TangentUnit
from tangent_unit.rtl.schedule import schedule_for
from tangent_unit.sim import random_vectors, simulate
from tangent_unit.sim.stalls import stall_pattern
from tangent_unit.sim.timing import IN_READY, IN_VALID, OUT_READY, OUT_VALID, RESET, timing_errors
from ._faults import make_fault

pytestmark = pytest.mark.sim

#: The fastest schedule: the harness's own checks do not depend on which one runs.
CONFIG = preset("paper-pipelined")
#: Vectors of each run here.
VECTORS = 300
STALL = 0.5


@pytest.fixture(scope="module")
def stream():
    return random_vectors(VECTORS, CONFIG, seed=11)


def _run(stream, **options):
    a, n, floats = stream
    options.setdefault("p_in", STALL)
    options.setdefault("p_out", STALL)
    return simulate(a, n, CONFIG, floats=floats, seed=12, **options)


def test_a_working_unit_passes(stream):
    result = _run(stream)
    assert result.ok, result.summary()
    assert result.cycles >= VECTORS and result.cycles_per_s > 0
    assert result.summary().startswith(f"{VECTORS} outputs, {VECTORS} accepted, 0 flushed, ")


def test_a_wrong_model_is_reported_at_the_vector(stream):
    a, n, _ = stream

    def off_by_one(a, n, config):
        right = transform_codes(a, n, config)
        codes = right.codes.copy()
        codes[7, 2] += 1
        return FixedResult(codes=codes, flags=right.flags)

    result = _run(stream, model=off_by_one)
    assert [(m.kind, m.index, m.position) for m in result.mismatches] == [("bits", 7, 7)]
    m = result.mismatches[0]
    right = transform_codes(a[7:8], n[7:8], CONFIG)
    assert m.got == (*right.codes[0].tolist(), int(right.flags[0]))
    assert m.expected == (m.got[0], m.got[1], m.got[2] + 1, m.got[3])
    assert m.a == tuple(a[7].tolist()) and m.n == tuple(n[7].tolist())
    assert m.note == "matches no vector's output"
    assert str(m).startswith("bits: vector 7 at output 7, a=(")


def test_a_wrong_bit_is_reported(stream):
    result = _run(stream, unit=make_fault("flip-bit", TangentUnit(CONFIG)))
    odd = np.flatnonzero(transform_codes(stream[0], stream[1], CONFIG).codes[:, 0] & 1)
    assert {m.kind for m in result.mismatches} == {"bits"}
    assert [m.index for m in result.mismatches] == odd.tolist()


def test_outputs_lost_under_back_pressure_are_reported(stream):
    result = _run(stream, unit=make_fault("drop-under-stall", TangentUnit(CONFIG)))
    assert result.count("missing") == VECTORS - len(result.codes) > 0
    assert {m.note for m in result.mismatches if m.kind == "missing"} == {"never came out"}
    notes = [m.note for m in result.mismatches if m.kind == "bits"]
    assert notes and all(note.startswith("the output of vector ") for note in notes)


def test_duplicated_outputs_are_reported(stream):
    result = _run(stream, unit=make_fault("duplicate", TangentUnit(CONFIG)))
    assert len(result.codes) > VECTORS
    assert result.count("extra") == len(result.codes) - VECTORS
    first = result.mismatches[0]
    assert first.kind == "bits" and first.note == f"the output of vector {first.index - 1}"


def test_reordered_outputs_are_reported(stream):
    result = _run(stream, unit=make_fault("swap-pairs", TangentUnit(CONFIG)))
    first, second = result.mismatches[:2]
    assert (first.index, second.index) == (0, 1)
    assert first.note == "the output of vector 1" and second.note == "the output of vector 0"


def test_a_stalled_output_that_does_not_hold_is_reported(stream):
    result = _run(stream, unit=make_fault("change-under-stall", TangentUnit(CONFIG)))
    assert {m.kind for m in result.mismatches} == {"protocol"}
    assert result.count("bits") == 0 and len(result.codes) == VECTORS
    assert result.mismatches[0].note.endswith(": a stalled output dropped valid or changed")


def test_transfer_cycles_are_recorded(stream):
    result = _run(stream, p_in=0.0, p_out=0.0)
    timing = plan(CONFIG)
    assert len(result.accepted_at) == len(result.delivered_at) == VECTORS
    assert (np.diff(result.accepted_at) == timing.ii).all()
    assert (result.delivered_at - result.accepted_at == timing.latency).all()


def test_a_unit_that_stops_taking_input_is_reported(stream):
    result = _run(stream, unit=make_fault("stuck", TangentUnit(CONFIG)))
    assert len(result.accepted) == len(result.codes) == 1
    missing = [m for m in result.mismatches if m.kind != "timing"]
    assert [m.kind for m in missing] == ["missing"] * (VECTORS - 1)
    assert [m.index for m in missing] == list(range(1, VECTORS))
    assert missing[0].note == "never accepted: the unit stopped taking input"
    # The timing check sees it too: in_ready low where the pipeline has room.
    timing = [m for m in result.mismatches if m.kind == "timing"]
    assert len(timing) == 1 and timing[0].note.endswith("(a throughput loss)")


def test_outputs_with_no_vector_in_flight_do_not_keep_the_run_alive(stream):
    """A unit that stops taking input but keeps sending outputs: the outputs are no progress
    (the run used to go on for ever), so the run ends after its patience and reports them.
    Seen with the source mutant ``rtl-transfer-without-ready`` (the RTL takes a vector
    whenever in_valid is high), which hung the default run instead of failing it."""
    a, n, floats = stream
    result = simulate(a[:20], n[:20], CONFIG, floats=floats[:20], seed=12, p_in=STALL,
                      p_out=STALL, unit=make_fault("flood", TangentUnit(CONFIG)))
    assert len(result.accepted) == 1
    kinds = {m.kind for m in result.mismatches}
    assert {"missing", "extra"} <= kinds
    assert result.cycles < 1000


def test_outputs_surviving_a_reset_are_reported(stream):
    result = _run(stream, unit=make_fault("no-reset", TangentUnit(CONFIG)), p_out=0.9,
                  reset_at=200)
    assert len(result.flushed) > 0
    survivors = [m for m in result.mismatches if m.note.endswith("flushed by the reset")]
    assert survivors and survivors[0].note == (f"the output of vector {result.flushed[0]}, "
                                               f"flushed by the reset")


def test_an_output_outside_the_budget_is_reported(stream):
    a, n, floats = stream
    moved = floats.copy()
    moved[5, 0] += 0.1          # the "true" input is far from the one the unit saw
    result = simulate(a, n, CONFIG, floats=moved, seed=12)
    assert [(m.kind, m.index) for m in result.mismatches] == [("budget", 5)]
    assert result.mismatches[0].note.startswith("error ")
    assert result.max_error > result.error_bound


def test_reset_before_the_first_vector(stream):
    result = _run(stream, reset_at=0, reset_cycles=3)
    assert result.ok, result.summary()
    assert len(result.flushed) == 0 and len(result.codes) == VECTORS


def test_an_empty_stream(stream):
    a, n, _ = stream
    result = simulate(a[:0], n[:0], CONFIG, p_out=STALL)
    assert result.ok and result.codes.shape == (0, 3) and np.isnan(result.max_error)
    assert result.cycles > 0


def test_vcd_is_written_whole(stream, tmp_path):
    a, n, floats = stream
    path = tmp_path / "run.vcd"
    result = simulate(a[:20], n[:20], CONFIG, floats=floats[:20], vcd=str(path))
    assert result.ok, result.summary()
    text = path.read_text()
    assert "$enddefinitions" in text and "ready" in text
    assert os.listdir(tmp_path) == ["run.vcd"]


@pytest.mark.parametrize("options, message", [
    (dict(p_in=1.0), r"^`p_in` must be a probability in \[0, 1\), not 1\.0$"),
    (dict(p_out=-0.1), r"^`p_out` must be a probability in \[0, 1\), not -0\.1$"),
    (dict(reset_at=-1), r"^`reset_at` must be a cycle number \(an int >= 0\) or None, "
                        r"not -1$"),
    (dict(reset_cycles=0), r"^`reset_cycles` must be an int >= 1, not 0$"),
    (dict(mean_stall=0), r"^`mean_stall` must be a number of cycles >= 1 or None, not 0$"),
    (dict(idle="zero"), r"^`idle` must be one of 'random', 'hold', not 'zero'$"),
    (dict(floats=np.zeros((2, 6))), r"^`floats` must be a float array of shape \(300, 6\), "
                                    r"not float64 \(2, 6\)$"),
])
def test_bad_options(stream, options, message):
    a, n, _ = stream
    with pytest.raises(ValueError, match=message):
        simulate(a, n, CONFIG, **options)


def test_bad_codes(stream):
    a, n, _ = stream
    with pytest.raises(ValueError, match=r"^`a` must have shape \(n, 3\), not \(300, 2\)$"):
        simulate(a[:, :2], n, CONFIG)
    with pytest.raises(ValueError, match=r"^`n` must hold integer codes, not float64$"):
        simulate(a, n.astype(float), CONFIG)
    big = n.copy()
    big[4, 1] = 40000
    with pytest.raises(ValueError, match=r"^`n` must hold codes of s1\.14 \(-32768\.\.32767\), "
                                         r"not 40000 \(at row 4\)$"):
        simulate(a, big, CONFIG)
    with pytest.raises(ValueError, match=r"^`a` and `n` must have the same shape, "
                                         r"not \(300, 3\) and \(299, 3\)$"):
        simulate(a, n[1:], CONFIG)


def test_a_unit_that_samples_its_input_without_valid_is_caught(stream):
    # Random payloads while valid is low are what catches it: with the payload held, the
    # register it wrongly loads sees the same vector again, and every output is right.
    unit = lambda: make_fault("sample-without-valid", TangentUnit(CONFIG))
    held = _run(stream, unit=unit(), idle="hold", check_timing=False)
    assert held.ok, held.summary()
    result = _run(stream, unit=unit(), check_timing=False)
    assert result.count("bits") > 0 and len(result.codes) == VECTORS
    assert {m.kind for m in result.mismatches} <= {"bits", "budget"}


def test_a_pipeline_that_advances_only_on_ready_is_caught(stream):
    # Every output is right and in order: only the timing check sees the throughput loss.
    result = _run(stream, unit=make_fault("advance-on-ready", TangentUnit(CONFIG)),
                  mean_stall=20)
    assert {m.kind for m in result.mismatches} == {"timing"}, result.summary()
    assert any(m.note.endswith("(a throughput loss)") for m in result.mismatches)
    assert len(result.codes) == VECTORS


@pytest.mark.parametrize("name", ["paper", "paper-ii2", "paper-pipelined"])
def test_full_rate_is_one_vector_every_ii_cycles(name):
    config = preset(name)
    a, n, floats = random_vectors(100, config, seed=13)
    result = simulate(a, n, config, floats=floats)
    assert result.ok, result.summary()
    assert (np.diff(result.accepted_at) == schedule_for(config).ii).all()


def test_bursty_stalls_keep_the_timing(stream):
    result = _run(stream, mean_stall=30, p_in=0.3, p_out=0.6)
    assert result.ok, result.summary()
    ready = (result.record & OUT_READY) != 0
    # Long runs of ready low happened.
    runs = np.diff(np.flatnonzero(np.diff(np.concatenate([[1], ready, [1]]).astype(int))))[::2]
    assert runs.max() >= 60


def test_stall_pattern_statistics():
    rng = np.random.default_rng(0)
    stalled = stall_pattern(400_000, 0.4, rng, mean_stall=25)
    assert abs(stalled.mean() - 0.4) < 0.03
    edges = np.flatnonzero(np.diff(np.concatenate([[0], stalled, [0]]).astype(int)))
    lengths = edges[1::2] - edges[::2]
    assert 22 < lengths.mean() < 28
    assert abs(stall_pattern(100_000, 0.25, rng).mean() - 0.25) < 0.01
    assert not stall_pattern(1000, 0.0, rng, mean_stall=10).any()
    with pytest.raises(ValueError, match=r"^`mean_stall` must be a number of cycles >= 1, "
                                         r"not 0\.5$"):
        stall_pattern(10, 0.5, rng, mean_stall=0.5)


def _record(*cycles):
    """A record from strings of the letters v (in_valid), r (out_ready), i (in_ready),
    o (out_valid), x (reset)."""
    bits = dict(v=IN_VALID, r=OUT_READY, i=IN_READY, o=OUT_VALID, x=RESET)
    return np.array([sum(bits[c] for c in cycle) for cycle in cycles])


def test_timing_check_by_hand():
    # Latency 2, forbidden distance 1 (II = 2), ready always high.
    good = _record("vri", "vr", "vrio", "vr", "vrio", "r", "rio", "ri")
    assert timing_errors(good, 2, {1}) == []
    early = _record("vri", "vri", "vro", "rio", "ri")
    assert timing_errors(early, 2, {1}) == [
        (1, "in_ready 1, but a vector in flight is at a forbidden distance")]
    lazy = _record("vri", "vr", "vro", "vri", "vr", "vro")
    assert timing_errors(lazy, 2, {1}) == [
        (2, "in_ready 0, but it advances and no vector is at a forbidden distance "
            "(a throughput loss)")]
    late = _record("vri", "r", "r", "ro")
    assert (2, "out_valid 0, the lockstep pipeline has a vector at its output") in \
        timing_errors(late, 2, {1})
    # A stalled output stage holds the pipeline: no input, the output stays.
    stalled = _record("vri", "v", "vo", "vo", "vrio", "vr")
    assert timing_errors(stalled, 2, {1}) == []
    # Reset empties it; in_ready must be low while reset is held.
    reset = _record("vri", "x", "xi", "vri", "r", "rio")
    assert timing_errors(reset, 2, {1}) == [(2, "in_ready 1 while reset is held")]


def test_the_timing_closed_model_catches_a_wrong_ready_or_valid():
    # A real run of a timing-closed unit agrees with the model in every cycle; one flipped
    # in_ready (a throughput loss, or a vector taken with no room) or out_valid is caught.
    from tangent_unit.models.config import preset as _preset
    from tangent_unit.rtl._dataflow import plan as _plan
    from tangent_unit.rtl.tangent_unit import output_buffer_depth
    from tangent_unit.sim import random_vectors
    from tangent_unit.sim.timing import IN_READY, OUT_VALID, closed_timing_errors

    config = _preset("paper").replace(timing="closed")
    a, n, floats = random_vectors(60, config, seed=3)
    result = simulate(a, n, config, floats=floats, p_in=0.2, p_out=0.5, seed=4)
    assert result.ok, result.summary()
    timing = _plan(config)
    args = (timing.latency, timing.schedule.forbidden, output_buffer_depth(timing))
    assert closed_timing_errors(result.record, *args) == []
    for bit in (IN_READY, OUT_VALID):
        for cycle in (np.flatnonzero(result.record & bit)[3],
                      np.flatnonzero((result.record & bit) == 0)[3]):
            bad = result.record.copy()
            bad[cycle] ^= bit
            errors = closed_timing_errors(bad, *args)
            assert errors and errors[0][0] == cycle, (bit, cycle, errors)
