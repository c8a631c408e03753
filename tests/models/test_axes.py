"""The reference axis: a rotation of the inputs (wiring), the frame normalize(E x N) it
gives, the same bits as the y-axis unit on permuted inputs, and the budget in that frame."""

import numpy as np
import pytest

import tangent_unit.models.axes as axes
from tangent_unit.models.axes import AXES, axis_index, from_unit_axes, to_unit_axes
from tangent_unit.models.budget import error_bound
from tangent_unit.models.config import preset
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.reference import closed_form, random_unit_pairs
from tests.tolerances import FLOAT_IDENTITY, POLE_MARGIN


@pytest.mark.parametrize("axis", AXES)
def test_the_axis_becomes_the_units_y_by_a_rotation(axis):
    eye = np.eye(3)
    p = to_unit_axes(eye, axis)          # rows: the unit's components of each world axis
    assert np.linalg.det(p) == 1.0
    assert to_unit_axes(eye[axis_index(axis)], axis)[1] == 1.0
    assert np.array_equal(from_unit_axes(to_unit_axes(eye * [1, 2, 3], axis), axis),
                          eye * [1, 2, 3])


def _frame_error(axis):
    """Largest difference of formula (9) about ``axis`` from A in the frame T =
    normalize(E x N), B = N x T, N."""
    a, n = random_unit_pairs(2000, seed=5)
    e = np.eye(3)[axis_index(axis)]
    keep = np.abs(n @ e) < 1 - POLE_MARGIN
    a, n = a[keep], n[keep]
    t = np.cross(e, n)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    b = np.cross(n, t)
    expected = np.stack([np.sum(a * t, 1), np.sum(a * b, 1), np.sum(a * n, 1)], axis=1)
    return np.abs(closed_form(a, n, axis=axis) - expected).max()


@pytest.mark.parametrize("axis", AXES)
def test_formula_about_an_axis_is_the_frame_of_that_axis(axis):
    assert _frame_error(axis) < FLOAT_IDENTITY


def test_a_permutation_that_is_no_rotation_is_seen(monkeypatch):
    # The fault: swapping two components (a reflection) instead of a cyclic permutation.
    monkeypatch.setitem(axes._ORDER, "x", (1, 0, 2))
    assert _frame_error("x") > 0.1


@pytest.mark.parametrize("name", ["paper", "accurate", "nxz"])
@pytest.mark.parametrize("axis", ["x", "z"])
def test_the_model_about_an_axis_is_the_y_unit_on_permuted_inputs(name, axis):
    config = preset(name).replace(axis=axis)
    a, n = random_unit_pairs(5000, seed=7)
    n[:40] = np.eye(3)[axis_index(axis)] * np.where(np.arange(40) % 2, 1.0, -1.0)[:, None]
    fa, fn = config.in_format.encode(a)[0], config.in_format.encode(n)[0]
    got = transform_codes(fa, fn, config)
    want = transform_codes(to_unit_axes(fa, axis), to_unit_axes(fn, axis), preset(name))
    assert np.array_equal(got.codes, want.codes) and np.array_equal(got.flags, want.flags)
    # ... and it is not the y unit on the world inputs.
    assert not np.array_equal(got.codes, transform_codes(fa, fn, preset(name)).codes)


def test_the_budget_bounds_an_axis_configuration_in_its_frame():
    config = preset("accurate").replace(axis="z")
    a, n = random_unit_pairs(20000, seed=9)
    fa, fn = config.in_format.encode(a)[0], config.in_format.encode(n)[0]
    out = config.out_format.decode(transform_codes(fa, fn, config).codes)
    error = np.abs(out - closed_form(a, n, axis="z")).max(axis=1)
    for band in (0.5, 0.9):
        inside = np.abs(n[:, 2]) <= band
        assert error[inside].max() <= error_bound(config, band)
