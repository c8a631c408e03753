"""The delay memories of ``Config.delays = "memory"`` (rtl/_delays.py) against what the docs
say of them: the block RAMs they take on the UP5K, from the plan and from the shipped place
and route of the very Verilog."""

import pytest

from tangent_unit.fpga.cache import load_shipped
from tangent_unit.fpga.flow import result_key
from tangent_unit.fpga.targets import target
from tangent_unit.models.config import preset
from tangent_unit.rtl._delays import COLUMN_BITS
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


def test_floor_asset_in_memory_would_not_have_the_block_rams():
    """README and tests/fpga/test_doc.py's UP5K_MISFITS: floor-asset's closed form with its
    delays in memory would need 26 columns beside its ROM's 6 blocks, 32 of the 30."""
    config = preset("floor-asset-closed")
    assert config.delays == "registers"
    columns = _columns(config.replace(delays="memory"))
    rom = _shipped(preset("floor-asset"))["bram"]
    assert (columns, rom) == (26, 6)
    assert columns + rom > target(UP5K).capacity["bram"]


def test_registers_carry_no_memory():
    assert plan(preset("floor-closed").replace(delays="registers")).memories == ()
    assert plan(preset("floor")).memories == ()      # the drawn form keeps its registers
