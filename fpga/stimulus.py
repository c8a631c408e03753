"""What the self-test feeds the unit and what it expects back, in Python: the two vector
tables, the stream the LFSR draws from them, the output words and their CRC-32.

The stream. Each vector is one LFSR state (:mod:`fpga.lfsr`, a leap of 32 steps, so every
bit is new): bits 0-7 pick A from a table of 256, bits 8-15 pick N from another, bits 16-18
complement A's components and bits 19-21 N's (``~c = -c - 1``: a negation one code off,
which the hardware makes without a carry chain, and which keeps every code in range). Two
tables and six complement bits give 256 x 256 x 64 (four million) distinct pairs from
2 x 256 words of block RAM, chosen to exercise the datapath rather than to look like a
scene:

- A: half unit vectors, uniform on the sphere (the unit's normal use); half codes uniform
  over every code of the input format (|A| up to 2 sqrt(3)), which overflow the
  quantization points and test the saturation logic and the SAT flag. The model is
  bit-exact on any codes, so those outputs are predicted as exactly as the others.
- N: unit normals rounded to codes (a meaningful frame), |Ny| stratified: half the table in
  equal steps over [0, 1) (every part of a uniform ROM), half in geometric steps of
  1 - |Ny| from 1/2 down to one code (the segmented ROMs' small cells near the pole, where
  R grows), and the pole itself (|Ny| = 1: the pole policy and the POLE flag). The
  complement bits give both signs of Ny and every quadrant of the azimuth.

The check. Every output, x, y, z (``config.out_format`` codes, two's complement) and the
RTL's flag bits, is one word (x in the low bits; zeros up to a whole number of bytes); the
run's CRC-32 (ISO-HDLC, zlib's) over the words, each taken least significant byte first, is
:func:`expected_crc`. It is computed from the bit-exact model
(:func:`models.fixed_model.transform_codes`) with :func:`zlib.crc32`, independently of the
hardware's CRC (:class:`amaranth.lib.crc.Processor` over one word a cycle).
"""

import zlib

import numpy as np

from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.flags import RTL_FLAG_BITS
from tangent_unit.models.reference import normalize, unit_normal
from . import lfsr

__all__ = ["TABLE_BITS", "A_FLIP_BIT", "N_FLIP_BIT", "DEFAULT_SEED", "vector_tables",
           "stream", "word_width", "output_words", "expected_crc", "words_crc"]

#: log2 of each table's entries: bits 0-7 of a state index A, bits 8-15 N.
TABLE_BITS = 8
#: The first of the three bits that complement A's components (x, y, z); then N's.
A_FLIP_BIT = 2 * TABLE_BITS
N_FLIP_BIT = A_FLIP_BIT + 3
#: The LFSR's first state, unless told otherwise.
DEFAULT_SEED = 0x1D872B41
#: The tables are drawn from this NumPy seed (they are part of the design, not a choice).
_TABLE_SEED = 2024
_FLAG_MASK = (1 << RTL_FLAG_BITS) - 1
_CHUNK = 1 << 16


def _a_table(config, rng):
    fmt = config.in_format
    half = (1 << TABLE_BITS) // 2
    unit, _ = fmt.encode(normalize(rng.normal(size=(half, 3))))
    raw = rng.integers(fmt.min_code, fmt.max_code + 1, size=(half, 3))
    return np.concatenate([unit, raw]).astype(np.int64)


def _n_table(config, rng):
    fmt = config.in_format
    half = (1 << TABLE_BITS) // 2
    steps = (np.arange(half) + rng.uniform(size=half)) / half
    linear = steps
    # 1 - |Ny| from 2^-1 down to 2^-F (one code), one stratum each; the last entry is the pole.
    towards_pole = 1.0 - 2.0 ** -(1.0 + (fmt.frac_bits - 1) * steps)
    ny = np.concatenate([linear, towards_pole])
    ny[-1] = 1.0
    beta = rng.uniform(0.0, np.pi / 2, size=len(ny))
    codes, _ = fmt.encode(unit_normal(ny, beta))
    return codes.astype(np.int64)


def vector_tables(config):
    """The A and N tables of ``config``'s self-test (see the module's docstring).

    Returns
    -------
    a, n : (256, 3) int64, codes of ``config.in_format``
    """
    rng = np.random.default_rng(_TABLE_SEED)
    return _a_table(config, rng), _n_table(config, rng)


def _flips(states, first):
    """(count, 3) of 0 or -1 (all ones: a complement, XORed in) from three bits of each
    state from bit ``first``."""
    bits = (states[:, None] >> np.arange(first, first + 3, dtype=np.uint64)) & np.uint64(1)
    return -bits.astype(np.int64)


def stream(config, count, *, seed=DEFAULT_SEED):
    """The ``count`` input vectors the self-test gives the unit, in order.

    Returns
    -------
    a, n : (count, 3) int64, codes of ``config.in_format``
    """
    states = lfsr.states(seed, count)
    a_table, n_table = vector_tables(config)
    mask = np.uint64((1 << TABLE_BITS) - 1)
    a = a_table[(states & mask).astype(np.int64)] ^ _flips(states, A_FLIP_BIT)
    n = n_table[((states >> np.uint64(TABLE_BITS)) & mask).astype(np.int64)] \
        ^ _flips(states, N_FLIP_BIT)
    return a, n


def word_width(config):
    """Bits of one output word: x, y, z and the flags, up to a whole number of bytes."""
    bits = 3 * config.out_format.width + RTL_FLAG_BITS
    return -(-bits // 8) * 8


def output_words(codes, flags, config):
    """The bytes of the output words, each least significant byte first.

    Parameters
    ----------
    codes : (count, 3) int64, ``config.out_format``
    flags : (count,) int64, :class:`~models.flags.Flag` bits (those the RTL has are kept)

    Returns
    -------
    (count, word_width // 8) uint8
    """
    width = config.out_format.width
    fields = [(codes[:, k], width) for k in range(3)] + [(flags & _FLAG_MASK, RTL_FLAG_BITS)]
    bits = [((value[:, None] >> np.arange(w)) & 1).astype(np.uint8) for value, w in fields]
    pad = word_width(config) - 3 * width - RTL_FLAG_BITS
    bits.append(np.zeros((len(codes), pad), dtype=np.uint8))
    return np.packbits(np.concatenate(bits, axis=1), axis=1, bitorder="little")


def words_crc(words):
    """CRC-32 (ISO-HDLC) of the words, one after another (a (count, bytes) uint8 array)."""
    return zlib.crc32(np.ascontiguousarray(words).tobytes()) & 0xFFFFFFFF


def expected_crc(config, count, *, seed=DEFAULT_SEED):
    """The CRC-32 of the model's outputs for the first ``count`` vectors of :func:`stream`."""
    a, n = stream(config, count, seed=seed)
    crc = 0
    for start in range(0, count, _CHUNK):
        result = transform_codes(a[start:start + _CHUNK], n[start:start + _CHUNK], config)
        crc = zlib.crc32(output_words(result.codes, result.flags, config).tobytes(), crc)
    return crc & 0xFFFFFFFF
