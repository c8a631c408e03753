import math

import numpy as np
import pytest

from tangent_unit.models.budget import error_bound
from tangent_unit.models.config import Config, preset
from tangent_unit.models.fixed_model import encode_inputs, transform_codes, transform_floats
from tangent_unit.models.flags import Flag
from tangent_unit.models.reference import polar_rotation
from tangent_unit.models.stress import (CASE_NAMES, LENGTH_TOLERANCE, OFF_POLE_NY, run_case,
                                        run_stress, stress_cases)
from tests.models._scalar import scalar_transform
from tests.tolerances import FLOAT_IDENTITY
from tests.tolerances import FLOAT_RELATIVE

CONFIGS = [preset("paper"), preset("accurate"),
           Config(name="nearest-axis", dot_rounding="nearest", num_rounding="nearest",
                  out_rounding="nearest", index_rounding="nearest", pole_policy="axis")]
IDS = [c.name for c in CONFIGS]
#: Cases whose intended A and N are unit vectors.
UNIT_CASES = ("pole-band", "pole-exact", "a-equals-n", "a-minus-n", "a-perp-n", "axes", "signs")
BANDS = (0.5, 0.9, 0.99, 0.999)


@pytest.fixture(scope="module", params=CONFIGS, ids=IDS)
def run(request):
    c = request.param
    cases = {case.name: case for case in stress_cases(c)}
    results = {name: run_case(case, c) for name, case in cases.items()}
    return c, cases, results


def _unit_n(case):
    """The normalized intended N (NaN where N = 0), with -0.0 made +0.0 (azimuth 0 at the
    pole, as the report's reference)."""
    with np.errstate(invalid="ignore"):
        return case.n_float / np.linalg.norm(case.n_float, axis=1, keepdims=True) + 0.0


def _error(case, out):
    return np.abs(out - polar_rotation(case.a_float, _unit_n(case))).max(axis=1)


def test_cases_are_deterministic_in_range_and_encoded(run):
    c, cases, _ = run
    assert tuple(cases) == CASE_NAMES
    again = stress_cases(c)
    fmt = c.in_format
    for case, other in zip(cases.values(), again):
        np.testing.assert_array_equal(case.a, other.a)
        np.testing.assert_array_equal(case.n_float, other.n_float)
        assert case.a.dtype == case.n.dtype == np.int64 and case.a.shape == case.n.shape
        assert case.a_float.shape == case.a.shape and case.a_float.dtype == np.float64
        assert case.a.min() >= fmt.min_code and case.a.max() <= fmt.max_code
        assert case.n.min() >= fmt.min_code and case.n.max() <= fmt.max_code
        a, n, clipped = encode_inputs(np.concatenate([case.a_float, case.n_float], axis=1), c)
        np.testing.assert_array_equal(a, case.a)
        np.testing.assert_array_equal(n, case.n)
        np.testing.assert_array_equal(clipped, case.clipped)
        assert case.description and (36 if case.name == "axes" else 200) <= len(case) <= 4096
    assert cases["out-of-range"].clipped.all()
    assert not any(cases[name].clipped.any() for name in CASE_NAMES if name != "out-of-range")


def test_count_is_checked():
    with pytest.raises(ValueError, match=r"^`count` must be an integer between 64 and "
                                         r"1048576, not 10$"):
        stress_cases(preset("paper"), count=10)


def test_unit_cases_are_within_the_error_budget_per_band(run):
    """Every unit-input vector that is not POLE-flagged is within the budget of its band."""
    c, cases, results = run
    for ny_max in BANDS:
        bound = error_bound(c, ny_max)
        for name in UNIT_CASES:
            case = cases[name]
            out, _, flags = results[name]
            inside = (np.abs(_unit_n(case)[:, 1]) <= ny_max) & (flags & Flag.POLE == 0)
            err = _error(case, out)[inside]
            assert (err <= bound + FLOAT_IDENTITY).all(), (name, ny_max, err.max(), bound)


def test_off_pole_is_unflagged_and_keeps_length(run):
    c, cases, results = run
    bound = error_bound(c, OFF_POLE_NY)
    for name in UNIT_CASES:
        case = cases[name]
        out, _, flags = results[name]
        off = np.abs(_unit_n(case)[:, 1]) <= OFF_POLE_NY
        assert (flags[off] == 0).all(), name
        length = np.abs(np.linalg.norm(out[off], axis=1) - 1.0)
        assert (length <= math.sqrt(3) * bound + FLOAT_IDENTITY).all(), (name, length.max())


