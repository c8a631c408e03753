"""The classic baseline's RTL, cycle by cycle under random and bursty stalls, against its
bit-exact model (every bit of x, y, z and the flags) and its float64 truth within its error
bound; its timing against the lockstep pipeline (or, timing-closed, the FIFO's)."""

import numpy as np
import pytest

from tangent_unit.models.families.classic.config import CLASSIC_PRESETS, classic_preset
from tangent_unit.models.families.classic.model import classic_codes, encode_frames, frame_inputs
from tangent_unit.models.families.classic.stress import classic_cases
from tangent_unit.models.flags import Flag
from tangent_unit.sim.harness import simulate_classic

pytestmark = pytest.mark.sim

#: Interpolated frames per configuration, and vectors of each stress case.
FRAMES = 600
CASE_VECTORS = 48
STALL = 0.25
HEAVY_STALL = 0.75
MEAN_STALL = 30


def _vectors(config, seed):
    """Interpolated frames, every stress case (outside the table too) and arbitrary codes,
    with their unrounded floats (the arbitrary codes' own values)."""
    parts = [frame_inputs(FRAMES, seed=seed)]
    parts += [case.floats for case in classic_cases(config, seed=seed, count=CASE_VECTORS)]
    rng = np.random.default_rng(seed)
    fmt = config.in_format
    wild = [fmt.decode(rng.integers(fmt.min_code, fmt.max_code + 1, size=(64, 3)))
            for _ in range(4)]
    parts.append(tuple(wild))
    floats = tuple(np.concatenate([p[k] for p in parts]) for k in range(4))
    return encode_frames(*floats, config), np.concatenate(floats, axis=1)


@pytest.mark.parametrize("name", CLASSIC_PRESETS)
def test_bit_exact_under_stalls(name):
    config = classic_preset(name)
    codes, floats = _vectors(config, seed=1)
    expected = classic_codes(*codes, config)
    # Every path is exercised: saturations and the table's both ends.
    assert np.count_nonzero(expected.flags & Flag.SAT) > 100
    result = simulate_classic(*codes, config, floats=floats, p_in=STALL, p_out=STALL, seed=2)
    assert result.ok, result.summary()
    assert len(result.codes) == len(codes[0])
    assert np.array_equal(result.codes, expected.codes)
    # The float check ran on the vectors that keep a contract: the rest are flagged, or were
    # skipped with a note (the arbitrary codes leave the table's bound).
    assert result.max_error <= result.error_bound or result.budget_note


def test_float_check_within_the_bound():
    config = classic_preset("classic")
    floats = frame_inputs(400, seed=4)
    result = simulate_classic(*encode_frames(*floats, config), config,
                              floats=np.concatenate(floats, axis=1), p_in=STALL, p_out=STALL,
                              seed=3)
    assert result.ok and not result.budget_note
    assert 0 < result.max_error <= result.error_bound < 3e-4


@pytest.mark.parametrize("name", ["classic", "classic-closed"])
def test_back_pressure_and_reset(name):
    config = classic_preset(name)
    floats = frame_inputs(500, seed=5)
    codes = encode_frames(*floats, config)
    result = simulate_classic(*codes, config, floats=np.concatenate(floats, axis=1),
                              p_in=STALL, p_out=HEAVY_STALL, mean_stall=MEAN_STALL, seed=6)
    assert result.ok, result.summary()
    result = simulate_classic(*codes, config, p_in=STALL, p_out=STALL, seed=7, reset_at=300,
                              reset_cycles=3)
    assert result.ok, result.summary()
    assert len(result.flushed) > 0


def test_a_wrong_model_is_seen():
    """The harness compares with the model it is given: one that rounds differently fails."""
    config = classic_preset("classic")
    floats = frame_inputs(100, seed=8)

    def off_by_one(a, t, b, n, c):
        result = classic_codes(a, t, b, n, c)
        codes = result.codes.copy()
        codes[::7, 1] += 1
        return type(result)(codes=codes, flags=result.flags)

    result = simulate_classic(*encode_frames(*floats, config), config, model=off_by_one,
                              check_budget=False)
    assert result.count("bits") == len(range(0, 100, 7))


def test_argument_errors():
    config = classic_preset("classic")
    a, t, b, n = encode_frames(*frame_inputs(4, seed=9), config)
    with pytest.raises(ValueError, match=r"^`a`, `t`, `b` and `n` must have the same length, "
                                         r"not 4, 3, 4, 4$"):
        simulate_classic(a, t[:3], b, n, config)
    big = b.copy()
    big[2, 1] = 40000
    with pytest.raises(ValueError, match=r"^`b` must hold codes of s1\.14 \(-32768\.\.32767\), "
                                         r"not 40000 \(at row 2\)$"):
        simulate_classic(a, t, big, n, config)
    with pytest.raises(ValueError, match=r"^`floats` must be a float array of shape \(4, 12\), "
                                         r"not float64 \(4, 6\)$"):
        simulate_classic(a, t, b, n, config, floats=np.zeros((4, 6)))
