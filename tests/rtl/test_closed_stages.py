"""The timing contract of every timing-closed plan (rtl/_dataflow.py), checked on the plan
itself: which operations may follow one another inside one clock cycle, which nodes take two,
and the cycles a product split between a DSP block and the fabric takes. The RTL is bit-exact
whatever the stages are, so only these tests see a stage rule broken; the rules are the ones
that closed timing on both FPGA families (docs/fpga.md)."""

import pytest

from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.graph import COMBINATIONAL
from tangent_unit.rtl._dataflow import DSP_WIDTH, operand_split, plan

CLOSED = {name: plan(preset(name).replace(timing="closed")) for name in PRESETS}


def _kind(node):
    return f"{node.op}/{node.params['rounding']}" if node.op == "shift" else node.op


def _in_one_cycle(p):
    """(maker, reader) for every value a combinational node reads inside the cycle it was
    made in: the pairs of operations that share one clock cycle."""
    g = p.graph
    pairs = []
    for node in p.nodes:
        if node.op not in COMBINATIONAL:
            continue
        for value in node.inputs:
            maker = g.maker(value)
            if (maker.op in COMBINATIONAL and maker.step == node.step
                    and p.cycle[maker.name] == p.cycle[node.name]
                    and maker.name not in p.split):
                pairs.append((maker, node))
    return pairs


#: Pairs that may not share a cycle: a sum (its carry chain) or a barrel shifter with
#: anything after it, a rounding adder with the comparators of a saturation either way.
FORBIDDEN = {("add", "*"), ("scale", "*"), ("normalize", "*"),
             ("shift/nearest", "saturate"), ("saturate", "shift/nearest")}


@pytest.mark.parametrize("name", CLOSED)
def test_no_cycle_holds_two_carry_chains_in_a_row(name):
    p = CLOSED[name]
    bad = [(m.name, n.name) for m, n in _in_one_cycle(p)
           if (_kind(m), "*") in FORBIDDEN or (_kind(m), _kind(n)) in FORBIDDEN]
    assert bad == []


@pytest.mark.parametrize("name", CLOSED)
def test_the_flags_step_saturates_after_its_multiplexer(name):
    """In the step that makes the flags, the pole policy's multiplexer and the saturation of
    what it selected sit in two cycles (the outputs' rounding and the multiplexer, then the
    saturation and the flags)."""
    p = CLOSED[name]
    out_step = p.graph.maker(p.graph.output.params["flags"]).step
    assert [(m.name, n.name) for m, n in _in_one_cycle(p)
            if m.op == "select" and n.op == "saturate" and n.step == out_step] == []


@pytest.mark.parametrize("name", CLOSED)
def test_two_cycle_nodes(name):
    """A sum of more than two terms and a normalization take two cycles (one carry chain or
    one barrel shifter a cycle), and so does a segmented ROM index; nothing else does."""
    p, segmented = CLOSED[name], preset(name).rom_index == "segmented"
    expected = {n.name for n in p.nodes
                if (n.op == "add" and len(n.inputs) > 2) or n.op == "normalize"
                or (n.op == "rom_index" and n.params["key"] != "window" and segmented)}
    assert p.split == expected
    for node in p.nodes:
        if node.name in p.split:
            assert all(p.ready[v] == p.cycle[node.name] + 2 for v in node.outputs)


@pytest.mark.parametrize("is_signed, width, signed_product, split", [
    (True, 16, True, (0, False)), (True, 17, True, (1, False)), (True, 19, True, (3, False)),
    (False, 15, True, (0, False)), (False, 16, True, (0, True)), (False, 17, True, (1, True)),
    (False, 16, False, (0, False)), (False, 18, False, (2, False)),
])
def test_operand_split(is_signed, width, signed_product, split):
    """The block takes the top 16 bits; an unsigned operand of a signed product whose top bit
    the block would read as a sign (16 bits or more) hands that bit's weight to the fabric."""
    assert DSP_WIDTH == 16
    assert operand_split(is_signed, width, signed_product) == split


@pytest.mark.parametrize("name", CLOSED)
def test_a_split_product_takes_a_cycle_more(name):
    """A product of a multiplier with a wide operand (``Plan.wide``) exists three cycles
    after its slot (the block's two registers and the sum of the halves), any other two."""
    p = CLOSED[name]
    for slot in p.schedule.slots:
        node = p.graph[slot.product]
        wait = 3 if slot.multiplier in p.wide else 2
        assert p.ready[node.outputs[0]] == slot.cycle + wait, slot.product
