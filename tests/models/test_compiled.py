"""The fused loop compiled from the graph (models/compiled.py) against the NumPy evaluator,
the reference: every bit of every output and of the flags, on every preset and family (the
classic baseline's too, and the presets with run-time skip), on every Ny code, random unit
vectors, the stress cases and codes outside the input format; a planted difference in the
generator is caught; without numba the NumPy evaluator runs, said in one line."""

import sys
import tracemalloc

import numpy as np
import pytest

import tangent_unit.models.compiled as compiled
from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.families import family_of
from tangent_unit.models.families.classic.config import CLASSIC_PRESETS
from tangent_unit.models.families.classic.model import encode_frames, frame_inputs
from tangent_unit.models.families.classic.stress import classic_cases
from tangent_unit.models.fixed_model import (code_dtype, encode_frame, run_vectors,
                                             transform_codes, transform_columns,
                                             transform_narrow, transform_stream)
from tangent_unit.models.flags import Flag, has_skip, in_asset_frame
from tangent_unit.models.ops import OPERATIONS
from tangent_unit.models.reference import random_frames, random_unit_pairs, unit_normal
from tangent_unit.models.stress import stress_cases

pytest.importorskip("numba")

#: Every preset, the presets with run-time skip (every family that has a short path) and
#: the classic baseline's.
SKIP = {f"{name}-skip": config.replace(name=f"{name}-skip", skip="facing")
        for name, config in PRESETS.items() if family_of(config).name != "rsqrt"}
CONFIGS = {**PRESETS, **SKIP, **CLASSIC_PRESETS}


def _every_ny(config, rng):
    """Every code of Ny twice: in a unit normal (its Nx, Nz rounded, A a random unit
    vector), and with every other component a random code of the whole format."""
    fmt = config.in_format
    ny = np.arange(fmt.min_code, fmt.max_code + 1, dtype=np.int64)
    count = len(ny)
    a_unit, _ = random_unit_pairs(count, seed=int(rng.integers(1 << 30)))
    a1 = fmt.encode(a_unit)[0]
    n1 = fmt.encode(unit_normal(np.clip(fmt.decode(ny), -1, 1),
                                rng.uniform(-np.pi, np.pi, count)))[0]
    n1[:, 1] = ny
    a2 = rng.integers(fmt.min_code, fmt.max_code + 1, (count, 3))
    n2 = rng.integers(fmt.min_code, fmt.max_code + 1, (count, 3))
    n2[:, 1] = ny
    return np.concatenate([a1, a2]), np.concatenate([n1, n2])


def _formula9_inputs(config):
    """a, n codes: every Ny code, random unit vectors, every stress case, codes outside the
    input format (clipped and flagged CLIP)."""
    rng = np.random.default_rng(23)
    fmt = config.in_format
    a, n = [], []
    every_a, every_n = _every_ny(config, rng)
    a.append(every_a), n.append(every_n)
    ua, un = random_unit_pairs(20000, seed=5)
    a.append(fmt.encode(ua)[0]), n.append(fmt.encode(un)[0])
    for case in stress_cases(config):
        a.append(case.a), n.append(case.n)
    wide = rng.integers(4 * fmt.min_code, 4 * fmt.max_code, (2000, 3))
    a.append(wide), n.append(rng.permuted(wide, axis=0))
    return np.concatenate(a), np.concatenate(n)


def _extras(config, count):
    """cull and frame arguments for a unit that has those ports (random), else None."""
    rng = np.random.default_rng(7)
    cull = rng.integers(0, 2, count) if has_skip(config) else None
    frame = encode_frame(random_frames(count, seed=3), config) if in_asset_frame(config) \
        else None
    return cull, frame


