import pytest
from amaranth.hdl import Fragment

from tangent_unit.models.config import preset, Config
from tangent_unit.rtl._dataflow import plan
from tangent_unit.rtl.schedule import SCHEDULE_TABLE, Schedule, Slot, schedule_for
from tangent_unit.rtl.tangent_unit import TangentUnit

EXPECTED = {  # preset: (multipliers, ii, latency)
    "paper": (5, 4, 5),
    "paper-ii2": (5, 2, 5),
    "paper-pipelined": (8, 1, 4),
}


@pytest.mark.parametrize("name", EXPECTED)
def test_ii_and_latency(name):
    unit = TangentUnit(preset(name))
    Fragment.get(unit, None)
    assert (unit.plan.schedule.multipliers, unit.ii, unit.latency) == EXPECTED[name]


def test_figure2_shape():
    s = SCHEDULE_TABLE["figure2"]
    counts = [len(s.on(k)) for k in range(1, 6)]
    assert counts == [1, 1, 1, 1, 4]
    assert s.forbidden == {1, 2, 3}


def test_figure2_four_intermediate_registers():
    # The multi-bit intermediates held in registers (not the inputs, flags or outputs).
    p = plan(preset("paper"))
    held = {r.value for r in p.registers} - set("ax ay az nx ny nz x y z flags".split())
    held -= {"pole", "sat_d", "sat_xn", "sat_yn"}
    assert held == {"S", "ax*nz", "Yn", "Xn*R"}
    assert p.rom_hold


def test_ii2_every_multiplier_shared_on_opposite_parity():
    s = SCHEDULE_TABLE["ii2"]
    assert s.multipliers == 5 and s.ii == 2
    assert all(d % 2 for d in s.forbidden)


def test_too_few_multipliers():
    # A configuration its schedule cannot run is refused when it is made (the RTL builds
    # every configuration that validates).
    with pytest.raises(ValueError, match=r"^schedule 'pipelined' needs 8 multipliers, but "
                                         r"`multipliers` is 5$"):
        Config(schedule="pipelined", multipliers=5)
    with pytest.raises(ValueError, match=r"^schedule 'figure2' needs 5 multipliers, but "
                                         r"`multipliers` is 4$"):
        Config(multipliers=4)


def test_more_multipliers_than_needed_use_the_schedule():
    assert plan(Config(multipliers=16)).schedule.multipliers == 5


def test_bad_schedules():
    good = SCHEDULE_TABLE["figure2"].slots
    with pytest.raises(ValueError, match=r"^schedule 'x' must place each of .* exactly once, "
                                         r"not .*$"):
        Schedule("x", good[:-1], "")
    moved = tuple(Slot(s.product, 6 if s.multiplier == 5 else s.multiplier, s.cycle)
                  for s in good)
    with pytest.raises(ValueError, match=r"^schedule 'x' must use multipliers 1\.\.N without "
                                         r"gaps, not \[1, 2, 3, 4, 6\]$"):
        Schedule("x", moved, "")
    clash = tuple(Slot(s.product, s.multiplier, 4 if s.product == "Yn*R" else s.cycle)
                  for s in good)
    with pytest.raises(ValueError, match=r"^schedule 'x' uses MUL5 twice in the same cycle "
                                         r"modulo its initiation interval 4$"):
        Schedule("x", clash, "")


def test_product_before_its_operands(monkeypatch):
    early = tuple(Slot(s.product, s.multiplier, 1 if s.product == "Yn*R" else s.cycle)
                  for s in SCHEDULE_TABLE["ii2"].slots)
    early = tuple(Slot(s.product, 2 if s.product == "Yn*R" else s.multiplier, s.cycle)
                  for s in early)
    monkeypatch.setitem(SCHEDULE_TABLE, "ii2", Schedule("ii2", early, ""))
    with pytest.raises(ValueError, match=r"^schedule 'ii2' starts Yn\*R in cycle 1, but Yn "
                                         r"exists only from cycle 2$"):
        plan(preset("paper-ii2"))


def test_every_configured_schedule_has_a_table_and_no_other():
    # One source: a name in Config's SCHEDULES without a table (or a table no Config can
    # name) fails here, not as a KeyError in the RTL.
    from tangent_unit.models.config import SCHEDULES
    assert tuple(SCHEDULE_TABLE) == SCHEDULES


def test_an_unknown_schedule_is_refused_by_name():
    config = preset("paper").replace()
    object.__setattr__(config, "schedule", "zigzag")      # past Config's own check
    with pytest.raises(ValueError, match=r"^unknown schedule 'zigzag'; expected one of "
                                         r"figure2, ii2, ii2-4, pipelined$"):
        schedule_for(config)


# -- the timing-closed form's extra stages ---------------------------------------------------

def _closed(name):
    return plan(preset(name).replace(timing="closed"))


@pytest.mark.parametrize("name, split", [("cheap", {"addr"}), ("nxz", {"addr"}),
                                         ("paper", set()), ("floor", set())])
