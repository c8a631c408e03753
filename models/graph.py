"""The datapath description: a dataflow graph of typed fixed-point operations.

A :class:`Graph` is a list of :class:`Node`, each an operation with named input and output
values, in an order where every value is made before it is used. Every value carries its
binary point (``frac``: fraction bits) and the exact range of its integer code, found by
interval arithmetic from the input formats and the ROM contents, hence its width. From this
one description are made:

- the bit-exact model (:mod:`models.evaluate` runs it on NumPy columns),
- the RTL (``rtl.tangent_unit`` builds each node as Amaranth logic, in the cycle the timing
  plan gives it),
- the operation count (:func:`Graph.op_count`) and the error budget's rounding terms (each
  rounding :data:`SHIFT` node names its term, :func:`Graph.rounding_error`).

The operations (``Node.op``):

======================  ==================================================================
``input``               the port ``params["port"]`` (by default the node's name) of
                        ``params["format"]``
``mul``                 the exact product of two values (``params["square"]``: the same
                        value twice, so the range starts at 0)
``add``                 the exact sum of its inputs, each with a sign from ``params["signs"]``
                        (all inputs have the same binary point), plus the constant code
                        ``params["offset"]`` (0 where absent); ``params["frac"]``, where
                        given, is the result's binary point (the code read with ``j`` more
                        fraction bits is the sum divided by ``2**j``)
``shift``               drop ``params["shift"]`` fraction bits with ``params["rounding"]``
                        (a negative shift appends zero bits, exactly); ``params["term"]`` names
                        the error-budget term of the rounding (or None)
``saturate``            clip to ``params["format"]``; the second output is the 1-bit flag
                        that it clipped
``negate``              the exact negation
``is_negative``         1 where the input is below zero
``rom_index``           the ROM address of a key (``params["key"]``: ``"ny"``, the signed Ny
                        code, indexed by |Ny|, or ``"nxz"``, the code of Nx^2 + Nz^2), and
                        the 1-bit pole flag: the key is beyond the last cell; or, with
                        ``"window"``, three outputs: the address ``key >> params["shift"]``
                        clipped to ``params["low"]`` .. ``params["entries"] - 1``, the 1-bit
                        flag that it clipped, and the ``params["fraction_bits"]`` bits of the
                        key below the address (the position inside the cell, a fraction)
``normalize``           the leading-zero normalization of an unsigned value x by a shift of
                        ``params["step"]`` bits at a time: two outputs, ``x << (step * k)``
                        (same binary point; below ``2**params["bits"]`` unless x is) and the
                        count k, the number of j in 1 .. ``params["limit"]`` with
                        ``x << (step * j) < 2**bits`` (so ``limit`` for x = 0)
``scale``               ``inputs[0] << (params["step"] * inputs[1])``, exact (a barrel
                        shifter: ``inputs[1]`` is a count, such as a ``normalize``'s)
``rom``                 the ROM word at an address (``params["table"]``, read synchronously in
                        hardware)
``select``              ``inputs[1]`` where ``inputs[0]`` is 1, else ``inputs[2]``
``clear``               0 where ``inputs[0]`` is 1, else ``inputs[1]`` (a value the short
                        path of run-time skip does not compute, or a flag that would speak
                        of it)
``pack``                the flags word: each 1-bit input sets the bit ``params["bits"][k]``
                        (a :class:`~models.flags.Flag`) where it is 1 (inputs with the same
                        bit are OR-ed)
``output``              the unit's outputs: ``params["values"]`` (x, y, z) and the flags
                        word ``params["flags"]``
======================  ==================================================================
"""

from dataclasses import dataclass, field
__all__ = ["OPS", "Node", "Value", "Graph", "GraphBuilder", "GraphError", "MAX_BITS",
           "rounding_error"]

#: The model computes in int64: every value, and the carry of a rounding adder, must fit in
#: this many bits (sign included), one to spare.
MAX_BITS = 62

OPS = ("input", "mul", "add", "shift", "saturate", "negate", "is_negative", "rom_index", "rom",
       "select", "clear", "pack", "normalize", "scale", "output")

#: Operations that become combinational logic in hardware (``mul`` and ``rom`` have a
#: register of their own; ``input`` and ``output`` are ports).
COMBINATIONAL = ("add", "shift", "saturate", "negate", "is_negative", "rom_index", "select",
                 "clear", "pack", "normalize", "scale")


