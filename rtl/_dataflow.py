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
run in the next cycle), every multiplier registers its operands and its
product (a product exists two cycles after its slot), and the schedule's products keep
their multipliers and order but move to the first cycle their operands exist whose phase
modulo the initiation interval is free on their multiplier (a modulo list schedule), so the
initiation interval stays. The step registers of the output step are the output registers.
"""

from dataclasses import dataclass

from models.datapaths import datapath
from models.graph import COMBINATIONAL
from .schedule import schedule_for

__all__ = ["Register", "Plan", "plan"]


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

    @property
    def ii(self):
        return self.schedule.ii

    def register_count(self):
        """Data registers besides the multipliers' output registers and the ROM port."""
        return sum(r.count for r in self.registers)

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
                    and not (closed and run[-1].op == "add"):
                run.append(nodes[k + len(run)])
            made = {v for n in run for v in n.outputs}
            start = max((ready[v] for n in run for v in n.inputs if v not in made), default=0)
            for n in run:
                cycle[n.name] = start
                for value in n.outputs:
                    # Inside its step a value is combinational; outside, a timing-closed
                    # step's results come from its registers.
                    ready[value] = start + step_delay
            k += len(run)
            continue
        start = max(ready[name] for name in node.inputs)
        if node.op == "mul":
            slot = schedule.slot(node.name)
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
        for name in node.outputs:
            ready[name] = start + (mul_delay if node.op == "mul" else 1)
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

    def alone(first, last):         # no two vectors are ever in cycles first..last at once
        return all(d in forbidden for d in range(1, last - first + 1))

    roms = [n.outputs[0] for n in nodes if n.op == "rom"]
    rom_hold = bool(roms) and all(uses[r] > ready[r] and alone(ready[r], uses[r]) for r in roms)
    registers = []
    for name, last in uses.items():
        first = ready[name] + 1
        if last >= first and not (name in roms and rom_hold):
            registers.append(Register(name, first, last, last > first and alone(first, last)))
    return Plan(graph, schedule, nodes, cycle, ready, uses, tuple(registers), latency, rom_hold,
                closed)
