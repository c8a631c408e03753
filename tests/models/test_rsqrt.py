"""The renormalizing datapath (preset ``floor``, :mod:`models.families.rsqrt.datapath`): its graph ops
(``normalize``, ``scale``, ``add``'s offset and binary point), its table, its error bound,
and planted faults that the checks here catch."""

import math

import numpy as np
import pytest

from tangent_unit.models import evaluate
from tangent_unit.models.budget import BANDS, budget_table, error_bound
from tangent_unit.models.config import preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.evaluate import compile_graph
from tangent_unit.models.fixed import FixedFormat
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.flags import Flag
from tangent_unit.models.reference import random_unit_pairs
from tangent_unit.models.graph import GraphBuilder, GraphError
from tangent_unit.models.families.rsqrt.datapath import (c_of_cells, rsqrt_layout, rsqrt_tables,
                                                         rsqrt_words)
from tangent_unit.models.families.rsqrt.budget import RSQRT_TERMS, rsqrt_bound, table_error
from tests.models._rsqrt_scalar import rsqrt_scalar
from tests.tolerances import FLOAT_RELATIVE

FLOOR = preset("floor")
S14 = FixedFormat.parse("s1.14")
#: The issue's bar (issue 9 item 2): within one output ulp of the renormalized floor
#: (docs/bench.md's full run: 8.73e-5, 1.24e-4, 3.00e-4, 8.63e-4).
FLOOR_SLACK_ULPS = 1.0


# -- the ops, on a small graph ----------------------------------------------------------

def _op_graph(*, step=2, limit=7, bits=16, offset=5, frac=None):
    """Inputs u, v (s1.14): x = u*u (never negative), (m, k) = normalize(x), s = v << k,
    t = offset - x (with ``frac``); outputs m, k... as x, y, z: (m, s, t)."""
    g = GraphBuilder("ops")
    g.input("u", S14)
    g.input("v", S14)
    g.square("x", "u")
    g.normalize("m", "x", count="k", step=step, limit=limit, bits=bits)
    g.scale("s", "v", "k", step=1)
    g.add("t", [(-1, "x"), (1, "x"), (-1, "x")], offset=offset, frac=frac)
    g.output(["m", "s", "t"], g.pack("flags", []))
    return g.build()


def _run(graph, u, v):
    program = compile_graph(graph)
    n = len(u)
    outs = [np.zeros(n, dtype=np.int64) for _ in range(3)]
    flags = np.zeros(n, dtype=np.int64)
    work = [np.zeros(n, dtype=np.int64) for _ in range(max(program.columns, 1))]
    program.run([u.astype(np.int64).copy(), v.astype(np.int64).copy()], outs, flags, work)
    return outs


def _normalize_by_definition(x, step, limit, bits):
    k = sum(1 for j in range(1, limit + 1) if x * 2 ** (step * j) < 2 ** bits)
    return x << (step * k), k


def _edge_codes():
    """Codes whose squares sit on and around every power of two, 0 and the extremes."""
    roots = {0, 1, 2, 3, S14.max_code, S14.min_code}
    for e in range(31):
        r = math.isqrt(1 << e)
        roots |= {r - 1, r, r + 1}
    return np.array(sorted(v for v in roots if S14.min_code <= v <= S14.max_code))


@pytest.mark.parametrize("step, limit, bits", [(2, 7, 16), (1, 20, 24), (2, 14, 30),
                                               (3, 2, 12)])
def test_normalize_and_scale_follow_their_definition(step, limit, bits):
    graph = _op_graph(step=step, limit=limit, bits=bits)
    u = _edge_codes()
    v = np.resize(np.array([S14.min_code, -1, 0, 1, S14.max_code]), len(u))
    m, s, _ = _run(graph, u, v)
    for k in range(len(u)):
        x = int(u[k]) ** 2
        want_m, want_k = _normalize_by_definition(x, step, limit, bits)
        assert m[k] == want_m, (x, step, limit, bits)
        assert s[k] == int(v[k]) << want_k
        # The range analysis holds every value.
        assert graph.values["m"].lo <= m[k] <= graph.values["m"].hi
        assert graph.values["s"].lo <= s[k] <= graph.values["s"].hi


def test_add_offset_and_binary_point():
    graph = _op_graph(offset=-7, frac=33)
    u = _edge_codes()
    _, _, t = _run(graph, u, u)
    np.testing.assert_array_equal(t, -7 - u.astype(np.int64) ** 2)
    assert graph.values["t"].frac == 33
    # Interval arithmetic: each of the three terms over x's range 0 .. 2^30, plus the offset.
    top = S14.min_code ** 2
    assert (graph.values["t"].lo, graph.values["t"].hi) == (-7 - 2 * top, top - 7)