class GraphError(ValueError):
    """A graph that cannot be built or run; the message names the node."""


@dataclass(frozen=True, eq=False)
class Node:
    """One operation.

    Attributes
    ----------
    name : str, unique in its graph
    op : str, one of :data:`OPS`
    inputs, outputs : tuple of str, value names
    params : dict, the operation's parameters (see the module docstring)
    step : str, the step of the datapath the node belongs to (docs group nodes by it)
    """

    name: str
    op: str
    inputs: tuple
    outputs: tuple
    params: dict = field(default_factory=dict)
    step: str = ""


@dataclass(frozen=True)
class Value:
    """A value of the graph: its integer code lies in ``lo..hi``, its binary point is ``frac``
    (the code times ``2**-frac`` is its real value)."""

    name: str
    frac: int
    lo: int
    hi: int

    @property
    def signed(self):
        return self.lo < 0

    @property
    def width(self):
        """Bits of the code (two's complement when signed), at least 1."""
        return bits_for(self.lo, self.hi)


def bits_for(lo, hi):
    """Bits that hold every integer in ``lo..hi`` (two's complement if ``lo < 0``)."""
    if lo >= 0:
        return max(hi.bit_length(), 1)
    return max((-lo - 1).bit_length(), hi.bit_length()) + 1


def rounding_error(src_frac, shift, rounding):
    """Largest |error| when ``shift`` fraction bits are dropped from a value with ``src_frac``
    fraction bits: truncate loses up to ``2**shift - 1`` source ulps, nearest half an ulp."""
    if shift <= 0:
        return 0.0
    if rounding == "nearest":
        return 2.0 ** (shift - 1 - src_frac)
    return (2.0 ** shift - 1.0) * 2.0 ** -src_frac


def _shifted(x, shift, rounding):
    if shift <= 0:
        return x << -shift
    if rounding == "nearest":
        x += 1 << (shift - 1)
    return x >> shift