def test_non_unit_a_is_rotated_within_the_scaled_budget(run):
    """|A| from 0.9 to 1.1: every term of the budget grows at most like |A|."""
    c, cases, results = run
    case = cases["non-unit-a"]
    out, _, flags = results["non-unit-a"]
    off = np.abs(_unit_n(case)[:, 1]) <= OFF_POLE_NY
    err = _error(case, out)[off]
    assert (err <= 1.1 * error_bound(c, OFF_POLE_NY) + FLOAT_IDENTITY).all()
    length = np.abs(np.linalg.norm(out[off], axis=1) - np.linalg.norm(case.a_float[off], axis=1))
    assert (length <= math.sqrt(3) * 1.1 * error_bound(c, OFF_POLE_NY)).all()


def test_non_unit_n_is_not_a_rotation(run):
    """The unit needs a normalized N: |N| = 1.1 scales the z output by 1.1 (not an error of
    the arithmetic, which the budget bounds, but of the input)."""
    c, cases, results = run
    case = cases["non-unit-n"]
    out, _, _ = results["non-unit-n"]
    scale = np.linalg.norm(case.n_float, axis=1)
    a_dot_n = np.sum(case.a_float * case.n_float, axis=1)
    np.testing.assert_allclose(out[:, 2], a_dot_n, atol=error_bound(c, 0.5))
    assert np.abs(out[:, 2] - a_dot_n / scale).max() > 0.05


def test_relations_give_their_exact_results(run):
    c, cases, results = run
    bound = error_bound(c, OFF_POLE_NY)
    for name, z in (("a-equals-n", 1.0), ("a-minus-n", -1.0)):
        out, _, _ = results[name]
        off = np.abs(_unit_n(cases[name])[:, 1]) <= OFF_POLE_NY
        np.testing.assert_allclose(out[off], np.broadcast_to([0.0, 0.0, z], out[off].shape),
                                   rtol=0, atol=bound)
    # A perpendicular to N: z = A.N = 0 up to input rounding and the output's rounding.
    out, _, _ = results["a-perp-n"]
    h = c.in_format.ulp / 2
    assert np.abs(out[:, 2]).max() <= 2 * math.sqrt(3) * h + 3 * h * h + c.out_format.ulp


def test_exact_pole_is_flagged_and_follows_the_policy(run):
    c, cases, results = run
    case = cases["pole-exact"]
    _, codes, flags = results["pole-exact"]
    assert (flags & Flag.POLE).all() and not (flags & Flag.SAT).any()
    ax, ay, az = case.a.T
    sign = np.sign(case.n[:, 1])
    shift = c.in_format.frac_bits - c.out_format.frac_bits
    z = np.array([scalar_transform(a, n, c)[0][2] for a, n in zip(case.a, case.n)])
    if c.pole_policy == "axis":
        assert shift == 0
        np.testing.assert_array_equal(codes, np.stack([ax, -sign * az, z], axis=1))
        np.testing.assert_array_equal(z, sign * ay)   # Axyz = Ny Ay at the pole
    else:
        # clamp: Ax Nz - Az Nx = 0 and Ay - Ny Axyz = 0 exactly, so x = y = 0 and z = Axyz.
        np.testing.assert_array_equal(codes[:, :2], 0)
        np.testing.assert_array_equal(codes[:, 2], z)


def test_zero_vectors(run):
    c, cases, results = run
    case = cases["zero"]
    _, codes, flags = results["zero"]
    a_zero = (case.a == 0).all(axis=1)
    np.testing.assert_array_equal(codes[a_zero], 0)
    assert (flags[a_zero] & ~int(Flag.POLE) == 0).all()       # nothing saturates
    n_zero = (case.n == 0).all(axis=1)
    np.testing.assert_array_equal(codes[n_zero][:, [0, 2]], 0)     # Xn = 0, Axyz = 0