def test_range_of_normalize_and_scale():
    g = _op_graph(step=2, limit=7, bits=16)
    assert (g.values["k"].lo, g.values["k"].hi) == (0, 7)
    # x = u*u reaches 2^28: beyond 2^16, so m's range is x's; s reaches v << 7.
    assert g.values["m"].hi == S14.min_code ** 2
    assert (g.values["s"].lo, g.values["s"].hi) == (S14.min_code << 7, S14.max_code << 7)


def test_op_errors():
    g = GraphBuilder("bad")
    g.input("u", S14)
    g.normalize("m", "u", count="k", step=2, limit=3, bits=10)
    g.output(["m", "m", "m"], g.pack("flags", []))
    with pytest.raises(GraphError, match=r"^node 'm' of bad: normalize needs a value that is "
                                         r"never negative, not -32768\.\.32767$"):
        g.build()
    g = GraphBuilder("bad")
    g.input("u", S14)
    g.scale("s", "u", "u")
    g.output(["s", "s", "s"], g.pack("flags", []))
    with pytest.raises(GraphError, match=r"^node 's' of bad: a scale count must never be "
                                         r"negative, not -32768\.\.32767$"):
        g.build()


def test_negative_integer_bits():
    fmt = FixedFormat.parse("s-14.29")
    assert fmt.width == 16 and fmt.max_code == (1 << 15) - 1 and str(fmt) == "s-14.29"
    with pytest.raises(ValueError, match=r"^`int_bits` must be an integer between -40 and 40, "
                                         r"not -41$"):
        FixedFormat(True, -41, 20)


# -- the datapath ---------------------------------------------------------------------

def every_count_vectors(config, per=40, seed=5):
    """Unit A and N codes with h = Nx^2 + Nz^2 at every normalization count k (0 .. limit),
    at the pole, and N with |N| >= 2 (h >= 4, beyond the table)."""
    rng = np.random.default_rng(seed)
    fin = config.in_format.frac_bits
    one = 1 << fin
    rows = []
    for k in range(fin + 1):
        # h around 4^-k: |(nx, nz)| around 2^-k (codes of at least 1).
        for _ in range(per):
            r = max(one * 2.0 ** -k * rng.uniform(0.5, 2.0), 1.0)
            beta = rng.uniform(-np.pi, np.pi)
            nx, nz = int(round(r * math.sin(beta))), int(round(r * math.cos(beta)))
            ny = int(round(math.sqrt(max(one * one - nx * nx - nz * nz, 0.0))))
            ny *= rng.choice([-1, 1])
            rows.append((nx, ny, nz))
    rows += [(0, one, 0), (0, -one, 0), (config.in_format.max_code, 0,
                                         config.in_format.max_code)]
    n = np.array(rows, dtype=np.int64)
    a = rng.normal(size=(len(n), 3))
    a = np.round(a / np.linalg.norm(a, axis=1)[:, None] * one).astype(np.int64)
    return a, n


def _scalar_mismatches(config, a, n, *, graph=None):
    """Vectors where the compiled model (of ``graph``, by default the configuration's) and
    the independent scalar model disagree."""
    if graph is None:
        codes = transform_codes(a, n, config)
        got, flags = codes.codes, codes.flags
    else:
        program = compile_graph(graph)
        cols = [np.ascontiguousarray(v, dtype=np.int64) for v in (*a.T, *n.T)]
        got = [np.zeros(len(a), dtype=np.int64) for _ in range(3)]
        flags = np.zeros(len(a), dtype=np.int64)
        work = [np.zeros(len(a), dtype=np.int64) for _ in range(program.columns)]
        program.run(cols, got, flags, work)
        got = np.stack(got, axis=1)
    bad = []
    for k in range(len(a)):
        codes, f = rsqrt_scalar(a[k], n[k], config)
        if tuple(got[k]) != codes or flags[k] != f:
            bad.append(k)
    return bad


