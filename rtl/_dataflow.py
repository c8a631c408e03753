"""The timing of a datapath graph under a schedule (pure Python).

The graph (:func:`models.datapaths.datapath`) says what is computed; the schedule
(:mod:`rtl.schedule`) puts each product on a multiplier in a cycle. :func:`plan` gives every
value the cycle it exists in and the registers that carry it to its last use; the RTL
builder and the schedule docs both read it.

Placement: a product runs in its slot's cycle and is read from its multiplier's output
register one cycle later; the ROM is read synchronously (R exists one cycle after its
address); the combinational nodes of one *step* (``Node.step``: a sum with its rounding and
saturation, the ROM address, the output stage) run together, in the first cycle in which
every value the step reads from outside exists. The outputs leave from registers, one cycle
after the output step.

Timing-closed (``Config.timing = "closed"``): every step's results are registered (they
exist one cycle after the step runs), and a sum ends its stage (its rounding and saturation
run in the next cycle), as do a normalization and a variable shift, a rounding to nearest
(its saturation runs in the next cycle), a saturation that a rounding to nearest follows,
and the pole policy's output multiplexer (the
outputs' saturation and the flags run in the next cycle); a segmented ROM index and a
normalization take two cycles (:attr:`Plan.split`: the leading-one search and the
leading-zero count registered halfway), as does a sum of more than two terms (its first
two registered halfway); every multiplier
registers its operands and its product (a product exists two cycles after its slot), and
the schedule's products keep their multipliers and order but move to the first cycle their
operands exist whose phase modulo the initiation interval is free on their multiplier (a
modulo list schedule), so the initiation interval stays. A multiplier with an operand
wider than :data:`DSP_WIDTH` (:attr:`Plan.wide`: an unsigned R of the DSP's width, one bit
wider for its sign, or an 18-bit operand) takes a cycle more: its DSP block multiplies the
operands without their low bits, the fabric by those bits (reading the operands before
their registers, and so a ROM read only from a register), and their sum is registered in
the next cycle. The step registers of the output step are the output registers.

Run-time skip (``Config.skip``): the value ``skip`` of the datapath decides a vector's short
path. A product is *cancelled* on the short path when nothing but the values that
``skip`` clears depends on it and its slot comes after the cycle in which ``skip`` is made
(so that the slot's multiplexer reads ``skip`` from a register). A distance at which a new
vector would collide with a vector in flight only on that vector's cancelled slots is
*soft*: the new vector may enter there when the one in flight is on its short path (its
``skip`` register says so). Every other forbidden distance is *hard*. A schedule where a
skipped vector lets the next one in no sooner than the initiation interval gains nothing,
and is refused.
"""

from dataclasses import dataclass, field

from tangent_unit.models.datapaths import SKIP_VALUE, datapath
from tangent_unit.models.families.formula9.key import key_of
from tangent_unit.models.flags import has_skip
from tangent_unit.models.graph import COMBINATIONAL
from tangent_unit.models.schedules import operand_shape
from ._delays import BLOCK_RAMS, delay_memories, rom_blocks
from .schedule import schedule_for

__all__ = ["Register", "SkipPlan", "Plan", "plan", "DSP_WIDTH", "operand_split"]

#: The widest signed operand of the DSP blocks the timing-closed form is made for: iCE40's
#: SB_MAC16 (16 x 16; Yosys would split a wider product into a block and logic, and the
#: block's registers could not hold it). ECP5's MULT18X18D takes 18: one Verilog serves
#: both, at a few LUTs and a cycle more on ECP5 where an operand has 17 or 18 bits.
DSP_WIDTH = 16


@dataclass(frozen=True)
class Register:
    """Registers that carry ``value`` through cycles ``first..last``.

    ``shared``: one register loaded when the vector enters ``first`` (no two vectors are ever in
    those cycles at once); otherwise a chain of ``last - first + 1`` pipeline registers.
    """

    value: str
    first: int
    last: int
    shared: bool

    @property
    def count(self):
        return 1 if self.shared else self.last - self.first + 1


@dataclass(frozen=True)
class SkipPlan:
    """The timing of run-time skip (see the module's docstring).

    Attributes
    ----------
    value : str, the graph value that is 1 on the short path
    decided : int, the cycle the value is made in (from the next one it is in a register)
    cancelled : frozenset of str, the products the short path does not run
    hard, soft : frozenset of int, the forbidden distances: always, and unless the vector in
        flight at that distance is on its short path
    min_distance : int, the nearest a vector may follow one on its short path
    """

    value: str
    decided: int
    cancelled: frozenset
    hard: frozenset
    soft: frozenset
    min_distance: int


