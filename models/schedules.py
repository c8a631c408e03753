"""The schedules as data: which product runs on which multiplier in which cycle.

A schedule is a list of :class:`Slot` (pure data, here in ``models`` so that a
:class:`~models.config.Config` can refuse one it cannot run); one generic datapath builder
(:mod:`rtl.tangent_unit`) consumes it, so the schedules share every line of arithmetic. The
three named schedules of formula (9) are tables; for any other datapath graph (one with
other products), ``"pipelined"`` is made from the graph itself: one multiplier per product,
each in the first cycle its operands exist, and ``"ii2"`` too: a modulo list schedule of the
products on ``Config.multipliers`` multipliers at an initiation interval of 2
(:func:`modulo_schedule`).
Cycles count from the input transfer (cycle 0). A product started in cycle ``c`` is read from
its multiplier's output register in cycle ``c + 1``.

A multiplier that does several products has a multiplexer on each operand. Two vectors that
enter ``d`` cycles apart would need the same multiplier in the same cycle when ``d`` is the
distance between two of its slots; the *forbidden distances* are every distance up to the
farthest such that is not a multiple of the initiation interval. The initiation interval is the
busiest multiplier's product count; a schedule is refused unless a new vector every ``ii``
cycles never collides (no two slots of a multiplier in the same cycle modulo ``ii``).
"""

import itertools
from dataclasses import dataclass, field

from .datapaths import datapath
from .families.formula9.datapath import FORMULA9_PRODUCTS
from .graph import COMBINATIONAL

__all__ = ["PRODUCTS", "Slot", "Schedule", "SCHEDULE_TABLE", "schedule_for",
           "asap_schedule", "modulo_schedule", "fill_schedule", "operand_shape"]

#: The eight products of formula (9): name -> (left operand, right operand).
#: ``D`` is Axyz quantized, ``Xn``/``Yn`` the quantized numerators, ``R`` the ROM value.
PRODUCTS = FORMULA9_PRODUCTS


@dataclass(frozen=True)
class Slot:
    """One product on one multiplier (1-based ``multiplier``) in one cycle."""

    product: str
    multiplier: int
    cycle: int


@dataclass(frozen=True)
class Schedule:
    """A schedule of the eight products.

    Parameters
    ----------
    name : str, the value of ``Config.schedule``
    slots : tuple of Slot, one per product
    summary : str, one line for the docs
    products : tuple of str, the products it must place (formula (9)'s by default)
    """

    name: str
    slots: tuple
    summary: str
    products: tuple = field(default=tuple(PRODUCTS))

    def __post_init__(self):
        names = sorted(slot.product for slot in self.slots)
        if names != sorted(self.products):
            raise ValueError(f"schedule {self.name!r} must place each of "
                             f"{', '.join(self.products)} exactly once, not {', '.join(names)}")
        used = sorted({slot.multiplier for slot in self.slots})
        if used != list(range(1, len(used) + 1)):
            raise ValueError(f"schedule {self.name!r} must use multipliers 1..N without gaps, "
                             f"not {used}")
        for m in used:
            phases = [slot.cycle % self.ii for slot in self.on(m)]
            if len(set(phases)) != len(phases):
                raise ValueError(f"schedule {self.name!r} uses MUL{m} twice in the same cycle "
                                 f"modulo its initiation interval {self.ii}")

    @property
    def multipliers(self):
        """Multipliers the schedule needs."""
        return max(slot.multiplier for slot in self.slots)

    @property
    def ii(self):
        """Initiation interval (cycles): the busiest multiplier's product count."""
        return max(len(self.on(m)) for m in range(1, self.multipliers + 1))

    def on(self, multiplier):
        """The slots of one multiplier, in cycle order."""
        return sorted((s for s in self.slots if s.multiplier == multiplier),
                      key=lambda s: s.cycle)

    def slot(self, product):
        """The slot of one product."""
        return next(s for s in self.slots if s.product == product)

    @property
    def forbidden(self):
        """Distances (cycles) at which a vector is not let in after another: every distance
        that is not a multiple of the initiation interval, up to the farthest at which two
        vectors could collide on a multiplier. A modulo schedule never collides at
        multiples of ``ii``, so vectors then enter exactly every ``ii`` cycles (letting one
        in wherever it merely does not collide can lose throughput)."""
        collide = set()
        for m in range(1, self.multipliers + 1):
            cycles = [s.cycle for s in self.on(m)]
            collide.update(b - a for a in cycles for b in cycles if b > a)
        return frozenset(d for d in range(1, max(collide, default=0) + 1) if d % self.ii)


def _slots(*rows):
    return tuple(Slot(product, multiplier, cycle) for product, multiplier, cycle in rows)


