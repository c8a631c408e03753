"""The SystemVerilog wrapper of the formal proof (:mod:`sim.formal`): a shadow of the timing
reference, the properties, and the lemmas that make them inductive.

The shadow follows the reference of :func:`sim.checks.stream_reference` (the rules of
:func:`sim.timing.timing_errors` and :func:`sim.timing.closed_timing_errors`): for the drawn
form a lockstep pipeline of valid bits that advances when its last stage is empty or the
consumer is ready; for the timing-closed form a pipeline that never stalls, a count of the
results in the output buffer (written when a vector reaches the last stage, read by an output
transfer) and a count of the vectors in the unit (the credit). Each property and each group
of lemmas is a preprocessor define, so one text serves every task.

Probes (:class:`Probe`) are wrapper wires that Yosys drives from the unit's own registers
after flattening (``connect``): the valid bits, the output buffer's counters and words, and
the signals on the tracked vector's path (:mod:`sim._formal_tag`). The lemmas tie them to the
shadow; each is asserted, so it is proven with the rest.
"""

from typing import NamedTuple
import re

from tangent_unit.models.flags import RTL_FLAG_BITS
from tangent_unit.rtl._dataflow import plan
from tangent_unit.rtl.tangent_unit import carriers, output_layout
from ._formal_tag import tag_cone, tag_functions

__all__ = ["Probe", "wrapper", "verilog_names"]


class Probe(NamedTuple):
    """Wrapper wire ``wire`` (``width`` bits) driven by the flattened unit's ``target``."""

    wire: str
    target: str
    width: int


def verilog_names(text):
    """The unit's signals declared in the exported Verilog: name under ``unit.`` -> width."""
    found = {}
    for width, name in re.findall(r"^\s*(?:wire|reg)\s+(?:signed\s+)?(?:\[(\d+):0\]\s+)?"
                                  r"\\unit\.(\S+) ", text, flags=re.M):
        found[name] = int(width or 0) + 1
    return found


def _declared(names, name):
    """The width of ``unit.name`` in the Verilog, or a ValueError that says it is gone."""
    try:
        return names[name]
    except KeyError:
        raise ValueError(f"the exported Verilog has no unit.{name}: the formal probes follow "
                         f"the builder's names (sim/_formal_wrapper.py)") from None


def _popcount(bits, first, last):
    """A Verilog expression: how many of ``bits[first..last]`` are set."""
    terms = [f"{bits}[{k}]" for k in range(first, last + 1)]
    return f"({' + '.join(terms)})" if terms else "0"


def _expected(scale, offset, width):
    """The Verilog value of ``scale * tag + offset`` in ``width`` signed bits."""
    if scale == 0:
        return f"{'-' if offset < 0 else ''}{width + 1}'sd{abs(offset)}"
    shift = abs(scale).bit_length() - 1
    if abs(scale) != 1 << shift or offset:
        raise ValueError(f"tag function {scale} * tag + {offset} is not a shift")
    sign = "-" if scale < 0 else ""
    return f"{sign}(tag <<< {shift})"


def _tag_lemmas(config, stages, names, closed):
    """Probes and assertions that pin each signal on the tracked vector's path to the tag."""
    functions, cone = tag_functions(config), tag_cone(config)
    probes, lines = [], []
    for k, c in enumerate(carriers(config)):
        f = functions.get(c.value)
        if c.value not in cone or f is None or c.cycle < 1 or c.cycle > stages:
            continue
        if c.signal not in names:
            continue            # a wire the lint-clean export purged (an alias of another)
        if names[c.signal] != c.width:
            raise ValueError(f"unit.{c.signal} is {names[c.signal]} bits in the Verilog, "
                             f"{c.width} in the builder")
        wire = f"tp_{k}"
        probes.append(Probe(wire, f"dut.unit.{c.signal}", c.width))
        value = f"$signed({wire})" if c.signed else f"$signed({{1'b0, {wire}}})"
        lines.append(f"    if (tracking && pos == {c.cycle}) "
                     f"assert({value} == {_expected(*f, c.width + 1)});")
    if not closed:
        lines.append(f"    if (tracking && pos == {stages}) assert(out_z == tag);")
    memory_probes, memory_lines = _memory_lemmas(config, stages, names, functions, cone)
    return probes + memory_probes, lines + memory_lines


