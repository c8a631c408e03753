import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tangent_unit.models.budget import error_bound
from tangent_unit.models.config import Config, PRESETS, preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.fixed_model import (transform_codes, transform_columns, transform_floats,
                                             encode_inputs)
from tangent_unit.models.flags import Flag
from tangent_unit.models.reference import closed_form, normalize
from tangent_unit.models.families.formula9.rom import r_exact
from tangent_unit.models.rom import rom_codes
from tests.models._scalar import scalar_transform

CONFIGS = [preset(name) for name in PRESETS] + [
    Config(name="nearest-index", index_rounding="nearest", out_rounding="nearest"),
    Config(name="wide", in_format="s1.17", dot_format="s1.17", num_format="s1.17",
           out_format="s1.15", rom_entries=4096, rom_format="u6.13", rom_value="grid"),
    Config(name="narrow-out", out_format="s0.10", pole_policy="axis", num_rounding="nearest"),
    Config(name="seg-small", rom_index="segmented", rom_entries=64, rom_format="u7.9",
           rom_value="minimax", pole_policy="axis"),
    Config(name="seg-clamp", rom_index="segmented", rom_entries=1024, rom_format="u7.9",
           rom_rounding="truncate", pole_policy="clamp"),
]
IDS = [c.name for c in CONFIGS]


def _codes(count, seed, c):
    rng = np.random.default_rng(seed)
    a = normalize(rng.normal(size=(count, 3)))
    n = normalize(rng.normal(size=(count, 3)))
    return c.in_format.encode(a)[0], c.in_format.encode(n)[0]


def _assert_matches_scalar(a, n, c):
    result = transform_codes(a, n, c)
    rom = rom_codes(c)
    expected = [scalar_transform(a[k], n[k], c, rom) for k in range(len(a))]
    np.testing.assert_array_equal(result.codes, np.array([e[0] for e in expected]))
    np.testing.assert_array_equal(result.flags, np.array([e[1] for e in expected]))


@pytest.mark.parametrize("c", CONFIGS, ids=IDS)
def test_matches_scalar_model_on_unit_vectors(c):
    a, n = _codes(3000, 11, c)
    _assert_matches_scalar(a, n, c)


@pytest.mark.parametrize("c", CONFIGS, ids=IDS)
def test_matches_scalar_model_on_every_ny_code(c):
    """Every |Ny| code (so every ROM cell and the pole) with arbitrary other components."""
    rng = np.random.default_rng(12)
    one = 1 << c.in_format.frac_bits
    ny = np.arange(-one, one + 1, dtype=np.int64)
    ny = np.concatenate([ny, [one, -one, one - 1, 1 - one, c.in_format.max_code,
                              c.in_format.min_code]])
    k = len(ny)
    a = rng.integers(-one, one + 1, size=(k, 3))
    n = np.stack([rng.integers(-one, one + 1, k), ny, rng.integers(-one, one + 1, k)], axis=1)
    _assert_matches_scalar(a, n, c)


_code = st.integers(-32768, 32767)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(CONFIGS[:4] + CONFIGS[-2:] + [preset("floor")]),
       st.lists(_code, min_size=6, max_size=6))
def test_matches_scalar_model_on_any_codes(c, v):
    result = transform_codes(np.array([v[:3]]), np.array([v[3:]]), c)
    codes, flags = scalar_transform(v[:3], v[3:], c)
    assert tuple(result.codes[0]) == codes and result.flags[0] == flags


def test_chunking_does_not_change_results():
    c = preset("accurate")
    a, n = _codes(5000, 13, c)
    whole = transform_codes(a, n, c)
    small = transform_codes(a, n, c, chunk=333)
    np.testing.assert_array_equal(whole.codes, small.codes)
    np.testing.assert_array_equal(whole.flags, small.flags)
    codes, flags = transform_columns(np.concatenate([a, n], axis=1).T, c, chunk=1000)
    np.testing.assert_array_equal(codes.T, whole.codes)
    np.testing.assert_array_equal(flags, whole.flags)


def test_out_of_range_codes_clip_and_flag_not_wrap():
    c = preset("paper")
    a = np.array([[40000, 0, 0], [-40000, 0, 0], [16384, 0, 0]])
    n = np.array([[0, 0, 16384], [0, 0, 16384], [0, 0, 16384]])
    result = transform_codes(a, n, c)
    assert result.flags.tolist() == [Flag.CLIP, Flag.CLIP, 0]
    clipped = transform_codes(np.clip(a, -32768, 32767), n, c)
    np.testing.assert_array_equal(result.codes, clipped.codes)
    assert result.codes[0, 0] > 0 and result.codes[1, 0] < 0


def test_saturation_is_flagged():
    c = preset("paper")
    # A = N = (-2, -2, -2): A.N = 12 does not fit s1.14.
    v = np.full((1, 3), -32768)
    result = transform_codes(v, v, c)
    assert result.flags[0] & Flag.SAT
    assert result.codes[0, 2] == 32767


