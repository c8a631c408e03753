"""The Verilog around a design under test, so that its own timing is what place and route
measures: the out-of-context harness, and the two ceiling designs (a bare registered
multiplier, a bare registered ROM read).

The harness is written in Verilog, not Amaranth: it wraps the very file that
``tangent-unit verilog`` exports (the one a user drops into a flow), and the ceiling designs
must be exactly a multiplier and a memory with nothing of Amaranth's around them. Every input
of the design comes from one shift register fed by the pin ``sin``; every output goes into a
capture register and then through a pipelined XOR tree (four inputs a stage, each registered)
to the pin ``sout``. The device sees three pins (``clk``, ``sin``, ``sout``) and every path of
the design under test starts and ends at a register.
"""

from dataclasses import dataclass

__all__ = ["HARNESS_TOP", "Port", "MulShape", "harness_verilog", "multiplier_verilog",
           "rom_verilog", "XOR_FANIN"]

#: The top module of every placed design.
HARNESS_TOP = "harness"
#: Inputs of one XOR of the output tree (a LUT4 on both targets).
XOR_FANIN = 4


@dataclass(frozen=True)
class Port:
    """A port of the design under test (``clk`` is not one: the harness drives it)."""

    name: str
    direction: str      # "in" or "out"
    width: int


@dataclass(frozen=True)
class MulShape:
    """A multiplier's operand shape as Yosys sees it after width reduction."""

    a_width: int
    b_width: int
    signed: bool

    def __str__(self):
        s = "s" if self.signed else "u"
        return f"{s}{self.a_width} x {s}{self.b_width}"


def _xor_tree(width):
    """Verilog lines of a registered XOR tree from ``cap`` (``width`` bits) to ``sout``."""
    lines, source, level = [], "cap", 0
    while width > 1:
        groups = -(-width // XOR_FANIN)
        name = f"x{level}"
        lines.append(f"  reg [{groups - 1}:0] {name};")
        for g in range(groups):
            lo, hi = g * XOR_FANIN, min(width, (g + 1) * XOR_FANIN) - 1
            lines.append(f"  always @(posedge clk) {name}[{g}] <= ^{source}[{hi}:{lo}];")
        source, width, level = name, groups, level + 1
    lines.append("  reg sout_r;")
    lines.append(f"  always @(posedge clk) sout_r <= ^{source};")
    lines.append("  assign sout = sout_r;")
    return lines


def harness_verilog(top, ports):
    """The harness around module ``top`` with ``ports`` (a list of :class:`Port`).

    Returns
    -------
    str, Verilog of module :data:`HARNESS_TOP` (ports ``clk``, ``sin``, ``sout``)
    """
    ins = [p for p in ports if p.direction == "in"]
    outs = [p for p in ports if p.direction == "out"]
    if not ins or not outs:
        raise ValueError(f"`ports` must have at least one input and one output, not "
                         f"{len(ins)} inputs and {len(outs)} outputs")
    n_in = sum(p.width for p in ins)
    n_out = sum(p.width for p in outs)
    lines = [f"module {HARNESS_TOP}(input wire clk, input wire sin, output wire sout);",
             f"  reg [{n_in - 1}:0] chain;",
             f"  always @(posedge clk) chain <= {{chain[{n_in - 2}:0], sin}};"
             if n_in > 1 else "  always @(posedge clk) chain <= sin;"]
    for p in outs:
        lines.append(f"  wire [{p.width - 1}:0] o_{p.name};")
    lines.append(f"  reg [{n_out - 1}:0] cap;")
    lines.append("  always @(posedge clk) cap <= {" + ", ".join(f"o_{p.name}" for p in outs)
                 + "};")
    connections, low = [".clk(clk)"], 0
    for p in ins:
        connections.append(f".{p.name}(chain[{low + p.width - 1}:{low}])")
        low += p.width
    connections += [f".{p.name}(o_{p.name})" for p in outs]
    lines.append(f"  {top} dut (" + ", ".join(connections) + ");")
    lines += _xor_tree(n_out)
    lines.append("endmodule")
    return "\n".join(lines) + "\n"


def multiplier_verilog(shape, *, name="ceiling_mul"):
    """A bare registered multiplier of ``shape``: operands registered, the product registered.

    Returns
    -------
    str, Verilog of module ``name`` (ports ``clk``, ``a``, ``b``, ``p``)
    """
    s = "signed " if shape.signed else ""
    p_width = shape.a_width + shape.b_width
    return (f"module {name}(input wire clk, input wire [{shape.a_width - 1}:0] a, "
            f"input wire [{shape.b_width - 1}:0] b, output reg [{p_width - 1}:0] p);\n"
            f"  reg {s}[{shape.a_width - 1}:0] a_r;\n"
            f"  reg {s}[{shape.b_width - 1}:0] b_r;\n"
            f"  always @(posedge clk) begin\n"
            f"    a_r <= a;\n    b_r <= b;\n    p <= a_r * b_r;\n  end\n"
            f"endmodule\n")


def rom_verilog(entries, width, hex_file, *, name="ceiling_rom"):
    """A bare registered ROM read: the address registered, a synchronous read (a block RAM's
    own output register), the word registered again, with the contents of ``hex_file``
    (``$readmemh``, one word a line, a path relative to the tool's working directory).

    Returns
    -------
    str, Verilog of module ``name`` (ports ``clk``, ``addr``, ``data``)
    """
    bits = (entries - 1).bit_length()
    return (f"module {name}(input wire clk, input wire [{bits - 1}:0] addr, "
            f"output reg [{width - 1}:0] data);\n"
            f"  reg [{width - 1}:0] mem [0:{entries - 1}];\n"
            f"  initial $readmemh(\"{hex_file}\", mem);\n"
            f"  reg [{bits - 1}:0] addr_r;\n"
            f"  reg [{width - 1}:0] word;\n"
            f"  always @(posedge clk) begin\n"
            f"    addr_r <= addr;\n    word <= mem[addr_r];\n    data <= word;\n  end\n"
            f"endmodule\n")
