"""The self-test's pseudo-random source: a 32-bit Galois LFSR, advanced :data:`LEAP` steps
at a time, in Python (one step after another) and as the XOR network the hardware computes
the same leap with (the matrix over GF(2) of :data:`LEAP` steps).

The feedback mask :data:`TAPS` is the polynomial x^32 + x^22 + x^2 + x + 1; the step matrix
has order 2^32 - 1 (every nonzero state is visited before it repeats), which
``tests/fpga/test_lfsr.py`` proves from the matrix itself.
"""

import numpy as np

__all__ = ["WIDTH", "TAPS", "LEAP", "step", "leap", "leap_rows", "states"]

#: Bits of the state.
WIDTH = 32
#: The feedback mask of the right-shifting Galois LFSR: taps 32, 22, 2, 1.
TAPS = 0x80200003
#: Steps per vector: every bit of the state is new for each vector.
LEAP = 32
_MASK = (1 << WIDTH) - 1


def step(state):
    """One step: shift right, and XOR the taps in where the bit shifted out was 1."""
    return (state >> 1) ^ (TAPS if state & 1 else 0)


def leap(state, steps=LEAP):
    """``steps`` steps, one after another."""
    for _ in range(steps):
        state = step(state)
    return state


def leap_rows(steps=LEAP):
    """The leap as ``WIDTH`` bit masks: bit ``i`` of the state after ``steps`` steps is the
    XOR of the state bits that row ``i`` selects (the step is linear over GF(2), so the images
    of the unit states say it all)."""
    columns = [leap(1 << j, steps) for j in range(WIDTH)]
    return [sum(((columns[j] >> i) & 1) << j for j in range(WIDTH)) for i in range(WIDTH)]


def _apply(rows, values):
    """The matrix of ``rows`` applied to each state of ``values`` ((n,) uint64), through one
    lookup table per byte of the state (the map is linear, so the bytes' images XOR)."""
    out = np.zeros_like(values)
    for k in range(WIDTH // 8):
        images = [sum(((row >> (8 * k + j)) & 1) << i for i, row in enumerate(rows))
                  for j in range(8)]
        table = np.zeros(256, dtype=np.uint64)
        for byte in range(256):
            for j in range(8):
                if byte >> j & 1:
                    table[byte] ^= np.uint64(images[j])
        out ^= table[(values >> np.uint64(8 * k)) & np.uint64(255)]
    return out


def _matmul(a, b):
    """Rows of the product of the matrices of rows ``a`` and ``b`` (``a`` after ``b``)."""
    out = []
    for row in a:
        total = 0
        for j in range(WIDTH):
            if row >> j & 1:
                total ^= b[j]
        out.append(total)
    return out


def states(seed, count, steps=LEAP):
    """The ``count`` states that start at ``seed`` and each leap ``steps`` from the one
    before (``seed`` first), as (count,) uint64: the first by :func:`leap`, then the known
    block of states leaps as a whole to the next block of the same length (the matrix of
    that many leaps, squared each time), so a million states take a fraction of a second.

    Raises
    ------
    ValueError
        ``seed`` is not a nonzero ``WIDTH``-bit integer (zero is the one state that never
        leaves itself).
    """
    if not isinstance(seed, int) or isinstance(seed, bool) or not 0 < seed <= _MASK:
        raise ValueError(f"`seed` must be an integer between 1 and {_MASK:#x}, not {seed!r}")
    if not isinstance(count, int) or isinstance(count, bool) or count < 0:
        raise ValueError(f"`count` must be an int >= 0, not {count!r}")
    out = np.array([seed], dtype=np.uint64)
    jump = leap_rows(steps)             # the matrix of len(out) leaps
    while len(out) < count:
        out = np.concatenate([out, _apply(jump, out)])
        jump = _matmul(jump, jump)
    return out[:count]