def _assert_same(got, want, what):
    codes_ok = np.array_equal(got.codes, want.codes)
    flags_ok = np.array_equal(got.flags, want.flags)
    if not (codes_ok and flags_ok):
        bad = np.flatnonzero((got.codes != want.codes).any(axis=1) | (got.flags != want.flags))
        k = bad[0]
        raise AssertionError(f"{what}: {len(bad)} vectors differ, the first #{k}: codes "
                             f"{got.codes[k].tolist()} flags {int(got.flags[k])}, the NumPy "
                             f"evaluator's {want.codes[k].tolist()} flags {int(want.flags[k])}")


@pytest.fixture(scope="module")
def cases():
    """config name -> (inputs, the NumPy evaluator's result): made once for the module."""
    made = {}
    for name, config in CONFIGS.items():
        if family_of(config).takes_frames:
            rng = np.random.default_rng(11)
            parts = [encode_frames(*frame_inputs(20000, seed=2), config)]
            parts += [encode_frames(*case.floats, config) for case in classic_cases(config)]
            fmt = config.in_format
            every = np.arange(fmt.min_code, fmt.max_code + 1)
            vectors = [rng.integers(fmt.min_code, fmt.max_code + 1, (len(every), 3))
                       for _ in range(4)]
            vectors[3][:, 1] = every
            parts.append(vectors)
            vectors = [np.concatenate([p[k] for p in parts]) for k in range(4)]
            made[name] = ("frames", vectors, run_vectors(vectors, config))
        else:
            a, n = _formula9_inputs(config)
            cull, frame = _extras(config, len(a))
            made[name] = ("pairs", (a, n, cull, frame),
                          transform_codes(a, n, config, cull=cull, frame=frame))
    return made


@pytest.mark.parametrize("name", CONFIGS)
def test_compiled_is_bit_exact(name, cases):
    config = CONFIGS[name]
    kind, inputs, want = cases[name]
    if kind == "frames":
        got = run_vectors(inputs, config, engine="compiled")
    else:
        a, n, cull, frame = inputs
        got = transform_codes(a, n, config, cull=cull, frame=frame, engine="compiled")
    assert compiled.loop_for(config).failed is None
    _assert_same(got, want, f"{name}, (n, 3) codes")
    assert np.count_nonzero(want.flags) > 100     # the saturating and clipping paths ran


@pytest.mark.parametrize("name", [n for n in CONFIGS if n not in CLASSIC_PRESETS])
def test_narrow_columns_are_bit_exact(name, cases):
    """int16 columns in (int32 for ``wide``), int16 outputs and uint8 flags out."""
    config = CONFIGS[name]
    _, (a, n, cull, frame), want = cases[name]
    fmt = config.in_format
    keep = ((a >= fmt.min_code) & (a <= fmt.max_code) & (n >= fmt.min_code)
            & (n <= fmt.max_code)).all(axis=1)
    dtype = code_dtype(config)
    assert dtype == (np.int32 if name.startswith("wide") else np.int16)
    columns = [c.astype(dtype) for c in (*a[keep].T, *n[keep].T)]
    if cull is not None:
        columns.append(cull[keep].astype(dtype))
    if frame is not None:
        columns += [c.astype(dtype) for c in frame[keep].T]
    out, flags = transform_narrow(columns, config)
    assert out.dtype == dtype and flags.dtype == np.uint8
    np.testing.assert_array_equal(out.T, want.codes[keep])
    np.testing.assert_array_equal(flags, want.flags[keep])
    # Two threads, each on its block: the same bits.
    out2, flags2 = transform_narrow(columns, config, threads=2)
    np.testing.assert_array_equal(out2, out)
    np.testing.assert_array_equal(flags2, flags)


def test_left_out_ports_are_the_defaults():
    """Six columns for a unit with cull and frame ports: nothing skipped, the identity."""
    config = SKIP["paper-asset-skip"]
    a, n = (preset("paper").in_format.encode(v)[0] for v in random_unit_pairs(5000, seed=1))
    columns = [c.astype(np.int16) for c in (*a.T, *n.T)]
    out, flags = transform_narrow(columns, config)
    want = transform_codes(a, n, preset("paper"))
    np.testing.assert_array_equal(out.T, want.codes)
    np.testing.assert_array_equal(flags, want.flags)