def test_report_matches_the_cases():
    c = preset("paper")
    report = run_stress(c, count=256)
    assert [case["name"] for case in report["cases"]] == list(CASE_NAMES)
    assert report["off_pole_bound"] == error_bound(c, OFF_POLE_NY)
    assert report["length_tolerance"] == LENGTH_TOLERANCE
    by_name = {case["name"]: case for case in report["cases"]}
    cases = {case.name: case for case in stress_cases(c, count=256)}
    for name, entry in by_name.items():
        case = cases[name]
        out, _, flags = run_case(case, c)
        assert entry["vectors"] == len(case)
        assert entry["flags"] == {"POLE": int(np.count_nonzero(flags & 2)),
                                  "SAT": int(np.count_nonzero(flags & 1)),
                                  "CLIP": int(np.count_nonzero(flags & 4))}
        err = _error(case, out)
        assert entry["no_reference"] == np.count_nonzero(np.isnan(err))
        assert entry["error"]["max"] == pytest.approx(np.nanmax(err), rel=FLOAT_RELATIVE)
    assert by_name["pole-exact"]["flags"]["POLE"] == len(cases["pole-exact"])
    assert by_name["out-of-range"]["flags"]["CLIP"] == len(cases["out-of-range"])
    assert by_name["extreme-codes"]["flags"]["SAT"] > 0
    assert by_name["zero"]["no_reference"] == 129     # N = 0: 128 with unit A, 1 with A = 0
    assert by_name["signs"]["error"]["off_pole_within_bound"] is True
    assert by_name["non-unit-n"]["unit_inputs"] is False
    examples = report["pole_policy"]["examples"]
    assert report["pole_policy"]["policy"] == "clamp"
    assert [e["out"][:2] for e in examples] == [[0.0, 0.0], [0.0, 0.0]]
    assert [e["flags"] for e in examples] == [["POLE"], ["POLE"]]
    assert examples[0]["reference"] == [0.48, -0.64, 0.6]
    assert examples[1]["reference"] == [0.48, 0.64, -0.6]


def test_accurate_stays_unit_length_off_the_pole():
    report = run_stress(preset("accurate"), count=256)
    for entry in report["cases"]:
        if entry["unit_inputs"]:
            assert entry["length"]["off_pole_within"] in (True, None), entry["name"]
    pole = {e["n"][1]: e["out"] for e in report["pole_policy"]["examples"]}
    ulp = preset("accurate").out_format.ulp
    np.testing.assert_allclose(pole[1.0], [0.48, -0.64, 0.6], atol=ulp)
    np.testing.assert_allclose(pole[-1.0], [0.48, 0.64, -0.6], atol=ulp)


# -- out of range: clipped inputs, saturated intermediates, never a wrap ------------------


def _wrap(codes, fmt):
    """What a two's complement port of ``fmt`` would make of out-of-range codes."""
    span = 1 << fmt.width
    return (np.asarray(codes) - fmt.min_code) % span + fmt.min_code


@pytest.mark.parametrize("c", CONFIGS, ids=IDS)
def test_out_of_range_codes_are_clipped_and_flagged_not_wrapped(c):
    fmt = c.in_format
    rng = np.random.default_rng(5)
    a = fmt.encode(rng.normal(size=(200, 3)) * 0.6)[0]
    n = fmt.encode(rng.normal(size=(200, 3)) * 0.6)[0]
    big = np.array([40000, -40000, fmt.max_code + 1, fmt.min_code - 1, 1 << 40])
    rows = np.arange(200)
    a[rows, rows % 3] = big[rows % len(big)]
    n[rows[::2], (rows[::2] + 1) % 3] = -big[rows[::2] % len(big)]
    result = transform_codes(a, n, c)
    clipped_a, clipped_n = np.clip(a, fmt.min_code, fmt.max_code), np.clip(n, fmt.min_code,
                                                                           fmt.max_code)
    same = transform_codes(clipped_a, clipped_n, c)
    np.testing.assert_array_equal(result.codes, same.codes)
    np.testing.assert_array_equal(result.flags, same.flags | int(Flag.CLIP))
    wrapped = transform_codes(_wrap(a, fmt), _wrap(n, fmt), c)
    assert (wrapped.codes != result.codes).any(axis=1).mean() > 0.5


def test_out_of_range_floats_are_clipped_and_flagged():
    c = preset("paper")
    vectors = np.array([[3.0, 0.0, 0.0, 0.0, 0.0, 1.0],        # A beyond +2
                        [0.6, 0.0, 0.8, 0.0, -2.5, 0.0],       # N beyond -2
                        [0.6, 0.0, 0.8, 0.0, 0.0, 1.0]])       # in range
    out, result = transform_floats(vectors, c)
    assert [int(f) & Flag.CLIP for f in result.flags] == [Flag.CLIP, Flag.CLIP, 0]
    top = c.in_format.max_code * c.in_format.ulp
    clipped = np.array([[top, 0.0, 0.0, 0.0, 0.0, 1.0], [0.6, 0.0, 0.8, 0.0, -2.0, 0.0]])
    again, _ = transform_floats(clipped, c)
    np.testing.assert_array_equal(out[:2], again)
    assert out[0, 0] > 1.99                  # A = (top, 0, 0) rotated by N = z: x = top


