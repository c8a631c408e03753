"""Render ``docs/schedule.md`` from the schedule data and the timing plan.

``python -m docs.generators.schedule > docs/schedule.md`` regenerates it; a test checks that
the file matches :func:`render_schedule_doc`.
"""

import sys

from tangent_unit.models.config import preset
from tangent_unit.models.families import family_of
from tangent_unit.rtl._dataflow import plan

__all__ = ["render_schedule_doc", "DOC_PRESETS"]

#: The preset each schedule is documented with (the paper's arithmetic and formats, except
#: ii2-4, documented with ``accurate``, the preset that runs it), and ``floor``, whose
#: renormalizing datapath (``r_from = "rsqrt"``) is another graph under ``ii2``.
DOC_PRESETS = ("paper", "paper-ii2", "accurate", "paper-pipelined", "floor")


_REASONING = {
    "figure2": """\
The paper gives 5 multipliers, 4 registers for intermediate values and 2 multiplexers in front
of MUL5. Axyz = ax\\*nx + ay\\*ny + az\\*nz needs three products at once (MUL1..MUL3), and
ny\\*Axyz can only start once Axyz exists (MUL4, one cycle later). That leaves four products for
MUL5: ax\\*nz and az\\*nx (one after the other, the first held in a register until the second
is done), then Xn\\*R and Yn\\*R. MUL5 is busy four cycles per vector, so a new vector can
enter only every **4 cycles** (II = 4): MUL5 is the bottleneck and MUL1..MUL4 idle 3 cycles
in 4. The two multiplexers pick MUL5's operands: (ax, nz), (az, nx), (Xn, R), (Yn, R).
The four intermediate registers are exactly the four multi-bit values the plan below holds
besides the inputs: Axyz (S, until the output), ax\\*nz (until az\\*nx is done), Yn (until
MUL5 is free) and Xn\\*R (until Yn\\*R is done). The ROM's read port holds R, since it reads
only when a vector enters. The other registers hold the input operands that MUL5 still needs,
the one-bit flags and the registered outputs.""",
    "ii2": """\
Eight products on five multipliers need at least 8 / 5 -> **2 cycles** per vector: a
modulo-2 reservation table has 10 slots. The five products of the inputs all start in cycle 0
(one per multiplier, the even slots). In cycle 1 the odd slots take ny\\*D (MUL1) and Xn\\*R
(MUL4): Xn comes straight from MUL4 and MUL5's output registers. Yn\\*R needs Yn, which exists
only from cycle 2, an even cycle with no free multiplier, so it waits for the next odd slot,
cycle 3 on MUL5. Each shared multiplier's two products are an odd number of cycles apart, so
vectors that enter 2 cycles apart never collide (forbidden distances 1 and 3): II = 2 with the
same five multipliers, twice the throughput of Figure 2 at the same latency.""",
    "ii2-4": """\
Eight products on four multipliers fill a modulo-2 reservation table exactly: **2 cycles**
per vector with one multiplier fewer than `ii2`. The three products of Axyz start in cycle 0
(MUL1..MUL3, the even slots), and MUL1 and MUL2 take az\\*nx and ax\\*nz in cycle 1 (the
odd slots), so Xn exists from cycle 2; MUL3 takes ny\\*D in cycle 1, as soon as D exists.
Both products by R go to MUL4, Xn\\*R in cycle 2 as soon as Xn exists and Yn\\*R in cycle
3: the latency of `ii2`. Keeping the widest products (the numerators by R: 18 x 17 bits in
`accurate`) on one multiplier, ny\\*D on another and the 16 x 16 products of the inputs on
the other two costs as few DSP blocks as the formats allow: one a multiplier, four iCE40
SB_MAC16 (the bits of the 18-bit products beyond 16 go to logic) and four ECP5 MULT18X18D
(docs/fpga.md).""",
    "floor": """\
Fifteen products on eight multipliers need at least 15 / 8 -> **2 cycles** per vector. The
renormalizing datapath is not formula (9)'s graph, so its products are placed by the modulo
list scheduler of `models/schedules.py`: each product, in the graph's order, goes to the
first cycle in which its operands exist and a multiplier is free in that cycle's phase
(modulo 2), 15 of the 16 slots. The latency is set by the chain through the table: h and
its normalization give the address, the ROM gives C0 and the rise D, the interpolation D\\*f
gives c, and the products by c and by d follow it; every multiplier's products are an odd
number of cycles apart, so vectors 2 cycles apart never collide.""",
    "pipelined": """\
One multiplier per product, no multiplexers: a new vector every cycle (II = 1). The
critical path of the dependences sets the latency: the input products, then ny\\*D and Xn\\*R,
then Yn\\*R, then the output stage.""",
}