def test_transform_columns_takes_the_engine():
    config = preset("accurate")
    a, n = (config.in_format.encode(v)[0] for v in random_unit_pairs(30000, seed=4))
    columns = np.ascontiguousarray(np.concatenate([a, n], axis=1).T)
    for got, want in zip(transform_columns(columns, config, engine="compiled", threads=2),
                         transform_columns(columns, config)):
        np.testing.assert_array_equal(got, want)


def test_the_key_table_is_the_familys_index():
    """The loop reads a family's ROM address and pole from a table of the key's high bits
    (``rom_key_shift``): the same as the family's own index on every key it can see."""
    rng = np.random.default_rng(2)
    for name in ("paper", "accurate", "nxz"):
        config = preset(name)
        graph = datapath(config)
        node = next(n for n in graph.nodes if n.op == "rom_index")
        key = graph.values[node.inputs[0]]
        shift, base, table, magnitude = compiled.key_table(graph, node)
        assert magnitude == (name != "nxz")        # |Ny|'s index: a table on |Ny|
        keys = np.unique(np.r_[key.lo, key.hi, rng.integers(key.lo, key.hi + 1, 200000)])
        address, pole = family_of(config).rom_address(keys.copy(), config)
        words = table[((np.abs(keys) if magnitude else keys) >> shift) - base].astype(np.int64)
        np.testing.assert_array_equal(words >> 1, address)
        np.testing.assert_array_equal(words & 1, np.zeros_like(keys) if pole is None else pole)


def _every_ny_run(config, program):
    rng = np.random.default_rng(1)
    a, n = _every_ny(config, rng)
    columns = [*a.T, *n.T]
    out = np.empty((3, len(a)), dtype=np.int64)
    flags = np.empty(len(a), dtype=np.int64)
    assert program.run(columns, list(out), flags)
    return out, flags, transform_codes(a, n, config)


@pytest.mark.parametrize("name, op, planted", [
    # A truncating shift that rounds half up: one ulp high on half the outputs.
    ("paper", "shift",
     lambda self, graph, node, p, args, out, consts:
         [f"{out[0]} = ({args[0]} + {1 << (p['shift'] - 1)}) >> {p['shift']}"]
         if p["shift"] > 0 else [f"{out[0]} = {args[0]} << {-p['shift']}"]),
    # A saturation that flags the largest code too.
    ("accurate", "saturate",
     lambda self, graph, node, p, args, out, consts:
         [f"{out[1]} = int({args[0]} < {p['format'].min_code}) | "
          f"int({args[0]} >= {p['format'].max_code})",
          f"{out[0]} = min(max({args[0]}, {p['format'].min_code}), {p['format'].max_code})"]),
])
def test_a_planted_difference_in_the_generator_is_caught(name, op, planted, monkeypatch):
    config = preset(name)
    out, flags, want = _every_ny_run(config, compiled.LoopProgram(config))
    assert np.array_equal(out.T, want.codes) and np.array_equal(flags, want.flags)
    monkeypatch.setattr(OPERATIONS[op], "scalar", planted.__get__(OPERATIONS[op]))
    out, flags, want = _every_ny_run(config, compiled.LoopProgram(config))
    assert not (np.array_equal(out.T, want.codes) and np.array_equal(flags, want.flags))


def test_a_wrong_key_shift_is_caught(monkeypatch):
    """The nxz index reads hk = h >> F: a table on h >> (F + 1) differs."""
    config = preset("nxz")
    family = family_of(config)
    monkeypatch.setattr(type(family.key), "key_shift", lambda self, c: c.in_format.frac_bits + 1)
    out, flags, want = _every_ny_run(config, compiled.LoopProgram(config))
    assert not np.array_equal(out.T, want.codes)


