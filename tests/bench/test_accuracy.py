"""The benchmark's error side: its vectors, bands, floors and model errors."""

import numpy as np
import pytest

from tangent_unit.bench.accuracy import (BANDS, QUANTILE, band_key, bench_vectors, errors_by_band,
                                         float32_formula9, floor_errors, model_errors, reference,
                                         unit_stress_vectors)
from tangent_unit.bench.run import error_side
from tangent_unit.models.adversary import errors_of
from tangent_unit.models.config import preset
from tangent_unit.models.fixed import FixedFormat

S114 = FixedFormat.parse("s1.14")


def test_vectors_are_unit_and_fill_every_band():
    a, n = bench_vectors(3000, seed=4)
    assert a.shape == n.shape == (3 * 3000 + 30, 3)
    assert np.allclose(np.linalg.norm(a, axis=1), 1.0)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    ny = np.abs(n[:, 1])
    # The log-uniform third puts vectors between every pair of band edges, up to the pole.
    edges = (0.0, *BANDS)
    for lo, hi in zip(edges, edges[1:]):
        assert ((ny > lo) & (ny <= hi)).sum() >= 100, (lo, hi)
    assert (ny == 1.0).sum() == 30 and (n[ny == 1.0][:, [0, 2]] == 0).all()
    again = bench_vectors(3000, seed=4)
    assert (again[0] == a).all() and (again[1] == n).all()


@pytest.mark.parametrize("count", [0, -1, 2.5, True])
def test_vector_count_is_checked(count):
    with pytest.raises(ValueError, match=rf"^`count` must be a positive integer, not "
                                         rf"{count!r}$"):
        bench_vectors(count)


def test_bands_are_nested_and_exact():
    error = np.array([1.0, 2.0, 3.0, 4.0, np.inf])
    ny = np.array([0.1, -0.6, 0.95, -0.9995, 1.0])
    out = errors_by_band(error, ny)
    assert list(out) == ["0.5", "0.9", "0.99", "0.999", "1"] == [band_key(b) for b in BANDS]
    assert [out[k]["worst"] for k in out] == [1.0, 2.0, 3.0, 3.0, 4.0]
    assert [out[k]["vectors"] for k in out] == [1, 2, 3, 3, 5]
    assert [out[k]["nonfinite"] for k in out] == [0, 0, 0, 0, 1]
    assert out["1"]["p999"] == pytest.approx(np.quantile([1.0, 2.0, 3.0, 4.0], QUANTILE))


def test_model_errors_are_the_budget_s():
    """Off the pole the benchmark's truth is the budget's closed form (to float64 noise), so
    its per-vector error is the budget's, and the model runs on the same rounded codes."""
    a, n = bench_vectors(2000, seed=1)
    off = np.abs(n[:, 1]) < 0.999
    for name in ("paper", "cheap"):
        config = preset(name)
        ours = model_errors(config, a[off], n[off])
        theirs, _ = errors_of(a[off], n[off], config)
        assert np.abs(ours - theirs).max() < 1e-9


def test_floor_is_exact_on_exact_codes_and_below_formula9():
    # Vectors whose components are codes of s1.14: no input rounding, so no floor.
    a = np.array([[0.6, 0.8, 0.0], [0.0, 0.0, 1.0]])
    a = S114.decode(S114.encode(a)[0])
    n = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    floors = floor_errors(S114, a, n)
    assert floors["floor"].max() < 1e-12 and floors["formula9"].max() < 1e-12
    # Near the pole the renormalization is what keeps the floor low: formula (9) on the
    # rounded inputs has R^2 growth, the renormalized exact arithmetic has none.
    va, vn = bench_vectors(20000, seed=2)
    near = (np.abs(vn[:, 1]) > 0.99) & (np.abs(vn[:, 1]) <= 0.999)
    floors = floor_errors(S114, va[near], vn[near])
    assert floors["formula9"].max() > 5 * floors["floor"].max()
    assert (floors["floor"] <= 2 * S114.ulp * 1000).all()


def test_formula9_beside_the_floor_is_formula_9_on_the_rounded_n_as_it_is():
    """The bug it exists for: a sign of formula (9) beside the floor (docs/bench.md's "formula
    (9) exact on s1.14 inputs" rows) wrong, which only the doc's numbers would show. Inputs
    that are s1.14 codes already (no rounding), N = (0.5, 0.5, 0.75) of length sqrt(17)/4:
    the floor renormalizes it, so its error is 0; formula (9) trusts |N| = 1. By hand:
    A.N = 0.9375, R = 1/sqrt(1 - 0.25) = 2/sqrt(3), y = (0.25 - 0.5 * 0.9375) R =
    -0.4375/sqrt(3), z = 0.9375, x = (0.5 * 0.75 - 0.75 * 0.5) R = 0; the truth, with the
    unit N = (2, 2, 3)/sqrt(17): y = -3.25/sqrt(221), z = 3.75/sqrt(17), x = 0. At the pole,
    N = (0, 1, 0), formula (9) has no value and the frame of azimuth 0 stands in: error 0."""
    a = np.array([[0.5, 0.25, 0.75], [0.5, 0.25, 0.75]])
    n = np.array([[0.5, 0.5, 0.75], [0.0, 1.0, 0.0]])
    floors = floor_errors(S114, a, n)
    y_error = abs(-0.4375 / np.sqrt(3.0) + 3.25 / np.sqrt(221.0))
    z_error = abs(0.9375 - 3.75 / np.sqrt(17.0))
    assert y_error > z_error > 0.02                      # the premise: y decides
    assert floors["formula9"] == pytest.approx([y_error, 0.0], abs=1e-12)
    assert floors["floor"] == pytest.approx([0.0, 0.0], abs=1e-12)


def test_float32_matches_reference_off_the_pole():
    a, n = bench_vectors(1000, seed=3)
    off = np.abs(n[:, 1]) < 0.99
    assert np.abs(float32_formula9(a[off], n[off]) - reference(a[off], n[off])).max() < 1e-5


def test_error_side_includes_the_stress_cases():
    config = preset("paper")
    a, n = bench_vectors(500, seed=0)
    side = error_side(config, a, n)
    sa, sn = unit_stress_vectors(config)
    stress = model_errors(config, sa, sn)
    inside = np.abs(sn[:, 1]) <= 0.5
    assert side["0.5"]["worst_stress"] == stress[inside].max()
    assert side["0.5"]["worst"] == max(side["0.5"]["worst_random"], stress[inside].max())
    assert side["1"]["vectors_stress"] == len(sa)