@dataclass(frozen=True)
class Plan:
    """The timing of every value under a schedule.

    Attributes
    ----------
    graph : models.graph.Graph
    schedule : Schedule
    nodes : tuple of Node, the graph's operations (inputs and output excluded)
    cycle : dict, node name -> the cycle it runs in
    ready : dict, value -> the first cycle it exists in (a product: one after its slot)
    last_use : dict, value -> the last cycle that reads it
    registers : tuple of Register
    latency : int, cycles from the input transfer to the output being valid (the pipeline's;
        a timing-closed unit's output buffer adds one)
    rom_hold : bool, the ROM read port itself holds R until its last use (it reads only
        when a vector enters; no two vectors are ever in those cycles at once)
    closed : bool, the timing-closed form (``Config.timing == "closed"``)
    skip : SkipPlan, or None for a unit without run-time skip
    split : frozenset of str, the timing-closed combinational nodes that take two cycles (their
        results exist two cycles after the step runs; a register inside holds their halfway
        values)
    wide : dict, multiplier -> the low bits of its left and right operands, ``(left, right)``,
        that a timing-closed unit multiplies beside its DSP block (its products exist three
        cycles after their slots)
    memories : tuple of rtl._delays.DelayMemory, the delay lines in memory
        (``Config.delays = "memory"``): a chain's cycles that a memory carries have no
        register of their own
    """

    graph: object
    schedule: object
    nodes: tuple
    cycle: dict
    ready: dict
    last_use: dict
    registers: tuple
    latency: int
    rom_hold: bool
    closed: bool = False
    skip: object = None
    split: frozenset = frozenset()
    wide: dict = field(default_factory=dict)
    memories: tuple = ()

    @property
    def ii(self):
        return self.schedule.ii

    @property
    def min_distance(self):
        """The nearest two vectors ever enter, in cycles: the initiation interval, or less
        after a vector on the short path of run-time skip."""
        return self.skip.min_distance if self.skip else self.ii

    def register_count(self):
        """Data registers besides the multipliers' output registers and the ROM port."""
        return sum(r.count for r in self.registers) - len(self.memory_cycles())

    def memory_cycles(self):
        """The (value, cycle) pairs that a memory carries (:attr:`memories`): no register of
        the value's chain holds it in that cycle."""
        return {(s.value, k) for d in self.memories for s in d.segments
                for k in range(s.start + s.pad + 1, s.end)}

    def steps(self):
        """The combinational steps: (step name, cycle), in graph order."""
        seen = {}
        for node in self.nodes:
            if node.op in COMBINATIONAL and node.step not in seen:
                seen[node.step] = self.cycle[node.name]
        return list(seen.items())


