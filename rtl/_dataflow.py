"""The datapath as a dataflow graph, and its timing under a schedule (pure Python).

Every value of formula (9) is a node: the six inputs, the eight products (placed by the
schedule), the ROM read and the combinational steps between them (quantize, saturate, the ROM
address, the output stage). :func:`plan` gives each value the cycle it exists in and the
registers that carry it to its last use; the RTL builder and the schedule docs both read it.
"""

from dataclasses import dataclass

from .schedule import PRODUCTS, schedule_for

__all__ = ["INPUTS", "Node", "Register", "Plan", "nodes", "plan"]

INPUTS = ("ax", "ay", "az", "nx", "ny", "nz")


@dataclass(frozen=True)
class Node:
    """A combinational step (``kind`` "comb"), a product ("mul") or the ROM read ("rom")."""

    name: str
    kind: str
    inputs: tuple
    outputs: tuple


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


def nodes(config):
    """The dataflow graph of ``config``, in an order where every input comes first."""
    out_inputs = ("Xn*R", "Yn*R", "S", "pole", "sat_d", "sat_xn", "sat_yn")
    if config.pole_policy == "axis":
        out_inputs += ("ax", "az", "ny")
    return (
        Node("addr", "comb", ("ny",), ("addr", "pole")),
        Node("rom", "rom", ("addr",), ("R",)),
        *(Node(p, "mul", PRODUCTS[p], (p,)) for p in ("ax*nx", "ay*ny", "az*nz", "ax*nz",
                                                       "az*nx")),
        Node("S", "comb", ("ax*nx", "ay*ny", "az*nz"), ("S",)),
        Node("D", "comb", ("S",), ("D", "sat_d")),
        Node("Xn", "comb", ("ax*nz", "az*nx"), ("Xn", "sat_xn")),
        Node("ny*D", "mul", PRODUCTS["ny*D"], ("ny*D",)),
        Node("Yn", "comb", ("ay", "ny*D"), ("Yn", "sat_yn")),
        Node("Xn*R", "mul", PRODUCTS["Xn*R"], ("Xn*R",)),
        Node("Yn*R", "mul", PRODUCTS["Yn*R"], ("Yn*R",)),
        Node("out", "comb", out_inputs, ("x", "y", "z", "flags")),
    )


@dataclass(frozen=True)
class Plan:
    """The timing of every value under a schedule.

    Attributes
    ----------
    schedule : Schedule
    nodes : tuple of Node
    cycle : dict, node name -> the cycle it runs in
    ready : dict, value -> the first cycle it exists in (a product: one after its slot)
    last_use : dict, value -> the last cycle that reads it
    registers : tuple of Register
    latency : int, cycles from the input transfer to the output being valid
    rom_hold : bool, the ROM read port itself holds R until its last use (it reads only
        when a vector enters; no two vectors are ever in those cycles at once)
    """

    schedule: object
    nodes: tuple
    cycle: dict
    ready: dict
    last_use: dict
    registers: tuple
    latency: int
    rom_hold: bool

    @property
    def ii(self):
        return self.schedule.ii

    def register_count(self):
        """Data registers besides the multipliers' output registers and the ROM port."""
        return sum(r.count for r in self.registers)


def plan(config):
    """Time the dataflow graph of ``config`` under its schedule.

    Raises
    ------
    ValueError
        The schedule needs more multipliers than ``config.multipliers``, or runs a product
        before its operands exist.
    """
    schedule = schedule_for(config)
    graph = nodes(config)
    ready = {name: 0 for name in INPUTS}
    cycle = {}
    for node in graph:
        start = max(ready[name] for name in node.inputs)
        if node.kind == "mul":
            slot = schedule.slot(node.name)
            if slot.cycle < start:
                missing = max(node.inputs, key=ready.get)
                raise ValueError(f"schedule {schedule.name!r} starts {node.name} in cycle "
                                 f"{slot.cycle}, but {missing} exists only from cycle {start}")
            start = slot.cycle
        cycle[node.name] = start
        for name in node.outputs:
            ready[name] = start + (node.kind != "comb")
    latency = ready["x"] + 1        # the outputs leave from registers
    uses = {}
    for node in graph:
        for name in node.inputs:
            uses[name] = max(uses.get(name, 0), cycle[node.name])
    for name in ("x", "y", "z", "flags"):
        uses[name] = latency
    registers = []
    forbidden = schedule.forbidden

    def alone(first, last):         # no two vectors are ever in cycles first..last at once
        return all(d in forbidden for d in range(1, last - first + 1))

    rom_hold = uses["R"] > ready["R"] and alone(ready["R"], uses["R"])
    for name, last in uses.items():
        first = ready[name] + 1
        if last >= first and not (name == "R" and rom_hold):
            registers.append(Register(name, first, last, last > first and alone(first, last)))
    return Plan(schedule, graph, cycle, ready, uses, tuple(registers), latency, rom_hold)
