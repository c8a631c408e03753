"""The self-test's stream and expected CRC in Python: the tables, the stream against a
one-vector-at-a-time reading of the LFSR, the output words and the CRC against Amaranth's
own software CRC."""

import numpy as np
import pytest
from amaranth.lib.crc.catalog import CRC32_ISO_HDLC

from tangent_unit.fpga import lfsr, stimulus
from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.fixed_model import transform_codes

PAPER = preset("paper")


@pytest.mark.parametrize("name", list(PRESETS))
def test_tables(name):
    config = PRESETS[name]
    fmt = config.in_format
    one = 1 << fmt.frac_bits
    a, n = stimulus.vector_tables(config)
    size = 1 << stimulus.TABLE_BITS
    assert a.shape == n.shape == (size, 3)
    assert a.min() >= fmt.min_code and a.max() <= fmt.max_code
    half = size // 2
    # A: unit vectors, then codes over the whole format.
    assert np.allclose(np.linalg.norm(a[:half] / one, axis=1), 1, atol=2 / one)
    assert a[half:].min() < -one and a[half:].max() > one
    # N: unit normals with Ny >= 0; |Ny| in equal steps, then towards the pole, then the pole.
    assert np.allclose(np.linalg.norm(n / one, axis=1), 1, atol=2 / one)
    ny = n[:, 1]
    assert (ny >= 0).all() and (n[:, [0, 2]] >= 0).all()
    assert (np.diff(ny[:half]) > 0).all() and ny[0] < one // half and ny[half - 1] < one
    towards = one - ny[half:-1]
    assert (np.diff(towards) <= 0).all()
    assert towards[0] <= one // 2 and towards[-1] <= 2
    assert n[-1].tolist() == [0, one, 0]


def test_stream_against_the_lfsr_one_vector_at_a_time():
    count = 300
    a_table, n_table = stimulus.vector_tables(PAPER)
    a, n = stimulus.stream(PAPER, count)
    state = stimulus.DEFAULT_SEED
    for k in range(count):
        ai, ni = state & 255, (state >> 8) & 255
        flips = [(state >> (16 + b)) & 1 for b in range(6)]
        want_a = [~c if f else c for c, f in zip(a_table[ai].tolist(), flips[:3])]
        want_n = [~c if f else c for c, f in zip(n_table[ni].tolist(), flips[3:])]
        assert a[k].tolist() == want_a and n[k].tolist() == want_n, k
        state = lfsr.leap(state)


def test_stream_uses_every_table_entry_and_flip():
    a, n = stimulus.stream(PAPER, 1 << 14)
    a_table, n_table = stimulus.vector_tables(PAPER)
    states = lfsr.states(stimulus.DEFAULT_SEED, 1 << 14)
    assert len(np.unique(states & np.uint64(255))) == 256
    assert len(np.unique((states >> np.uint64(8)) & np.uint64(255))) == 256
    assert len(np.unique((states >> np.uint64(16)) & np.uint64(63))) == 64
    assert (n[:, 1] < 0).any() and (n[:, 1] > 0).any()


def test_output_words():
    width = PAPER.out_format.width
    assert stimulus.word_width(PAPER) == 56                  # 3 x 16 + 2 flags, in bytes
    codes = np.array([[-1, 1, 0x1234], [0, -32768, 5]], dtype=np.int64)
    flags = np.array([3 | 4, 2], dtype=np.int64)             # CLIP (4) is not an RTL flag
    words = stimulus.output_words(codes, flags, PAPER)
    assert words.shape == (2, 7) and words.dtype == np.uint8
    mask = (1 << width) - 1
    for row, code, flag in zip(words, codes, flags):
        value = int.from_bytes(bytes(row), "little")
        assert value == sum((int(c) & mask) << (width * k) for k, c in enumerate(code)) \
            | (int(flag) & 3) << (3 * width)


@pytest.mark.parametrize("name", ["paper", "accurate"])
def test_expected_crc_is_amaranths_crc_of_the_model_outputs(name):
    """zlib over the words' bytes, against Amaranth's bitwise software CRC over the words as
    integers of the hardware's width (the check that bytes, bit order and width agree)."""
    config = PRESETS[name]
    count = 200
    a, n = stimulus.stream(config, count)
    result = transform_codes(a, n, config)
    words = stimulus.output_words(result.codes, result.flags, config)
    integers = [int.from_bytes(bytes(row), "little") for row in words]
    width = stimulus.word_width(config)
    want = CRC32_ISO_HDLC(data_width=width).compute(integers)
    assert stimulus.expected_crc(config, count) == want
    assert stimulus.words_crc(words) == want
    # One output bit changed changes it.
    integers[count // 2] ^= 1 << 17
    assert CRC32_ISO_HDLC(data_width=width).compute(integers) != want


def test_expected_crc_depends_on_the_seed_and_the_count():
    crcs = {stimulus.expected_crc(PAPER, 64), stimulus.expected_crc(PAPER, 65),
            stimulus.expected_crc(PAPER, 64, seed=12345)}
    assert len(crcs) == 3