#: ``Config.schedule`` -> Schedule.
SCHEDULE_TABLE = {
    # Figure 2: MUL1..MUL3 form Axyz, MUL4 forms ny*Axyz, MUL5 does the four others through
    # its two operand multiplexers, one per cycle: II = 4.
    "figure2": Schedule("figure2", _slots(
        ("ax*nx", 1, 0), ("ay*ny", 2, 0), ("az*nz", 3, 0), ("ny*D", 4, 1),
        ("ax*nz", 5, 0), ("az*nx", 5, 1), ("Xn*R", 5, 2), ("Yn*R", 5, 3)),
        "the paper's Figure 2: MUL1..MUL4 one product each, MUL5 four through two muxes"),
    # The same five multipliers, three of them shared between an even and an odd cycle:
    # ten slots for eight products at II = 2.
    "ii2": Schedule("ii2", _slots(
        ("ax*nx", 1, 0), ("ay*ny", 2, 0), ("az*nz", 3, 0), ("ax*nz", 4, 0), ("az*nx", 5, 0),
        ("ny*D", 1, 1), ("Xn*R", 4, 1), ("Yn*R", 5, 3)),
        "five multipliers, three shared between an even and an odd cycle"),
    # Four multipliers, every one shared between an even and an odd cycle: eight slots for
    # eight products at II = 2, one multiplier fewer than ii2. The products by R (the widest
    # operands where the numerators are wider than the inputs) share one multiplier and
    # ny*D another, so that wide formats cost as few DSP blocks as they can: with 18-bit
    # numerators the iCE40 UP5K's eight SB_MAC16 hold the unit.
    "ii2-4": Schedule("ii2-4", _slots(
        ("ax*nx", 1, 0), ("ay*ny", 2, 0), ("az*nz", 3, 0), ("az*nx", 1, 1),
        ("ax*nz", 2, 1), ("ny*D", 3, 1), ("Xn*R", 4, 2), ("Yn*R", 4, 3)),
        "four multipliers, each shared between an even and an odd cycle"),
    # One multiplier per product, a new vector every cycle.
    "pipelined": Schedule("pipelined", _slots(
        ("ax*nx", 1, 0), ("ay*ny", 2, 0), ("az*nz", 3, 0), ("ax*nz", 4, 0), ("az*nx", 5, 0),
        ("ny*D", 6, 1), ("Xn*R", 7, 1), ("Yn*R", 8, 2)),
        "eight multipliers, one per product"),
}


def _list_schedule(graph, place):
    """The products of ``graph`` in graph order, each where ``place(node, earliest)`` puts
    it, ``(cycle, multiplier)``, no earlier than the first cycle its operands exist (a
    product is read one cycle after it starts, a ROM word one cycle after its address;
    combinational steps take no cycle). Returns the slots."""
    ready = {n.outputs[0]: 0 for n in graph.inputs}
    slots = []
    for node in graph.nodes:
        if node.op in ("input", "output"):
            continue
        start = max((ready[v] for v in node.inputs), default=0)
        if node.op == "mul":
            start, multiplier = place(node, start)
            slots.append(Slot(node.name, multiplier, start))
        delay = 0 if node.op in COMBINATIONAL else 1
        for value in node.outputs:
            ready[value] = start + delay
    return tuple(slots)


def asap_schedule(graph, name="pipelined"):
    """One multiplier per product of ``graph``, each product in the first cycle its operands
    exist."""
    multiplier = itertools.count(1)
    slots = _list_schedule(graph, lambda node, start: (start, next(multiplier)))
    return Schedule(name, slots, "one multiplier per product", tuple(p.product for p in slots))


def operand_shape(shapes):
    """(signed, width) that holds every (signed, width) of ``shapes``: signed where any is,
    an unsigned one a bit wider then (as the RTL's operand multiplexer widens them)."""
    shapes = list(shapes)
    if any(sg for sg, _ in shapes):
        return True, max(w + (not sg) for sg, w in shapes)
    return False, max(w for _, w in shapes)


def _growth(group, shapes):
    """The bits the operand multiplexers of ``group`` (lists of left and right operand
    shapes) would need beyond the widest operand each carries alone, with ``shapes`` added
    (a 16-bit signed and a 16-bit unsigned operand need 17 bits, more than an iCE40 DSP block
    takes)."""
    return sum(operand_shape(old + [new])[1] - max(w for _, w in old + [new])
               for old, new in zip(group, shapes))


