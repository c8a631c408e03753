"""The classic baseline's configuration, graph, tables, bit-exact model, inputs, float64 truth,
error budget and stress cases."""

import math

import numpy as np
import pytest

from tangent_unit.models.families.classic.config import (CLASSIC_INPUTS, CLASSIC_PRESETS,
                                                         ClassicConfig, classic_preset, is_classic)
from tangent_unit.models.families.classic.budget import (BENCH_BANDS, classic_band_errors,
                                                         classic_bound, classic_budget_table)
from tangent_unit.models.families.classic.bound import (CLASSIC_TERMS, CONTRACT, Contract,
                                                        rsqrt_error)
from tangent_unit.models.families.classic.datapath import (rsqrt_contents, rsqrt_of_cells,
                                                           rsqrt_tables, rsqrt_words)
from tangent_unit.models.families.classic.model import (SPREAD, classic_codes, classic_errors_of,
                                                        classic_model_errors, classic_reference,
                                                        encode_frames, frame_inputs, frames_about)
from tangent_unit.models.reference import normalize, random_unit_pairs
from tangent_unit.models.families.classic.stress import classic_cases, run_classic_stress
from tangent_unit.models.budget import NoBound
from tangent_unit.models.classic import classic_transform
from tangent_unit.models.config import preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.flags import Flag
from tests.tolerances import FLOAT_IDENTITY, FLOAT_RELATIVE
from ._classic_scalar import classic_scalar, rsqrt_scalar

#: Configurations beyond the presets: truncation everywhere, a short table with few fraction
#: bits, a narrow dot format, a table without interpolation starting higher.
VARIANTS = [
    ClassicConfig(name="v-truncate", dot_rounding="truncate", out_rounding="truncate",
                  rsqrt_rounding="truncate"),
    ClassicConfig(name="v-short", rsqrt_entries=64, rsqrt_fraction_bits=3, rsqrt_min=0.5,
                  dot_format="s1.13", rsqrt_format="u1.12", out_format="s1.12"),
    ClassicConfig(name="v-table", rsqrt_method="table", rsqrt_entries=4096, rsqrt_min=0.5,
                  dot_format="s1.16"),
]
CONFIGS = [*CLASSIC_PRESETS.values(), *VARIANTS]
IDS = [c.name for c in CONFIGS]
#: Measured worst error over the bound, at the least, for the presets' random frames (the
#: bound's slack: it adds every rounding at its worst alignment).
CLASSIC_TIGHTNESS = 0.4