def test_a_timing_closed_segmented_index_takes_two_cycles(name, split):
    # The segmented index's address and pole exist two cycles after it runs; a uniform or
    # window index's, and every drawn one's, as any step's.
    closed = _closed(name)
    assert {"addr"} & closed.split == split
    ran = closed.cycle["addr"]
    node = closed.graph["addr"]
    assert {closed.ready[v] - ran for v in node.outputs} == {2 if split else 1}
    assert plan(preset(name)).split == frozenset()


@pytest.mark.parametrize("name, sums", [("paper", {"S"}), ("paper-pipelined", {"S"}),
                                        ("floor", set())])
def test_a_timing_closed_sum_of_three_terms_takes_two_cycles(name, sums):
    # S = ax nx + ay ny + az nz: one carry chain a cycle, the first two terms' sum
    # registered halfway; a sum of two terms (floor's S and P) takes one.
    closed = _closed(name)
    adds = [n for n in closed.nodes if n.op == "add"]
    assert {n.name for n in adds} & closed.split == sums
    for node in adds:
        assert closed.ready[node.outputs[0]] - closed.cycle[node.name] == \
            (2 if len(node.inputs) > 2 else 1)


def test_a_timing_closed_normalization_takes_two_cycles():
    # floor's normalization of h: its count and its shifted value exist two cycles after it
    # runs (the count registered halfway), and the drawn form's in the same cycle.
    closed, drawn = _closed("floor"), plan(preset("floor"))
    assert "m" in closed.split
    ran = closed.cycle["m"]
    assert {closed.ready[v] - ran for v in closed.graph["m"].outputs} == {2}
    assert {drawn.ready[v] - drawn.cycle["m"] for v in drawn.graph["m"].outputs} == {0}


@pytest.mark.parametrize("rounding", ["Xkq.q", "Hkq.q", "Pkq.q"])
def test_a_timing_closed_rounding_of_a_saturated_value_starts_a_stage(rounding):
    # floor's quantizations: the saturation of the scaled value in one cycle, the rounding
    # to nearest in the next, and its own saturation in the one after; drawn, all in one.
    closed, drawn = _closed("floor"), plan(preset("floor"))
    clipped = closed.graph[rounding].inputs[0]
    for p, after in ((closed, 1), (drawn, 0)):
        assert p.cycle[rounding] - p.cycle[p.graph.maker(clipped).name] == after
        assert p.cycle[rounding[:-2]] - p.cycle[rounding] == after


@pytest.mark.parametrize("name, after", [("cheap", 1), ("wide", 1), ("paper", 0), ("floor", 0)])
def test_the_pole_multiplexer_ends_a_timing_closed_stage(name, after):
    # With the pole policy "axis", the outputs' saturation and the flags run a cycle after
    # the pole's multiplexer; without it (paper) with their rounding. floor's multiplexers
    # are in steps of their own, not the output step, and keep their cycles.
    closed = _closed(name)
    source = closed.graph["x"].inputs[0]
    assert closed.cycle["x"] - closed.cycle[closed.graph.maker(source).name] == after
    if closed.graph["x"].step == closed.graph["flags"].step:
        assert closed.cycle["flags"] == closed.cycle["x"]


@pytest.mark.parametrize("name, wide", [
    ("wide", {1: (2, 2), 2: (2, 2), 3: (2, 2), 4: (2, 3), 5: (2, 3)}),
    ("cheap", {5: (0, 1)}), ("accurate", {3: (0, 2), 4: (2, 2)}),
    ("paper-pipelined", {7: (0, 1), 8: (0, 1)}), ("paper-ii2", {4: (0, 1), 5: (0, 1)})])
def test_a_multiplier_wider_than_a_dsp_block_takes_a_cycle_more(name, wide):
    # An operand wider than the SB_MAC16's 16 bits: wide's s18 N and its R (u8.10, 18 bits:
    # a 19-bit signed operand); accurate's s18; the u16 R of a signed product (17 bits with
    # its sign), alone on a multiplier (paper-pipelined) or shared with a signed s16 (an s17
    # operand). Those multipliers read their products three cycles after the slot, the
    # others two.
    closed = _closed(name)
    assert closed.wide == wide
    for slot in closed.schedule.slots:
        assert closed.ready[slot.product] == slot.cycle + 2 + (slot.multiplier in wide)
    assert plan(preset(name)).wide == {}


@pytest.mark.parametrize("name", ["nxz", "accurate", "wide", "paper"])
def test_a_split_product_reads_a_rom_value_from_a_register(name):
    # The fabric's share of a split product reads its operands before their registers: a
    # ROM read it takes has gone through a register first (nxz's R x Xn straight from the
    # block RAM was its slowest path); an unsplit product may read the port itself.
    closed = _closed(name)
    for slot in closed.schedule.slots:
        for value in closed.graph[slot.product].inputs:
            if closed.graph.maker(value).op == "rom" and slot.multiplier in closed.wide:
                assert slot.cycle > closed.ready[value], (slot, value)
