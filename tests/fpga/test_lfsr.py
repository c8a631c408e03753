"""The self-test's LFSR: its period from the matrix itself, the leap matrix and the fast
state sequence against stepping one bit at a time."""

import numpy as np
import pytest

from tangent_unit.fpga import lfsr

PERIOD = 2**lfsr.WIDTH - 1
#: The prime factors of 2^32 - 1.
FACTORS = (3, 5, 17, 257, 65537)


def _mul(a, b):
    """Rows of the matrix product (``a`` applied after ``b``) over GF(2)."""
    out = []
    for row in a:
        total = 0
        for j in range(lfsr.WIDTH):
            if row >> j & 1:
                total ^= b[j]
        out.append(total)
    return out


def _power(rows, exponent):
    result = [1 << i for i in range(lfsr.WIDTH)]
    while exponent:
        if exponent & 1:
            result = _mul(result, rows)
        rows = _mul(rows, rows)
        exponent >>= 1
    return result


IDENTITY = [1 << i for i in range(lfsr.WIDTH)]


def test_one_step_has_the_full_period():
    """The step's matrix to the power 2^32 - 1 is the identity and to no power
    (2^32 - 1) / q for a prime factor q: its order is 2^32 - 1, every nonzero state is on
    one cycle."""
    step = lfsr.leap_rows(1)
    assert _power(step, PERIOD) == IDENTITY
    for q in FACTORS:
        assert _power(step, PERIOD // q) != IDENTITY, q


def test_a_planted_short_period_is_seen(monkeypatch):
    """The same check refuses a mask with a short cycle (the tap at bit 1 dropped)."""
    monkeypatch.setattr(lfsr, "TAPS", lfsr.TAPS & ~2)
    step = lfsr.leap_rows(1)
    full = _power(step, PERIOD) == IDENTITY and all(
        _power(step, PERIOD // q) != IDENTITY for q in FACTORS)
    assert not full


def test_the_leap_is_coprime_with_the_period():
    """32 steps a vector keep the whole cycle (gcd(32, 2^32 - 1) = 1)."""
    assert np.gcd(lfsr.LEAP, PERIOD) == 1


def test_leap_rows_are_the_leap():
    rows = lfsr.leap_rows()
    rng = np.random.default_rng(1)
    for state in map(int, rng.integers(1, 2**32, size=50)):
        by_rows = sum((bin(row & state).count("1") & 1) << i for i, row in enumerate(rows))
        assert by_rows == lfsr.leap(state)


def test_states_match_one_step_at_a_time():
    count = 3000        # past two doublings of the block, and not a power of two
    slow = [0x1D872B41]
    for _ in range(count - 1):
        slow.append(lfsr.leap(slow[-1]))
    fast = lfsr.states(0x1D872B41, count)
    assert fast.dtype == np.uint64
    assert fast.tolist() == slow


@pytest.mark.parametrize("seed", [0, 2**32, -1, 1.5, True])
def test_bad_seed(seed):
    with pytest.raises(ValueError, match=rf"^`seed` must be an integer between 1 and "
                                         rf"0xffffffff, not {seed!r}$"):
        lfsr.states(seed, 1)


def test_bad_count():
    with pytest.raises(ValueError, match=r"^`count` must be an int >= 0, not -1$"):
        lfsr.states(1, -1)