def _memory_lemmas(config, stages, names, functions, cone):
    """The tracked vector's words in the delay memories (``Config.delays = "memory"``,
    :mod:`rtl._delays`): from the cycle after its write until its read register has it, the
    word at the delay counter less the cycles since the write holds each of its values of the
    cone as a function of the tag. (sim.formal maps these memories to registers.)"""
    timing = plan(config)
    memories = timing.memories
    if not memories:
        return [], []
    probes = [Probe("p_delay_count", "dut.unit.delay_count", _declared(names, "delay_count"))]
    lines = []
    for d in memories:
        name = f"delay{d.delay}"
        if _declared(names, name) != d.width:
            raise ValueError(f"unit.{name} is {names[name]} bits in the Verilog, {d.width} in "
                             f"the plan")
        bits = (d.depth - 1).bit_length()
        words = [Probe(f"p_{name}_{k}", f"dut.unit.{name}[{k}]", d.width)
                 for k in range(d.depth)]
        used = set()
        for s in d.segments:
            f = functions.get(s.value)
            if s.value not in cone or f is None:
                continue
            signed = timing.graph.values[s.value].signed
            written = s.start + s.pad
            for cycle in range(max(written + 1, 1), min(s.end, stages + 1)):
                for k, word in enumerate(words):
                    address = (k + cycle - written) % d.depth
                    bits_of = f"{word.wire}[{s.offset + s.width - 1}:{s.offset}]"
                    value = f"$signed({bits_of})" if signed else f"$signed({{1'b0, {bits_of}}})"
                    lines.append(f"    if (tracking && pos == {cycle} && p_delay_count"
                                 f"[{bits - 1}:0] == {bits}'d{address}) "
                                 f"assert({value} == {_expected(*f, s.width + 1)});")
                    used.add(k)
        probes += [w for k, w in enumerate(words) if k in used]
    return probes, lines