def _mixed(config, count, seed):
    """Codes of interpolated frames, stress cases (every length, outside the table too) and
    arbitrary codes (every saturation)."""
    rng = np.random.default_rng(seed)
    parts = [encode_frames(*frame_inputs(count, seed=seed), config)]
    for case in classic_cases(config, seed=seed, count=count // 4):
        parts.append(encode_frames(*case.floats, config))
    fmt = config.in_format
    wild = [rng.integers(fmt.min_code, fmt.max_code + 1, size=(count // 4, 3))
            for _ in range(4)]
    wild[0][:4] = fmt.max_code
    wild[1][:4] = fmt.min_code
    parts.append(tuple(wild))
    return tuple(np.concatenate([p[k] for p in parts]) for k in range(4))


# -- configuration -----------------------------------------------------------------------

@pytest.mark.parametrize("changes, message", [
    (dict(rsqrt_entries=1000), "`rsqrt_entries` must be a power of two between 16 and 65536, "
                               "not 1000"),
    (dict(rsqrt_min=0.3), "`rsqrt_min` must be in (0, 1) on a cell boundary (a multiple of "
                          "0.00195312), not 0.3"),
    (dict(rsqrt_method="linaer"), "`rsqrt_method` must be one of 'table', 'linear', not "
                                  "'linaer'; did you mean 'linear'?"),
    (dict(dot_format="u1.15"), "`dot_format` must be signed (sI.F), not u1.15"),
    (dict(rsqrt_format="s1.16"), "`rsqrt_format` must be unsigned (uI.F), not s1.16"),
    (dict(rsqrt_format="u0.16"), "`rsqrt_format` must have an integer bit (R reaches 1 / "
                                 "sqrt(rsqrt_min) > 1), not u0.16"),
    (dict(rsqrt_min=0.0625), "`rsqrt_format` u1.16 cannot hold R = 4.0000 at L2 = "
                             "rsqrt_min = 0.0625"),
    (dict(rsqrt_fraction_bits=0), "`rsqrt_fraction_bits` must be an integer between 1 and "
                                  "21, not 0"),
    (dict(timing="fast"), "`timing` must be one of 'drawn', 'closed', not 'fast'"),
    (dict(dot_format="s1.4", rsqrt_entries=512), "`rsqrt_entries` must be at most 2**8 for "
     "L2 with 8 fraction bits (a fraction bit must remain), not 512"),
    (dict(name=""), "`name` must be a non-empty string, not ''"),
    (dict(out_format="s1.x"), "`out_format`: a fixed-point format must look like 's1.14' or "
                              "'u5.11', not 's1.x'"),
])
def test_refused_configurations(changes, message):
    with pytest.raises(ValueError, match="^" + __import__("re").escape(message) + "$"):
        ClassicConfig(**changes)


def test_presets():
    c = classic_preset("classic")
    assert is_classic(c) and not is_classic(preset("paper"))
    assert (c.rsqrt_method, c.schedule, c.timing, c.multipliers) == ("linear", "pipelined",
                                                                      "drawn", 16)
    assert classic_preset("classic-table").multipliers == 15
    assert classic_preset("classic-closed").replace(name="classic", timing="drawn") == c
    data = c.to_dict()
    assert data["kind"] == "classic" and data["dot_format"] == "s1.15"
    assert ClassicConfig(**{k: v for k, v in data.items() if k not in ("kind", "version")}) == c
    with pytest.raises(ValueError, match=r"^unknown baseline configuration 'clasic'; expected "
                                         r"one of classic, classic-closed, classic-table; did "
                                         r"you mean 'classic'\?$"):
        classic_preset("clasic")


# -- graph and tables ----------------------------------------------------------------------

def test_graph_ports_products_and_widths():
    c = classic_preset("classic")
    g = datapath(c)
    assert [node.name for node in g.inputs] == list(CLASSIC_INPUTS)
    assert len(g.products) == 16
    values = g.values
    # The squares and L2 are known to be non-negative (the window index needs it).
    assert all(values[v].lo == 0 for v in ("x*x", "y*y", "z*z", "L2"))
    assert (values["addr"].lo, values["addr"].hi) == (c.low_address, c.rsqrt_entries - 1)
    assert (values["frac"].frac, values["frac"].width) == (10, 10)
    # R stays unsigned and 17 bits: x (s17) * R fits one 18x18 DSP multiplier.
    assert not values["R"].signed and values["R"].width == 17
    for left, right in g.products.values():
        assert values[left].width + (not values[left].signed) <= 18
        assert values[right].width + (not values[right].signed) <= 18
    assert set(g.rounding_terms("out_x")) == {"round_dot", "rsqrt_round", "round_out"}


def test_window_index_refuses_a_signed_key():
    from tangent_unit.models.fixed import FixedFormat
    from tangent_unit.models.graph import GraphBuilder, GraphError
    g = GraphBuilder("demo")
    g.input("k", FixedFormat.parse("s1.14"))
    g.window_index("addr", "k", flag="f", fraction="frac", shift=4, low=2, entries=16,
                   fraction_bits=2)
    with pytest.raises(GraphError, match=r"^node 'addr' of demo: a window index needs a key "
                                         r"that is never negative, not -32768\.\.32767$"):
        g.build()


@pytest.mark.parametrize("config", CONFIGS, ids=IDS)
def test_tables(config):
    r0, d = rsqrt_tables(config)
    lo_cell = config.low_address
    width = 2.0 ** -config.cell_bits
    k = np.arange(lo_cell, config.rsqrt_entries)
    lo, hi = k * width, (k + 1) * width
    scale = 1 << config.rsqrt_format.frac_bits
    if config.rsqrt_method == "linear":
        # D is the chord's drop across the cell, rounded to R codes.
        assert np.array_equal(d[k], np.floor((lo ** -0.5 - hi ** -0.5) * scale + 0.5))
    else:
        assert not d.any()
    # R of every (cell, fraction) lies within two codes of 1 / sqrt(L2) over the L2 it
    # serves (the sag of the chord, centred, and the roundings of R0, D and the
    # correction), and the cells that are never read hold the first served cell's words.
    r = rsqrt_of_cells(config)[k] / scale
    step = width / r.shape[1]
    sub_lo = lo[:, None] + step * np.arange(r.shape[1])[None, :]
    assert np.all(r <= sub_lo ** -0.5 + 2.0 / scale)
    assert np.all(r >= (sub_lo + step) ** -0.5 - 2.0 / scale)
    # ... and R0 centres the error: over a cell its two sides differ by at most what one
    # code of R0 moves it (sqrt(L2) / scale, a hair more where the two sides' L2 differ).
    rel = r[:, :, None] * np.sqrt(np.stack([sub_lo, sub_lo + step], axis=2)) - 1
    sides = rel.max(axis=(1, 2)) + rel.min(axis=(1, 2))
    assert np.all(np.abs(sides) <= 1.01 * np.sqrt(hi) / scale)
    assert np.all(r0[:lo_cell] == r0[lo_cell]) and np.all(d[:lo_cell] == d[lo_cell])
    words, bits, _ = rsqrt_words(config)
    assert np.array_equal(words & ((1 << config.rsqrt_format.width) - 1), r0)
    assert np.array_equal(words >> config.rsqrt_format.width, d)
    lines = rsqrt_contents(config).splitlines()
    assert len(lines) == config.rsqrt_entries and int(lines[-1], 16) == words[-1]
    assert all(len(line) == -(-bits // 4) for line in lines)


@pytest.mark.parametrize("config", CONFIGS, ids=IDS)
def test_rsqrt_error_is_the_largest_over_every_l2_code(config):
    """The budget's walk over cells and fraction codes against a brute force on L2 codes
    through the scalar oracle: the first and last code each (cell, fraction) serves, and
    random codes between."""
    fd = config.dot_format.frac_bits
    per = 2 * fd - config.cell_bits - (config.rsqrt_fraction_bits
                                       if config.rsqrt_method == "linear" else 0)
    lo, hi = 0.82, 1.0
    first = math.ceil(lo * 2 ** (2 * fd)) >> per
    last = math.floor(hi * 2 ** (2 * fd)) >> per
    starts = np.arange(first, last + 1, dtype=np.int64) << per
    rng = np.random.default_rng(1)
    codes = np.concatenate([starts, starts + (1 << per) - 1,
                            rng.integers(starts[0], starts[-1], 5000)])
    codes = codes[(codes >= lo * 2 ** (2 * fd)) & (codes <= hi * 2 ** (2 * fd))]
    r = np.array([rsqrt_scalar(int(code), config)[0] for code in codes])
    brute = float(np.abs(r * config.rsqrt_format.ulp * np.sqrt(codes * 2.0 ** (-2 * fd))
                         - 1).max())
    walked = rsqrt_error(config, lo, hi)
    assert brute <= walked <= brute * (1 + 1e-6) + 1e-12


def test_rsqrt_error_refuses_outside_the_table():
    c = classic_preset("classic")
    with pytest.raises(NoBound, match=r"^\|u\|\^2 from 0.2 to 1 leaves the rsqrt table of "
                                      r"configuration 'classic' \(0.25 to 2\)$"):
        rsqrt_error(c, 0.2, 1.0)


# -- the model -------------------------------------------------------------------------------

@pytest.mark.parametrize("config", CONFIGS, ids=IDS)
def test_model_matches_the_scalar_oracle(config):
    a, t, b, n = _mixed(config, 800, seed=3)
    result = classic_codes(a, t, b, n, config)
    for i in range(len(a)):
        codes, sat = classic_scalar(a[i], t[i], b[i], n[i], config)
        assert tuple(result.codes[i]) == codes, i
        assert int(result.flags[i]) == sat, i


def test_model_flags_clipped_codes_and_checks_shapes():
    c = classic_preset("classic")
    a, t, b, n = (v[:4] for v in encode_frames(*frame_inputs(4, seed=1), c))
    big = t.copy()
    big[0, 0] = c.in_format.max_code + 5
    result = classic_codes(a, big, b, n, c)
    assert result.flags[0] & Flag.CLIP and not result.flags[1:].any()
    with pytest.raises(ValueError, match=r"^`a`, `t`, `b` and `n` must have the same shape, "
                                         r"not \(4, 3\), \(3, 3\), \(4, 3\), \(4, 3\)$"):
        classic_codes(a, t[:3], b, n, c)
    with pytest.raises(ValueError, match=r"^`b` must hold integer codes, not float64$"):
        classic_codes(a, t, b.astype(float), n, c)


def test_truth_is_the_classic_computation():
    a, t, b, n = frame_inputs(2000, seed=5)
    truth = classic_reference(a, t, b, n)
    assert np.allclose(truth, classic_transform(a, t, b, n), rtol=0, atol=FLOAT_IDENTITY)
    assert np.allclose(np.linalg.norm(truth, axis=1), 1.0, rtol=0, atol=FLOAT_IDENTITY)
    # With an orthonormal frame the normalization changes nothing: M a itself.
    frame = np.linalg.qr(np.random.default_rng(2).normal(size=(2000, 3, 3)))[0]
    unit = a / np.linalg.norm(a, axis=1, keepdims=True)
    rows = frame.transpose(0, 2, 1)
    plain = np.einsum("mij,mj->mi", rows, unit)
    assert np.allclose(classic_reference(unit, rows[:, 0], rows[:, 1], rows[:, 2]), plain,
                       rtol=0, atol=FLOAT_IDENTITY)


def test_frame_inputs_keep_their_contract():
    a, t, b, n = frame_inputs(100_000, seed=7)
    assert np.allclose(np.linalg.norm(a, axis=1), 1.0, rtol=0, atol=FLOAT_RELATIVE)
    for row in (t, b, n):
        length = np.linalg.norm(row, axis=1)
        # A blend of unit rows turned by at most SPREAD: cos(SPREAD) <= |row| <= 1.
        assert length.min() >= math.cos(SPREAD) - FLOAT_RELATIVE and length.max() <= 1.0
    v = np.linalg.norm(np.stack([np.sum(r * a, axis=1) for r in (t, b, n)], axis=1), axis=1)
    assert v.min() >= CONTRACT.length_min - FLOAT_RELATIVE
    assert v.max() <= CONTRACT.length_max + FLOAT_RELATIVE
    # The rows are 0.9 to 1.0 long: the normalization is needed.
    assert np.linalg.norm(t, axis=1).min() < 0.93 and v.min() < 0.95
    again = frame_inputs(100_000, seed=7)
    assert all(np.array_equal(x, y) for x, y in zip((a, t, b, n), again))
    assert not np.array_equal(frame_inputs(10, seed=8)[0], frame_inputs(10, seed=7)[0])
    # The presets' vectors: A and the normal the frame is built about.
    pa, pn = random_unit_pairs(100_000, seed=7)
    assert np.array_equal(a, pa)
    assert np.all(np.sum(normalize(n) * pn, axis=1) >= math.cos(SPREAD) - FLOAT_RELATIVE)
    # The tangents are drawn apart from A: T0 is not perpendicular to A.
    assert np.abs(np.mean(np.abs(np.sum(normalize(t) * a, axis=1))) - 0.5) < 0.01
    with pytest.raises(ValueError, match=r"^`a` and `n0` must have one shape \(m, 3\), not "
                                         r"\(2, 3\) and \(3, 3\)$"):
        frames_about(pa[:2], pn[:3])


def test_model_errors_in_the_benchmarks_shape():
    c = classic_preset("classic")
    a, n0 = random_unit_pairs(1000, seed=4)
    error = classic_model_errors(c, a, n0, seed=4)
    assert error.shape == (1000,)
    assert np.array_equal(error, classic_errors_of(*frame_inputs(1000, seed=4), c)[0])
    with pytest.raises(ValueError, match=r"^`count` must be an int >= 0, not -1$"):
        frame_inputs(-1)


# -- the budget ------------------------------------------------------------------------------

@pytest.mark.parametrize("config", CONFIGS, ids=IDS)
def test_bound_holds_on_random_frames(config):
    bound = classic_bound(config)
    assert math.isclose(sum(bound.terms[t] for t in CLASSIC_TERMS), bound.bound,
                        rel_tol=FLOAT_RELATIVE)
    measured = classic_band_errors(config, 200_000, seed=11)
    assert list(measured.count) == sorted(measured.count) and measured.count[-1] == 200_000
    assert np.all(measured.worst <= bound.bound)
    if config.name in CLASSIC_PRESETS:
        assert measured.worst[-1] >= CLASSIC_TIGHTNESS * bound.bound


@pytest.mark.parametrize("config", CONFIGS, ids=IDS)
def test_stress_cases_keep_the_bound_or_are_flagged(config):
    rows = run_classic_stress(config, count=512)
    assert [r["name"] for r in rows] == [c.name for c in classic_cases(config, count=8)]
    assert all(r["ok"] for r in rows), [r for r in rows if not r["ok"]]
    outside = [r for r in rows if r["bound"] is None]
    assert [r["name"] for r in outside] == ["too-short", "too-long"]
    assert all(r["flagged"] == r["count"] for r in outside)


def test_budget_table_rows():
    c = classic_preset("classic")
    rows = classic_budget_table(c, random=20_000, seed=1)
    assert [r["ny_max"] for r in rows] == list(BENCH_BANDS)
    for r in rows:
        assert r["measured"] == max(r["measured_random"], r["measured_cells"]) <= r["bound"]
        assert math.isclose(r["measured_ulps"], r["measured"] / c.out_format.ulp)


def test_bound_refusals():
    c = classic_preset("classic")
    with pytest.raises(NoBound, match=r"^\|u\|\^2 from 0\.159832 to 1\.00042 leaves the rsqrt "
                                      r"table of configuration .classic. \(0\.25 to 2\)$"):
        classic_bound(c, Contract(0.4, 1.0, 1.0))
    with pytest.raises(NoBound, match=r"^the formats of configuration 'v-narrow' could "
                                      r"saturate on the contract's inputs; the error bound "
                                      r"assumes nothing saturates$"):
        classic_bound(ClassicConfig(name="v-narrow", dot_format="s0.15"),
                      Contract(0.9, 1.0, 1.0))


def test_classic_table_is_worse_and_the_bound_says_why():
    """The design choice the preset rests on: without interpolation the same table is four
    times worse, and its budget's rsqrt term says so."""
    linear, table = classic_preset("classic"), classic_preset("classic-table")
    assert classic_bound(table).terms["rsqrt"] > 20 * classic_bound(linear).terms["rsqrt"]
    a, t, b, n = frame_inputs(100_000, seed=2)
    e_linear = classic_errors_of(a, t, b, n, linear)[0].max()
    e_table = classic_errors_of(a, t, b, n, table)[0].max()
    assert e_table > 3 * e_linear
