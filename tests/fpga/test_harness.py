import re

import pytest

from tangent_unit.fpga import MulShape, Port, harness_verilog, multiplier_verilog, rom_verilog
from tangent_unit.fpga.harness import XOR_FANIN


PORTS = [Port("rst", "in", 1), Port("a", "in", 16), Port("y", "out", 33), Port("ok", "out", 1)]


def test_every_input_from_the_chain_every_output_captured():
    text = harness_verilog("dut_top", PORTS)
    assert text.startswith("module harness(input wire clk, input wire sin, output wire sout);")
    assert "reg [16:0] chain;" in text                      # 1 + 16 input bits
    assert "chain <= {chain[15:0], sin};" in text
    assert ".rst(chain[0:0]), .a(chain[16:1])" in text
    assert "cap <= {o_y, o_ok};" in text and "reg [33:0] cap;" in text


def test_xor_tree_is_registered_and_narrow():
    """Each stage XORs at most XOR_FANIN bits into a register, down to the one pin."""
    text = harness_verilog("dut_top", PORTS)
    stages = re.findall(r"always @\(posedge clk\) (\w+)\[\d+\] <= \^(\w+)\[(\d+):(\d+)\];",
                        text)
    assert stages
    assert all(int(hi) - int(lo) + 1 <= XOR_FANIN for _, _, hi, lo in stages)
    widths = {name: int(w) + 1 for w, name in re.findall(r"reg \[(\d+):0\] (x\d+);", text)}
    assert widths == {"x0": 9, "x1": 3, "x2": 1}            # 34 -> 9 -> 3 -> 1 bits
    assert "sout_r <= ^x2;" in text and "assign sout = sout_r;" in text


def test_harness_needs_inputs_and_outputs():
    with pytest.raises(ValueError, match=r"^`ports` must have at least one input and one "
                                         r"output, not 1 inputs and 0 outputs$"):
        harness_verilog("t", [Port("a", "in", 4)])


def test_multiplier_registers_operands_and_product():
    text = multiplier_verilog(MulShape(16, 17, True))
    assert "input wire [15:0] a, input wire [16:0] b, output reg [32:0] p" in text
    assert "reg signed [15:0] a_r;" in text and "reg signed [16:0] b_r;" in text
    assert "p <= a_r * b_r;" in text
    assert "signed" not in multiplier_verilog(MulShape(8, 8, False))
    assert str(MulShape(16, 17, True)) == "s16 x s17"


def test_rom_read_is_registered():
    text = rom_verilog(1024, 16, "rom.hex")
    assert "input wire [9:0] addr, output reg [15:0] data" in text
    assert "reg [15:0] mem [0:1023];" in text and '$readmemh("rom.hex", mem);' in text
    assert "word <= mem[addr_r];" in text and "data <= word;" in text