def plan(config):
    """Time the datapath graph of ``config`` under its schedule.

    Raises
    ------
    ValueError
        The schedule cannot run the graph (a product it does not place, or more multipliers
        than ``config.multipliers``), or runs a product before its operands exist.
    """
    graph = datapath(config)
    schedule = schedule_for(config, graph)
    closed = config.timing == "closed"
    step_delay, mul_delay = (1, 2) if closed else (0, 1)
    ii = schedule.ii
    busy = {}               # multiplier -> phases taken (the timing-closed modulo schedule)
    slots = []
    nodes = tuple(n for n in graph.nodes if n.op not in ("input", "output"))
    split = frozenset(n.name for n in nodes if closed and _two_cycles(n))
    wide = _wide_multipliers(graph, schedule) if closed else {}
    out_step = graph.maker(graph.output.params["flags"]).step
    ready = {n.outputs[0]: 0 for n in graph.inputs}
    cycle = {}
    k = 0
    while k < len(nodes):
        node = nodes[k]
        if node.op in COMBINATIONAL:
            # The step's nodes run together: in the first cycle all its outside inputs exist.
            run = [node]
            while k + len(run) < len(nodes) and nodes[k + len(run)].op in COMBINATIONAL \
                    and nodes[k + len(run)].step == node.step \
                    and not (closed and _new_stage(run, nodes[k + len(run)], out_step)):
                run.append(nodes[k + len(run)])
            made = {v for n in run for v in n.outputs}
            start = max((ready[v] for n in run for v in n.inputs if v not in made), default=0)
            for n in run:
                cycle[n.name] = start
                for value in n.outputs:
                    # Inside its step a value is combinational; outside, a timing-closed
                    # step's results come from its registers.
                    ready[value] = start + step_delay + (n.name in split)
            k += len(run)
            continue
        start = max(ready[name] for name in node.inputs)
        if node.op == "mul":
            slot = schedule.slot(node.name)
            if closed and slot.multiplier in wide:
                # The fabric's share of a split product reads its operands before their
                # registers: a ROM read goes through a register first (the block RAM's
                # output and a multiplexer in one cycle were the slowest path).
                start = max(ready[name] + (graph.maker(name).op == "rom")
                            for name in node.inputs)
            if closed:
                taken = busy.setdefault(slot.multiplier, set())
                while start % ii in taken:
                    start += 1
                taken.add(start % ii)
                slots.append(type(slot)(slot.product, slot.multiplier, start))
            elif slot.cycle < start:
                missing = max(node.inputs, key=ready.get)
                raise ValueError(f"schedule {schedule.name!r} starts {node.name} in cycle "
                                 f"{slot.cycle}, but {missing} exists only from cycle {start}")
            else:
                start = slot.cycle
        cycle[node.name] = start
        delay = mul_delay + (slot.multiplier in wide) if node.op == "mul" else 1
        for name in node.outputs:
            ready[name] = start + delay
        k += 1
    if closed:
        schedule = type(schedule)(schedule.name, tuple(slots),
                                  schedule.summary + ", timing-closed", schedule.products)
    out = graph.output
    # The outputs leave from registers: the output step's own, where it is registered.
    latency = max(ready[v] for v in out.inputs) + (not closed)
    uses = {}
    for node in nodes:
        for name in node.inputs:
            uses[name] = max(uses.get(name, 0), cycle[node.name])
    for name in out.inputs:
        uses[name] = latency
    forbidden = schedule.forbidden
    skip = _skip_plan(config, graph, schedule, cycle, uses) if has_skip(config) else None
    always = skip.hard if skip else forbidden

    def alone(first, last):         # no two vectors are ever in cycles first..last at once
        return all(d in always for d in range(1, last - first + 1))

    roms = [n.outputs[0] for n in nodes if n.op == "rom"]
    rom_hold = bool(roms) and all(uses[r] > ready[r] and alone(ready[r], uses[r]) for r in roms)
    registers = []
    for name, last in uses.items():
        first = ready[name] + 1
        if last >= first and not (name in roms and rom_hold):
            registers.append(Register(name, first, last, last > first and alone(first, last)))
    memories = ()
    if closed and config.delays == "memory":
        memories = _memories(graph, nodes, cycle, latency, registers, skip)
    return Plan(graph, schedule, nodes, cycle, ready, uses, tuple(registers), latency, rom_hold,
                closed, skip, split, wide, memories)


def _memories(graph, nodes, cycle, latency, registers, skip):
    """:attr:`Plan.memories`: the segments of the register chains (a value between two
    cycles that read it) that :func:`rtl._delays.delay_memories` puts in memory. The value
    of run-time skip stays in registers (the soft distances' checks read it in any cycle)."""
    reads = {}
    for node in nodes:
        for name in node.inputs:
            reads.setdefault(name, set()).add(cycle[node.name])
    for name in graph.output.inputs:
        reads.setdefault(name, set()).add(latency)
    segments = []
    for r in registers:
        if r.shared or (skip is not None and r.value == skip.value):
            continue
        start = r.first - 1
        for end in sorted(c for c in reads[r.value] if r.first <= c <= r.last):
            segments.append((r.value, start, end))
            start = end
    widths = {name: graph.values[name].width for name, _, _ in segments}
    roms = sum(rom_blocks(len(node.params["table"]), graph.values[node.outputs[0]].width)
               for node in nodes if node.op == "rom")
    return delay_memories(segments, widths, columns=max(BLOCK_RAMS - roms, 0))


def operand_split(is_signed, width, signed_product):
    """How a timing-closed unit splits a multiplier operand of ``width`` bits between its DSP
    block and the fabric: ``(low, fix)``. The block takes the top :data:`DSP_WIDTH` bits (as
    signed where the product is, or where ``fix``), the fabric the ``low`` bits below them
    and, where ``fix``, the top bit's weight that reading it as signed lost: an unsigned
    operand of a signed product counts a sign bit more (Amaranth's product, and Yosys's
    ``$mul``, has one signedness). ``low + fix`` bits go to the fabric."""
    low = max(0, width - DSP_WIDTH)
    return low, bool(signed_product and not is_signed and width >= DSP_WIDTH)


