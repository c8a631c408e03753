"""Run-time skip in the model: the short path changes x and y of the vectors it takes (to 0)
and nothing else, bit for bit, and takes exactly the vectors with cull set and A . N <= 0."""

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.fixed_model import encode_inputs, transform_codes, transform_columns, \
    transform_floats
from tangent_unit.models.flags import Flag, rtl_flag_bits
from tangent_unit.models.reference import random_unit_pairs
from tangent_unit.models.stress import stress_cases

#: Formula (9) as drawn, the paper's pole (clamp) and the axis frame (a select before the
#: clear), and another schedule (the model does not care which).
NAMES = ["paper", "cheap", "accurate"]


def _inputs(config, count=50_000, seed=1):
    a, n = random_unit_pairs(count, seed=seed)
    cases = stress_cases(config, count=64)
    ac, nc, _ = encode_inputs(np.concatenate([a, n], axis=1), config)
    ac = np.concatenate([ac, *(c.a for c in cases)])
    nc = np.concatenate([nc, *(c.n for c in cases)])
    cull = np.random.default_rng(seed).integers(0, 2, len(ac))
    return ac, nc, cull


@pytest.mark.parametrize("name", NAMES)
def test_the_short_path_changes_only_its_own_x_and_y(name):
    whole = preset(name)
    short = whole.replace(name=f"{name}-skip", skip="facing")
    a, n, cull = _inputs(whole)
    plain = transform_codes(a, n, whole)
    got = transform_codes(a, n, short, cull=cull)
    skipped = (cull == 1) & ((a * n).sum(axis=1) <= 0)
    assert 0.2 < skipped.mean() < 0.3
    np.testing.assert_array_equal((got.flags & int(Flag.SKIP)) != 0, skipped)
    # Off the short path: every bit as without skip.
    np.testing.assert_array_equal(got.codes[~skipped], plain.codes[~skipped])
    np.testing.assert_array_equal(got.flags[~skipped], plain.flags[~skipped])
    # On it: z as without skip, x = y = 0, and only SKIP (and CLIP, from the input) set,
    # except z's own saturation.
    np.testing.assert_array_equal(got.codes[skipped, 2], plain.codes[skipped, 2])
    assert not got.codes[skipped, :2].any()
    rest = got.flags[skipped] & ~int(Flag.SKIP | Flag.CLIP)
    sat_z = plain.codes[skipped, 2] == whole.out_format.min_code
    assert not rest[~sat_z].any()
    # Without cull (or cull 0 everywhere) the unit is the one without skip.
    for off in (transform_codes(a, n, short), transform_codes(a, n, short, cull=0 * cull)):
        np.testing.assert_array_equal(off.codes, plain.codes)
        np.testing.assert_array_equal(off.flags, plain.flags)


def test_skip_reaches_every_entry_point():
    short = preset("paper").replace(skip="facing")
    a, n, cull = _inputs(short, count=2000)
    ref = transform_codes(a, n, short, cull=cull)
    columns = np.concatenate([a, n, cull[:, None]], axis=1).T
    codes, flags = transform_columns(columns, short, chunk=500)
    np.testing.assert_array_equal(codes.T, ref.codes)
    np.testing.assert_array_equal(flags, ref.flags)
    floats = short.in_format.decode(np.concatenate([a, n], axis=1))
    out, result = transform_floats(floats, short, cull=cull)
    np.testing.assert_array_equal(result.codes, ref.codes)
    assert rtl_flag_bits(short) == 4 and rtl_flag_bits(preset("paper")) == 2
    assert [node.params["port"] for node in datapath(short).inputs][-1] == "cull"


def test_cull_errors():
    short = preset("paper").replace(skip="facing")
    a = np.zeros((3, 3), dtype=np.int64)
    with pytest.raises(ValueError, match=r"^`cull` must hold 0 and 1, not 2$"):
        transform_codes(a, a, short, cull=[0, 2, 1])
    with pytest.raises(ValueError, match=r"^`cull` must have shape \(3,\), one bit a vector, "
                                         r"not \(2,\)$"):
        transform_codes(a, a, short, cull=[0, 1])
    with pytest.raises(ValueError, match=r"^`cull` must hold 0 and 1, not float64 values$"):
        transform_codes(a, a, short, cull=np.zeros(3))
    with pytest.raises(ValueError, match=r"^`cull` is an input only of a unit with run-time "
                                         r"skip; configuration 'paper' has `skip` 'none'$"):
        transform_codes(a, a, preset("paper"), cull=[0, 0, 0])
