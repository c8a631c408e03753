"""The float check on its own: which outputs it checks and which bound each one gets."""

import re

import numpy as np
import pytest

from tangent_unit.models.budget import error_bound
from tangent_unit.models.config import preset
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.flags import Flag
from tangent_unit.sim.checks import BOUND_BINS, budget_violations, float_errors
from tangent_unit.sim.vectors import random_vectors

pytestmark = pytest.mark.sim

CONFIG = preset("paper")


def _model_outputs(count, seed):
    a, n, floats = random_vectors(count, CONFIG, seed=seed)
    result = transform_codes(a, n, CONFIG)
    return a, n, floats, result.codes, result.flags & 3


def test_model_outputs_are_within_the_budget():
    a, n, floats, codes, flags = _model_outputs(2000, 1)
    indices = np.arange(len(a))
    found, worst, bound, note = budget_violations(a, n, CONFIG, codes, flags, indices, flags,
                                                  floats)
    assert found == [] and 0 < worst <= bound and note == ""
    error, ny = float_errors(a, n, codes, CONFIG, floats=floats)
    np.testing.assert_array_equal(ny, np.abs(floats[:, 4]))
    off_pole = (flags & int(Flag.POLE)) == 0
    assert not off_pole.all(), "this seed has a vector at the pole, which is not checked"
    assert worst == error[off_pole].max() < error.max()
    # The largest bound used is that of the largest |Ny| checked.
    assert bound == error_bound(CONFIG, float(ny[off_pole].max()))


def test_each_output_gets_the_bound_of_its_bin():
    a, n, floats, codes, flags = _model_outputs(50, 2)
    # A tiny |Ny| bin gets a tiny bound: push one error just above it.
    low = int(np.argmin(np.abs(floats[:, 4])))
    ny = abs(floats[low, 4])
    in_bin = np.ceil(np.abs(floats[:, 4]) * BOUND_BINS) == np.ceil(ny * BOUND_BINS)
    top = float(np.abs(floats[in_bin, 4]).max())
    codes = codes.copy()
    step = int(np.ceil(error_bound(CONFIG, top) / CONFIG.out_format.ulp)) + 1
    codes[low, 2] += step
    indices = np.arange(len(a))
    found, _, _, _ = budget_violations(a, n, CONFIG, codes, flags, indices, flags, floats)
    assert [m.index for m in found] == [low]


def test_pole_and_unowned_outputs_are_not_checked():
    a, n, floats, codes, flags = _model_outputs(10, 3)
    codes = codes.copy()
    codes[:, 0] += 10_000                       # every output far off
    indices = np.arange(len(a))
    pole = np.full(len(a), int(Flag.POLE))
    assert budget_violations(a, n, CONFIG, codes, flags, indices, pole, floats)[0] == []
    assert budget_violations(a, n, CONFIG, codes, pole, indices, flags, floats)[0] == []
    unowned = np.full(len(a), -1)
    found, worst, bound, _ = budget_violations(a, n, CONFIG, codes, flags, unowned, flags, floats)
    assert found == [] and np.isnan(worst) and np.isnan(bound)


def test_outputs_with_no_budget_are_left_out_and_said():
    narrow = CONFIG.replace(name="narrow", out_format="s0.8")
    a, n, floats = random_vectors(50, narrow, seed=2)
    result = transform_codes(a, n, narrow)
    flags = result.flags & 3
    found, worst, bound, note = budget_violations(a, n, narrow, result.codes, flags,
                                                  np.arange(len(a)), flags, floats)
    assert found == [] and np.isnan(worst) and np.isnan(bound)
    assert re.fullmatch(r"float check skipped: no error budget \(`out_format` s0\.8 of "
                        r"configuration 'narrow' cannot hold 1\.0\d+; the error bound assumes "
                        r"nothing saturates\)", note), note