def _wide_multipliers(graph, schedule):
    """:attr:`Plan.wide` of a timing-closed unit: each multiplier with an operand wider than
    :data:`DSP_WIDTH`, and by how many bits (:func:`operand_split`), ``(left, right)``."""
    wide = {}
    for k in range(1, schedule.multipliers + 1):
        sides = [operand_shape((graph.values[graph.products[s.product][i]].signed,
                                graph.values[graph.products[s.product][i]].width)
                               for s in schedule.on(k)) for i in (0, 1)]
        signed = any(is_signed for is_signed, _ in sides)
        bits = tuple(sum(operand_split(is_signed, width, signed)) for is_signed, width in sides)
        if any(bits):
            wide[k] = bits
    return wide


def _new_stage(run, node, out_step):
    """Timing-closed: ``node``, the next of the step whose nodes ``run`` holds so far, starts a
    stage of its own: after a sum (its rounding and saturation run in the next cycle), after
    a normalization or a variable shift (the renormalizing datapath's barrel shifters), at
    the saturation of a value rounded to nearest (the rounding's adder in one cycle, the
    saturation's comparators in the next), at the rounding to nearest of a saturated value
    (the comparators in one cycle, the adder in the next), and, in ``out_step`` (the step
    that makes the flags), at the saturation of a value that a select of ``run`` made (the
    pole policy's multiplexer: the outputs' rounding and the multiplexer in one cycle, their
    saturation and the flags in the next)."""
    last = run[-1]
    return (last.op in ("add", "scale", "normalize")
            or (node.op == "saturate" and last.op == "shift"
                and last.params["rounding"] == "nearest")
            or (node.op == "shift" and node.params["rounding"] == "nearest"
                and last.op == "saturate")
            or (node.step == out_step and node.op == "saturate" and any(
                n.op == "select" and node.inputs[0] in n.outputs for n in run)))


def _two_cycles(node):
    """Timing-closed: ``node`` takes two cycles (:attr:`Plan.split`). A segmented ROM index
    does: the magnitude, the pole and the leading-one search in the first, the shift and the
    address multiplexer in the second (in one they were the slowest path of the unit). So
    does a normalization: its leading-zero count in the first, its shift by that count in
    the second (in one they were floor's slowest path); and a sum of more than two terms:
    the first two in the first cycle, the rest in the second (one carry chain a cycle)."""
    if node.op == "normalize" or (node.op == "add" and len(node.inputs) > 2):
        return True
    return (node.op == "rom_index" and node.params["key"] != "window"
            and key_of(node.params["config"]).two_cycle_index(node.params["config"]))


def _skip_plan(config, graph, schedule, cycle, uses):
    """The :class:`SkipPlan` of ``schedule`` (``uses`` gains the cycles that read the skip
    register: the cancelled slots' multiplexers and the soft distances' checks).

    Raises
    ------
    ValueError
        The short path lets no vector in sooner than the initiation interval.
    """
    decided = cycle[graph.maker(SKIP_VALUE).name]
    dead = set()
    for node in reversed(graph.nodes):
        for value in node.outputs:
            readers = graph.consumers(value)
            if readers and all((r.op == "clear" and r.inputs == (SKIP_VALUE, value))
                               or all(o in dead for o in r.outputs) and r.outputs
                               for r in readers):
                dead.add(value)
    slots = {s.product: s for s in schedule.slots}
    cancelled = frozenset(p for p, s in slots.items() if p in dead and s.cycle > decided)
    hard = set()
    for d in schedule.forbidden:
        if d <= decided:
            hard.add(d)     # the vector in flight has not decided yet
            continue
        for m in range(1, schedule.multipliers + 1):
            mine = schedule.on(m)
            if any(b.cycle - a.cycle == d and b.product not in cancelled
                   for a in mine for b in mine):
                hard.add(d)
    soft = frozenset(schedule.forbidden) - hard
    min_distance = next(d for d in range(1, schedule.ii + 1) if d not in hard)
    if min_distance >= schedule.ii:
        form = "timing-closed" if config.timing == "closed" else "as drawn"
        raise ValueError(f"`skip` {config.skip!r} gains nothing on schedule "
                         f"{config.schedule!r} {form}: a vector decides its short path in cycle "
                         f"{decided}, and the next may enter no sooner than the initiation "
                         f"interval {schedule.ii} after it")
    reads = [slots[p].cycle for p in cancelled] + list(soft)
    uses[SKIP_VALUE] = max([uses.get(SKIP_VALUE, 0), *reads])
    return SkipPlan(SKIP_VALUE, decided, cancelled, frozenset(hard), soft, min_distance)
