"""The delay memories of ``Config.delays = "memory"`` (rtl/_delays.py) against what the docs
say of them: the block RAMs they take on the UP5K, from the plan and from the shipped place
and route of the very Verilog."""

import itertools
import random

import pytest

from tangent_unit.fpga.cache import load_shipped
from tangent_unit.fpga.flow import result_key
from tangent_unit.fpga.targets import target
from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.rtl._delays import (BLOCK_RAMS, COLUMN_BITS, COLUMN_COST, MIN_DELAY,
                                      delay_memories, rom_blocks)
from tangent_unit.rtl._dataflow import plan

UP5K = "ice40-up5k"


def _columns(config):
    """The 16-bit block RAM columns of ``config``'s delay memories."""
    return sum(-(-d.width // COLUMN_BITS) for d in plan(config).memories)


def _shipped(config):
    result = load_shipped(result_key(config, UP5K, 1))
    assert result is not None, "docs/fpga.md is stale: run `python docs/regenerate.py`"
    return result


@pytest.mark.parametrize("name, columns", [("nxz", 12), ("floor", 21)])
def test_the_memories_take_the_block_rams_the_docs_say(name, columns):
    """docs/design.md and rtl/_delays.py: floor-closed's delays take 21 columns beside its
    ROM's blocks (27 of the UP5K's 30), nxz-closed's 12 (17); the placed design takes just
    those: the drawn form's block RAMs (its ROM) and one for each column."""
    closed = preset(f"{name}-closed")
    assert closed.delays == "memory" and _columns(closed) == columns
    assert _shipped(closed)["bram"] == _shipped(preset(name))["bram"] + columns
    assert _shipped(closed)["bram"] <= target(UP5K).capacity["bram"]


def test_floor_asset_in_memory_keeps_to_the_block_rams_its_rom_leaves(monkeypatch):
    """floor-asset's closed form with its delays in memory: the least cost would take 26
    columns beside its ROM's 6 blocks, 32 of the UP5K's 30; within the 24 its ROM leaves,
    the memories take 23 (29 of 30)."""
    from tangent_unit.rtl import _dataflow
    config = preset("floor-asset-closed").replace(delays="memory")
    rom = _shipped(preset("floor-asset"))["bram"]
    assert (_columns(config), rom) == (23, 6)
    assert _columns(config) + rom <= target(UP5K).capacity["bram"]
    monkeypatch.setattr(_dataflow, "BLOCK_RAMS", 1000)
    assert _columns(config) == 26


def test_registers_carry_no_memory():
    assert plan(preset("floor-closed").replace(delays="registers")).memories == ()
    assert plan(preset("floor")).memories == ()      # the drawn form keeps its registers


def _cost(segments, widths, memories):
    """What :func:`delay_memories` minimizes, from its answer: the registers of the
    segments left in chains, and each memory's pad and read registers and its columns."""
    placed = {(s.value, s.start, s.end) for m in memories for s in m.segments}
    kept = sum((end - start) * widths[v] for v, start, end in segments
               if (v, start, end) not in placed)
    return kept + sum(COLUMN_COST * -(-m.width // COLUMN_BITS) + m.width
                      + sum(s.pad * s.width for s in m.segments) for m in memories)


def _least(segments, widths, columns):
    """The least cost by trying every choice: the lengths, sorted, cut into runs, each run
    kept in registers or one memory (as the dynamic program chooses among)."""
    usable = [s for s in segments if s[2] - s[1] - 1 >= MIN_DELAY]
    lengths = sorted({end - start for _, start, end in usable})
    best = None
    for cuts in itertools.product((False, True), repeat=max(len(lengths) - 1, 0)):
        runs, run = [], [lengths[0]] if lengths else []
        for cut, n in zip(cuts, lengths[1:]):
            if cut:
                runs.append(run)
                run = []
            run.append(n)
        runs += [run] if run else []
        for in_memory in itertools.product((False, True), repeat=len(runs)):
            cost = taken = 0
            for run, memory in zip(runs, in_memory):
                group = [s for s in usable if s[2] - s[1] in run]
                if not memory:
                    cost += sum((end - start) * widths[v] for v, start, end in group)
                    continue
                width = sum(widths[v] for v, _, _ in group)
                taken += -(-width // COLUMN_BITS)
                cost += COLUMN_COST * -(-width // COLUMN_BITS) + width + sum(
                    (end - start - run[0]) * widths[v] for v, start, end in group)
            if taken <= columns and (best is None or cost < best):
                best = cost
    short = sum((end - start) * widths[v] for v, start, end in segments
                if end - start - 1 < MIN_DELAY)
    return (best or 0) + short


@pytest.mark.parametrize("seed", range(40))
def test_the_choice_is_the_least_cost_within_the_columns(seed):
    """rtl/_delays.py: the memories are the least cost of every choice (tried one by one)
    within the columns given, on made-up segments of up to six lengths."""
    rng = random.Random(seed)
    lengths = rng.sample(range(2, 41), rng.randint(1, 6))
    segments = [(f"v{k}", start, start + rng.choice(lengths))
                for k, start in enumerate(rng.randint(0, 20) for _ in range(rng.randint(1, 9)))]
    widths = {v: rng.choice((1, 3, 8, 16, 17, 30)) for v, _, _ in segments}
    for columns in (0, 1, 2, 3, 5, None):
        memories = delay_memories(segments, widths, columns=columns)
        taken = sum(-(-m.width // COLUMN_BITS) for m in memories)
        assert columns is None or taken <= columns
        assert _cost(segments, widths, memories) == _least(segments, widths,
                                                           99 if columns is None else columns)


def test_a_budget_that_does_not_bind_keeps_the_least_cost_choice():
    """The segments that floor-closed's and nxz-closed's memories carry: with a budget of
    the columns their least cost takes (21 and 12), the memories are those with no budget."""
    for name in ("floor-closed", "nxz-closed"):
        memories = plan(preset(name)).memories
        taken = sum(-(-m.width // COLUMN_BITS) for m in memories)
        segments = [(s.value, s.start, s.end) for m in memories for s in m.segments]
        widths = {s.value: s.width for m in memories for s in m.segments}
        assert delay_memories(segments, widths, columns=taken) == \
            delay_memories(segments, widths)


@pytest.mark.parametrize("name", list(PRESETS))
def test_the_rom_blocks_bound_the_placed_designs(name):
    """rtl/_delays.py's rom_blocks: never fewer block RAMs than the shipped place and route
    of the drawn form takes (its ROMs alone), and at most one more (Yosys may drop a bit that
    no word of a 4096-word ROM sets: accurate's R, 17 blocks of the 18 counted)."""
    config = preset(name)
    graph = datapath(config)
    counted = sum(rom_blocks(len(n.params["table"]), graph.values[n.outputs[0]].width)
                  for n in graph.nodes if n.op == "rom")
    placed = _shipped(config)["bram"]
    assert placed <= counted <= placed + 1
    assert BLOCK_RAMS == target(UP5K).capacity["bram"]      # one count of the UP5K's RAMs
    closed = preset(f"{name}-closed")
    assert closed.delays == "registers" or _columns(closed) + counted <= BLOCK_RAMS
