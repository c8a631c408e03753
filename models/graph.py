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
``rom_index``           the ROM address of a key (``params["key"]``: a formula (9) family's
                        name, whose key indexes it: ``"ny"``, the signed Ny code, indexed by
                        |Ny|, or ``"nxz"``, the code of Nx^2 + Nz^2), and the 1-bit pole
                        flag: the key is beyond the last cell; or, with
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

from .ops import OPERATIONS, GraphError

__all__ = ["OPS", "Node", "Value", "Graph", "GraphBuilder", "GraphError", "MAX_BITS",
           "rounding_error"]

#: The model computes in int64: every value, and the carry of a rounding adder, must fit in
#: this many bits (sign included), one to spare.
MAX_BITS = 62

#: The operations (:data:`models.ops.OPERATIONS`: each one's range rule, model code, count
#: and RTL method in one entry).
OPS = tuple(OPERATIONS)

#: Operations that become combinational logic in hardware (``mul`` and ``rom`` have a
#: register of their own; ``input`` and ``output`` are ports).
COMBINATIONAL = tuple(name for name, op in OPERATIONS.items() if op.combinational)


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
        """(frac, lo, hi, (inner_lo, inner_hi)) of each output of ``node``: its operation's
        range rule (:meth:`models.ops.Operation.infer`)."""
        return OPERATIONS[node.op].infer(self, node, [self.values[name] for name in node.inputs])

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
            OPERATIONS[n.op].count(n, count)
        count["additions"] += count["rounding_additions"]
        return count


class GraphBuilder:
    """Builds a :class:`Graph` one operation at a time; each method returns its value's name.

    >>> from tangent_unit.models.fixed import FixedFormat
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