def _cycles(count):
    return f"{count} cycle" + ("s" if count != 1 else "")


_CLOSED = """\
The same products on the same multipliers, timing-closed (`timing = "closed"`): a register
after every combinational step and after every sum (and, where there are, after a rounding
to nearest, a normalization or a variable shift, after a segmented ROM index's leading-one
search and after the pole policy's output multiplexer), each multiplier with its operand
and product registers (a product is read two cycles after its slot, three where an operand
is wider than a DSP block takes), the products moved by a modulo list schedule to the first
cycle their operands exist whose phase is free on their multiplier, so the initiation
interval is kept. The pipeline never stalls: its results go into an output FIFO, and a
vector is let in only while fewer than the FIFO's depth are in the unit, so `out_ready`
reaches no logic but the FIFO's. The latency below is the pipeline's; the FIFO adds one
cycle."""


def _section(name, timing="drawn"):
    config = preset(name).replace(timing=timing)
    p = plan(config)
    s = p.schedule
    form = "" if timing == "drawn" else ", timing-closed"
    lines = [f"## `{s.name}` (preset `{name}`{form})", "",
             f"{s.summary[0].upper()}{s.summary[1:]}.", ""]
    forbidden = ", ".join(map(str, sorted(s.forbidden))) or "none"
    lines += [f"- initiation interval: **{_cycles(p.ii)}**",
              f"- latency: **{_cycles(p.latency)}** (input transfer in cycle 0, output valid in "
              f"cycle {p.latency})" if not p.closed else
              f"- latency: **{_cycles(p.latency + 1)}** (input transfer in cycle 0, results in "
              f"the output FIFO in cycle {p.latency}, out_valid in cycle {p.latency + 1})",
              f"- multipliers: {s.multipliers}; forbidden distances: {forbidden}",
              f"- data registers: {p.register_count()} (besides the {s.multipliers} "
              f"multiplier output registers and the ROM read port)"]
    if p.memories:
        words = ", ".join(f"{d.depth} x {d.width} (delay {d.delay})" for d in p.memories)
        lines.append(f"- delay memories (`delays = \"memory\"`, `rtl/_delays.py`): "
                     f"{len(p.memories)}, words x bits {words}; they carry "
                     f"{len(p.memory_cycles())} value-cycles that would be registers")
    lines.append("")
    lines += [_REASONING.get(name, _REASONING.get(s.name)) if timing == "drawn" else _CLOSED,
              ""]
    # What each combinational step computes: the datapath family's own formulas.
    steps = family_of(config).schedule_steps
    roms = [n.outputs[0] for n in p.graph.nodes if n.op == "rom"]
    # Per-vector table.
    mults = range(1, s.multipliers + 1)
    head = ["cycle", *(f"MUL{k}" for k in mults), "ROM", "combinational", "held into the next cycle"]
    lines += ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for cycle in range(p.latency + 1):
        row = [str(cycle)]
        for k in mults:
            row.append(" ".join(x.product.replace("*", "\\*") for x in s.on(k) if x.cycle == cycle))
        row.append(", ".join(f"read {r}" for r in roms if p.cycle[r] == cycle))
        row.append("; ".join(steps[step] for step, at in p.steps() if at == cycle))
        held = [f"MUL{x.multiplier}: {x.product}" for x in s.slots if x.cycle == cycle]
        held += [f"ROM port: {r}" for r in roms if p.cycle[r] == cycle
                 or (p.rom_hold and p.ready[r] <= cycle < p.last_use[r])]
        held += [f"{node}'s halfway values" for node in sorted(p.split)
                 if p.cycle[node] == cycle]
        held += [r.value for r in p.registers if r.first <= cycle + 1 <= r.last]
        if cycle == p.latency:
            row[-1] = "output valid: x, y, z, flags"
            held = []
        row.append(", ".join(held).replace("*", "\\*"))
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    # Multiplexers.
    shared = [k for k in mults if len(s.on(k)) > 1]
    if shared:
        lines += ["Operand multiplexers (each selects the product of the cycle that holds a "
                  "valid vector):", ""]
        lines += ["| multiplier | cycle | mux A | mux B |", "| --- | --- | --- | --- |"]
        for k in shared:
            for x in s.on(k):
                left, right = p.graph.maker(x.product).inputs
                lines.append(f"| MUL{k} | {x.cycle} | {left} | {right} |")
        lines.append("")
    # Modulo reservation table.
    if p.ii > 1:
        lines += [f"Reservation table modulo {p.ii} (steady state: the product each multiplier "
                  f"does in each phase, with the cycle of the vector it belongs to):", ""]
        lines += ["| multiplier | " + " | ".join(f"phase {t}" for t in range(p.ii)) + " |",
                  "| --- |" + " --- |" * p.ii]
        for k in mults:
            cells = ["idle"] * p.ii
            for x in s.on(k):
                cells[x.cycle % p.ii] = f"{x.product} (c{x.cycle})".replace("*", "\\*")
            lines.append(f"| MUL{k} | " + " | ".join(cells) + " |")
        lines.append("")
    # Registers.
    lines += ["| value | cycles held | registers |", "| --- | --- | --- |"]
    in_memory = p.memory_cycles()
    for r in p.registers:
        kind = "1 (loaded once per vector)" if r.shared else f"{r.count} (pipeline)"
        stored = sum((r.value, k) in in_memory for k in range(r.first, r.last + 1))
        if stored:
            kind = f"{r.count - stored} (pipeline), {stored} cycles in a delay memory"
        lines.append(f"| {r.value.replace('*', chr(92) + '*')} | {r.first}..{r.last} | {kind} |")
    lines.append("")
    return lines