def modulo_schedule(graph, ii, multipliers, name="ii2"):
    """A modulo list schedule of the products of ``graph`` at initiation interval ``ii`` on
    at most ``multipliers`` multipliers.

    The products are first grouped so that no multiplier's operands widen: a product joins
    the first group whose operand shapes hold its own (:func:`_growth` 0), else starts one;
    each group gets ``ceil(size / ii)`` multipliers. Then, in graph order, each product goes
    to the first cycle its operands exist (as :func:`asap_schedule` times them) or up to
    ``ii - 1`` cycles later, on the first of its group's multipliers whose phase (cycle
    modulo ``ii``) is free then.

    Raises
    ------
    ValueError
        The groups need more than ``multipliers`` multipliers.
    """
    products = [n for n in graph.nodes if n.op == "mul"]
    shape = {v.name: (v.signed, v.width) for v in graph.values.values()}
    groups, member = [], {}
    for node in products:
        shapes = tuple(shape[v] for v in node.inputs)
        for k, group in enumerate(groups):
            if _growth(group["sides"], shapes) == 0:
                break
        else:
            k = len(groups)
            groups.append({"sides": ([], []), "size": 0})
        groups[k]["sides"][0].append(shapes[0])
        groups[k]["sides"][1].append(shapes[1])
        groups[k]["size"] += 1
        member[node.name] = k
    need = [-(-g["size"] // ii) for g in groups]
    if sum(need) > multipliers:
        raise ValueError(f"{graph.name} needs {sum(need)} multipliers at an initiation "
                         f"interval of {ii} ({len(products)} products in {len(groups)} "
                         f"groups of operand shapes), more than {multipliers}")
    first = [sum(need[:k]) + 1 for k in range(len(groups))]
    taken = {k: set() for k in range(1, multipliers + 1)}

    def place(node, earliest):
        g = member[node.name]
        cycle, k = min((cycle, k) for cycle in range(earliest, earliest + ii)
                       for k in range(first[g], first[g] + need[g])
                       if cycle % ii not in taken[k])
        taken[k].add(cycle % ii)
        return cycle, k

    slots = _list_schedule(graph, place)
    return Schedule(name, slots, f"a modulo schedule at II = {ii} on "
                    f"{sum(need)} multipliers", tuple(s.product for s in slots))


def fill_schedule(schedule, graph):
    """``schedule`` (a table) with the products of ``graph`` that it has no slot for placed
    in its idle slots: in graph order, each in the first cycle its operands exist, or
    later, on the first multiplier whose phase modulo the initiation interval is free then,
    the multiplier whose operands widen least first (:func:`_growth`). The table's own
    slots and its initiation interval stay.

    Raises
    ------
    ValueError
        A product finds no free phase on any multiplier.
    """
    ii, count = schedule.ii, schedule.multipliers
    table = {slot.product: slot for slot in schedule.slots}
    shape = {v.name: (v.signed, v.width) for v in graph.values.values()}
    taken = {k: {s.cycle % ii for s in schedule.on(k)} for k in range(1, count + 1)}
    sides = {k: ([], []) for k in range(1, count + 1)}
    for slot in schedule.slots:
        left, right = graph.products[slot.product]
        sides[slot.multiplier][0].append(shape[left])
        sides[slot.multiplier][1].append(shape[right])
    extra = [p for p in graph.products if p not in table]

    def place(node, earliest):
        if node.name in table:
            return table[node.name].cycle, table[node.name].multiplier
        shapes = tuple(shape[v] for v in node.inputs)
        free = [(cycle, _growth(sides[k], shapes), k)
                for cycle in range(earliest, earliest + ii) for k in range(1, count + 1)
                if cycle % ii not in taken[k]]
        if not free:
            raise ValueError(f"schedule {schedule.name!r} has no idle slot for product "
                             f"{node.name} of {graph.name} (its {count} multipliers are busy "
                             f"in every cycle modulo {ii})")
        cycle, _, k = min(free)
        taken[k].add(cycle % ii)
        sides[k][0].append(shapes[0])
        sides[k][1].append(shapes[1])
        return cycle, k

    slots = _list_schedule(graph, place)
    return Schedule(schedule.name, slots, f"{schedule.summary}, and {', '.join(extra)} in "
                    f"its idle slots", tuple(s.product for s in slots))


def schedule_for(config, graph=None):
    """The schedule of ``config`` for its datapath ``graph`` (by default
    :func:`models.datapaths.datapath` of ``config``), checked against the graph's products and
    ``config.multipliers``."""
    if graph is None:
        graph = datapath(config)
    if config.schedule not in SCHEDULE_TABLE:
        raise ValueError(f"unknown schedule {config.schedule!r}; expected one of "
                         f"{', '.join(SCHEDULE_TABLE)}")
    schedule = SCHEDULE_TABLE[config.schedule]
    if set(graph.products) > set(schedule.products) and config.schedule in ("figure2", "ii2-4"):
        # A datapath with more products than formula (9)'s (the asset's frame): Figure 2's
        # idle slots take them.
        schedule = fill_schedule(schedule, graph)
    elif set(graph.products) != set(schedule.products):
        if config.schedule == "ii2":
            schedule = modulo_schedule(graph, 2, config.multipliers)
        elif config.schedule != "pipelined":
            missing = sorted(set(graph.products) - set(schedule.products))
            extra = sorted(set(schedule.products) - set(graph.products))
            what = (f"it has no slot for product {missing[0]}" if missing
                    else f"its slot for {extra[0]} has no product in the graph")
            raise ValueError(f"schedule {config.schedule!r} cannot run {graph.name}: {what}")
        else:
            schedule = asap_schedule(graph)
    if config.multipliers < schedule.multipliers:
        raise ValueError(f"schedule {schedule.name!r} needs {schedule.multipliers} multipliers, "
                         f"but `multipliers` is {config.multipliers}")
    return schedule
