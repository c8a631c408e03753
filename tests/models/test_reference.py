import numpy as np
import pytest

from tangent_unit.models.reference import (closed_form, implicit_frame, inverse_transform,
                                           normalize, polar_rotation, tbn_transform)
from tests.tolerances import FLOAT_FRAME, FLOAT_IDENTITY, POLE_MARGIN


def _unit_pairs(count, seed):
    rng = np.random.default_rng(seed)
    a = normalize(rng.normal(size=(count, 3)))
    n = normalize(rng.normal(size=(count, 3)))
    keep = np.abs(n[:, 1]) < 1 - POLE_MARGIN
    return a[keep], n[keep]


def _explicit_rotation(n):
    """The two rotations as explicit 3x3 matrices: about y by beta, then about x by alpha."""
    alpha = np.arcsin(n[1])
    beta = np.arctan2(n[0], n[2])
    ry = np.array([[np.cos(beta), 0, -np.sin(beta)], [0, 1, 0], [np.sin(beta), 0, np.cos(beta)]])
    rx = np.array([[1, 0, 0], [0, np.cos(alpha), -np.sin(alpha)],
                   [0, np.sin(alpha), np.cos(alpha)]])
    return rx @ ry


def test_polar_rotation_equals_closed_form():
    a, n = _unit_pairs(100_000, 1)
    assert np.abs(polar_rotation(a, n) - closed_form(a, n)).max() < FLOAT_IDENTITY


def test_polar_rotation_equals_explicit_matrices():
    a, n = _unit_pairs(200, 2)
    expected = np.stack([_explicit_rotation(nk) @ ak for ak, nk in zip(a, n)])
    assert np.abs(polar_rotation(a, n) - expected).max() < FLOAT_IDENTITY


def test_normal_goes_to_z_axis():
    _, n = _unit_pairs(10_000, 3)
    out = closed_form(n, n)
    assert np.abs(out - [0.0, 0.0, 1.0]).max() < FLOAT_IDENTITY


def test_result_is_a_rotation():
    a, n = _unit_pairs(10_000, 4)
    t, b = implicit_frame(n)
    rows = np.stack([t, b, n], axis=-2)              # (k, 3, 3), the transform's rows
    gram = rows @ np.swapaxes(rows, -1, -2)
    assert np.abs(gram - np.eye(3)).max() < FLOAT_FRAME
    assert np.abs(np.linalg.det(rows) - 1.0).max() < FLOAT_FRAME
    lengths = np.linalg.norm(closed_form(a, n), axis=-1)
    assert np.abs(lengths - 1.0).max() < FLOAT_IDENTITY


def test_inverse_inverts_closed_form():
    a, n = _unit_pairs(10_000, 5)
    assert np.abs(inverse_transform(closed_form(a, n), n) - a).max() < FLOAT_IDENTITY


def test_tbn_with_implicit_frame_equals_closed_form():
    a, n = _unit_pairs(10_000, 6)
    t, b = implicit_frame(n)
    assert np.abs(tbn_transform(a, t, b, n) - closed_form(a, n)).max() < FLOAT_IDENTITY


def test_tbn_normalizes_a_non_unit_result():
    a, n = _unit_pairs(1000, 7)
    t, b = implicit_frame(n)
    out = tbn_transform(1.1 * a, t, b, n)
    assert np.abs(np.linalg.norm(out, axis=-1) - 1.0).max() < FLOAT_IDENTITY


def test_vectorized_over_leading_axes():
    a, n = _unit_pairs(60, 8)
    a, n = a[:60].reshape(3, 4, 5, 3), n[:60].reshape(3, 4, 5, 3)
    flat = closed_form(a.reshape(-1, 3), n.reshape(-1, 3)).reshape(3, 4, 5, 3)
    np.testing.assert_array_equal(closed_form(a, n), flat)
    assert polar_rotation(a, n).shape == (3, 4, 5, 3)


def test_closed_form_is_singular_at_the_pole():
    out = closed_form(np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    assert not np.isfinite(out[:2]).all()


def test_shape_error():
    with pytest.raises(ValueError, match=r"^`a` must have shape \(\.\.\., 3\), not \(4, 2\)$"):
        closed_form(np.zeros((4, 2)), np.zeros((4, 3)))