def render_schedule_doc():
    """The markdown of ``docs/schedule.md``."""
    lines = [
        "# Schedules of the tangent unit",
        "",
        "Generated by `python -m docs.generators.schedule` from `models/schedules.py` (which "
        "product on which multiplier in which cycle) and the timing plan of `rtl/_dataflow.py`; "
        "`tests/rtl/test_schedule_doc.py` fails when this file and the code disagree.",
        "",
        "The first four schedules compute the same arithmetic (formula (9), "
        "`models/fixed_model.py` bit for bit); `floor`'s computes its renormalizing datapath "
        "(`models/families/rsqrt/datapath.py`, R = 1/sqrt(Nx^2 + Nz^2) from an interpolated table). Cycle 0 is the cycle of the input transfer. A product started in cycle c "
        "is in its multiplier's output register in cycle c + 1; additions, quantization, "
        "saturation and the ROM address are combinational in the first cycle their inputs "
        "exist; the ROM is read synchronously (R exists one cycle after its address). The "
        "pipeline moves in lockstep and stalls as a whole under back-pressure; a vector is "
        "accepted when no vector in flight sits at a forbidden distance (two products of one "
        "multiplier that many cycles apart).",
        "",
    ]
    for name in DOC_PRESETS:
        lines += _section(name)
    for name in DOC_PRESETS:
        lines += _section(name, "closed")
    return "\n".join(lines).rstrip() + "\n"


if __name__ == "__main__":
    sys.stdout.write(render_schedule_doc())