@pytest.mark.parametrize("bad, text", [(np.nan, "nan"), (np.inf, "inf"), (-np.inf, "-inf")])
def test_non_finite_floats_raise(bad, text):
    vectors = np.zeros((3, 6))
    vectors[2, 4] = bad
    with pytest.raises(ValueError, match=rf"^input values must be finite, not {text} "
                                         rf"\(at index \(2, 4\)\)$"):
        transform_floats(vectors, preset("paper"))


@pytest.mark.parametrize("c", CONFIGS, ids=IDS)
def test_extreme_codes_saturate_towards_the_exact_result(c):
    """Every extreme-codes vector matches the independent scalar model, SAT is set exactly
    where some value left its format, and each output that overflowed sits at the end of the
    range that the unsaturated value points to (it saturated; it did not wrap)."""
    case = stress_cases(c, count=256)[CASE_NAMES.index("extreme-codes")]
    result = transform_codes(case.a, case.n, c)
    fo, fmt = c.out_format, c.in_format
    top, bottom = fo.max_code, fo.min_code
    wrapped_any, checked_x = False, 0
    for k, (a, n) in enumerate(zip(case.a.tolist(), case.n.tolist())):
        codes, flags = scalar_transform(a, n, c)
        assert tuple(result.codes[k]) == codes and result.flags[k] == flags, k
        ax, ay, az = a
        nx, ny, nz = n
        s = ax * nx + ay * ny + az * nz                       # exact, 2 F_in fraction bits
        x_num = ax * nz - az * nx
        fi = fmt.frac_bits
        # z = q(S): its unsaturated value is S itself.
        z_value = s * 2.0 ** (-2 * fi)
        if z_value > top * fo.ulp + fo.ulp:
            assert codes[2] == top and flags & Flag.SAT, k
        elif z_value < bottom * fo.ulp:
            assert codes[2] == bottom and flags & Flag.SAT, k
        # x = Xn R with R > 0: it has the sign of Ax Nz - Az Nx wherever it saturated.
        from_rom = c.pole_policy == "clamp" or not flags & Flag.POLE
        if from_rom and codes[0] in (top, bottom):
            assert np.sign(codes[0]) == np.sign(x_num), k
            checked_x += 1
        wrapped_any |= _wrap(s >> (2 * fi - fo.frac_bits), fo) != codes[2]
    assert wrapped_any                   # a wrapping unit would have answered differently
    assert checked_x > 20
    assert (result.flags & Flag.SAT).any()


def test_most_negative_codes_saturate_positive():
    """A = N = (-2, -2, -2) in s1.14: A.N = 12, so z and y (= Ay - Ny A.N > 0) saturate to
    the largest code; a wrap would give 12 mod 4 = 0."""
    c = preset("paper")
    m = c.in_format.min_code
    result = transform_codes([[m, m, m]], [[m, m, m]], c)
    top = c.out_format.max_code
    assert result.codes.tolist() == [[0, top, top]]
    assert int(result.flags[0]) == Flag.SAT | Flag.POLE
    assert _wrap(12 << 14, c.out_format) == 0
    result = transform_codes([[m, m, m]], [[-m - 1, -m - 1, -m - 1]], c)   # A.N ~ -12
    assert result.codes[0, 2] == c.out_format.min_code and result.flags[0] & Flag.SAT


def _case(name, unit, off_max, within, length_within):
    return {"name": name, "unit_inputs": unit,
            "error": {"off_pole_max": off_max, "off_pole_within_bound": within},
            "length": {"off_pole_max": 0.01, "off_pole_within": length_within}}


def test_verdict_fails_only_on_the_budget_s_promise():
    from tangent_unit.models.stress import verdict
    ok = verdict([_case("a", True, 1e-3, True, False), _case("b", False, 9.0, None, None)],
                 2e-3)
    assert ok == {"pass": True, "failures": [], "not_unit_length": ["a"]}
    bad = verdict([_case("a", True, 3e-3, False, True)], 2e-3)
    assert bad["pass"] is False
    assert bad["failures"] == ["a: off-pole error 0.003 above the bound 0.002"]


def test_every_preset_passes_its_stress_verdict():
    from tangent_unit.models.config import PRESETS
    from tangent_unit.models.stress import format_report, run_stress
    for name, config in PRESETS.items():
        report = run_stress(config, count=256)
        assert report["verdict"]["pass"], (name, report["verdict"])
        assert format_report(report).splitlines()[-1].startswith("verdict: PASS: "), name
