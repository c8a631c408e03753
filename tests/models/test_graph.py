"""The datapath description: graph checks, range inference, op counts, the evaluator."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from tangent_unit.models.config import Config, PRESETS, preset
from tangent_unit.models.datapaths import FRAME_PRODUCTS, datapath
from tangent_unit.models.evaluate import compile_graph
from tangent_unit.models.fixed import FixedFormat
from tangent_unit.models.flags import Flag
from tangent_unit.models.graph import GraphBuilder, GraphError, Value, bits_for
from tangent_unit.models.families.formula9.rom import pole_address, rom_address
from tangent_unit.models.rom import rom_codes
from amaranth.hdl import Signal, signed
from tangent_unit.rtl._arith import rom_address as rtl_rom_address
from tangent_unit.rtl.schedule import schedule_for
from tangent_unit.models.schedules import SCHEDULE_TABLE

S114 = FixedFormat.parse("s1.14")


def _two_inputs(name="g"):
    g = GraphBuilder(name)
    g.input("a", S114)
    g.input("b", S114)
    return g


def test_ranges_are_exact():
    g = _two_inputs()
    g.mul("a*b", "a", "b")
    g.add("s", [(1, "a*b"), (-1, "a*b")])
    g.shift("q", "s", 14, "nearest")
    v, _ = g.saturate("v", "q", S114, flag="sat")
    g.output((v, v, v), g.pack("flags", []))
    graph = g.build()
    product = graph.values["a*b"]
    assert (product.lo, product.hi, product.frac) == (-(2 ** 15) * (2 ** 15 - 1), 2 ** 30, 28)
    s = graph.values["s"]
    assert (s.lo, s.hi) == (-product.hi + product.lo, product.hi - product.lo)
    q = graph.values["q"]
    assert (q.lo, q.hi, q.frac) == ((s.lo + 2 ** 13) >> 14, (s.hi + 2 ** 13) >> 14, 14)
    assert graph.values["v"].width == 16 and graph.values["sat"].width == 1


def test_bits_for():
    assert [bits_for(0, 1), bits_for(0, 255), bits_for(-128, 127), bits_for(-129, 0)] == \
        [1, 8, 8, 9]
    assert Value("v", 0, -1, 0).signed and not Value("v", 0, 0, 3).signed


@pytest.mark.parametrize("build, message", [
    (lambda g: g.mul("m", "a", "c"), r"^node 'm' of g reads 'c' before any node makes it$"),
    (lambda g: (g.mul("m", "a", "b"), g.add("s", [(1, "m"), (1, "a")])),
     r"^node 's' of g combines values with 14 and 28 fraction bits; align them with a shift "
     r"first$"),
    (lambda g: (g.mul("m", "a", "b"), g.saturate("v", "m", S114, flag="f")),
     r"^node 'v' of g saturates a value with 28 fraction bits to s1\.14$"),
    (lambda g: (g.mul("a", "a", "b")), r"^g has two nodes called 'a'$"),
    (lambda g: g.shift("w", "a", -50), r"^the formats make the intermediate w 66 bits wide; at "
     r"most 62 are supported \(the model computes in 64-bit integers\)$"),
    (lambda g: g.add("s", [(1, "a")]), r"^node 's' of g: 1 signs for 1 inputs$"),
])
def test_bad_graphs_name_the_node(build, message):
    g = _two_inputs()
    with pytest.raises(GraphError, match=message):
        build(g)
        g.output(("a", "a", "a"), g.pack("flags", []))
        g.build()


def test_a_graph_needs_one_output():
    with pytest.raises(GraphError, match=r"^g must have exactly one output node, not 0$"):
        _two_inputs().build()


@pytest.mark.parametrize("name", PRESETS)
def test_op_count_is_the_graphs(name):
    count = datapath(preset(name)).op_count()
    products = ({"ny": 8, "nxz": 10, "rsqrt": 15}[preset(name).r_from]
                + (len(FRAME_PRODUCTS) if preset(name).frame == "asset" else 0))
    assert count["multiplications"] == products
    # The rsqrt table's word is read as its two fields, C0 and D.
    assert count["rom_reads"] == (2 if preset(name).r_from == "rsqrt" else 1)


def test_a_schedule_that_cannot_run_the_graph_is_refused():
    # Refused when the configuration is made, so that what validates can be built.
    with pytest.raises(ValueError, match=r"^schedule 'figure2' cannot run the datapath of "
                                         r"configuration 'floor': it has no slot for product "
                                         r"D\*frac$"):
        preset("floor").replace(schedule="figure2", multipliers=5)
    with pytest.raises(ValueError, match=r"^schedule 'ii2-4' has no idle slot for product "
                                         r"fc\*xu of the datapath of configuration "
                                         r"'accurate' \(its 4 multipliers are busy in every "
                                         r"cycle modulo 2\)$"):
        preset("accurate").replace(frame="asset")
    assert schedule_for(preset("nxz")).multipliers == 10
    with pytest.raises(ValueError, match=r"^schedule 'pipelined' needs 10 multipliers, but "
                                         r"`multipliers` is 8$"):
        preset("nxz").replace(multipliers=8)


def test_figure2_idle_slots_take_a_datapaths_further_products():
    # Figure 2 uses 8 of its 20 multiplier slots: h = nx^2 + nz^2 of nxz, or the rotation
    # into the asset's frame, run in the others, at the same II on the same 5 multipliers,
    # each product no earlier than its operands exist, the table's own slots unchanged.
    table = {s.product: s for s in SCHEDULE_TABLE["figure2"].slots}
    for config in (preset("nxz").replace(schedule="figure2", multipliers=5),
                   preset("paper").replace(frame="asset")):
        graph = datapath(config)
        schedule = schedule_for(config)
        assert (schedule.multipliers, schedule.ii) == (5, 4)
        assert sorted(s.product for s in schedule.slots) == sorted(graph.products)
        assert all(schedule.slot(p) == slot for p, slot in table.items())
        for m in range(1, 6):
            phases = [s.cycle % 4 for s in schedule.on(m)]
            assert len(phases) == len(set(phases))
    frame = schedule_for(preset("paper").replace(frame="asset"))
    # xu exists once Xn*R (cycle 2) is read, yu once Yn*R (cycle 3) is.
    assert {p: (frame.slot(p).cycle, frame.slot(p).multiplier) for p in FRAME_PRODUCTS} == {
        "fc*xu": (3, 1), "fs*xu": (3, 2), "fs*yu": (4, 4), "fc*yu": (5, 1)}


def test_evaluator_reuses_columns_and_writes_outputs_in_place():
    # paper: three scratch columns for 27 operations (each node that reads only inputs runs
    # just before its first reader); x, y, z end in the output columns.
    program = compile_graph(datapath(preset("paper")))
    assert program.columns == 3
    assert "np.copyto(o" not in program.source


def test_pole_outputs_run_only_where_a_chunk_has_a_pole():
    # The axis policy's outputs are computed inside `if pole is not None:`.
    source = compile_graph(datapath(preset("accurate"))).source
    pole = source.split(" = rom_address(", 1)[0].rsplit(", ", 1)[1]
    body = source.split(f"if {pole} is not None:", 1)
    assert len(body) == 2 and "np.negative(c2" in body[1] and "np.negative(c2" not in body[0]


def _run_one(graph, codes):
    """Run ``graph`` (one input) on ``codes``: its three outputs and the flags."""
    program = compile_graph(graph)
    count = len(codes)
    outs = np.empty((3, count), dtype=np.int64)
    flags = np.zeros(count, dtype=np.int64)
    program.run([np.asarray(codes, dtype=np.int64)], outs, flags,
                np.empty((max(program.columns, 1), count), dtype=np.int64))
    return outs, flags


@given(st.integers(-(1 << 39), (1 << 39) - 1), st.integers(0, 20))
def test_shift_and_saturate_match_python(x, shift):
    wide = FixedFormat.parse("s25.14")
    g = GraphBuilder("g")
    g.input("a", wide)
    g.shift("t", "a", shift, "truncate")
    g.shift("n", "a", shift, "nearest")
    _, flag = g.saturate("z", "a", S114, flag="sat")
    g.output(("t", "n", "z"), g.pack("flags", [(Flag.SAT, flag)]))
    (t, n, z), flags = _run_one(g.build(), [x])
    assert t[0] == x >> shift
    assert n[0] == ((x + (1 << (shift - 1))) >> shift if shift else x)
    assert z[0] == min(max(x, -32768), 32767)
    assert flags[0] == (0 if -32768 <= x <= 32767 else int(Flag.SAT))


def test_saturate_flags_and_clips():
    wide = FixedFormat.parse("s25.14")
    g = GraphBuilder("g")
    g.input("a", wide)
    _, flag = g.saturate("z", "a", S114, flag="sat")
    g.output(("z", "z", "z"), g.pack("flags", [(Flag.SAT, flag)]))
    (_, _, z), flags = _run_one(g.build(), [0, 40000, -40000, 32767, -32768])
    assert z.tolist() == [0, 32767, -32768, 32767, -32768]
    assert flags.tolist() == [0, 1, 1, 0, 0]


@pytest.mark.parametrize("call", [
    lambda c: rom_address(np.zeros(3, dtype=np.int64), c),
    lambda c: pole_address(c),
    lambda c: rom_codes(c),
    lambda c: rtl_rom_address(None, Signal(signed(16)), c),     # refused before m is used
], ids=["model address", "pole address", "contents", "rtl address"])
def test_an_unknown_rom_index_is_refused_not_taken_for_another(call):
    # A name added to ROM_INDEXES without its code must not run another scheme's.
    config = preset("accurate").replace()
    object.__setattr__(config, "rom_index", "logarithmic")      # past Config's own check
    with pytest.raises(ValueError, match=r"^no ROM index for `r_from` 'ny' with `rom_index` "
                                         r"'logarithmic'; expected one of ny/uniform, "
                                         r"ny/segmented, nxz/segmented$"):
        call(config)