class Graph:
    """A checked dataflow graph.

    Parameters
    ----------
    name : str, what it computes (for messages)
    nodes : sequence of Node, every value made before it is used

    Raises
    ------
    GraphError
        A value is used before it is made or made twice, operands do not line up, or a value
        is wider than :data:`MAX_BITS`.
    """

    def __init__(self, name, nodes):
        self.name = name
        self.nodes = tuple(nodes)
        self.values = {}
        self._by_name = {}
        self._maker = {}
        for node in self.nodes:
            if node.op not in OPS:
                raise GraphError(f"node {node.name!r} of {name}: unknown operation {node.op!r}")
            if node.name in self._by_name:
                raise GraphError(f"{name} has two nodes called {node.name!r}")
            self._by_name[node.name] = node
            for value in node.inputs:
                if value not in self.values:
                    raise GraphError(f"node {node.name!r} of {name} reads {value!r} before any "
                                     f"node makes it")
            ranges = self._infer(node)
            for value, (frac, lo, hi, inner) in zip(node.outputs, ranges):
                if value in self.values:
                    raise GraphError(f"{name} makes {value!r} twice (again in node "
                                     f"{node.name!r})")
                bits = max(bits_for(lo, hi), bits_for(*inner))
                if bits > MAX_BITS:
                    raise GraphError(f"the formats make the intermediate {node.name} {bits} bits "
                                     f"wide; at most {MAX_BITS} are supported (the model "
                                     f"computes in 64-bit integers)")
                self.values[value] = Value(value, frac, lo, hi)
                self._maker[value] = node
        outputs = [n for n in self.nodes if n.op == "output"]
        if len(outputs) != 1:
            raise GraphError(f"{name} must have exactly one output node, not {len(outputs)}")
        self.output = outputs[0]

    # -- range inference -----------------------------------------------------------------

    def _infer(self, node):
        """(frac, lo, hi, (inner_lo, inner_hi)) of each output of ``node``."""
        v = [self.values[name] for name in node.inputs]
        p, op = node.params, node.op

        def bit():
            return (0, 0, 1, (0, 1))

        def need(count):
            if len(v) != count:
                raise GraphError(f"node {node.name!r} of {self.name}: {op} takes {count} "
                                 f"inputs, not {len(v)}")

        def same_point(values):
            fracs = sorted({x.frac for x in values})
            if len(fracs) > 1:
                raise GraphError(f"node {node.name!r} of {self.name} combines values with "
                                 f"{' and '.join(map(str, fracs))} fraction bits; align them "
                                 f"with a shift first")
        if op == "input":
            fmt = p["format"]
            return [(fmt.frac_bits, fmt.min_code, fmt.max_code, (fmt.min_code, fmt.max_code))]
        if op == "mul":
            need(2)
            a, b = v
            corners = [x * y for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
            lo = min(corners)
            if p.get("square"):
                # A value times itself is never negative.
                lo = 0 if a.lo <= 0 <= a.hi else min(a.lo * a.lo, a.hi * a.hi)
            return [(a.frac + b.frac, lo, max(corners), (lo, max(corners)))]
        if op == "add":
            signs = p["signs"]
            if len(signs) != len(v) or len(v) < 2:
                raise GraphError(f"node {node.name!r} of {self.name}: {len(signs)} signs for "
                                 f"{len(v)} inputs")
            same_point(v)
            offset = p.get("offset", 0)
            lo = sum(x.lo if s > 0 else -x.hi for s, x in zip(signs, v)) + offset
            hi = sum(x.hi if s > 0 else -x.lo for s, x in zip(signs, v)) + offset
            return [(p.get("frac", v[0].frac), lo, hi, (lo, hi))]
        if op == "normalize":
            need(1)
            (x,), step, limit, top = v, p["step"], p["limit"], p["bits"]
            if x.lo < 0:
                raise GraphError(f"node {node.name!r} of {self.name}: normalize needs a value "
                                 f"that is never negative, not {x.lo}..{x.hi}")
            if step < 1 or limit < 1:
                raise GraphError(f"node {node.name!r} of {self.name}: `step` and `limit` must "
                                 f"be at least 1, not {step} and {limit}")
            # Where k > 0 the shifted value is below 2**bits; where k = 0 it is x itself.
            shifts = x.lo << step < (1 << top)
            hi = max(x.hi, (1 << top) - 1) if shifts else x.hi
            return [(x.frac, x.lo, hi, (x.lo, hi)), (0, 0, limit, (0, limit))]
        if op == "scale":
            need(2)
            x, k = v
            if k.lo < 0:
                raise GraphError(f"node {node.name!r} of {self.name}: a scale count must "
                                 f"never be negative, not {k.lo}..{k.hi}")
            most = p["step"] * k.hi
            lo, hi = min(x.lo, x.lo << most), max(x.hi, x.hi << most)
            return [(x.frac, lo, hi, (lo, hi))]
        if op == "shift":
            need(1)
            (x,), k, rounding = v, p["shift"], p["rounding"]
            inner = (x.lo, x.hi)
            if k > 0 and rounding == "nearest":
                inner = (x.lo + (1 << (k - 1)), x.hi + (1 << (k - 1)))
            return [(x.frac - k, _shifted(x.lo, k, rounding), _shifted(x.hi, k, rounding),
                     inner)]
        if op == "saturate":
            need(1)
            (x,), fmt = v, p["format"]
            if x.frac != fmt.frac_bits:
                raise GraphError(f"node {node.name!r} of {self.name} saturates a value with "
                                 f"{x.frac} fraction bits to {fmt}")
            lo = min(max(x.lo, fmt.min_code), fmt.max_code)
            hi = max(min(x.hi, fmt.max_code), fmt.min_code)
            return [(x.frac, lo, hi, (x.lo, x.hi)), bit()]
        if op == "negate":
            need(1)
            return [(v[0].frac, -v[0].hi, -v[0].lo, (-v[0].hi, -v[0].lo))]
        if op == "is_negative":
            need(1)
            return [bit()]
        if op == "rom_index":
            need(1)
            entries = p["entries"]
            address = (0, 0, entries - 1, (0, entries - 1))
            if p["key"] != "window":
                return [address, bit()]
            if v[0].lo < 0:
                raise GraphError(f"node {node.name!r} of {self.name}: a window index needs "
                                 f"a key that is never negative, not {v[0].lo}..{v[0].hi}")
            w = p["fraction_bits"]
            if not 0 < w <= p["shift"]:
                raise GraphError(f"node {node.name!r} of {self.name}: `fraction_bits` must "
                                 f"be between 1 and the shift {p['shift']}, not {w}")
            low = (0, p["low"], entries - 1, (p["low"], entries - 1))
            return [low, bit(), (w, 0, (1 << w) - 1, (0, (1 << w) - 1))]
        if op == "rom":
            need(1)
            table = p["table"]
            return [(p["frac"], int(min(table)), int(max(table)),
                     (int(min(table)), int(max(table))))]
        if op == "select":
            need(3)
            same_point(v[1:])
            lo, hi = min(v[1].lo, v[2].lo), max(v[1].hi, v[2].hi)
            return [(v[1].frac, lo, hi, (lo, hi))]
        if op == "clear":
            need(2)
            x = v[1]
            lo, hi = min(x.lo, 0), max(x.hi, 0)
            return [(x.frac, lo, hi, (lo, hi))]
        if op == "pack":
            if len(p["bits"]) != len(v):
                raise GraphError(f"node {node.name!r} of {self.name}: {len(p['bits'])} bits "
                                 f"for {len(v)} inputs")
            top = sum(set(int(b) for b in p["bits"]))
            return [(0, 0, top, (0, top))]
        return []   # output

    # -- queries -------------------------------------------------------------------------

    def __getitem__(self, name):
        """The node called ``name``."""
        try:
            return self._by_name[name]
        except KeyError:
            raise GraphError(f"{self.name} has no node {name!r}") from None

    def maker(self, value):
        """The node that makes ``value``."""
        return self._maker[value]

    @property
    def inputs(self):
        """The input nodes, in port order."""
        return tuple(n for n in self.nodes if n.op == "input")

    @property
    def products(self):
        """The ``mul`` nodes: product name -> (left, right) operand value names."""
        return {n.name: n.inputs for n in self.nodes if n.op == "mul"}

    def consumers(self, value):
        """The nodes that read ``value``."""
        return tuple(n for n in self.nodes if value in n.inputs)

    def rounding_error(self, name):
        """Largest |error| the ``shift`` node ``name`` makes, in real units."""
        node = self[name]
        if node.op != "shift":
            raise GraphError(f"node {name!r} of {self.name} is a {node.op}, not a shift")
        src = self.values[node.inputs[0]]
        return rounding_error(src.frac, node.params["shift"], node.params["rounding"])

    def rounding_terms(self, value):
        """The error-budget terms of the roundings ``value`` depends on: term -> largest
        |error| of the rounding node that names it (the one nearest ``value`` where two
        share a term)."""
        terms, seen, frontier = {}, set(), [value]
        while frontier:
            node = self.maker(frontier.pop(0))
            if node.name in seen:
                continue
            seen.add(node.name)
            term = node.params.get("term") if node.op == "shift" else None
            if term and term not in terms:
                terms[term] = self.rounding_error(node.name)
            frontier.extend(node.inputs)
        return terms

    def op_count(self):
        """Operations per vector, by kind.

        Returns
        -------
        dict: ``multiplications``, ``additions`` (the adds' operands less one, plus one for
        each rounding adder), ``rounding_additions`` (the half-ulp adders of ``nearest``
        shifts and the constant offsets of adds), ``rom_reads``, ``shifts`` (free wiring),
        ``index`` (ROM index steps), ``saturations``, ``selects``
        """
        count = dict.fromkeys(("multiplications", "additions", "rounding_additions",
                               "rom_reads", "shifts", "index", "saturations", "selects"), 0)
        for n in self.nodes:
            if n.op == "mul":
                count["multiplications"] += 1
            elif n.op == "add":
                count["additions"] += len(n.inputs) - 1
                # An offset is a constant added, as a rounding adder's half ulp is.
                count["rounding_additions"] += bool(n.params.get("offset"))
            elif n.op == "shift":
                count["shifts"] += 1
                if n.params["shift"] > 0 and n.params["rounding"] == "nearest":
                    count["rounding_additions"] += 1
            elif n.op == "rom":
                count["rom_reads"] += 1
            elif n.op == "rom_index":
                count["index"] += 1
            elif n.op == "saturate":
                count["saturations"] += 1
            elif n.op == "select":
                count["selects"] += 1
        count["additions"] += count["rounding_additions"]
        return count


class GraphBuilder:
    """Builds a :class:`Graph` one operation at a time; each method returns its value's name.

    >>> from models.fixed import FixedFormat
    >>> g = GraphBuilder("demo")
    >>> a = g.input("a", FixedFormat.parse("s1.14"))
    >>> g.mul("a*a", a, a)
    'a*a'
    """

    def __init__(self, name):
        self.name = name
        self.nodes = []
        self.step = ""

    def _node(self, name, op, inputs, outputs=None, **params):
        self.nodes.append(Node(name, op, tuple(inputs), tuple(outputs or (name,)), params,
                               self.step))
        return self.nodes[-1].outputs[0] if len(self.nodes[-1].outputs) == 1 else \
            self.nodes[-1].outputs

    def input(self, name, fmt, *, port=None):
        """A port (``port``, by default ``name``) read as the value ``name``."""
        return self._node(name, "input", (), format=fmt, port=port or name)

    def mul(self, name, a, b):
        return self._node(name, "mul", (a, b))

    def square(self, name, a):
        """``a * a``, known to be non-negative (a ``mul`` with ``params["square"]``)."""
        return self._node(name, "mul", (a, a), square=True)

    def add(self, name, terms, *, offset=0, frac=None):
        """``terms``: sequence of (sign, value), sign +1 or -1; ``offset``: a constant code
        added to the sum; ``frac``: the result's binary point, if not the terms'."""
        params = {"offset": int(offset)} if offset else {}
        if frac is not None:
            params["frac"] = frac
        return self._node(name, "add", [v for _, v in terms], signs=tuple(s for s, _ in terms),
                          **params)

    def normalize(self, name, x, *, count, step, limit, bits):
        """The normalization of the unsigned ``x``: returns (shifted value, count)."""
        return self._node(name, "normalize", (x,), (name, count), step=step, limit=limit,
                          bits=bits)

    def scale(self, name, x, count, *, step=1):
        """``x << (step * count)``, exact."""
        return self._node(name, "scale", (x, count), step=step)

    def shift(self, name, x, shift, rounding="truncate", *, term=None):
        return self._node(name, "shift", (x,), shift=shift, rounding=rounding, term=term)

    def saturate(self, name, x, fmt, *, flag):
        return self._node(name, "saturate", (x,), (name, flag), format=fmt)

    def quantize(self, name, x, src_frac, fmt, rounding, *, term, flag):
        """Shift ``x`` (``src_frac`` fraction bits) to ``fmt`` with ``rounding``, then
        saturate: returns (value, flag)."""
        shifted = self.shift(f"{name}.q", x, src_frac - fmt.frac_bits, rounding, term=term)
        return self.saturate(name, shifted, fmt, flag=flag)

    def negate(self, name, x):
        return self._node(name, "negate", (x,))

    def is_negative(self, name, x):
        return self._node(name, "is_negative", (x,))

    def rom_index(self, name, source, *, pole, **params):
        return self._node(name, "rom_index", (source,), (name, pole), **params)

    def window_index(self, name, key, *, flag, fraction, shift, low, entries, fraction_bits):
        """The window index of an unsigned ``key``: returns (address, flag, fraction)."""
        return self._node(name, "rom_index", (key,), (name, flag, fraction), key="window",
                          shift=shift, low=low, entries=entries, fraction_bits=fraction_bits)

    def rom(self, name, address, table, frac):
        return self._node(name, "rom", (address,), table=tuple(int(v) for v in table),
                          frac=frac)

    def select(self, name, cond, then, otherwise):
        return self._node(name, "select", (cond, then, otherwise))

    def clear(self, name, cond, x):
        """0 where the 1-bit ``cond`` is set, else ``x``."""
        return self._node(name, "clear", (cond, x))

    def pack(self, name, flags):
        """``flags``: sequence of (Flag, 1-bit value); returns the flags word."""
        return self._node(name, "pack", tuple(v for _, v in flags),
                          bits=tuple(b for b, _ in flags))

    def output(self, values, flags):
        """``values``: (x, y, z) value names; ``flags``: the flags word."""
        self._node("out", "output", (*values, flags), (), values=tuple(values), flags=flags)

    def build(self):
        return Graph(self.name, self.nodes)