def test_without_numba_the_numpy_evaluator_runs_said_once(monkeypatch, capsys):
    config = preset("paper").replace(name="no-numba")
    monkeypatch.setitem(sys.modules, "numba", None)     # `import numba` fails
    monkeypatch.setattr(compiled, "_said", set())
    monkeypatch.setattr(compiled, "_programs", {})
    a, n = (config.in_format.encode(v)[0] for v in random_unit_pairs(3000, seed=6))
    want = transform_codes(a, n, config)
    _assert_same(transform_codes(a, n, config, engine="compiled"), want, "fallback")
    out, flags = transform_narrow([c.astype(np.int16) for c in (*a.T, *n.T)], config)
    np.testing.assert_array_equal(out.T, want.codes)
    np.testing.assert_array_equal(flags, want.flags)
    assert capsys.readouterr().err == compiled.FALLBACK_LINE + "\n"
    assert compiled.numba_version() is None


def test_the_stream_runs_in_bounded_memory():
    """Chunks of a stream reuse two buffers: the peak does not grow with the vectors run."""
    config = preset("paper")
    chunk = 1 << 16

    def chunks(count, check):
        rng = np.random.default_rng(0)
        for _ in range(count):
            a, n = rng.normal(size=(2, chunk, 3)) * 0.5
            columns = np.concatenate([config.in_format.encode(a)[0],
                                      config.in_format.encode(n)[0]], axis=1).T
            if check is not None:
                check.append(columns)
            yield np.ascontiguousarray(columns, dtype=np.int16)

    kept = []
    for k, (out, flags) in enumerate(transform_stream(chunks(3, kept), config)):
        want = transform_columns(np.ascontiguousarray(kept[k]), config)
        np.testing.assert_array_equal(out, want[0])
        np.testing.assert_array_equal(flags, want[1])
    peaks = []
    for count in (4, 40):
        tracemalloc.start()
        for out, flags in transform_stream(chunks(count, None), config):
            pass
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    assert peaks[1] < 1.2 * peaks[0] and peaks[1] < 40 * chunk * 8


@pytest.mark.parametrize("call, message", [
    (lambda c: transform_narrow([np.zeros(4, np.int16)] * 5, c),
     r"^`columns` must hold 6 columns \(ax, ay, az, nx, ny, nz\), not 5$"),
    (lambda c: transform_narrow([np.zeros(4, np.int16)] * 5 + [np.zeros(3, np.int16)], c),
     r"^`columns` must be \(n,\) arrays of one length; nz has shape \(3,\)$"),
    (lambda c: transform_narrow([np.zeros(4)] * 6, c),
     r"^`columns` must hold integer codes; ax holds float64$"),
    (lambda c: transform_narrow([np.zeros(4, np.int16)] * 6, c, out=np.zeros((3, 4))),
     r"^`out` must be a \(3, 4\) int16 array, not \(3, 4\) float64$"),
    (lambda c: transform_narrow([np.zeros(4, np.int16)] * 6, c, engine="c"),
     r"^`engine` must be one of numpy, compiled, not 'c'$"),
    (lambda c: transform_narrow([np.zeros(4, np.int16)] * 6, c, threads=0),
     r"^`threads` must be a positive integer or None, not 0$"),
    (lambda c: transform_narrow([np.zeros(4, np.int16)] * 6 + [np.full(4, 2, np.int16)],
                                c.replace(name="s", skip="facing")),
     r"^`columns` cull must be 0 or 1, not 2$"),
])
def test_misuse_is_one_line(call, message):
    with pytest.raises(ValueError, match=message):
        call(preset("paper"))


def test_the_loop_is_one_pass_over_the_graph():
    """One loop, no NumPy call in its body but the scalar casts: every node fused."""
    source = compiled.LoopProgram(preset("floor"), jit=False).source
    assert source.count("for i in") == 1
    body = source.split("for i in", 1)[1]
    assert "np." not in body.replace("np.int64(", "").replace("np.int32(", "")
    assert f"flags[i] = " in body and body.count("o0[i] = ") == 1
    assert all(op in OPERATIONS for op in {n.op for n in datapath(preset("floor")).nodes})