def wrapper(config, reference, verilog, props):
    """The wrapper's text and its probes for ``config``.

    Parameters
    ----------
    reference : sim.checks.StreamReference
    verilog : str, the exported ``tangent_unit.v`` (its declared names bound the probes)
    props : the task's properties: only their probes are made (a probe keeps what it reads
        in the problem: the timing task's has no datapath in it)

    Returns
    -------
    text : str
    probes : list of Probe
    """
    fmt, out = config.in_format, config.out_format
    stages, closed = reference.stages, reference.closed
    names = verilog_names(verilog)
    depth = reference.depth or 0
    blocked = " || ".join(f"sv[{d}]" for d in sorted(reference.forbidden)) or "1'b0"
    probes = [Probe(f"pv_{k}", f"dut.unit.valid_{k}", 1)
              for k in range(1, stages + (1 if closed else 0))]
    unit_valid = "{" + ", ".join(([] if closed else ["out_valid"])
                                 + [f"pv_{k}" for k in range(stages - (0 if closed else 1),
                                                             0, -1)]) + "}"
    data = "hold" in props or "scoreboard" in props      # the datapath is in the problem
    tracked = "scoreboard" in props
    words = []
    if closed:
        probes += [Probe("p_in_flight", "dut.unit.in_flight", _declared(names, "in_flight")),
                   Probe("p_level", "dut.unit.output_buffer.level",
                         _declared(names, "output_buffer.level"))]
    if closed and data:
        probes += [Probe("p_produce", "dut.unit.output_buffer.produce",
                         _declared(names, "output_buffer.produce")),
                   Probe("p_consume", "dut.unit.output_buffer.consume",
                         _declared(names, "output_buffer.consume"))]
    if closed and tracked:
        width = sum(f.shape.width for _, f in output_layout(config))
        words = [Probe(f"p_word_{k}", f"dut.unit.output_buffer.storage[{k}]", width)
                 for k in range(depth)]
    tag_probes, tag_lines = _tag_lemmas(config, stages, names, closed) if tracked else ([], [])
    z = output_layout(config)["z"]
    lines = [
        "// Generated by sim/formal.py: stream properties around the exported tangent_unit.",
        "module formal_top(input clk, input rst, input in_valid, input out_ready,",
        f"                  input signed [{fmt.width - 1}:0] in_ax, in_ay, in_az);",
        f"  localparam L = {stages};",
        "  wire in_ready, out_valid;",
        f"  wire signed [{out.width - 1}:0] out_x, out_y, out_z;",
        f"  wire [{RTL_FLAG_BITS - 1}:0] out_flags;",
        "`ifdef FREE_NORMAL",
        f"  (* anyseq *) reg signed [{fmt.width - 1}:0] in_nx, in_ny, in_nz;",
        "`else",
        f"  wire signed [{fmt.width - 1}:0] in_nx = 0, in_ny = 0, "
        f"in_nz = {1 << fmt.frac_bits};",
        "`endif",
        "  tangent_unit dut(.clk(clk), .rst(rst), .in_valid(in_valid), .in_ready(in_ready),",
        "    .in_ax(in_ax), .in_ay(in_ay), .in_az(in_az), .in_nx(in_nx), .in_ny(in_ny),",
        "    .in_nz(in_nz), .out_valid(out_valid), .out_ready(out_ready), .out_x(out_x),",
        "    .out_y(out_y), .out_z(out_z), .out_flags(out_flags));",
        "",
        "  reg init = 1;",
        "  always @(posedge clk) init <= 0;",
        "  always @(*) if (init) assume(rst);",
        "  wire in_xfer = in_valid && in_ready;",
        "  wire out_xfer = out_valid && out_ready;",
        "",
        "  // Probes: driven from the unit's registers by `connect` after flattening.",
    ]
    for p in probes + words + tag_probes:
        lines.append(f"  (* keep *) wire [{p.width - 1}:0] {p.wire};")
    lines += ["", f"  wire [L:1] unit_valid = {unit_valid};", ""]
    if closed:
        lines += [
            "  // The timing-closed reference: a pipeline that never stalls, the results in",
            "  // the output buffer, the vectors in the unit (sim.timing.closed_timing_errors).",
            f"  localparam DEPTH = {depth};",
            "  reg [L:1] sv = 0;",
            "  reg [7:0] stored = 0, inside = 0;",
            "  wire adv = 1;",
            f"  wire blocked = {blocked};",
            "  wire s_ready = inside < DEPTH && !blocked && !rst;",
            "  wire s_valid = stored != 0;",
            "  always @(posedge clk)",
            "    if (rst) begin sv <= 0; stored <= 0; inside <= 0; end",
            "    else begin",
            "      sv <= {sv[L-1:1], in_xfer};",
            "      stored <= stored + sv[L] - out_xfer;",
            "      inside <= inside + in_xfer - out_xfer;",
            "    end",
        ]
    else:
        lines += [
            "  // The lockstep reference (sim.timing.timing_errors): stage k holds a vector k",
            "  // advances after it entered.",
            "  reg [L:1] sv = 0;",
            "  wire adv = !sv[L] || out_ready;",
            f"  wire blocked = {blocked};",
            "  wire s_ready = adv && !blocked && !rst;",
            "  wire s_valid = sv[L];",
            "  always @(posedge clk)",
            "    if (rst) sv <= 0;",
            "    else if (adv) sv <= {sv[L-1:1], in_xfer};",
        ]
    in_unit = _popcount("sv", 1, stages)
    lines += [
        "",
        "  // No input transfer since the last reset.",
        "  reg fresh = 1;",
        "  always @(posedge clk)",
        "    if (rst) fresh <= 1;",
        "    else if (in_xfer) fresh <= 0;",
        "",
        "`ifdef HOLD",
        "  // The output of the last cycle, where it was stalled.",
        "  reg stalled = 0;",
        f"  reg [{out.width - 1}:0] held_x, held_y, held_z;",
        f"  reg [{RTL_FLAG_BITS - 1}:0] held_flags;",
        "  always @(posedge clk) begin",
        "    stalled <= out_valid && !out_ready && !rst;",
        "    held_x <= out_x; held_y <= out_y; held_z <= out_z; held_flags <= out_flags;",
        "  end",
        "`endif",
        "",
        "`ifdef SCOREBOARD",
        "  // One vector, picked freely at its input transfer, and its tag az: the output",
        "  // transfer after the `ahead` ones due before it must carry the tag.",
        "  (* anyseq *) reg pick;",
        "  reg tracking = 0;",
        "  reg [7:0] inflight = 0, ahead = 0;",
        f"  reg signed [{fmt.width - 1}:0] tag = 0;",
        "  wire start = in_xfer && pick && !tracking;",
        "  wire last = tracking && out_xfer && ahead == 0;",
        "  always @(posedge clk)",
        "    if (rst) begin inflight <= 0; tracking <= 0; end",
        "    else begin",
        "      inflight <= inflight + in_xfer - out_xfer;",
        "      if (start) begin tracking <= 1; tag <= in_az; ahead <= inflight - out_xfer; end",
        "      else if (last) tracking <= 0;",
        "      else if (tracking && out_xfer) ahead <= ahead - 1;",
        "    end",
        "`ifdef LEMMAS",
        "  // Where the tracked vector is in the reference: stage pos of the pipeline"
        + (", or the output buffer (pos = L + 1) at slot `slot`." if closed else "."),
        "  reg [7:0] pos = 0;",
        "  always @(posedge clk)",
        "    if (start) pos <= 1;",
        (f"    else if (pos <= L) pos <= pos + 1;" if closed else
         "    else if (adv && pos < L) pos <= pos + 1;"),
    ]
    if closed and tracked:
        word_cases = " ".join(f"{k}: word = p_word_{k};" for k in range(depth))
        lines += [
            "  reg [7:0] slot = 0;",
            "  always @(posedge clk) if (tracking && pos == L) slot <= p_produce;",
            f"  reg [{words[0].width - 1}:0] word;",
            f"  always @(*) case (slot) {word_cases} default: word = 0; endcase",
            "  wire [8:0] tracked_slot = p_consume + ahead >= DEPTH ? p_consume + ahead - DEPTH"
            " : p_consume + ahead;",
        ]
    lines += [
        "  reg [7:0] behind;     // vectors in the reference pipeline ahead of pos",
        "  integer i;",
        "  always @(*) begin",
        "    behind = 0;",
        "    for (i = 1; i <= L; i = i + 1) if (i > pos && sv[i]) behind = behind + 1;",
        "  end",
        "`endif",
        "`endif",
        "",
        "  always @(*) if (!init) begin",
        "`ifdef TIMING",
        "    assert(in_ready == s_ready);",
        "    assert(out_valid == s_valid);",
        "`endif",
        "`ifdef II",
        "    assert(!(in_xfer && blocked));",
        "`endif",
        "`ifdef HOLD",
        "    if (stalled && !rst) begin",
        "      assert(out_valid);",
        "      assert(out_x == held_x); assert(out_y == held_y);",
        "      assert(out_z == held_z); assert(out_flags == held_flags);",
        "    end",
        "`endif",
        "`ifdef RESET",
        "    if (rst) assert(!in_ready);",
        "    if (fresh && !rst) assert(!out_valid);",
        "    if (fresh) assert(sv == 0);" if not closed else
        "    if (fresh) assert(sv == 0 && stored == 0 && inside == 0);",
        "`endif",
        "`ifdef SCOREBOARD",
        "    if (!rst && out_xfer) assert(inflight != 0);",
        "    if (!rst && last) assert(out_z == tag);",
        "`endif",
        "`ifdef LEMMAS",
        "    // The unit's state is the reference's.",
        "    assert(unit_valid == sv);",
    ]
    for d in sorted(reference.forbidden):
        for k in range(1, stages - d + 1):
            lines.append(f"    assert(!(sv[{k}] && sv[{k + d}]));")
    if closed:
        lines += [
            "    assert(p_in_flight == inside);",
            "    assert(p_level == stored);",
            f"    assert(inside == stored + {in_unit});",
            "    assert(inside <= DEPTH);       // the credit: the buffer never overflows",
        ]
    if closed and data:
        lines += [
            "    assert(p_produce < DEPTH && p_consume < DEPTH);",
            "    assert((p_produce >= p_consume ? p_produce - p_consume"
            " : p_produce + DEPTH - p_consume) == (stored == DEPTH ? 0 : stored));",
        ]
    lines += ["`ifdef SCOREBOARD"]
    if closed and tracked:
        lines += [
            f"    assert(inflight == inside);",
            "    if (tracking) begin",
            "      assert(pos >= 1 && pos <= L + 1);",
            "      if (pos <= L) assert(sv[pos] && ahead == stored + behind);",
            "      else begin",
            "        assert(ahead < stored && slot == tracked_slot);",
            f"        assert(word[{z.offset + z.shape.width - 1}:{z.offset}] == tag);",
            "      end",
            "    end",
        ]
    elif tracked:
        lines += [
            f"    assert(inflight == {in_unit});",
            "    if (tracking) assert(pos >= 1 && pos <= L && sv[pos] && ahead == behind);",
        ]
    lines += tag_lines + ["`endif", "`endif", "  end", "endmodule", ""]
    return "\n".join(lines), probes + words + tag_probes