def test_model_matches_the_scalar_model_at_every_count():
    a, n = every_count_vectors(FLOOR)
    assert _scalar_mismatches(FLOOR, a, n) == []
    h = n[:, 0] ** 2 + n[:, 2] ** 2
    counts = {min(max((30 - int(x).bit_length()) // 2, 0), 14) for x in h}
    assert counts == set(range(15))
    flags = transform_codes(a, n, FLOOR).flags
    assert (flags[h == 0] & Flag.POLE).all() and (flags[-1] & Flag.POLE)


def _z_of(s, dd, c):
    """z of the renormalizing datapath from S = A . N and d = (1 - |N|^2) / 2 (codes with 2F
    and 2F + 1 fraction bits), vectorized from the scalar model's formula."""
    def q(v, shift):                                        # round to nearest
        return (v + (1 << (shift - 1))) >> shift
    f2, fd, fo = 2 * c.in_format.frac_bits, c.dot_format.frac_bits, c.out_format.frac_bits
    half = 1 << (c.dot_format.width - 1)
    sq = np.clip(q(s, f2 - fd), -half, half - 1)
    z = q((s << 2) + q(sq * dd, fd - 1), f2 + 2 - fo)
    top = 1 << (c.out_format.width - 1)
    return np.clip(z, -top, top - 1)


def test_one_lsb_of_the_correction_d_is_seen():
    """d = (1 - |N|^2) / 2 corrects z by about S d: one LSB of d moves z across a rounding
    boundary only for about S 2^-15 of the vectors, so random vectors see a d one LSB off
    only by chance (the bound holds either way). Here z is checked, every bit, on 400,000
    quantized unit normals (their |N|^2 is 1 within the codes' error: d is a few hundred
    LSBs), among them at least 10 where d one LSB lower or higher would give another z."""
    a, n = random_unit_pairs(400_000, seed=11)
    fmt = FLOOR.in_format
    (a, _), (n, _) = fmt.encode(a), fmt.encode(n)
    s = (a * n).sum(axis=1)
    width = FLOOR.in_format.width
    dd = np.clip((1 << (2 * fmt.frac_bits)) - (n * n).sum(axis=1),
                 -(1 << (width - 1)), (1 << (width - 1)) - 1)
    expected = _z_of(s, dd, FLOOR)
    decisive = (expected != _z_of(s, dd - 1, FLOOR)) | (expected != _z_of(s, dd + 1, FLOOR))
    assert decisive.sum() >= 10
    got = transform_codes(a, n, FLOOR)
    assert np.array_equal(got.codes[:, 2], expected)


def _fresh_graph():
    """A new graph of the preset (so compiled anew: the compiled program is kept on it)."""
    from tangent_unit.models.families.rsqrt.datapath import rsqrt_datapath
    return rsqrt_datapath.__wrapped__(FLOOR)


@pytest.mark.parametrize("fault", ["normalize-threshold", "normalize-step", "scale-short",
                                   "offset-dropped"])
def test_planted_model_faults_are_caught(fault, monkeypatch):
    """Each planted bug in the evaluator's code of a new op makes the model disagree with the
    scalar model on :func:`every_count_vectors`."""
    original = evaluate._emit

    def broken(graph, node, var, buffer, consts):
        lines = original(graph, node, var, buffer, consts)
        if fault == "normalize-threshold" and node.op == "normalize":
            # x on a threshold counts as below it (x <= t instead of x < t)
            lines = [line.replace("side='left'", "side='right'") for line in lines]
        elif fault == "normalize-step" and node.op == "normalize":
            count = var[node.outputs[1]]
            lines[-1] = lines[-1].replace(f"np.left_shift({count}, 1)", count)
        elif fault == "scale-short" and node.op == "scale":
            count = var[node.inputs[1]]
            lines[-1] = lines[-1].replace(f", {count}, out=", f", {count} & 7, out=")
        elif fault == "offset-dropped" and node.params.get("offset"):
            lines = [line for line in lines if str(node.params["offset"]) not in line]
        return lines
    monkeypatch.setattr(evaluate, "_emit", broken)
    a, n = every_count_vectors(FLOOR)
    assert _scalar_mismatches(FLOOR, a, n, graph=_fresh_graph())


def test_schedule_fits_eight_16_bit_multipliers():
    from tangent_unit.models.schedules import schedule_for
    graph = datapath(FLOOR)
    schedule = schedule_for(FLOOR)
    assert (schedule.ii, schedule.multipliers, len(schedule.slots)) == (2, 8, 15)
    for k in range(1, 9):
        for side in (0, 1):
            shapes = [graph.values[graph.products[s.product][side]] for s in schedule.on(k)]
            signed = any(v.signed for v in shapes)
            width = max(v.width + (signed and not v.signed) for v in shapes)
            assert width <= 16, (k, side, shapes)


# -- the table ------------------------------------------------------------------------

def test_table_words_and_every_cell():
    c0, d = rsqrt_tables(FLOOR)
    a, w, low = rsqrt_layout(FLOOR)
    assert (a, w, low) == (8, 13, 256) and len(c0) == FLOOR.rom_entries
    words, width, _ = rsqrt_words(FLOOR)
    assert width == 24 and np.array_equal(words & 0xFFFF, c0) and np.array_equal(words >> 16, d)
    # Every cell's c is monotonic in its fraction and within the table term of the exact one.
    c = c_of_cells(FLOOR)[low:]
    assert (np.diff(c, axis=1) >= 0).all() and (c <= FLOOR.rom_format.max_code).all()
    error, m_hi, _ = table_error(FLOOR)
    assert error.max() < 1.5 * FLOOR.rom_format.ulp
    # The cells below the table hold the first served cell's words (never read).
    assert (c0[:low] == c0[low]).all() and (d[:low] == d[low]).all()


# -- the bound ------------------------------------------------------------------------

def test_bound_terms_add_up_and_follow_from_the_formats():
    for ny_max in BANDS:
        b = rsqrt_bound(FLOOR, ny_max)
        assert set(b.terms) == set(RSQRT_TERMS) and all(v >= 0 for v in b.terms.values())
        assert math.isclose(sum(b.terms.values()), b.bound, rel_tol=FLOAT_RELATIVE)
        assert b.bound == error_bound(FLOOR, ny_max)
        assert b.terms["round_out"] == FLOOR.out_format.ulp / 2
    bounds = [error_bound(FLOOR, b) for b in (0.0, 0.5, 0.9, 0.99, 0.999)]
    assert bounds == sorted(bounds)


@pytest.mark.parametrize("axis", ["y", "z"])
def test_bound_holds_on_random_and_stress_vectors(axis):
    rows, pole = budget_table(FLOOR.replace(axis=axis), random=150_000, seed=3)
    for row in rows:
        assert 0 < row["measured_random"] <= row["bound"], row
        assert row["measured_cells"] <= row["bound"], row
        assert row["vectors_random"] > 0 and row["vectors_cells"] > 0
    assert pole["cells"] > 0


def test_at_the_floor_in_every_band():
    """Issue 9's bar, measured on the benchmark's own vectors beside its floor."""
    from tangent_unit.bench.accuracy import bench_vectors, floor_errors, model_errors
    a, n = bench_vectors(100_000, seed=0)
    error = model_errors(FLOOR, a, n)
    floor = floor_errors(FLOOR.in_format, a, n)["floor"]
    for ny_max in BANDS:
        inside = np.abs(n[:, 1]) <= ny_max
        excess = (error[inside].max() - floor[inside].max()) / FLOOR.out_format.ulp
        assert excess <= FLOOR_SLACK_ULPS, (ny_max, excess)


@pytest.mark.parametrize("changes, message", [
    (dict(rom_index="segmented"),
     r"^`rom_index` and `rom_value` must be 'uniform' and 'minimax' when `r_from` is 'rsqrt' "
     r"\(cells on the normalized m, each centred for its interpolation\), not 'segmented' and "
     r"'minimax'$"),
    (dict(rom_format="u1.15"),
     r"^`rom_format` must be u0\.F or u-1\.F with F >= 14 when `r_from` is 'rsqrt' \(c = "
     r"1 - 1/sqrt\(m\) is in \[0, 0\.5\)\), not u1\.15$"),
    (dict(rom_format="u0.12"),
     r"^`rom_format` must be u0\.F or u-1\.F with F >= 14 when `r_from` is 'rsqrt' \(c = "
     r"1 - 1/sqrt\(m\) is in \[0, 0\.5\)\), not u0\.12$"),
    (dict(multipliers=7),
     r"^the datapath of configuration 'floor' needs 8 multipliers at an initiation interval "
     r"of 2 \(15 products in 2 groups of operand shapes\), more than 7$"),
])
def test_configurations_the_datapath_refuses(changes, message):
    with pytest.raises(ValueError, match=message):
        FLOOR.replace(**changes)


def test_other_tables_and_formats_build_and_match_the_scalar_model():
    """A smaller table (256 words) and c in u0.16 are other valid configurations: the model
    still matches the scalar model and stays within its bound."""
    for changes in (dict(rom_entries=256), dict(rom_format="u0.16")):
        config = FLOOR.replace(name="variant", **changes)
        a, n = every_count_vectors(config, per=4)
        assert _scalar_mismatches(config, a, n) == []
        rows, _ = budget_table(config, (0.9,), random=30_000, seed=1)
        assert rows[0]["measured"] <= rows[0]["bound"]
