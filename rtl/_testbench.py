"""``tb_tangent_unit.v``: the export's self-checking Verilog bench (Icarus, ``-g2012``).

It reads ``tangent_unit_vectors.hex`` (:func:`rtl.bench_vectors.vectors_text`), offers the
vectors in order with random gaps on ``in_valid`` and random stalls (and a 64-cycle burst in
every 512) on ``out_ready``, both from a 32-bit xorshift register in the bench; drives random
bits on the payload while ``in_valid`` is low; checks every output word and its flags against
the file in order, that a stalled output holds its payload, that nothing comes out past the
last vector and that the stream does not hang. It ends with one line, ``PASS`` or ``FAIL``
with the mismatch count, and ``$fatal`` (a non-zero exit of ``vvp``) on a failure.
"""

from .bench_vectors import VECTORS_FILE, input_ports, output_ports

__all__ = ["BENCH_TOP", "testbench_verilog"]

BENCH_TOP = "tb_tangent_unit"

_BENCH = """\
// {top}.v: the self-checking bench of the exported tangent_unit ({name}), written by
// `tangent-unit verilog`. Reads {vectors} (inputs, then the bit-exact model's
// out_x out_y out_z out_flags), offers the {count} vectors with random gaps on in_valid and
// random stalls on out_ready (a 32-bit xorshift register), and checks every output in order.
// One line at the end: PASS, or FAIL and the mismatch count with $fatal (non-zero exit).
`timescale 1ns/1ps
module {top};
  localparam N = {count}, F = {fields}, W = {word};
  localparam PATIENCE = {patience}, TAIL = {tail}, RESET = 4, REPORT = 10;
  reg clk = 0, rst = 1, in_valid = 0, out_ready = 0;
{regs}
  wire in_ready, out_valid;
{wires}
  reg [W-1:0] mem [0:F*N-1];
  reg [W-1:0] want_x, want_y, want_z, want_f;
  reg [31:0] rnd = 32'h2545f491;
  reg held = 0;
{held_regs}
  integer sent = 0, got = 0, errors = 0, cycle = 0, idle = 0, tail = 0;
  tangent_unit dut(.clk(clk), .rst(rst), .in_valid(in_valid), .in_ready(in_ready),
    {in_ports},
    .out_valid(out_valid), .out_ready(out_ready),
    .out_x(out_x), .out_y(out_y), .out_z(out_z), .out_flags(out_flags));
  initial $readmemh("{vectors}", mem);
  always #5 clk = ~clk;

  function [31:0] xorshift(input [31:0] x);
    reg [31:0] y;
    begin
      y = x ^ (x << 13);
      y = y ^ (y >> 17);
      xorshift = y ^ (y << 5);
    end
  endfunction

  task mismatch(input [8*40-1:0] what);
    begin
      errors = errors + 1;
      if (errors <= REPORT)
        $display("{top}: vector %0d: %0s: got %h %h %h %h, want %h %h %h %h", got, what,
                 out_x, out_y, out_z, out_flags, want_x, want_y, want_z, want_f);
    end
  endtask

  task finish(input [8*40-1:0] why);
    begin
      if (errors == 0 && why == "") begin
        $display("{top} PASS: %0d vectors, 0 mismatches, %0d cycles", got, cycle);
        $finish;
      end else begin
        $display("{top} FAIL: %0d of %0d vectors out, %0d mismatches, %0d cycles%0s",
                 got, N, errors, cycle, why);
        $fatal(1, "{top}: the unit disagrees with the bit-exact model");
      end
    end
  endtask

  always @(posedge clk) begin
    cycle = cycle + 1;
    rnd = xorshift(rnd);
    if (cycle == RESET) rst <= 0;
    if (!rst) begin
      if (held && !(out_valid && {held_same})) begin
        want_x = held_x; want_y = held_y; want_z = held_z; want_f = held_f;
        mismatch("a stalled output did not hold");
      end
      held = out_valid && !out_ready;
{held_take}
      if (in_valid && in_ready) begin
        sent = sent + 1;
        idle = 0;
      end else if (in_valid || got < sent) idle = idle + (out_ready ? 1 : 0);
      if (out_valid && out_ready) begin
        idle = 0;
        if (got >= N) mismatch("an output past the last vector");
        else begin
          want_x = mem[F*got+{ix}];
          want_y = mem[F*got+{iy}];
          want_z = mem[F*got+{iz}];
          want_f = mem[F*got+{iflags}];
          if (out_x !== want_x[{wo}:0] || out_y !== want_y[{wo}:0] || out_z !== want_z[{wo}:0])
            mismatch("output word");
          else if (out_flags !== want_f[{wf}:0]) mismatch("flags");
        end
        got = got + 1;
      end
      if (got >= N && sent >= N) begin
        tail = tail + 1;
        if (tail > TAIL) finish("");
      end else if (idle > PATIENCE) finish(" (hang: nothing moved)");
      if (cycle > 64 * N + 1000) finish(" (out of cycles)");
      // The next cycle's drive: an offered vector stays until taken; a new one follows
      // with a gap one time in four; the payload is random while in_valid is low.
      if (!(in_valid && !in_ready)) begin
        if (sent < N && rnd[1:0] != 2'b00) begin
          in_valid <= 1;
{offer}
        end else begin
          in_valid <= 0;
{junk}
        end
      end
      out_ready <= (got >= N) || !(rnd[4:2] < 3'd3 || cycle % 512 >= 448);
    end
  end
endmodule
"""


def testbench_verilog(config, *, count, latency, ii):
    """The text of ``tb_tangent_unit.v`` for ``config``'s unit and ``count`` vectors of the
    vectors file (``latency``, ``ii``: the unit's, from its sheet)."""
    inputs = input_ports(config)
    outputs = dict(output_ports(config))
    wo, wf = outputs["out_x"] - 1, outputs["out_flags"] - 1
    fields = len(inputs) + 4
    word = max([width for _, width in inputs] + [wo + 1, wf + 1])
    regs = "\n".join(f"  reg [{width - 1}:0] {name} = 0;" for name, width in inputs)
    wires = (f"  wire [{wo}:0] out_x, out_y, out_z;\n"
             f"  wire [{wf}:0] out_flags;")
    held_regs = (f"  reg [{wo}:0] held_x, held_y, held_z;\n"
                 f"  reg [{wf}:0] held_f;")
    held_same = ("out_x === held_x && out_y === held_y && out_z === held_z && "
                 "out_flags === held_f")
    held_take = ("      held_x = out_x; held_y = out_y; held_z = out_z; "
                 "held_f = out_flags;")
    in_ports = ",\n    ".join(", ".join(f".{name}({name})" for name, _ in inputs[k:k + 3])
                              for k in range(0, len(inputs), 3))
    offer = "\n".join(f"          {name} <= mem[F*sent+{j}];"
                      for j, (name, _) in enumerate(inputs))
    junk = "\n".join(f"          {name} <= rnd ^ (rnd >> {j + 7});"
                     for j, (name, _) in enumerate(inputs))
    k = len(inputs)
    return _BENCH.format(top=BENCH_TOP, name=config.name, vectors=VECTORS_FILE,
                         count=count, fields=fields, word=word,
                         patience=4 * (latency + ii) + 32, tail=latency + 2 * ii + 8,
                         regs=regs, wires=wires, held_regs=held_regs, held_same=held_same,
                         held_take=held_take, in_ports=in_ports, offer=offer, junk=junk,
                         ix=k, iy=k + 1, iz=k + 2, iflags=k + 3, wo=wo, wf=wf)