def test_a_saturated_dot_product_alone_raises_sat():
    """D's own saturation raises SAT where no later one does. In ``paper`` a saturated D
    always saturates z too (both quantize S to the same range), so a narrower dot format
    shows it: A = N = (1, 0, 0) gives S = 1, beyond s0.14, with Xn = Yn = 0 and z = 1 in range.
    Planted: D's flag left out of the flags word (mutant ``sat-d-unflagged``)."""
    c = Config(name="narrow-dot", dot_format="s0.14")
    v = np.array([[16384, 0, 0]])
    result = transform_codes(v, v, c)
    assert result.codes.tolist() == [[0, 0, 16384]]
    assert result.flags.tolist() == [Flag.SAT]
    assert scalar_transform(v[0], v[0], c) == ((0, 0, 16384), int(Flag.SAT))


def test_a_one_sided_saturation_still_clips():
    """Rounding to nearest can carry a range one code past the top of its format and no
    further at the bottom (Xn, s1.14 products rounded to s3.12: -32767..32768 in
    -32768..32767): the evaluator must clip it all the same. A = (-2, 0, -2), N = (2 - ulp, 0,
    -2) gives Xn = 32768, clipped to 32767, x = 32767 * R(0) in a format wide enough to show
    it. Planted: no clip where one side of the range fits (mutant ``model-clip-skipped``)."""
    c = Config(name="one-sided", num_format="s3.12", num_rounding="nearest",
               out_format="s3.14")
    xn = datapath(c).values["Xn.q"]
    assert (xn.lo, xn.hi) == (c.num_format.min_code + 1, c.num_format.max_code + 1)
    a, n = np.array([[-32768, 0, -32768]]), np.array([[32767, 0, -32768]])
    result = transform_codes(a, n, c)
    assert result.codes[0, 0] == (32767 * rom_codes(c)[0]) >> 9
    assert result.flags.tolist() == [Flag.SAT]
    assert scalar_transform(a[0], n[0], c) == (tuple(result.codes[0]), int(Flag.SAT))


def test_pole_policies():
    a = np.array([[3000, 5000, -7000], [3000, 5000, -7000]])
    n = np.array([[0, 16384, 0], [0, -16384, 0]])
    clamp = transform_codes(a, n, preset("paper"))
    assert (clamp.flags == Flag.POLE).all()
    axis = transform_codes(a, n, preset("accurate"))
    assert (axis.flags == Flag.POLE).all()
    # (ax, -sign(ny) az, Axyz)
    assert axis.codes.tolist() == [[3000, 7000, 5000], [3000, -7000, -5000]]


def test_segmented_clamp_reads_the_cell_nearest_the_pole():
    c = Config(rom_index="segmented", rom_entries=4096, rom_format="u7.10")
    a = np.array([[5000, 0, 3000], [5000, 0, 3000]])
    n = np.array([[200, 16384, 100], [200, 16383, 100]])
    result = transform_codes(a, n, c)
    assert result.flags.tolist() == [Flag.POLE, 0]
    # x = q(ax nz - az nx) R does not depend on ny: the same R (address 0, u = one code) gives
    # the same x; an unused entry (0) would give x = 0.
    assert rom_codes(c)[0] == np.floor(r_exact(16383 / 16384) * 1024 + 0.5)
    assert result.codes[0, 0] == result.codes[1, 0] != 0


def test_floats_and_errors():
    c = preset("paper")
    rng = np.random.default_rng(14)
    a = normalize(rng.normal(size=(1000, 3)))
    n = normalize(rng.normal(size=(1000, 3)))
    n = n[np.abs(n[:, 1]) < 0.5]
    a = a[:len(n)]
    out, result = transform_floats(np.concatenate([a, n], axis=1), c)
    assert out.shape == (len(n), 3) and (result.flags == 0).all()
    assert np.abs(out - closed_form(a, n)).max() <= error_bound(c, 0.5)
    with pytest.raises(ValueError, match=r"^input vectors must have shape \(n, 6\) "
                                         r"\(ax, ay, az, nx, ny, nz\), not \(3, 5\)$"):
        encode_inputs(np.zeros((3, 5)), c)
    with pytest.raises(ValueError, match=r"^input vectors must be floating point, not int64$"):
        encode_inputs(np.zeros((3, 6), dtype=np.int64), c)
    with pytest.raises(ValueError, match=r"^`a` must hold integer codes, not float64$"):
        transform_codes(np.zeros((2, 3)), np.zeros((2, 3), dtype=int), c)
    with pytest.raises(ValueError, match=r"^`a` and `n` must have the same shape, "
                                         r"not \(2, 3\) and \(3, 3\)$"):
        transform_codes(np.zeros((2, 3), dtype=int), np.zeros((3, 3), dtype=int), c)
    big = np.array([[3.0, 0, 0, 0, 0, 1.0]])
    _, clipped = transform_floats(big, c)
    assert clipped.flags[0] & Flag.CLIP


def test_empty_input():
    result = transform_codes(np.zeros((0, 3), dtype=int), np.zeros((0, 3), dtype=int),
                             preset("paper"))
    assert result.codes.shape == (0, 3) and result.flags.shape == (0,)
